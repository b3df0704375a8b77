#pragma once
// The decomposition's result (docs/semantics.md 3): a verdict and utility bounds for every cell of
// the lattice. Struct-of-arrays so the hot loops of recovery and paths stay in cache.

#include <cstdint>
#include <vector>

#include "runtime/cells/lattice.h"

namespace lc::runtime {

/// A cell's verdict, named for what it proves (docs/semantics.md 3): kInside, every point
/// satisfies the task (proved, or fast mode's evidence); kOutside, no point does (an interval
/// lower bound of phi > 0 over the cell); kMixed, a point where the task holds and one where
/// it fails were both found; kUnknown, none of these.
enum class CellStatus : uint8_t { kOutside = 0, kInside = 1, kUnknown = 2, kMixed = 3 };
const char* statusName(CellStatus s);  ///< "outside", "inside", "unknown", "mixed"
/// Whether a byte read from a file or a message is a CellStatus.
inline bool isCellStatus(uint8_t v) { return v <= static_cast<uint8_t>(CellStatus::kMixed); }

inline constexpr uint16_t kNoDeciding = 0xffff;

struct CellTable {
  Lattice lattice;
  std::vector<CellStatus> status;  ///< per cell
  std::vector<double> util_lo;     ///< per cell; NaN unless inside (min of util over the cell)
  std::vector<double> util_hi;     ///< per cell; NaN unless inside (max of util over the cell)
  /// Per cell when kept (DecomposeOptions::keep_deciding, else empty): the task formula's node
  /// of the literal that decided a cell that is not inside (the largest margin at the point of
  /// the largest phi found), kNoDeciding for inside cells and where none was found.
  std::vector<uint16_t> deciding;

  bool inside(CellId c) const { return status[c] == CellStatus::kInside; }
};

}  // namespace lc::runtime
