// End to end: arm.svg draws the arm at the start, along the FT path and at the worst fault's
// recovery end; it is well-formed XML, and its start tool point is `lcrun eval`'s position at
// the start. Without an FT path it draws the start only and says why.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

/// The planar three-link arm (links 1000, 800, 600 mm) reaching (1200, 600, 0) mm.
std::string armSpec(const std::string& extra_task, const std::string& prox,
                    const std::string& to = "") {
  return std::string("robot arm = \"") + LC_SOURCE_DIR + "/specs/robots/planar3r.yaml\"\n" +
         "joints 1..3\n"
         "param goal = [1200, 600, 0]\n"
         "let prox = " +
         prox +
         "\n"
         "task {\n  prox >= t\n" +
         extra_task +
         "}\n"
         "grid { n_d = 8 }\n"
         "fault frozen(j) for j in 1..3\n"
         "path ft from [-150, 120, 60]" +
         to + "\n";
}

/// The number after `key` in `text` (the SVG's "start tool point: (x, y, z) mm" line).
std::vector<double> toolPoint(const std::string& svg) {
  const std::string key = "start tool point: (";
  const std::size_t at = svg.find(key);
  if (at == std::string::npos) return {};
  std::vector<double> v(3);
  if (std::sscanf(svg.c_str() + at + key.size(), "%lf, %lf, %lf", &v[0], &v[1], &v[2]) != 3)
    return {};
  return v;
}

bool wellFormedXml(const fs::path& file) {
  const std::string cmd =
      "python3 -c \"import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])\" '" +
      file.string() + "'";
  return std::system(cmd.c_str()) == 0;
}

TEST(ArmSvgE2E, DrawsStartPathAndRecoveryEnd) {
  TempDir dir("arm_svg");
  const fs::path spec = dir.path() / "arm.lc";
  writeFile(spec, armSpec("", "(4000 - norm(position(q) - goal)) / 4000"));
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun({spec.string(), "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("arm.svg"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out / "arm.svg"));
  EXPECT_TRUE(wellFormedXml(out / "arm.svg"));
  const std::string svg = readFile(out / "arm.svg");
  const json results = json::parse(readFile(out / "results.json"));
  ASSERT_TRUE(results["paths"]["has_ft_path"].get<bool>());
  // Both views, the start, some FT configurations, the recovery end of the worst fault.
  EXPECT_NE(svg.find("top view (x-y)"), std::string::npos);
  EXPECT_NE(svg.find("side view (x-z)"), std::string::npos);
  EXPECT_EQ(svg.find("class=\"missing\""), std::string::npos) << svg;
  const std::size_t along = results["arm"]["ft_configurations"];
  EXPECT_GE(along, 1u);
  EXPECT_LE(along, 8u);
  EXPECT_NE(svg.find("red dashed: worst fault at the start, frozen("), std::string::npos) << svg;
  // Per view: one polyline per pose (start, recovery end, the FT configurations).
  std::size_t polylines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1))
    ++polylines;
  EXPECT_EQ(polylines, 2 * (along + 2));

  // The recovery end holds the frozen joint at its start value (docs/semantics.md 5).
  const std::string rec = results["arm"]["recovery"];
  const int frozen = rec[rec.find("frozen(") + 7] - '0';
  ASSERT_GE(frozen, 1);
  ASSERT_LE(frozen, 3);
  EXPECT_DOUBLE_EQ(results["arm"]["recovery_end_deg"][frozen - 1].get<double>(),
                   results["arm"]["start_deg"][frozen - 1].get<double>());
  EXPECT_NE(results["arm"]["recovery_end_deg"], results["arm"]["start_deg"]);

  // The start's tool point is the tape's position(q) at the start: `lcrun eval` says the same.
  const ProcessResult e = runLcrun({"eval", spec.string(), "--at", "-150,120,60"}, dir.path());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json at = json::parse(e.out);
  const std::vector<double> tool = toolPoint(svg);
  ASSERT_EQ(tool.size(), 3u) << svg;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(tool[static_cast<std::size_t>(k)], at["position"][k].get<double>(), 1e-3) << k;
    EXPECT_NEAR(results["arm"]["start_tool_point_mm"][k].get<double>(),
                at["position"][k].get<double>(), 1e-9);
  }
}

TEST(ArmSvgE2E, WithoutAnFtPathDrawsTheStartAndSaysWhy) {
  // Two regions of joint 1 no face joins; the path's end lies in the right one, so the start
  // (q1 = -150 deg) in the left one has no FT path.
  TempDir dir("arm_svg_nopath");
  const fs::path spec = dir.path() / "split.lc";
  writeFile(spec, armSpec("  q[1] <= -30deg or q[1] >= 30deg\n", "(q[1] / 1deg + 180) / 360",
                          " to [150, 120, 60]"));
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun({spec.string(), "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(out / "results.json"));
  ASSERT_FALSE(results["paths"]["has_ft_path"].get<bool>());
  ASSERT_TRUE(wellFormedXml(out / "arm.svg"));
  const std::string svg = readFile(out / "arm.svg");
  EXPECT_NE(svg.find(">no FT path drawn: no fault tolerant path"), std::string::npos) << svg;
  EXPECT_EQ(results["arm"]["ft_configurations"], 0);
  EXPECT_EQ(toolPoint(svg).size(), 3u);
}

// A time-extended robot spec: the arm at configurations of its slice-timed trajectory, each
// time one of the trajectory's waypoints' (docs/trajectories.md), and what is not drawn said.
TEST(ArmSvgE2E, TimeExtendedRunsDrawTheArmAtTimes) {
  TempDir dir("arm_svg_time");
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun({LC_SOURCE_DIR "/specs/puma560_moving_obstacle.lc", "--set",
                                    "n_d=8", "--set", "n_t=8", "--quiet", "--out", out.string()},
                                   dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "arm.svg"));
  EXPECT_TRUE(wellFormedXml(out / "arm.svg"));
  const json arm = json::parse(readFile(out / "results.json"))["arm"];
  ASSERT_TRUE(arm["written"].get<bool>()) << arm.dump();
  const std::vector<double> times = arm["ft_times"].get<std::vector<double>>();
  ASSERT_EQ(times.size(), arm["ft_configurations"].get<std::size_t>());
  ASSERT_FALSE(times.empty());
  const json traj = json::parse(readFile(out / "ft_trajectory.json"));
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (i > 0) EXPECT_GT(times[i], times[i - 1]);
    bool waypoint = false;
    for (std::size_t w : traj["waypoint_indices"].get<std::vector<std::size_t>>()) {
      waypoint = waypoint || traj["task_t"][w].get<double>() == times[i];
    }
    EXPECT_TRUE(waypoint) << "t = " << times[i] << " is no waypoint's time";
  }
  const std::string svg = readFile(out / "arm.svg");
  EXPECT_NE(svg.find("configurations at t = "), std::string::npos) << svg;
  EXPECT_NE(svg.find("are constraints of the task, not shapes: not drawn"), std::string::npos);
}

TEST(ArmSvgE2E, NoArmWithoutARobot) {
  TempDir dir("arm_svg_norobot");
  const fs::path spec = dir.path() / "plain.lc";
  writeFile(spec,
            "joints 1..2\nlet prox = (q[1] / 1deg + 180) / 360\ntask { prox >= t }\n"
            "grid { n_d = 8 }\nfault frozen(1)\npath ft from [0, 0]\n");
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(runLcrun({spec.string(), "--out", out.string()}, dir.path()).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "arm.svg"));
  const json results = json::parse(readFile(out / "results.json"));
  EXPECT_FALSE(results["arm"]["written"].get<bool>());
  EXPECT_EQ(results["arm"]["reason"], "the spec has no robot: there is no arm to draw");
}

}  // namespace
}  // namespace lc::testing
