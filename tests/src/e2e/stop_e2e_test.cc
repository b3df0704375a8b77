// Stopping, stage by stage (issue 10): one cause, one exit code, whatever the stage. The time
// limit is made to expire as each stage starts (the LCRUN_TEST_STOP_AT hook of
// src/pipeline/pipeline.cc, which sets the run's deadline in the past, so the real stop path runs);
// every run must exit kExitTimeLimit (124), say which stage it stopped in, and leave no output file
// and no temporary. A real --time-limit during a max_over_q compile must stop the same way.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

const std::string kSpec = std::string(LC_SOURCE_DIR) + "/specs/planar3r_faults.lc";

void expectNothingWritten(const fs::path& out) {
  if (!fs::exists(out)) return;
  for (const auto& e : fs::directory_iterator(out)) {
    ADD_FAILURE() << "a stopped run left " << e.path();
  }
}

struct StopCase {
  const char* stage;    // LCRUN_TEST_STOP_AT
  const char* message;  // what stderr must say
};

class StopAtStage : public ::testing::TestWithParam<StopCase> {};

TEST_P(StopAtStage, ExitsWithTheTimeLimitCodeAndWritesNothing) {
  const StopCase& c = GetParam();
  TempDir dir(std::string("stop_") + c.stage);
  const fs::path out = dir.path() / "out";
  ::setenv("LCRUN_TEST_STOP_AT", c.stage, 1);
  const ProcessResult r = runLcrun(
      {kSpec, "--set", "n_d=12", "--quiet", "--export-cells", "--out", out.string()}, dir.path());
  ::unsetenv("LCRUN_TEST_STOP_AT");
  EXPECT_EQ(r.exit_code, 124) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  expectNothingWritten(out);
}

INSTANTIATE_TEST_SUITE_P(
    EveryStage, StopAtStage,
    ::testing::Values(StopCase{"compile", "time limit reached during the compile"},
                      StopCase{"decompose", "time limit reached during decomposition"},
                      StopCase{"recovery", "time limit reached during recovery"},
                      StopCase{"paths", "time limit reached during the path search"},
                      StopCase{"write", "time limit reached during writing"}),
    [](const ::testing::TestParamInfo<StopCase>& p) { return std::string(p.param.stage); });

TEST(StopAtStage, DecomposeAndRecoverCommandsUseTheSameCode) {
  for (const char* command : {"decompose", "recover"}) {
    TempDir dir(std::string("stop_cmd_") + command);
    const fs::path out = dir.path() / "out";
    ::setenv("LCRUN_TEST_STOP_AT", "decompose", 1);
    const ProcessResult r =
        runLcrun({command, kSpec, "--set", "n_d=12", "--quiet", "--out", out.string()}, dir.path());
    ::unsetenv("LCRUN_TEST_STOP_AT");
    EXPECT_EQ(r.exit_code, 124) << command << ": " << r.err;
    expectNothingWritten(out);
  }
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(StopAtStage, ATimeExtendedRunSaysNothingWasWrittenOnce) {
  TempDir dir("stop_time_once");
  const fs::path out = dir.path() / "out";
  for (const char* stage : {"decompose", "recovery"}) {
    SCOPED_TRACE(stage);
    ::setenv("LCRUN_TEST_STOP_AT", stage, 1);
    const ProcessResult r =
        runLcrun({std::string(LC_SOURCE_DIR) + "/specs/puma560_moving_obstacle.lc", "--set",
                  "n_d=6", "--quiet", "--out", out.string()},
                 dir.path());
    ::unsetenv("LCRUN_TEST_STOP_AT");
    EXPECT_EQ(r.exit_code, 124) << r.err;
    EXPECT_EQ(occurrences(r.err, "nothing was written"), 1u) << r.err;
    expectNothingWritten(out);
  }
}

TEST(StopAtStage, AStoppedRunSaysWhatItsCheckpointKeeps) {
  TempDir dir("stop_checkpoint");
  const fs::path out = dir.path() / "out", ck = dir.path() / "ck";
  ::setenv("LCRUN_TEST_STOP_AT", "recovery", 1);
  const ProcessResult r = runLcrun(
      {kSpec, "--set", "n_d=12", "--quiet", "--out", out.string(), "--checkpoint", ck.string()},
      dir.path());
  ::unsetenv("LCRUN_TEST_STOP_AT");
  EXPECT_EQ(r.exit_code, 124) << r.err;
  EXPECT_EQ(r.err.find("nothing was written"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no output was written, but the checkpoint '" + ck.string() + "' keeps "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the same command with --resume goes on from there"), std::string::npos)
      << r.err;
  expectNothingWritten(out);
}

TEST(TimeLimit, StopsAMaxOverQCompile) {
  // The Puma's d_max by max_over_q takes seconds (docs/benchmarks.md); a 0.3 s limit must stop
  // it, in the compile, with the time-limit code, well before the search would have finished.
  TempDir dir("stop_extremum");
  const fs::path spec = dir.path() / "dmax.lc";
  writeFile(spec, "robot puma = \"" + std::string(LC_SOURCE_DIR) +
                      "/specs/robots/puma560.yaml\"\n"
                      "joints 1..5\n"
                      "param goal = [55, -430, 1472]\n"
                      "param d_max = max_over_q(norm(position(q) - goal))\n"
                      "task { (d_max - norm(position(q) - goal)) / d_max >= t }\n");
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessResult r = runLcrun(
      {spec.string(), "--time-limit", "0.3", "--quiet", "--out", (dir.path() / "out").string()},
      dir.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 124) << r.err;
  EXPECT_NE(r.err.find("time limit reached during the compile"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("error: max_over_q"), std::string::npos) << "no spec diagnostic for a stop";
  EXPECT_LT(seconds, 3.0);
  expectNothingWritten(dir.path() / "out");
}

/// A spec whose lowering takes the whole step budget (2^29 calls of f0), a measurable compile
/// time (about 0.22 s): `def f_k(x) = f_(k-1)(f_(k-1)(x))`.
std::string doublingDefsSpec() {
  std::string text = "robot arm = \"" + std::string(LC_SOURCE_DIR) +
                     "/specs/robots/planar3r.yaml\"\njoints 1..3\ndef f0(x) = sin(x) * 1rad + x\n";
  for (int k = 1; k < 30; ++k) {
    text += "def f" + std::to_string(k) + "(x) = f" + std::to_string(k - 1) + "(f" +
            std::to_string(k - 1) + "(x))\n";
  }
  return text + "task { f29(q[1]) <= 1rad }\n";
}

TEST(TimeLimit, StopsTheLoweringOfASpec) {
  // The limit covers the whole compile (issue 16), not only max_over_q: without a limit this
  // spec ends on the compile's step budget (exit 1), after about 0.22 s on a 2-core machine
  // (1.9 s under ASan); a 0.05 s limit stops it first. (It was 0.2 s, which lost that race
  // once the builds got faster.)
  TempDir dir("stop_lowering");
  const fs::path spec = dir.path() / "doubling.lc";
  writeFile(spec, doublingDefsSpec());
  const ProcessResult r = runLcrun(
      {spec.string(), "--time-limit", "0.05", "--quiet", "--out", (dir.path() / "out").string()},
      dir.path());
  EXPECT_EQ(r.exit_code, 124) << r.err;
  EXPECT_NE(r.err.find("time limit reached during the compile"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("steps"), std::string::npos) << "the limit, not the budget: " << r.err;
  expectNothingWritten(dir.path() / "out");
}

TEST(MaxMemory, CoversTheCompile) {
  // A generated spec of 60,000 lets holds more than 8 MiB while it is lexed and parsed: the
  // compile stops with a located error naming the budget (under a sanitizer, whose own
  // memory is larger, it may stop before reading the file: the same budget is named).
  TempDir dir("stop_memory");
  const fs::path spec = dir.path() / "lets.lc";
  std::string text = "robot arm = \"" + std::string(LC_SOURCE_DIR) +
                     "/specs/robots/planar3r.yaml\"\njoints 1..3\n";
  for (int i = 0; i < 60000; ++i) {
    text += "let a" + std::to_string(i) + " = q[1] * 2 + " + std::to_string(i) + "deg\n";
  }
  writeFile(spec, text + "task { q[1] <= 1rad }\n");
  const ProcessResult r = runLcrun(
      {spec.string(), "--max-memory", "8M", "--quiet", "--out", (dir.path() / "out").string()},
      dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("the memory budget of 8.0 MiB (--max-memory)"), std::string::npos) << r.err;
  const bool located = r.err.find("lets.lc:") != std::string::npos &&
                       r.err.find("error: the compile stopped here") != std::string::npos;
  const bool before_reading = r.err.find("cannot read spec") != std::string::npos;
  EXPECT_TRUE(located || before_reading) << r.err;
  expectNothingWritten(dir.path() / "out");
}

TEST(TimeLimit, HugeLimitMeansNoLimit) {
  // 1e10 s overflowed the clock and stopped at once (issue 16): it must run to the end.
  TempDir dir("stop_huge");
  const ProcessResult r = runLcrun({kSpec, "--set", "n_d=8", "--time-limit", "1e10", "--quiet",
                                    "--out", (dir.path() / "out").string()},
                                   dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "results.json"));
}

}  // namespace
}  // namespace lc::testing
