#pragma once
// Sound interval arithmetic with outward rounding: every operation returns an interval that
// contains the exact result of the operation over every point of its arguments. Bounds are
// widened by one ulp (nextDown / nextUp) after each rounded operation; transcendental functions
// by more, see interval.cc. Empty intervals are not represented: a domain violation
// (sqrt of an interval with negative part, log of one touching 0, division by an interval
// containing 0) is reported through `Interval::domain_error` semantics of the evaluator.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>

namespace lc::runtime {

/// Largest double strictly below x (x itself for -inf); NaN becomes -inf (a sound lower bound).
/// Bit arithmetic: the same result as std::nextafter(x, -inf) for every non-NaN x, without
/// the libm call.
inline double nextDown(double x) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(x > -kInf)) return x == x ? x : -kInf;
  if (x == 0) return -std::numeric_limits<double>::denorm_min();
  auto bits = std::bit_cast<uint64_t>(x);
  bits = x > 0 ? bits - 1 : bits + 1;
  return std::bit_cast<double>(bits);
}
inline double nextUp(double x) { return -nextDown(-x); }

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

// The four basic operations are inline: they are the bulk of every interval and affine sweep.
inline bool isNaN(Interval a) { return a.lo != a.lo || a.hi != a.hi; }
inline bool isZero(Interval a) { return a.lo == 0 && a.hi == 0; }

/// Outward rounding of a sum's bounds. Sums and differences of doubles are exact when the
/// result is tiny (gradual underflow), so a rounded bound >= 0 means the exact one is >= 0:
/// lo stays at 0 rather than one ulp below (sqrt(x^2 + y^2) is then no domain error), and
/// likewise hi <= 0.
inline Interval roundSum(double lo, double hi) {
  const double l = nextDown(lo), h = nextUp(hi);
  return {lo >= 0 ? std::max(l, 0.0) : l, hi <= 0 ? std::min(h, 0.0) : h};
}

// Adding or multiplying by an exact zero is exact: no widening, so that zero adjoints and the
// partials of untaken branches stay exactly zero in the interval reverse sweep.
inline Interval operator+(Interval a, Interval b) {
  if (isZero(b)) return a;
  if (isZero(a)) return b;
  return roundSum(a.lo + b.lo, a.hi + b.hi);
}

inline Interval operator-(Interval a, Interval b) {
  if (isZero(b)) return a;
  return roundSum(a.lo - b.hi, a.hi - b.lo);
}

inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }

inline Interval operator*(Interval a, Interval b) {
  if (isZero(a) || isZero(b)) return {0, 0};  // also 0 * entire: the variable does not vary
  if (isNaN(a) || isNaN(b)) return Interval::entire();
  // 0 * inf counts as 0: the infinite bound stands for arbitrarily large finite values.
  auto m = [](double x, double y) { return (x == 0 || y == 0) ? 0.0 : x * y; };
  const double p1 = m(a.lo, b.lo), p2 = m(a.lo, b.hi), p3 = m(a.hi, b.lo), p4 = m(a.hi, b.hi);
  double lo = nextDown(std::min(std::min(p1, p2), std::min(p3, p4)));
  double hi = nextUp(std::max(std::max(p1, p2), std::max(p3, p4)));
  // Products of operands of one sign are >= 0 (of opposite signs <= 0) whatever the rounding.
  const bool a_pos = a.lo >= 0, a_neg = a.hi <= 0, b_pos = b.lo >= 0, b_neg = b.hi <= 0;
  if ((a_pos && b_pos) || (a_neg && b_neg)) lo = std::max(lo, 0.0);
  if ((a_pos && b_neg) || (a_neg && b_pos)) hi = std::min(hi, 0.0);
  return {lo, hi};
}

/// Division; if b contains 0 the result is entire() (caller checks the domain separately).
Interval operator/(Interval a, Interval b);
Interval sqr(Interval a);
Interval powInt(Interval a, int n);
Interval pow(Interval a, Interval b);  ///< for a.lo > 0
Interval sqrt(Interval a);             ///< of a clipped to [0, inf)
Interval exp(Interval a);
Interval log(Interval a);  ///< of a clipped to (0, inf)
Interval sin(Interval a);
Interval cos(Interval a);
Interval tan(Interval a);   ///< entire() if a crosses a pole
Interval asin(Interval a);  ///< of a clipped to [-1, 1]
Interval acos(Interval a);  ///< of a clipped to [-1, 1]
Interval atan(Interval a);
Interval atan2(Interval y, Interval x);
Interval abs(Interval a);
Interval min(Interval a, Interval b);
Interval max(Interval a, Interval b);
Interval hull(Interval a, Interval b);

}  // namespace lc::runtime
