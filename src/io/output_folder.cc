#include "src/io/output_folder.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "src/io/atomic_file.h"

namespace lc::cli {

namespace fs = std::filesystem;

namespace {

constexpr int kManifestVersion = 1;

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }
std::string errnoText() { return std::strerror(errno); }

/// 16 random hex digits (getrandom; the clock and pid if that fails).
std::string randomId() {
  uint64_t v = 0;
  if (::getrandom(&v, sizeof v, 0) != static_cast<ssize_t>(sizeof v)) {
    v = static_cast<uint64_t>(::getpid()) * 0x9e3779b97f4a7c15ull ^
        static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

bool lstatPath(const std::string& path, struct stat* st) { return ::lstat(path.c_str(), st) == 0; }

bool sameInode(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "a special file";
}

/// Entry names of a folder ("." and ".." left out); empty when it cannot be read.
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return names;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

void syncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

/// Removes a set that an exchange moved out of `dir` (or a killed run left): the files its own
/// manifest lists, the copies of the user's files that are also in `dir`; moves anything else
/// (a file the user put into `dir` while lcrun ran) back into `dir` when the name is free.
/// Returns "" or a warning naming what was kept.
std::string removeOldSet(const std::string& old_set, const std::string& dir) {
  const Manifest m = readManifest(old_set);
  std::vector<std::string> kept;
  for (const std::string& name : entries(old_set)) {
    const std::string path = old_set + "/" + name;
    struct stat st {
    }, in_dir{};
    if (!lstatPath(path, &st)) continue;
    const bool is_file = S_ISREG(st.st_mode) || S_ISLNK(st.st_mode);
    if (is_file && m.ownsAsWritten(old_set, name)) {
      ::unlink(path.c_str());
      continue;
    }
    if (lstatPath(dir + "/" + name, &in_dir) && S_ISREG(st.st_mode) && sameInode(st, in_dir)) {
      ::unlink(path.c_str());  // a hard link of the user's file, carried over into dir
      continue;
    }
    if (S_ISLNK(st.st_mode) && S_ISLNK(in_dir.st_mode) &&
        fs::read_symlink(path) == fs::read_symlink(dir + "/" + name)) {
      ::unlink(path.c_str());  // the user's link, recreated in dir
      continue;
    }
    if (::renameat2(AT_FDCWD, path.c_str(), AT_FDCWD, (dir + "/" + name).c_str(),
                    RENAME_NOREPLACE) == 0) {
      continue;
    }
    kept.push_back(name);
  }
  if (::rmdir(old_set.c_str()) == 0 || kept.empty()) return "";
  std::string list;
  for (const std::string& k : kept) list += (list.empty() ? "" : ", ") + k;
  return "kept " + inQuotes(old_set) + ": it holds files lcrun did not write that are not in " +
         inQuotes(dir) + " (" + list + "); look at them, then remove the folder";
}

/// The stem of the lock, staging and old-set names next to a folder named `base`: the name
/// itself, or, when ".<name>.lcrun-old-<16 hex>" would pass NAME_MAX, its first 200 bytes and
/// a digest of the whole name.
std::string stemFor(const std::string& base) {
  constexpr std::size_t kLongestAddition = 1 + sizeof(".lcrun-old-") - 1 + 16;
  if (base.size() + kLongestAddition <= NAME_MAX) return base;
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64
  for (const char c : base) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return base.substr(0, 200) + "~" + b;
}

/// The staging and old-set folders of `base` in `parent` that earlier runs left (killed).
std::vector<std::string> leftovers(const std::string& parent, const std::string& base) {
  const std::string prefix = "." + base + ".lcrun-";
  std::vector<std::string> out;
  for (const std::string& name : entries(parent)) {
    if (name.rfind(prefix + "new-", 0) != 0 && name.rfind(prefix + "old-", 0) != 0) continue;
    struct stat st {};
    const std::string path = parent + "/" + name;
    // Only real folders of ours: never a link planted there, never another user's folder.
    if (!lstatPath(path, &st) || !S_ISDIR(st.st_mode) || st.st_uid != ::geteuid()) continue;
    out.push_back(name);
  }
  return out;
}

/// Takes the lock file; false with *error when another process holds it.
bool takeLock(const std::string& path, const std::string& dir, int* fd_out, std::string* error) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    const int fd =
        ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0600);
    if (fd < 0) {
      *error = errno == ELOOP
                   ? inQuotes(path) + " is a symbolic link; lcrun does not follow links " +
                         "next to its output folder: remove it"
                   : "cannot create the lock file " + inQuotes(path) + " of --out " +
                         inQuotes(dir) + ": " + errnoText() +
                         " (lcrun writes next to its output folder: the folder that "
                         "holds it must be writable)";
      return false;
    }
    struct stat st {
    }, now{};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      *error = inQuotes(path) + " is not a regular file: remove it";
      return false;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const bool busy = errno == EWOULDBLOCK;
      *error = busy ? "another lcrun is writing " + inQuotes(dir) + " (it holds " + inQuotes(path) +
                          "); wait for it to finish or choose another --out"
                    : "cannot lock " + inQuotes(path) + ": " + errnoText();
      ::close(fd);
      return false;
    }
    // The previous holder removes the file before it lets go: if it did, lock the new one.
    if (lstatPath(path, &now) && sameInode(st, now)) {
      *fd_out = fd;
      return true;
    }
    ::close(fd);
  }
  *error = "cannot lock " + inQuotes(path) + ": it keeps being replaced";
  return false;
}

/// Test hook (tests/src/e2e/output_folder_e2e_test.cc): LCRUN_TEST_WRITE_PAUSE_MS=<ms> pauses after
/// each staged file and around the swap, so a test can kill the run at any step of it.
void pauseForTests() {
  static const long ms = [] {
    const char* v = std::getenv("LCRUN_TEST_WRITE_PAUSE_MS");
    return v == nullptr ? 0L : std::strtol(v, nullptr, 10);
  }();
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

mode_t currentUmask() {
  const mode_t m = ::umask(022);
  ::umask(m);
  return m;
}

}  // namespace

bool readRegularFile(const std::string& path, uint64_t max_bytes, std::string* out,
                     std::string* error) {
  // O_NONBLOCK: opening a FIFO without a writer must not wait; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = "cannot read " + inQuotes(path) + ": " + errnoText();
    return false;
  }
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0;
  if (!ok) {
    *error = "cannot read " + inQuotes(path) + ": " + errnoText();
  } else if (!S_ISREG(st.st_mode)) {
    *error = inQuotes(path) + " is not a regular file (it is " + kindOf(st.st_mode) + ")";
    ok = false;
  } else if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    *error = inQuotes(path) + " has " + std::to_string(st.st_size) + " bytes, more than the " +
             std::to_string(max_bytes) + " such a file may have";
    ok = false;
  }
  if (ok) {
    out->resize(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (ok && done < out->size()) {
      const ssize_t n = ::read(fd, out->data() + done, out->size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        *error = n < 0 ? "cannot read " + inQuotes(path) + ": " + errnoText()
                       : inQuotes(path) + " shrank while it was read";
        ok = false;
      } else {
        done += static_cast<std::size_t>(n);
      }
    }
  }
  ::close(fd);
  return ok;
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    std::error_code ec;
    if (!staging_.empty()) fs::remove_all(staging_, ec);  // private: ours and links of the user's
    release();
    // The parents open() made, if still empty: a refused or failed run leaves nothing.
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) {
      ::rmdir(it->c_str());
    }
  }
  release();
}

void OutputFolder::release() {
  if (lock_fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still held: see takeLock
  ::close(lock_fd_);
  lock_fd_ = -1;
}

std::string OutputFolder::stagedPath(const std::string& name) const {
  return staging_ + "/" + name;
}

namespace {

/// Why the file at `name` is not lcrun's, for a message.
std::string notOursBecause(const Manifest& m, const std::string& dir, const std::string& name) {
  if (m.editedSince(dir, name)) {
    const nlohmann::json& want = m.json["files"][name];
    return "it changed since lcrun wrote it: the folder's manifest lists " +
           std::to_string(want["bytes"].get<uint64_t>()) + " bytes, FNV-1a " +
           want["fnv1a64"].get<std::string>();
  }
  return m.valid ? "the folder's manifest does not list it"
                 : "the folder has no manifest.json of lcrun's";
}

/// The user's entries in `dir`: those no manifest of lcrun's lists, and those it lists that were
/// edited since (kept, never deleted); *error when one is in the way: a name this run writes, a
/// sub-folder or a special file.
bool userEntries(const std::string& dir, const Manifest& m, const std::vector<std::string>& ours,
                 std::vector<std::string>* out, std::string* error) {
  out->clear();
  for (const std::string& name : entries(dir)) {
    if (m.ownsAsWritten(dir, name)) continue;
    const std::string path = dir + "/" + name;
    struct stat st {};
    if (!lstatPath(path, &st)) continue;
    const bool collides =
        name == kManifestName || std::find(ours.begin(), ours.end(), name) != ours.end();
    if (collides) {
      *error = inQuotes(path) + " was not written by lcrun (" + notOursBecause(m, dir, name) +
               ") and this run writes a file of that name; lcrun replaces only its own files: "
               "move it away or choose another --out";
      return false;
    }
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
      *error = inQuotes(path) + " is " + kindOf(st.st_mode) +
               " lcrun did not write; lcrun replaces its output folder as one unit and carries "
               "over only the user's files: move it away or choose another --out";
      return false;
    }
    out->push_back(name);
  }
  return true;
}

/// The folder `dir` names must be one of its own ("out/x/" is "out/x"), whose name fits a file
/// name: *p is the normalised path. `named` says where the name came from in messages.
bool folderOfItsOwn(const std::string& dir, const std::string& named, fs::path* p,
                    std::string* error) {
  *p = fs::path(dir).lexically_normal();
  if (!p->empty() && p->filename().empty()) *p = p->parent_path();
  const std::string base = p->filename().string();
  if (dir.empty() || base.empty() || base == "." || base == "..") {
    *error = named +
             " names no folder of its own; lcrun replaces its output folder as one unit: give "
             "one, e.g. out/run";
    return false;
  }
  if (base.size() > NAME_MAX) {
    *error = named + ": the folder's name has " + std::to_string(base.size()) +
             " bytes, more than the " + std::to_string(NAME_MAX) + " a file name may have";
    return false;
  }
  return true;
}

/// The warning about the files of `users` the manifest lists but the user changed since ("" if
/// none): they are the user's now and stay.
std::string editedWarning(const std::string& dir, const Manifest& current,
                          const std::vector<std::string>& users) {
  std::string edited;
  for (const std::string& name : users) {
    if (current.editedSince(dir, name)) edited += (edited.empty() ? "" : ", ") + inQuotes(name);
  }
  if (edited.empty()) return "";
  return "kept " + edited + " in " + inQuotes(dir) +
         ": changed since lcrun wrote them, so they are the user's now (the new manifest does "
         "not list them)";
}

/// The user's files of `dir`, as they are now, carried over into the staging folder: hard
/// links (symbolic links as links), so their bytes are never copied and never lost.
bool carryOver(const std::string& dir, const std::vector<std::string>& users,
               const std::string& staging, std::string* error) {
  for (const std::string& name : users) {
    const std::string from = dir + "/" + name, to = staging + "/" + name;
    struct stat us {};
    if (!lstatPath(from, &us)) continue;
    std::error_code ec;
    bool ok = false;
    if (S_ISLNK(us.st_mode)) {
      const fs::path link = fs::read_symlink(from, ec);
      ok = !ec && ::symlink(link.c_str(), to.c_str()) == 0;
    } else {
      ok = ::link(from.c_str(), to.c_str()) == 0;
    }
    if (!ok) {
      *error = "cannot carry the user's file " + inQuotes(from) +
               " over into the new set: " + errnoText() + "; nothing was replaced";
      return false;
    }
  }
  return true;
}

}  // namespace

bool OutputFolder::open(const std::string& dir, const std::vector<std::string>& may_write,
                        std::string* error, const std::string& from_spec) {
  const std::string named = from_spec.empty() ? "--out " + inQuotes(dir)
                                              : from_spec + ": output directory " + inQuotes(dir);
  fs::path p;
  if (!folderOfItsOwn(dir, named, &p, error)) return false;
  const std::string base = p.filename().string();
  dir_ = dir;
  base_ = stemFor(base);
  parent_ = p.has_parent_path() ? p.parent_path().string() : ".";
  may_write_ = may_write;
  for (fs::path a = parent_; !a.empty() && a != a.root_path(); a = a.parent_path()) {
    struct stat ast {};
    if (lstatPath(a.string(), &ast)) break;
    created_parents_.insert(created_parents_.begin(), a.string());
  }
  if (!makeDirectories(parent_, error)) return false;
  std::error_code ec;
  const fs::path target = fs::canonical(parent_, ec) / base;
  const fs::path cwd = fs::current_path(ec);
  if (!ec) {
    const auto mismatch = std::mismatch(target.begin(), target.end(), cwd.begin(), cwd.end());
    if (mismatch.first == target.end()) {
      *error =
          named + " is the working folder or holds it; lcrun replaces its " +
          "output folder as one unit: give a folder of its own (the default is out/<spec name>)";
      return false;
    }
  }
  struct stat st {};
  const bool exists = lstatPath(dir_, &st);
  if (exists && S_ISLNK(st.st_mode)) {
    std::error_code lec;
    *error = named + " is a symbolic link (to " + inQuotes(fs::read_symlink(dir_, lec).string()) +
             "); lcrun replaces its output folder as one unit and does not follow links: give "
             "the folder itself";
    return false;
  }
  if (exists && !S_ISDIR(st.st_mode)) {
    *error = named + " exists and is " + (S_ISREG(st.st_mode) ? "a file" : kindOf(st.st_mode)) +
             ", not a folder";
    return false;
  }
  lock_path_ = parent_ + "/." + base_ + ".lcrun.lock";
  if (!takeLock(lock_path_, dir_, &lock_fd_, error)) return false;
  // What killed runs left: a staging folder (never swapped in), or the previous set the swap
  // moved out (the folder the current manifest names).
  const Manifest current = readManifest(dir_);
  const std::string staged_from = current.valid ? current.json.value("staging", "") : "";
  for (const std::string& name : leftovers(parent_, base_)) {
    const std::string path = parent_ + "/" + name;
    if (name.find(".lcrun-new-") != std::string::npos && name != staged_from) {
      fs::remove_all(path, ec);
    } else if (const std::string w = removeOldSet(path, dir_); !w.empty()) {
      warnings_.push_back(w);
    }
  }
  std::vector<std::string> users;
  if (exists && !userEntries(dir_, current, may_write_, &users, error)) return false;
  if (const std::string w = editedWarning(dir_, current, users); !w.empty()) {
    warnings_.push_back(w);
  }
  std::string tmpl = parent_ + "/." + base_ + ".lcrun-new-XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) {
    *error = "cannot create a staging folder next to " + inQuotes(dir_) + " (in " +
             inQuotes(parent_) + "): " + errnoText() +
             "; lcrun writes the new set there, then swaps it into place";
    return false;
  }
  staging_ = tmpl;
  run_id_ = randomId();
  return true;
}

bool OutputFolder::write(const std::string& name, std::string_view content, std::string* error) {
  FileDigest d;
  if (!writeFileAtomic(stagedPath(name), content, error, &d)) {
    *error += " (the new set is staged next to " + inQuotes(dir_) + "; the folder is unchanged)";
    return false;
  }
  record(name, d);
  return true;
}

void OutputFolder::record(const std::string& name, const FileDigest& digest) {
  files_.emplace_back(name, digest);
  pauseForTests();
}

bool OutputFolder::commit(const nlohmann::json& facts, std::string* error,
                          std::vector<std::string>* warnings) {
  *warnings = warnings_;
  struct stat st {};
  const bool exists = lstatPath(dir_, &st) && S_ISDIR(st.st_mode);
  // The user's files, as they are now: carried over into the new set (hard links, so their
  // bytes are never copied and never lost).
  std::vector<std::string> ours;
  for (const auto& [name, d] : files_) ours.push_back(name);
  std::vector<std::string> users;
  if (exists && !userEntries(dir_, readManifest(dir_), ours, &users, error)) return false;
  if (!carryOver(dir_, users, staging_, error)) return false;
  nlohmann::json manifest = {{"format", kManifestFormat},
                             {"version", kManifestVersion},
                             {"run_id", run_id_},
                             {"staging", fs::path(staging_).filename().string()}};
  for (const auto& [key, value] : facts.items()) manifest[key] = value;
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, d] : files_)
    files[name] = {{"bytes", d.bytes}, {"fnv1a64", hex64(d.fnv1a64)}};
  manifest["files"] = std::move(files);
  FileDigest md;
  if (!writeFileAtomic(stagedPath(kManifestName), manifest.dump(2) + "\n", error, &md))
    return false;
  syncPath(staging_);
  pauseForTests();
  const mode_t mode = exists ? (st.st_mode & 07777) : (0777 & ~currentUmask());
  ::chmod(staging_.c_str(), mode);
  if (!exists) {
    if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
      *error = "cannot move the new set into " + inQuotes(dir_) + ": " + errnoText();
      return false;
    }
    committed_ = true;
    syncPath(parent_);
    release();
    return true;
  }
  std::string old_set = staging_;  // after the exchange it holds the previous set
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP) {
      *error = "cannot swap the new set into " + inQuotes(dir_) + ": " + errnoText() +
               "; nothing was replaced";
      return false;
    }
    // A file system without RENAME_EXCHANGE: two renames (dir is briefly absent).
    old_set = parent_ + "/." + base_ + ".lcrun-old-" + randomId();
    if (::rename(dir_.c_str(), old_set.c_str()) != 0) {
      *error = "cannot move the previous set out of " + inQuotes(dir_) + ": " + errnoText();
      return false;
    }
    if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
      *error = "cannot move the new set into " + inQuotes(dir_) + ": " + errnoText();
      ::rename(old_set.c_str(), dir_.c_str());
      return false;
    }
  }
  committed_ = true;
  syncPath(parent_);
  pauseForTests();
  if (const std::string w = removeOldSet(old_set, dir_); !w.empty()) warnings->push_back(w);
  release();
  return true;
}

std::string folderNameFor(const std::string& spec_name) {
  std::string name;
  bool leading = true;  // still in the run of dots the name starts with
  for (const char ch : spec_name) {
    const auto u = static_cast<unsigned char>(ch);
    leading = leading && ch == '.';
    name += (u < 0x20 || u == 0x7f || ch == '/' || ch == '\\' || leading) ? '_' : ch;
  }
  return name.empty() ? std::string("spec") : name;
}

}  // namespace lc::cli
