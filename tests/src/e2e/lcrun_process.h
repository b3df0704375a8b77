#pragma once
// Running the lcrun binary from tests (lcrunPath()): capture exit code, stdout and stderr; start
// it in the background and signal it (interruption tests); fresh temporary folders.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lc::testing {

namespace fs = std::filesystem;

/// The lcrun program the end-to-end tests run: $LC_TEST_LCRUN when set, else the one built beside
/// them (LCRUN_PATH). scripts/test.sh points LC_TEST_LCRUN at the sanitizer build's lcrun, so
/// these drivers (built once, in the Release tree) also check the sanitized program.
inline std::string lcrunPath() {
  const char* env = std::getenv("LC_TEST_LCRUN");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(LCRUN_PATH);
}

/// Whether LC_TEST_LCRUN points the tests at another lcrun (scripts/test.sh: the sanitizer
/// build, several times slower): the longest randomised tests then take fewer rounds.
inline bool testingAnotherLcrun() { return lcrunPath() != std::string(LCRUN_PATH); }

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The fields of one CSV line ("a,\"b,c\"" -> a, b,c): quotes group, and are dropped.
inline std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

inline void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// A fresh folder under the build tree, removed (with everything in it) on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = fs::path(LC_BINARY_DIR) / "test_tmp" /
            (tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    // Restore permissions first: some tests make folders read-only.
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    for (auto it = fs::recursive_directory_iterator(path_, ec); !ec && it != fs::end(it);
         it.increment(ec)) {
      if (it->is_directory(ec))
        fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  fs::path path_;
};

struct ProcessResult {
  int exit_code = -1;  ///< exit status, or 128 + signal number when killed by a signal
  std::string out, err;
};

/// Starts the program argv[0] (a path) with argv, stdout/stderr redirected to files, stdin
/// from /dev/null (in the working folder `cwd` when given); returns the pid. With
/// own_group, the child leads a process group of its own (a test can then kill all it started).
inline pid_t startProgram(const std::vector<std::string>& argv_in, const fs::path& out_file,
                          const fs::path& err_file, const fs::path& cwd = {},
                          bool own_group = false) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::dup2(in, 0);
    if (own_group) ::setpgid(0, 0);
    std::vector<std::string> copy = argv_in;
    std::vector<char*> argv;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Starts `lcrun args...` with stdout/stderr redirected to files (in the working folder `cwd`
/// when given); returns the pid.
inline pid_t startLcrun(const std::vector<std::string>& args, const fs::path& out_file,
                        const fs::path& err_file, const fs::path& cwd = {}) {
  std::vector<std::string> argv = {lcrunPath()};
  argv.insert(argv.end(), args.begin(), args.end());
  return startProgram(argv, out_file, err_file, cwd);
}

inline int waitExitCode(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

/// Runs lcrun to completion; `scratch` holds the captured streams.
inline ProcessResult runLcrun(const std::vector<std::string>& args, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  ProcessResult r;
  r.exit_code = waitExitCode(startLcrun(args, out, err));
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

/// runLcrun in the working folder `cwd`.
inline ProcessResult runLcrunIn(const fs::path& cwd, const std::vector<std::string>& args,
                                const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  ProcessResult r;
  r.exit_code = waitExitCode(startLcrun(args, out, err, cwd));
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

}  // namespace lc::testing
