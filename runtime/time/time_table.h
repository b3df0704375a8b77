#pragma once
// The time-extended decomposition's result (docs/semantics.md 9): a verdict for every space-time
// cell (c, k) = q-cell c (the lattice of docs/semantics.md 3) x slice k = [k*tau, (k+1)*tau] of
// [0, T]. Space-time ids are slice-major: id = k * N + c, N = lattice.cellCount(), so one
// slice is a contiguous block (the backward recursion walks slices).

#include <cstdint>
#include <vector>

#include "runtime/cells/cell_table.h"
#include "runtime/cells/lattice.h"

namespace lc::runtime {

using StId = uint64_t;

struct TimeTable {
  Lattice lattice;
  int n_t = 0;
  double horizon = 1.0;            ///< T
  std::vector<CellStatus> status;  ///< per space-time cell

  double tau() const { return horizon / n_t; }
  uint64_t qCells() const { return lattice.cellCount64(); }
  uint64_t size() const { return qCells() * static_cast<uint64_t>(n_t); }
  StId id(CellId c, int k) const { return static_cast<StId>(k) * qCells() + c; }
  CellId cellOf(StId s) const { return static_cast<CellId>(s % qCells()); }
  int sliceOf(StId s) const { return static_cast<int>(s / qCells()); }
  bool inside(CellId c, int k) const { return status[id(c, k)] == CellStatus::kInside; }
  /// Slice k's time interval [t_lo, t_hi], as k*T/n_t (correctly rounded: 3*1/10 is the
  /// double 0.3, as the spec writes it, where 3*tau would be 0.30000000000000004 and miss a
  /// window `t <= 0.3`).
  double tLo(int k) const { return k * horizon / n_t; }
  double tHi(int k) const { return (k + 1) * horizon / n_t; }
};

/// The q-cell table of one slice (inside iff (c, k) is inside; util bounds NaN), for the
/// helpers written against a CellTable (snapping).
CellTable sliceTable(const TimeTable& table, int k);

}  // namespace lc::runtime
