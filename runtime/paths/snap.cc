#include "runtime/paths/snap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace lc::runtime {

namespace {
std::string degrees(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g deg", rad * 180.0 / M_PI);
  return buf;
}

/// Max over joints of the distance from q to the box along that joint, in cell widths.
double boxDistanceCells(const Lattice& lat, CellId c, std::span<const double> q,
                        std::vector<Interval>& box) {
  lat.box(c, box);
  double worst = 0;
  for (int j = 0; j < lat.dims(); ++j) {
    const Interval& b = box[static_cast<std::size_t>(j)];
    const double d = std::max({b.lo - q[j], q[j] - b.hi, 0.0});
    worst = std::max(worst, d / lat.axis(j).width);
  }
  return worst;
}
}  // namespace

SnapResult snapToInside(const CellTable& cells, std::span<const double> q, double snap_max_cells,
                        const std::string& what) {
  const Lattice& lat = cells.lattice;
  SnapResult r;
  const int n = lat.dims();
  if (static_cast<int>(q.size()) != n) {
    r.message = what + " has " + std::to_string(q.size()) + " joint values, the lattice has " +
                std::to_string(n);
    return r;
  }
  std::vector<double> centre(static_cast<std::size_t>(n));
  std::vector<Interval> box(static_cast<std::size_t>(n));
  const CellId home = lat.containing(q);
  if (home != kNoCell && cells.inside(home)) {
    lat.centre(home, centre);
    double d2 = 0;
    for (int j = 0; j < n; ++j) d2 += (q[j] - centre[j]) * (q[j] - centre[j]);
    r.ok = true;
    r.cell = home;
    r.contained = true;
    r.centre_distance = std::sqrt(d2);
    return r;
  }
  double best_d2 = HUGE_VAL;
  double nearest_box = HUGE_VAL;  // over all inside cells (the error test)
  for (CellId c = 0; c < lat.cellCount(); ++c) {
    if (!cells.inside(c)) continue;
    lat.centre(c, centre);
    double d2 = 0;
    for (int j = 0; j < n; ++j) d2 += (q[j] - centre[j]) * (q[j] - centre[j]);
    if (d2 < best_d2) {  // strict: ties keep the smaller id
      best_d2 = d2;
      r.cell = c;
    }
    nearest_box = std::min(nearest_box, boxDistanceCells(lat, c, q, box));
  }
  if (r.cell == kNoCell) {
    r.message = what + ": there are no inside cells to start from";
    return r;
  }
  r.centre_distance = std::sqrt(best_d2);
  r.box_distance_cells = boxDistanceCells(lat, r.cell, q, box);
  char buf[64];
  if (nearest_box > snap_max_cells) {
    std::snprintf(buf, sizeof buf, "%.3g cell widths (snap_max = %g)", nearest_box,
                  snap_max_cells);
    r.message = what + " is farther than snap_max from every inside cell: " + buf +
                " along some joint to the nearest box";
    r.cell = kNoCell;
    return r;
  }
  r.ok = true;
  std::snprintf(buf, sizeof buf, "%.3g", r.box_distance_cells);
  r.message = what + " lies in no inside cell; snapped to the nearest inside cell " +
              std::to_string(r.cell) + " (centre " + degrees(r.centre_distance) +
              " away in joint space, " + buf + " cell widths outside its box)";
  return r;
}

}  // namespace lc::runtime
