// --max-memory counts every stage, not only the decomposition: each stage's estimate
// (src/pipeline/pipeline.cc, runtime::estimateRecovery, runtime::estimatePathsBytes) is checked
// before it allocates, on top of what the earlier stages keep, and a refusal gives the figures. The
// base planar arm at n_d = 100 has 8,836 cells: its decomposition needs about 220 KiB, recovery a
// little more, the paths stage (a bound of its fixed arrays: its label store is checked as it
// grows, tests/runtime/paths/sorted_min_test.cc) about 750 KiB more.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/src/e2e/bad_input_cases.h"
#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

ProcessResult runWithBudget(const TempDir& dir, const std::string& budget) {
  return runLcrun(
      {(dir.path() / "s.lc").string(), "--quiet", "--threads", "1", "--containment", "fast",
       "--set", "n_d=100", "--max-memory", budget, "--out", (dir.path() / "out").string()},
      dir.path());
}

TEST(MemoryGuard, EveryStageIsCountedBeforeItAllocates) {
  TempDir dir("memory");
  writeFile(dir.path() / "s.lc", kBaseSpec);
  writeFile(dir.path() / "arm.yaml", kArmYaml);
  // Enough for the decomposition, not for recovery on top of the cell table.
  ProcessResult r = runWithBudget(dir, "330K");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("lcrun: error: the recovery stage at n_d = 100 needs about"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("2 faults: 8836 cells x 12 bytes for the motions and longevities"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("over the memory budget of 330 KiB"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
  // Enough for recovery, not for the paths stage's bound.
  r = runWithBudget(dir, "800K");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("lcrun: error: the paths stage at n_d = 100 needs about"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
  r = runWithBudget(dir, "64M");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "results.json"));
}

/// results.json's run facts: (estimated_bytes, process_peak_rss_bytes).
std::pair<double, double> estimateAndPeak(const fs::path& out) {
  const nlohmann::json j = nlohmann::json::parse(readFile(out / "results.json"));
  return {j["run"]["estimated_bytes"].get<double>(),
          j["run"]["process_peak_rss_bytes"].get<double>()};
}

/// A time-extended run's estimate (what the budget is checked against) covers what the run
/// holds at its peak: the space-time arrays and the FT path's dynamic programme, whose
/// per-slice layers once grew with the moves tried and were not counted. The process's own
/// baseline (the program and its libraries) is the peak of the same spec at a tiny grid.
TEST(MemoryGuard, TimeExtendedEstimateCoversThePeak) {
  TempDir dir("memory_time");
  const std::string spec = std::string(LC_SOURCE_DIR) + "/specs/planar2r_time_window.lc";
  auto run = [&](const char* n_d, const char* n_t, const char* out) {
    const ProcessResult r = runLcrun({spec, "--quiet", "--threads", "2", "--set", n_d, "--set", n_t,
                                      "--out", (dir.path() / out).string()},
                                     dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return estimateAndPeak(dir.path() / out);
  };
  const auto [tiny_estimate, baseline] = run("n_d=12", "n_t=2", "tiny");
  const auto [estimate, peak] = run("n_d=60", "n_t=400", "big");
  const double held = peak - baseline;
  EXPECT_GT(held, 16e6) << "the run should hold tens of MB: " << peak << " - " << baseline;
  EXPECT_GE(estimate, held) << "estimate " << estimate << " B, held " << held << " B";
  EXPECT_LE(estimate, 3 * held) << "estimate " << estimate << " B, held " << held << " B";
  (void)tiny_estimate;
}

}  // namespace
}  // namespace lc::testing
