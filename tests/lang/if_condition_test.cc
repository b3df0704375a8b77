// Conditions of `if ... then ... else` at their boundary (docs/language.md 6): `<` and `>` are
// strict there, `<=` and `>=` are not, and `not` flips strictness, while task constraints stay
// closed sets.

#include <gtest/gtest.h>

#include <string>

#include "tests/lang/compile_helpers.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::evalOutput;
using testing::joined;

/// The value of `e` (a scalar of q[1], q[2]) at q = (q1, 0) degrees, as the task's phi of
/// `e <= 0` (phi is the literal's h, e itself).
double valueAt(const std::string& e, double q1) {
  const CompileResult r = compile("joints 1..2\ntask { " + e + " <= 0 }\n");
  EXPECT_TRUE(r.ok()) << e << "\n" << joined(r);
  return evalOutput(r, "phi", {q1, 0});
}

TEST(IfCondition, StrictComparisonsAreStrictAtTheBoundary) {
  EXPECT_EQ(valueAt("(if q[1] < 0 then 1 else 0)", 0), 0);
  EXPECT_EQ(valueAt("(if q[1] < 0 then 1 else 0)", -1), 1);
  EXPECT_EQ(valueAt("(if q[1] > 0 then 1 else 0)", 0), 0);
  EXPECT_EQ(valueAt("(if q[1] > 0 then 1 else 0)", 1), 1);
  EXPECT_EQ(valueAt("(if q[1] <= 0 then 1 else 0)", 0), 1);
  EXPECT_EQ(valueAt("(if q[1] >= 0 then 1 else 0)", 0), 1);
  // The example: both strict halves fail at q1 = 0.
  EXPECT_EQ(valueAt("(if q[1] < 0 and q[1] > 0 then 1 else 0)", 0), 0);
  EXPECT_EQ(valueAt("(if q[1] <= 0 and q[1] >= 0 then 1 else 0)", 0), 1);
  EXPECT_EQ(valueAt("(if q[1] < 0 or q[1] >= 0 then 1 else 0)", 0), 1);
}

TEST(IfCondition, NotFlipsStrictness) {
  EXPECT_EQ(valueAt("(if not (q[1] < 0) then 1 else 0)", 0), 1);   // q1 >= 0
  EXPECT_EQ(valueAt("(if not (q[1] <= 0) then 1 else 0)", 0), 0);  // q1 > 0
  EXPECT_EQ(valueAt("(if not (q[1] <= 0) then 1 else 0)", 1), 1);
  EXPECT_EQ(valueAt("(if not (q[1] < 0 or q[2] > 0) then 1 else 0)", 0), 1);
}

// docs/language.md 9: the `if` form and the constraint form agree off the boundary q[2] = 0;
// on it the `if` takes its else branch (q[3] >= -45) and the closed constraint holds for any
// q[3].
TEST(IfCondition, DocumentedFormsAgreeOffTheBoundary) {
  const CompileResult r = compile(
      "joints 1..3\n"
      "task {\n"
      "  q[3] >= (if q[2] < 0 then -30 else -45)\n"
      "  (q[2] >= 0 or q[3] >= -30) and (q[2] < 0 or q[3] >= -45)\n"
      "}\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::Formula& task = r.spec.task;
  uint32_t by_if = 0;
  for (const runtime::Formula::Node& n : task.nodes) {
    if (n.kind == runtime::Formula::Kind::kLiteral && n.text.find("if") != std::string::npos) {
      by_if = n.output;
    }
  }
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  auto ifHolds = [&](double q2, double q3) {
    ev.eval(testing::radians({0, q2, q3}), out);
    return out[by_if] <= 0;
  };
  EXPECT_TRUE(ifHolds(0, -40));  // else branch at q2 = 0: q3 >= -45
  EXPECT_FALSE(ifHolds(0, -50));
  EXPECT_FALSE(ifHolds(-1, -40));  // q2 < 0: q3 >= -30
  EXPECT_TRUE(ifHolds(1, -40));
}

// Task constraints are closed sets: `<` is `<=` there.
TEST(IfCondition, TaskComparisonsStayClosed) {
  const CompileResult r = compile("joints 1..2\ntask { q[1] < 0 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(evalOutput(r, "phi", {0, 0}), 0);  // h = q1 <= 0 holds at the boundary
}

}  // namespace
}  // namespace lc::lang
