// Interrupted runs leave no partial output (issue 6): a run is killed at a random moment
// (SIGINT: the clean path; SIGKILL: nothing runs after it) and the output folder is checked.
// Every file an interrupted run left under its final name must be identical to the complete
// run's (outputs are written to a temporary and renamed, src/io/atomic_file.h); after SIGINT no
// temporary is left either. The random delay is printed so a failure can be replayed.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"
#include "tests/src/e2e/output_compare.h"

namespace lc::testing {
namespace {

const std::string kPuma = std::string(LC_SOURCE_DIR) + "/specs/puma560.lc";
const std::string kReachable = std::string(LC_SOURCE_DIR) + "/specs/puma560_reachable.lc";

std::vector<std::string> withOut(std::vector<std::string> args, const fs::path& out) {
  args.push_back("--out");
  args.push_back(out.string());
  return args;
}

bool isTemporary(const fs::path& p) {
  return p.filename().string().find(".tmp.") != std::string::npos;
}

/// Checks what an interrupted run left in `out` against the complete run in `ref`.
void checkLeftovers(const fs::path& out, const fs::path& ref, bool allow_temporaries) {
  if (!fs::exists(out)) return;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (isTemporary(e.path())) {
      EXPECT_TRUE(allow_temporaries) << "temporary left behind: " << e.path();
      continue;
    }
    ASSERT_TRUE(fs::exists(ref / name)) << "unexpected file " << name;
    if (name == "results.json") {
      const nlohmann::json got = resultsWithoutMeasurements(e.path());
      const nlohmann::json want = resultsWithoutMeasurements(ref / name);
      EXPECT_TRUE(got == want) << "results.json differs: "
                               << nlohmann::json::diff(want, got).dump();
    } else if (name == "manifest.json") {
      EXPECT_TRUE(manifestWithoutRun(e.path()) == manifestWithoutRun(ref / name));
    } else {
      EXPECT_TRUE(readFile(e.path()) == readFile(ref / name)) << name << " is partial";
    }
  }
}

/// Runs `args` to completion (the reference, timed), then `rounds` times kills a fresh run
/// with `sig` at a random moment within the reference's run time and checks the folder.
void killMidway(const std::string& tag, const std::vector<std::string>& args, int sig, int rounds) {
  TempDir dir(tag);
  const fs::path ref = dir.path() / "ref";
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessResult full = runLcrun(withOut(args, ref), dir.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(full.exit_code, 0) << full.err;
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<double> when(0.05 * seconds, 0.95 * seconds);
  int interrupted = 0;
  // The reference's time is measured under whatever else runs on the machine (ctest -j), so a
  // later run may be faster and finish before a delay drawn from it. Rounds after the first
  // `rounds` are taken only while nothing was interrupted yet, with delays halved each time
  // (down to ~1/64 of the reference), so the check below fails only if no kill ever landed.
  const int max_rounds = rounds + 6;
  for (int round = 0; round < max_rounds; ++round) {
    if (round >= rounds && interrupted > 0) break;
    const fs::path out = dir.path() / ("run" + std::to_string(round));
    const double delay =
        round < rounds ? when(rng) : 0.05 * seconds * std::ldexp(1.0, -(round - rounds));
    SCOPED_TRACE("signal " + std::to_string(sig) + " after " + std::to_string(delay) + " s of a " +
                 std::to_string(seconds) + " s run");
    const pid_t pid = startLcrun(withOut(args, out), dir.path() / "o.txt", dir.path() / "e.txt");
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, sig);
    const int code = waitExitCode(pid);
    const std::string err = readFile(dir.path() / "e.txt");
    if (sig == SIGINT) {
      // Either it stopped (130, "interrupted") or it had already finished (0).
      EXPECT_TRUE(code == 130 || code == 0) << code << "\n" << err;
    } else {
      EXPECT_TRUE(code == 128 + SIGKILL || code == 0) << code;
    }
    checkLeftovers(out, ref, /*allow_temporaries=*/sig == SIGKILL);
    if (code != 0) ++interrupted;
  }
  // A test where every run finished first would check nothing.
  EXPECT_GT(interrupted, 0);
}

const std::vector<std::string> kDecompose = {"decompose", kPuma,       "--set", "n_d=12",
                                             "--quiet",   "--threads", "2"};
const std::vector<std::string> kRun = {kReachable,  "--set", "n_d=10",        "--quiet",
                                       "--threads", "2",     "--export-cells"};

TEST(Interrupt, DecomposeSigint) { killMidway("int_decompose", kDecompose, SIGINT, 3); }
TEST(Interrupt, DecomposeSigkill) { killMidway("kill_decompose", kDecompose, SIGKILL, 2); }
TEST(Interrupt, RunSigint) { killMidway("int_run", kRun, SIGINT, 3); }
TEST(Interrupt, RunSigkill) { killMidway("kill_run", kRun, SIGKILL, 2); }

}  // namespace
}  // namespace lc::testing
