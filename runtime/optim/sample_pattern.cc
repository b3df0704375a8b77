#include "runtime/optim/sample_pattern.h"

#include <algorithm>

namespace lc::runtime {

namespace {

constexpr int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29,  31,  37,  41,  43,  47,  53,
                           59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};

double radicalInverse(uint64_t k, int base) {
  double inv = 1.0 / base, f = inv, r = 0;
  while (k > 0) {
    r += f * static_cast<double>(k % static_cast<uint64_t>(base));
    k /= static_cast<uint64_t>(base);
    f *= inv;
  }
  return r;
}

uint64_t splitMix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

SamplePattern::SamplePattern(int n, int corners, int interior) : n_(n) {
  points_.assign(static_cast<std::size_t>(n), 0.5);  // the centre
  // Corners as bit masks: all of them for small n, else all-low, all-high and a fixed
  // pseudo-random subset (bit j of mask = side of variable j).
  std::vector<std::vector<bool>> masks;
  if (n < 20 && (1 << n) <= corners) {
    for (int m = 0; m < (1 << n); ++m) {
      std::vector<bool> bits(n);
      for (int j = 0; j < n; ++j) bits[j] = ((m >> j) & 1) != 0;
      masks.push_back(bits);
    }
  } else if (corners > 0) {
    masks.push_back(std::vector<bool>(n, false));
    if (corners > 1) masks.push_back(std::vector<bool>(n, true));
    for (uint64_t k = 1; static_cast<int>(masks.size()) < corners && k < 1000; ++k) {
      std::vector<bool> bits(n);
      for (int j = 0; j < n; ++j) bits[j] = ((splitMix(k * 131 + j / 64) >> (j % 64)) & 1) != 0;
      if (std::find(masks.begin(), masks.end(), bits) == masks.end()) masks.push_back(bits);
    }
  }
  corners_ = static_cast<int>(masks.size());
  count_ = 1 + corners_ + interior;
  for (const auto& bits : masks) {
    for (int j = 0; j < n; ++j) points_.push_back(bits[j] ? 1.0 : 0.0);
  }
  for (int k = 1; k <= interior; ++k) {
    for (int j = 0; j < n; ++j) {
      const int base = kPrimes[j % 32];
      // Dimensions past the prime table reuse a base with a shifted index.
      points_.push_back(radicalInverse(static_cast<uint64_t>(k + 7 * (j / 32)), base));
    }
  }
}

void SamplePattern::point(int s, std::span<const Interval> box, std::span<double> x) const {
  const double* u = points_.data() + static_cast<std::size_t>(s) * n_;
  for (int j = 0; j < n_; ++j) {
    // Corners map exactly onto the box's bounds.
    x[j] = u[j] == 0.0 ? box[j].lo : u[j] == 1.0 ? box[j].hi : box[j].lo + u[j] * box[j].width();
  }
}

}  // namespace lc::runtime
