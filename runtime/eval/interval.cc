// Sound interval arithmetic. Round-to-nearest results are pushed outwards by one ulp (basic
// operations are correctly rounded in IEEE 754, so one ulp encloses the exact result), and by
// kLibmUlps ulps for libm functions, which glibc does not round correctly (its documented
// errors are <= 2 ulp on x86-64 for the functions used here). Results of bounded functions are
// clamped to sound outer bounds of their ranges (e.g. sin to [-1, 1], atan to +-pi/2 rounded up).

#include "runtime/eval/interval.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "runtime/eval/sincos_memo.h"

namespace lc::runtime {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kLibmUlps = 4;

inline double libmDown(double x) {
  for (int i = 0; i < kLibmUlps; ++i) x = nextDown(x);
  return x;
}
inline double libmUp(double x) {
  for (int i = 0; i < kLibmUlps; ++i) x = nextUp(x);
  return x;
}

// The double constants are the nearest doubles to pi and pi/2; both lie below the true value,
// so one step up gives sound upper bounds of the ranges of atan, asin, acos and atan2.
const double kPiUp = nextUp(M_PI);
const double kHalfPiUp = nextUp(M_PI_2);
constexpr double kTwoPi = 2 * M_PI;

/// True if some phase + k * period (k integer) may lie in [lo, hi]. Conservative: the quotient
/// is computed with rounding errors, so a slack is added; a false positive only widens a result.
bool mayContainPhase(double lo, double hi, double phase, double period) {
  const double tl = (lo - phase) / period;
  const double th = (hi - phase) / period;
  const double slack = (std::fabs(tl) + std::fabs(th) + 1.0) * 1e-14;
  return std::ceil(tl - slack) <= std::floor(th + slack);
}

/// [lo, hi]^n for 0 <= lo <= hi by binary exponentiation, in the same multiplication order as
/// powIntValue (ir/scalar_ops.h), each product rounded outwards.
Interval powNonneg(double lo, double hi, uint64_t n) {
  double rlo = 1, rhi = 1, blo = lo, bhi = hi;
  bool first = true;
  while (n != 0) {
    if (n & 1u) {
      rlo = first ? blo : std::max(0.0, nextDown(rlo * blo));
      rhi = first ? bhi : nextUp(rhi * bhi);
      first = false;
    }
    n >>= 1;
    if (n != 0) {
      blo = std::max(0.0, nextDown(blo * blo));
      bhi = nextUp(bhi * bhi);
    }
  }
  return {rlo, rhi};
}

/// Interval of |x| over a.
Interval absRange(Interval a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return {-a.hi, -a.lo};
  return {0.0, std::max(-a.lo, a.hi)};
}

/// Enclosure of a 2pi-periodic function with a maximum at phase_max and a minimum at phase_min.
/// (A template rather than a function pointer: the libm call is direct, and sin/cos of the
/// interval are among the hottest calls of a certificate.)
template <typename F>
Interval periodicRange(Interval a, F f, double phase_max, double phase_min) {
  if (isNaN(a) || !(a.lo > -kInf) || !(a.hi < kInf) || a.hi - a.lo >= kTwoPi) return {-1, 1};
  const double flo = f(a.lo), fhi = f(a.hi);
  double lo = libmDown(std::min(flo, fhi));
  double hi = libmUp(std::max(flo, fhi));
  if (mayContainPhase(a.lo, a.hi, phase_max, kTwoPi)) hi = 1;
  if (mayContainPhase(a.lo, a.hi, phase_min, kTwoPi)) lo = -1;
  return {std::max(lo, -1.0), std::min(hi, 1.0)};
}

// The endpoints of the boxes a decomposition encloses repeat along the lattice: libm's values
// come from a per-thread memo (the same bits, runtime/eval/sincos_memo.h).
struct SinFn {
  double operator()(double x) const { return memoSin(x); }
};
struct CosFn {
  double operator()(double x) const { return memoCos(x); }
};

}  // namespace

Interval operator/(Interval a, Interval b) {
  if (isNaN(a) || isNaN(b) || (b.lo <= 0 && b.hi >= 0)) return Interval::entire();
  const double q1 = a.lo / b.lo, q2 = a.lo / b.hi, q3 = a.hi / b.lo, q4 = a.hi / b.hi;
  if (q1 != q1 || q2 != q2 || q3 != q3 || q4 != q4) return Interval::entire();  // inf / inf
  return {nextDown(std::min(std::min(q1, q2), std::min(q3, q4))),
          nextUp(std::max(std::max(q1, q2), std::max(q3, q4)))};
}

Interval sqr(Interval a) {
  if (isNaN(a)) return {0, kInf};
  const Interval m = absRange(a);
  return {std::max(0.0, nextDown(m.lo * m.lo)), nextUp(m.hi * m.hi)};
}

Interval powInt(Interval a, int n) {
  if (n == 0) return {1, 1};
  if (isNaN(a)) return Interval::entire();
  const int64_t n64 = n;
  const uint64_t k = static_cast<uint64_t>(n64 < 0 ? -n64 : n64);
  Interval p;
  if (k % 2 == 0) {
    const Interval m = absRange(a);
    p = powNonneg(m.lo, m.hi, k);
  } else if (a.lo >= 0) {
    p = powNonneg(a.lo, a.hi, k);
  } else if (a.hi <= 0) {
    p = -powNonneg(-a.hi, -a.lo, k);
  } else {
    p = {-powNonneg(0, -a.lo, k).hi, powNonneg(0, a.hi, k).hi};
  }
  if (n > 0) return p;
  if (p.lo > 0 || p.hi < 0) return Interval(1.0) / p;
  if (k % 2 == 0 && p.hi > 0) return {std::max(0.0, nextDown(1.0 / p.hi)), kInf};
  return Interval::entire();
}

Interval pow(Interval a, Interval b) {
  if (isNaN(a) || isNaN(b) || a.hi < 0) return Interval::entire();
  // x^y is monotone in x for fixed y and in y for fixed x, so the extremes over the box are at
  // its corners (with 0^y, y < 0, = inf standing for the unbounded limit).
  const double al = std::max(a.lo, 0.0);
  const double c[4] = {std::pow(al, b.lo), std::pow(al, b.hi), std::pow(a.hi, b.lo),
                       std::pow(a.hi, b.hi)};
  double lo = c[0], hi = c[0];
  for (double v : c) {
    if (v != v) return {0, kInf};
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {std::max(0.0, libmDown(lo)), libmUp(hi)};
}

Interval sqrt(Interval a) {
  if (isNaN(a) || a.hi < 0) return Interval::entire();
  const double l = std::max(a.lo, 0.0);
  return {std::max(0.0, nextDown(std::sqrt(l))), nextUp(std::sqrt(a.hi))};
}

Interval exp(Interval a) {
  if (isNaN(a)) return {0, kInf};
  return {std::max(0.0, libmDown(std::exp(a.lo))), libmUp(std::exp(a.hi))};
}

Interval log(Interval a) {
  if (isNaN(a) || a.hi <= 0) return Interval::entire();
  const double lo = a.lo <= 0 ? -kInf : libmDown(std::log(a.lo));
  return {lo, libmUp(std::log(a.hi))};
}

Interval sin(Interval a) { return periodicRange(a, SinFn{}, M_PI_2, -M_PI_2); }

Interval cos(Interval a) { return periodicRange(a, CosFn{}, 0.0, M_PI); }

Interval tan(Interval a) {
  if (isNaN(a) || !(a.lo > -kInf) || !(a.hi < kInf) || a.hi - a.lo >= M_PI) {
    return Interval::entire();
  }
  if (mayContainPhase(a.lo, a.hi, M_PI_2, M_PI)) return Interval::entire();
  return {libmDown(std::tan(a.lo)), libmUp(std::tan(a.hi))};  // increasing between poles
}

Interval asin(Interval a) {
  if (isNaN(a) || a.lo > 1 || a.hi < -1) return Interval::entire();
  const double l = std::max(a.lo, -1.0), h = std::min(a.hi, 1.0);
  return {std::max(-kHalfPiUp, libmDown(std::asin(l))), std::min(kHalfPiUp, libmUp(std::asin(h)))};
}

Interval acos(Interval a) {
  if (isNaN(a) || a.lo > 1 || a.hi < -1) return Interval::entire();
  const double l = std::max(a.lo, -1.0), h = std::min(a.hi, 1.0);
  return {std::max(0.0, libmDown(std::acos(h))), std::min(kPiUp, libmUp(std::acos(l)))};
}

Interval atan(Interval a) {
  if (isNaN(a)) return {-kHalfPiUp, kHalfPiUp};
  return {std::max(-kHalfPiUp, libmDown(std::atan(a.lo))),
          std::min(kHalfPiUp, libmUp(std::atan(a.hi)))};
}

Interval atan2(Interval y, Interval x) {
  const Interval full{-kPiUp, kPiUp};
  if (isNaN(x) || isNaN(y)) return full;
  // Boxes containing the origin, or touching or crossing the branch cut on the negative x
  // axis (where atan2 jumps from pi to -pi, and -0.0 gives -pi), get the whole range.
  const bool y_has_zero = y.lo <= 0 && y.hi >= 0;
  if (y_has_zero && x.lo <= 0) return full;
  // Elsewhere atan2 is continuous on the box and the box subtends less than pi seen from the
  // origin, so the extreme angles are at corners.
  const double c[4] = {std::atan2(y.lo, x.lo), std::atan2(y.lo, x.hi), std::atan2(y.hi, x.lo),
                       std::atan2(y.hi, x.hi)};
  double lo = c[0], hi = c[0];
  for (double v : c) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {std::max(-kPiUp, libmDown(lo)), std::min(kPiUp, libmUp(hi))};
}

Interval abs(Interval a) {
  if (isNaN(a)) return {0, kInf};
  return absRange(a);
}

Interval min(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }

Interval max(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }

Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

}  // namespace lc::runtime
