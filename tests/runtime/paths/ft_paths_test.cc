// The paths stage on a synthetic 2-joint problem: hand-made tape, cell table and recovery.
#include "runtime/paths/ft_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ir/units.h"
#include "runtime/paths/perf.h"
#include "runtime/paths/sorted_min.h"

namespace lc::runtime {
namespace {

/// util(q) = min(1, 1.2 - 0.1 |q|^2): the goal (util = 1) is the disc |q| <= sqrt(2) rad.
/// Outputs: util, position.x = q1, position.y = q2, position.z = 0.1 (a constant).
Tape discTape() {
  Tape t;
  t.n_vars = 2;
  t.constants = {0.1, 1.2, 1.0};
  t.code = {{Op::kVar, 0, 0, 0, 0},   {Op::kVar, 1, 1, 0, 0},   {Op::kSqr, 2, 0, 0, 0},
            {Op::kSqr, 3, 1, 0, 0},   {Op::kAdd, 4, 2, 3, 0},   {Op::kConst, 5, 0, 0, 0},
            {Op::kMul, 6, 4, 5, 0},   {Op::kConst, 7, 1, 0, 0}, {Op::kSub, 8, 7, 6, 0},
            {Op::kConst, 9, 2, 0, 0}, {Op::kMin, 10, 8, 9, 0}};
  t.n_slots = 11;
  t.origin.assign(t.code.size(), kNoOrigin);
  t.outputs = {10, 0, 1, 5};
  t.output_names = {"util", "position.x", "position.y", "position.z"};
  t.var_names = {"q[1]", "q[2]"};
  return t;
}

double discUtil(double a, double b) { return std::min(1.0, 1.2 - 0.1 * (a * a + b * b)); }

struct Problem {
  CompiledSpec spec;
  CellTable cells;
  RecoveryResult recovery;
};

/// 8 x 8 cells of 45 deg over [-180, 180]^2, all inside; util bounds by dense sampling; one
/// fault frozen(1) whose recovery moves along joint 2 to the row's best cell.
Problem makeProblem() {
  Problem p;
  p.spec.name = "disc";
  p.spec.joints = {{"a", 0, -kPi, kPi}, {"b", 1, -kPi, kPi}};
  p.spec.tape = discTape();
  p.spec.util_output = 0;
  p.spec.position_output = 1;
  p.spec.faults.push_back({"frozen(1)", FaultSpec::Kind::kFrozen, {0}, {}, ""});
  p.spec.paths.push_back({"ft", {170 * kDegToRad, 170 * kDegToRad}, 2.0, "disc.lc:9:1", {}, {}});
  p.spec.baseline.joint_interpolated = true;
  p.spec.report.distance_scale_mm = 10.0;
  CellTable& t = p.cells;
  t.lattice = Lattice(p.spec.joints, 8, -kPi);
  const CellId n = t.lattice.cellCount();
  t.status.assign(n, CellStatus::kInside);
  t.util_lo.assign(n, kInf);
  t.util_hi.assign(n, -kInf);
  std::vector<Interval> box(2);
  for (CellId c = 0; c < n; ++c) {
    t.lattice.box(c, box);
    for (int i = 0; i <= 40; ++i) {
      for (int k = 0; k <= 40; ++k) {
        const double u =
            discUtil(box[0].lo + box[0].width() * i / 40, box[1].lo + box[1].width() * k / 40);
        t.util_lo[c] = std::min(t.util_lo[c], u);
        t.util_hi[c] = std::max(t.util_hi[c], u);
      }
    }
  }
  FaultRecovery f;
  f.next.assign(n, kRecTarget);
  f.L.assign(n, 0);
  f.L_lo.assign(n, 0);
  for (int32_t x1 = 0; x1 < 8; ++x1) {
    int32_t best = 0;
    for (int32_t x2 = 0; x2 < 8; ++x2) {
      const int32_t x[2] = {x1, x2}, xb[2] = {x1, best};
      if (t.util_hi[t.lattice.id(x)] > t.util_hi[t.lattice.id(xb)]) best = x2;
    }
    const int32_t xb[2] = {x1, best};
    const CellId target = t.lattice.id(xb);
    for (int32_t x2 = 0; x2 < 8; ++x2) {
      const int32_t x[2] = {x1, x2};
      const CellId c = t.lattice.id(x);
      f.next[c] = x2 == best ? kRecTarget : int32_t(t.lattice.neighbour(c, 1, x2 < best ? 1 : -1));
      f.L[c] = t.util_hi[target];
      f.L_lo[c] = t.util_lo[target];
    }
  }
  p.recovery.Lw = f.L;
  p.recovery.worst_fault.assign(n, 0);
  p.recovery.faults.push_back(compactFault(t.lattice, f));
  return p;
}

TEST(FtPaths, FtPathRunsFromTheStartCellToV0ThroughFaces) {
  const Problem p = makeProblem();
  const PathsResult r = computePaths(p.spec, p.cells, p.recovery, RunControl{});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_TRUE(r.has_ft) << r.ft_message;
  const double start[2] = {170 * kDegToRad, 170 * kDegToRad};
  EXPECT_EQ(r.ft.front().cell, p.cells.lattice.containing(start));
  EXPECT_TRUE(r.ft.front().in_cell);
  const double top = r.tree.max_perf;
  EXPECT_GE(r.ft.back().perf, top - kV0Tolerance);
  for (std::size_t i = 0; i + 1 < r.ft.size(); ++i) {
    std::vector<int32_t> a(2), b(2);
    p.cells.lattice.coords(r.ft[i].cell, a);
    p.cells.lattice.coords(r.ft[i + 1].cell, b);
    EXPECT_EQ(std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]), 1) << "step " << i + 1;
  }
  // Step fields come from the tables; perf is eq. 15.
  for (const PathStep& s : r.ft) {
    EXPECT_EQ(s.util_lo, p.cells.util_lo[s.cell]);
    EXPECT_EQ(s.Lw, p.recovery.Lw[s.cell]);
    EXPECT_EQ(s.perf, defaultPerf(s.Lw, s.util_lo, 1.0, 1e-6));
    EXPECT_EQ(s.worst_fault, 0);
    ASSERT_NE(s.endpoint, kNoCell);
    EXPECT_EQ(p.recovery.faults[0].code[s.endpoint], kCodeTarget);
    ASSERT_TRUE(s.position.has_value());
    EXPECT_DOUBLE_EQ((*s.position)[0], s.centre[0]);
    EXPECT_DOUBLE_EQ((*s.position)[2], 0.1);
  }
  // Bellman check: going through any face neighbour's own optimal path is not better.
  std::vector<double> got;
  for (const PathStep& s : r.ft) got.push_back(s.perf);
  const CellId start_cell = r.ft.front().cell;
  for (int j = 0; j < 2; ++j) {
    for (int dir : {-1, 1}) {
      const CellId nb = p.cells.lattice.neighbour(start_cell, j, dir);
      if (nb == kNoCell) continue;
      std::vector<double> via = {r.perf[start_cell]};
      for (uint32_t c : pathToV0(r.tree, nb)) via.push_back(r.perf[c]);
      EXPECT_GE(compareSortedMin(got, via), 0) << "via neighbour " << nb;
    }
  }
}

TEST(FtPaths, JiSamplesTheSegmentToTheNearestGoalConfiguration) {
  const Problem p = makeProblem();
  const PathsResult r = computePaths(p.spec, p.cells, p.recovery, RunControl{});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_TRUE(r.ji_target.ok);
  EXPECT_TRUE(r.ji_target.goal_reached);
  // Nearest point of the disc |q| <= sqrt(2) to (170, 170) deg: (1, 1) rad.
  EXPECT_NEAR(r.ji_target.q[0], 1.0, 1e-4);
  EXPECT_NEAR(r.ji_target.q[1], 1.0, 1e-4);
  ASSERT_EQ(r.ji.size(), r.ft.size());
  EXPECT_NEAR(r.ji.front().q[0], 170 * kDegToRad, 1e-15);
  EXPECT_NEAR(r.ji.back().q[0], r.ji_target.q[0], 1e-12);
  for (const PathStep& s : r.ji) EXPECT_EQ(s.cell, p.cells.lattice.containing(s.q));
  EXPECT_GE(r.summary.ft_mean_Lw, r.summary.ji_mean_Lw - 1e-12);
}

// docs/semantics.md 6 (round 3): a start walled off in the top-right 2 x 2 corner still has an
// FT path, to the best cell of its component; the better cells outside are reported.
TEST(FtPaths, DisconnectedStartGoesToTheBestCellItCanReach) {
  Problem p = makeProblem();
  // Wall off the top-right 2 x 2 corner (cells x >= 6 on both joints).
  for (int32_t a = 0; a < 8; ++a) {
    for (int32_t b = 0; b < 8; ++b) {
      const bool wall = (a == 5 && b >= 5) || (b == 5 && a >= 5);
      const int32_t x[2] = {a, b};
      if (wall) p.cells.status[p.cells.lattice.id(x)] = CellStatus::kOutside;
    }
  }
  const PathsResult r = computePaths(p.spec, p.cells, p.recovery, RunControl{});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_TRUE(r.has_ft) << r.ft_message;
  double best = -kInf, elsewhere = -kInf;
  for (int32_t a = 0; a < 8; ++a) {
    for (int32_t b = 0; b < 8; ++b) {
      const int32_t x[2] = {a, b};
      const CellId c = p.cells.lattice.id(x);
      if (!p.cells.inside(c)) continue;
      double& side = a >= 6 && b >= 6 ? best : elsewhere;
      side = std::max(side, r.perf[c]);
    }
  }
  EXPECT_EQ(r.start_component.cells, 4u);
  EXPECT_EQ(r.start_component.max_perf, best);
  EXPECT_EQ(r.perf[r.ft.back().cell], best);  // the path ends in the corner's V0
  for (const PathStep& s : r.ft) {
    EXPECT_GE(p.cells.lattice.coord(s.cell, 0), 6);
    EXPECT_GE(p.cells.lattice.coord(s.cell, 1), 6);
  }
  if (elsewhere > best + p.spec.goal_tol) {
    EXPECT_EQ(r.elsewhere_perf, elsewhere);
    EXPECT_EQ(r.elsewhere_cells, 64u - 5u - 4u);  // all but the wall and the corner
  } else {
    EXPECT_TRUE(std::isnan(r.elsewhere_perf));
  }
}

TEST(FtPaths, StartBeyondSnapMaxIsAnError) {
  Problem p = makeProblem();
  for (auto& s : p.cells.status) s = CellStatus::kOutside;
  const int32_t x[2] = {0, 0};
  p.cells.status[p.cells.lattice.id(x)] = CellStatus::kInside;  // only the far corner
  const PathsResult r = computePaths(p.spec, p.cells, p.recovery, RunControl{});
  EXPECT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message.find("disc.lc:9:1"), std::string::npos) << r.status.message;
}

TEST(Perf, EquationFifteenAndTheNoFaultDecision) {
  EXPECT_EQ(defaultPerf(0.5, 0.2, 1.0, 1e-6), 0.5);
  EXPECT_EQ(defaultPerf(1.0, 0.2, 1.0, 1e-6), 1.2);
  EXPECT_EQ(defaultPerf(1.0 - 1e-7, 0.2, 1.0, 1e-6), 1.2);  // L = 1 within goal_tol
  EXPECT_EQ(defaultPerf(1.0 - 1e-5, 0.2, 1.0, 1e-6), 1.0 - 1e-5);
  EXPECT_EQ(defaultPerf(kNaN, 0.3, 1.0, 1e-6), 1.3);  // no applicable fault: fault tolerant
  CellTable t;
  t.lattice = Lattice({{"a", 0, -kPi, kPi}}, 4, -kPi);
  t.status = {CellStatus::kInside, CellStatus::kOutside, CellStatus::kInside, CellStatus::kUnknown};
  t.util_lo = {0.1, kNaN, 0.9, kNaN};
  t.util_hi = {0.2, kNaN, 1.0, kNaN};
  const std::vector<double> Lw = {0.4, kNaN, 1.0, kNaN};
  std::vector<double> perf;
  ASSERT_TRUE(computePerf(PerfSpec{}, 1.0, 1e-6, t, Lw, &perf).ok());
  EXPECT_EQ(perf[0], 0.4);
  EXPECT_TRUE(std::isnan(perf[1]));
  EXPECT_EQ(perf[2], 1.9);
  EXPECT_TRUE(std::isnan(perf[3]));  // unknown cells are not vertices
  // In Lw's place (the pipeline's paths stage): the same values, a non-vertex's Lw overwritten.
  std::vector<double> in_place = {0.4, 0.7, 1.0, 0.7};
  ASSERT_TRUE(computePerf(PerfSpec{}, 1.0, 1e-6, t, in_place, &in_place).ok());
  EXPECT_EQ(in_place[0], 0.4);
  EXPECT_TRUE(std::isnan(in_place[1]));
  EXPECT_EQ(in_place[2], 1.9);
  EXPECT_TRUE(std::isnan(in_place[3]));
}

TEST(Perf, CustomExpressionOverLwUtilUtilHi) {
  PerfSpec ps;
  ps.is_default = false;
  ps.where = "x.lc:3:1";
  ps.tape.n_vars = 3;  // perf = Lw + util_hi
  ps.tape.code = {{Op::kVar, 0, 0, 0, 0}, {Op::kVar, 1, 2, 0, 0}, {Op::kAdd, 2, 0, 1, 0}};
  ps.tape.n_slots = 3;
  ps.tape.origin.assign(3, kNoOrigin);
  ps.tape.outputs = {2};
  ps.tape.output_names = {"perf"};
  CellTable t;
  t.lattice = Lattice({{"a", 0, -kPi, kPi}}, 2, -kPi);
  t.status = {CellStatus::kInside, CellStatus::kInside};
  t.util_lo = {0.1, 0.2};
  t.util_hi = {0.3, 0.4};
  std::vector<double> perf;
  ASSERT_TRUE(computePerf(ps, 1.0, 1e-6, t, std::vector<double>{0.5, 0.25}, &perf).ok());
  EXPECT_EQ(perf[0], 0.5 + 0.3);
  EXPECT_EQ(perf[1], 0.25 + 0.4);
  std::vector<double> in_place = {0.5, 0.25};  // in Lw's place: the same values
  ASSERT_TRUE(computePerf(ps, 1.0, 1e-6, t, in_place, &in_place).ok());
  EXPECT_EQ(in_place, perf);
  // No applicable fault: Lw = +inf reaches the expression, which is then not finite: an error.
  const StageResult bad = computePerf(ps, 1.0, 1e-6, t, std::vector<double>{kNaN, 0.25}, &perf);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message.find("x.lc:3:1"), std::string::npos);
}

TEST(PathSummary, MeansGapsAndFirstStepsAtOne) {
  auto steps = [](std::vector<double> lw) {
    std::vector<PathStep> p;
    for (double v : lw) {
      PathStep s;
      s.Lw = v;
      p.push_back(s);
    }
    return p;
  };
  const auto ft = steps({0.8, 0.9, 1.0, 0.95, 1.0});
  const auto ji = steps({0.8, 0.7, 0.9, 1.0, 1.0});
  const PathSummary s = summarisePaths(ft, ji, 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(s.ft_mean_Lw, (0.8 + 0.9 + 1.0 + 0.95 + 1.0) / 5);
  EXPECT_DOUBLE_EQ(s.ji_mean_Lw, (0.8 + 0.7 + 0.9 + 1.0 + 1.0) / 5);
  EXPECT_NEAR(s.max_Lw_gap, 0.2, 1e-15);
  EXPECT_EQ(s.max_Lw_gap_step, 2);  // 0.2 at steps 2 (0.9-0.7) first
  EXPECT_EQ(s.ft_first_Lw1_step, 3);
  EXPECT_EQ(s.ft_Lw1_to_end_step, 5);
  EXPECT_EQ(s.ji_first_Lw1_step, 4);
  EXPECT_EQ(s.ji_Lw1_to_end_step, 4);
  const PathSummary none = summarisePaths(steps({0.5}), {}, 1.0, 1e-6);
  EXPECT_EQ(none.ft_first_Lw1_step, 0);
  EXPECT_EQ(none.max_Lw_gap_step, 0);
  // The dip after the best: 0.95 after the 1.0 of step 3.
  EXPECT_EQ(s.ft_best_Lw_step, 3);
  EXPECT_EQ(s.ft_dip_step, 4);
  EXPECT_DOUBLE_EQ(s.ft_dip_Lw, 0.95);
}

// The reachable Puma run's shape (docs/reproduction.md): Lw 1 - 1e-9 at step 2, a dip, then an
// exact 1: the best is the first step within goal_tol of the maximum, so the dip is reported.
TEST(PathSummary, ADipAfterABestWithinGoalTolIsReported) {
  std::vector<PathStep> ft(5);
  const double lw[] = {0.8, 1.0 - 1e-9, 0.87, 0.95, 1.0};
  for (std::size_t i = 0; i < ft.size(); ++i) ft[i].Lw = lw[i];
  const PathSummary s = summarisePaths(ft, {}, 1.0, 1e-6);
  EXPECT_EQ(s.ft_best_Lw, 1.0);
  EXPECT_EQ(s.ft_best_Lw_step, 2);
  EXPECT_EQ(s.ft_dip_step, 3);
  EXPECT_DOUBLE_EQ(s.ft_dip_Lw, 0.87);
}

// Memory: the pipeline's paths stage frees the worst case during the search and
// rebuilds it from the codes after the steps have read perf (perf is freed first), keeps no
// settle order and frees the tree once the FT path is read: none of it changes a figure.
TEST(FtPaths, ReleasingTheWorstCaseDuringTheSearchChangesNothing) {
  const Problem p = makeProblem();
  const PathsResult kept = computePaths(p.spec, p.cells, p.recovery, RunControl{});
  RecoveryResult recovery = p.recovery;
  const PathsResult released = computePathsReleasing(p.spec, p.cells, &recovery, RunControl{});
  ASSERT_TRUE(kept.status.ok() && released.status.ok());
  EXPECT_EQ(recovery.Lw, p.recovery.Lw);
  EXPECT_EQ(recovery.worst_fault, p.recovery.worst_fault);
  // perf is made again from the search's index: the values computePerf gives.
  std::vector<double> perf;
  ASSERT_TRUE(
      computePerf(p.spec.perf, p.spec.horizon, p.spec.goal_tol, p.cells, p.recovery.Lw, &perf)
          .ok());
  ASSERT_EQ(kept.perf.size(), perf.size());
  for (std::size_t c = 0; c < perf.size(); ++c) {
    ASSERT_TRUE(kept.perf[c] == perf[c] || (std::isnan(kept.perf[c]) && std::isnan(perf[c])));
  }
  EXPECT_TRUE(released.perf.empty());
  // The pipeline's form keeps no per-cell tree: the FT path was read before it was freed.
  EXPECT_TRUE(released.tree.parent.empty() && released.tree.rank.empty());
  EXPECT_TRUE(released.tree.order.empty());
  EXPECT_EQ(released.tree.reached, kept.tree.reached);
  EXPECT_EQ(released.tree.v0, kept.tree.v0);
  EXPECT_EQ(released.tree.max_perf, kept.tree.max_perf);
  EXPECT_EQ(released.start_snap.cell, kept.start_snap.cell);
  ASSERT_FALSE(kept.ft.empty());
  ASSERT_EQ(released.ft.size(), kept.ft.size());
  ASSERT_EQ(released.ji.size(), kept.ji.size());
  for (const auto& [got, want] :
       {std::pair(&released.ft, &kept.ft), std::pair(&released.ji, &kept.ji)}) {
    for (std::size_t i = 0; i < want->size(); ++i) {
      EXPECT_EQ((*got)[i].cell, (*want)[i].cell);
      EXPECT_EQ((*got)[i].Lw, (*want)[i].Lw);
      EXPECT_EQ((*got)[i].perf, (*want)[i].perf);
      EXPECT_EQ((*want)[i].perf, (*want)[i].violates ? 0 : perf[(*want)[i].cell]);
      EXPECT_EQ((*got)[i].worst_fault, (*want)[i].worst_fault);
      EXPECT_EQ((*got)[i].endpoint, (*want)[i].endpoint);
    }
  }
  // perf takes Lw's array during the stage: a stage that fails gives Lw back too.
  CompiledSpec bad = p.spec;
  bad.paths.front().end = {0.0};  // a named end with the wrong number of values
  RecoveryResult failed_recovery = p.recovery;
  EXPECT_FALSE(computePathsReleasing(bad, p.cells, &failed_recovery, RunControl{}).status.ok());
  EXPECT_EQ(failed_recovery.Lw, p.recovery.Lw);
  EXPECT_EQ(failed_recovery.worst_fault, p.recovery.worst_fault);
  // With the order kept, it lists every reached vertex once, best first.
  const SortedMinTree full = sortedMinDijkstra(kept.perf, latticeNeighbours(p.cells.lattice), 4,
                                               nullptr, 1e-6, TreeParts{});
  EXPECT_EQ(full.order.size(), kept.tree.reached);
  EXPECT_EQ(full.parent, kept.tree.parent);
  const PerfIndex index = indexPerf(kept.perf);
  ASSERT_TRUE(std::is_sorted(index.values.begin(), index.values.end()));
  EXPECT_EQ(std::adjacent_find(index.values.begin(), index.values.end()), index.values.end());
  for (uint32_t v = 0; v < kept.perf.size(); ++v) {
    if (std::isnan(kept.perf[v])) {
      EXPECT_FALSE(index.has(v));
    } else {
      EXPECT_EQ(index.at(v), kept.perf[v]);
    }
  }
}

}  // namespace
}  // namespace lc::runtime
