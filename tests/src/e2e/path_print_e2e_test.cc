// End to end: the paths' joint values print as a user typed them or as the lattice's round
// centres (15, not 14.999999999999998), time-free and time-extended, in results.json and the
// CSVs; every printed value still reads back to the same radians.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

/// 30 deg cells, a start and target of round angles; time-extended with `n_t`.
std::string spec(bool timed) {
  return std::string("joints 1..2\n") +
         (timed ? "task {\n  q[1] >= -170deg\n  t <= 0.3 or t >= 0.6 or q[2] <= 100deg\n}\n"
                : "let prox = (q[1] / 1deg + 180) / 360\ntask { prox >= t }\n") +
         "grid { n_d = 12" + (timed ? " n_t = 10" : "") +
         " }\n"
         "fault frozen(j) for j in 1..2\n"
         "path ft from [75, 15]\n"
         "baseline joint_interpolated to [-75, 15]\n";
}

TEST(PathPrintE2E, RoundCentresAndTypedAnglesPrintRound) {
  TempDir dir("path_print");
  // A run of eight 9s or 0s after the point: a degree value that lost its round form.
  const std::regex unround(R"(\.\d*(9{8}|0{8})\d)");
  for (const bool timed : {false, true}) {
    const fs::path file = dir.path() / "round.lc";
    writeFile(file, spec(timed));
    const fs::path out = dir.path() / (timed ? "timed" : "free");
    const ProcessResult r = runLcrun({file.string(), "--out", out.string()}, dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* name : {"ft_path.csv", "ji_path.csv"}) {
      const std::string csv = readFile(out / name);
      std::istringstream lines(csv);
      std::string line;
      std::getline(lines, line);
      const std::vector<std::string> header = splitCsvLine(line);
      while (std::getline(lines, line)) {
        const std::vector<std::string> row = splitCsvLine(line);
        for (std::size_t c = 0; c < header.size() && c < row.size(); ++c) {
          if (header[c].find("_deg") == std::string::npos) continue;
          // JI samples lie on a segment: only the JI cells' centres are round.
          const bool sample = header[c].rfind("sample_", 0) == 0 || (timed && header[c][0] == 'q');
          if (std::string(name) == "ji_path.csv" && sample) continue;
          EXPECT_FALSE(std::regex_search(row[c], unround))
              << name << " " << header[c] << ": " << row[c];
        }
      }
    }
    const nlohmann::json results = nlohmann::json::parse(readFile(out / "results.json"));
    const nlohmann::json& first =
        timed ? results["paths"]["ft"]["steps"][0] : results["ft_path"][0];
    const nlohmann::json& sample = timed ? first["q_deg"] : first["sample_q_deg"];
    EXPECT_EQ(sample, nlohmann::json({75, 15})) << first.dump();
    const nlohmann::json& centre = timed ? first["centre_deg"] : first["q_deg"];
    EXPECT_EQ(centre, nlohmann::json({75, 15})) << first.dump();
  }
}

/// A time-free spec's `baseline joint_interpolated to [..]` is the JI target, as in a
/// time-extended one (docs/semantics.md 7, 9); without it the optimiser's target.
TEST(PathPrintE2E, TimeFreeJiTargetFromTheSpecIsHonoured) {
  TempDir dir("path_ji_target");
  const fs::path file = dir.path() / "target.lc";
  writeFile(file, spec(false));
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(runLcrun({file.string(), "--out", out.string()}, dir.path()).exit_code, 0);
  const nlohmann::json results = nlohmann::json::parse(readFile(out / "results.json"));
  const nlohmann::json& target = results["paths"]["ji_target"];
  EXPECT_EQ(target["q_deg"], nlohmann::json({-75, 15})) << target.dump();
  EXPECT_EQ(target["source"], "spec");
  EXPECT_EQ(results["ji_path"].back()["sample_q_deg"], nlohmann::json({-75, 15}));

  std::string text = spec(false);
  text.erase(text.find("baseline joint_interpolated") + 27);
  writeFile(file, text + "\n");
  const fs::path out2 = dir.path() / "out2";
  ASSERT_EQ(runLcrun({file.string(), "--out", out2.string()}, dir.path()).exit_code, 0);
  const nlohmann::json r2 = nlohmann::json::parse(readFile(out2 / "results.json"));
  EXPECT_EQ(r2["paths"]["ji_target"]["source"], "optimiser");
}

}  // namespace
}  // namespace lc::testing
