#pragma once
// A cell path as a time-parametrised joint trajectory (docs/trajectories.md): the FT path of the
// paths stage, or a stored recovery motion (docs/semantics.md 5), turned into waypoints a robot
// can follow and samples at a fixed rate.
//
// Waypoints: the motion's start, then for each step c_i -> c_(i+1) of the cell path the centre
// of the face the two cells share (on the shared lattice plane along the joint where they
// differ, the common cell centre along every other joint), then the motion's end. Two
// consecutive waypoints both lie on the closed box of one cell (the start and the first face on
// c_0's, two faces of c_i on c_i's, the last face and the end on the last cell's), and a box is
// convex, so the straight joint-space segment between them stays inside that cell: the whole
// trajectory stays inside the union of the path's cells. Held joints (the joints a fault
// freezes) keep the start's value at every waypoint; the cell path must then never step along
// them (a recovery motion moves in the fault's slice, eq. 10).
//
// Timing: each segment takes max_j |dq_j| / max_speed seconds (a part per million more, rounded
// up to a whole nanosecond, at least a microsecond), so no joint moves faster than max_speed
// (rad per second of trajectory time) between any two points as written. Points: every
// waypoint, and a sample at every multiple of 1 / sample_rate between them (the position on
// the segment at that time) but within a microsecond of a waypoint.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ir/units.h"
#include "runtime/cells/lattice.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime {

/// Defaults when neither the spec nor the command line sets them (docs/trajectories.md).
inline constexpr double kDefaultMaxSpeedDegPerS = 45.0;
inline constexpr double kDefaultSampleRateHz = 10.0;
/// The most points a trajectory may hold (a duration x rate beyond this is refused).
inline constexpr uint64_t kMaxTrajectoryPoints = 200000;
/// No two points of a trajectory are closer in time: a segment takes at least this long, and a
/// rate sample this close to a waypoint is left out (the waypoint stands for it). Over so short
/// a time the rounding of the written positions would be a visible speed.
inline constexpr int64_t kTrajectoryMinGapNs = 1000;

struct TrajectoryOptions {
  double max_speed = 0;    ///< rad per second, > 0 and finite
  double sample_rate = 0;  ///< Hz, > 0 and finite
};

struct TrajectoryPoint {
  int64_t t_ns = 0;       ///< nanoseconds from the start (every time is a whole nanosecond)
  double t = 0;           ///< seconds from the start, t_ns / 1e9
  std::vector<double> q;  ///< radians; along a continuous joint unwrapped (no jump at the seam)
  CellId cell = kNoCell;  ///< a cell of the path whose closed box holds q (modulo the turn)
  int waypoint = -1;      ///< the waypoint's index, -1 for a rate sample
  /// Slice-timed (a time-extended FT path): the slice of `cell` and the task's time, which lies
  /// in that slice; -1 and NaN otherwise.
  int slice = -1;
  double task_t = kNaN;
};

struct Trajectory {
  std::vector<std::vector<double>> waypoints;  ///< radians, unwrapped as TrajectoryPoint::q
  std::vector<double> waypoint_t;              ///< seconds, one per waypoint, increasing
  std::vector<CellId> segment_cell;  ///< segment i (waypoint i -> i+1) lies in this closed box
  /// Slice-timed: segment i runs through slice segment_slice[i] (during [task_t of waypoint i,
  /// task_t of waypoint i + 1]); waypoint_task_t the task's time of each waypoint. Empty for a
  /// trajectory timed by the speed bound.
  std::vector<int> segment_slice;
  std::vector<double> waypoint_task_t;
  std::vector<TrajectoryPoint> points;  ///< waypoints and samples by time
  double duration = 0;                  ///< seconds
  TrajectoryOptions options;
};

/// The trajectory through `cells` (face neighbours in order, at least one) from `start` (in the
/// closed box of cells.front(), modulo the turn on continuous joints) to `end` (in the closed
/// box of cells.back()), radians. `held` lists joints kept at start's value (0-based). A
/// waypoint equal to the one before it is dropped (times must increase). Errors: options out of
/// range, cells that are not face neighbours or step along a held joint, more than
/// kMaxTrajectoryPoints points.
/// The centre of the face face neighbours a and b share: the shared plane along the joint
/// where their indices differ (*joint), the common centre along every other. False if they are
/// not face neighbours.
bool facePoint(const Lattice& lattice, CellId a, CellId b, std::vector<double>* p, int* joint);

/// out->points from out->waypoints, out->segment_cell (and segment_slice, waypoint_task_t when
/// slice-timed) and each waypoint's time ns (increasing, at least a microsecond apart): every
/// waypoint, then the rate samples every period_ns inside the segment after it, at least a
/// microsecond from both its waypoints. A waypoint is named by the segment that ends there
/// (the first by first_cell and first_slice).
void samplePoints(CellId first_cell, int first_slice, const std::vector<int64_t>& ns,
                  double period_ns, Trajectory* out);

StageResult buildTrajectory(const Lattice& lattice, std::span<const CellId> cells,
                            std::span<const double> start, std::span<const double> end,
                            std::span<const int> held, const TrajectoryOptions& options,
                            Trajectory* out);

}  // namespace lc::runtime
