#pragma once
// The stored recovery motions of a time-extended run (docs/semantics.md 9): recovery file
// format version 6 (docs/recovery_format.md; version 3 before per-joint n_d, still read), the
// framing of version 4 (the preamble, spec hash, lattice header, fault identities and checksum
// of runtime/recovery/store_format.h) with
// a time axis: n_t and the horizon T (slice k = [k*T/n_t, (k+1)*T/n_t]), then per space-time
// cell (ids slice-major, k * N + c as time_table.h) one status byte, one U next-hop code and
// one next-hop code per fault. The last slice a motion reaches (U, L) is not stored: it is the
// slice where following the codes ends, recomputed on load in one backward pass.
//
// Like version 4 the runtime returns bytes and never writes files; loading validates the
// structure (every hop one slice later, to a cell of the region, along a joint the fault
// leaves free) and recomputes no verdict.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/lattice.h"
#include "runtime/exec/run_control.h"
#include "runtime/time/time_recovery.h"
#include "runtime/time/time_table.h"

namespace lc::runtime {

/// Codes of a version 6 (and 5, 3) file besides the move codes of slice_recursion.h (0 stay, 1 +
/// 2*j + (dir > 0) a step along joint j): the motion ends here (its last slice), a static fault
/// violates the task at once here (L = 0), not in the region (not inside the task).
inline constexpr uint8_t kTimeCodeEnd = 0xFE;
inline constexpr uint8_t kTimeCodeViolated = 0xFD;
inline constexpr uint8_t kTimeCodeNotInside = 0xFF;

/// One recursion as stored: U (no fault) or one fault's L.
struct TimeStoredRecursion {
  std::string name;  ///< the fault's name ("" for U)
  FaultSpec::Kind kind = FaultSpec::Kind::kFrozen;
  std::vector<int> frozen;    ///< 0-based task joints (kFrozen)
  uint64_t violated = 0;      ///< cells with kTimeCodeViolated
  std::vector<uint8_t> code;  ///< per space-time cell
  std::vector<int16_t> last;  ///< per space-time cell: last slice reached, -1 (L = 0 / n/a)
};

/// A recovery motion from one space-time cell (docs/semantics.md 9).
struct TimeStoredPath {
  std::vector<CellId> cells;  ///< q-cells, the start first (only the start when violated)
  std::vector<int> slices;    ///< the slice of each, one more per hop
  double L = 0;               ///< end of the last slice reached; 0 when violated
  bool violated = false;
};

class TimeRecoveryStore {
 public:
  uint64_t spec_hash = 0;
  double origin = 0;  ///< radians (each axis's n_d is in the lattice)
  Lattice lattice;
  int n_t = 0;
  double horizon = 0;              ///< T
  std::vector<CellStatus> status;  ///< per space-time cell
  TimeStoredRecursion U;
  std::vector<TimeStoredRecursion> faults;  ///< in spec order
  uint64_t file_bytes = 0;
  uint64_t file_fnv1a64 = 0;

  uint64_t qCells() const { return lattice.cellCount64(); }
  StId id(CellId c, int k) const { return static_cast<StId>(k) * qCells() + c; }
  /// As TimeTable::tLo / tHi: k*T/n_t, (k+1)*T/n_t.
  double tLo(int k) const { return k * horizon / n_t; }
  double tHi(int k) const { return (k + 1) * horizon / n_t; }
  /// The slice holding t in [0, T]; on a slice edge the later slice (as a point on a face of
  /// q-cells goes to the cell above), T itself in the last. -1 outside [0, T] or NaN.
  int sliceAt(double t) const;
  /// Index of the fault called `name` (spaces ignored), or -1.
  int faultIndex(const std::string& name) const;
  /// The end of the last slice a recursion reaches from (c, k): (last+1)*T/n_t, 0 for -1.
  double endTime(int16_t last) const { return last < 0 ? 0.0 : tHi(last); }
  /// The motion from (c, k) under recursion `rec` (U or a fault); empty cells where (c, k) is
  /// not inside.
  TimeStoredPath path(const TimeStoredRecursion& rec, CellId c, int k) const;
  /// L_w at (c, k) as a last slice and the worst fault (the first attaining the minimum,
  /// docs/semantics.md 9); {U's last, -1} without faults. (c, k) must be inside.
  std::pair<int16_t, int> worst(CellId c, int k) const;
};

/// The file's bytes for a time-extended run (rec.faults in spec.faults order).
std::string encodeTimeRecoveryStore(const CompiledSpec& spec, const TimeTable& table,
                                    const TimeRecoveryResult& rec);

/// The exact size encodeTimeRecoveryStore's bytes will have (the write phase's memory guard).
uint64_t timeRecoveryStoreBytes(const CompiledSpec& spec, const TimeTable& table);

/// Parses and validates; messages name the file as decodeRecoveryStore's do. A sound version 4
/// (or 2) file is refused: "'F' holds a time-free run (format version 4): it has no time axis,
/// query it without --t".
StageResult decodeTimeRecoveryStore(std::string_view bytes, const std::string& name,
                                    TimeRecoveryStore* out);

/// Reads (as loadRecoveryStore: regular files only, without blocking, bounded) and decodes.
StageResult loadTimeRecoveryStore(const std::string& path, TimeRecoveryStore* out);

}  // namespace lc::runtime
