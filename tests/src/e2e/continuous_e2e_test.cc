// End to end: continuous joints (docs/semantics.md 3, full turns) as a user runs them. The
// shipped spec specs/planar3r_continuous.lc (YAML `continuous: true`) and a URDF robot with a
// `continuous` joint: one turn of n_d cells that wraps, an FT path across the seam, recovery
// queries that take a joint value modulo the turn, a path start beyond 180 deg taken as the
// same angle in -180..180 without a warning. (tests/check_exports.py recomputes every exported
// number of the shipped spec with wrapping neighbours.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc {
namespace {

using nlohmann::json;
using testing::readFile;
using testing::runLcrun;
using testing::TempDir;
using testing::writeFile;

/// Face steps between two cells' indices along a joint of `count` cells that wraps.
int ringSteps(int a, int b, int count) {
  const int d = std::abs(a - b);
  return std::min(d, count - d);
}

TEST(ContinuousE2e, ShippedSpecWrapsAndItsFtPathCrossesTheSeam) {
  TempDir tmp("continuous_spec");
  const std::string out = (tmp.path() / "out").string();
  const auto r = runLcrun(
      {"specs/planar3r_continuous.lc", "--quiet", "--threads", "2", "--out", out}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  const json& lattice = res["lattice"];
  ASSERT_EQ(lattice.size(), 3u);
  EXPECT_EQ(lattice[0]["joint"], "turntable");
  EXPECT_EQ(lattice[0]["wraps"], true);
  EXPECT_EQ(lattice[0]["count"], 12);  // the whole turn; a limited -180..180 joint too, but
  EXPECT_EQ(lattice[0]["lo_deg"], -180.0);
  EXPECT_EQ(lattice[1]["wraps"], false);
  EXPECT_EQ(lattice[1]["count"], 10);  // +-150 deg
  EXPECT_EQ(res["cells"]["in_limits"], 1200);
  const json& ft = res["ft_path"];
  ASSERT_GE(ft.size(), 2u);
  int seam = 0;
  for (std::size_t i = 0; i + 1 < ft.size(); ++i) {
    const json &a = ft[i]["x"], &b = ft[i + 1]["x"];
    const int steps = ringSteps(a[0], b[0], 12) + std::abs(a[1].get<int>() - b[1].get<int>()) +
                      std::abs(a[2].get<int>() - b[2].get<int>());
    EXPECT_EQ(steps, 1) << "step " << i + 1 << " is not a face step";
    seam += (a[0] == 11 && b[0] == 0) || (a[0] == 0 && b[0] == 11);
  }
  EXPECT_EQ(seam, 1) << "the FT path should cross 180 = -180 deg once";
  EXPECT_EQ(ft.front()["q_deg"][0], 165.0);
  EXPECT_LT(ft.back()["q_deg"][0].get<double>(), 0.0);  // ends on the far side of the seam

  // A query at 190 deg is the query at -170 deg: the same cell and motion.
  const auto q1 = runLcrun({"query", out, "--at", "190,10,10", "--fault", "frozen(2)"}, tmp.path());
  const auto q2 =
      runLcrun({"query", out, "--at", "-170,10,10", "--fault", "frozen(2)"}, tmp.path());
  ASSERT_EQ(q1.exit_code, 0) << q1.err;
  ASSERT_EQ(q2.exit_code, 0) << q2.err;
  const json a = json::parse(q1.out), b = json::parse(q2.out);
  EXPECT_EQ(a["cell"], b["cell"]);
  EXPECT_EQ(a["cells"], b["cells"]);
  EXPECT_EQ(a["L"], b["L"]);
}

/// A two-link arm in URDF (links 1 m and 0.8 m along x, both joints about z), its first joint
/// continuous with a <limit> whose lower/upper the URDF specification says are not used.
const char* kTurntableUrdf = R"(<?xml version="1.0"?>
<robot name="turntable2r">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="tool"/>
  <joint name="turn" type="continuous">
    <parent link="base"/>
    <child link="upper"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="fore"/>
    <child link="tool"/>
    <origin xyz="0.8 0 0"/>
  </joint>
</robot>
)";

// Run time-extended (n_t set), results.json reports the lattice as a time-free run does: the
// continuous base wraps (it lacked "lattice" before, so a reader could not tell).
TEST(ContinuousE2e, TimeExtendedRunReportsTheWrappingLattice) {
  TempDir tmp("continuous_time");
  const std::string out = (tmp.path() / "out").string();
  const auto r = runLcrun({"run", "specs/planar3r_continuous.lc", "--set", "n_d=8", "--set",
                           "n_t=3", "--quiet", "--threads", "2", "--out", out},
                          tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  ASSERT_EQ(res["time"]["mode"], "time-extended");
  const json& lattice = res["lattice"];
  ASSERT_EQ(lattice.size(), 3u);
  EXPECT_EQ(lattice[0]["joint"], "turntable");
  EXPECT_EQ(lattice[0]["wraps"], true);
  EXPECT_EQ(lattice[0]["count"], 8);
  EXPECT_EQ(lattice[1]["wraps"], false);
  EXPECT_EQ(res["cells"]["q_cells"], lattice[0]["count"].get<int>() *
                                         lattice[1]["count"].get<int>() *
                                         lattice[2]["count"].get<int>());
}

TEST(ContinuousE2e, UrdfContinuousJointRunsAndItsStartWraps) {
  TempDir tmp("continuous_urdf");
  writeFile(tmp.path() / "turntable2r.urdf", kTurntableUrdf);
  // The goal lies at -160 deg round the base; the start at 190 deg is -170 deg.
  writeFile(tmp.path() / "reach.lc",
            "robot arm = \"turntable2r.urdf\"\n"
            "joints turn, elbow\n"
            "param goal = [-1500, -546, 0]\n"
            "let prox = (3400 - norm(position(q) - goal)) / 3400\n"
            "task {\n  prox >= t\n}\n"
            "grid { n_d = 8 }\n"
            "fault frozen(j) for j in 1..2\n"
            "path ft from [190, 20]\n");
  const std::string out = (tmp.path() / "out").string();
  const auto r =
      runLcrun({(tmp.path() / "reach.lc").string(), "--quiet", "--out", out}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("outside"), std::string::npos) << r.err;  // no limits to be outside of
  const json res = json::parse(readFile(out + "/results.json"));
  EXPECT_EQ(res["lattice"][0]["joint"], "turn");
  EXPECT_EQ(res["lattice"][0]["wraps"], true);
  EXPECT_EQ(res["lattice"][0]["count"], 8);  // one turn, not the ignored +-0.1 rad
  EXPECT_EQ(res["lattice"][1]["wraps"], false);
  const json& start = res["paths"]["start"];
  EXPECT_NEAR(start["q_deg"][0].get<double>(), -170.0, 1e-9);
  EXPECT_EQ(res["ft_path"][0]["x"][0], 0);  // the cell -180..-135 deg holds -170 deg
}

/// The time-extended model (docs/semantics.md 9) on the turntable arm: the tip must be at
/// y <= -900 mm from t = 0.5 on, 8 slices, one cell (30 deg) per slice at most. From base 165
/// deg the region is 2 cells away across the seam and 10 the other way, so only a path that
/// crosses the seam meets the deadline: the FT path reaches the last slice (U = 1) and steps
/// from base cell 150..180 to -180..-150.
TEST(ContinuousE2e, TimeExtendedPathCrossesTheSeamToMeetTheDeadline) {
  TempDir tmp("continuous_time");
  writeFile(tmp.path() / "turntable.yaml", readFile("specs/robots/planar3r_turntable.yaml"));
  writeFile(tmp.path() / "deadline.lc",
            "robot arm = \"turntable.yaml\"\n"
            "joints 1..3\n"
            "task {\n  t <= 0.5 or y_of(position(q)) <= -900\n}\n"
            "grid { n_d = 12  n_t = 8 }\n"
            "fault frozen(j) for j in 2..3\n"
            "path ft from [165, 0, 0]\n");
  const std::string out = (tmp.path() / "out").string();
  const auto r =
      runLcrun({(tmp.path() / "deadline.lc").string(), "--quiet", "--out", out}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  ASSERT_EQ(res["time"]["mode"], "time-extended");
  const json& steps = res["paths"]["ft"]["steps"];
  ASSERT_EQ(steps.size(), 8u);
  EXPECT_EQ(steps.back()["U"], 1.0);
  int seam = 0;
  for (std::size_t i = 0; i + 1 < steps.size(); ++i) {
    const double a = steps[i]["centre_deg"][0], b = steps[i + 1]["centre_deg"][0];
    seam += std::abs(a - 165) < 1e-9 && std::abs(b + 165) < 1e-9;
  }
  EXPECT_EQ(seam, 1) << steps.dump();
}

}  // namespace
}  // namespace lc
