#include "runtime/paths/snap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ir/units.h"

namespace lc::runtime {

namespace {
std::string degreeText(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g deg", degreesMulFirst(rad));
  return buf;
}

/// q[j] on the turn nearest to the box's middle: on a continuous joint (a wrapping axis) the
/// distances below go the shortest way round (docs/semantics.md 3).
double nearBox(const Lattice& lat, int j, double q, const Interval& b) {
  return lat.nearestImage(j, q, 0.5 * (b.lo + b.hi));
}

/// The squared joint-space distance from q to the cell's centre (radians^2), the shortest way
/// round along continuous joints; `centre` is scratch.
double centreDistance2(const Lattice& lat, CellId c, std::span<const double> q,
                       std::vector<double>& centre) {
  lat.centre(c, centre);
  double d2 = 0;
  for (int j = 0; j < lat.dims(); ++j) {
    const double d = lat.nearestImage(j, q[j], centre[j]) - centre[j];
    d2 += d * d;
  }
  return d2;
}

}  // namespace

double boxDistanceCells(const Lattice& lat, CellId c, std::span<const double> q,
                        std::vector<Interval>& box) {
  lat.box(c, box);
  double worst = 0;
  for (int j = 0; j < lat.dims(); ++j) {
    const Interval& b = box[static_cast<std::size_t>(j)];
    const double qj = nearBox(lat, j, q[j], b);
    const double d = std::max({b.lo - qj, qj - b.hi, 0.0});
    worst = std::max(worst, d / lat.axis(j).width);
  }
  return worst;
}

namespace {
/// A plane closer than this (in cell widths) counts as holding q: a start typed in degrees
/// lands on a lattice plane only up to rounding.
constexpr double kPlaneSlack = 1e-9;
/// More candidate cells than this (q on many planes at once) are not enumerated: the cell
/// Lattice::containing picks is used alone.
constexpr uint64_t kMaxCandidates = 4096;

/// The inside cell of best perf (ties: smaller id) among the cells whose closed box holds q,
/// or kNoCell when none is inside.
CellId bestHoldingCell(const CellTable& cells, std::span<const double> q,
                       std::span<const double> perf) {
  const Lattice& lat = cells.lattice;
  const auto n = static_cast<std::size_t>(lat.dims());
  std::vector<std::vector<int32_t>> options(n);  // candidate coordinates per joint
  uint64_t combos = 1;
  for (std::size_t j = 0; j < n; ++j) {
    const LatticeAxis& ax = lat.axis(static_cast<int>(j));
    double u = (q[j] - ax.lo) / ax.width;
    if (ax.wraps && std::isfinite(u)) u -= ax.count * std::floor(u / ax.count);  // one turn
    if (!(u >= -kPlaneSlack && u <= ax.count + kPlaneSlack)) return kNoCell;     // also NaN
    const double m = std::round(u);
    if (std::abs(u - m) <= kPlaneSlack) {  // on the plane between cells m - 1 and m
      for (double x : {m - 1, m}) {
        if (ax.wraps) x -= ax.count * std::floor(x / ax.count);  // the seam: last and first
        const bool fresh = options[j].empty() || options[j].back() != static_cast<int32_t>(x);
        if (x >= 0 && x < ax.count && fresh) options[j].push_back(static_cast<int32_t>(x));
      }
    } else {
      options[j].push_back(std::min(static_cast<int32_t>(std::floor(u)), ax.count - 1));
    }
    combos *= options[j].size();
  }
  if (combos > kMaxCandidates) {
    const CellId c = lat.containing(q);
    return c != kNoCell && cells.inside(c) ? c : kNoCell;
  }
  CellId best = kNoCell;
  std::vector<int32_t> x(n);
  for (uint64_t k = 0; k < combos; ++k) {
    uint64_t r = k;
    for (std::size_t j = n; j-- > 0;) {
      x[j] = options[j][r % options[j].size()];
      r /= options[j].size();
    }
    const CellId c = lat.id(x);
    if (!cells.inside(c)) continue;
    const auto score = [&](CellId v) { return perf.empty() ? 0.0 : perf[v]; };
    if (best == kNoCell || score(c) > score(best) || (score(c) == score(best) && c < best)) {
      best = c;
    }
  }
  return best;
}
}  // namespace

std::vector<double> nearestPointInCell(const Lattice& lattice, CellId c,
                                       std::span<const double> q) {
  std::vector<Interval> box(static_cast<std::size_t>(lattice.dims()));
  lattice.box(c, box);
  std::vector<double> p(q.begin(), q.end());
  for (std::size_t j = 0; j < p.size(); ++j) {
    p[j] = std::clamp(nearBox(lattice, static_cast<int>(j), p[j], box[j]), box[j].lo, box[j].hi);
  }
  return p;
}

SnapResult snapToInside(const CellTable& cells, std::span<const double> q, double snap_max_cells,
                        const std::string& what, std::span<const double> perf) {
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
  const CellId home = bestHoldingCell(cells, q, perf);
  if (home != kNoCell) {
    const double d2 = centreDistance2(lat, home, q, centre);
    r.ok = true;
    r.cell = home;
    r.contained = true;
    r.centre_distance = std::sqrt(d2);
    return r;
  }
  double best_d2 = kInf;
  double nearest_box = kInf;  // over all inside cells (the error test)
  for (CellId c = 0; c < lat.cellCount(); ++c) {
    if (!cells.inside(c)) continue;
    const double d2 = centreDistance2(lat, c, q, centre);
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
    std::snprintf(buf, sizeof buf, "%.3g cell widths (snap_max = %g)", nearest_box, snap_max_cells);
    r.message = what + " is farther than snap_max from every inside cell: " + buf +
                " along some joint to the nearest box";
    r.cell = kNoCell;
    return r;
  }
  r.ok = true;
  std::snprintf(buf, sizeof buf, "%.3g", r.box_distance_cells);
  r.message = what + " lies in no inside cell; snapped to the nearest inside cell " +
              std::to_string(r.cell) + " (centre " + degreeText(r.centre_distance) +
              " away in joint space, " + buf + " cell widths outside its box)";
  return r;
}

}  // namespace lc::runtime
