#pragma once
// The lattice of cells over joint space (docs/semantics.md 3, paper 4.1). On every task joint the
// lattice points are origin + k*w, w = 2*pi/n_d, k any integer; a cell is a product of lattice
// intervals and exists only if it lies entirely inside the joint limits. The cells in the
// limits therefore form a box of counts[0] x ... x counts[n-1] cells; a cell's id is its
// mixed-radix index with joint 1 most significant (the last joint varies fastest).

#include <cstdint>
#include <span>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/eval/interval.h"

namespace lc::runtime {

using CellId = uint32_t;
inline constexpr CellId kNoCell = 0xffffffffu;

struct LatticeAxis {
  int64_t k0 = 0;     ///< lattice index of the lowest cell in the limits
  int32_t count = 0;  ///< cells along this joint (0 if the limits hold no whole cell)
  double lo = 0;      ///< lower edge of the lowest cell, radians = origin + k0 * width
  double width = 0;   ///< radians
};

class Lattice {
 public:
  Lattice() = default;
  /// Lattice of the spec's joints for n_d cells per 360 deg with the given origin (radians).
  Lattice(const std::vector<JointSpec>& joints, int n_d, double origin);

  int dims() const { return static_cast<int>(axes_.size()); }
  const LatticeAxis& axis(int j) const { return axes_[j]; }
  /// Total number of cells in the limits (may exceed 2^32: check with cellCount64 first).
  uint64_t cellCount64() const { return total_; }
  CellId cellCount() const { return static_cast<CellId>(total_); }

  CellId id(std::span<const int32_t> x) const;
  void coords(CellId c, std::span<int32_t> x) const;
  int32_t coord(CellId c, int j) const { return static_cast<int32_t>((c / stride_[j]) % axes_[j].count); }
  uint64_t stride(int j) const { return stride_[j]; }
  /// Face neighbour along joint j in direction dir (-1 or +1), or kNoCell at the border.
  CellId neighbour(CellId c, int j, int dir) const;
  /// The cell as a box of intervals (radians) and its centre.
  void box(CellId c, std::span<Interval> out) const;
  void centre(CellId c, std::span<double> out) const;
  /// The centre in degrees, computed from the lattice index so that round values stay round:
  /// (origin_deg * n_d + (2k + 1) * 180) / n_d with one rounding (k the absolute index), e.g.
  /// 165, not 164.99999999999997 (for reports; the runtime works in radians).
  void centreDeg(CellId c, std::span<double> out) const;
  /// The lattice plane origin + k * 360deg / n_d in degrees, rounded the same way.
  double planeDeg(int64_t k) const;
  /// The lattice origin in degrees (snapped to a multiple of 1e-9 deg when within 1e-9 of it,
  /// so that -pi gives -180).
  double originDeg() const { return origin_deg_; }
  /// The cell containing q (radians), or kNoCell when q lies in no cell (outside every cell in
  /// the limits). Points on a shared face go to the cell above.
  CellId containing(std::span<const double> q) const;

 private:
  std::vector<LatticeAxis> axes_;
  std::vector<uint64_t> stride_;
  uint64_t total_ = 0;
  int n_d_ = 0;
  double origin_deg_ = 0;
};

}  // namespace lc::runtime
