// The utility certificate (docs/semantics.md 3): on tapes with kinks (the max of
// an `or`, min/max, abs) and jumps (if-then-else), every value sampled in a box lies within
// the certified [lo_bound, hi_bound], the optimiser's values lie inside it too, and a bound
// that excludes an attained value is reported as unsound, never clamped to a gap of 0.
#include "runtime/cells/util_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ir/units.h"
#include "runtime/eval/tape_eval.h"
#include "tests/runtime/tape_builder.h"

namespace lc::runtime {
namespace {

using testing::TapeBuilder;

struct NamedTape {
  std::string name;
  Tape tape;
};

/// Two-variable utilities with kinks and jumps, each the tape's output 0.
std::vector<NamedTape> kinkyTapes() {
  std::vector<NamedTape> out;
  {  // an `or` task's utility: the max of its disjuncts' (two distance-like terms)
    TapeBuilder b(2);
    const uint32_t q1 = b.var(0), q2 = b.var(1);
    const uint32_t d1 = b.op(
        Op::kSqrt,
        b.op(Op::kAdd, b.op(Op::kSqr, b.op(Op::kSub, q1, b.constant(0.3))), b.op(Op::kSqr, q2)));
    const uint32_t d2 = b.op(Op::kAbs, b.op(Op::kSub, b.op(Op::kSin, q1), b.op(Op::kCos, q2)));
    b.output(b.op(Op::kMax, b.op(Op::kSub, b.constant(1), d1), b.op(Op::kSub, b.constant(0.8), d2)),
             "util");
    out.push_back({"or_max", b.take()});
  }
  {  // min of max with abs: kinks along several curves
    TapeBuilder b(2);
    const uint32_t q1 = b.var(0), q2 = b.var(1);
    const uint32_t a = b.op(Op::kAbs, b.op(Op::kSub, q1, q2));
    const uint32_t m = b.op(Op::kMax, b.op(Op::kMul, q1, q2), b.op(Op::kNeg, a));
    b.output(b.op(Op::kMin, m, b.op(Op::kCos, b.op(Op::kAdd, q1, q2))), "util");
    out.push_back({"min_max_abs", b.take()});
  }
  {  // if q1 <= q2 then sin(2 q1) else 0.5 + q1 * q2: a jump across q1 = q2
    TapeBuilder b(2);
    const uint32_t q1 = b.var(0), q2 = b.var(1);
    const uint32_t cond = b.op(Op::kSub, q1, q2);
    const uint32_t then_v = b.op(Op::kSin, b.op(Op::kMul, b.constant(2), q1));
    const uint32_t else_v = b.op(Op::kAdd, b.constant(0.5), b.op(Op::kMul, q1, q2));
    b.output(b.op(Op::kSelect, cond, then_v, else_v), "util");
    out.push_back({"if_then_else", b.take()});
  }
  {  // planar 2R reach |p| / 2 (a smooth reference)
    TapeBuilder b(2);
    const uint32_t q1 = b.var(0), q2 = b.var(1);
    const uint32_t q12 = b.op(Op::kAdd, q1, q2);
    const uint32_t x = b.op(Op::kAdd, b.op(Op::kCos, q1), b.op(Op::kCos, q12));
    const uint32_t y = b.op(Op::kAdd, b.op(Op::kSin, q1), b.op(Op::kSin, q12));
    b.output(b.op(Op::kMul, b.constant(0.5),
                  b.op(Op::kSqrt, b.op(Op::kAdd, b.op(Op::kSqr, x), b.op(Op::kSqr, y)))),
             "util");
    out.push_back({"planar2r", b.take()});
  }
  return out;
}

double tolerance(double v) {
  return kCertificateUlps * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(v));
}

/// A 2-D box with centres in [-2.5, 2.5] and half-widths in [0.02, 0.6].
std::vector<Interval> randomBox(std::mt19937& rng) {
  std::uniform_real_distribution<double> centre(-2.5, 2.5), half(0.02, 0.6);
  std::vector<Interval> box(2);
  for (Interval& b : box) {
    const double c = centre(rng), h = half(rng);
    b = Interval(c - h, c + h);
  }
  return box;
}

TEST(UtilBounds, SampledValuesLieWithinTheCertificate) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> unit(0, 1);
  for (NamedTape& t : kinkyTapes()) {
    SCOPED_TRACE(t.name);
    UtilBounder bounder(t.tape, 0, UtilBoundsOptions{});
    ValueEvaluator value(t.tape);
    int kinked = 0;  // boxes where the optimiser's values did not meet the bounds: a real test
    for (int trial = 0; trial < 60; ++trial) {
      const std::vector<Interval> box = randomBox(rng);
      const UtilBounds u = bounder.bound(box);
      ASSERT_TRUE(std::isfinite(u.lo_bound) && std::isfinite(u.hi_bound)) << trial;
      EXPECT_LE(u.lo_bound, u.lo + tolerance(u.lo)) << trial;
      EXPECT_GE(u.hi_bound, u.hi - tolerance(u.hi)) << trial;
      double gap_lo = 0, gap_hi = 0;
      std::string why;
      EXPECT_TRUE(checkUtilCertificate(u, &gap_lo, &gap_hi, &why)) << why;
      if (gap_lo > 1e-9 || gap_hi > 1e-9) ++kinked;
      // A 25 x 25 grid (corners and edges included) and 200 random points.
      std::vector<std::vector<double>> points;
      for (int i = 0; i <= 24; ++i) {
        for (int k = 0; k <= 24; ++k) {
          points.push_back(
              {box[0].lo + box[0].width() * i / 24, box[1].lo + box[1].width() * k / 24});
        }
      }
      for (int i = 0; i < 200; ++i) {
        points.push_back(
            {box[0].lo + box[0].width() * unit(rng), box[1].lo + box[1].width() * unit(rng)});
      }
      for (const std::vector<double>& q : points) {
        double v = 0;
        value.eval(q, std::span<double>(&v, 1));
        ASSERT_GE(v, u.lo_bound - tolerance(v)) << trial << " at (" << q[0] << ", " << q[1] << ")";
        ASSERT_LE(v, u.hi_bound + tolerance(v)) << trial << " at (" << q[0] << ", " << q[1] << ")";
      }
    }
    EXPECT_GT(kinked, 0);  // the certificate is not trivially equal to the optimiser's values
  }
}

// boundMax (the time stage's progress bound) finds bound()'s maximum exactly, bit for bit, from
// a fresh bounder and from one that has bounded other boxes before (no state carried); its
// upper certificate, bisected for the maximum, is no looser than bound()'s (which takes the
// upper bounds of the pieces the minimum needed, UtilBounder::Impl::certify). With offsets it
// computes only what their questions need (runtime/time/'s progress literal).
TEST(UtilBounds, BoundMaxIsTheMaximumSideOfBound) {
  std::mt19937 rng(11);
  for (NamedTape& t : kinkyTapes()) {
    SCOPED_TRACE(t.name);
    UtilBounder both(t.tape, 0, UtilBoundsOptions{}), max_only(t.tape, 0, UtilBoundsOptions{});
    for (int trial = 0; trial < 40; ++trial) {
      const std::vector<Interval> box = randomBox(rng);
      const UtilBounds both_sides = both.bound(box);
      const UtilBounds u = max_only.boundMax(box);
      EXPECT_EQ(u.hi, both_sides.hi) << trial;
      EXPECT_LE(u.hi_bound, both_sides.hi_bound) << trial;
      EXPECT_GE(u.hi_bound, u.hi - tolerance(u.hi)) << trial;
      const UtilBounds m = max_only.boundMax(box);  // again, after other boxes: the same
      EXPECT_EQ(m.hi, u.hi) << trial;
      EXPECT_EQ(m.hi_bound, u.hi_bound) << trial;
      EXPECT_TRUE(std::isnan(m.lo)) << trial;
      EXPECT_EQ(m.lo_bound, -kInf) << trial;
      // Offsets: no certificate when every question hi_bound + a <= 0 is answered no by hi.
      const std::vector<double> closed = {-u.hi + 0.125, -u.hi + 0.5};
      const UtilBounds none = max_only.boundMax(box, closed);
      EXPECT_EQ(none.hi, u.hi) << trial;
      EXPECT_EQ(none.hi_bound, kInf) << trial;
      // The question at the maximum found: open, and no piece refined for the maximum is at
      // most hi (those stop at hi + 1e-3), so nothing is pruned: the same bound.
      const std::vector<double> at_hi = {-u.hi};
      EXPECT_EQ(max_only.boundMax(box, at_hi).hi_bound, u.hi_bound) << trial;
      // A question the certificate answers yes: still answered yes, by a sound bound no looser.
      const std::vector<double> yes = {-u.hi_bound};
      if (u.hi + yes[0] <= 0) {
        const UtilBounds y = max_only.boundMax(box, yes);
        EXPECT_LE(y.hi_bound + yes[0], 0) << trial;
        EXPECT_LE(y.hi_bound, u.hi_bound) << trial;
        EXPECT_GE(y.hi_bound, u.hi - tolerance(u.hi)) << trial;
      }
    }
  }
}

// A bounder carries nothing from one box to the next (each thread's bounder walks its own
// cells, so anything carried would make results depend on the thread count): on boxes where
// the natural extension hits a domain error (sqrt of an interval reaching below 0) among clean
// ones, a used bounder gives exactly what a fresh one gives.
TEST(UtilBounds, NoStateCarriedBetweenBoxes) {
  TapeBuilder b(2);
  const uint32_t q1 = b.var(0), q2 = b.var(1);
  // sqrt(q1 - 0.2 * q2^2 + 0.1): undefined where q1 < 0.2 q2^2 - 0.1.
  const uint32_t r = b.op(Op::kSub, q1, b.op(Op::kMul, b.constant(0.2), b.op(Op::kSqr, q2)));
  b.output(b.op(Op::kAdd, b.op(Op::kSqrt, b.op(Op::kAdd, r, b.constant(0.1))), b.op(Op::kSin, q2)),
           "util");
  NamedTape domain{"sqrt_domain", b.take()};
  std::vector<NamedTape> tapes = kinkyTapes();
  tapes.push_back(std::move(domain));
  std::mt19937 rng(5);
  for (NamedTape& t : tapes) {
    SCOPED_TRACE(t.name);
    UtilBounder used(t.tape, 0, UtilBoundsOptions{});
    for (int trial = 0; trial < 60; ++trial) {
      const std::vector<Interval> box = randomBox(rng);
      // First a tiny box where everything is defined and the cell's own enclosure decides.
      const std::vector<Interval> tiny = {Interval(1.0, 1.0001), Interval(0.5, 0.5001)};
      used.bound(tiny);
      UtilBounder fresh(t.tape, 0, UtilBoundsOptions{});
      const UtilBounds a = used.bound(box), f = fresh.bound(box);
      auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
      EXPECT_TRUE(same(a.lo_bound, f.lo_bound)) << trial << ": " << a.lo_bound << " " << f.lo_bound;
      EXPECT_TRUE(same(a.hi_bound, f.hi_bound)) << trial << ": " << a.hi_bound << " " << f.hi_bound;
      EXPECT_TRUE(same(a.hi, f.hi)) << trial;
      EXPECT_TRUE(same(a.lo, f.lo)) << trial;
    }
  }
}

TEST(UtilBounds, CertificateCheckReportsUnsoundBounds) {
  UtilBounds u;
  u.lo = 0.5;
  u.hi = 0.7;
  u.lo_bound = 0.4;
  u.hi_bound = 0.75;
  double gap_lo = -1, gap_hi = -1;
  std::string why;
  ASSERT_TRUE(checkUtilCertificate(u, &gap_lo, &gap_hi, &why));
  EXPECT_NEAR(gap_lo, 0.1, 1e-15);
  EXPECT_NEAR(gap_hi, 0.05, 1e-15);
  // Past a tight bound by a rounding error (a few ulps): a gap of 0, not an error.
  u.lo_bound = std::nextafter(std::nextafter(0.5, 1.0), 1.0);
  u.hi_bound = std::nextafter(0.7, 0.0);
  ASSERT_TRUE(checkUtilCertificate(u, &gap_lo, &gap_hi, &why));
  EXPECT_EQ(gap_lo, 0);
  EXPECT_EQ(gap_hi, 0);
  // Past it by more than the tolerance: unsound, both numbers named.
  u.lo_bound = 0.5 + 1e-9;
  EXPECT_FALSE(checkUtilCertificate(u, &gap_lo, &gap_hi, &why));
  EXPECT_NE(why.find("lower bound 0.50000000099999997"), std::string::npos) << why;
  EXPECT_NE(why.find("util 0.5 "), std::string::npos) << why;
  u.lo_bound = 0.4;
  u.hi_bound = 0.7 - 1e-9;
  why.clear();
  EXPECT_FALSE(checkUtilCertificate(u, &gap_lo, &gap_hi, &why));
  EXPECT_NE(why.find("upper bound"), std::string::npos) << why;
  // No certificate: an infinite gap.
  u.lo_bound = -kInf;
  u.hi_bound = kInf;
  ASSERT_TRUE(checkUtilCertificate(u, &gap_lo, &gap_hi, &why));
  EXPECT_EQ(gap_lo, kInf);
  EXPECT_EQ(gap_hi, kInf);
}

TEST(UtilBoundsOptions, IsValidNamesTheField) {
  std::string error;
  EXPECT_TRUE(UtilBoundsOptions{}.IsValid(&error));
  UtilBoundsOptions o;
  o.starts = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "UtilBoundsOptions.starts must be at least 1 (got 0)");
  o = UtilBoundsOptions();
  o.certify_depth = 31;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "UtilBoundsOptions.certify_depth must be from 0 to 30 (got 31)");
  o = UtilBoundsOptions();
  o.interior = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "UtilBoundsOptions.interior must be at least 0 (got -1)");
  o = UtilBoundsOptions();
  o.max_evals = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "UtilBoundsOptions.max_evals must be at least 1 (got 0)");
}

}  // namespace
}  // namespace lc::runtime
