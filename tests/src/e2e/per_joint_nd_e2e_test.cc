// End to end: one n_d per joint (`grid { n_d = [..] }`, docs/semantics.md 3) as a user runs it.
// The shipped spec specs/planar3r_per_joint.lc (n_d = [8, 12, 6] on a turntable arm): counts
// by hand, results.json, cells.csv, the stored recovery motions and `lcrun query`, the
// pictures, `lcrun check`, `--set` of the list, and the same spec time-extended (one speed bound
// per joint). tests/check_exports.py recomputes every exported number of these runs
// (tests/exports.cmake).
#include <gtest/gtest.h>

#include <cmath>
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

constexpr const char* kSpec = "specs/planar3r_per_joint.lc";

/// Whether x is a cell centre of a joint whose lattice planes are -180 + k * width (degrees).
bool isCentre(double x, double width) {
  const double k = (x + 180.0) / width - 0.5;
  return std::abs(k - std::round(k)) < 1e-9;
}

TEST(PerJointNdE2e, ShippedSpecCountsCellsPerJoint) {
  TempDir tmp("per_joint_spec");
  const std::string out = (tmp.path() / "out").string();
  const auto r =
      runLcrun({kSpec, "--quiet", "--threads", "2", "--export-cells", "--out", out}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  EXPECT_EQ(res["n_d"], json::array({8, 12, 6}));
  const json& lattice = res["lattice"];
  ASSERT_EQ(lattice.size(), 3u);
  // By hand: the turntable's whole turn of 45 deg cells; the elbow's +-150 deg holds 10 cells
  // of 30 deg (-150..150); the wrist's +-150 deg only the 4 of 60 deg in -120..120.
  const int counts[3] = {8, 10, 4};
  const double widths[3] = {45, 30, 60}, lows[3] = {-180, -150, -120};
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(lattice[j]["count"], counts[j]) << j;
    EXPECT_EQ(lattice[j]["width_deg"], widths[j]) << j;
    EXPECT_EQ(lattice[j]["lo_deg"], lows[j]) << j;
  }
  EXPECT_EQ(lattice[0]["wraps"], true);
  EXPECT_EQ(res["cells"]["in_limits"], 320);
  // cells.csv: one row per cell, indices within each joint's count.
  const std::string csv = readFile(out + "/cells.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 321);
  // The FT path: face steps, each step's centre on its joint's own lattice.
  const json& ft = res["ft_path"];
  ASSERT_GE(ft.size(), 2u);
  for (std::size_t i = 1; i < ft.size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_TRUE(isCentre(ft[i]["q_deg"][j].get<double>(), widths[j])) << i << " " << j;
    }
  }
  // A recovery motion from the store: the frozen joint stays at its value, the others move
  // through centres of their own widths; across the turntable's seam (157.5 -> -157.5).
  const auto q = runLcrun({"query", out, "--at", "165,10,10", "--fault", "frozen(2)"}, tmp.path());
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const json motion = json::parse(q.out);
  ASSERT_GE(motion["q_deg"].size(), 2u);
  bool seam = false;
  for (const json& p : motion["q_deg"]) {
    EXPECT_EQ(p[1], 10.0);
    EXPECT_TRUE(isCentre(p[0].get<double>(), 45)) << p;
    EXPECT_TRUE(isCentre(p[2].get<double>(), 60)) << p;
    seam = seam || p[0] == -157.5;
  }
  EXPECT_TRUE(seam) << motion;
  EXPECT_EQ(motion["q_deg"][0][0], 157.5);
  // The pictures are drawn on the same lattice.
  const std::string slice = readFile(out + "/slice.svg");
  EXPECT_NE(slice.find("<svg"), std::string::npos);
  EXPECT_NE(readFile(out + "/fig4.svg").find("<svg"), std::string::npos);
  // lcrun check names the list.
  const auto c = runLcrun({"check", kSpec}, tmp.path());
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("grid     n_d = [8, 12, 6]"), std::string::npos) << c.out;
}

TEST(PerJointNdE2e, SetGivesTheListAndRefusesAWrongOne) {
  TempDir tmp("per_joint_set");
  const std::string out = (tmp.path() / "out").string();
  auto r = runLcrun(
      {"decompose", kSpec, "--quiet", "--threads", "2", "--set", "n_d=[4,6,6]", "--out", out},
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  EXPECT_EQ(res["n_d"], json::array({4, 6, 6}));
  // 4 cells of 90 deg round the base, 4 of 60 deg in +-150 (-120..120) twice: 64.
  EXPECT_EQ(res["cells"]["in_limits"], 64);
  r = runLcrun({"check", kSpec, "--set", "n_d=[4,6]"}, tmp.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'n_d' is a vector of 3, but --set gives a vector of 2"), std::string::npos)
      << r.err;
  r = runLcrun({"check", kSpec, "--set", "n_d=[4,6,0]"}, tmp.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("n_d[3] must be an integer from 1 to 100000 (cells per 360 deg of joint "
                       "'wrist'), got 0"),
            std::string::npos)
      << r.err;
}

TEST(PerJointNdE2e, TimeExtendedRunHasOneSpeedBoundPerJoint) {
  TempDir tmp("per_joint_time");
  const std::string out = (tmp.path() / "out").string();
  const auto r =
      runLcrun({kSpec, "--quiet", "--threads", "2", "--set", "n_t=4", "--out", out}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json res = json::parse(readFile(out + "/results.json"));
  EXPECT_EQ(res["n_d"], json::array({8, 12, 6}));
  const json& time = res["time"];
  EXPECT_EQ(time["n_t"], 4);
  const double tau = time["tau"];
  ASSERT_EQ(time["speed_bound_deg_per_t"].size(), 3u);
  const double widths[3] = {45, 30, 60};
  for (int j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(time["speed_bound_deg_per_t"][j].get<double>(), widths[j] / tau) << j;
  }
  EXPECT_EQ(res["cells"]["q_cells"], 320);
  // The stored time-extended motions answer on the same lattice.
  const auto q =
      runLcrun({"query", out, "--at", "165,10,10", "--t", "0", "--fault", "frozen(2)"}, tmp.path());
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const json motion = json::parse(q.out);
  for (const json& p : motion["q_deg"]) {
    EXPECT_EQ(p[1], 10.0);
    EXPECT_TRUE(isCentre(p[0].get<double>(), 45)) << p;
    EXPECT_TRUE(isCentre(p[2].get<double>(), 60)) << p;
  }
}

}  // namespace
}  // namespace lc
