#pragma once
// The backward recursion over slices (docs/semantics.md 9, paper eq. 4-7 with the time axis).
// A path steps from (c, k) to (c', k+1), c' = c (stay) or a face neighbour of c along a
// movable joint, both in the region. U(c, k) = the end (k'+1)*tau of the last slice a path from
// (c, k) reaches: U(c, n_t-1) = T, U(c, k) = max((k+1)*tau, max over successors U(s)).
// Stored as the last slice index k' (U = (k'+1)*tau), -1 outside the region.
//
// Next hop: a successor attaining the maximum; ties go to the one whose optimal continuation
// has the fewest cell changes, then stay before move, then joint ascending, -1 before +1 --
// exactly the ascending order of the move codes below.

#include <cstdint>
#include <span>
#include <vector>

#include "runtime/exec/run_control.h"
#include "runtime/time/time_table.h"

namespace lc::runtime {

/// Move codes of a next hop: kHopEnd (no successor: the last slice, or none in the region),
/// kHopStay, or 1 + 2*j + (dir > 0) for a step along joint j (0-based) in direction dir.
inline constexpr int8_t kHopEnd = -1;
inline constexpr int8_t kHopStay = 0;
inline constexpr int8_t moveCode(int joint, int dir) {
  return static_cast<int8_t>(1 + 2 * joint + (dir > 0 ? 1 : 0));
}
/// The q-cell a move code leads to from c (kNoCell across the lattice's border).
CellId applyMove(const Lattice& lattice, CellId c, int8_t code);
/// Highest move code for `dims` joints.
inline constexpr int8_t maxMoveCode(int dims) { return static_cast<int8_t>(2 * dims); }

/// U (or L under a fault) and next hops for every space-time cell of one region.
struct SliceRecursion {
  std::vector<int16_t> last;  ///< per space-time cell: last slice reachable; -1 outside region
  std::vector<int8_t> hop;    ///< per space-time cell: move code (kHopEnd outside the region)
};

/// region[id] != 0: the space-time cells of the graph (ids as TimeTable::id). movable bit j:
/// joint j may move (a frozen set clears its joints' bits). Parallel within a slice over
/// q-cells; the result does not depend on control.threads. False if stopped by control.
bool sliceRecursion(const Lattice& lattice, int n_t, std::span<const uint8_t> region,
                    uint64_t movable, const RunControl& control, SliceRecursion* out);

}  // namespace lc::runtime
