// Cell containment (docs/semantics.md 3): interval proofs, NLopt counterexamples, bisection of
// disjunctions, domain errors, and soundness against dense sampling.
#include "runtime/cells/containment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "ir/units.h"
#include "runtime/cells/lattice.h"
#include "runtime/eval/formula_eval.h"
#include "runtime/optim/box_optimizer.h"
#include "tests/runtime/spec_fixtures.h"

namespace lc::runtime {
namespace {

using testing::addLiteral;
using testing::addNode;
using testing::TapeBuilder;

ContainmentOptions mode(ContainmentMode m, int depth = 4) {
  ContainmentOptions o;
  o.mode = m;
  o.split_depth = depth;
  return o;
}

// h(q) = q1 + q2 - 0.5 <= 0: a half-plane; the natural extension is exact.
CompiledSpec halfPlaneSpec() {
  TapeBuilder b(2);
  b.output(b.op(Op::kSub, b.op(Op::kAdd, b.var(0), b.var(1)), b.constant(0.5)), "h");
  CompiledSpec spec;
  spec.joints = {testing::joint("q1", -180, 180), testing::joint("q2", -180, 180)};
  spec.task.root = addLiteral(&spec.task, 0);
  spec.tape = b.take();
  return spec;
}

TEST(Containment, CertifiesAndRefutesHalfPlane) {
  const CompiledSpec spec = halfPlaneSpec();
  for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
    ContainmentEngine engine(spec, mode(m));
    const std::vector<Interval> in = {{0, 0.2}, {0, 0.2}};
    const std::vector<Interval> straddle = {{0.2, 0.4}, {0.2, 0.4}};
    const std::vector<Interval> out = {{0.6, 0.8}, {0.6, 0.8}};
    EXPECT_EQ(engine.classify(spec.task, in).status, CellStatus::kInside);
    // The line crosses this cell: a point on each side was found (the verdict's witnesses).
    const ContainmentVerdict s = engine.classify(spec.task, straddle);
    EXPECT_EQ(s.status, CellStatus::kMixed);
    EXPECT_TRUE(s.violation_found);
    EXPECT_GT(s.phi_found, 0);  // the counterexample behind the verdict
    ASSERT_EQ(engine.satisfyingPoint().size(), 2u);
    ASSERT_EQ(engine.largestPhiPoint().size(), 2u);
    EXPECT_LE(engine.satisfyingPoint()[0] + engine.satisfyingPoint()[1] - 0.5, 0);
    EXPECT_GT(engine.largestPhiPoint()[0] + engine.largestPhiPoint()[1] - 0.5, 0);
    // Here h >= 0.7 on the whole cell, which the interval bound proves.
    EXPECT_EQ(engine.classify(spec.task, out).status, CellStatus::kOutside);
    EXPECT_TRUE(engine.satisfyingPoint().empty());
  }
}

// q1 <= 10 deg or q1 >= 5 deg over q1 in [0, 30] deg: neither disjunct holds on the whole
// cell, but each holds on a piece of it, so certified mode must split (docs/semantics.md 3).
CompiledSpec overlapSpec() {
  TapeBuilder b(1);
  const uint32_t q = b.var(0);
  b.output(b.op(Op::kSub, q, b.constant(radiansMulFirst(10))), "a");
  b.output(b.op(Op::kSub, b.constant(radiansMulFirst(5)), q), "b");
  CompiledSpec spec;
  spec.joints = {testing::joint("q1", -180, 180)};
  const uint32_t a = addLiteral(&spec.task, 0);
  const uint32_t c = addLiteral(&spec.task, 1);
  spec.task.root = addNode(&spec.task, Formula::Kind::kOr, {a, c});
  spec.tape = b.take();
  return spec;
}

TEST(Containment, DisjunctionIsRefinedBySplitting) {
  const CompiledSpec spec = overlapSpec();
  const std::vector<Interval> cell = {{0, radiansMulFirst(30)}};
  ContainmentEngine deep(spec, mode(ContainmentMode::kCertified, 4));
  const ContainmentVerdict v = deep.classify(spec.task, cell);
  EXPECT_EQ(v.status, CellStatus::kInside);
  EXPECT_LE(v.phi_upper, 0);
  EXPECT_GT(v.boxes, 1);
  // Without splitting nothing proves it, and no point violates it: unknown, with the gap.
  ContainmentEngine flat(spec, mode(ContainmentMode::kCertified, 0));
  const ContainmentVerdict u = flat.classify(spec.task, cell);
  EXPECT_EQ(u.status, CellStatus::kUnknown);
  EXPECT_GT(u.phi_upper, 0);
  EXPECT_LE(u.phi_found, 0);
  ContainmentEngine fast(spec, mode(ContainmentMode::kFast));
  EXPECT_EQ(fast.classify(spec.task, cell).status, CellStatus::kInside);
  // [30, 60] deg lies in "q1 >= 5 deg" entirely: proved without splitting.
  EXPECT_EQ(
      deep.classify(spec.task, std::vector<Interval>{{radiansMulFirst(30), radiansMulFirst(60)}})
          .status,
      CellStatus::kInside);
}

// h = -sqrt((q1 - 0.3)^2 - 1e-12) - 1: holds wherever defined, undefined for |q1 - 0.3| < 1e-6.
// The interval evaluation reports the domain error; certified mode must never say inside.
TEST(Containment, DomainErrorNeverProvesInside) {
  TapeBuilder b(1);
  const uint32_t d = b.op(Op::kSub, b.var(0), b.constant(0.3));
  const uint32_t s = b.op(Op::kSqrt, b.op(Op::kSub, b.op(Op::kSqr, d), b.constant(1e-12)));
  b.output(b.op(Op::kSub, b.op(Op::kNeg, s), b.constant(1)), "h");
  CompiledSpec spec;
  spec.joints = {testing::joint("q1", -180, 180)};
  spec.task.root = addLiteral(&spec.task, 0);
  spec.tape = b.take();
  ContainmentEngine engine(spec, mode(ContainmentMode::kCertified, 6));
  const ContainmentVerdict v = engine.classify(spec.task, std::vector<Interval>{{0.0, 0.5}});
  EXPECT_NE(v.status, CellStatus::kInside);
  // Away from the hole the same literal is proved.
  EXPECT_EQ(engine.classify(spec.task, std::vector<Interval>{{0.5, 0.7}}).status,
            CellStatus::kInside);
}

// Verdicts depend only on the box: the same answer from a used engine and a fresh one.
TEST(Containment, VerdictIndependentOfHistory) {
  const CompiledSpec spec = testing::planar2rSpec(2 * std::cos(radiansMulFirst(47.5)), true);
  const Lattice lattice(spec.joints, 16, -kPi);
  for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
    ContainmentEngine used(spec, mode(m));
    std::vector<Interval> box(2);
    for (CellId c = 0; c < lattice.cellCount(); ++c) {
      lattice.box(c, box);
      used.classify(spec.task, box);
    }
    for (CellId c = 0; c < lattice.cellCount(); c += 7) {
      lattice.box(c, box);
      ContainmentEngine fresh(spec, mode(m));
      const ContainmentVerdict a = used.classify(spec.task, box);
      const ContainmentVerdict b = fresh.classify(spec.task, box);
      EXPECT_EQ(a.status, b.status) << c;
      EXPECT_EQ(std::memcmp(&a.phi_found, &b.phi_found, sizeof(double)), 0) << c;
      EXPECT_EQ(std::memcmp(&a.phi_upper, &b.phi_upper, sizeof(double)), 0) << c;
    }
  }
}

// Property: no sampled point of a cell called inside violates the task (certified: exactly,
// phi <= 0 at every sample; fast: the same within 1e-9, its verdicts being evidence only).
// Every cell where sampling finds a violation is outside or unknown.
TEST(Containment, InsideCellsHoldAtEverySample) {
  const CompiledSpec spec = testing::planar2rSpec(1.2, true);
  FormulaEvaluator fe(spec.tape, spec.task);
  for (int n_d : {12, 20}) {
    const Lattice lattice(spec.joints, n_d, -kPi);
    for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
      ContainmentEngine engine(spec, mode(m));
      const double tol = m == ContainmentMode::kCertified ? 0.0 : 1e-9;
      int inside = 0, outside = 0;
      std::vector<Interval> box(2);
      for (CellId c = 0; c < lattice.cellCount(); ++c) {
        lattice.box(c, box);
        const ContainmentVerdict v = engine.classify(spec.task, box);
        inside += v.status == CellStatus::kInside;
        outside += v.status == CellStatus::kOutside;
        constexpr int kGrid = 21;
        double worst = -kInf;
        for (int i = 0; i < kGrid; ++i) {
          for (int k = 0; k < kGrid; ++k) {
            const double q[2] = {box[0].lo + box[0].width() * i / (kGrid - 1),
                                 box[1].lo + box[1].width() * k / (kGrid - 1)};
            worst = std::max(worst, fe.phi(q));
          }
        }
        if (v.status == CellStatus::kInside) {
          EXPECT_LE(worst, tol) << "cell " << c << " n_d " << n_d;
        }
        if (worst > 0) {
          EXPECT_NE(v.status, CellStatus::kInside) << c;
        }
      }
      EXPECT_GT(inside, 0);
      EXPECT_GT(outside, 0);
      RecordProperty(
          "n_d" + std::to_string(n_d) + (m == ContainmentMode::kFast ? "_fast" : "_cert"),
          std::to_string(inside) + " inside, " + std::to_string(outside) + " outside");
    }
  }
}

class Quadratic : public BoxFunction {
 public:
  // -(x - 0.3)^2 - (y + 0.2)^2, maximum 0 at (0.3, -0.2); NaN for x > 0.9.
  double eval(std::span<const double> x, std::span<double> g) override {
    if (x[0] > 0.9) return kNaN;
    if (!g.empty()) {
      g[0] = -2 * (x[0] - 0.3);
      g[1] = -2 * (x[1] + 0.2);
    }
    return -(x[0] - 0.3) * (x[0] - 0.3) - (x[1] + 0.2) * (x[1] + 0.2);
  }
};

TEST(BoxOptimizer, ConvergesInsideTheBoxAndReportsUndefinedPoints) {
  BoxOptimizer opt(2, BoxOptimizerOptions{});
  Quadratic f;
  const std::vector<Interval> box = {{0, 0.8}, {-1, 1}};
  const std::vector<double> start = {0.8, 1.0};
  const BoxRunResult r = opt.run(f, Sense::kMaximise, box, start, 1.0);
  EXPECT_EQ(r.outcome, RunOutcome::kConverged) << r.nlopt_code;
  EXPECT_NEAR(r.best_x[0], 0.3, 1e-4);
  EXPECT_NEAR(r.best_x[1], -0.2, 1e-4);
  // Constrained optimum on the face x = 0.8 (box excludes the maximum).
  const std::vector<Interval> face = {{0.5, 0.8}, {-1, 1}};
  const BoxRunResult c = opt.run(f, Sense::kMaximise, face, start, 1.0);
  EXPECT_EQ(c.best_x[0], 0.5);
  // A box reaching the undefined part: the run stops there and says so.
  const std::vector<Interval> wide = {{0.85, 1.0}, {-1, 1}};
  const std::vector<double> s2 = {1.0, 0.0};
  const BoxRunResult n = opt.run(f, Sense::kMaximise, wide, s2, 1.0);
  EXPECT_TRUE(n.saw_nonfinite);
  EXPECT_EQ(n.outcome, RunOutcome::kStoppedEarly);
  // Early stop beyond stop_at.
  const BoxRunResult e = opt.run(f, Sense::kMaximise, box, start, -1.0);
  EXPECT_EQ(e.outcome, RunOutcome::kStoppedEarly);
  EXPECT_GT(e.best_value, -1.0);
}

// A bound or a point value that overflowed the double range is no proof either way (issue
// 16: certified mode read such a bound as a certificate). Literal 0: h = -1e308 * q1 / deg,
// which holds for q1 >= 0 but overflows to -inf past q1 = 1.8 deg (and +inf for q1 < -1.8
// deg); literal 1: h = 1000 - sqrt((1e300 cos q1)^2 + (1e300 sin q1)^2), which holds
// everywhere (|p| = 1e300) but whose square overflows at every point.
CompiledSpec overflowSpec(int literal) {
  TapeBuilder b(2);
  const uint32_t q1 = b.var(0);
  const uint32_t deg_q1 = b.op(Op::kMul, q1, b.constant(180 / kPi));
  b.output(b.op(Op::kNeg, b.op(Op::kMul, b.constant(1e308), deg_q1)), "big");
  const uint32_t x = b.op(Op::kMul, b.constant(1e300), b.op(Op::kCos, q1));
  const uint32_t y = b.op(Op::kMul, b.constant(1e300), b.op(Op::kSin, q1));
  const uint32_t norm = b.op(Op::kSqrt, b.op(Op::kAdd, b.op(Op::kSqr, x), b.op(Op::kSqr, y)));
  b.output(b.op(Op::kSub, b.constant(1000), norm), "huge_reach");
  CompiledSpec spec;
  spec.joints = {testing::joint("q1", -180, 180), testing::joint("q2", -180, 180)};
  spec.task.root = addLiteral(&spec.task, static_cast<uint32_t>(literal));
  spec.tape = b.take();
  return spec;
}

TEST(Containment, OverflowIsNeverACertificate) {
  const std::vector<Interval> holds = {{0, radiansMulFirst(60)}, {0, radiansMulFirst(60)}};
  const std::vector<Interval> far = {{radiansMulFirst(60), radiansMulFirst(120)},
                                     {0, radiansMulFirst(60)}};
  const std::vector<Interval> violated = {{radiansMulFirst(-120), radiansMulFirst(-60)},
                                          {0, radiansMulFirst(60)}};
  for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
    SCOPED_TRACE(m == ContainmentMode::kFast ? "fast" : "certified");
    const CompiledSpec big = overflowSpec(0);
    ContainmentEngine engine(big, mode(m));
    // It holds on [0, 60] deg: called outside before (an overflowed value read as a violation).
    EXPECT_NE(engine.classify(big.task, holds).status, CellStatus::kOutside);
    // Every value overflows: undecided, neither inside (hi = -DBL_MAX) nor outside.
    EXPECT_EQ(engine.classify(big.task, far).status, CellStatus::kUnknown);
    EXPECT_EQ(engine.classify(big.task, violated).status, CellStatus::kUnknown);
    const CompiledSpec huge = overflowSpec(1);
    ContainmentEngine huge_engine(huge, mode(m));
    // Called inside before: the enclosure [1.3e154, inf] of |p| is "proof" of 1000 - |p| <= 0.
    EXPECT_EQ(huge_engine.classify(huge.task, holds).status, CellStatus::kUnknown);
  }
}

// Option validation: a bad value is an error naming the field, never clamped.
TEST(ContainmentOptions, IsValidNamesTheField) {
  std::string error;
  EXPECT_TRUE(ContainmentOptions{}.IsValid(&error));
  const auto bad = [](auto set) {
    ContainmentOptions o;
    set(o);
    std::string e;
    EXPECT_FALSE(o.IsValid(&e));
    return e;
  };
  EXPECT_EQ(bad([](ContainmentOptions& o) { o.split_depth = -1; }),
            "ContainmentOptions.split_depth must be from 0 to 30 (got -1)");
  EXPECT_EQ(bad([](ContainmentOptions& o) { o.split_depth = 31; }),
            "ContainmentOptions.split_depth must be from 0 to 30 (got 31)");
  EXPECT_EQ(bad([](ContainmentOptions& o) { o.nlopt_starts = 4; }),
            "ContainmentOptions.nlopt_starts must be from 0 (the mode's default) to 3 (got 4)");
  EXPECT_EQ(bad([](ContainmentOptions& o) { o.max_evals = 0; }),
            "ContainmentOptions.max_evals must be at least 1 (got 0)");
  EXPECT_EQ(bad([](ContainmentOptions& o) { o.mode = static_cast<ContainmentMode>(7); }),
            "ContainmentOptions.mode is neither fast nor certified (7)");
  ContainmentOptions edge;
  edge.split_depth = 30;
  edge.nlopt_starts = 3;
  edge.max_evals = 1;
  EXPECT_TRUE(edge.IsValid(&error)) << error;
}

}  // namespace
}  // namespace lc::runtime
