#pragma once
// A per-thread memo of a pure function's values at exact points: neighbouring lattice cells
// share their corners (a corner of a 5-joint cell belongs to 32 cells), so a thread that bounds
// the cells of a chunk one after another evaluates each lattice vertex about once instead of 32
// times. Keys are the points' exact bit patterns, so a hit returns exactly the value a new
// evaluation would: the cache never changes a result, only how often the function runs (which
// is why an entry may be overwritten at any moment).
//
// An entry holds `width` values: the value alone (the samples' util), or the value and the
// gradient (the local runs' evaluations: runs from different starts of a cell, and of
// neighbouring cells, often end at the same corner or face point and evaluate it again).
//
// Direct-mapped and small (4096 entries, ~190 KiB for 5 variables and one value): it stays in
// the core's L2 cache. A bigger table with probing kept more vertices but cost as much per
// lookup (a miss to memory) as the evaluation it saved.

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace lc::runtime {

class PointCache {
 public:
  static constexpr std::size_t kMaxDims = 8;  ///< points of more variables are not cached

  /// Points of `dims` variables (cacheable(dims)), `width` values per point; `entries`
  /// rounded up to a power of two.
  explicit PointCache(std::size_t dims, std::size_t entries = 4096, std::size_t width = 1)
      : dims_(dims), width_(width) {
    std::size_t c = 16;
    while (c < entries) c *= 2;
    keys_.assign(c * dims_, 0);
    values_.assign(c * width_, 0.0);
    used_.assign(c, 0);
  }

  static bool cacheable(std::size_t dims) { return dims >= 1 && dims <= kMaxDims; }
  std::size_t dims() const { return dims_; }
  std::size_t width() const { return width_; }

  /// The `width` values stored at x (x.size() == dims), or nullptr.
  const double* find(std::span<const double> x) const {
    const std::size_t i = index(x);
    if (!used_[i]) return nullptr;
    const uint64_t* k = keys_.data() + i * dims_;
    for (std::size_t j = 0; j < dims_; ++j) {
      if (k[j] != std::bit_cast<uint64_t>(x[j])) return nullptr;
    }
    return &values_[i * width_];
  }

  /// Stores `width` values at x, replacing whatever point shared its entry.
  void insert(std::span<const double> x, std::span<const double> values) {
    const std::size_t i = index(x);
    uint64_t* k = keys_.data() + i * dims_;
    for (std::size_t j = 0; j < dims_; ++j) k[j] = std::bit_cast<uint64_t>(x[j]);
    for (std::size_t j = 0; j < width_; ++j) values_[i * width_ + j] = values[j];
    used_[i] = 1;
  }
  void insert(std::span<const double> x, double value) {
    insert(x, std::span<const double>(&value, 1));
  }

 private:
  std::size_t index(std::span<const double> x) const {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::size_t j = 0; j < dims_; ++j) {
      h = (h ^ std::bit_cast<uint64_t>(x[j])) * 0xbf58476d1ce4e5b9ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h) & (used_.size() - 1);
  }

  std::size_t dims_, width_;
  std::vector<uint64_t> keys_;
  std::vector<double> values_;
  std::vector<uint8_t> used_;
};

}  // namespace lc::runtime
