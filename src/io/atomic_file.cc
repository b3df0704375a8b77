#include "src/io/atomic_file.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "runtime/recovery/recovery_store.h"

namespace lc::cli {

namespace {
std::mutex g_tmp_mutex;
std::set<std::string>& pendingTemporaries() {
  static std::set<std::string> pending;
  return pending;
}

void forget(const std::string& tmp) {
  std::lock_guard<std::mutex> lock(g_tmp_mutex);
  pendingTemporaries().erase(tmp);
}

/// "cannot <what> '<path>': <errno text>".
std::string cannot(const char* what, const std::string& path) {
  return std::string("cannot ") + what + " '" + path + "': " + std::strerror(errno);
}

/// Creates a fresh temporary for `path` exclusively (never through a link) and registers it;
/// -1 with *error on failure. Refuses a `path` that is a symbolic link.
int createTemporary(const std::string& path, std::string* tmp, std::string* error) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    *error = "'" + path + "' is a symbolic link; lcrun does not write through links: remove it";
    return -1;
  }
  for (int attempt = 0; attempt < 64; ++attempt) {
    uint64_t r = 0;
    if (::getrandom(&r, sizeof r, 0) != static_cast<ssize_t>(sizeof r)) {
      r = (static_cast<uint64_t>(::getpid()) << 32) ^ static_cast<uint64_t>(attempt) ^
          reinterpret_cast<uintptr_t>(&r);
    }
    char suffix[24];
    std::snprintf(suffix, sizeof suffix, ".tmp.%016llx", static_cast<unsigned long long>(r));
    *tmp = path + suffix;
    {
      std::lock_guard<std::mutex> lock(g_tmp_mutex);
      pendingTemporaries().insert(*tmp);
    }
    const int fd = ::open(tmp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    const int e = errno;
    forget(*tmp);
    if (e != EEXIST) {
      errno = e;
      *error = cannot("write", path);
      return -1;
    }
  }
  *error = "cannot write '" + path + "': no free temporary name";
  return -1;
}

void addDigest(std::string_view bytes, FileDigest* d) {
  d->fnv1a64 = runtime::fnv1a64(bytes, d->fnv1a64);
  d->bytes += bytes.size();
}

}  // namespace

bool writeFileAtomic(const std::string& path, std::string_view content, std::string* error,
                     FileDigest* digest) {
  std::string tmp;
  const int fd = createTemporary(path, &tmp, error);
  if (fd < 0) return false;
  auto fail = [&](const char* what) {
    *error = cannot(what, path);
    ::unlink(tmp.c_str());
    forget(tmp);
    return false;
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) return fail("write");
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("rename into");
  forget(tmp);
  if (digest != nullptr) {
    *digest = FileDigest{};
    addDigest(content, digest);
  }
  return true;
}

namespace {
constexpr std::size_t kWriterBuffer = 1u << 20;
}  // namespace

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  fd_ = createTemporary(path_, &tmp_, &error_);
  buffer_.reserve(kWriterBuffer);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_ || tmp_.empty()) return;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(tmp_.c_str());
  forget(tmp_);
}

void AtomicFileWriter::fail(const char* what) {
  if (error_.empty()) error_ = cannot(what, path_);
}

void AtomicFileWriter::flush() {
  std::size_t done = 0;
  while (ok() && done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFileWriter::write(std::string_view data) {
  if (!ok()) return;
  addDigest(data, &digest_);
  buffer_.append(data);
  if (buffer_.size() >= kWriterBuffer) flush();
}

bool AtomicFileWriter::commit(std::string* error, FileDigest* digest) {
  if (ok()) flush();
  if (ok() && ::fsync(fd_) != 0) fail("write");
  if (fd_ >= 0 && ::close(fd_) != 0) fail("write");
  fd_ = -1;
  if (ok() && ::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename into");
  if (!ok()) {
    *error = error_;
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
  } else {
    committed_ = true;
    if (digest != nullptr) *digest = digest_;
  }
  forget(tmp_);
  return committed_;
}

bool makeDirectories(const std::string& path, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) {
    *error = "cannot create directory '" + path + "': " + ec.message();
    return false;
  }
  return true;
}

void removeTemporaries() {
  std::lock_guard<std::mutex> lock(g_tmp_mutex);
  for (const std::string& tmp : pendingTemporaries()) ::unlink(tmp.c_str());
  pendingTemporaries().clear();
}

}  // namespace lc::cli
