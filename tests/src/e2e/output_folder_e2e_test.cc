// The output folder as one unit (issue 16, docs/outputs.md), run as a user runs lcrun: links
// planted at every name lcrun might use are never written through; a run killed (SIGKILL) at
// any moment of its write phase leaves the previous complete set or the new complete set; a
// second concurrent writer is refused; query refuses a folder that mixes two runs; the user's
// own files are kept; the default folder of an odd spec name stays inside out/; the spec's
// output block is used; FIFOs are refused instead of blocking.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <optional>
#include <random>
#include <thread>

#include "tests/src/e2e/bad_input_cases.h"
#include "tests/src/e2e/lcrun_process.h"
#include "tests/src/e2e/output_compare.h"

namespace lc::testing {
namespace {

/// A folder with the base spec (planar two-link arm, 2 faults, FT and JI paths).
struct SpecDir {
  TempDir dir{"unit"};
  SpecDir(const std::string& spec = kBaseSpec) {
    writeFile(dir.path() / "s.lc", spec);
    writeFile(dir.path() / "arm.yaml", kArmYaml);
  }
  std::string spec() const { return (dir.path() / "s.lc").string(); }
  fs::path path(const std::string& name) const { return dir.path() / name; }
};

std::vector<std::string> runArgs(const std::string& spec, const fs::path& out, int n_d,
                                 std::vector<std::string> more = {}) {
  std::vector<std::string> a = {spec,    "--quiet",   "--threads",
                                "1",     "--set",     "n_d=" + std::to_string(n_d),
                                "--out", out.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

/// Sets an environment variable for the children started while it lives.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

/// The files of a folder, by name; results.json without its "run" object, manifest.json
/// without what names the run (its id, its staging folder, results.json's digest).
std::map<std::string, std::string> setOf(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "results.json") {
      files[name] = resultsWithoutMeasurements(e.path()).dump();
    } else if (name == "manifest.json") {
      files[name] = manifestWithoutRun(e.path()).dump();
    } else {
      files[name] = readFile(e.path());
    }
  }
  return files;
}

TEST(OutputFolder, LinksPlantedAtEveryNameAreNeverWrittenThrough) {
  SpecDir s;
  const fs::path victim = s.path("victim.txt"), out = s.path("out");
  writeFile(victim, "the user's precious file\n");
  ASSERT_EQ(runLcrun(runArgs(s.spec(), out, 8, {"--export-cells"}), s.path("")).exit_code, 0);
  const std::vector<std::string> names = {"results.json", "recovery.lcrec", "ft_path.csv",
                                          "ji_path.csv",  "fig4.svg",       "slice.svg",
                                          "cells.csv",    "manifest.json"};
  // The names the writers once used: <file>.tmp.<pid>, planted as soon as the pid is known
  // (the run pauses in its write phase, so the links are there before it writes).
  ScopedEnv pause("LCRUN_TEST_WRITE_PAUSE_MS", "50");
  const pid_t pid =
      startLcrun(runArgs(s.spec(), out, 10, {"--export-cells"}), s.path("o.txt"), s.path("e.txt"));
  for (const std::string& n : names) {
    fs::create_symlink(victim, out / (n + ".tmp." + std::to_string(pid)));
  }
  // An owned output replaced by a link to the victim.
  fs::remove(out / "results.json");
  fs::create_symlink(victim, out / "results.json");
  EXPECT_EQ(waitExitCode(pid), 0) << readFile(s.path("e.txt"));
  EXPECT_EQ(readFile(victim), "the user's precious file\n");
  EXPECT_FALSE(fs::is_symlink(out / "results.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "results.json"));

  // A link at a final name in a folder lcrun did not write: refused, nothing written.
  const fs::path fresh = s.path("fresh");
  fs::create_directories(fresh);
  fs::create_symlink(victim, fresh / "results.json");
  ProcessResult r = runLcrun(runArgs(s.spec(), fresh, 8), s.path(""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'" + (fresh / "results.json").string() + "' was not written by lcrun"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(readFile(victim), "the user's precious file\n");

  // --out itself a link: refused, the folder it points to untouched.
  const fs::path real = s.path("real"), link = s.path("link");
  writeFile(real / "keep.txt", "mine\n");
  fs::create_directory_symlink(real, link);
  r = runLcrun(runArgs(s.spec(), link, 8), s.path(""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--out '" + link.string() + "' is a symbolic link"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::vector<fs::path>(fs::directory_iterator(real), {}).size(), 1u);

  // The lock file's name, planted as a link: refused, the victim untouched.
  fs::create_symlink(victim, s.path(".locked.lcrun.lock"));
  r = runLcrun(runArgs(s.spec(), s.path("locked"), 8), s.path(""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is a symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(victim), "the user's precious file\n");
  EXPECT_FALSE(fs::exists(s.path("locked")));
}

TEST(OutputFolder, KilledWhileWritingLeavesTheOldOrTheNewCompleteSet) {
  SpecDir s;
  const fs::path out = s.path("out"), old_ref = s.path("old"), new_ref = s.path("new");
  ASSERT_EQ(runLcrun(runArgs(s.spec(), old_ref, 8, {"--export-cells"}), s.path("")).exit_code, 0);
  ASSERT_EQ(runLcrun(runArgs(s.spec(), new_ref, 10, {"--export-cells"}), s.path("")).exit_code, 0);
  const auto old_set = setOf(old_ref), new_set = setOf(new_ref);
  ASSERT_NE(old_set, new_set);
  ScopedEnv pause("LCRUN_TEST_WRITE_PAUSE_MS", "30");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(
      runLcrun(runArgs(s.spec(), s.path("timed"), 10, {"--export-cells"}), s.path("")).exit_code,
      0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(std::random_device{}());
  // From the compile to just past the end: most kills land in the (paused) write phase.
  std::uniform_real_distribution<double> when(0.3 * seconds, 1.05 * seconds);
  int saw_old = 0, saw_new = 0;
  for (int round = 0; round < 10; ++round) {
    fs::remove_all(out);
    fs::copy(old_ref, out, fs::copy_options::recursive);
    const double delay = when(rng);
    SCOPED_TRACE("SIGKILL after " + std::to_string(delay) + " s of a " + std::to_string(seconds) +
                 " s run");
    const pid_t pid = startLcrun(runArgs(s.spec(), out, 10, {"--export-cells"}), s.path("o.txt"),
                                 s.path("e.txt"));
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, SIGKILL);
    waitExitCode(pid);
    ASSERT_TRUE(fs::is_directory(out));
    const auto got = setOf(out);
    EXPECT_TRUE(got == old_set || got == new_set) << "a mixed or partial set";
    saw_old += got == old_set;
    saw_new += got == new_set;
  }
  std::printf("killed runs: %d left the old set, %d the new one\n", saw_old, saw_new);
  // The next run clears what the killed ones left next to the folder.
  ASSERT_EQ(runLcrun(runArgs(s.spec(), out, 10, {"--export-cells"}), s.path("")).exit_code, 0);
  EXPECT_EQ(setOf(out), new_set);
  for (const auto& e : fs::directory_iterator(s.dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".out.lcrun-"), std::string::npos)
        << "left behind: " << e.path();
  }
}

TEST(OutputFolder, SecondConcurrentWriterIsRefused) {
  SpecDir s;
  const fs::path out = s.path("out");
  std::optional<ScopedEnv> pause;
  pause.emplace("LCRUN_TEST_WRITE_PAUSE_MS", "400");
  const pid_t first = startLcrun(runArgs(s.spec(), out, 8), s.path("o1.txt"), s.path("e1.txt"));
  pause.reset();
  // The first holds the lock from its start to its end.
  for (int i = 0; i < 400 && !fs::exists(s.path(".out.lcrun.lock")); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const ProcessResult second = runLcrun(runArgs(s.spec(), out, 10), s.path(""));
  EXPECT_EQ(second.exit_code, 1);
  EXPECT_NE(second.err.find("another lcrun is writing '" + out.string() + "'"), std::string::npos)
      << second.err;
  EXPECT_EQ(waitExitCode(first), 0) << readFile(s.path("e1.txt"));
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  EXPECT_FALSE(fs::exists(s.path(".out.lcrun.lock")));
}

TEST(OutputFolder, QueryRefusesAFolderThatMixesTwoRuns) {
  SpecDir s;
  const fs::path a = s.path("a"), b = s.path("b");
  ASSERT_EQ(runLcrun(runArgs(s.spec(), a, 8), s.path("")).exit_code, 0);
  ASSERT_EQ(runLcrun(runArgs(s.spec(), b, 10), s.path("")).exit_code, 0);
  const std::vector<std::string> query = {"query", a.string(), "--at",
                                          "10,20", "--fault",  "frozen(1)"};
  ASSERT_EQ(runLcrun(query, s.path("")).exit_code, 0);
  for (const char* name : {"recovery.lcrec", "results.json"}) {
    SCOPED_TRACE(name);
    const std::string keep = readFile(a / name);
    fs::copy_file(b / name, a / name, fs::copy_options::overwrite_existing);
    const ProcessResult r = runLcrun(query, s.path(""));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("'" + (a / name).string() + "' is not the file"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("mixes files of different runs"), std::string::npos) << r.err;
    writeFile(a / name, keep);
    EXPECT_EQ(runLcrun(query, s.path("")).exit_code, 0);
  }
}

TEST(OutputFolder, KeepsTheUsersOwnFiles) {
  // No path block: lcrun writes no path files and must not remove the user's of those names.
  SpecDir s(baseWith(12, "").substr(0, baseWith(12, "").find("baseline")));
  const fs::path out = s.path("out");
  const std::map<std::string, std::string> mine = {{"fig4.svg", "<svg>mine</svg>\n"},
                                                   {"slice.svg", "<svg>also mine</svg>\n"},
                                                   {"ft_path.csv", "my,own\n"},
                                                   {"notes.txt", "n_d 8 looked fine\n"}};
  for (const auto& [name, text] : mine) writeFile(out / name, text);
  for (int run = 0; run < 2; ++run) {  // into a folder without, then with, lcrun's manifest
    const ProcessResult r = runLcrun(runArgs(s.spec(), out, 8 + run), s.path(""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& [name, text] : mine) EXPECT_EQ(readFile(out / name), text) << name;
    EXPECT_TRUE(fs::exists(out / "results.json"));
  }
  // A user's file under a name this run writes: refused, nothing touched.
  writeFile(s.path("other/results.json"), "{\"mine\": true}\n");
  const ProcessResult r = runLcrun(runArgs(s.spec(), s.path("other"), 8), s.path(""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("was not written by lcrun"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(s.path("other/results.json")), "{\"mine\": true}\n");
}

TEST(OutputFolder, OddSpecNamesGetAFolderOfTheirOwn) {
  SpecDir s;
  fs::copy_file(s.path("s.lc"), s.path("...lc"));
  fs::copy_file(s.path("s.lc"), s.path(".hidden.lc"));
  for (const auto& [spec, folder] : std::vector<std::pair<std::string, std::string>>{
           {"...lc", "out/__"}, {".hidden.lc", "out/_hidden"}}) {
    const ProcessResult r =
        runLcrunIn(s.dir.path(), {spec, "--quiet", "--set", "n_d=8"}, s.path(""));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(s.path(folder) / "results.json")) << spec;
  }
  EXPECT_FALSE(fs::exists(s.path("results.json")));
  EXPECT_TRUE(fs::exists(s.path("arm.yaml")));
  // The working folder itself, by name: refused.
  const ProcessResult r = runLcrunIn(s.dir.path(), {"s.lc", "--quiet", "--out", "."}, s.path(""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--out '.'"), std::string::npos) << r.err;
}

TEST(OutputFolder, SpecOutputBlockIsUsedAndTheCommandLineWins) {
  SpecDir s(std::string(kBaseSpec) +
            "output { directory = \"custom/place\" export_cells = true }\n");
  ProcessResult r = runLcrunIn(s.dir.path(), {"s.lc", "--quiet", "--set", "n_d=8"}, s.path(""));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(s.path("custom/place/results.json")));
  EXPECT_TRUE(fs::exists(s.path("custom/place/cells.csv")));
  EXPECT_FALSE(fs::exists(s.path("out")));
  r = runLcrunIn(s.dir.path(), {"s.lc", "--quiet", "--set", "n_d=8", "--out", "given"}, s.path(""));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(s.path("given/results.json")));
  EXPECT_TRUE(fs::exists(s.path("given/cells.csv")));  // export_cells still from the spec
}

/// Runs lcrun, killing it after `seconds` (then exit_code is -2: it blocked).
ProcessResult runWithin(const std::vector<std::string>& args, const fs::path& scratch,
                        double seconds) {
  const pid_t pid = startLcrun(args, scratch / "o.txt", scratch / "e.txt");
  const auto t0 = std::chrono::steady_clock::now();
  ProcessResult r;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      ::kill(pid, SIGKILL);
      waitExitCode(pid);
      r.exit_code = -2;
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = readFile(scratch / "e.txt");
  return r;
}

TEST(OutputFolder, FifosAreRefusedNotWaitedOn) {
  SpecDir s(baseWith(1, "robot arm = \"arm.fifo\""));
  ASSERT_EQ(::mkfifo(s.path("arm.fifo").c_str(), 0644), 0);
  ASSERT_EQ(::mkfifo(s.path("spec.lc").c_str(), 0644), 0);
  ProcessResult r = runWithin({"check", s.spec()}, s.path(""), 20);
  EXPECT_EQ(r.exit_code, 1) << "blocked on the robot FIFO";
  EXPECT_NE(r.err.find("s.lc:1:13: error: robot model 'arm.fifo' is not a regular file"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  r = runWithin({"check", s.path("spec.lc").string()}, s.path(""), 20);
  EXPECT_EQ(r.exit_code, 1) << "blocked on the spec FIFO";
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;

  SpecDir ok;
  const fs::path out = ok.path("out");
  ASSERT_EQ(runLcrun({"recover", ok.spec(), "--quiet", "--set", "n_d=8", "--out", out.string()},
                     ok.path(""))
                .exit_code,
            0);
  fs::remove(out / "recovery.lcrec");
  ASSERT_EQ(::mkfifo((out / "recovery.lcrec").c_str(), 0644), 0);
  r = runWithin({"query", out.string(), "--at", "10,20", "--fault", "frozen(1)"}, ok.path(""), 20);
  EXPECT_EQ(r.exit_code, 1) << "blocked on the recovery FIFO";
  EXPECT_NE(r.err.find("'" + (out / "recovery.lcrec").string() +
                       "' is not a regular file (it is a FIFO)"),
            std::string::npos)
      << r.err;
}

TEST(OutputFolder, KeepsListedFilesTheUserEdited) {
  SpecDir s;
  const fs::path out = s.path("out");
  ASSERT_EQ(runLcrun(runArgs(s.spec(), out, 8, {"--export-cells"}), s.path("")).exit_code, 0);
  // Edited since lcrun wrote it, and the next run writes no cells.csv: kept, with a warning.
  writeFile(out / "cells.csv", "my edited cells\n");
  ProcessResult r = runLcrun(runArgs(s.spec(), out, 8), s.path(""));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(out / "cells.csv"), "my edited cells\n");
  EXPECT_NE(r.err.find("kept 'cells.csv' in '" + out.string() + "': changed since lcrun wrote"),
            std::string::npos)
      << r.err;
  // Edited under a name the next run writes: refused, the edit kept.
  writeFile(out / "results.json", "{\"my\": \"notes\"}\n");
  r = runLcrun(runArgs(s.spec(), out, 8), s.path(""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'" + (out / "results.json").string() +
                       "' was not written by lcrun (it changed since lcrun wrote it"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(readFile(out / "results.json"), "{\"my\": \"notes\"}\n");
  EXPECT_EQ(readFile(out / "cells.csv"), "my edited cells\n");
}

TEST(OutputFolder, NamesUpToNameMaxWork) {
  SpecDir s;
  for (const std::size_t length : {std::size_t{242}, std::size_t{255}}) {
    const fs::path out = s.path(std::string(length, 'o'));
    for (int run = 0; run < 2; ++run) {  // a new folder, then the swap with the old set
      const ProcessResult r = runLcrun(runArgs(s.spec(), out, 8), s.path(""));
      ASSERT_EQ(r.exit_code, 0) << length << ": " << r.err;
      EXPECT_TRUE(fs::exists(out / "results.json"));
    }
    // s.lc, arm.yaml, the captured streams and the output folders: no lock, no staging left.
    EXPECT_EQ(std::distance(fs::directory_iterator(s.path("")), fs::directory_iterator()),
              length == 242 ? 5 : 6);
  }
}

TEST(OutputFolder, AManifestLcrunDidNotWriteIsALocatedError) {
  SpecDir s;
  const fs::path out = s.path("out");
  ASSERT_EQ(runLcrun({"recover", s.spec(), "--quiet", "--set", "n_d=8", "--out", out.string()},
                     s.path(""))
                .exit_code,
            0);
  nlohmann::json m = nlohmann::json::parse(readFile(out / "manifest.json"));
  m["files"]["results.json"] = "forged";
  writeFile(out / "manifest.json", m.dump(2));
  const ProcessResult r =
      runLcrun({"query", out.string(), "--at", "10,20", "--fault", "frozen(1)"}, s.path(""));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("'" + (out / "manifest.json").string() +
                       "' is not a manifest lcrun wrote (its entry \"results.json\" of "
                       "\"files\" is a string"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lc::testing
