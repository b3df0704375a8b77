// The four verdicts (docs/semantics.md 3) on random small specs against dense sampling: an
// outside cell has no satisfying sample, an inside (certified) cell no violating one, and a
// mixed cell's two witnesses are real points of the cell, re-evaluated here, one on each side.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ir/units.h"
#include "runtime/cells/containment.h"
#include "runtime/cells/lattice.h"
#include "runtime/eval/formula_eval.h"
#include "tests/runtime/spec_fixtures.h"

namespace lc::runtime {
namespace {

using testing::addLiteral;
using testing::addNode;
using testing::TapeBuilder;

// A random task over two joints: two or three literals (half-planes a q1 + b q2 - c and discs
// (q1 - a)^2 + (q2 - b)^2 - r^2, in radians), joined by and, or, or an and under an or.
CompiledSpec randomSpec(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-2.5, 2.5), r(0.4, 1.8);
  TapeBuilder b(2);
  const int literals = 2 + static_cast<int>((*rng)() % 2);
  for (int l = 0; l < literals; ++l) {
    if ((*rng)() % 2) {
      const uint32_t s = b.op(Op::kAdd, b.op(Op::kMul, b.constant(u(*rng)), b.var(0)),
                              b.op(Op::kMul, b.constant(u(*rng)), b.var(1)));
      b.output(b.op(Op::kSub, s, b.constant(u(*rng))), "plane");
    } else {
      const uint32_t dx = b.op(Op::kSub, b.var(0), b.constant(u(*rng)));
      const uint32_t dy = b.op(Op::kSub, b.var(1), b.constant(u(*rng)));
      const double radius = r(*rng);
      const uint32_t d2 = b.op(Op::kAdd, b.op(Op::kSqr, dx), b.op(Op::kSqr, dy));
      b.output(b.op(Op::kSub, d2, b.constant(radius * radius)), "disc");
    }
  }
  CompiledSpec spec;
  spec.joints = {testing::joint("q1", -180, 180), testing::joint("q2", -180, 180)};
  std::vector<uint32_t> lits;
  for (int l = 0; l < literals; ++l) lits.push_back(addLiteral(&spec.task, l));
  switch ((*rng)() % 3) {
    case 0:
      spec.task.root = addNode(&spec.task, Formula::Kind::kAnd, lits);
      break;
    case 1:
      spec.task.root = addNode(&spec.task, Formula::Kind::kOr, lits);
      break;
    default: {
      const uint32_t last = lits.back();
      lits.pop_back();
      const uint32_t both = addNode(&spec.task, Formula::Kind::kAnd, lits);
      spec.task.root = addNode(&spec.task, Formula::Kind::kOr, {both, last});
    }
  }
  spec.tape = b.take();
  return spec;
}

bool inBox(std::span<const double> x, const std::vector<Interval>& box) {
  for (std::size_t j = 0; j < box.size(); ++j) {
    if (!(x[j] >= box[j].lo && x[j] <= box[j].hi)) return false;
  }
  return true;
}

struct Counts {
  int inside = 0, outside = 0, mixed = 0, unknown = 0;
};

// One random spec's cells in one mode, each checked against a 25 x 25 grid of its points.
void checkSpec(const CompiledSpec& spec, ContainmentMode mode, Counts* n) {
  ContainmentOptions o;
  o.mode = mode;
  o.split_depth = 4;
  ContainmentEngine engine(spec, o);
  FormulaEvaluator fe(spec.tape, spec.task);  // an evaluator of its own, for re-evaluation
  const Lattice lattice(spec.joints, 8, -kPi);
  std::vector<Interval> box(2);
  for (CellId c = 0; c < lattice.cellCount(); ++c) {
    lattice.box(c, box);
    const ContainmentVerdict v = engine.classify(spec.task, box);
    constexpr int kGrid = 25;
    bool holds = false, fails = false;
    for (int i = 0; i < kGrid; ++i) {
      for (int k = 0; k < kGrid; ++k) {
        const double q[2] = {box[0].lo + box[0].width() * i / (kGrid - 1),
                             box[1].lo + box[1].width() * k / (kGrid - 1)};
        const double phi = fe.phi(q);
        holds = holds || phi <= 0;
        fails = fails || phi > 0;
      }
    }
    switch (v.status) {
      case CellStatus::kInside:
        ++n->inside;
        if (mode == ContainmentMode::kCertified) EXPECT_FALSE(fails) << "cell " << c;
        break;
      case CellStatus::kOutside:
        ++n->outside;
        EXPECT_FALSE(holds) << "cell " << c;
        EXPECT_TRUE(engine.satisfyingPoint().empty()) << "cell " << c;
        break;
      case CellStatus::kMixed: {
        ++n->mixed;
        EXPECT_TRUE(v.violation_found);
        const std::span<const double> sat = engine.satisfyingPoint();
        const std::span<const double> bad = engine.largestPhiPoint();
        ASSERT_EQ(sat.size(), 2u) << "cell " << c;
        ASSERT_EQ(bad.size(), 2u) << "cell " << c;
        EXPECT_TRUE(inBox(sat, box) && inBox(bad, box)) << "cell " << c;
        EXPECT_LE(fe.phi(sat), 0) << "cell " << c;
        EXPECT_GT(fe.phi(bad), 0) << "cell " << c;
        break;
      }
      case CellStatus::kUnknown:
        ++n->unknown;
        // A violation found is real; without one, the cell may still be inside.
        if (v.violation_found && !engine.largestPhiPoint().empty()) {
          EXPECT_GT(fe.phi(engine.largestPhiPoint()), 0) << "cell " << c;
        }
        break;
    }
    // Where the grid shows both kinds, the engine never claims a proof either way.
    if (holds && fails) {
      EXPECT_NE(v.status, CellStatus::kOutside) << "cell " << c;
      if (mode == ContainmentMode::kCertified) EXPECT_NE(v.status, CellStatus::kInside);
    }
  }
}

TEST(Verdicts, FourVerdictsAgreeWithDenseSamplingOnRandomSpecs) {
  std::mt19937 rng(20261224);
  for (ContainmentMode mode : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
    SCOPED_TRACE(mode == ContainmentMode::kFast ? "fast" : "certified");
    Counts n;
    for (int s = 0; s < 30; ++s) checkSpec(randomSpec(&rng), mode, &n);
    // The specs exercise every verdict that proves something.
    EXPECT_GT(n.inside, 100);
    EXPECT_GT(n.outside, 100);
    EXPECT_GT(n.mixed, 100);
  }
}

}  // namespace
}  // namespace lc::runtime
