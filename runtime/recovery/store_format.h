#pragma once
// The framing every version of the recovery file shares (docs/recovery_format.md): the 24-byte
// preamble (magic, version, reserved, file size), the spec hash, the lattice header, the fault
// identities (kind, name, frozen joints) and the trailing FNV-1a 64 checksum; bounds-checked
// little-endian reads and writes; reading a file without blocking. Version 4 (time-free,
// recovery_store.h) and version 6 (time-extended, runtime/time/time_store.h; version 5 the
// same before the four verdicts) add their own bodies between the header and the checksum. Versions
// 2 and 3 are the same with one n_d for every axis in the lattice header (before `grid { n_d = [..]
// }`); they are still read.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/lattice.h"
#include "runtime/exec/bytes.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime::store {

inline constexpr uint32_t kTimeFreeVersion = 4;      ///< recovery_store.h
inline constexpr uint32_t kTimeExtendedVersion = 6;  ///< runtime/time/time_store.h
/// Version 6 before the four verdicts (docs/semantics.md 3): no status 3 (mixed), and its
/// status 0 meant "a violating point was found". Read, never written.
inline constexpr uint32_t kTimeExtendedVersionThreeVerdicts = 5;
/// The versions before per-joint n_d: the same bodies, one n_d in the lattice header for every
/// axis (32-byte axis records). Read, never written by lcrun (beginFile writes them for tests).
inline constexpr uint32_t kTimeFreeVersionOneNd = 2;
inline constexpr uint32_t kTimeExtendedVersionOneNd = 3;
inline bool isTimeFreeVersion(uint32_t v) {
  return v == kTimeFreeVersion || v == kTimeFreeVersionOneNd;
}
inline bool isTimeExtendedVersion(uint32_t v) {
  return v == kTimeExtendedVersion || v == kTimeExtendedVersionThreeVerdicts ||
         v == kTimeExtendedVersionOneNd;
}
inline constexpr std::size_t kPreambleBytes = 24;  ///< magic, version, reserved, file size
/// The per-axis flags word of the lattice header (written 0 and ignored before continuous
/// joints): bit 0 marks a wrapping axis, a continuous joint whose first and last cells are face
/// neighbours (docs/semantics.md 3). Other bits are refused.
inline constexpr int32_t kAxisWraps = 1;
inline constexpr std::size_t kChecksumBytes = 8;
inline constexpr std::size_t kSizeOffset = 16;

using runtime::ByteReader;
using runtime::ByteWriter;

/// "'name'", the way messages name a file.
std::string quoted(const std::string& name);
StageResult fail(std::string message);

/// Preamble (the size patched by finishFile), spec hash and the lattice header: u32 0
/// (reserved), dims, origin, per axis (k0, count, flags, n_d, reserved, width, lo), cell count.
/// For the versions before per-joint n_d (tests only): u32 n_d, dims, origin, per axis (k0,
/// count, flags, width, lo), cell count, the lattice's axis 0 giving n_d.
void beginFile(uint32_t version, uint64_t spec_hash, double origin, const Lattice& lattice,
               ByteWriter* w);
/// Patches the file size into the preamble and appends the checksum; returns the bytes.
std::string finishFile(ByteWriter* w);

/// A fault's identity as stored: u8 kind (0 anchored, 1 static), u8[3] reserved, name, the
/// frozen joints (u32 count + u32 each, 0-based).
void putFaultIdentity(const FaultSpec& fault, ByteWriter* w);
/// Reads one; false (and *r invalidated) on a bad kind or a frozen joint >= dims.
bool getFaultIdentity(ByteReader* r, int dims, std::string* name, FaultSpec::Kind* kind,
                      std::vector<int>* frozen);

/// What a decoder needs before trusting the body: the spec hash and the lattice.
struct FileHeader {
  uint32_t version = 0;
  uint64_t spec_hash = 0;
  double origin = 0;
  Lattice lattice;
};

/// Checks the envelope (magic, a known version, size, checksum) and decodes the header up to
/// the end of the lattice; `r` is left just after it, bounded by the body (checksum excluded).
/// Messages name the file: "'F' is truncated: expected N bytes, found M", "'F' checksum
/// mismatch: the file is corrupted", "'F' has format version 7; this lcrun reads versions 4
/// and 2 (time-free) and 6, 5 and 3 (time-extended) (rerun lcrun recover or lcrun run)".
StageResult openFile(std::string_view bytes, const std::string& name, FileHeader* header,
                     ByteReader* r);

/// The file's bytes, read once, after refusing without blocking anything but a regular file,
/// a preamble that is not ours or disagrees with the file's size, and a file larger than this
/// machine's memory ("cannot read 'F': No such file or directory").
StageResult readFile(const std::string& path, std::string* bytes);

/// FNV-1a 64 of the whole file, from the stored checksum (= the FNV-1a 64 of the body).
uint64_t fileDigest(std::string_view bytes);

/// kError "'<name>' was written for another spec (hash 0x..., this spec has 0x...); rerun
/// <rerun>" unless the hashes agree.
StageResult checkSpecHash(uint64_t stored, uint64_t spec_hash, const std::string& name,
                          const std::string& rerun);

/// Fault names compared with spaces ignored ("frozen(2, 3)" = "frozen(2,3)").
bool sameFaultName(const std::string& a, const std::string& b);

}  // namespace lc::runtime::store
