// Recovery motions and longevity (docs/semantics.md 4-5) against an independent brute force, a
// hand-reasoned planar 3R case, static regions that split, determinism and cancellation.
#include "runtime/recovery/recovery.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "ir/units.h"
#include "tests/runtime/recovery_fixtures.h"

namespace lc::runtime {
namespace {

using testing::allInside;
using testing::boxLattice;
using testing::randomTable;
using testing::setOutside;

/// Face neighbours of c that stay in its slice (free joints) and in the graph, in the fixed
/// order: joint ascending, -1 before +1. Computed from the coordinates, not with
/// Lattice::neighbour: on a wrapping axis (a continuous joint) coordinates are taken modulo
/// the count, so the last and first cells are neighbours.
std::vector<CellId> graphNeighbours(const CellTable& t, const std::vector<uint8_t>& active,
                                    const std::vector<int>& frozen, CellId c) {
  std::vector<CellId> out;
  std::vector<int32_t> x(static_cast<std::size_t>(t.lattice.dims()));
  t.lattice.coords(c, x);
  for (int j = 0; j < t.lattice.dims(); ++j) {
    if (std::find(frozen.begin(), frozen.end(), j) != frozen.end()) continue;
    const int32_t count = t.lattice.axis(j).count;
    for (int dir : {-1, 1}) {
      std::vector<int32_t> y = x;
      y[j] += dir;
      if (t.lattice.axis(j).wraps) y[j] = (y[j] + count) % count;
      if (y[j] < 0 || y[j] >= count || y[j] == x[j]) continue;
      const CellId n = t.lattice.id(y);
      if (active[n]) out.push_back(n);
    }
  }
  return out;
}

/// BFS distances from one cell (-1: unreachable).
std::vector<int> distancesFrom(const CellTable& t, const std::vector<uint8_t>& active,
                               const std::vector<int>& frozen, CellId start) {
  std::vector<int> d(t.lattice.cellCount(), -1);
  std::deque<CellId> q{start};
  d[start] = 0;
  while (!q.empty()) {
    const CellId v = q.front();
    q.pop_front();
    for (CellId n : graphNeighbours(t, active, frozen, v)) {
      if (d[n] < 0) {
        d[n] = d[v] + 1;
        q.push_back(n);
      }
    }
  }
  return d;
}

struct BruteCell {
  double L = kNaN;
  int dist = -1;  ///< face steps to the nearest target
};

/// For every cell on its own: its component (BFS), the component's max util_hi, the targets,
/// and the distance to the nearest one.
std::vector<BruteCell> bruteForce(const CellTable& t, const std::vector<uint8_t>& active,
                                  const std::vector<int>& frozen) {
  std::vector<BruteCell> out(t.lattice.cellCount());
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    if (!active[c]) continue;
    const std::vector<int> d = distancesFrom(t, active, frozen, c);
    double best = -kInf;
    for (CellId k = 0; k < d.size(); ++k) {
      if (d[k] >= 0) best = std::max(best, t.util_hi[k]);
    }
    out[c].L = best;
    for (CellId k = 0; k < d.size(); ++k) {
      if (d[k] >= 0 && t.util_hi[k] >= best - 1e-12 && (out[c].dist < 0 || d[k] < out[c].dist)) {
        out[c].dist = d[k];
      }
    }
  }
  return out;
}

/// Checks one fault's recovery against the brute force, cell by cell.
void expectMatchesBruteForce(const CellTable& t, const std::vector<uint8_t>& active,
                             const std::vector<int>& frozen, const FaultRecovery& rec) {
  const std::vector<BruteCell> brute = bruteForce(t, active, frozen);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    if (!active[c]) {
      if (frozen.empty() && t.inside(c)) {  // a region's inside cell outside it: violated
        EXPECT_EQ(rec.next[c], kRecViolated) << c;
        EXPECT_TRUE(rec.L[c] == 0 && rec.L_lo[c] == 0) << c;
        continue;
      }
      EXPECT_EQ(rec.next[c], kRecNotApplicable) << c;
      EXPECT_TRUE(std::isnan(rec.L[c]) && std::isnan(rec.L_lo[c])) << c;
      continue;
    }
    ASSERT_EQ(rec.L[c], brute[c].L) << "cell " << c;
    // Follow the next hops: a shortest path to a target, L_lo = util_lo of the end (eq. 11).
    CellId v = c;
    int steps = 0;
    while (rec.next[v] != kRecTarget) {
      ASSERT_GE(rec.next[v], 0) << "cell " << v;
      const auto n = static_cast<CellId>(rec.next[v]);
      const std::vector<CellId> nb = graphNeighbours(t, active, frozen, v);
      // The first neighbour (fixed order) one step closer to the nearest target.
      CellId expected = kNoCell;
      for (CellId k : nb) {
        if (brute[k].dist == brute[v].dist - 1) {
          expected = k;
          break;
        }
      }
      ASSERT_EQ(n, expected) << "cell " << v;
      v = n;
      ASSERT_LE(++steps, static_cast<int>(t.lattice.cellCount()));
    }
    EXPECT_EQ(steps, brute[c].dist) << "cell " << c;
    EXPECT_GE(t.util_hi[v], brute[c].L - 1e-12) << "path of " << c << " ends at a non-target";
    EXPECT_EQ(rec.L_lo[c], t.util_lo[v]) << "cell " << c;
  }
}

std::vector<uint8_t> insideOf(const CellTable& t) {
  std::vector<uint8_t> a(t.status.size());
  for (CellId c = 0; c < a.size(); ++c) a[c] = t.inside(c);
  return a;
}

RunControl threads(int n) {
  RunControl rc;
  rc.threads = n;
  return rc;
}

TEST(Recovery, FrozenFaultsMatchBruteForceOnRandomGrids) {
  const std::vector<std::vector<int>> frozen_sets = {{0}, {1}, {2}, {3}, {0, 2}, {1, 3}, {0, 1, 2}};
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const CellTable t = randomTable({5, 4, 6, 3}, seed % 2 ? 0.7 : 0.55, seed);
    for (const std::vector<int>& frozen : frozen_sets) {
      SCOPED_TRACE(::testing::Message()
                   << "seed " << seed << " frozen[0] " << frozen[0] << " size " << frozen.size());
      FaultRecovery rec;
      ASSERT_TRUE(recoverFrozen(t, frozen, threads(2), &rec).ok());
      expectMatchesBruteForce(t, insideOf(t), frozen, rec);
      EXPECT_EQ(rec.applicable, static_cast<uint64_t>(std::count(t.status.begin(), t.status.end(),
                                                                 CellStatus::kInside)));
    }
  }
}

/// The same brute force with continuous joints (wrapping axes of 12 cells): components,
/// targets and shortest recovery motions may go across the seam.
TEST(Recovery, ContinuousJointsMatchBruteForceOnRandomGrids) {
  const std::vector<std::vector<int>> frozen_sets = {{0}, {1}, {2}, {0, 2}, {1, 2}};
  const std::vector<std::vector<int>> continuous_sets = {{0}, {2}, {0, 2}};
  for (uint32_t seed = 21; seed <= 22; ++seed) {
    for (const std::vector<int>& continuous : continuous_sets) {
      const CellTable t = randomTable({4, 3, 5}, seed % 2 ? 0.75 : 0.6, seed, continuous);
      for (const std::vector<int>& frozen : frozen_sets) {
        SCOPED_TRACE(::testing::Message() << "seed " << seed << " continuous[0] " << continuous[0]
                                          << " frozen[0] " << frozen[0]);
        FaultRecovery rec;
        ASSERT_TRUE(recoverFrozen(t, frozen, threads(2), &rec).ok());
        expectMatchesBruteForce(t, insideOf(t), frozen, rec);
      }
      std::vector<uint8_t> region = insideOf(t);
      for (CellId c = 0; c < region.size(); c += 4) region[c] = 0;
      FaultRecovery rec;
      ASSERT_TRUE(recoverInRegion(t, region, threads(2), &rec).ok());
      expectMatchesBruteForce(t, region, {}, rec);
    }
  }
}

/// A planar arm whose base (joint 1) is continuous, 8 cells of 45 deg, joint 2 limited to 4
/// cells; a wall of outside cells at x1 = 3; util_hi = u[x1] + x2 / 100 with u rising to
/// x1 = 7 (the cell 135..180 deg), util_lo = util_hi - 0.05. By hand:
/// - frozen(2) leaves the ring of joint 1 cut only by the wall: 4, 5, 6, 7, 0, 1, 2 is one
///   chain through the seam (7 and 0 are neighbours), so every cell has L = u[7] + x2 / 100,
///   and from x1 = 0, 1, 2 the motion goes down across the seam: 0 -> 7 in one step, 2 -> 1
///   -> 0 -> 7 in three. Without the wrap 0, 1, 2 would be a component of their own with
///   L = u[0] + x2 / 100.
/// - frozen(1) leaves joint 2's line (no wrap): L = u[x1] + 0.03, the motion straight up x2.
TEST(Recovery, ContinuousBaseRecoversAcrossTheSeamByHand) {
  CellTable t = allInside(boxLattice({8, 4}, 8, {0}));
  ASSERT_EQ(t.lattice.cellCount(), 32u);
  const double u[8] = {0.5, 0.4, 0.3, 0.0, 0.2, 0.6, 0.7, 0.9};
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    if (x[0] == 3) {
      setOutside(&t, c);
      continue;
    }
    t.util_hi[c] = u[x[0]] + x[1] / 100.0;
    t.util_lo[c] = t.util_hi[c] - 0.05;
  }
  struct {
    std::vector<FaultRecovery> faults;
  } r;
  r.faults.resize(2);
  ASSERT_TRUE(recoverFrozen(t, std::vector<int>{1}, threads(2), &r.faults[0]).ok());
  ASSERT_TRUE(recoverFrozen(t, std::vector<int>{0}, threads(2), &r.faults[1]).ok());
  EXPECT_EQ(r.faults[0].components, 4u);                // one chain per x2, through the seam
  EXPECT_EQ(r.faults[1].components, 7u);                // one line per x1 off the wall
  const int steps_to_7[8] = {1, 2, 3, -1, 3, 2, 1, 0};  // face steps along the ring to x1 = 7
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    if (x[0] == 3) continue;
    const CellId target = t.lattice.id(std::vector<int32_t>{7, x[1]});
    EXPECT_DOUBLE_EQ(r.faults[0].L[c], u[7] + x[1] / 100.0) << c;
    EXPECT_DOUBLE_EQ(r.faults[0].L_lo[c], u[7] + x[1] / 100.0 - 0.05) << c;
    int steps = 0;
    CellId v = c;
    for (; r.faults[0].next[v] != kRecTarget; v = r.faults[0].next[v]) ++steps;
    EXPECT_EQ(v, target) << c;
    EXPECT_EQ(steps, steps_to_7[x[0]]) << c;
    EXPECT_DOUBLE_EQ(r.faults[1].L[c], u[x[0]] + 0.03) << c;
  }
  EXPECT_EQ(r.faults[0].next[t.lattice.id(std::vector<int32_t>{0, 2})],
            static_cast<int32_t>(t.lattice.id(std::vector<int32_t>{7, 2})));
}

TEST(Recovery, RegionMatchesBruteForceOnRandomGrids) {
  for (uint32_t seed = 11; seed <= 14; ++seed) {
    const CellTable t = randomTable({6, 5, 4}, 0.8, seed);
    std::vector<uint8_t> region = insideOf(t);
    for (CellId c = 0; c < region.size(); c += 3) region[c] = 0;  // a static fault's holes
    FaultRecovery rec;
    ASSERT_TRUE(recoverInRegion(t, region, threads(1), &rec).ok());
    expectMatchesBruteForce(t, region, {}, rec);
  }
}

TEST(Recovery, ResultsDoNotDependOnThreads) {
  const CellTable t = randomTable({7, 6, 5, 4}, 0.75, 99);
  FaultRecovery one, many;
  const std::vector<int> frozen = {1};
  ASSERT_TRUE(recoverFrozen(t, frozen, threads(1), &one).ok());
  ASSERT_TRUE(recoverFrozen(t, frozen, threads(4), &many).ok());
  EXPECT_EQ(one.next, many.next);
  EXPECT_EQ(one.components, many.components);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    EXPECT_TRUE(one.L[c] == many.L[c] || (std::isnan(one.L[c]) && std::isnan(many.L[c])));
    EXPECT_TRUE(one.L_lo[c] == many.L_lo[c] ||
                (std::isnan(one.L_lo[c]) && std::isnan(many.L_lo[c])));
  }
}

// Memory: a fault is kept as one code byte per cell and its targets' longevities,
// never as per-cell next hops and longevities; every reader of the kept form (the one-pass
// `longevities`, one cell's `longevity`, `target`, `expandFault`) gives back what the slices
// computed, and combineWorstCase's sums are those of the per-cell arrays in cell id order.
TEST(Recovery, KeepsOneCodeBytePerCellAndReadsItBack) {
  for (uint32_t seed = 21; seed <= 23; ++seed) {
    const CellTable t = randomTable({7, 6, 5, 4}, 0.75, seed, {0});
    const std::size_t n = t.lattice.cellCount();
    std::vector<uint8_t> region = insideOf(t);
    for (CellId c = 0; c < region.size(); c += 4) region[c] = 0;
    RecoveryResult r;
    r.faults.resize(2);
    std::vector<FaultRecovery> full(2);
    ASSERT_TRUE(recoverFrozen(t, std::vector<int>{1}, threads(2), &r.faults[0]).ok());
    ASSERT_TRUE(recoverFrozen(t, std::vector<int>{1}, threads(2), &full[0]).ok());
    ASSERT_TRUE(recoverInRegion(t, region, threads(2), &r.faults[1]).ok());
    ASSERT_TRUE(recoverInRegion(t, region, threads(2), &full[1]).ok());
    combineWorstCase(t.lattice, &r);
    for (int w = 0; w < 2; ++w) {
      const FaultMotions& f = r.faults[w];
      ASSERT_EQ(f.code.size(), n);
      EXPECT_EQ(f.bytes(), n + f.targets.size() * 20) << "one byte per cell, 20 per target";
      EXPECT_LT(f.targets.size(), n / 2) << "a target per component or so, not per cell";
      const FaultMotions again = compactFault(t.lattice, full[w]);
      EXPECT_EQ(again.code, f.code) << w;
      EXPECT_EQ(again.targets, f.targets) << w;
      EXPECT_EQ(again.sum_L, f.sum_L) << w;
      EXPECT_EQ(again.sum_L_lo, f.sum_L_lo) << w;
      std::size_t seen = 0;
      longevities(t.lattice, f, [&](CellId c, double L, double L_lo) {
        ASSERT_EQ(c, seen++);
        const auto same = [](double a, double b) {
          return a == b || (std::isnan(a) && std::isnan(b));
        };
        ASSERT_TRUE(same(L, full[w].L[c]) && same(L_lo, full[w].L_lo[c])) << w << " " << c;
        double l = 0, l_lo = 0;
        f.longevity(t.lattice, c, &l, &l_lo);
        ASSERT_TRUE(same(l, L) && same(l_lo, L_lo)) << w << " " << c;
        int hops = 0;
        const CellId target = f.target(t.lattice, c, &hops);
        if (full[w].next[c] < kRecTarget) {
          EXPECT_EQ(target, kNoCell);
          return;
        }
        CellId v = c;
        int steps = 0;
        for (; full[w].next[v] != kRecTarget; v = static_cast<CellId>(full[w].next[v])) ++steps;
        EXPECT_EQ(target, v);
        EXPECT_EQ(hops, steps);
      });
      EXPECT_EQ(seen, n);
    }
  }
}

/// A planar 3R arm on 8 x 8 x 8 cells (45 deg) whose utility grows with every joint,
/// util = (x1 + x2 + x3) / 21, best at (7, 7, 7); a wall of outside cells at x2 = 3 (joint 2
/// blocked there, e.g. a self-collision band). Every longevity follows by hand:
/// - frozen(1): the slice x1 = a is the (x2, x3) square cut by the wall; below the wall the
///   best cell is (a, 2, 7), above it (a, 7, 7): L = (a + 2 + 7)/21 or (a + 14)/21;
/// - frozen(2): the slice x2 = b (b != 3) is a whole (x1, x3) square: L = (14 + b)/21;
/// - frozen(3): the slice x3 = c: L = (7 + 2 + c)/21 below the wall, (7 + 7 + c)/21 above;
/// - Lw = the least of the three, the worst fault its index (the lowest on ties): e.g. at
///   (0, 0, 5) frozen(1) gives 9/21, frozen(2) 14/21, frozen(3) 14/21: Lw = 9/21 by frozen(1).
TEST(Recovery, Planar3RLongevitiesByHand) {
  CellTable t = allInside(boxLattice({8, 8, 8}, 8));
  std::vector<int32_t> x(3);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    if (x[1] == 3) {
      setOutside(&t, c);
    } else {
      t.util_hi[c] = (x[0] + x[1] + x[2]) / 21.0;
      t.util_lo[c] = t.util_hi[c] - 1.0 / 21.0;
    }
  }
  RecoveryResult kept;
  struct {
    std::vector<FaultRecovery> faults;
  } r;
  r.faults.resize(3);
  for (int j = 0; j < 3; ++j) {
    const std::vector<int> frozen = {j};
    ASSERT_TRUE(recoverFrozen(t, frozen, threads(2), &r.faults[j]).ok());
    kept.faults.push_back(compactFault(t.lattice, r.faults[j]));
    // The kept form gives back every cell's next hop and longevities.
    const FaultRecovery back = expandFault(t.lattice, kept.faults.back());
    ASSERT_EQ(back.next, r.faults[j].next);
    for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
      const auto same = [](double a, double b) {
        return a == b || (std::isnan(a) && std::isnan(b));
      };
      ASSERT_TRUE(same(back.L[c], r.faults[j].L[c]) && same(back.L_lo[c], r.faults[j].L_lo[c]))
          << c;
    }
  }
  combineWorstCase(t.lattice, &kept);
  EXPECT_EQ(r.faults[0].components, 16u);  // 8 slices, each cut in two
  EXPECT_EQ(r.faults[1].components, 7u);   // 7 whole slices, the wall's slice is empty
  EXPECT_EQ(r.faults[2].components, 16u);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    const int a = x[0], b = x[1], cc = x[2];
    if (b == 3) {
      EXPECT_EQ(kept.worst_fault[c], -1);
      EXPECT_TRUE(std::isnan(kept.Lw[c]));
      continue;
    }
    const int top = b < 3 ? 2 : 7;  // best x2 on c's side of the wall
    EXPECT_DOUBLE_EQ(r.faults[0].L[c], (a + top + 7) / 21.0) << c;
    EXPECT_DOUBLE_EQ(r.faults[1].L[c], (14 + b) / 21.0) << c;
    EXPECT_DOUBLE_EQ(r.faults[2].L[c], (7 + top + cc) / 21.0) << c;
    // Recovery path length under frozen(1): (top - b) + (7 - x3) face steps, no detours.
    int steps = 0;
    for (CellId v = c; r.faults[0].next[v] != kRecTarget; v = r.faults[0].next[v]) ++steps;
    EXPECT_EQ(steps, std::abs(top - b) + (7 - cc)) << c;
    EXPECT_DOUBLE_EQ(r.faults[0].L_lo[c], (a + top + 6) / 21.0) << c;
  }
  const CellId example = t.lattice.id(std::vector<int32_t>{0, 0, 5});
  EXPECT_EQ(kept.worst_fault[example], 0);
  EXPECT_DOUBLE_EQ(kept.Lw[example], 9 / 21.0);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    const int a = x[0], b = x[1], cc = x[2];
    if (b == 3) continue;
    const int top = b < 3 ? 2 : 7;
    const int sums[3] = {a + top + 7, 14 + b, 7 + top + cc};  // 21 * L per fault
    const int worst = static_cast<int>(std::min_element(sums, sums + 3) - sums);
    EXPECT_EQ(kept.worst_fault[c], worst) << c;
    EXPECT_DOUBLE_EQ(kept.Lw[c], sums[worst] / 21.0) << c;
  }
}

/// A static fault: a wall across a 10 x 10 region (all inside, util rising with x1) splits it
/// in two components; with a gap in the wall it is one, and the motion goes through the gap.
TEST(Recovery, StaticFaultWallSplitsRegion) {
  CellTable t = allInside(boxLattice({10, 10}, 20));
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    t.util_hi[c] = t.util_lo[c] = x[0] / 9.0 + x[1] / 100.0;
  }
  std::vector<uint8_t> region(t.lattice.cellCount(), 1);
  for (int32_t k = 0; k < 10; ++k) region[t.lattice.id(std::vector<int32_t>{4, k})] = 0;
  FaultRecovery split;
  ASSERT_TRUE(recoverInRegion(t, region, threads(2), &split).ok());
  EXPECT_EQ(split.components, 2u);
  EXPECT_EQ(split.applicable, 90u);
  EXPECT_EQ(split.violated, 10u);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    t.lattice.coords(c, x);
    if (x[0] == 4) {  // the wall: the fault violates the task at once there (L = 0)
      EXPECT_EQ(split.next[c], kRecViolated);
      EXPECT_EQ(split.L[c], 0.0);
      continue;
    }
    // Left of the wall the best cell is (3, 9), right of it (9, 9).
    EXPECT_DOUBLE_EQ(split.L[c], x[0] < 4 ? 3 / 9.0 + 0.09 : 1.0 + 0.09) << c;
  }
  // A gap at (4, 0): one component; from (0, 9) the motion runs down to the gap and back up:
  // 3 steps along x1 to (3, 9), 9 down to row 0, 1 through the gap, 5 along x1, 9 up = 27.
  region[t.lattice.id(std::vector<int32_t>{4, 0})] = 1;
  FaultRecovery gap;
  ASSERT_TRUE(recoverInRegion(t, region, threads(2), &gap).ok());
  EXPECT_EQ(gap.components, 1u);
  int steps = 0;
  for (CellId v = t.lattice.id(std::vector<int32_t>{0, 9}); gap.next[v] != kRecTarget;
       v = gap.next[v]) {
    ++steps;
  }
  EXPECT_EQ(steps, 3 + 9 + 1 + 5 + 9);
  EXPECT_DOUBLE_EQ(gap.L[t.lattice.id(std::vector<int32_t>{0, 9})], 1.09);
}

TEST(Recovery, WorstCaseTakesLowestIndexOnTiesAndSkipsInapplicable) {
  RecoveryResult r;
  const double nan = kNaN;
  const Lattice lat = boxLattice({4}, 12);
  const std::vector<std::vector<double>> L = {
      {0.5, nan, 0.7, nan}, {0.5, 0.2, 0.6, nan}, {0.4, 0.2, nan, nan}};
  for (const std::vector<double>& l : L) {  // every cell with a value its own target
    FaultRecovery f;
    f.L = f.L_lo = l;
    for (double v : l) f.next.push_back(std::isnan(v) ? kRecNotApplicable : kRecTarget);
    r.faults.push_back(compactFault(lat, f));
  }
  combineWorstCase(lat, &r);
  EXPECT_EQ(r.Lw[0], 0.4);
  EXPECT_EQ(r.worst_fault[0], 2);
  EXPECT_EQ(r.Lw[1], 0.2);
  EXPECT_EQ(r.worst_fault[1], 1);
  EXPECT_EQ(r.Lw[2], 0.6);
  EXPECT_EQ(r.worst_fault[2], 1);
  EXPECT_TRUE(std::isnan(r.Lw[3]));
  EXPECT_EQ(r.worst_fault[3], -1);
}

TEST(Recovery, TargetsWithinToleranceOfTheMaximum) {
  CellTable t = allInside(boxLattice({5}, 20));
  t.util_hi = {1.0, 0.2, 0.3, 1.0 - 5e-13, 1.0 - 2e-12};
  t.util_lo = {0.9, 0.1, 0.2, 0.8, 0.7};
  FaultRecovery rec;
  ASSERT_TRUE(recoverInRegion(t, std::vector<uint8_t>(5, 1), threads(1), &rec).ok());
  EXPECT_EQ(rec.next, (std::vector<int32_t>{kRecTarget, 0, 3, kRecTarget, 3}));
  for (double L : rec.L) EXPECT_EQ(L, 1.0);
  EXPECT_EQ(rec.L_lo, (std::vector<double>{0.9, 0.9, 0.8, 0.8, 0.8}));
}

TEST(Recovery, RejectsBadInput) {
  CellTable t = allInside(boxLattice({3, 3}, 20));
  FaultRecovery rec;
  const std::vector<int> out_of_range = {2};
  EXPECT_EQ(recoverFrozen(t, out_of_range, threads(1), &rec).status, StageStatus::kError);
  const std::vector<int> unsorted = {1, 0};
  EXPECT_EQ(recoverFrozen(t, unsorted, threads(1), &rec).status, StageStatus::kError);
  std::vector<uint8_t> region(9, 1);
  setOutside(&t, 4);
  EXPECT_EQ(recoverInRegion(t, region, threads(1), &rec).status, StageStatus::kError);
  t.status[4] = CellStatus::kInside;  // inside but util NaN
  const std::vector<int> ok = {0};
  const StageResult r = recoverFrozen(t, ok, threads(1), &rec);
  EXPECT_EQ(r.status, StageStatus::kError);
  EXPECT_NE(r.message.find("cell 4"), std::string::npos) << r.message;
}

TEST(Recovery, StopsWhenCancelled) {
  const CellTable t = randomTable({6, 6, 6}, 0.8, 5);
  std::atomic<bool> cancel{true};
  RunControl rc;
  rc.threads = 2;
  rc.cancel = &cancel;
  FaultRecovery rec;
  const std::vector<int> frozen = {0};
  EXPECT_EQ(recoverFrozen(t, frozen, rc, &rec).status, StageStatus::kCancelled);
}

TEST(Recovery, ReportsProgressPerSlice) {
  const CellTable t = randomTable({4, 5, 6}, 0.8, 7);
  uint64_t last_done = 0, last_total = 0;
  RunControl rc;
  rc.progress = [&](const char*, uint64_t done, uint64_t total) {
    last_done = done;
    last_total = total;
  };
  const std::vector<int> frozen = {1};
  EXPECT_EQ(sliceCount(t.lattice, frozen), 5u);
  ProgressCounter progress(rc, "recovery", 5);
  FaultRecovery rec;
  ASSERT_TRUE(recoverFrozen(t, frozen, rc, &rec, &progress).ok());
  progress.finish();
  EXPECT_EQ(last_done, 5u);
  EXPECT_EQ(last_total, 5u);
}

// Option validation at the stage entry: static faults' engine settings.
TEST(Recovery, InvalidOptionsAreAnErrorNamingTheField) {
  RecoveryOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.containment.split_depth = -2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "RecoveryOptions.containment.split_depth must be from 0 to 30 (got -2)");
  RecoveryResult out;
  const StageResult r = computeRecovery(CompiledSpec{}, CellTable{}, o, RunControl{}, &out);
  EXPECT_EQ(r.status, StageStatus::kError);
  EXPECT_EQ(r.message, "recovery: " + error);
}

}  // namespace
}  // namespace lc::runtime
