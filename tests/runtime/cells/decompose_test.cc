// The decomposition stage: analytic counts, utility brackets against sampling, determinism
// for any thread count, the memory guard, cancellation (docs/semantics.md 3).
#include "runtime/cells/decompose.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include "ir/units.h"
#include "runtime/eval/tape_eval.h"
#include "tests/runtime/spec_fixtures.h"

namespace lc::runtime {
namespace {

// Planar 2R, unit links: |p| = 2 |cos(q2 / 2)|, so "|p| >= 2 cos(47.5 deg)" is exactly
// |q2| <= 95 deg, whatever q1. On the lattice -180 + k * 360 / n_d the inside cells are those
// whose q2 interval lies in [-95, 95] deg.
constexpr double kHalfAngle = 95;

uint64_t analyticInside(int n_d) {
  const double w = 360.0 / n_d;
  uint64_t q2_cells = 0;
  for (int k = 0; k < n_d; ++k) {
    const double lo = -180 + k * w, hi = lo + w;
    if (lo >= -kHalfAngle && hi <= kHalfAngle) ++q2_cells;
  }
  return q2_cells * static_cast<uint64_t>(n_d);  // every q1 cell
}

CompiledSpec reachSpec(int n_d, ContainmentMode m) {
  CompiledSpec spec = testing::planar2rSpec(2 * std::cos(radiansMulFirst(kHalfAngle / 2)), false);
  spec.grid.n_d = n_d;
  spec.grid.containment = m;
  return spec;
}

DecomposeOptions optionsFor(const CompiledSpec& spec) {
  DecomposeOptions o;
  o.containment.mode = spec.grid.containment;
  o.containment.split_depth = spec.grid.split_depth;
  o.certify_util = true;
  return o;
}

TEST(Decompose, PlanarReachCountMatchesHandCount) {
  for (int n_d : {12, 24, 36}) {
    for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
      const CompiledSpec spec = reachSpec(n_d, m);  // default split depth (8)
      CellTable table;
      DecomposeStats stats;
      RunControl control;
      ASSERT_TRUE(decompose(spec, optionsFor(spec), control, &table, &stats).ok());
      EXPECT_EQ(stats.in_limits, static_cast<uint64_t>(n_d) * n_d);
      EXPECT_EQ(stats.inside, analyticInside(n_d)) << "n_d " << n_d;
      EXPECT_EQ(stats.unknown, 0u) << "n_d " << n_d;
      EXPECT_EQ(stats.inside + stats.outside + stats.mixed + stats.unknown, stats.in_limits);
      EXPECT_EQ(stats.table_bytes_per_cell, 17.0);
    }
  }
}

// With too shallow a bisection the cells nearest the boundary (q2 in [60, 90] deg and
// [-90, -60] deg, margin 0.063 in |p|) stay unknown, and are reported so, with their gap.
// (They need two bisections: the affine enclosure of |p| over a 30 deg cell is too wide.)
TEST(Decompose, ShallowSplittingLeavesHonestUnknowns) {
  CompiledSpec spec = reachSpec(12, ContainmentMode::kCertified);
  spec.grid.split_depth = 1;
  CellTable table;
  DecomposeStats stats;
  RunControl control;
  ASSERT_TRUE(decompose(spec, optionsFor(spec), control, &table, &stats).ok());
  EXPECT_EQ(stats.unknown, 24u);
  EXPECT_EQ(stats.inside, analyticInside(12) - 24);
  EXPECT_GT(stats.containment_gap, 0);
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < table.lattice.cellCount(); ++c) {
    if (table.status[c] != CellStatus::kUnknown) continue;
    table.lattice.coords(c, x);
    EXPECT_TRUE(x[1] == 3 || x[1] == 8) << c;  // q2 cells [-90, -60] and [60, 90] deg
    EXPECT_TRUE(std::isnan(table.util_lo[c]));
  }
}

// util_lo / util_hi bracket util at every sampled point of every inside cell, within 1e-9
// (the optimiser's value at a bound-constrained optimum; see docs), and sit inside their
// interval certificate.
TEST(Decompose, UtilityBoundsBracketSamples) {
  CompiledSpec spec = testing::planar2rSpec(1.2, true);
  spec.grid.n_d = 16;
  CellTable table;
  DecomposeStats stats;
  RunControl control;
  ASSERT_TRUE(decompose(spec, optionsFor(spec), control, &table, &stats).ok());
  ASSERT_GT(stats.inside, 0u);
  ASSERT_GT(stats.outside, 0u);
  // Every inside cell has a certificate (an unsound one fails the stage: util_bounds_test.cc).
  EXPECT_TRUE(std::isfinite(stats.util_lo_gap));
  EXPECT_TRUE(std::isfinite(stats.util_hi_gap));
  EXPECT_EQ(stats.util_undecided, 0u);
  const Tape util = spec.tape.extract({spec.util_output});
  ValueEvaluator value(util);
  std::vector<Interval> box(2);
  constexpr double kTol = 1e-9;
  for (CellId c = 0; c < table.lattice.cellCount(); ++c) {
    if (!table.inside(c)) {
      EXPECT_TRUE(std::isnan(table.util_lo[c]));
      continue;
    }
    table.lattice.box(c, box);
    double lo = kInf, hi = -kInf;
    for (int i = 0; i <= 20; ++i) {
      for (int k = 0; k <= 20; ++k) {
        const double q[2] = {box[0].lo + box[0].width() * i / 20,
                             box[1].lo + box[1].width() * k / 20};
        double u = 0;
        value.eval(q, std::span<double>(&u, 1));
        lo = std::min(lo, u);
        hi = std::max(hi, u);
      }
    }
    EXPECT_LE(table.util_lo[c], lo + kTol) << c;
    EXPECT_GE(table.util_hi[c], hi - kTol) << c;
    EXPECT_LE(table.util_lo[c], table.util_hi[c]) << c;
  }
}

TEST(Decompose, IdenticalForAnyThreadCount) {
  CompiledSpec spec = testing::planar2rSpec(1.2, true);
  spec.grid.n_d = 40;
  for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
    spec.grid.containment = m;
    std::vector<CellTable> tables(3);
    for (int t = 1; t <= 3; ++t) {
      DecomposeStats stats;
      RunControl control;
      control.threads = t;
      ASSERT_TRUE(decompose(spec, optionsFor(spec), control, &tables[t - 1], &stats).ok());
    }
    for (int t = 1; t < 3; ++t) {
      EXPECT_EQ(tables[0].status, tables[t].status);
      const std::size_t bytes = tables[0].util_lo.size() * sizeof(double);
      ASSERT_EQ(tables[t].util_lo.size(), tables[0].util_lo.size());
      EXPECT_EQ(std::memcmp(tables[0].util_lo.data(), tables[t].util_lo.data(), bytes), 0);
      EXPECT_EQ(std::memcmp(tables[0].util_hi.data(), tables[t].util_hi.data(), bytes), 0);
    }
  }
}

// The paper's Puma 560 (five task joints, limits of specs/robots/puma560.yaml) at n_d = 20:
// 16 x 14 x 14 x 15 x 10 = 470,400 cells (docs/semantics.md 3). Counting only: cheap.
TEST(Decompose, PumaCellCountAtTwenty) {
  CompiledSpec spec;
  spec.joints = {testing::joint("waist", -160, 160), testing::joint("shoulder", -225, 45),
                 testing::joint("elbow", -45, 225), testing::joint("wrist1", -110, 170),
                 testing::joint("wrist2", -100, 100)};
  spec.grid.n_d = 20;
  const DecomposeEstimate e = estimateDecomposition(spec, 2);
  EXPECT_EQ(e.cells, 470400u);
  EXPECT_EQ(e.table_bytes, 470400u * kCellTableBytesPerCell);
}

TEST(Decompose, MemoryGuardRefusesWithFigures) {
  CompiledSpec spec = reachSpec(20000, ContainmentMode::kFast);  // 4e8 cells, 6.8 GB
  DecomposeOptions o = optionsFor(spec);
  o.max_memory_bytes = 1ull << 30;
  CellTable table;
  DecomposeStats stats;
  RunControl control;
  StageResult r = decompose(spec, o, control, &table, &stats);
  EXPECT_EQ(r.status, StageStatus::kOutOfMemoryBudget);
  EXPECT_NE(r.message.find("400000000 cells"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("1.0 GiB"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("6.3 GiB"), std::string::npos) << r.message;
  EXPECT_TRUE(table.status.empty());
  // More cells than a 32-bit cell id addresses, whatever the budget.
  spec.grid.n_d = 100000;
  o.max_memory_bytes = UINT64_MAX;
  r = decompose(spec, o, control, &table, &stats);
  EXPECT_EQ(r.status, StageStatus::kOutOfMemoryBudget);
  EXPECT_NE(r.message.find("10000000000 cells"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("100000 x 100000"), std::string::npos) << r.message;
}

// One n_d per joint (docs/semantics.md 3): the hand count with joint 1 cut into n1 cells and
// joint 2 into n2, each q2 cell of its own width inside iff it lies in +-95 deg; and a grid
// that does not describe a lattice is refused before anything runs.
TEST(Decompose, PerJointNdCountsByHand) {
  for (const auto& [n1, n2] : {std::pair{4, 6}, std::pair{12, 24}, std::pair{36, 8}}) {
    CompiledSpec spec = reachSpec(0, ContainmentMode::kCertified);
    spec.grid.n_d_joints = {n1, n2};
    CellTable table;
    DecomposeStats stats;
    RunControl control;
    ASSERT_TRUE(decompose(spec, optionsFor(spec), control, &table, &stats).ok());
    EXPECT_EQ(stats.in_limits, static_cast<uint64_t>(n1) * n2);
    // analyticInside(n) = (q2 cells inside at n) * n.
    EXPECT_EQ(stats.inside, analyticInside(n2) / n2 * n1) << n1 << " x " << n2;
    EXPECT_EQ(table.lattice.axis(0).n_d, n1);
    EXPECT_EQ(table.lattice.axis(1).n_d, n2);
  }
  // By hand for [4, 6]: 60 deg q2 cells, [-60, 0] and [0, 60] in +-95: 4 x 2 = 8 of 24.
  EXPECT_EQ(analyticInside(6) / 6 * 4, 8u);
  CompiledSpec bad = reachSpec(0, ContainmentMode::kCertified);
  CellTable table;
  DecomposeStats stats;
  RunControl control;
  bad.grid.n_d_joints = {12, 12, 12};
  StageResult r = decompose(bad, optionsFor(bad), control, &table, &stats);
  EXPECT_EQ(r.status, StageStatus::kError);
  EXPECT_EQ(r.message, "n_d = [12, 12, 12] gives 3 values for 2 task joints");
  bad.grid.n_d_joints = {12, 0};
  r = decompose(bad, optionsFor(bad), control, &table, &stats);
  EXPECT_EQ(r.message, "every n_d must be at least 1 (n_d = [12, 0])");
  bad.grid.n_d_joints.clear();  // n_d = 0 without a list
  r = decompose(bad, optionsFor(bad), control, &table, &stats);
  EXPECT_EQ(r.message, "n_d must be at least 1 (got 0)");
  EXPECT_TRUE(table.status.empty());
}

TEST(Decompose, StopRequestLeavesNothing) {
  const CompiledSpec spec = reachSpec(24, ContainmentMode::kCertified);
  std::atomic<bool> cancel{true};
  RunControl control;
  control.cancel = &cancel;
  CellTable table;
  DecomposeStats stats;
  StageResult r = decompose(spec, optionsFor(spec), control, &table, &stats);
  EXPECT_EQ(r.status, StageStatus::kCancelled);
  EXPECT_TRUE(table.status.empty());
  EXPECT_TRUE(table.util_lo.empty());
  RunControl timed;
  timed.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  r = decompose(spec, optionsFor(spec), timed, &table, &stats);
  EXPECT_EQ(r.status, StageStatus::kTimeLimit);
  EXPECT_TRUE(table.status.empty());
}

// docs/semantics.md 3 (revised): in certified mode util_lo is a proven lower bound of the cell's
// minimum, so L_lo is a guarantee; fast mode exports the optimiser's values. The task is an
// `or` ((q1 <= 1.5) or (q2 <= 1.5)); util = 0.6 + 0.2 sin(q1) cos(q2) minus a narrow dip of
// depth 0.3 around (0.3, 0.2) rad (radius about 0.007 rad: between the sample points, and
// flat where they are, so a local optimiser misses it while the interval certificate cannot).
// Every inside cell is sampled on a 41 x 41 grid plus the dip's centre when it lies in the
// cell: the smallest sample must be >= util_lo - goal_tol (util_lo may be the optimiser's
// value only where the certificate proves it within goal_tol).
CompiledSpec dipSpec() {
  testing::TapeBuilder b(2);
  const uint32_t q1 = b.var(0), q2 = b.var(1);
  const uint32_t wave =
      b.op(Op::kMul, b.constant(0.2), b.op(Op::kMul, b.op(Op::kSin, q1), b.op(Op::kCos, q2)));
  const uint32_t r2 = b.op(Op::kAdd, b.op(Op::kSqr, b.op(Op::kSub, q1, b.constant(0.3))),
                           b.op(Op::kSqr, b.op(Op::kSub, q2, b.constant(0.2))));
  const uint32_t dip =
      b.op(Op::kMul, b.constant(0.3), b.op(Op::kExp, b.op(Op::kMul, b.constant(-20000), r2)));
  b.output(b.op(Op::kSub, b.op(Op::kAdd, b.constant(0.6), wave), dip), "util");
  b.output(b.op(Op::kSub, q1, b.constant(1.5)), "q1_low");
  b.output(b.op(Op::kSub, q2, b.constant(1.5)), "q2_low");
  CompiledSpec spec;
  spec.name = "dip_test";
  spec.joints = {testing::joint("q1", -180, 180), testing::joint("q2", -180, 180)};
  spec.util_output = 0;
  const uint32_t a = testing::addLiteral(&spec.task, 1), c = testing::addLiteral(&spec.task, 2);
  spec.task.root = testing::addNode(&spec.task, Formula::Kind::kOr, {a, c});
  spec.tape = b.take();
  spec.grid.n_d = 12;
  return spec;
}

TEST(Decompose, CertifiedUtilLoIsAProvenLowerBound) {
  const CompiledSpec spec = dipSpec();
  const Tape util = spec.tape.extract({spec.util_output});
  ValueEvaluator value(util);
  const double dip_q[2] = {0.3, 0.2};
  for (ContainmentMode m : {ContainmentMode::kCertified, ContainmentMode::kFast}) {
    SCOPED_TRACE(m == ContainmentMode::kFast ? "fast" : "certified");
    DecomposeOptions options;
    options.containment.mode = m;
    options.certify_util = m == ContainmentMode::kCertified;
    CellTable table;
    DecomposeStats stats;
    ASSERT_TRUE(decompose(spec, options, RunControl{}, &table, &stats).ok());
    ASSERT_GT(stats.inside, 100u);
    std::vector<Interval> box(2);
    int dip_cells = 0;
    double dip_util_lo = 0;
    for (CellId c = 0; c < table.lattice.cellCount(); ++c) {
      if (!table.inside(c)) continue;
      table.lattice.box(c, box);
      double lo = kInf;
      auto sample = [&](double x, double y) {
        const double q[2] = {x, y};
        double u = 0;
        value.eval(q, std::span<double>(&u, 1));
        lo = std::min(lo, u);
      };
      for (int i = 0; i <= 40; ++i) {
        for (int k = 0; k <= 40; ++k) {
          sample(box[0].lo + box[0].width() * i / 40, box[1].lo + box[1].width() * k / 40);
        }
      }
      if (box[0].contains(dip_q[0]) && box[1].contains(dip_q[1])) {
        sample(dip_q[0], dip_q[1]);
        ++dip_cells;
        dip_util_lo = table.util_lo[c];
      }
      if (m == ContainmentMode::kCertified) {
        EXPECT_GE(lo, table.util_lo[c] - spec.goal_tol) << "cell " << c;
      }
      EXPECT_LE(table.util_lo[c], table.util_hi[c]) << c;
    }
    ASSERT_EQ(dip_cells, 1);
    if (m == ContainmentMode::kCertified) {
      EXPECT_LE(dip_util_lo, 0.6 + 0.2 * std::sin(0.3) * std::cos(0.2) - 0.3 + 1e-12);
      EXPECT_GT(stats.util_lo_from_bound, 0u);
    } else {
      // Fast mode reports the optimiser's value: here above the dip's minimum (not proved).
      EXPECT_GT(dip_util_lo, 0.6 + 0.2 * std::sin(0.3) * std::cos(0.2) - 0.3 + 0.1);
    }
  }
}

// Option validation at the stage entry: a StageResult error naming the field.
TEST(Decompose, InvalidOptionsAreAnErrorNamingTheField) {
  DecomposeOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.containment.split_depth = 40;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "DecomposeOptions.containment.split_depth must be from 0 to 30 (got 40)");
  const CompiledSpec spec = reachSpec(12, ContainmentMode::kCertified);
  CellTable table;
  DecomposeStats stats;
  const StageResult r = decompose(spec, o, RunControl{}, &table, &stats);
  EXPECT_EQ(r.status, StageStatus::kError);
  EXPECT_EQ(r.message, "decomposition: " + error);
  EXPECT_TRUE(table.status.empty());
  o = DecomposeOptions();
  o.max_memory_bytes = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "DecomposeOptions.max_memory_bytes must be at least 1 (got 0)");
}

}  // namespace
}  // namespace lc::runtime
