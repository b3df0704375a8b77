// End to end: the trajectory files (docs/trajectories.md) as a user gets them. `lcrun SPEC`
// writes ft_trajectory.csv/.json; `lcrun query OUT ... --trajectory FILE` writes a recovery
// motion. Every point of both (waypoints and rate samples) is checked against the run's own
// cells.csv (its cell is inside and its closed box holds the point) and against the task itself
// (phi(q) <= 0 and q within the joint limits, evaluated on the compiled spec's tape); the speed
// bound holds between consecutive points; the JSON reads back into a ROS JointTrajectory's
// fields and agrees with the CSV; a recovery trajectory keeps its frozen joints at --at.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/cells/lattice.h"
#include "runtime/eval/formula_eval.h"
#include "src/pipeline/compile_spec.h"
#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;
constexpr double kDeg = M_PI / 180.0;
constexpr const char* kSpec = LC_SOURCE_DIR "/specs/planar3r_faults.lc";

/// A ROS trajectory_msgs/JointTrajectory as read back from the JSON (header left out).
struct RosPoint {
  std::vector<double> positions;
  int64_t sec = 0;
  uint32_t nanosec = 0;
  int64_t ns() const { return sec * 1000000000 + nanosec; }
  double seconds() const { return static_cast<double>(ns()) / 1e9; }
};
struct RosTrajectory {
  std::vector<std::string> joint_names;
  std::vector<RosPoint> points;
};

RosTrajectory readRos(const json& j) {
  RosTrajectory t;
  t.joint_names = j.at("joint_names").get<std::vector<std::string>>();
  for (const json& p : j.at("points")) {
    RosPoint r;
    r.positions = p.at("positions").get<std::vector<double>>();
    r.sec = p.at("time_from_start").at("sec").get<int64_t>();
    r.nanosec = p.at("time_from_start").at("nanosec").get<uint32_t>();
    EXPECT_LT(r.nanosec, 1000000000u);
    t.points.push_back(std::move(r));
  }
  return t;
}

json writeRos(const RosTrajectory& t) {
  json points = json::array();
  for (const RosPoint& p : t.points) {
    points.push_back({{"positions", p.positions},
                      {"time_from_start", {{"sec", p.sec}, {"nanosec", p.nanosec}}}});
  }
  return {{"joint_names", t.joint_names}, {"points", points}};
}

/// Rows of a CSV file as maps from column name to text.
std::vector<std::map<std::string, std::string>> readCsv(const fs::path& p) {
  std::istringstream in(readFile(p));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitCsvLine(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = splitCsvLine(line);
    EXPECT_EQ(f.size(), header.size());
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < f.size() && i < header.size(); ++i) row[header[i]] = f[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

/// The spec, its lattice and cells.csv's verdicts: what every trajectory point is checked with.
class Checker {
 public:
  Checker(const fs::path& out) : compiled_(cli::compileAndReport(kSpec, {})) {
    EXPECT_TRUE(compiled_.ok());
    const runtime::CompiledSpec& s = compiled_.spec;
    lattice_ = runtime::Lattice(s.joints, s.grid.n_d, s.grid.origin);
    for (const auto& row : readCsv(out / "cells.csv")) {
      status_[static_cast<runtime::CellId>(std::stoul(row.at("id")))] = row.at("status");
    }
    EXPECT_EQ(status_.size(), lattice_.cellCount());
  }
  const runtime::CompiledSpec& spec() const { return compiled_.spec; }

  /// The point (radians) lies in the closed box of `cell`, an inside cell, and the task holds
  /// there by its own evaluation.
  void expectInside(runtime::CellId cell, const std::vector<double>& q) {
    ASSERT_EQ(static_cast<int>(q.size()), lattice_.dims());
    EXPECT_EQ(status_.at(cell), "inside") << "cell " << cell;
    std::vector<runtime::Interval> box(q.size());
    lattice_.box(cell, box);
    for (std::size_t j = 0; j < q.size(); ++j) {
      EXPECT_GE(q[j], box[j].lo - 1e-9) << "joint " << j + 1 << " cell " << cell;
      EXPECT_LE(q[j], box[j].hi + 1e-9) << "joint " << j + 1 << " cell " << cell;
      EXPECT_GE(q[j], spec().joints[j].lo - 1e-9);
      EXPECT_LE(q[j], spec().joints[j].hi + 1e-9);
    }
    runtime::FormulaEvaluator task(spec().tape, spec().task);
    EXPECT_LE(task.phi(q), 1e-9) << "the task fails at a trajectory point in cell " << cell;
    ++checked_;
  }
  int checked() const { return checked_; }

 private:
  lang::CompileResult compiled_;
  runtime::Lattice lattice_;
  std::map<runtime::CellId, std::string> status_;
  int checked_ = 0;
};

/// The CSV and the JSON hold the same points; every point is inside; the speed bound holds.
/// Returns the read-back trajectory.
RosTrajectory checkFiles(Checker* checker, const fs::path& csv, const fs::path& json_file,
                         double max_speed_deg) {
  const json j = json::parse(readFile(json_file));
  const RosTrajectory ros = readRos(j);
  EXPECT_EQ(writeRos(ros), (json{{"joint_names", j["joint_names"]}, {"points", j["points"]}}));
  EXPECT_EQ(j["max_speed_deg_per_s"].get<double>(), max_speed_deg);
  const auto rows = readCsv(csv);
  EXPECT_EQ(rows.size(), ros.points.size());
  const std::size_t n = ros.joint_names.size();
  for (std::size_t i = 0; i < rows.size() && i < ros.points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const RosPoint& p = ros.points[i];
    EXPECT_EQ(std::stod(rows[i].at("time_s")), p.seconds());  // t_s = nanoseconds / 1e9
    std::vector<double> q;
    for (std::size_t k = 0; k < n; ++k) {
      q.push_back(std::stod(rows[i].at("q" + std::to_string(k + 1) + "_rad")));
      EXPECT_EQ(q.back(), p.positions[k]);
      EXPECT_NEAR(std::stod(rows[i].at("q" + std::to_string(k + 1) + "_deg")), q.back() / kDeg,
                  1e-9);
    }
    checker->expectInside(static_cast<runtime::CellId>(std::stoul(rows[i].at("cell"))), q);
    if (i == 0) continue;
    const RosPoint& a = ros.points[i - 1];
    const int64_t dt_ns =
        (p.sec - a.sec) * 1000000000 + (static_cast<int64_t>(p.nanosec) - a.nanosec);
    EXPECT_GT(dt_ns, 0) << "times must increase";
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_LE(std::abs(p.positions[k] - a.positions[k]) / kDeg,
                max_speed_deg * static_cast<double>(dt_ns) * 1e-9 * (1 + 1e-12) + 1e-12)
          << "joint " << k + 1 << " faster than " << max_speed_deg << " deg/s";
    }
  }
  const std::vector<std::size_t> waypoints = j["waypoint_indices"].get<std::vector<std::size_t>>();
  EXPECT_EQ(waypoints.front(), 0u);
  EXPECT_EQ(waypoints.back(), ros.points.size() - 1);
  for (std::size_t w : waypoints) EXPECT_NE(rows.at(w).at("waypoint"), "");
  return ros;
}

TEST(TrajectoryE2E, FtTrajectoryPointsLieInInsideCellsWhereTheTaskHolds) {
  TempDir dir("trajectory_ft");
  const fs::path out = dir.path() / "out";
  const ProcessResult r =
      runLcrun({kSpec, "--threads", "2", "--out", out.string(), "--export-cells"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("FT trajectory: "), std::string::npos) << r.out;
  const json results = json::parse(readFile(out / "results.json"));
  const json& t = results["trajectory"];
  ASSERT_TRUE(t["written"].get<bool>()) << t.dump();
  EXPECT_EQ(t["max_speed_deg_per_s"], 45.0);
  EXPECT_EQ(t["max_speed_from"], "default");
  EXPECT_EQ(t["sample_rate_hz"], 10.0);
  const json manifest = json::parse(readFile(out / "manifest.json"));
  EXPECT_NE(manifest.dump().find("ft_trajectory.json"), std::string::npos);

  Checker checker(out);
  const RosTrajectory ros =
      checkFiles(&checker, out / "ft_trajectory.csv", out / "ft_trajectory.json", 45.0);
  EXPECT_EQ(checker.checked(), t["points"].get<int>());
  EXPECT_EQ(ros.joint_names, (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  // It starts where the FT motion starts and ends at the last FT cell's centre.
  const json& ft = results["ft_path"];
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(ros.points.front().positions[k] / kDeg,
                results["paths"]["start"]["motion_start_deg"][k].get<double>(), 1e-9);
    EXPECT_NEAR(ros.points.back().positions[k] / kDeg, ft.back()["q_deg"][k].get<double>(), 1e-9);
  }
  EXPECT_NEAR(ros.points.back().seconds(), t["duration_s"].get<double>(), 1e-9);
  // 10 Hz: one sample per 0.1 s between the waypoints.
  EXPECT_GE(ros.points.size(), static_cast<std::size_t>(t["duration_s"].get<double>() * 10));
}

// The FT motion ends at the last cell's centre, whose last step reports that cell's L_w (1 on
// planar3r_faults) while the arm itself stops short of the goal: the end's own utility and
// goal distance are reported beside it, and agree with `lcrun eval` at that configuration.
TEST(TrajectoryE2E, TheEndReportsItsOwnUtilityBesideLw) {
  TempDir dir("trajectory_end");
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun({kSpec, "--threads", "2", "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(out / "results.json"));
  const json& end = results["summary"]["ft_end"];
  ASSERT_TRUE(end.is_object()) << results["summary"].dump();
  EXPECT_EQ(end["from"], "last cell centre");
  EXPECT_EQ(end["q_deg"], results["ft_path"].back()["q_deg"]);
  EXPECT_EQ(end["Lw"], results["ft_path"].back()["Lw"]);
  EXPECT_EQ(results["trajectory"]["end"], end);
  EXPECT_EQ(json::parse(readFile(out / "ft_trajectory.json"))["end"], end);

  std::string at = "--at=";
  for (const json& v : end["q_deg"]) at += (at.size() > 5 ? "," : "") + v.dump();
  const ProcessResult e = runLcrun({"eval", kSpec, at}, dir.path());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json ev = json::parse(e.out);
  const double util = end["util"].get<double>();
  EXPECT_NEAR(util, ev["util"].get<double>(), 1e-12);
  EXPECT_LT(util, 1 - 1e-3);  // the arm stops short of the goal though L_w there is 1
  EXPECT_GT(end["Lw"].get<double>(), util + 1e-3);
  EXPECT_FALSE(end["goal_reached"].get<bool>());
  EXPECT_NEAR(end["util_gap"].get<double>(), 1 - util, 1e-15);
  const std::vector<double> x = ev["position"].get<std::vector<double>>();
  const double goal_mm = std::hypot(x[0] - 1200, x[1] - 600, x[2]);  // the spec's goal
  EXPECT_NEAR(end["goal_distance_mm"].get<double>(), goal_mm, 1e-6);
  char line[120];
  std::snprintf(line, sizeof line, "util %.3f of T = 1, goal not reached (%.1f mm from it)", util,
                goal_mm);
  EXPECT_NE(r.out.find(line), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Lw at the end is what a recovery from the last cell still reaches"),
            std::string::npos)
      << r.out;
}

TEST(TrajectoryE2E, RecoveryTrajectoryKeepsTheFrozenJointAtItsValue) {
  TempDir dir("trajectory_query");
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(runLcrun({kSpec, "--threads", "2", "--out", out.string(), "--export-cells"}, dir.path())
                .exit_code,
            0);
  Checker checker(out);
  // (170, -170, 170) is the FT start; -163 on joint 2 is off every cell centre.
  for (const char* fault : {"frozen(2)", "frozen(1,3)", "wall"}) {
    SCOPED_TRACE(fault);
    const fs::path json_file = dir.path() / "rec.json", csv = dir.path() / "rec.csv";
    const ProcessResult a = runLcrun({"query", out.string(), "--at=170,-163,170", "--fault", fault,
                                      "--trajectory", json_file.string(), "--max-speed", "30"},
                                     dir.path());
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const json answer = json::parse(a.out);
    ASSERT_TRUE(answer["trajectory"]["written"].get<bool>()) << a.out;
    EXPECT_EQ(answer["trajectory"]["max_speed_from"], "--max-speed");
    EXPECT_EQ(answer["trajectory"]["sample_rate_from"], "results.json");
    const ProcessResult b = runLcrun({"query", out.string(), "--at=170,-163,170", "--fault", fault,
                                      "--trajectory", csv.string(), "--max-speed", "30"},
                                     dir.path());
    ASSERT_EQ(b.exit_code, 0) << b.err;
    const RosTrajectory ros = checkFiles(&checker, csv, json_file, 30.0);
    const json j = json::parse(readFile(json_file));
    EXPECT_EQ(j["motion"], "recovery");
    EXPECT_EQ(j["fault"], answer["fault"]);
    const std::vector<int> frozen = answer["frozen_joints"].get<std::vector<int>>();
    const std::vector<double> at = {170, -163, 170};
    for (const RosPoint& p : ros.points) {
      for (int f : frozen) {
        EXPECT_EQ(p.positions[f - 1], ros.points.front().positions[f - 1]);  // never moves
        EXPECT_NEAR(p.positions[f - 1], at[f - 1] * kDeg, 1e-15);
      }
    }
    // The motion ends in the stored target's cell, with the frozen joints where they froze.
    const json& last = answer["q_deg"].back();
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(ros.points.back().positions[k] / kDeg, last[k].get<double>(), 1e-9);
    }
  }
}

TEST(TrajectoryE2E, SpecSettingsAndTheCommandLineChooseSpeedAndRate) {
  TempDir dir("trajectory_settings");
  std::string text = readFile(kSpec);
  const std::string from = "path ft from [170, -170, 170]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), from + " max_speed = 90deg sample_rate = 25");
  text.replace(text.find("robots/planar3r.yaml"), 20, LC_SOURCE_DIR "/specs/robots/planar3r.yaml");
  const fs::path spec = dir.path() / "fast.lc";
  writeFile(spec, text);
  const fs::path out = dir.path() / "out";
  ProcessResult r = runLcrun({spec.string(), "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json t = json::parse(readFile(out / "results.json"))["trajectory"];
  EXPECT_EQ(t["max_speed_deg_per_s"], 90.0);
  EXPECT_EQ(t["max_speed_from"], "spec");
  EXPECT_EQ(t["sample_rate_hz"], 25.0);
  EXPECT_EQ(t["sample_rate_from"], "spec");
  const json j = json::parse(readFile(out / "ft_trajectory.json"));
  // At the bound: some joint moves at (nearly) 90 deg/s on some segment.
  double fastest = 0;
  for (std::size_t i = 1; i < j["points"].size(); ++i) {
    const json &a = j["points"][i - 1], &b = j["points"][i];
    const double dt = b["time_from_start"]["sec"].get<double>() -
                      a["time_from_start"]["sec"].get<double>() +
                      (b["time_from_start"]["nanosec"].get<double>() -
                       a["time_from_start"]["nanosec"].get<double>()) *
                          1e-9;
    for (std::size_t k = 0; k < 3; ++k) {
      fastest = std::max(
          fastest,
          std::abs(b["positions"][k].get<double>() - a["positions"][k].get<double>()) / kDeg / dt);
    }
  }
  EXPECT_GT(fastest, 89.99);
  EXPECT_LE(fastest, 90.0 + 1e-6);

  fs::remove_all(out);
  r = runLcrun({spec.string(), "--out", out.string(), "--trajectory-rate", "4"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  t = json::parse(readFile(out / "results.json"))["trajectory"];
  EXPECT_EQ(t["sample_rate_hz"], 4.0);
  EXPECT_EQ(t["sample_rate_from"], "--trajectory-rate");

  r = runLcrun({spec.string(), "--out", (dir.path() / "o2").string(), "--trajectory-rate", "0"},
               dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not a sample rate in Hz"), std::string::npos) << r.err;
}

int queryWithoutFaultExit(const fs::path& out, const fs::path& cwd) {
  return runLcrun({"query", out.string(), "--at=60,0", "--t", "0.05", "--trajectory",
                   (cwd / "none.json").string()},
                  cwd)
      .exit_code;
}

// A time-extended FT path is slice-timed (docs/trajectories.md): the robot is in the cell of
// step k during slice k, so the window of planar2r_time_window (the zone y >= 600 mm closed for
// 0.3 < t < 0.6) is honoured: no point with its task time in the closed window has the tip in
// the zone, evaluated on the spec itself. settings { horizon_s } sets the seconds.
TEST(TrajectoryE2E, TimeExtendedPathsAreTimedBySlices) {
  TempDir dir("trajectory_time");
  const fs::path out = dir.path() / "out";
  const fs::path spec = dir.path() / "window.lc";
  std::string text = readFile(LC_SOURCE_DIR "/specs/planar2r_time_window.lc");
  for (std::size_t at = text.find("robots/"); at != std::string::npos;
       at = text.find("robots/", at + 40)) {
    text.replace(at, 7, LC_SOURCE_DIR "/specs/robots/");
  }
  writeFile(spec, text + "settings { horizon_s = 20 }\n");
  const ProcessResult r = runLcrun({spec.string(), "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json t = json::parse(readFile(out / "results.json"))["trajectory"];
  ASSERT_TRUE(t["written"].get<bool>()) << t.dump();
  EXPECT_EQ(t["horizon_s"], 20.0);
  EXPECT_EQ(t["horizon_s_from"], "spec");
  EXPECT_NEAR(t["duration_s"].get<double>(), 20.0, 1e-9);  // the path reaches the last slice
  const json j = json::parse(readFile(out / "ft_trajectory.json"));
  const lang::CompileResult compiled = cli::compileSpec(spec.string(), {});
  ASSERT_TRUE(compiled.ok());
  runtime::ValueEvaluator eval(compiled.spec.tape);
  std::vector<double> values(compiled.spec.tape.outputs.size());
  const uint32_t y = *compiled.spec.position_output + 1;
  int in_window = 0;
  for (std::size_t i = 0; i < j["points"].size(); ++i) {
    const double task_t = j["task_t"][i].get<double>();
    std::vector<double> vars = j["points"][i]["positions"].get<std::vector<double>>();
    const int64_t ns = j["points"][i]["time_from_start"]["sec"].get<int64_t>() * 1000000000 +
                       j["points"][i]["time_from_start"]["nanosec"].get<int64_t>();
    EXPECT_NEAR(task_t * 20.0, static_cast<double>(ns) / 1e9, 1e-6) << "point " << i;
    vars.push_back(task_t);
    ASSERT_TRUE(eval.eval(vars, values).ok);
    EXPECT_LE(values[compiled.spec.phi_output], 1e-9) << "point " << i << " at t = " << task_t;
    if (task_t > 0.3 && task_t < 0.6) {
      ++in_window;
      EXPECT_LE(values[y], 600 + 1e-6) << "point " << i << " in the zone at t = " << task_t;
    }
  }
  EXPECT_GT(in_window, 10);

  // A recovery motion from (--at, --t) under frozen(2): slice-timed from the fault's time, the
  // frozen joint held at its --at value, every (q, t) written satisfying the task.
  const fs::path rec = dir.path() / "rec.json";
  const ProcessResult q = runLcrun({"query", out.string(), "--at=60,0", "--t", "0.05", "--fault",
                                    "frozen(2)", "--trajectory", rec.string()},
                                   dir.path());
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const json answer = json::parse(q.out);
  EXPECT_TRUE(answer["trajectory"]["written"].get<bool>()) << q.out;
  EXPECT_EQ(answer["trajectory"]["horizon_s"], 20.0);
  const json rj = json::parse(readFile(rec));
  ASSERT_GT(rj["points"].size(), 2u);
  EXPECT_EQ(rj["task_t"][0], 0.05);
  for (std::size_t i = 0; i < rj["points"].size(); ++i) {
    std::vector<double> vars = rj["points"][i]["positions"].get<std::vector<double>>();
    EXPECT_EQ(vars[1], 0.0) << "the frozen joint moved at point " << i;
    const double task_t = rj["task_t"][i].get<double>();
    const int k = rj["slices"][i].get<int>();
    EXPECT_GE(task_t, k * 0.1 - 1e-12);
    EXPECT_LE(task_t, (k + 1) * 0.1 + 1e-12);
    vars.push_back(task_t);
    ASSERT_TRUE(eval.eval(vars, values).ok);
    EXPECT_LE(values[compiled.spec.phi_output], 1e-9) << "recovery point " << i;
  }
  EXPECT_EQ(queryWithoutFaultExit(out, dir.path()), 2);  // --trajectory needs --fault
}

}  // namespace
}  // namespace lc::testing
