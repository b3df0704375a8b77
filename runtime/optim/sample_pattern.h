#pragma once
// A fixed set of sample points of a box, in relative coordinates, the same for every box:
// the centre, a fixed subset of the corners and a few interior points of a Halton sequence.
// Deterministic, so verdicts depend only on the box (determinism for any --threads).

#include <cstdint>
#include <span>
#include <vector>

#include "runtime/eval/interval.h"

namespace lc::runtime {

class SamplePattern {
 public:
  SamplePattern() = default;
  /// n variables; at most `corners` corners (all 2^n when that is fewer) and `interior`
  /// Halton points.
  SamplePattern(int n, int corners, int interior);

  int size() const { return count_; }
  /// Whether sample s is a corner of the box (its coordinates are the box's exact bounds).
  bool isCorner(int s) const { return s >= 1 && s <= corners_; }
  /// Point s of the box (s = 0 is the centre) written to x.
  void point(int s, std::span<const Interval> box, std::span<double> x) const;

 private:
  int n_ = 0;
  int count_ = 0;
  int corners_ = 0;
  std::vector<double> points_;  ///< size() * n relative coordinates in [0, 1]
};

}  // namespace lc::runtime
