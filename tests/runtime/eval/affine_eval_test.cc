// Affine enclosures (runtime/affine_eval.h): sound against dense sampling on random boxes, and
// tighter than the natural extension where forward kinematics correlates its terms.
#include "runtime/eval/affine_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "runtime/eval/tape_eval.h"
#include "tests/runtime/spec_fixtures.h"

namespace lc::runtime {
namespace {

using testing::TapeBuilder;

// Every operation with an affine rule, and a few without (fallbacks), over two variables.
Tape mixedTape() {
  TapeBuilder b(2);
  const uint32_t x = b.var(0), y = b.var(1);
  const uint32_t s = b.op(Op::kAdd, b.op(Op::kSin, x), b.op(Op::kMul, b.op(Op::kCos, y), x));
  b.output(s, "sin_cos_mul");
  const uint32_t q = b.op(Op::kSqrt, b.op(Op::kAdd, b.op(Op::kSqr, s), b.constant(0.25)));
  b.output(q, "sqrt");
  b.output(b.op(Op::kDiv, b.op(Op::kExp, b.op(Op::kNeg, y)), b.constant(3.0)), "exp_div");
  b.output(b.op(Op::kMin, b.op(Op::kSub, x, y), b.op(Op::kMax, x, b.constant(0.1))), "min_max");
  b.output(b.op(Op::kAtan2, y, b.op(Op::kAdd, x, b.constant(2.0))), "atan2");
  return b.take();
}

TEST(AffineEvaluator, EnclosesEverySample) {
  const Tape tapes[] = {mixedTape(), testing::planar2rSpec(1.2, true).tape};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Tape& tape : tapes) {
    AffineEvaluator affine(tape);
    ValueEvaluator value(tape);
    std::vector<Interval> out(tape.outputs.size());
    std::vector<double> v(tape.outputs.size());
    for (int trial = 0; trial < 300; ++trial) {
      const double w = std::pow(10.0, -3 + 3.5 * u(rng));  // widths 1e-3 .. 3
      std::vector<Interval> box(2);
      for (auto& b : box) {
        const double lo = -3 + 6 * u(rng);
        b = Interval(lo, lo + w * u(rng));
      }
      affine.eval(box, out);
      for (int k = 0; k < 400; ++k) {
        const double q[2] = {box[0].lo + box[0].width() * (k < 4 ? (k & 1) : u(rng)),
                             box[1].lo + box[1].width() * (k < 4 ? (k >> 1) : u(rng))};
        value.eval(q, v);
        for (std::size_t o = 0; o < v.size(); ++o) {
          if (std::isnan(v[o])) continue;
          ASSERT_TRUE(out[o].lo <= v[o] && v[o] <= out[o].hi)
              << tape.output_names[o] << " = " << v[o] << " not in [" << out[o].lo << ", "
              << out[o].hi << "] (trial " << trial << ")";
        }
      }
    }
  }
}

// |p| of the planar 2R arm over a 10 deg cell: the natural extension loses the correlation
// of cos q1 and cos(q1 + q2); the affine form keeps it.
TEST(AffineEvaluator, TighterThanNaturalOnKinematics) {
  const Tape tape = testing::planar2rSpec(1.2, false).tape;
  AffineEvaluator affine(tape);
  IntervalEvaluator natural(tape);
  const std::vector<Interval> box = {{testing::deg(30), testing::deg(40)},
                                     {testing::deg(60), testing::deg(70)}};
  std::vector<Interval> a(tape.outputs.size()), n(tape.outputs.size());
  ASSERT_TRUE(affine.eval(box, a));
  ASSERT_TRUE(natural.eval(box, n));
  // util = |p| / 2 = |cos(q2 / 2)| in [cos 35 deg, cos 30 deg] = [0.8192, 0.8660].
  EXPECT_LE(a[0].lo, std::cos(testing::deg(35)));
  EXPECT_GE(a[0].hi, std::cos(testing::deg(30)));
  EXPECT_LT(a[0].width(), 0.5 * n[0].width());
}

// evalChanged (the bisection's incremental sweep) gives eval()'s enclosures bit for bit, for
// halves cut along either variable, nested two levels deep (a level's state survives the
// deeper level's saves), and with instructions that do not depend on the cut variable.
TEST(AffineEvaluator, IncrementalSweepIsTheFullSweep) {
  const Tape tapes[] = {mixedTape(), testing::planar2rSpec(1.2, true).tape};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Tape& tape : tapes) {
    AffineEvaluator incremental(tape), full(tape);
    ASSERT_TRUE(incremental.canEvalChanged());
    std::vector<Interval> a(tape.outputs.size()), b(tape.outputs.size());
    auto same = [&](const std::vector<Interval>& box, bool ok_inc) {
      const bool ok_full = full.eval(box, b);
      EXPECT_EQ(ok_inc, ok_full);
      for (std::size_t o = 0; o < a.size(); ++o) {
        EXPECT_EQ(a[o].lo, b[o].lo) << tape.output_names[o];
        EXPECT_EQ(a[o].hi, b[o].hi) << tape.output_names[o];
      }
    };
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Interval> box(tape.n_vars);
      for (auto& iv : box) {
        const double lo = -3 + 6 * u(rng);
        iv = Interval(lo, lo + 1.5 * u(rng));
      }
      if (!incremental.eval(box, a)) continue;  // only a sweep that passed is saved
      incremental.save(0);
      const uint32_t cut = static_cast<uint32_t>(trial % tape.n_vars);
      std::vector<Interval> left = box, right = box;
      left[cut].hi = right[cut].lo = box[cut].mid();
      const bool ok_left = incremental.evalChanged(left, 0, cut, a);
      same(left, ok_left);
      if (ok_left) {
        incremental.save(1);
        const uint32_t cut2 = (cut + 1) % tape.n_vars;
        std::vector<Interval> quarter = left;
        quarter[cut2].lo = left[cut2].mid();
        same(quarter, incremental.evalChanged(quarter, 1, cut2, a));
      }
      same(right, incremental.evalChanged(right, 0, cut, a));  // level 0 is still the whole box
    }
  }
}

}  // namespace
}  // namespace lc::runtime
