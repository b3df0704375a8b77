#include "runtime/paths/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ir/units.h"
#include "runtime/paths/snap.h"

namespace lc::runtime {

namespace {

constexpr int64_t kNsPerS = 1000000000;
/// A start or end farther than this (cell widths) from its cell's box breaks the contract.
constexpr double kBoxSlack = 1e-9;
/// Waypoints closer than this (radians, along every joint) are one point.
constexpr double kSamePoint = 1e-12;
constexpr int64_t kMinGapNs = kTrajectoryMinGapNs;
/// Segments are timed for this fraction below max_speed, so that the speed between any two
/// points *as written* (positions rounded to doubles, degrees converted, times in whole
/// nanoseconds or in seconds) stays within the bound: over kMinGapNs the rounding of a position
/// near a turn is a few 1e-9 of a joint speed of 1 deg/s.
constexpr double kSpeedMargin = 1e-6;

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

StageResult error(const std::string& message) { return {StageStatus::kError, message}; }

/// max_j |b_j - a_j|, radians.
double maxStep(std::span<const double> a, std::span<const double> b) {
  double worst = 0;
  for (std::size_t j = 0; j < a.size(); ++j) worst = std::max(worst, std::abs(b[j] - a[j]));
  return worst;
}

/// Nanoseconds a segment takes: max_j |dq_j| / (max_speed (1 - kSpeedMargin)), rounded up to a
/// whole nanosecond, and at least kMinGapNs.
int64_t segmentNs(std::span<const double> a, std::span<const double> b, double max_speed) {
  const double speed = max_speed * (1 - kSpeedMargin);
  return std::max(kMinGapNs, static_cast<int64_t>(
                                 std::ceil(maxStep(a, b) / speed * static_cast<double>(kNsPerS))));
}

/// The options, the path's length and the ends' dimensions and boxes.
StageResult checkInputs(const Lattice& lattice, std::span<const CellId> cells,
                        std::span<const double> start, std::span<const double> end,
                        const TrajectoryOptions& options) {
  const int n = lattice.dims();
  if (!(options.max_speed > 0) || !std::isfinite(options.max_speed)) {
    return error("the joint speed bound must be a positive number of deg per second, got " +
                 number(degrees(options.max_speed)));
  }
  if (!(options.sample_rate > 0) || !std::isfinite(options.sample_rate)) {
    return error("the trajectory sample rate must be a positive number of Hz, got " +
                 number(options.sample_rate));
  }
  if (cells.empty() || static_cast<int>(start.size()) != n || static_cast<int>(end.size()) != n) {
    return error(
        "a trajectory needs at least one cell and a start and end with one value per "
        "joint");
  }
  std::vector<Interval> box(static_cast<std::size_t>(n));
  if (boxDistanceCells(lattice, cells.front(), start, box) > kBoxSlack ||
      boxDistanceCells(lattice, cells.back(), end, box) > kBoxSlack) {
    return error("the trajectory's start or end lies outside its first or last cell");
  }
  return {};
}

/// Waypoints before deduplication: the start, the face point of each step, the end, with the
/// cell of the segment that ends at each (none for the start).
struct RawWaypoints {
  std::vector<std::vector<double>> q;
  std::vector<CellId> cell;
};

StageResult rawWaypoints(const Lattice& lattice, std::span<const CellId> cells,
                         std::span<const double> start, std::span<const double> end,
                         std::span<const int> held, RawWaypoints* raw) {
  const int n = lattice.dims();
  raw->q = {std::vector<double>(start.begin(), start.end())};
  raw->cell = {kNoCell};
  auto add = [&](std::vector<double> p, CellId segment) {
    for (int j : held) p[static_cast<std::size_t>(j)] = start[static_cast<std::size_t>(j)];
    const std::vector<double>& prev = raw->q.back();
    for (int j = 0; j < n; ++j) p[j] = lattice.nearestImage(j, p[j], prev[j]);
    raw->q.push_back(std::move(p));
    raw->cell.push_back(segment);
  };
  std::vector<double> face;
  for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
    int joint = -1;
    if (!facePoint(lattice, cells[i], cells[i + 1], &face, &joint)) {
      return error("cells " + std::to_string(cells[i]) + " and " + std::to_string(cells[i + 1]) +
                   " of the path are not face neighbours");
    }
    if (std::find(held.begin(), held.end(), joint) != held.end()) {
      return error("the path steps along joint " + std::to_string(joint + 1) +
                   ", which the trajectory holds");
    }
    add(face, cells[i]);
  }
  add(std::vector<double>(end.begin(), end.end()), cells.back());
  return {};
}

/// out's waypoints and segment cells from raw, and each waypoint's time in whole nanoseconds.
/// A waypoint within kSamePoint of the one before is the same point (a start on a face centre,
/// typed in degrees, differs from the lattice's plane by rounding): it is dropped, or, for the
/// end, it replaces the one before (not the start).
std::vector<int64_t> timeWaypoints(const RawWaypoints& raw, double max_speed, Trajectory* out) {
  std::vector<int64_t> ns = {0};
  out->waypoints.push_back(raw.q.front());
  for (std::size_t k = 1; k < raw.q.size(); ++k) {
    CellId segment = raw.cell[k];
    if (maxStep(out->waypoints.back(), raw.q[k]) <= kSamePoint) {
      if (k + 1 != raw.q.size() || out->waypoints.size() == 1) continue;
      // The end replaces the point before it, on whose segment's cell it lies (within kSamePoint).
      out->waypoints.pop_back();
      ns.pop_back();
      segment = out->segment_cell.back();
      out->segment_cell.pop_back();
    }
    const int64_t d = segmentNs(out->waypoints.back(), raw.q[k], max_speed);
    out->waypoints.push_back(raw.q[k]);
    out->segment_cell.push_back(segment);
    ns.push_back(ns.back() + d);
  }
  return ns;
}

}  // namespace

bool facePoint(const Lattice& lat, CellId a, CellId b, std::vector<double>* p, int* joint) {
  const int n = lat.dims();
  std::vector<Interval> box(static_cast<std::size_t>(n));
  lat.box(a, box);
  *joint = -1;
  for (int j = 0; j < n; ++j) {
    if (lat.coord(a, j) == lat.coord(b, j)) continue;
    if (*joint >= 0) return false;  // differs along two joints
    *joint = j;
  }
  if (*joint < 0) return false;
  const int j = *joint;
  p->resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) p->at(k) = 0.5 * (box[k].lo + box[k].hi);
  if (lat.neighbour(a, j, +1) == b) {
    p->at(j) = box[j].hi;
  } else if (lat.neighbour(a, j, -1) == b) {
    p->at(j) = box[j].lo;
  } else {
    return false;
  }
  return true;
}

void samplePoints(CellId first_cell, int first_slice, const std::vector<int64_t>& ns,
                  double period_ns, Trajectory* out) {
  const bool sliced = !out->segment_slice.empty();
  int64_t k = 1;  // next sample index (sample 0 is the start itself)
  for (std::size_t w = 0; w < out->waypoints.size(); ++w) {
    out->points.push_back({ns[w], static_cast<double>(ns[w]) / kNsPerS, out->waypoints[w],
                           w == 0 ? first_cell : out->segment_cell[w - 1], static_cast<int>(w),
                           !sliced  ? -1
                           : w == 0 ? first_slice
                                    : out->segment_slice[w - 1],
                           sliced ? out->waypoint_task_t[w] : kNaN});
    if (w + 1 == out->waypoints.size()) break;
    const std::vector<double>& a = out->waypoints[w];
    const std::vector<double>& b = out->waypoints[w + 1];
    const double span = static_cast<double>(ns[w + 1] - ns[w]);
    for (;; ++k) {
      const int64_t t = std::llround(static_cast<double>(k) * period_ns);
      if (t < ns[w] + kMinGapNs) continue;
      if (t > ns[w + 1] - kMinGapNs) break;
      const double s = static_cast<double>(t - ns[w]) / span;
      std::vector<double> q(a.size());
      for (std::size_t j = 0; j < q.size(); ++j) q[j] = a[j] + (b[j] - a[j]) * s;
      // Slice-timed: the task's time in proportion along the segment's slice.
      const double task_t = sliced ? out->waypoint_task_t[w] +
                                         (out->waypoint_task_t[w + 1] - out->waypoint_task_t[w]) * s
                                   : kNaN;
      out->points.push_back({t, static_cast<double>(t) / kNsPerS, std::move(q),
                             out->segment_cell[w], -1, sliced ? out->segment_slice[w] : -1,
                             task_t});
    }
  }
}

StageResult buildTrajectory(const Lattice& lattice, std::span<const CellId> cells,
                            std::span<const double> start, std::span<const double> end,
                            std::span<const int> held, const TrajectoryOptions& options,
                            Trajectory* out) {
  *out = Trajectory{};
  out->options = options;
  if (StageResult bad = checkInputs(lattice, cells, start, end, options); !bad.ok()) return bad;
  RawWaypoints raw;
  if (StageResult bad = rawWaypoints(lattice, cells, start, end, held, &raw); !bad.ok()) {
    return bad;
  }
  const std::vector<int64_t> ns = timeWaypoints(raw, options.max_speed, out);
  const int64_t total_ns = ns.back();
  const double period_ns = static_cast<double>(kNsPerS) / options.sample_rate;
  const double samples = std::floor(static_cast<double>(total_ns) / period_ns);
  if (samples + static_cast<double>(ns.size()) > static_cast<double>(kMaxTrajectoryPoints)) {
    return error("the trajectory would take " + number(static_cast<double>(total_ns) / kNsPerS) +
                 " s at " + number(degrees(options.max_speed)) + " deg/s and hold about " +
                 number(samples + static_cast<double>(ns.size())) + " points at " +
                 number(options.sample_rate) + " Hz, more than " +
                 std::to_string(kMaxTrajectoryPoints) +
                 "; raise max_speed or lower the sample rate");
  }
  for (int64_t t : ns) out->waypoint_t.push_back(static_cast<double>(t) / kNsPerS);
  out->duration = static_cast<double>(total_ns) / kNsPerS;
  samplePoints(out->segment_cell.empty() ? cells.front() : out->segment_cell[0], -1, ns, period_ns,
               out);
  return {};
}

}  // namespace lc::runtime
