// End to end: lattice ranges per joint (`grid { range q1 = [lo, hi] }`, docs/language.md
// "Lattice ranges") as a user runs them on specs/planar3r_faults.lc. A cell's verdict and
// utility bounds depend on its box only, so every cell of a ranged run equals the full run's cell
// with the same box; the lattice spans the range; a full turn wraps; a start outside the range
// is snapped into it.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc {
namespace {

using nlohmann::json;
using testing::ProcessResult;
using testing::readFile;
using testing::runLcrun;
using testing::TempDir;
using testing::writeFile;

/// planar3r_faults with `extra` in its grid block, written to dir (robot path made absolute).
std::string rangedSpec(const TempDir& dir, const std::string& name, const std::string& extra) {
  std::string text = readFile(LC_SOURCE_DIR "/specs/planar3r_faults.lc");
  const std::size_t robot = text.find("\"robots/");
  text.replace(robot + 1, 7, LC_SOURCE_DIR "/specs/robots/");
  const std::size_t grid = text.find("grid { n_d = n_d }");
  text.replace(grid, 18, "grid { n_d = n_d" + extra + " }");
  const std::string path = (dir.path() / (name + ".lc")).string();
  writeFile(path, text);
  return path;
}

/// cells.csv rows keyed by their box's lower corner (degrees, rounded to 1e-6): status,
/// util_lo, util_hi as written.
std::map<std::vector<long>, std::string> cellsByBox(const std::string& out) {
  const json res = json::parse(readFile(out + "/results.json"));
  std::istringstream in(readFile(out + "/cells.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  std::map<std::vector<long>, std::string> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::stringstream r(line); std::getline(r, line, ',');) f.push_back(line);
    std::vector<long> box;
    std::string values;
    for (std::size_t c = 0; c < header.size() && c < f.size(); ++c) {
      const std::string& h = header[c];
      if (h.size() == 2 && h[0] == 'x') {
        const json& a = res["lattice"][h[1] - '1'];
        const double lo =
            a["lo_deg"].get<double>() + std::stod(f[c]) * a["width_deg"].get<double>();
        box.push_back(std::lround(lo * 1e6));
      }
      if (h == "status" || h == "util_lo" || h == "util_hi") values += h + "=" + f[c] + " ";
    }
    rows[box] = values;
  }
  return rows;
}

TEST(LatticeRangeE2e, ARangedRunHasTheFullRunsCellsInTheRange) {
  TempDir dir("lattice_range");
  const std::string full = (dir.path() / "full").string(),
                    ranged = (dir.path() / "ranged").string();
  ASSERT_EQ(
      runLcrun({"decompose", rangedSpec(dir, "full", ""), "--quiet", "--out", full}, dir.path())
          .exit_code,
      0);
  const ProcessResult r = runLcrun(
      {"decompose",
       rangedSpec(dir, "ranged", ", range q1 = [-90deg, 90deg], range wrist = [0deg, 180deg]"),
       "--quiet", "--out", ranged},
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(ranged + "/results.json"));
  const json full_res = json::parse(readFile(full + "/results.json"));
  EXPECT_EQ(res["lattice"][0]["lo_deg"], -90.0);
  EXPECT_EQ(res["lattice"][0]["count"].get<int>() * 2, full_res["lattice"][0]["count"].get<int>());
  EXPECT_EQ(res["lattice"][2]["lo_deg"], 0.0);
  const auto a = cellsByBox(full), b = cellsByBox(ranged);
  ASSERT_EQ(b.size() * 4, a.size());  // half of joint 1, half of joint 3
  for (const auto& [box, values] : b) {
    ASSERT_TRUE(a.count(box)) << "a cell of the ranged run outside the full lattice";
    EXPECT_EQ(values, a.at(box));
  }
}

TEST(LatticeRangeE2e, AFullTurnWrapsAndAStartOutsideIsSnappedIn) {
  TempDir dir("lattice_range_turn");
  const std::string out = (dir.path() / "out").string();
  const ProcessResult r = runLcrun(
      {rangedSpec(dir, "turn", ", range q2 = [-180deg, 180deg], range q3 = [0deg, 120deg]"),
       "--quiet", "--out", out},
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  EXPECT_TRUE(res["lattice"][1]["wraps"].get<bool>());
  EXPECT_FALSE(res["lattice"][2]["wraps"].get<bool>());
  // The start's wrist angle (170 deg) lies outside [0, 120] deg: both motions start in the range.
  for (const json& step : res["ft_path"]) {
    const double q3 = step["sample_q_deg"][2].get<double>();
    EXPECT_GE(q3, 0 - 1e-9);
    EXPECT_LE(q3, 120 + 1e-9);
  }
}

}  // namespace
}  // namespace lc
