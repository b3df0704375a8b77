// Limits that limit (issue 16): --time-limit, SIGTERM and Ctrl-C act within a cell, not only
// between chunks of 512 cells, so a run of slow cells stops within about a second of the
// limit; a limit past what the clock can hold (--time-limit 1e10) is no limit, not a deadline
// in the past. The slow spec: a disjunction whose two halves meet on a plane through every
// cell along q1 = q2 + q3; interval arithmetic cannot prove either half on a box the plane
// crosses, so certified mode bisects such a cell to split_depth 30, about 2^20 boxes a cell
// (the whole run would take hours; before the fix --time-limit 2 stopped after minutes).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using Clock = std::chrono::steady_clock;

std::string slowSpec() {
  return "robot arm = \"" + std::string(LC_SOURCE_DIR) +
         "/specs/robots/planar3r.yaml\"\n"
         "joints 1..3\n"
         "task {\n"
         "  q[1] <= q[2] + q[3] or q[1] >= q[2] + q[3]\n"
         "}\n"
         "grid { n_d = 12  split_depth = 30 }\n";
}

/// Waits for pid at most `limit_s` seconds; kills it (SIGKILL) and returns -1 past that.
int waitAtMost(pid_t pid, double limit_s) {
  const auto t0 = Clock::now();
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
      return -1;
    }
    if (std::chrono::duration<double>(Clock::now() - t0).count() > limit_s) {
      ::kill(pid, SIGKILL);
      waitExitCode(pid);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TEST(RunControl, TimeLimitStopsWithinASlowCell) {
  TempDir dir("time_limit_slow");
  writeFile(dir.path() / "slow.lc", slowSpec());
  const auto t0 = Clock::now();
  const pid_t pid =
      startLcrun({"decompose", (dir.path() / "slow.lc").string(), "--out",
                  (dir.path() / "out").string(), "--quiet", "--threads", "2", "--time-limit", "2"},
                 dir.path() / "o.txt", dir.path() / "e.txt");
  const int code = waitAtMost(pid, 30);
  const double seconds = secondsSince(t0);
  const std::string err = readFile(dir.path() / "e.txt");
  ASSERT_NE(code, -1) << "still running after 30 s";
  EXPECT_EQ(code, 124) << err;  // --time-limit reached (src/pipeline/exit_codes.h)
  EXPECT_NE(err.find("time limit"), std::string::npos) << err;
  EXPECT_LT(seconds, 5.0) << err;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "cells.csv"));
}

TEST(RunControl, SigtermStopsWithinASlowCell) {
  TempDir dir("sigterm_slow");
  writeFile(dir.path() / "slow.lc", slowSpec());
  const pid_t pid = startLcrun({"decompose", (dir.path() / "slow.lc").string(), "--out",
                                (dir.path() / "out").string(), "--quiet", "--threads", "2"},
                               dir.path() / "o.txt", dir.path() / "e.txt");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto t0 = Clock::now();
  ::kill(pid, SIGTERM);
  const int code = waitAtMost(pid, 30);
  const double seconds = secondsSince(t0);
  const std::string err = readFile(dir.path() / "e.txt");
  ASSERT_NE(code, -1) << "still running 30 s after SIGTERM";
  EXPECT_EQ(code, 130) << err;
  EXPECT_LT(seconds, 3.0) << err;
}

// 1e10 s is 1e19 ns, past the 64-bit nanosecond clock: converting it overflowed into a
// deadline in the past and every run stopped at once.
TEST(RunControl, HugeTimeLimitIsNoLimit) {
  TempDir dir("time_limit_huge");
  const ProcessResult r =
      runLcrun({"decompose", std::string(LC_SOURCE_DIR) + "/specs/planar2r_reach.lc", "--out",
                (dir.path() / "out").string(), "--quiet", "--time-limit", "1e10"},
               dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "cells.csv"));
}

}  // namespace
}  // namespace lc::testing
