// The step codes' table: the ops' rows are the op table's, every fused code has a row of its
// own (a name for listings, its operand count), and the rules' values are applyOp's.

#include "runtime/eval/step_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "ir/scalar_ops.h"
#include "runtime/eval/step_rules.h"

namespace lc::runtime {
namespace {

TEST(StepTable, OpRowsAreTheOpTablesAndEveryCodeHasItsOwnName) {
  ASSERT_EQ(kCodeCount, kOpCount + 7);
  std::set<std::string> names;
  for (int k = 0; k < kCodeCount; ++k) {
    const Code code = static_cast<Code>(k);
    EXPECT_GT(std::strlen(stepName(code)), 0u) << k;
    EXPECT_TRUE(names.insert(stepName(code)).second) << "two codes named " << stepName(code);
    if (isOpCode(code)) {
      EXPECT_STREQ(stepName(code), opName(opOf(code)));
      EXPECT_EQ(stepOperandCount(code), operandCount(opOf(code))) << stepName(code);
      EXPECT_FALSE(stepInfo(code).writes_c) << stepName(code);
    }
  }
  EXPECT_EQ(stepOperandCount(Code::kSinCos), 1);
  EXPECT_TRUE(stepInfo(Code::kSinCos).writes_c);
  EXPECT_EQ(stepOperandCount(Code::kMulAdd), 3);
  EXPECT_EQ(stepOperandCount(Code::kDot2Sub), 4);
  EXPECT_EQ(stepOperandCount(Code::kNegMul), 2);
  EXPECT_STREQ(stepName(Code::kDot2), "dot2");
}

bool sameBits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

// The fused rules are the compositions of the separate ops' values, in the same rounding.
TEST(StepRules, FusedValuesAreTheSeparateOpsBits) {
  const double v[] = {0.1, -3.7, 1e308, -0.0, 2.5e-310, 7.0};
  for (double a : v) {
    for (double b : v) {
      for (double c : v) {
        const double p = applyOp(Op::kMul, a, b, 0, 0);
        EXPECT_TRUE(
            sameBits(StepRule<Code::kMulAdd>::value(a, b, c, 0, 0), applyOp(Op::kAdd, p, c, 0, 0)));
        EXPECT_TRUE(
            sameBits(StepRule<Code::kMulSub>::value(a, b, c, 0, 0), applyOp(Op::kSub, p, c, 0, 0)));
        EXPECT_TRUE(
            sameBits(StepRule<Code::kSubMul>::value(a, b, c, 0, 0), applyOp(Op::kSub, c, p, 0, 0)));
        const double q = applyOp(Op::kMul, c, a, 0, 0);
        EXPECT_TRUE(
            sameBits(StepRule<Code::kDot2>::value(a, b, c, a, 0), applyOp(Op::kAdd, p, q, 0, 0)));
        EXPECT_TRUE(sameBits(StepRule<Code::kDot2Sub>::value(a, b, c, a, 0),
                             applyOp(Op::kSub, p, q, 0, 0)));
      }
      EXPECT_TRUE(sameBits(StepRule<Code::kNegMul>::value(a, b, 0, 0, 0),
                           applyOp(Op::kNeg, applyOp(Op::kMul, a, b, 0, 0), 0, 0, 0)));
    }
  }
}

}  // namespace
}  // namespace lc::runtime
