// End to end: what the recovery and paths numbers mean where issue 16 found them misleading
// (docs/semantics.md 4-7, revised): a static fault's L = 0 where it hits, JI samples that violate
// the task, the frozen joint's value in query waypoints, a start on a lattice plane, the
// slice.svg colour scale with T = 2, `settings { longevity = guaranteed }`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

/// Two joints (no robot: q[1], q[2] over +-180 deg), 30 deg cells. The task keeps out of the
/// joint-space box |q1| < 20, |q2| < 20 deg (so the 4 cells of [-30, 30]^2 are not inside; the
/// bounds are off the lattice planes so that no verdict hangs on rounding); utility rises with
/// q1 up to T = 2 at q1 = 180. The start (-30, 0) lies on the lattice planes q1 = -30, q2 = 0.
constexpr const char* kBoxSpec = R"(joints 1..2
param n_d = 12
let prox = (q[1] / 1deg + 180) / 180
task {
  prox >= t
  q[1] <= -20deg or q[1] >= 20deg or q[2] <= -20deg or q[2] >= 20deg
}
grid { n_d = n_d }
settings { horizon = 2 }
fault frozen(j) for j in 1..2
%EXTRA%
path ft from [-30, 0]
baseline joint_interpolated
)";

struct SpecRun {
  ProcessResult process;
  json results;
  std::string out;
};

std::string boxSpec(const std::string& extra) {
  std::string s = kBoxSpec;
  s.replace(s.find("%EXTRA%"), 7, extra);
  return s;
}

SpecRun runSpec(const TempDir& dir, const std::string& text) {
  const fs::path spec = dir.path() / "box.lc";
  writeFile(spec, text);
  SpecRun r;
  r.out = (dir.path() / "out").string();
  r.process =
      runLcrun({spec.string(), "--threads", "2", "--export-cells", "--out", r.out}, dir.path());
  if (r.process.exit_code == 0) r.results = json::parse(readFile(fs::path(r.out) / "results.json"));
  return r;
}

const json& faultNamed(const json& results, const std::string& name) {
  for (const json& f : results["faults"]) {
    if (f["name"] == name) return f;
  }
  static const json none;
  return none;
}

TEST(SemanticsE2E, StaticFaultHasLongevityZeroWhereItHits) {
  TempDir dir("sem_static");
  // A keep-out band q2 in (-50, 50) deg the task did not model: every inside cell meeting it
  // violates the task at once when the fault appears.
  const SpecRun r = runSpec(dir, boxSpec("fault band { q[2] <= -50deg or q[2] >= 50deg }"));
  ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
  const json& band = faultNamed(r.results, "band");
  ASSERT_FALSE(band.is_null());
  const uint64_t inside = r.results["cells"]["inside"];
  // Rows q2 in [-60, 60] (4 of 12) minus the cells that are not inside: the task's own box
  // (4 cells) and the column q1 in [-180, -150] (prox = 0 at its edge: unknown), 48 - 8.
  EXPECT_EQ(band["violated"], 40u);
  EXPECT_EQ(band["applicable"].get<uint64_t>() + band["violated"].get<uint64_t>(), inside);
  EXPECT_TRUE(band["warning"].is_null());
  // The FT path never stands in a cell where the band would violate the task (L_w = 0 there).
  for (const json& s : r.results["ft_path"]) {
    const double q2 = s["q_deg"][1];
    if (q2 > -50 && q2 < 50) {  // a centre in the band's rows
      EXPECT_EQ(s["Lw"], 0.0) << s.dump();
      EXPECT_EQ(s["worst_fault"], "band") << s.dump();
    }
  }
  EXPECT_NE(r.process.out.find("band: violates the task at once in 40 of 128 inside cells"),
            std::string::npos)
      << r.process.out;
}

TEST(SemanticsE2E, FaultNoCellSurvivesIsWarnedAboutByName) {
  TempDir dir("sem_never");
  const SpecRun r = runSpec(dir, boxSpec("fault never { false }"));
  ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
  EXPECT_NE(r.process.err.find("fault 'never' leaves no inside cell"), std::string::npos)
      << r.process.err;
  const json& never = faultNamed(r.results, "never");
  EXPECT_EQ(never["violated"], r.results["cells"]["inside"]);
  EXPECT_EQ(never["applicable"], 0u);
  EXPECT_TRUE(never["warning"].is_string());
  EXPECT_EQ(r.results["Lw_histogram"]["counts"][0], r.results["cells"]["inside"]);
}

TEST(SemanticsE2E, StartOnALatticePlaneIsInTheBestHoldingInsideCell) {
  TempDir dir("sem_plane");
  const SpecRun r = runSpec(dir, boxSpec(""));
  ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
  const json& start = r.results["paths"]["start"];
  // (-30, 0) is a corner of four cells; the two with q1 in [-30, 0] are not inside (the box),
  // the two with q1 in [-60, -30] are inside with equal perf: the lower id (q2 in [-30, 0]).
  EXPECT_FALSE(start["snapped"]) << start.dump();
  EXPECT_EQ(r.process.err.find("lies in no inside cell"), std::string::npos) << r.process.err;
  const json& first = r.results["ft_path"][0];
  EXPECT_EQ(first["q_deg"], json::array({-45.0, -15.0}));
}

TEST(SemanticsE2E, JiSamplesThatViolateTheTaskAreFlaggedAndCountZero) {
  TempDir dir("sem_ji");
  const SpecRun r = runSpec(dir, boxSpec(""));
  ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
  // The JI segment runs along q2 = 0 from q1 = -30 to 180: through the keep-out box.
  int violations = 0;
  double sum = 0;
  for (const json& s : r.results["ji_path"]) {
    const double q1 = s["sample_q_deg"][0];
    const double q2 = s["sample_q_deg"][1];
    const bool in_box = std::abs(q1) < 20 && std::abs(q2) < 20;
    EXPECT_EQ(s["violates"].get<bool>(), in_box) << s.dump();
    if (in_box) {
      EXPECT_EQ(s["Lw"], 0.0);
      EXPECT_EQ(s["util"], 0.0);
      ++violations;
    }
    sum += s["Lw"].get<double>();
  }
  EXPECT_GT(violations, 0);
  EXPECT_EQ(r.results["summary"]["ji_violations"], violations);
  EXPECT_DOUBLE_EQ(r.results["summary"]["ji_mean_Lw"].get<double>(),
                   sum / static_cast<double>(r.results["ji_path"].size()));
  const std::string csv = readFile(fs::path(r.out) / "ji_path.csv");
  EXPECT_NE(csv.find(",sample_q1_deg,sample_q2_deg,in_cell,violates,sample_util,"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",true,"), std::string::npos);
  // The CSV carries each sample's own util and whether it was evaluated in its own cell, as
  // results.json does (a snapped step: in_cell false). No field before them is quoted.
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::istringstream in(line);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    return f;
  };
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = split(line);
  auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  int snapped = 0;
  for (const json& s : r.results["ji_path"]) {
    ASSERT_TRUE(std::getline(lines, line));
    const std::vector<std::string> f = split(line);
    EXPECT_EQ(f.at(column("in_cell")), s["in_cell"].get<bool>() ? "true" : "false") << line;
    snapped += s["in_cell"].get<bool>() ? 0 : 1;
    const std::string su = f.at(column("sample_util"));
    if (s["sample_util"].is_number()) {
      EXPECT_EQ(std::stod(su), s["sample_util"].get<double>()) << line;
    }
  }
  EXPECT_GT(snapped, 0);
  EXPECT_NE(r.process.err.find("JI samples violate the task"), std::string::npos) << r.process.err;
}

TEST(SemanticsE2E, SliceColoursScaleWithTheHorizon) {
  TempDir dir("sem_slice");
  const SpecRun r = runSpec(dir, boxSpec(""));
  ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
  const std::string svg = readFile(fs::path(r.out) / "slice.svg");
  // T = 2: the legend tops at 2 (the colours of a cell are tested in slice_svg_test.cc).
  EXPECT_NE(svg.find(">L_w = 2</text>"), std::string::npos);
  EXPECT_EQ(svg.find("e-1"), std::string::npos) << "tick labels with rounding noise";
}

TEST(SemanticsE2E, QueryKeepsTheFrozenJointAtItsValue) {
  TempDir dir("sem_query");
  const SpecRun r = runSpec(dir, boxSpec(""));
  ASSERT_EQ(r.process.exit_code, 0) << r.process.err;
  // q2 froze at 85 deg (cell [60, 90], centre 75): every waypoint keeps q2 = 85.
  const ProcessResult q =
      runLcrun({"query", r.out, "--at=-100,85", "--fault", "frozen(2)"}, dir.path());
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const json j = json::parse(q.out);
  ASSERT_GT(j["q_deg"].size(), 1u) << j.dump();
  for (const json& w : j["q_deg"]) EXPECT_EQ(w[1], 85.0) << j.dump();
  EXPECT_EQ(j["frozen_joints"], json::array({2}));
  EXPECT_TRUE(j["L_meaning"].is_string());
  EXPECT_NE(j["L_lo_meaning"].get<std::string>().find("guaranteed"), std::string::npos);
}

TEST(SemanticsE2E, GuaranteedLongevityUsesLlo) {
  TempDir dir("sem_guaranteed");
  const SpecRun paper = runSpec(dir, boxSpec(""));
  ASSERT_EQ(paper.process.exit_code, 0) << paper.process.err;
  TempDir dir2("sem_guaranteed2");
  std::string text = boxSpec("");
  text.replace(text.find("settings { horizon = 2 }"), 24,
               "settings { horizon = 2, longevity = guaranteed }");
  const SpecRun lo = runSpec(dir2, text);
  ASSERT_EQ(lo.process.exit_code, 0) << lo.process.err;
  EXPECT_EQ(paper.results["longevity"], "paper");
  EXPECT_EQ(lo.results["longevity"], "guaranteed");
  // L reaches T = 2 (util_hi of the cells at q1 = 180); L_lo is util_lo of a target, at most
  // prox(150 deg) = 11/6, so the guaranteed L_w stays below T on the whole FT path.
  EXPECT_EQ(paper.results["ft_path"].back()["Lw"], 2.0);
  for (const json& s : lo.results["ft_path"]) {
    EXPECT_LE(s["Lw"].get<double>(), 11.0 / 6 + 1e-12) << s.dump();
  }
}

}  // namespace
}  // namespace lc::testing
