#pragma once
// Comparing lcrun output folders: byte-identical files, results.json equal except its "run"
// object (timings, thread count, peak memory: the fields that legitimately vary between runs).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {

/// results.json keeps every process fact (timings, thread count, memory that grows with the
/// threads) under the top-level "run" object, and only there: dropping it leaves what must be
/// identical across runs, threads and ranks.
inline void dropRunMeasurements(nlohmann::json* j) {
  if (j->is_object()) j->erase("run");
}

inline nlohmann::json resultsWithoutMeasurements(const fs::path& p) {
  nlohmann::json j = nlohmann::json::parse(readFile(p), nullptr, /*allow_exceptions=*/false);
  dropRunMeasurements(&j);
  return j;
}

/// manifest.json without what names the run (docs/outputs.md): its id, its staging folder and
/// results.json's digest (results.json holds the run's timings). The rest (the other files'
/// sizes and hashes, the command, the spec) must be identical across runs.
inline nlohmann::json manifestWithoutRun(const fs::path& p) {
  nlohmann::json j = nlohmann::json::parse(readFile(p), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return j;
  j.erase("run_id");
  j.erase("staging");
  if (j.contains("files") && j["files"].is_object()) j["files"].erase("results.json");
  return j;
}

/// Expects every file of `a` to exist in `b` with the same bytes (results.json: same JSON
/// without run measurements), and the same set of files.
inline void expectSameOutputs(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(a)) names_a.push_back(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b)) names_b.push_back(e.path().filename().string());
  std::sort(names_a.begin(), names_a.end());
  std::sort(names_b.begin(), names_b.end());
  EXPECT_EQ(names_a, names_b);
  for (const std::string& n : names_a) {
    if (n == "results.json") {
      const nlohmann::json ja = resultsWithoutMeasurements(a / n);
      const nlohmann::json jb = resultsWithoutMeasurements(b / n);
      EXPECT_TRUE(ja == jb) << n << " differs: " << nlohmann::json::diff(ja, jb).dump();
    } else if (n == "manifest.json") {
      const nlohmann::json ja = manifestWithoutRun(a / n);
      const nlohmann::json jb = manifestWithoutRun(b / n);
      EXPECT_TRUE(ja == jb) << n << " differs: " << nlohmann::json::diff(ja, jb).dump();
    } else {
      EXPECT_TRUE(readFile(a / n) == readFile(b / n))
          << n << " differs between " << a << " and " << b;
    }
  }
}

}  // namespace lc::testing
