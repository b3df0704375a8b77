#include "runtime/exec/checkpoint.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>

#include "runtime/exec/bytes.h"

namespace lc::runtime {

namespace {

constexpr char kIdMagic[8] = {'L', 'C', 'C', 'K', 'P', 'T', '\r', '\n'};
constexpr char kLogMagic[8] = {'L', 'C', 'C', 'K', 'L', 'O', 'G', '\n'};
constexpr uint32_t kFormat = 1;
constexpr std::size_t kMaxText = 1 << 20;

StageResult fail(std::string message) { return {StageStatus::kError, std::move(message)}; }

std::string sysError(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// The whole file, or false with *error (a missing file: false with *missing set).
bool readAll(const std::string& path, std::string* out, bool* missing, std::string* error) {
  *missing = false;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    *missing = errno == ENOENT;
    *error = sysError("cannot open", path);
    return false;
  }
  out->clear();
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *error = sysError("cannot read", path);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    out->append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return true;
}

bool writeAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

/// Writes `path` atomically: a temporary beside it, synced, then renamed over it.
bool writeFileAtomically(const std::string& path, const std::string& bytes, std::string* error) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = sysError("cannot create", tmp);
    return false;
  }
  const bool ok = writeAll(fd, bytes) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = sysError("cannot write", path);
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

std::string encodeIdentity(const CheckpointIdentity& id) {
  ByteWriter w;
  w.putBytes(kIdMagic, sizeof kIdMagic);
  w.put<uint32_t>(kFormat);
  w.putString(id.version);
  w.putString(id.spec);
  w.putString(id.params);
  w.put<uint64_t>(fnv1a64(w.bytes()));
  return std::move(w.bytes());
}

bool decodeIdentity(std::string_view bytes, CheckpointIdentity* id) {
  if (bytes.size() < sizeof kIdMagic + 8 ||
      std::memcmp(bytes.data(), kIdMagic, sizeof kIdMagic) != 0) {
    return false;
  }
  ByteReader r(bytes, sizeof kIdMagic);
  if (r.get<uint32_t>() != kFormat) return false;
  id->version = r.getString(kMaxText);
  id->spec = r.getString(kMaxText);
  id->params = r.getString(kMaxText);
  const std::size_t body = r.pos();
  const uint64_t sum = r.get<uint64_t>();
  return r.ok() && r.pos() == bytes.size() && sum == fnv1a64(bytes.substr(0, body));
}

std::string logHeader(const PassShape& shape) {
  ByteWriter w;
  w.putBytes(kLogMagic, sizeof kLogMagic);
  w.put<uint32_t>(kFormat);
  w.putString(shape.name);
  w.put<uint64_t>(shape.items);
  w.put<uint64_t>(shape.chunk);
  w.put<uint64_t>(fnv1a64(w.bytes()));
  return std::move(w.bytes());
}

std::string describe(const PassShape& s) {
  return "'" + s.name + "' over " + std::to_string(s.items) + " items in chunks of " +
         std::to_string(s.chunk);
}

/// The pass a log header describes; false if it is not a log header.
bool decodeLogHeader(std::string_view bytes, PassShape* shape, std::size_t* end) {
  if (bytes.size() < sizeof kLogMagic ||
      std::memcmp(bytes.data(), kLogMagic, sizeof kLogMagic) != 0) {
    return false;
  }
  ByteReader r(bytes, sizeof kLogMagic);
  if (r.get<uint32_t>() != kFormat) return false;
  shape->name = r.getString(kMaxText);
  shape->items = r.get<uint64_t>();
  shape->chunk = r.get<uint64_t>();
  const std::size_t body = r.pos();
  const uint64_t sum = r.get<uint64_t>();
  *end = r.pos();
  return r.ok() && sum == fnv1a64(bytes.substr(0, body));
}

/// Takes DIR/checkpoint.lock (flock, held while the checkpoint is open; the kernel lets go when
/// the process dies): a second run appending to the same logs would interleave their records.
StageResult lockFolder(const std::string& dir, int* fd_out) {
  const std::string path = dir + "/checkpoint.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) return fail(sysError("cannot create the checkpoint's lock file", path));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const bool busy = errno == EWOULDBLOCK;
    StageResult r = fail(busy ? "checkpoint '" + dir + "' is in use: another lcrun is writing it " +
                                    "(it holds '" + path + "'); wait for it to finish, or give " +
                                    "another --checkpoint"
                              : sysError("cannot lock", path));
    ::close(fd);
    return r;
  }
  *fd_out = fd;
  return {};
}

}  // namespace

StageResult Checkpoint::open(const std::string& dir, const CheckpointIdentity& id, bool resume,
                             std::unique_ptr<Checkpoint>* out) {
  const std::string what = "checkpoint '" + dir + "'";
  const std::string id_path = dir + "/checkpoint.id";
  std::string bytes, error;
  bool missing = false;
  int lock_fd = -1;
  const bool have = readAll(id_path, &bytes, &missing, &error);
  if (!have && !missing) return fail(what + ": " + error);
  if (!resume) {
    if (have) {
      return fail(what + " already holds a checkpoint: add --resume to continue it, or remove " +
                  "the folder to start again");
    }
    if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
      return fail(sysError("cannot create the checkpoint folder", dir));
    }
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      return fail(what + " is not a folder");
    }
    if (StageResult r = lockFolder(dir, &lock_fd); !r.ok()) return r;
    if (!writeFileAtomically(id_path, encodeIdentity(id), &error)) {
      ::close(lock_fd);
      return fail(what + ": " + error);
    }
  } else {
    if (!have) {
      return fail("--resume: " + what + " holds no checkpoint (no checkpoint.id): run without " +
                  "--resume to start one");
    }
    CheckpointIdentity old;
    if (!decodeIdentity(bytes, &old)) {
      return fail("--resume: '" + id_path +
                  "' is not an lcrun checkpoint (bad magic, format "
                  "or checksum)");
    }
    const auto refuse = [&](const char* which, const std::string& was, const std::string& now) {
      return fail("--resume: " + what + " is of another " + which + ": it was written for\n  " +
                  was + "\nthis run has\n  " + now);
    };
    if (old.version != id.version) return refuse("lcrun version", old.version, id.version);
    if (old.spec != id.spec) return refuse("spec", old.spec, id.spec);
    if (old.params != id.params) return refuse("set of params", old.params, id.params);
    if (StageResult r = lockFolder(dir, &lock_fd); !r.ok()) return r;
  }
  out->reset(new Checkpoint(dir, lock_fd));
  return {};
}

Checkpoint::~Checkpoint() {
  endPass();
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

StageResult Checkpoint::beginPass(const PassShape& shape, EncodedChunks* finished) {
  std::lock_guard<std::mutex> lock(mutex_);
  finished->clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ++pass_;
  const std::string path = dir_ + "/pass-" + std::to_string(pass_) + ".log";
  const std::string what = "checkpoint log '" + path + "'";
  std::string bytes, error;
  bool missing = false;
  std::size_t good = 0;  // bytes of the log that are whole: header and records
  if (readAll(path, &bytes, &missing, &error)) {
    PassShape old;
    std::size_t pos = 0;
    if (!decodeLogHeader(bytes, &old, &pos)) {
      // A header cut short by a kill is a log with nothing in it; anything else is not ours.
      if (bytes.size() >= logHeader(shape).size()) {
        return fail(what + " is not an lcrun checkpoint log (bad magic or checksum)");
      }
    } else {
      if (old.name != shape.name || old.items != shape.items || old.chunk != shape.chunk) {
        return fail("--resume: " + what + " is of pass " + describe(old) + ", this run's pass " +
                    std::to_string(pass_) + " is " + describe(shape));
      }
      good = pos;
      std::map<uint64_t, ChunkBytes> chunks;
      for (;;) {
        ByteReader r(bytes, pos);
        const uint64_t chunk = r.get<uint64_t>();
        const uint64_t len = r.get<uint64_t>();
        if (!r.ok() || len > bytes.size()) break;
        const std::string_view body = r.getBytes(static_cast<std::size_t>(len));
        const uint64_t sum = r.get<uint64_t>();
        if (!r.ok() || sum != fnv1a64(bytes.substr(pos, 2 * sizeof(uint64_t) + len))) break;
        if (chunk >= shape.chunks()) {
          return fail(what + ": chunk " + std::to_string(chunk) +
                      " is out of range (the pass has " + std::to_string(shape.chunks()) + ")");
        }
        chunks.emplace(chunk, ChunkBytes(body));  // a chunk logged twice: the first (identical)
        pos = r.pos();
        good = pos;
      }
      for (auto& [c, b] : chunks) finished->emplace_back(c, std::move(b));
      resumed_chunks_ += finished->size();
    }
  } else if (!missing) {
    return fail(what + ": " + error);
  }
  chunks_ += shape.chunks();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) return fail(sysError("cannot open the checkpoint log", path));
  // Drop a torn tail (a record cut short by a kill), then append after the whole records.
  if (::ftruncate(fd_, static_cast<off_t>(good)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(good), SEEK_SET) < 0 ||
      (good == 0 && !writeAll(fd_, logHeader(shape)))) {
    const std::string message = sysError("cannot write the checkpoint log", path);
    ::close(fd_);
    fd_ = -1;
    return fail(message);
  }
  last_sync_ms_ = nowMs();
  return {};
}

bool Checkpoint::append(uint64_t chunk, const ChunkBytes& bytes, std::string* error) {
  ByteWriter w;
  w.put<uint64_t>(chunk);
  w.put<uint64_t>(bytes.size());
  w.putBytes(bytes.data(), bytes.size());
  w.put<uint64_t>(fnv1a64(w.bytes()));
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0 || !writeAll(fd_, w.bytes())) {
    *error = "cannot append to the checkpoint log in '" + dir_ + "': " + std::strerror(errno);
    return false;
  }
  ++appended_chunks_;
  const int64_t now = nowMs();
  if (now - last_sync_ms_ >= 1000) {
    ::fdatasync(fd_);
    last_sync_ms_ = now;
  }
  return true;
}

void Checkpoint::endPass() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0) return;
  ::fdatasync(fd_);
  ::close(fd_);
  fd_ = -1;
}

}  // namespace lc::runtime
