#include "runtime/time/time_trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lc::runtime {

namespace {

constexpr double kNsPerS = 1e9;

StageResult error(const std::string& message) { return {StageStatus::kError, message}; }

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The waypoints, their task times and the segments' cells and slices (before timing).
StageResult sliceWaypoints(const Lattice& lat, std::span<const TimeStep> ft,
                           std::span<const double> start, double start_t, std::span<const int> held,
                           Trajectory* out) {
  out->waypoints = {std::vector<double>(start.begin(), start.end())};
  out->waypoint_task_t = {start_t};
  std::vector<double> face;
  auto add = [&](std::vector<double> p, double t, const TimeStep& step) {
    for (int j : held) p[static_cast<std::size_t>(j)] = start[static_cast<std::size_t>(j)];
    const std::vector<double>& prev = out->waypoints.back();
    for (int j = 0; j < lat.dims(); ++j) p[j] = lat.nearestImage(j, p[j], prev[j]);
    out->waypoints.push_back(std::move(p));
    out->waypoint_task_t.push_back(t);
    out->segment_cell.push_back(step.cell);
    out->segment_slice.push_back(step.k);
  };
  for (std::size_t i = 0; i < ft.size(); ++i) {
    const TimeStep& s = ft[i];
    if (s.k != ft.front().k + static_cast<int>(i)) {
      return error("the path's step " + std::to_string(i + 1) + " is not one slice after the last");
    }
    if (i + 1 == ft.size()) {
      add(s.centre, s.t_hi, s);
      break;
    }
    if (ft[i + 1].cell == s.cell) {  // a stay: hold where the robot is
      add(out->waypoints.back(), s.t_hi, s);
      continue;
    }
    int joint = -1;
    if (!facePoint(lat, s.cell, ft[i + 1].cell, &face, &joint)) {
      return error("cells " + std::to_string(s.cell) + " and " + std::to_string(ft[i + 1].cell) +
                   " of the path are not face neighbours");
    }
    if (std::find(held.begin(), held.end(), joint) != held.end()) {
      return error("the path steps along joint " + std::to_string(joint + 1) +
                   ", which the trajectory holds");
    }
    add(face, s.t_hi, s);
  }
  return {};
}

}  // namespace

double secondsPerTForSpeed(const Lattice& lattice, double tau, double max_speed) {
  double widest = 0;
  for (int j = 0; j < lattice.dims(); ++j) widest = std::max(widest, lattice.axis(j).width);
  return widest / tau / max_speed;
}

std::vector<double> sliceSpeedBound(const Lattice& lattice, double tau, double seconds_per_t) {
  std::vector<double> bound;
  for (int j = 0; j < lattice.dims(); ++j) {
    bound.push_back(lattice.axis(j).width / (tau * seconds_per_t));
  }
  return bound;
}

StageResult buildSliceTrajectory(const Lattice& lattice, double tau, std::span<const TimeStep> ft,
                                 std::span<const double> start, double start_t,
                                 std::span<const int> held, const SliceTiming& timing,
                                 Trajectory* out) {
  *out = Trajectory{};
  out->options.sample_rate = timing.sample_rate;
  if (!(timing.seconds_per_t > 0) || !std::isfinite(timing.seconds_per_t)) {
    return error("a unit of the task's time must last a positive number of seconds, got " +
                 number(timing.seconds_per_t));
  }
  if (!(timing.sample_rate > 0) || !std::isfinite(timing.sample_rate)) {
    return error("the trajectory sample rate must be a positive number of Hz, got " +
                 number(timing.sample_rate));
  }
  if (ft.empty() || static_cast<int>(start.size()) != lattice.dims()) {
    return error("a trajectory needs at least one step and a start with one value per joint");
  }
  const double slice_s = tau * timing.seconds_per_t;
  if (slice_s * kNsPerS < static_cast<double>(kTrajectoryMinGapNs + 2)) {  // + rounding
    return error("a slice would last " + number(slice_s) +
                 " s, less than a microsecond: give the horizon more seconds (settings { "
                 "horizon_s = .. })");
  }
  if (!(start_t >= ft.front().t_lo && start_t < ft.front().t_hi)) {
    return error("the motion's start time " + number(start_t) + " is not in its first slice");
  }
  if (StageResult bad = sliceWaypoints(lattice, ft, start, start_t, held, out); !bad.ok()) {
    return bad;
  }
  std::vector<int64_t> ns;
  for (double t : out->waypoint_task_t) {
    ns.push_back(std::llround((t - start_t) * timing.seconds_per_t * kNsPerS));
  }
  if (ns.size() > 1 && ns[1] < kTrajectoryMinGapNs) {
    return error("the motion starts less than a microsecond before its slice ends (t = " +
                 number(start_t) + "): start it in the next slice");
  }
  const double period_ns = kNsPerS / timing.sample_rate;
  const double points =
      std::floor(static_cast<double>(ns.back()) / period_ns) + static_cast<double>(ns.size());
  if (points > static_cast<double>(kMaxTrajectoryPoints)) {
    return error("the trajectory would last " + number(static_cast<double>(ns.back()) / kNsPerS) +
                 " s and hold about " + number(points) + " points at " +
                 number(timing.sample_rate) + " Hz, more than " +
                 std::to_string(kMaxTrajectoryPoints) + "; lower the sample rate");
  }
  const std::vector<double> bound = sliceSpeedBound(lattice, tau, timing.seconds_per_t);
  out->options.max_speed = *std::max_element(bound.begin(), bound.end());
  for (int64_t t : ns) out->waypoint_t.push_back(static_cast<double>(t) / kNsPerS);
  out->duration = out->waypoint_t.back();
  samplePoints(ft.front().cell, ft.front().k, ns, period_ns, out);
  return {};
}

}  // namespace lc::runtime
