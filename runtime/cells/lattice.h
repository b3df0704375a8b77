#pragma once
// The lattice of cells over joint space (docs/semantics.md 3, paper 4.1). On task joint j the
// lattice points are origin + k*w_j, w_j = 2*pi/n_d_j, k any integer (n_d_j = n_d on every joint
// unless the spec gives one per joint, `grid { n_d = [..] }`); a cell is a product of lattice
// intervals and exists only if it lies entirely inside the joint limits. The cells in the
// limits therefore form a box of counts[0] x ... x counts[n-1] cells; a cell's id is its
// mixed-radix index with joint 1 most significant (the last joint varies fastest).
//
// A continuous joint (JointSpec::continuous) has no limits: its axis holds the n_d_j cells of one
// turn starting at the first lattice point at or above -pi, and it wraps: the last cell and the
// first are face neighbours (docs/semantics.md 3, "full turns"), and a point is reduced modulo
// the turn before it is located.

#include <cstdint>
#include <span>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/eval/interval.h"

namespace lc::runtime {

using CellId = uint32_t;
inline constexpr CellId kNoCell = 0xffffffffu;

struct LatticeAxis {
  int64_t k0 = 0;      ///< lattice index of the lowest cell in the limits
  int32_t n_d = 0;     ///< cells per 360 deg along this joint
  int32_t count = 0;   ///< cells along this joint (0 if the limits hold no whole cell)
  double lo = 0;       ///< lower edge of the lowest cell, radians = origin + k0 * width
  double width = 0;    ///< radians = 2 pi / n_d
  bool wraps = false;  ///< a continuous joint: cell count-1 and cell 0 are face neighbours
};

class Lattice {
 public:
  Lattice() = default;
  /// Lattice of the spec's joints for n_d cells per 360 deg on every joint with the given origin
  /// (radians).
  Lattice(const std::vector<JointSpec>& joints, int n_d, double origin);
  /// The same with n_d[j] cells per 360 deg on joint j (one value per joint, each >= 1).
  Lattice(const std::vector<JointSpec>& joints, std::span<const int> n_d, double origin);
  /// The spec's lattice: its joints, grid.n_d (or grid.n_d_joints) and grid.origin.
  Lattice(const std::vector<JointSpec>& joints, const GridSpec& grid);

  int dims() const { return static_cast<int>(axes_.size()); }
  const LatticeAxis& axis(int j) const { return axes_[j]; }
  /// Total number of cells in the limits (may exceed 2^32: check with cellCount64 first).
  uint64_t cellCount64() const { return total_; }
  CellId cellCount() const { return static_cast<CellId>(total_); }

  CellId id(std::span<const int32_t> x) const;
  void coords(CellId c, std::span<int32_t> x) const;
  int32_t coord(CellId c, int j) const {
    return static_cast<int32_t>((c / stride_[j]) % axes_[j].count);
  }
  uint64_t stride(int j) const { return stride_[j]; }
  /// Face neighbour along joint j in direction dir (-1 or +1), or kNoCell at the border. On a
  /// wrapping axis there is no border (with 2 cells both directions give the other cell; a
  /// single cell has no neighbour).
  CellId neighbour(CellId c, int j, int dir) const;
  /// Whether the step from coordinate x along joint j in direction dir crosses the seam of a
  /// wrapping axis (from the last cell to the first or back).
  bool crossesSeam(int j, int32_t x, int dir) const {
    const LatticeAxis& ax = axes_[j];
    return ax.wraps && ax.count > 1 && (dir > 0 ? x == ax.count - 1 : x == 0);
  }
  /// x moved by whole turns to lie within half a turn of ref on a wrapping axis (so that
  /// x - ref is the signed shortest way round); x itself on any other axis.
  double nearestImage(int j, double x, double ref) const;
  /// The cell as a box of intervals (radians) and its centre.
  void box(CellId c, std::span<Interval> out) const;
  void centre(CellId c, std::span<double> out) const;
  /// The centre in degrees, computed from the lattice index so that round values stay round:
  /// (origin_deg * n_d_j + (2k + 1) * 180) / n_d_j with one rounding (k the absolute index),
  /// e.g. 165, not 164.99999999999997 (for reports; the runtime works in radians).
  void centreDeg(CellId c, std::span<double> out) const;
  /// The lattice plane origin + k * 360deg / n_d_j of joint j in degrees, rounded the same way.
  double planeDeg(int j, int64_t k) const;
  /// The lattice origin in degrees (snapped to a multiple of 1e-9 deg when within 1e-9 of it,
  /// so that -pi gives -180).
  double originDeg() const { return origin_deg_; }
  /// The cell containing q (radians), or kNoCell when q lies in no cell (outside every cell in
  /// the limits). Points on a shared face go to the cell above. On a wrapping axis q is first
  /// reduced modulo the turn (2 pi), so every finite value lies in a cell.
  CellId containing(std::span<const double> q) const;

 private:
  std::vector<LatticeAxis> axes_;
  std::vector<uint64_t> stride_;
  uint64_t total_ = 0;
  double origin_deg_ = 0;
};

}  // namespace lc::runtime
