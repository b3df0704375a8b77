#pragma once
// Trajectory files (docs/trajectories.md): ft_trajectory.csv / ft_trajectory.json of `lcrun SPEC`
// and the recovery motion of `lcrun query ... --trajectory FILE.json`. The JSON maps onto a ROS
// trajectory_msgs/JointTrajectory field by field: joint_names, points[].positions (radians),
// points[].time_from_start {sec, nanosec} (builtin_interfaces/Duration).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/paths/trajectory.h"

namespace lc::cli {

/// The speed bound and sample rate a trajectory uses, and where each came from ("spec",
/// "--trajectory-rate", "results.json", "default", ...), for results.json and the JSON file.
struct TrajectorySettings {
  double max_speed_deg = runtime::kDefaultMaxSpeedDegPerS;  ///< deg per second
  std::string max_speed_from = "default";
  double sample_rate_hz = runtime::kDefaultSampleRateHz;
  std::string sample_rate_from = "default";
  /// Slice-timed (a time-extended run): how long the horizon lasts ("settings { horizon_s }",
  /// or derived from max_speed: "max_speed"), and the model's speed bound per joint, deg per
  /// second (max_speed_deg is its largest). 0 and empty otherwise.
  double horizon_s = 0;
  std::string horizon_s_from;
  std::vector<double> speed_bound_deg;
  runtime::TrajectoryOptions options() const;
};

/// The FT path's settings: the path's max_speed and sample_rate, --trajectory-rate (0: not
/// given) over the spec's rate, the defaults where neither is set.
TrajectorySettings ftTrajectorySettings(const runtime::PathSpec& path, double cli_rate_hz);

/// Header time_s,waypoint,cell,q1_rad..qn_rad,q1_deg..qn_deg (slice-timed: time_s,t,k,...: the
/// task's time and the cell's slice); one row per point; `waypoint` the waypoint's 0-based
/// index, empty for a rate sample; numbers in shortest round-trip form.
std::string trajectoryCsv(const runtime::Trajectory& traj);

/// {"joint_names", "points": [{"positions", "time_from_start": {"sec", "nanosec"}}],
///  "max_speed_deg_per_s", "sample_rate_hz", "duration_s", "waypoint_indices"} with `extra`'s
/// members added (what the motion is: "motion", a fault's "frozen_joints", ...).
nlohmann::json trajectoryJson(const std::vector<std::string>& joint_names,
                              const runtime::Trajectory& traj, const TrajectorySettings& settings,
                              const nlohmann::json& extra);

/// results.json "trajectory" of a run that wrote the files: written, files, the settings and
/// where they came from, duration_s, waypoints, points.
nlohmann::json trajectoryResultsJson(const runtime::Trajectory& traj,
                                     const TrajectorySettings& settings);
/// results.json "trajectory" of a run that wrote none: {"written": false, "reason"}.
nlohmann::json noTrajectoryJson(const std::string& reason);

}  // namespace lc::cli
