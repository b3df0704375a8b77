#pragma once
// The stored recovery motions (paper 4.3: "the recovery motions can be stored for their timely
// use in the event of a fault"): a versioned binary file, docs/recovery_format.md. Per fault and
// cell one next-hop byte (joint*2 + (dir > 0), 0xFD violated at once, 0xFE target, 0xFF not
// applicable) and, per
// target, its L and L_lo; a header with the spec hash, the lattice and the fault list; an
// FNV-1a 64 checksum. Loading validates everything and never recomputes anything.
//
// The runtime does not write files: encodeRecoveryStore returns the bytes, and the program
// writes them atomically (src/io/atomic_file.h).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/lattice.h"
#include "runtime/exec/run_control.h"
#include "runtime/recovery/recovery_result.h"
#include "runtime/recovery/store_format.h"

namespace lc::runtime {

/// Version 4: code 0xFD (a static fault violates the task at once, L = 0; docs/semantics.md 4;
/// since version 2) and one n_d per lattice axis (version 2 files are read too).
inline constexpr uint32_t kRecoveryFormatVersion = store::kTimeFreeVersion;

/// One fault as stored: its identity and the FaultMotions the run kept (the codes, the targets
/// rebuilt on load, their L and L_lo; `violated` counted on load; sum_L and sum_L_lo are not
/// stored and stay 0).
struct StoredFault : FaultMotions {
  std::string name;
  FaultSpec::Kind kind = FaultSpec::Kind::kFrozen;
  std::vector<int> frozen;  ///< 0-based task joints (kFrozen)
};

/// A recovery path for one start cell and fault (docs/semantics.md 5).
struct StoredPath {
  std::vector<CellId> cells;  ///< start first, target last (only the start when violated)
  double L = 0;
  double L_lo = 0;
  bool violated = false;  ///< the fault violates the task at once at the start: L = 0
};

class RecoveryStore {
 public:
  uint64_t spec_hash = 0;
  double origin = 0;  ///< radians (each axis's n_d is in the lattice)
  Lattice lattice;
  std::vector<StoredFault> faults;
  uint64_t file_bytes = 0;    ///< size of the file it was decoded from
  uint64_t file_fnv1a64 = 0;  ///< FNV-1a 64 of all those bytes (checksum included)

  /// Index of the fault called `name` (spaces ignored: "frozen(2, 3)" = "frozen(2,3)"), or -1.
  int faultIndex(const std::string& name) const;
  /// The recovery motion from `start` under fault w: follows next-hop codes (eq. 11). Empty
  /// cells when the fault is not applicable at start; {start}, L = L_lo = 0 and `violated`
  /// where a static fault violates the task at once. The file was checked acyclic on load.
  StoredPath path(int w, CellId start) const;
  /// The per-cell form of fault w (next, L, L_lo per cell, components, applicable).
  FaultRecovery expand(int w) const { return expandFault(lattice, faults[w]); }
};

/// The file's bytes for the spec's faults and their recovery (result.faults in spec order).
std::string encodeRecoveryStore(const CompiledSpec& spec, const Lattice& lattice,
                                const RecoveryResult& result);

/// The size encodeRecoveryStore's bytes will have (exact; the memory guard of the write phase).
uint64_t recoveryStoreBytes(const CompiledSpec& spec, const Lattice& lattice,
                            const RecoveryResult& result);

/// Parses and validates bytes; `name` (the path) is used in messages, e.g.
/// "'out/x/recovery.lcrec' is truncated: expected 2352021 bytes, found 1000",
/// "'...' checksum mismatch: the file is corrupted". kError on any failure, also on a sound
/// version 6 (or 5, 3) file ("'...' holds a time-extended run (format version 6): it answers at a
/// time, so give one (lcrun query ... --t T)"; runtime/time/time_store.h reads those).
StageResult decodeRecoveryStore(std::string_view bytes, const std::string& name,
                                RecoveryStore* out);

/// Reads the file and decodes it ("cannot read '...': No such file or directory"). Refuses,
/// without blocking, anything that is not a regular file ("'...' is not a regular file (it is a
/// FIFO)"); reads the preamble first and refuses a file whose size disagrees with it, or that
/// is larger than this machine's memory, before reading the rest; then reads the file once into
/// one buffer of exactly its size (peak memory: the file plus its decoded next-hop codes).
StageResult loadRecoveryStore(const std::string& path, RecoveryStore* out);

/// kError "'<name>' was written for another spec (hash 0x..., this spec has 0x...)" unless the
/// hashes agree.
StageResult checkStoreSpec(const RecoveryStore& store, uint64_t spec_hash, const std::string& name);

}  // namespace lc::runtime
