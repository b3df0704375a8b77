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

#include "runtime/cells/lattice.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime {

/// Defaults when neither the spec nor the command line sets them (docs/trajectories.md).
inline constexpr double kDefaultMaxSpeedDegPerS = 45.0;
inline constexpr double kDefaultSampleRateHz = 10.0;
/// The most points a trajectory may hold (a duration x rate beyond this is refused).
inline constexpr uint64_t kMaxTrajectoryPoints = 200000;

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
};

struct Trajectory {
  std::vector<std::vector<double>> waypoints;  ///< radians, unwrapped as TrajectoryPoint::q
  std::vector<double> waypoint_t;              ///< seconds, one per waypoint, increasing
  std::vector<CellId> segment_cell;     ///< segment i (waypoint i -> i+1) lies in this closed box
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
StageResult buildTrajectory(const Lattice& lattice, std::span<const CellId> cells,
                            std::span<const double> start, std::span<const double> end,
                            std::span<const int> held, const TrajectoryOptions& options,
                            Trajectory* out);

}  // namespace lc::runtime
