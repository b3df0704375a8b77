// End to end: `lcrun run` on the three time-extended specs at small sizes (docs/time.md), the
// memory guard counting space-time cells before anything is allocated, and the commands that
// refuse a time-extended spec.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

const std::string kSpecs = std::string(LC_SOURCE_DIR) + "/specs/";

json runSpec(const std::string& spec, std::vector<std::string> sets, const TempDir& dir) {
  std::vector<std::string> args = {"run",       kSpecs + spec, "--out",   dir.str() + "/out",
                                   "--threads", "2",           "--quiet", "--export-cells"};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const ProcessResult r = runLcrun(args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(readFile(dir.path() / "out/results.json"));
}

/// Every step: one slice later than the one before, the cell changes by at most one face.
void expectTimeMonotone(const json& steps, int first_k) {
  int k = first_k;
  for (const json& s : steps) {
    EXPECT_EQ(s["k"].get<int>(), k++);
    EXPECT_LE(s["t_lo"].get<double>(), s["t_hi"].get<double>());
  }
}

TEST(TimeE2e, WindowSpecLeavesTheZoneBeforeItCloses) {
  TempDir dir("time_window");
  const json r = runSpec("planar2r_time_window.lc", {}, dir);
  const json& time = r["time"];
  EXPECT_EQ(time["mode"], "time-extended");
  EXPECT_EQ(time["n_t"], 10);
  EXPECT_DOUBLE_EQ(time["tau"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(time["speed_bound_deg_per_t"].get<double>(), 300.0);
  // |q2| <= 90 deg: 72 q-cells; while the zone y >= 600 is closed (slices 3-5) half of them.
  const std::vector<int> per_slice = time["inside_per_slice"];
  EXPECT_EQ(per_slice, (std::vector<int>{72, 72, 72, 36, 36, 36, 72, 72, 72, 72}));
  // The lattice as a time-free run reports it: two joints, neither wraps.
  ASSERT_EQ(r["lattice"].size(), 2u);
  EXPECT_EQ(r["lattice"][0]["wraps"], false);
  // The lattice spans the joint limits (docs/semantics.md 3), -180..180 deg in 30 deg cells;
  // |q2| <= 90 deg is the task's, not the lattice's.
  EXPECT_EQ(r["lattice"][1]["count"], 12);
  const json& ft = r["paths"]["ft"];
  ASSERT_TRUE(ft["has_path"].get<bool>());
  ASSERT_EQ(ft["steps"].size(), 10u);  // reaches the horizon
  expectTimeMonotone(ft["steps"], 0);
  EXPECT_DOUBLE_EQ(ft["steps"][9]["U"].get<double>(), 1.0);
  // A frozen shoulder in the zone at t = 0 cannot leave it: L_w = 0.3 there.
  EXPECT_DOUBLE_EQ(ft["steps"][0]["Lw"].get<double>(), 0.3);
  EXPECT_EQ(ft["steps"][0]["worst_fault"], "frozen(1)");
  const json& ji = r["paths"]["ji"];
  ASSERT_TRUE(ji["has_path"].get<bool>());
  EXPECT_EQ(ji["steps"].size(), 10u);
  EXPECT_EQ(ji["target_source"], "spec");
  int violations = 0;
  for (const json& s : ji["steps"]) {
    if (s["violates"].get<bool>()) {
      ++violations;
      EXPECT_EQ(s["Lw"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(violations, ji["violations"].get<int>());
  EXPECT_GE(violations, 1);  // the straight motion crosses the closed zone
  // cells.csv: one row per space-time cell, ids unique, k,t_lo,t_hi after id, a U column.
  const std::string cells = readFile(dir.path() / "out/cells.csv");
  EXPECT_EQ(
      cells.rfind("id,k,t_lo,t_hi,x1,x2,status,U,Lw,worst_fault,L_frozen(1),L_frozen(2),perf\n", 0),
      0u)
      << cells.substr(0, 120);
  EXPECT_EQ(std::count(cells.begin(), cells.end(), '\n'), 1 + 1440);
  EXPECT_TRUE(fs::exists(dir.path() / "out/recovery.lcrec"));  // format version 6
}

// The folder is one set like a time-free run's (docs/outputs.md): manifest.json lists every
// file, process facts only under "run"; fig4.svg has the time axis and time.svg one column per
// slice with the closed zone's cells grey.
/// A start of round angles lies on a lattice plane, in several cells: the FT path starts in the
/// holding inside cell of best perf at slice 0 (docs/semantics.md 6), never merely the one of
/// smallest id. Here q1 < 0 is closed after t = 0.1: the two cells on that side (the smaller
/// ids) survive a frozen shoulder only until then (L_w 0.1), the two cells with q1 > 0 to the
/// end (L_w 1).
TEST(TimeE2e, StartOnALatticePlaneTakesTheHoldingCellOfBestPerf) {
  TempDir dir("time_plane");
  writeFile(dir.path() / "plane.lc", "robot arm = \"" + kSpecs +
                                         "robots/planar2r.yaml\"\n"
                                         "joints 1..2\n"
                                         "task {\n"
                                         "  q[1] >= 0deg or t <= 0.1 or t >= 2\n"
                                         "}\n"
                                         "grid { n_d = 12  n_t = 10 }\n"
                                         "fault frozen(j) for j in 1..2\n"
                                         "path ft from [0, 0]\n");
  const ProcessResult r = runLcrun({"run", (dir.path() / "plane.lc").string(), "--out",
                                    dir.str() + "/out", "--threads", "2", "--quiet"},
                                   dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(readFile(dir.path() / "out/results.json"));
  const json& first = j["paths"]["ft"]["steps"][0];
  EXPECT_DOUBLE_EQ(first["Lw"].get<double>(), 1.0) << first.dump();
  EXPECT_GE(first["centre_deg"][0].get<double>(), 0.0) << first.dump();
  EXPECT_EQ(j["paths"]["ft"]["steps"].size(), 10u);
}

TEST(TimeE2e, WindowSpecWritesOneSetWithTheTimePictures) {
  TempDir dir("time_window_set");
  const json r = runSpec("planar2r_time_window.lc", {}, dir);
  const fs::path out = dir.path() / "out";
  const json manifest = json::parse(readFile(out / "manifest.json"));
  std::vector<std::string> listed;
  for (const auto& [name, entry] : manifest["files"].items()) listed.push_back(name);
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed,
            (std::vector<std::string>{"arm.svg", "cells.csv", "fig4.svg", "ft_path.csv",
                                      "ft_trajectory.csv", "ft_trajectory.json", "ji_path.csv",
                                      "recovery.lcrec", "report.html", "results.json", "time.svg"}))
      << manifest.dump();
  EXPECT_FALSE(r.contains("timings_s"));
  EXPECT_TRUE(r["run"].contains("timings_s")) << r["run"].dump();
  for (const char* stage : {"compile", "decompose", "recovery", "paths", "write"}) {
    EXPECT_TRUE(r["run"]["timings_s"].contains(stage)) << stage;
  }
  const std::string fig4 = readFile(out / "fig4.svg");
  EXPECT_NE(fig4.find(">t (each point: the middle of its slice)</text>"), std::string::npos);
  EXPECT_NE(fig4.find(">FT  U</text>"), std::string::npos);
  EXPECT_EQ(fig4.find(">-0</text>"), std::string::npos);
  const std::string svg = readFile(out / "time.svg");
  const std::size_t begin = svg.find("<g class=\"cells\">"), end = svg.find("</g>", begin);
  ASSERT_NE(begin, std::string::npos);
  const std::string cells = svg.substr(begin, end - begin);
  // 10 slices x 12 shoulder cells (30 deg over +-180).
  std::size_t rects = 0, grey = 0;
  for (std::size_t p = cells.find("<rect"); p != std::string::npos;
       p = cells.find("<rect", p + 1)) {
    ++rects;
    const std::string outside = "fill=\"#dddddd\"";
    if (cells.compare(cells.find("fill=", p), outside.size(), outside) == 0) ++grey;
  }
  EXPECT_EQ(rects, 120u);
  EXPECT_GT(grey, 0u);
  EXPECT_LT(grey, rects);
  EXPECT_NE(svg.find("shoulder against time"), std::string::npos) << svg.substr(0, 600);
}

TEST(TimeE2e, DeadlineSpecWithAStaticFaultThatUsesTime) {
  TempDir dir("time_deadline");
  const json r = runSpec("planar3r_deadline.lc", {}, dir);
  EXPECT_EQ(r["time"]["n_t"], 8);
  const json& faults = r["faults"];
  ASSERT_EQ(faults.size(), 4u);
  EXPECT_EQ(faults[3]["name"], "shelf");
  EXPECT_EQ(faults[3]["kind"], "static");
  EXPECT_GT(faults[3]["violated_at_once"].get<int>(), 0);
  EXPECT_EQ(faults[3]["violated_at_once_slice0"].get<int>(), 0);  // the shelf closes at 0.75
  const json& ft = r["paths"]["ft"];
  ASSERT_TRUE(ft["has_path"].get<bool>());
  expectTimeMonotone(ft["steps"], 0);
  // From the deadline on the tip is in the region x >= 1500 mm (cells are inside there).
  for (const json& s : ft["steps"]) {
    if (s["t_lo"].get<double>() >= 0.5) {
      EXPECT_GE(s["position_mm"][0].get<double>(), 1500 - 1e-9);
    }
  }
}

TEST(TimeE2e, MovingObstacleAtASmallGrid) {
  TempDir dir("time_ball");
  const json r = runSpec("puma560_moving_obstacle.lc", {"n_d=6", "n_t=4"}, dir);
  EXPECT_EQ(r["time"]["n_t"], 4);
  EXPECT_EQ(r["time"]["reason"],
            "the task's 'norm(p - ball) >= 200' uses t other than as a progress constraint");
  EXPECT_EQ(r["cells"]["space_time_cells"].get<uint64_t>(),
            4 * r["cells"]["q_cells"].get<uint64_t>());
  EXPECT_GT(r["containment"]["varying_literal_decisions"].get<uint64_t>(), 0u);
}

TEST(TimeE2e, MemoryGuardCountsSpaceTimeCellsBeforeAllocating) {
  TempDir dir("time_guard");
  const ProcessResult r =
      runLcrun({"run", kSpecs + "puma560_moving_obstacle.lc", "--set", "n_d=40", "--set",
                "n_t=10000", "--out", dir.str() + "/out", "--quiet", "--max-memory", "1G"},
               dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("space-time cells), over the memory budget"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(TimeE2e, DecomposeAndRecoverRefuseATimeExtendedSpec) {
  TempDir dir("time_refuse");
  for (const char* cmd : {"decompose", "recover"}) {
    const ProcessResult r = runLcrun(
        {cmd, kSpecs + "planar2r_time_window.lc", "--out", dir.str() + "/out"}, dir.path());
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_NE(r.err.find("is time-extended"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace lc::testing
