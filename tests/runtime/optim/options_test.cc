// Option validation of the optimisation stage: a bad value is an error naming the
// field, reported by the entry point, never clamped.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ir/units.h"
#include "runtime/optim/extremum.h"
#include "runtime/optim/ji_target.h"
#include "tests/runtime/tape_builder.h"

namespace lc::runtime {
namespace {

TEST(ExtremumOptions, IsValidNamesTheField) {
  std::string error;
  EXPECT_TRUE(ExtremumOptions{}.IsValid(&error));
  ExtremumOptions o;
  o.local_evals = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "ExtremumOptions.local_evals must be at least 1 (got 0)");
  o = ExtremumOptions();
  o.rel_tol = kNaN;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "ExtremumOptions.rel_tol must be a finite number >= 0 (got nan)");
  o = ExtremumOptions();
  o.max_boxes = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "ExtremumOptions.max_boxes must be at least 1 (got 0)");
  o = ExtremumOptions();
  o.max_work = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "ExtremumOptions.max_work must be a finite number > 0 (got 0)");
  // At the entry point: the result carries the message.
  testing::TapeBuilder b(1);
  b.output(b.op(Op::kSin, b.var(0)), "f");
  const Tape tape = b.take();
  o = ExtremumOptions();
  o.corners = -1;
  const std::vector<Interval> box = {{0, 1}};
  const ExtremumResult r = findExtremum(tape, 0, Sense::kMaximise, box, o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "ExtremumOptions.corners must be at least 0 (got -1)");
}

TEST(JiTargetOptions, IsValidNamesTheField) {
  std::string error;
  EXPECT_TRUE(JiTargetOptions{}.IsValid(&error));
  JiTargetOptions o;
  o.goal_tol = 1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "JiTargetOptions.goal_tol must lie in (0, 1) (got 1)");
  o = JiTargetOptions();
  o.horizon = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "JiTargetOptions.horizon must be a finite number > 0 (got -1)");
  o = JiTargetOptions();
  o.max_evals = 0;
  const UtilFn util = [](const double* q, double* grad) {
    if (grad) grad[0] = 1;
    return q[0];
  };
  const std::vector<double> lo = {0}, hi = {1}, start = {0.5};
  const JiTarget t = findJiTarget(util, lo, hi, start, {}, o);
  EXPECT_FALSE(t.ok);
  EXPECT_EQ(t.message, "JiTargetOptions.max_evals must be at least 1 (got 0)");
}

}  // namespace
}  // namespace lc::runtime
