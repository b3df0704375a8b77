#include "runtime/recovery/recovery_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace lc::runtime {

static_assert(std::endian::native == std::endian::little,
              "the recovery file is little-endian; add byte swapping for this host");

namespace {

constexpr char kMagic[8] = {'L', 'C', 'R', 'E', 'C', '\r', '\n', '\x1a'};
constexpr std::size_t kPreambleBytes = 24;  // magic, version, reserved, file size
constexpr std::size_t kChecksumBytes = 8;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class ByteWriter {
 public:
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes_.append(b, sizeof(T));
  }
  void putBytes(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  void putString(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes_ += s;
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// Bounds-checked reads; after the first failure every read fails and returns zeros.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
  template <class T>
  T get() {
    T v{};
    if (ok_ && pos_ + sizeof(T) <= bytes_.size()) {
      std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
      pos_ += sizeof(T);
    } else {
      ok_ = false;
    }
    return v;
  }
  std::string_view getBytes(std::size_t n) {
    if (!ok_ || n > bytes_.size() - pos_) {
      ok_ = false;
      return {};
    }
    pos_ += n;
    return bytes_.substr(pos_ - n, n);
  }
  std::string getString(std::size_t max_len) {
    const auto n = get<uint32_t>();
    if (n > max_len) ok_ = false;
    return std::string(getBytes(ok_ ? n : 0));
  }
  bool ok() const { return ok_; }
  void invalidate() { ok_ = false; }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  bool ok_ = true;
};

std::string quoted(const std::string& name) { return "'" + name + "'"; }

std::string hex64(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(v));
  return b;
}

StageResult fail(std::string message) { return {StageStatus::kError, std::move(message)}; }

/// The next-hop code of `next` from c: the joint and direction of the face step.
bool nextHopCode(const Lattice& lat, CellId c, int32_t next, uint8_t* code) {
  if (next == kRecTarget) {
    *code = kCodeTarget;
    return true;
  }
  if (next == kRecNotApplicable) {
    *code = kCodeNotApplicable;
    return true;
  }
  if (next == kRecViolated) {
    *code = kCodeViolated;
    return true;
  }
  const int64_t delta = static_cast<int64_t>(next) - static_cast<int64_t>(c);
  const int dir = delta > 0 ? 1 : -1;
  for (int j = 0; j < lat.dims(); ++j) {
    if (static_cast<uint64_t>(delta * dir) == lat.stride(j) &&
        lat.neighbour(c, j, dir) == static_cast<CellId>(next)) {
      *code = static_cast<uint8_t>(j * 2 + (dir > 0 ? 1 : 0));
      return true;
    }
  }
  return false;
}

/// The cell a code points to, or kNoCell (violated, target, n/a, or off the lattice).
CellId codeTarget(const Lattice& lat, CellId c, uint8_t code) {
  if (code >= kCodeViolated) return kNoCell;
  const int j = code >> 1;
  if (j >= lat.dims()) return kNoCell;
  return lat.neighbour(c, j, (code & 1) ? 1 : -1);
}

void encodeHeader(const CompiledSpec& spec, const Lattice& lattice, const RecoveryResult& result,
                  ByteWriter* w) {
  w->putBytes(kMagic, sizeof kMagic);
  w->put<uint32_t>(kRecoveryFormatVersion);
  w->put<uint32_t>(0);  // reserved
  w->put<uint64_t>(0);  // file size, patched at the end
  w->put<uint64_t>(spec.hash);
  w->put<uint32_t>(static_cast<uint32_t>(spec.grid.n_d));
  w->put<uint32_t>(static_cast<uint32_t>(lattice.dims()));
  w->put<double>(spec.grid.origin);
  for (int j = 0; j < lattice.dims(); ++j) {
    const LatticeAxis& ax = lattice.axis(j);
    w->put<int64_t>(ax.k0);
    w->put<int32_t>(ax.count);
    w->put<int32_t>(0);  // reserved
    w->put<double>(ax.width);
    w->put<double>(ax.lo);
  }
  w->put<uint64_t>(lattice.cellCount64());
  w->put<uint32_t>(static_cast<uint32_t>(spec.faults.size()));
  for (std::size_t f = 0; f < spec.faults.size(); ++f) {
    const FaultSpec& fs = spec.faults[f];
    const FaultRecovery& fr = result.faults[f];
    w->put<uint8_t>(fs.kind == FaultSpec::Kind::kFrozen ? 0 : 1);
    w->putBytes("\0\0\0", 3);  // reserved
    w->putString(fs.name);
    w->put<uint32_t>(static_cast<uint32_t>(fs.frozen.size()));
    for (int j : fs.frozen) w->put<uint32_t>(static_cast<uint32_t>(j));
    w->put<uint32_t>(fr.components);
    w->put<uint64_t>(fr.applicable);
    w->put<uint64_t>(static_cast<uint64_t>(std::count(fr.next.begin(), fr.next.end(), kRecTarget)));
  }
}

}  // namespace

uint64_t fnv1a64(std::string_view bytes, uint64_t state) {
  uint64_t h = state;
  for (const char ch : bytes) {
    h ^= static_cast<uint8_t>(ch);
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t recoveryStoreBytes(const CompiledSpec& spec, const Lattice& lattice,
                            const RecoveryResult& result) {
  ByteWriter header;
  encodeHeader(spec, lattice, result, &header);
  uint64_t bytes = header.bytes().size() + kChecksumBytes;
  for (const FaultRecovery& fr : result.faults) {
    const auto targets = static_cast<uint64_t>(std::count(fr.next.begin(), fr.next.end(), kRecTarget));
    bytes += lattice.cellCount64() + targets * 2 * sizeof(double);
  }
  return bytes;
}

std::string encodeRecoveryStore(const CompiledSpec& spec, const Lattice& lattice,
                                const RecoveryResult& result) {
  const std::size_t n = lattice.cellCount();
  ByteWriter w;
  w.bytes().reserve(recoveryStoreBytes(spec, lattice, result));  // one allocation, no doubling
  encodeHeader(spec, lattice, result, &w);
  std::vector<uint8_t> code(n);
  for (const FaultRecovery& fr : result.faults) {
    for (std::size_t c = 0; c < n; ++c) {
      if (!nextHopCode(lattice, static_cast<CellId>(c), fr.next[c], &code[c])) {
        // The recovery result's invariant (a next hop is a face neighbour) is broken.
        throw std::logic_error("recovery store: next hop of cell " + std::to_string(c) +
                               " is not a face neighbour");
      }
    }
    w.putBytes(code.data(), n);
    for (std::size_t c = 0; c < n; ++c) {  // eq. 11: the longevity data lives at the targets
      if (fr.next[c] != kRecTarget) continue;
      w.put<double>(fr.L[c]);
      w.put<double>(fr.L_lo[c]);
    }
  }
  std::string& bytes = w.bytes();
  const uint64_t size = bytes.size() + kChecksumBytes;
  std::memcpy(bytes.data() + 16, &size, sizeof size);
  const uint64_t sum = fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return std::move(bytes);
}

namespace {

/// The lattice stored in the header, rebuilt and compared axis by axis.
StageResult decodeLattice(ByteReader* r, const std::string& what, RecoveryStore* out) {
  out->n_d = static_cast<int>(r->get<uint32_t>());
  const auto dims = r->get<uint32_t>();
  out->origin = r->get<double>();
  if (!r->ok() || out->n_d <= 0 || dims == 0 || dims > 126) {
    return fail(what + " is corrupted: bad lattice header");
  }
  std::vector<LatticeAxis> axes(dims);
  std::vector<JointSpec> joints(dims);
  for (uint32_t j = 0; j < dims; ++j) {
    axes[j].k0 = r->get<int64_t>();
    axes[j].count = r->get<int32_t>();
    r->get<int32_t>();
    axes[j].width = r->get<double>();
    axes[j].lo = r->get<double>();
    joints[j] = {"q[" + std::to_string(j + 1) + "]", static_cast<int>(j), axes[j].lo,
                 axes[j].lo + axes[j].count * axes[j].width};
  }
  const auto cells = r->get<uint64_t>();
  if (!r->ok()) return fail(what + " is corrupted: bad lattice header");
  out->lattice = Lattice(joints, out->n_d, out->origin);
  for (uint32_t j = 0; j < dims; ++j) {
    const LatticeAxis& ax = out->lattice.axis(static_cast<int>(j));
    if (ax.k0 != axes[j].k0 || ax.count != axes[j].count ||
        std::abs(ax.width - axes[j].width) > 1e-12) {
      return fail(what + " is corrupted: its lattice axis " + std::to_string(j + 1) +
                  " does not match n_d and the origin");
    }
  }
  if (out->lattice.cellCount64() != cells || cells > 0x7fffffffu) {
    return fail(what + " is corrupted: its cell count does not match its lattice");
  }
  return {};
}

StageResult decodeFaultHeaders(ByteReader* r, const std::string& what, RecoveryStore* out,
                               std::vector<uint64_t>* n_targets) {
  const auto n_faults = r->get<uint32_t>();
  if (!r->ok() || n_faults > 0x7fff) return fail(what + " is corrupted: bad fault count");
  out->faults.resize(n_faults);
  n_targets->resize(n_faults);
  for (StoredFault& f : out->faults) {
    const auto kind = r->get<uint8_t>();
    r->getBytes(3);
    f.kind = kind == 0 ? FaultSpec::Kind::kFrozen : FaultSpec::Kind::kStatic;
    f.name = r->getString(4096);
    const auto n_frozen = r->get<uint32_t>();
    if (kind > 1 || n_frozen > static_cast<uint32_t>(out->lattice.dims())) r->invalidate();
    for (uint32_t k = 0; k < n_frozen && r->ok(); ++k) {
      f.frozen.push_back(static_cast<int>(r->get<uint32_t>()));
      if (f.frozen.back() >= out->lattice.dims()) r->invalidate();
    }
    f.components = r->get<uint32_t>();
    f.applicable = r->get<uint64_t>();
    (*n_targets)[&f - out->faults.data()] = r->get<uint64_t>();
    if (!r->ok()) return fail(what + " is corrupted: bad fault list");
  }
  return {};
}

/// Every code must be a face step to an applicable cell along a joint the fault leaves free,
/// and following codes must end at a target (no cycles), so path() always terminates.
StageResult validateCodes(const Lattice& lat, const StoredFault& f, const std::string& what) {
  const std::size_t n = f.code.size();
  uint64_t applicable = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const uint8_t code = f.code[c];
    if (code == kCodeNotApplicable) continue;
    if (code == kCodeViolated) {
      if (f.kind != FaultSpec::Kind::kStatic) {
        return fail(what + " is corrupted: anchored fault '" + f.name +
                    "' marks cell " + std::to_string(c) + " violated");
      }
      continue;
    }
    ++applicable;
    if (code == kCodeTarget) continue;
    const CellId t = codeTarget(lat, static_cast<CellId>(c), code);
    const bool frozen_axis =
        std::find(f.frozen.begin(), f.frozen.end(), code >> 1) != f.frozen.end();
    // A next hop leads to a cell with a recovery motion (a target or another hop).
    const bool dead_end = t != kNoCell && (f.code[t] == kCodeNotApplicable ||
                                           f.code[t] == kCodeViolated);
    if (t == kNoCell || frozen_axis || dead_end) {
      return fail(what + " is corrupted: fault '" + f.name + "' has a bad next hop at cell " +
                  std::to_string(c));
    }
  }
  if (applicable != f.applicable) {
    return fail(what + " is corrupted: fault '" + f.name + "' applicable count mismatch");
  }
  std::vector<uint8_t> state(n, 0);  // 0 unseen, 1 on the current chain, 2 ends at a target
  std::vector<CellId> chain;
  for (std::size_t c0 = 0; c0 < n; ++c0) {
    chain.clear();
    CellId c = static_cast<CellId>(c0);
    while (f.code[c] < kCodeViolated && state[c] == 0) {
      state[c] = 1;
      chain.push_back(c);
      c = codeTarget(lat, c, f.code[c]);
    }
    if (state[c] == 1) {
      return fail(what + " is corrupted: fault '" + f.name + "' has a cycle at cell " +
                  std::to_string(c));
    }
    for (CellId v : chain) state[v] = 2;
  }
  return {};
}

StageResult decodeFaultBodies(ByteReader* r, const std::string& what,
                              const std::vector<uint64_t>& n_targets, RecoveryStore* out) {
  const std::size_t n = out->lattice.cellCount();
  for (std::size_t w = 0; w < out->faults.size(); ++w) {
    StoredFault& f = out->faults[w];
    const std::string_view code = r->getBytes(n);
    if (!r->ok()) return fail(what + " is corrupted: fault data too short");
    f.code.assign(code.begin(), code.end());
    for (std::size_t c = 0; c < n; ++c) {
      if (f.code[c] == kCodeTarget) f.targets.push_back(static_cast<CellId>(c));
    }
    if (f.targets.size() != n_targets[w]) {
      return fail(what + " is corrupted: fault '" + f.name + "' target count mismatch");
    }
    f.target_L.resize(f.targets.size());
    f.target_L_lo.resize(f.targets.size());
    for (std::size_t k = 0; k < f.targets.size(); ++k) {
      f.target_L[k] = r->get<double>();
      f.target_L_lo[k] = r->get<double>();
    }
    if (!r->ok()) return fail(what + " is corrupted: fault data too short");
    if (StageResult v = validateCodes(out->lattice, f, what); !v.ok()) return v;
  }
  return {};
}

/// Magic, version and the size the preamble states against the file's size `file_bytes`:
/// `head` holds the file's first bytes (at least kPreambleBytes when the file has them).
StageResult checkPreamble(std::string_view head, uint64_t file_bytes, const std::string& what) {
  if (head.size() < sizeof kMagic || std::memcmp(head.data(), kMagic, sizeof kMagic) != 0) {
    return fail(what + " is not an lcrun recovery file (bad magic)");
  }
  if (file_bytes < kPreambleBytes) {
    return fail(what + " is truncated: expected at least " + std::to_string(kPreambleBytes) +
                " bytes, found " + std::to_string(file_bytes));
  }
  ByteReader r(head, sizeof kMagic);
  const auto version = r.get<uint32_t>();
  r.get<uint32_t>();
  const auto size = r.get<uint64_t>();
  if (version != kRecoveryFormatVersion) {
    return fail(what + " has format version " + std::to_string(version) + "; this lcrun reads " +
                "version " + std::to_string(kRecoveryFormatVersion) + " (rerun lcrun recover)");
  }
  if (file_bytes < size) {
    return fail(what + " is truncated: expected " + std::to_string(size) + " bytes, found " +
                std::to_string(file_bytes));
  }
  if (file_bytes > size || size < kPreambleBytes + kChecksumBytes) {
    return fail(what + " has " + std::to_string(file_bytes) + " bytes where its header says " +
                std::to_string(size) + ": the file is corrupted");
  }
  return {};
}

/// Size, version and checksum, before anything in the file is trusted.
StageResult checkEnvelope(std::string_view bytes, const std::string& what) {
  if (StageResult e = checkPreamble(bytes, bytes.size(), what); !e.ok()) return e;
  const uint64_t size = bytes.size();
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + size - kChecksumBytes, sizeof stored);
  if (fnv1a64(bytes.substr(0, size - kChecksumBytes)) != stored) {
    return fail(what + " checksum mismatch: the file is corrupted");
  }
  return {};
}

}  // namespace

StageResult decodeRecoveryStore(std::string_view bytes, const std::string& name,
                                RecoveryStore* out) {
  const std::string what = quoted(name);
  if (StageResult e = checkEnvelope(bytes, what); !e.ok()) return e;
  *out = RecoveryStore{};
  const std::string_view body = bytes.substr(0, bytes.size() - kChecksumBytes);
  ByteReader r(body, kPreambleBytes);
  out->spec_hash = r.get<uint64_t>();
  if (StageResult e = decodeLattice(&r, what, out); !e.ok()) return e;
  std::vector<uint64_t> n_targets;
  if (StageResult e = decodeFaultHeaders(&r, what, out, &n_targets); !e.ok()) return e;
  if (StageResult e = decodeFaultBodies(&r, what, n_targets, out); !e.ok()) return e;
  if (r.pos() != body.size()) return fail(what + " is corrupted: unexpected bytes at the end");
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body.size(), sizeof stored);
  out->file_bytes = bytes.size();
  out->file_fnv1a64 = fnv1a64(bytes.substr(body.size()), stored);  // stored = FNV of the body
  return {};
}

namespace {

const char* fileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "a special file";
}

/// Reads exactly `n` bytes at the file's current offset into dst; false on error or early end.
bool readExactly(int fd, char* dst, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = ::read(fd, dst + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    done += static_cast<std::size_t>(k);
  }
  return true;
}

StageResult loadOpened(int fd, const std::string& path, RecoveryStore* out) {
  const std::string what = quoted(path);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail("cannot read " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    return fail(what + " is not a regular file (it is " + fileKind(st.st_mode) + ")");
  }
  const uint64_t file_bytes = static_cast<uint64_t>(st.st_size);
  std::string bytes(std::min<uint64_t>(file_bytes, kPreambleBytes), '\0');
  if (!readExactly(fd, bytes.data(), bytes.size())) {
    return fail("cannot read " + what + ": " + std::strerror(errno));
  }
  if (StageResult e = checkPreamble(bytes, file_bytes, what); !e.ok()) return e;
  const uint64_t memory =
      static_cast<uint64_t>(::sysconf(_SC_PHYS_PAGES)) * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
  if (file_bytes > memory) {
    return fail(what + " has " + std::to_string(file_bytes) + " bytes, more than this machine's " +
                std::to_string(memory) + " bytes of memory");
  }
  bytes.resize(static_cast<std::size_t>(file_bytes));
  if (!readExactly(fd, bytes.data() + kPreambleBytes, bytes.size() - kPreambleBytes)) {
    return fail("cannot read " + what + ": " + (errno != 0 ? std::strerror(errno) : "it shrank"));
  }
  return decodeRecoveryStore(bytes, path, out);
}

}  // namespace

StageResult loadRecoveryStore(const std::string& path, RecoveryStore* out) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once, and fstat refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail("cannot read " + quoted(path) + ": " + std::strerror(errno));
  errno = 0;
  StageResult r = loadOpened(fd, path, out);
  ::close(fd);
  return r;
}

StageResult checkStoreSpec(const RecoveryStore& store, uint64_t spec_hash,
                           const std::string& name) {
  if (store.spec_hash == spec_hash) return {};
  return fail(quoted(name) + " was written for another spec (hash " + hex64(store.spec_hash) +
              ", this spec has " + hex64(spec_hash) + "); rerun lcrun recover");
}

int RecoveryStore::faultIndex(const std::string& name) const {
  auto squeeze = [](std::string s) {
    s.erase(std::remove_if(s.begin(), s.end(), [](unsigned char ch) { return std::isspace(ch); }),
            s.end());
    return s;
  };
  const std::string key = squeeze(name);
  for (std::size_t w = 0; w < faults.size(); ++w) {
    if (squeeze(faults[w].name) == key) return static_cast<int>(w);
  }
  return -1;
}

StoredPath RecoveryStore::path(int w, CellId start) const {
  const StoredFault& f = faults[w];
  StoredPath p;
  if (start >= f.code.size() || f.code[start] == kCodeNotApplicable) return p;
  CellId c = start;
  p.cells.push_back(c);
  if (f.code[start] == kCodeViolated) {  // docs/semantics.md 4: violated at once, L = 0
    p.violated = true;
    return p;
  }
  while (f.code[c] != kCodeTarget) {  // eq. 11: follow the next hops to the target
    c = codeTarget(lattice, c, f.code[c]);
    p.cells.push_back(c);
  }
  const auto k = std::lower_bound(f.targets.begin(), f.targets.end(), c) - f.targets.begin();
  p.L = f.target_L[k];
  p.L_lo = f.target_L_lo[k];
  return p;
}

FaultRecovery RecoveryStore::expand(int w) const {
  const StoredFault& f = faults[w];
  const std::size_t n = f.code.size();
  FaultRecovery out;
  out.next.assign(n, kRecNotApplicable);
  out.L.assign(n, kNaN);
  out.L_lo.assign(n, kNaN);
  out.components = f.components;
  out.applicable = f.applicable;
  std::vector<int64_t> target_index(n, -1);  // memo: index into f.targets of c's target
  for (std::size_t k = 0; k < f.targets.size(); ++k) target_index[f.targets[k]] = k;
  std::vector<CellId> chain;
  for (std::size_t c0 = 0; c0 < n; ++c0) {
    if (f.code[c0] == kCodeNotApplicable) continue;
    if (f.code[c0] == kCodeViolated) {
      out.next[c0] = kRecViolated;
      out.L[c0] = out.L_lo[c0] = 0;
      ++out.violated;
      continue;
    }
    chain.clear();
    CellId c = static_cast<CellId>(c0);
    while (target_index[c] < 0) {
      chain.push_back(c);
      c = codeTarget(lattice, c, f.code[c]);
    }
    for (CellId v : chain) target_index[v] = target_index[c];
    const int64_t k = target_index[c0];
    out.next[c0] = f.code[c0] == kCodeTarget
                       ? kRecTarget
                       : static_cast<int32_t>(codeTarget(lattice, static_cast<CellId>(c0), f.code[c0]));
    out.L[c0] = f.target_L[k];
    out.L_lo[c0] = f.target_L_lo[k];
  }
  return out;
}

}  // namespace lc::runtime
