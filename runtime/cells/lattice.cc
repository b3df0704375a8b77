#include "runtime/cells/lattice.h"

#include <cmath>

#include "ir/units.h"
#include "runtime/cells/cell_table.h"

namespace lc::runtime {

namespace {
// Limits that sit on a lattice point up to rounding (e.g. -180 deg given in radians) must count
// as on it, so ceil/floor are taken with this slack (in units of cells).
constexpr double kLatticeSlack = 1e-9;
}  // namespace

Lattice::Lattice(const std::vector<JointSpec>& joints, int n_d, double origin)
    : Lattice(joints, std::vector<int>(joints.size(), n_d), origin) {}

Lattice::Lattice(const std::vector<JointSpec>& joints, const GridSpec& grid)
    : Lattice(joints, grid.cellsPerTurn(joints.size()), grid.origin) {}

Lattice::Lattice(const std::vector<JointSpec>& joints, std::span<const int> n_d, double origin) {
  // The origin is held in radians: its degree value is snapped to 1e-9 deg to undo the
  // conversion's rounding (-180, not -180.00000000000003).
  const double deg = degrees(origin);
  const double snapped = std::round(deg * 1e9) / 1e9;
  origin_deg_ = std::fabs(deg - snapped) < 1e-9 ? snapped : deg;
  axes_.resize(joints.size());
  stride_.assign(joints.size(), 1);
  total_ = 1;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    LatticeAxis& ax = axes_[j];
    ax.n_d = n_d[j];
    const double width = 2.0 * kPi / ax.n_d;
    if (joints[j].continuous) {
      // One whole turn from the first lattice point at or above -pi: n_d cells, whatever the
      // origin (the joint has no limits to trim them).
      ax.k0 = static_cast<int64_t>(std::ceil((-kPi - origin) / width - kLatticeSlack));
      ax.count = ax.n_d;
      ax.wraps = true;
    } else {
      const double k_first = std::ceil((joints[j].lo - origin) / width - kLatticeSlack);
      const double k_end = std::floor((joints[j].hi - origin) / width + kLatticeSlack);
      ax.k0 = static_cast<int64_t>(k_first);
      ax.count = k_end > k_first ? static_cast<int32_t>(k_end - k_first) : 0;
    }
    ax.width = width;
    ax.lo = origin + static_cast<double>(ax.k0) * width;
    total_ *= static_cast<uint64_t>(ax.count);
  }
  for (int j = static_cast<int>(joints.size()) - 2; j >= 0; --j) {
    stride_[j] = stride_[j + 1] * static_cast<uint64_t>(axes_[j + 1].count);
  }
}

CellId Lattice::id(std::span<const int32_t> x) const {
  uint64_t c = 0;
  for (std::size_t j = 0; j < axes_.size(); ++j) c += static_cast<uint64_t>(x[j]) * stride_[j];
  return static_cast<CellId>(c);
}

void Lattice::coords(CellId c, std::span<int32_t> x) const {
  for (std::size_t j = 0; j < axes_.size(); ++j) {
    x[j] = static_cast<int32_t>((c / stride_[j]) % static_cast<uint64_t>(axes_[j].count));
  }
}

CellId Lattice::neighbour(CellId c, int j, int dir) const {
  const int32_t from = coord(c, j);
  const int32_t x = from + dir;
  if (x < 0 || x >= axes_[j].count) {
    if (!crossesSeam(j, from, dir)) return kNoCell;
    // Across the seam: to the other end of the turn.
    const uint64_t span = static_cast<uint64_t>(axes_[j].count - 1) * stride_[j];
    return dir > 0 ? static_cast<CellId>(c - span) : static_cast<CellId>(c + span);
  }
  return dir > 0 ? static_cast<CellId>(c + stride_[j]) : static_cast<CellId>(c - stride_[j]);
}

double Lattice::nearestImage(int j, double x, double ref) const {
  if (!axes_[j].wraps) return x;
  const double turn = 2.0 * kPi;
  return x - turn * std::round((x - ref) / turn);
}

void Lattice::box(CellId c, std::span<Interval> out) const {
  for (std::size_t j = 0; j < axes_.size(); ++j) {
    const LatticeAxis& ax = axes_[j];
    const double k = static_cast<double>(ax.k0 + coord(c, static_cast<int>(j)));
    const double origin = ax.lo - static_cast<double>(ax.k0) * ax.width;
    out[j] = Interval(origin + k * ax.width, origin + (k + 1) * ax.width);
  }
}

void Lattice::centre(CellId c, std::span<double> out) const {
  for (std::size_t j = 0; j < axes_.size(); ++j) {
    const LatticeAxis& ax = axes_[j];
    const double k = static_cast<double>(ax.k0 + coord(c, static_cast<int>(j)));
    const double origin = ax.lo - static_cast<double>(ax.k0) * ax.width;
    out[j] = origin + (k + 0.5) * ax.width;
  }
}

void Lattice::centreDeg(CellId c, std::span<double> out) const {
  for (std::size_t j = 0; j < axes_.size(); ++j) {
    const double k = static_cast<double>(axes_[j].k0 + coord(c, static_cast<int>(j)));
    const double n = axes_[j].n_d;
    out[j] = (origin_deg_ * n + (2 * k + 1) * 180.0) / n;
  }
}

double Lattice::planeDeg(int j, int64_t k) const {
  const double n = axes_[j].n_d;
  return (origin_deg_ * n + static_cast<double>(k) * 360.0) / n;
}

CellId Lattice::containing(std::span<const double> q) const {
  if (total_ == 0) return kNoCell;
  uint64_t c = 0;
  for (std::size_t j = 0; j < axes_.size(); ++j) {
    const LatticeAxis& ax = axes_[j];
    double u = (q[j] - ax.lo) / ax.width;
    if (ax.wraps && std::isfinite(u)) u -= ax.count * std::floor(u / ax.count);
    if (!(u >= 0) || u > ax.count) return kNoCell;  // also rejects NaN
    int32_t x = static_cast<int32_t>(std::floor(u));
    if (x == ax.count) x = ax.count - 1;  // the top face belongs to the last cell
    c += static_cast<uint64_t>(x) * stride_[j];
  }
  return static_cast<CellId>(c);
}

const char* statusName(CellStatus s) {
  switch (s) {
    case CellStatus::kOutside:
      return "outside";
    case CellStatus::kInside:
      return "inside";
    case CellStatus::kUnknown:
      return "unknown";
    case CellStatus::kMixed:
      return "mixed";
  }
  return "?";
}

}  // namespace lc::runtime
