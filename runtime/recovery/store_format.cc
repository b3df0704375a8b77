#include "runtime/recovery/store_format.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>

#include "ir/text.h"

namespace lc::runtime::store {

namespace {

constexpr char kMagic[8] = {'L', 'C', 'R', 'E', 'C', '\r', '\n', '\x1a'};

bool knownVersion(uint32_t v) { return isTimeFreeVersion(v) || isTimeExtendedVersion(v); }

/// Whether the lattice header of version v has one n_d per axis (versions 4, 5 and 6).
bool ndPerAxis(uint32_t v) {
  return v == kTimeFreeVersion || v == kTimeExtendedVersion ||
         v == kTimeExtendedVersionThreeVerdicts;
}

/// Magic, version and the size the preamble states against the file's size `file_bytes`:
/// `head` holds the file's first bytes (at least kPreambleBytes when the file has them).
StageResult checkPreamble(std::string_view head, uint64_t file_bytes, const std::string& what,
                          uint32_t* version) {
  if (head.size() < sizeof kMagic || std::memcmp(head.data(), kMagic, sizeof kMagic) != 0) {
    return fail(what + " is not an lcrun recovery file (bad magic)");
  }
  if (file_bytes < kPreambleBytes) {
    return fail(what + " is truncated: expected at least " + std::to_string(kPreambleBytes) +
                " bytes, found " + std::to_string(file_bytes));
  }
  ByteReader r(head, sizeof kMagic);
  *version = r.get<uint32_t>();
  r.get<uint32_t>();
  const auto size = r.get<uint64_t>();
  if (!knownVersion(*version)) {
    return fail(what + " has format version " + std::to_string(*version) +
                "; this lcrun reads versions " + std::to_string(kTimeFreeVersion) + " and " +
                std::to_string(kTimeFreeVersionOneNd) + " (time-free) and " +
                std::to_string(kTimeExtendedVersion) + ", " +
                std::to_string(kTimeExtendedVersionThreeVerdicts) + " and " +
                std::to_string(kTimeExtendedVersionOneNd) +
                " (time-extended) (rerun lcrun recover or lcrun run)");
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

/// The lattice stored in the header, rebuilt and compared axis by axis. Versions 2 and 3 hold
/// one n_d for every axis, versions 4 and 5 one per axis (the header word is then reserved).
StageResult decodeLattice(ByteReader* r, const std::string& what, FileHeader* out) {
  const bool per_axis = ndPerAxis(out->version);
  const auto n_d_all = static_cast<int64_t>(r->get<uint32_t>());
  const auto dims = r->get<uint32_t>();
  out->origin = r->get<double>();
  if (!r->ok() || (per_axis ? n_d_all != 0 : n_d_all <= 0 || n_d_all > 0x7fffffff) || dims == 0 ||
      dims > 126) {
    return fail(what + " is corrupted: bad lattice header");
  }
  std::vector<LatticeAxis> axes(dims);
  std::vector<JointSpec> joints(dims);
  std::vector<int> n_d(dims, static_cast<int>(n_d_all));
  for (uint32_t j = 0; j < dims; ++j) {
    axes[j].k0 = r->get<int64_t>();
    axes[j].count = r->get<int32_t>();
    const auto flags = r->get<int32_t>();
    if (per_axis) {
      const auto n = r->get<uint32_t>();
      if (r->get<uint32_t>() != 0 || n == 0 || n > 0x7fffffffu) r->invalidate();
      n_d[j] = static_cast<int>(n);
    }
    axes[j].width = r->get<double>();
    axes[j].lo = r->get<double>();
    if ((flags & ~kAxisWraps) != 0) r->invalidate();
    axes[j].wraps = (flags & kAxisWraps) != 0;
    joints[j] = {"q[" + std::to_string(j + 1) + "]", static_cast<int>(j), axes[j].lo,
                 axes[j].lo + axes[j].count * axes[j].width, axes[j].wraps};
  }
  const auto cells = r->get<uint64_t>();
  if (!r->ok()) return fail(what + " is corrupted: bad lattice header");
  out->lattice = Lattice(joints, n_d, out->origin);
  for (uint32_t j = 0; j < dims; ++j) {
    const LatticeAxis& ax = out->lattice.axis(static_cast<int>(j));
    if (ax.k0 != axes[j].k0 || ax.count != axes[j].count || ax.wraps != axes[j].wraps ||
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

StageResult readOpened(int fd, const std::string& path, std::string* bytes) {
  const std::string what = quoted(path);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail("cannot read " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    return fail(what + " is not a regular file (it is " + fileKind(st.st_mode) + ")");
  }
  const uint64_t file_bytes = static_cast<uint64_t>(st.st_size);
  bytes->assign(std::min<uint64_t>(file_bytes, kPreambleBytes), '\0');
  if (!readExactly(fd, bytes->data(), bytes->size())) {
    return fail("cannot read " + what + ": " + std::strerror(errno));
  }
  uint32_t version = 0;
  if (StageResult e = checkPreamble(*bytes, file_bytes, what, &version); !e.ok()) return e;
  const uint64_t memory = static_cast<uint64_t>(::sysconf(_SC_PHYS_PAGES)) *
                          static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
  if (file_bytes > memory) {
    return fail(what + " has " + std::to_string(file_bytes) + " bytes, more than this machine's " +
                std::to_string(memory) + " bytes of memory");
  }
  bytes->resize(static_cast<std::size_t>(file_bytes));
  if (!readExactly(fd, bytes->data() + kPreambleBytes, bytes->size() - kPreambleBytes)) {
    return fail("cannot read " + what + ": " + (errno != 0 ? std::strerror(errno) : "it shrank"));
  }
  return {};
}

}  // namespace

std::string quoted(const std::string& name) { return "'" + name + "'"; }

StageResult fail(std::string message) { return {StageStatus::kError, std::move(message)}; }

void beginFile(uint32_t version, uint64_t spec_hash, double origin, const Lattice& lattice,
               ByteWriter* w) {
  const bool per_axis = ndPerAxis(version);
  w->putBytes(kMagic, sizeof kMagic);
  w->put<uint32_t>(version);
  w->put<uint32_t>(0);  // reserved
  w->put<uint64_t>(0);  // file size, patched by finishFile
  w->put<uint64_t>(spec_hash);
  // Reserved (0) where each axis has its n_d; the one n_d of the older versions.
  w->put<uint32_t>(per_axis || lattice.dims() == 0 ? 0u
                                                   : static_cast<uint32_t>(lattice.axis(0).n_d));
  w->put<uint32_t>(static_cast<uint32_t>(lattice.dims()));
  w->put<double>(origin);
  for (int j = 0; j < lattice.dims(); ++j) {
    const LatticeAxis& ax = lattice.axis(j);
    w->put<int64_t>(ax.k0);
    w->put<int32_t>(ax.count);
    w->put<int32_t>(ax.wraps ? kAxisWraps : 0);  // flags
    if (per_axis) {
      w->put<uint32_t>(static_cast<uint32_t>(ax.n_d));
      w->put<uint32_t>(0);  // reserved
    }
    w->put<double>(ax.width);
    w->put<double>(ax.lo);
  }
  w->put<uint64_t>(lattice.cellCount64());
}

std::string finishFile(ByteWriter* w) {
  std::string& bytes = w->bytes();
  const uint64_t size = bytes.size() + kChecksumBytes;
  std::memcpy(bytes.data() + kSizeOffset, &size, sizeof size);
  const uint64_t sum = fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return std::move(bytes);
}

void putFaultIdentity(const FaultSpec& fault, ByteWriter* w) {
  w->put<uint8_t>(fault.kind == FaultSpec::Kind::kFrozen ? 0 : 1);
  w->putBytes("\0\0\0", 3);  // reserved
  w->putString(fault.name);
  w->put<uint32_t>(static_cast<uint32_t>(fault.frozen.size()));
  for (int j : fault.frozen) w->put<uint32_t>(static_cast<uint32_t>(j));
}

bool getFaultIdentity(ByteReader* r, int dims, std::string* name, FaultSpec::Kind* kind,
                      std::vector<int>* frozen) {
  const auto k = r->get<uint8_t>();
  r->getBytes(3);
  *kind = k == 0 ? FaultSpec::Kind::kFrozen : FaultSpec::Kind::kStatic;
  *name = r->getString(4096);
  const auto n_frozen = r->get<uint32_t>();
  if (k > 1 || n_frozen > static_cast<uint32_t>(dims)) r->invalidate();
  frozen->clear();
  for (uint32_t i = 0; i < n_frozen && r->ok(); ++i) {
    frozen->push_back(static_cast<int>(r->get<uint32_t>()));
    if (frozen->back() >= dims) r->invalidate();
  }
  return r->ok();
}

StageResult openFile(std::string_view bytes, const std::string& name, FileHeader* header,
                     ByteReader* r) {
  const std::string what = quoted(name);
  if (StageResult e = checkPreamble(bytes, bytes.size(), what, &header->version); !e.ok()) {
    return e;
  }
  const uint64_t size = bytes.size();
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + size - kChecksumBytes, sizeof stored);
  if (fnv1a64(bytes.substr(0, size - kChecksumBytes)) != stored) {
    return fail(what + " checksum mismatch: the file is corrupted");
  }
  *r = ByteReader(bytes.substr(0, size - kChecksumBytes), kPreambleBytes);
  header->spec_hash = r->get<uint64_t>();
  return decodeLattice(r, what, header);
}

StageResult readFile(const std::string& path, std::string* bytes) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once, and fstat refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail("cannot read " + quoted(path) + ": " + std::strerror(errno));
  errno = 0;
  StageResult r = readOpened(fd, path, bytes);
  ::close(fd);
  return r;
}

uint64_t fileDigest(std::string_view bytes) {
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - kChecksumBytes, sizeof stored);
  return fnv1a64(bytes.substr(bytes.size() - kChecksumBytes), stored);
}

StageResult checkSpecHash(uint64_t stored, uint64_t spec_hash, const std::string& name,
                          const std::string& rerun) {
  if (stored == spec_hash) return {};
  return fail(quoted(name) + " was written for another spec (hash " + hex64(stored) +
              ", this spec has " + hex64(spec_hash) + "); rerun " + rerun);
}

bool sameFaultName(const std::string& a, const std::string& b) {
  auto squeeze = [](std::string s) {
    s.erase(std::remove_if(s.begin(), s.end(), [](unsigned char ch) { return std::isspace(ch); }),
            s.end());
    return s;
  };
  return squeeze(a) == squeeze(b);
}

}  // namespace lc::runtime::store
