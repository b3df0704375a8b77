#pragma once
// Synthetic cell tables for the recovery tests: a lattice from joint limits, statuses and
// utilities set by hand or at random. No front end, no decomposition.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ir/units.h"
#include "runtime/cells/cell_table.h"

namespace lc::runtime::testing {

/// A lattice of n_d cells per turn with counts[j] cells on joint j, starting at -180 deg. The
/// joints listed in `continuous` wrap (docs/semantics.md 3): they hold n_d cells whatever
/// counts[j] says.
inline Lattice boxLattice(const std::vector<int>& counts, int n_d,
                          const std::vector<int>& continuous = {}) {
  std::vector<JointSpec> joints;
  const double w = 360.0 / n_d;
  for (std::size_t j = 0; j < counts.size(); ++j) {
    const bool wraps =
        std::find(continuous.begin(), continuous.end(), static_cast<int>(j)) != continuous.end();
    joints.push_back({"q[" + std::to_string(j + 1) + "]", static_cast<int>(j), -180.0 * kDegToRad,
                      (-180.0 + counts[j] * w) * kDegToRad, wraps});
  }
  return Lattice(joints, n_d, -kPi);
}

/// Every cell inside with util_lo = util_hi = 0.
inline CellTable allInside(const Lattice& lattice) {
  CellTable t;
  t.lattice = lattice;
  const std::size_t n = lattice.cellCount();
  t.status.assign(n, CellStatus::kInside);
  t.util_lo.assign(n, 0.0);
  t.util_hi.assign(n, 0.0);
  return t;
}

inline void setOutside(CellTable* t, CellId c) {
  t->status[c] = CellStatus::kOutside;
  t->util_lo[c] = kNaN;
  t->util_hi[c] = kNaN;
}

/// Random statuses (inside with probability p_inside, else outside or unknown) and utilities
/// drawn from a few levels so that ties (several targets per component) are common, on the
/// given lattice.
inline CellTable randomTable(const Lattice& lattice, double p_inside, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> level(0, 5);
  CellTable t = allInside(lattice);
  for (CellId c = 0; c < t.lattice.cellCount(); ++c) {
    if (unit(rng) >= p_inside) {
      setOutside(&t, c);
      if (unit(rng) < 0.3) t.status[c] = CellStatus::kUnknown;
      continue;
    }
    const double hi = level(rng) / 5.0;
    // Within 1e-12 of a level still counts as that level's target.
    t.util_hi[c] = hi - (unit(rng) < 0.2 ? 4e-13 : 0.0);
    t.util_lo[c] = hi - 0.3 * unit(rng);
  }
  return t;
}

/// The same on boxLattice(counts, 12, continuous): joints listed in `continuous` wrap and hold
/// 12 cells (n_d = 12).
inline CellTable randomTable(const std::vector<int>& counts, double p_inside, uint32_t seed,
                             const std::vector<int>& continuous = {}) {
  return randomTable(boxLattice(counts, 12, continuous), p_inside, seed);
}

}  // namespace lc::runtime::testing
