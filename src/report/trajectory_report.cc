#include "src/report/trajectory_report.h"

#include <cmath>

#include "src/report/cells_csv.h"
#include "src/report/paths_report.h"

namespace lc::cli {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr int64_t kNsPerS = 1000000000;
/// A waypoint on a face or at a centre is the lattice's plane, a few units in the last place
/// from the round angle's radians.
constexpr int kRoundUlps = 4;
/// A slice-timed trajectory's timing: the horizon's seconds and the model's speed bound.
void addSliceTiming(const TrajectorySettings& settings, nlohmann::json* j) {
  (*j)["horizon_s"] = settings.horizon_s;
  (*j)["horizon_s_from"] = settings.horizon_s_from;
  (*j)["speed_bound_deg_per_s"] = settings.speed_bound_deg;
}

}  // namespace

runtime::TrajectoryOptions TrajectorySettings::options() const {
  return {max_speed_deg / kRadToDeg, sample_rate_hz};
}

TrajectorySettings ftTrajectorySettings(const runtime::PathSpec& path, double cli_rate_hz) {
  TrajectorySettings s;
  if (path.max_speed > 0) {
    s.max_speed_deg = path.max_speed * kRadToDeg;
    s.max_speed_from = "spec";
  }
  if (cli_rate_hz > 0) {
    s.sample_rate_hz = cli_rate_hz;
    s.sample_rate_from = "--trajectory-rate";
  } else if (path.sample_rate > 0) {
    s.sample_rate_hz = path.sample_rate;
    s.sample_rate_from = "spec";
  }
  return s;
}

std::string trajectoryCsv(const runtime::Trajectory& traj) {
  const std::size_t n = traj.waypoints.empty() ? 0 : traj.waypoints[0].size();
  const bool sliced = !traj.segment_slice.empty();
  std::string out = sliced ? "time_s,t,k,waypoint,cell" : "time_s,waypoint,cell";
  for (const char* unit : {"rad", "deg"}) {
    for (std::size_t j = 0; j < n; ++j) out += ",q" + std::to_string(j + 1) + "_" + unit;
  }
  out += "\n";
  for (const runtime::TrajectoryPoint& p : traj.points) {
    appendNumber(p.t, &out);
    out += ",";
    if (sliced) {
      appendNumber(p.task_t, &out);
      out += "," + std::to_string(p.slice) + ",";
    }
    if (p.waypoint >= 0) out += std::to_string(p.waypoint);
    out += "," + std::to_string(p.cell);
    for (double v : p.q) {
      out += ",";
      appendNumber(v, &out);
    }
    for (double v : p.q) {  // round where the radians are a round angle's (a face, a centre)
      out += ",";
      appendNumber(printDegreesNear(v, kRoundUlps), &out);
    }
    out += "\n";
  }
  return out;
}

nlohmann::json trajectoryJson(const std::vector<std::string>& joint_names,
                              const runtime::Trajectory& traj, const TrajectorySettings& settings,
                              const nlohmann::json& extra) {
  nlohmann::json points = nlohmann::json::array();
  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t i = 0; i < traj.points.size(); ++i) {
    const runtime::TrajectoryPoint& p = traj.points[i];
    if (p.waypoint >= 0) waypoints.push_back(i);
    points.push_back(
        {{"positions", p.q},
         {"time_from_start", {{"sec", p.t_ns / kNsPerS}, {"nanosec", p.t_ns % kNsPerS}}}});
  }
  nlohmann::json j = {{"joint_names", joint_names},
                      {"points", std::move(points)},
                      {"max_speed_deg_per_s", settings.max_speed_deg},
                      {"max_speed_from", settings.max_speed_from},
                      {"sample_rate_hz", settings.sample_rate_hz},
                      {"sample_rate_from", settings.sample_rate_from},
                      {"duration_s", traj.duration},
                      {"waypoint_indices", std::move(waypoints)}};
  if (!traj.segment_slice.empty()) {
    std::vector<double> task_t;
    std::vector<int> slices;
    for (const runtime::TrajectoryPoint& p : traj.points) {
      task_t.push_back(p.task_t);
      slices.push_back(p.slice);
    }
    j["task_t"] = task_t;
    j["slices"] = slices;
    addSliceTiming(settings, &j);
  }
  for (const auto& [key, value] : extra.items()) j[key] = value;
  return j;
}

nlohmann::json trajectoryResultsJson(const runtime::Trajectory& traj,
                                     const TrajectorySettings& settings) {
  nlohmann::json j = {{"written", true},
                      {"files", {"ft_trajectory.csv", "ft_trajectory.json"}},
                      {"max_speed_deg_per_s", settings.max_speed_deg},
                      {"max_speed_from", settings.max_speed_from},
                      {"sample_rate_hz", settings.sample_rate_hz},
                      {"sample_rate_from", settings.sample_rate_from},
                      {"duration_s", traj.duration},
                      {"waypoints", traj.waypoints.size()},
                      {"points", traj.points.size()}};
  if (!traj.segment_slice.empty()) addSliceTiming(settings, &j);
  return j;
}

nlohmann::json noTrajectoryJson(const std::string& reason) {
  return {{"written", false}, {"reason", reason}};
}

}  // namespace lc::cli
