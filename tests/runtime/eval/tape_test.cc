// The tape itself: extract (dead code removed, slots renumbered, origins kept) and dump.

#include "ir/tape.h"

#include <gtest/gtest.h>

#include "runtime/eval/tape_eval.h"
#include "tests/runtime/tape_builder.h"

namespace lc::runtime {
namespace {

using testing::TapeBuilder;

Tape twoOutputTape() {
  TapeBuilder t(2);
  const uint32_t x = t.var(0), y = t.var(1);
  const uint32_t k = t.constant(2.5);
  const uint32_t s = t.op(Op::kSin, x);
  t.origin("specs/arm.lc:3:5", "sin(q[1])");
  const uint32_t unused = t.op(Op::kCos, y);
  const uint32_t m = t.op(Op::kMul, s, k);
  t.origin("specs/arm.lc:4:9", "2.5 * sin(q[1])");
  const uint32_t p = t.powi(y, 3);
  t.output(m, "f");
  t.output(t.op(Op::kAdd, p, unused), "g");
  return t.take();
}

TEST(Tape, OperandCountsAndNames) {
  EXPECT_EQ(operandCount(Op::kConst), 0);
  EXPECT_EQ(operandCount(Op::kPowInt), 1);
  EXPECT_EQ(operandCount(Op::kGate), 2);
  EXPECT_EQ(operandCount(Op::kSelect), 3);
  EXPECT_STREQ(opName(Op::kAtan2), "atan2");
}

TEST(Tape, ExtractRemovesDeadCodeAndKeepsOrigins) {
  const Tape full = twoOutputTape();
  EXPECT_EQ(full.outputIndex("g"), 1);
  EXPECT_EQ(full.outputIndex("nope"), -1);
  const Tape f = full.extract({0});
  ASSERT_EQ(f.outputs.size(), 1u);
  EXPECT_EQ(f.output_names[0], "f");
  EXPECT_EQ(f.code.size(), 4u);  // var x, const, sin, mul
  EXPECT_EQ(f.n_slots, 4u);
  EXPECT_EQ(f.constants.size(), 1u);
  for (uint32_t i = 0; i < f.code.size(); ++i) EXPECT_EQ(f.code[i].out, i);
  ASSERT_EQ(f.origins.size(), 2u);
  EXPECT_EQ(f.origins[f.origin[3]].what, "2.5 * sin(q[1])");
  ValueEvaluator full_eval(full), f_eval(f);
  double a[2], b[1];
  full_eval.eval(std::vector<double>{0.7, -0.2}, a);
  f_eval.eval(std::vector<double>{0.7, -0.2}, b);
  EXPECT_EQ(a[0], b[0]);
  const Tape swapped = full.extract({1, 0});
  double c[2];
  ValueEvaluator(swapped).eval(std::vector<double>{0.7, -0.2}, c);
  EXPECT_EQ(c[0], a[1]);
  EXPECT_EQ(c[1], a[0]);
}

TEST(Tape, DumpListsInstructionsConstantsOriginsAndOutputs) {
  const std::string d = twoOutputTape().dump();
  EXPECT_NE(d.find("%3 = sin %0"), std::string::npos) << d;
  EXPECT_NE(d.find("%5 = mul %3, 2.5"), std::string::npos) << d;  // constant inline
  EXPECT_NE(d.find("; specs/arm.lc:4:9  2.5 * sin(q[1])"), std::string::npos) << d;
  EXPECT_NE(d.find("%6 = powi %1, 3"), std::string::npos) << d;
  EXPECT_NE(d.find("%0 = var q[1]"), std::string::npos) << d;
  EXPECT_NE(d.find("f = %5"), std::string::npos) << d;
}

}  // namespace
}  // namespace lc::runtime
