// The decomposition stage: analytic counts, utility brackets against sampling, determinism
// for any thread count, the memory guard, cancellation (docs/semantics.md 3).
#include "runtime/cells/decompose.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include "runtime/eval/tape_eval.h"
#include "tests/runtime/spec_fixtures.h"

namespace lc::runtime {
namespace {

using testing::deg;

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
  CompiledSpec spec = testing::planar2rSpec(2 * std::cos(deg(kHalfAngle / 2)), false);
  spec.grid.n_d = n_d;
  spec.grid.containment = m;
  return spec;
}

DecomposeOptions optionsFor(const CompiledSpec& spec) {
  DecomposeOptions o;
  o.mode = spec.grid.containment;
  o.split_depth = spec.grid.split_depth;
  o.certify_util = true;
  return o;
}

TEST(Decompose, PlanarReachCountMatchesHandCount) {
  for (int n_d : {12, 24, 36}) {
    for (ContainmentMode m : {ContainmentMode::kFast, ContainmentMode::kCertified}) {
      const CompiledSpec spec = reachSpec(n_d, m);  // default split depth 4
      CellTable table;
      DecomposeStats stats;
      RunControl control;
      ASSERT_TRUE(decompose(spec, optionsFor(spec), control, &table, &stats).ok());
      EXPECT_EQ(stats.in_limits, static_cast<uint64_t>(n_d) * n_d);
      EXPECT_EQ(stats.inside, analyticInside(n_d)) << "n_d " << n_d;
      EXPECT_EQ(stats.unknown, 0u) << "n_d " << n_d;
      EXPECT_EQ(stats.inside + stats.outside + stats.unknown, stats.in_limits);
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
  EXPECT_GE(stats.util_lo_gap, 0);
  EXPECT_GE(stats.util_hi_gap, 0);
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
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i <= 20; ++i) {
      for (int k = 0; k <= 20; ++k) {
        const double q[2] = {box[0].lo + box[0].width() * i / 20, box[1].lo + box[1].width() * k / 20};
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

}  // namespace
}  // namespace lc::runtime
