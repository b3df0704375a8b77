// End to end: a run whose start has no inside cell near it says why (docs/decomposition.md):
// exit status 4, the decomposition's results written (results.json with `nothing_inside`,
// cells.csv with --export-cells, nothing of the later stages), the counts and, per literal, in
// how many cells that are not inside it decided, with hints; cells.csv names each such cell's
// deciding literal.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

// The tip must be 1850 mm out, past the arm's full stretch (1800 mm): no point holds it, and
// the reach literal decides every cell; `near` asks for 1790 mm, which only q2 near 0 reaches,
// inside no 30 deg cell: those cells are mixed.
std::string spec(const char* reach) {
  return std::string("robot arm = \"arm.yaml\"\n") +  // 1
         "joints 1..2\n" +                            // 2
         "let reach = norm(position(q)) / 1800\n" +   // 3
         "task {\n" +                                 // 4
         "  reach >= t\n" +                           // 5
         "  norm(position(q)) >= " + reach + "\n" +   // 6
         "  q[2] >= -170deg\n" +                      // 7
         "}\n" +                                      // 8
         "grid { n_d = 12 }\n" +                      // 9
         "path ft from [10, 20]\n";                   // 10
}

struct Outcome {
  ProcessResult r;
  nlohmann::json results;
  std::set<std::string> files;
  std::map<std::string, int> status, deciding;  ///< cells.csv counts
};

Outcome runSpec(const TempDir& dir, const std::string& text) {
  writeFile(dir.path() / "s.lc", text);
  fs::copy_file(fs::path(LC_SOURCE_DIR) / "specs/robots/planar2r.yaml", dir.path() / "arm.yaml",
                fs::copy_options::overwrite_existing);
  const fs::path out = dir.path() / "out";
  Outcome run;
  run.r = runLcrun({(dir.path() / "s.lc").string(), "--export-cells", "--out", out.string()},
                   dir.path());
  for (const auto& e : fs::directory_iterator(out)) run.files.insert(e.path().filename().string());
  run.results = nlohmann::json::parse(readFile(out / "results.json"));
  std::istringstream in(readFile(out / "cells.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "id,x1,x2,status,util_lo,util_hi,deciding_literal");
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    ++run.status[f[3]];
    ++run.deciding[f[6]];
  }
  return run;
}

TEST(NothingInside, ReportsCountsDecidingLiteralAndExitStatus) {
  TempDir dir("nothing_inside");
  const Outcome run = runSpec(dir, spec("1850"));
  EXPECT_EQ(run.r.exit_code, 4) << run.r.err;
  EXPECT_EQ(run.files, (std::set<std::string>{"cells.csv", "results.json", "manifest.json"}));
  const nlohmann::json& cells = run.results["cells"];
  EXPECT_EQ(cells["inside"], 0);
  EXPECT_EQ(cells["outside"].get<int>() + cells["mixed"].get<int>() + cells["unknown"].get<int>(),
            144);
  EXPECT_FALSE(run.results.contains("ft_path"));  // no later stage ran
  const nlohmann::json& why = run.results["nothing_inside"];
  EXPECT_EQ(why["reason"], "no cell is inside the task");
  ASSERT_EQ(why["deciding_literals"].size(), 1u);
  EXPECT_EQ(why["deciding_literals"][0]["literal"], "norm(position(q)) >= 1850");
  EXPECT_EQ(why["deciding_literals"][0]["where"], (dir.path() / "s.lc").string() + ":6:3");
  EXPECT_EQ(why["deciding_literals"][0]["cells"], 144);
  ASSERT_FALSE(why["hints"].empty());
  EXPECT_NE(why["hints"][0].get<std::string>().find("a wider tolerance in"), std::string::npos);
  // cells.csv: every cell is decided by that literal, and the file's counts are results.json's.
  EXPECT_EQ(run.deciding.at("norm(position(q)) >= 1850"), 144);
  EXPECT_EQ(run.status.count("inside"), 0u);
  for (const auto& [status, n] : run.status) EXPECT_EQ(cells[status], n) << status;
  // The terminal: why, the counts, the literal, the hints, what was written.
  EXPECT_NE(run.r.err.find("lcrun: error: no cell is inside the task; no fault tolerant path: "
                           "the decomposition's results are written (exit status 4)"),
            std::string::npos)
      << run.r.err;
  EXPECT_NE(run.r.out.find("144 cells in the limits: 0 inside"), std::string::npos) << run.r.out;
  EXPECT_NE(run.r.out.find("  144 cells: 'norm(position(q)) >= 1850' ("), std::string::npos)
      << run.r.out;
  EXPECT_NE(run.r.out.find("hint: "), std::string::npos) << run.r.out;
  EXPECT_NE(run.r.out.find("{cells.csv, results.json, manifest.json}"), std::string::npos);
}

TEST(NothingInside, MixedCellsHintAtAFinerLatticeOnTheLiteralsJoints) {
  TempDir dir("nothing_inside_mixed");
  const Outcome run = runSpec(dir, spec("1790"));
  EXPECT_EQ(run.r.exit_code, 4) << run.r.err;
  const nlohmann::json& cells = run.results["cells"];
  EXPECT_EQ(cells["inside"], 0);
  EXPECT_GT(cells["mixed"].get<int>(), 0);
  const nlohmann::json& why = run.results["nothing_inside"];
  EXPECT_EQ(why["deciding_literals"][0]["literal"], "norm(position(q)) >= 1790");
  EXPECT_EQ(why["deciding_literals"][0]["joints"], nlohmann::json({"shoulder", "elbow"}));
  EXPECT_NE(why["hints"][0].get<std::string>().find(
                "a finer n_d on the joints 'norm(position(q)) >= 1790' depends on (shoulder, "
                "elbow; cells now shoulder 30 deg, elbow 30 deg wide)"),
            std::string::npos)
      << why["hints"][0];
}

}  // namespace
}  // namespace lc::testing
