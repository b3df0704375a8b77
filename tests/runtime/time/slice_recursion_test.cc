// The backward recursion over slices and the FT path's dynamic programme (docs/semantics.md 9)
// against brute force: every time-monotone path of small random grids is enumerated.

#include "runtime/time/slice_recursion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ir/units.h"
#include "runtime/time/time_paths.h"
#include "runtime/time/time_recovery.h"

namespace lc::runtime {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A random grid: 2-3 joints of 4-6 cells (n_d = 6, 60 deg cells), 4-6 slices, ~70 % inside.
TimeTable randomTable(std::mt19937& rng) {
  const int dims = std::uniform_int_distribution<int>(2, 3)(rng);
  std::vector<JointSpec> joints;
  for (int j = 0; j < dims; ++j) {
    const int cells = std::uniform_int_distribution<int>(4, 6)(rng);
    joints.push_back({"q", j, -kPi, -kPi + cells * kPi / 3});
  }
  TimeTable t;
  t.lattice = Lattice(joints, 6, -kPi);
  t.n_t = std::uniform_int_distribution<int>(4, 6)(rng);
  t.horizon = 1.0;
  std::bernoulli_distribution in(0.7);
  t.status.resize(t.size());
  for (auto& s : t.status) s = in(rng) ? CellStatus::kInside : CellStatus::kOutside;
  return t;
}

std::vector<uint8_t> maskOf(const TimeTable& t) {
  std::vector<uint8_t> m(t.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = t.status[i] == CellStatus::kInside;
  return m;
}

/// One enumerated path: its move codes and the last slice it reaches.
struct Walk {
  std::vector<int8_t> codes;
  std::vector<StId> cells;
  int last = 0;
  int changes() const {
    return static_cast<int>(
        std::count_if(codes.begin(), codes.end(), [](int8_t c) { return c != kHopStay; }));
  }
};

/// Every maximal path from (c, k) (extended while a successor is in the region).
void enumerate(const TimeTable& t, const std::vector<uint8_t>& region, uint64_t movable, CellId c,
               int k, Walk* w, std::vector<Walk>* out) {
  w->cells.push_back(t.id(c, k));
  bool extended = false;
  if (k + 1 < t.n_t) {
    for (int8_t code = 0; code <= maxMoveCode(t.lattice.dims()); ++code) {
      if (code > 0 && !((movable >> ((code - 1) / 2)) & 1)) continue;
      const CellId s = applyMove(t.lattice, c, code);
      if (s == kNoCell || !region[t.id(s, k + 1)]) continue;
      extended = true;
      w->codes.push_back(code);
      enumerate(t, region, movable, s, k + 1, w, out);
      w->codes.pop_back();
    }
  }
  if (!extended) {
    w->last = k;
    out->push_back(*w);
  }
  w->cells.pop_back();
}

TEST(SliceRecursion, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(20261215);
  RunControl control;
  for (int trial = 0; trial < 12; ++trial) {
    const TimeTable t = randomTable(rng);
    const std::vector<uint8_t> region = maskOf(t);
    const int dims = t.lattice.dims();
    // No fault, then frozen(j) for a random j.
    const int frozen = std::uniform_int_distribution<int>(0, dims - 1)(rng);
    for (uint64_t movable : {~0ull, ~(1ull << frozen)}) {
      SliceRecursion rec;
      ASSERT_TRUE(sliceRecursion(t.lattice, t.n_t, region, movable, control, &rec));
      for (StId s = 0; s < t.size(); ++s) {
        const CellId c = t.cellOf(s);
        const int k = t.sliceOf(s);
        if (!region[s]) {
          EXPECT_EQ(rec.last[s], -1);
          continue;
        }
        std::vector<Walk> walks;
        Walk w;
        enumerate(t, region, movable, c, k, &w, &walks);
        int best = -1;
        for (const Walk& x : walks) best = std::max(best, x.last);
        ASSERT_EQ(rec.last[s], best) << "trial " << trial << " cell " << c << " slice " << k;
        // The next hop: among the maximal walks, fewest changes, then smallest code sequence.
        const Walk* pick = nullptr;
        for (const Walk& x : walks) {
          if (x.last != best) continue;
          if (!pick || x.changes() < pick->changes() ||
              (x.changes() == pick->changes() && x.codes < pick->codes)) {
            pick = &x;
          }
        }
        EXPECT_EQ(rec.hop[s], pick->codes.empty() ? kHopEnd : pick->codes[0]);
        // Following the hops is such a walk.
        EXPECT_EQ(followHops(t, rec, c, k), pick->cells);
      }
    }
  }
}

/// A continuous joint (docs/semantics.md 3) in the time-extended model: a ring of 6 cells over
/// 4 slices. Cell 1 is outside at every slice and cell 0 from slice 1 on, cell 5 inside at
/// every slice. From (0, 0) the only way to the last slice is one step across the seam to cell
/// 5 (move code 1: joint 1, direction -1), then staying; on the same line without the wrap the
/// path ends at slice 0.
TEST(SliceRecursion, ContinuousJointStepsAcrossTheSeam) {
  for (const bool wraps : {true, false}) {
    TimeTable t;
    t.lattice = Lattice({{"base", 0, -kPi, kPi, wraps}}, 6, -kPi);
    ASSERT_EQ(t.lattice.cellCount(), 6u);
    t.n_t = 4;
    t.horizon = 1.0;
    t.status.assign(t.size(), CellStatus::kInside);
    for (int k = 0; k < t.n_t; ++k) {
      t.status[t.id(1, k)] = CellStatus::kOutside;
      if (k > 0) t.status[t.id(0, k)] = CellStatus::kOutside;
    }
    const std::vector<uint8_t> region = maskOf(t);
    SliceRecursion rec;
    ASSERT_TRUE(sliceRecursion(t.lattice, t.n_t, region, ~0ull, RunControl{}, &rec));
    const StId start = t.id(0, 0);
    if (!wraps) {
      EXPECT_EQ(rec.last[start], 0);
      EXPECT_EQ(rec.hop[start], kHopEnd);
      continue;
    }
    EXPECT_EQ(rec.last[start], 3);
    EXPECT_EQ(rec.hop[start], 1);
    EXPECT_EQ(followHops(t, rec, 0, 0),
              (std::vector<StId>{t.id(0, 0), t.id(5, 1), t.id(5, 2), t.id(5, 3)}));
  }
}

TEST(SliceRecursion, FtPathIsTheBestSortedPerfPathByBruteForce) {
  std::mt19937 rng(7);
  RunControl control;
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const TimeTable t = randomTable(rng);
    const std::vector<uint8_t> region = maskOf(t);
    SliceRecursion U;
    ASSERT_TRUE(sliceRecursion(t.lattice, t.n_t, region, ~0ull, control, &U));
    // Few distinct values, so that ties (and the tie rules) occur.
    std::vector<double> perf(t.size(), kNaN);
    std::uniform_int_distribution<int> level(1, 3);
    for (StId s = 0; s < t.size(); ++s) {
      if (region[s]) perf[s] = 0.25 * level(rng);
    }
    for (CellId start = 0; start < t.qCells(); start += 7) {
      if (!region[t.id(start, 0)]) continue;
      const int K = U.last[t.id(start, 0)];
      std::vector<Walk> walks;
      Walk w;
      enumerate(t, region, ~0ull, start, 0, &w, &walks);
      const Walk* pick = nullptr;
      std::vector<double> pick_sorted;
      for (const Walk& x : walks) {
        if (x.last != K) continue;
        std::vector<double> v;
        for (StId s : x.cells) v.push_back(perf[s]);
        std::sort(v.begin(), v.end());
        // Larger sorted list first; then fewer changes; then the smaller code sequence.
        const bool better =
            !pick || v > pick_sorted ||
            (v == pick_sorted && (x.changes() < pick->changes() ||
                                  (x.changes() == pick->changes() && x.codes < pick->codes)));
        if (better) {
          pick = &x;
          pick_sorted = v;
        }
      }
      ASSERT_NE(pick, nullptr);
      EXPECT_EQ(bestTimePath(
                    t, U, [&](StId s) { return perf[s]; }, start),
                pick->cells)
          << "trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

}  // namespace
}  // namespace lc::runtime
