#pragma once
// A time-extended FT path as a slice-timed joint trajectory (docs/trajectories.md "Time-extended
// runs", docs/semantics.md 9): the robot is in cell c_k during slice k and crosses the face it
// shares with c_(k+1) at the slice boundary (k+1)*tau, so every point's time lies in the slice
// of the cell it names, and the moving obstacle or the window is honoured at that time.
//
// The same for a recovery motion from (c, k) at the fault's time, its frozen joints held.
//
// Waypoints: the motion's start at t = 0, then at each slice boundary the centre of the face
// the two steps' cells share (a step that stays in its cell holds the position it has), then
// the last cell's centre at the end of the last slice. Two consecutive waypoints lie on the
// closed box of the step's cell (a box is convex), so the segment between them and every sample
// on it stay there. Along each joint a segment moves at most one cell width in one slice: the
// model's speed bound (360 deg / n_d) / tau, in seconds once the horizon is.

#include <span>

#include "runtime/paths/trajectory.h"
#include "runtime/time/time_paths.h"

namespace lc::runtime {

struct SliceTiming {
  double seconds_per_t = 0;  ///< seconds of trajectory time per unit of the task's t, > 0
  double sample_rate = 0;    ///< Hz, > 0
};

/// The seconds per unit of t that make the model's speed bound, max_j width_j / tau, equal
/// max_speed (rad per second): the horizon's time when the spec does not give horizon_s.
double secondsPerTForSpeed(const Lattice& lattice, double tau, double max_speed);

/// The model's speed bound along each joint in rad per second: width_j / (tau * seconds_per_t).
std::vector<double> sliceSpeedBound(const Lattice& lattice, double tau, double seconds_per_t);

/// The trajectory of `steps` (one per slice, consecutive slices, face neighbours or stays) from
/// `start` at the task's time start_t (in the first step's slice; `start` in the closed box of
/// its cell); times from_start count from start_t. `held` lists joints kept at start's value
/// (0-based: a fault's frozen joints; the steps must never move along them). Errors: timing out
/// of range, a first segment or a slice shorter than a microsecond, steps that are not a slice
/// apart, not face neighbours or along a held joint, more than kMaxTrajectoryPoints points.
StageResult buildSliceTrajectory(const Lattice& lattice, double tau,
                                 std::span<const TimeStep> steps, std::span<const double> start,
                                 double start_t, std::span<const int> held,
                                 const SliceTiming& timing, Trajectory* out);

}  // namespace lc::runtime
