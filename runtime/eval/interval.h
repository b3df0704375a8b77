#pragma once
// Sound interval arithmetic with outward rounding: every operation returns an interval that
// contains the exact result of the operation over every point of its arguments. Bounds are
// widened by one ulp (std::nextafter) after each rounded operation; transcendental functions
// by more, see interval.cc. Empty intervals are not represented: a domain violation
// (sqrt of an interval with negative part, log of one touching 0, division by an interval
// containing 0) is reported through `Interval::domain_error` semantics of the evaluator.

#include <limits>

namespace lc::runtime {

struct Interval {
  double lo = 0;
  double hi = 0;

  constexpr Interval() = default;
  constexpr Interval(double v) : lo(v), hi(v) {}  // NOLINT: points convert implicitly
  constexpr Interval(double l, double h) : lo(l), hi(h) {}

  double mid() const { return 0.5 * lo + 0.5 * hi; }
  double width() const { return hi - lo; }
  bool contains(double v) const { return lo <= v && v <= hi; }
  static Interval entire() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
};

Interval operator+(Interval a, Interval b);
Interval operator-(Interval a, Interval b);
Interval operator-(Interval a);
Interval operator*(Interval a, Interval b);
/// Division; if b contains 0 the result is entire() (caller checks the domain separately).
Interval operator/(Interval a, Interval b);
Interval sqr(Interval a);
Interval powInt(Interval a, int n);
Interval pow(Interval a, Interval b);   ///< for a.lo > 0
Interval sqrt(Interval a);              ///< of a clipped to [0, inf)
Interval exp(Interval a);
Interval log(Interval a);               ///< of a clipped to (0, inf)
Interval sin(Interval a);
Interval cos(Interval a);
Interval tan(Interval a);               ///< entire() if a crosses a pole
Interval asin(Interval a);              ///< of a clipped to [-1, 1]
Interval acos(Interval a);              ///< of a clipped to [-1, 1]
Interval atan(Interval a);
Interval atan2(Interval y, Interval x);
Interval abs(Interval a);
Interval min(Interval a, Interval b);
Interval max(Interval a, Interval b);
Interval hull(Interval a, Interval b);

}  // namespace lc::runtime
