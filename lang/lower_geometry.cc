// Link geometry: segment_distance(a, b, p) and segments_distance(a, b, c, d), lowered into
// the tape's existing scalar ops (+ - * / sqr sqrt min max). No new op, so the interval and
// affine enclosures, the derivatives and the double evaluators are those of the ops, sound by
// construction; what this file has to get right is that the expression equals the distance.
//
// Point to segment. With d = b - a, w = p - a, the closest point of the segment is
// a + t d with t = clamp(w.d / d.d, 0, 1) (the projection onto the line, clamped: the squared
// distance |w - t d|^2 is a convex parabola in t). Written as
//   t = clamp01( min(max(w.d, 0), d.d) / max(d.d, kEps2) )
// which is the same t whenever d.d >= kEps2 (the inner clamp is w.d clamped to [0, d.d]), and
// never divides by zero: a degenerate segment (d.d = 0 exactly, a == b) gives t = 0 and the
// distance |p - a|. For 0 < d.d < kEps2 (a segment shorter than 1e-6 mm) t is still in [0, 1],
// so the value is the distance to a point of the segment: at most |d| < 1e-6 mm above the true
// distance, never below it. The outer clamp01 is a no-op on doubles; on intervals it keeps t's
// enclosure inside [0, 1] when the enclosure of d.d reaches below 0 (dependency).
//
// Segment to segment. f(s, t) = |P(s) - Q(t)|^2 with P(s) = a + s u, Q(t) = c + t v (u = b - a,
// v = d - c) is a convex quadratic on the square [0, 1]^2, and the distance is the square root
// of its minimum there. The minimum lies either on the square's boundary or at an interior
// stationary point. The boundary is four edges; on the edge s = 0, min_t f = segment_distance(
// c, d, a)^2, and likewise for s = 1 (point b), t = 0 (point c against a-b), t = 1 (point d).
// An interior stationary point solves grad f = 0:
//   A s - B t = -D,  B s - C t = -E,   A = u.u, B = u.v, C = v.v, D = u.w0, E = v.w0, w0 = a - c
// so s* = (B E - C D) / den, t* = (A E - B D) / den with den = A C - B^2 >= 0 (Cauchy-Schwarz).
// We take the candidate pair at s = clamp01(s*), t = clamp01(t*) (each written with the guarded
// division above, kEps4 for den). Then
//   value = min(|P(s) - Q(t)|, four point-to-segment distances)
// is the distance: every term is the distance between two points of the segments or the
// minimum over an edge, so none is below the true minimum; and one of them attains it: if the
// minimum is interior and den >= kEps4, (s*, t*) is that stationary point, inside [0, 1]^2, and
// the clamps change nothing; otherwise the minimum is on an edge. Parallel segments (den = 0):
// f is constant along the direction of its stationary line, so a minimiser inside the square
// can be slid to the boundary at the same value and the edges attain it. Nearly parallel
// (0 < den < kEps4): moving the minimiser to the boundary along the Hessian's soft eigenvector
// (eigenvalue den / lambda_max <= 2 den / (A + C), at most sqrt(2) in parameter space) raises f
// by at most 4 den / (A + C), and moves each point by at most its segment's length, so the
// value exceeds the distance by at most min(2 sqrt(kEps4 / (A + C)), sqrt(2 (A + C))) < 2e-6 mm.
// Degenerate segments (u = 0 and/or v = 0) give den = 0 and fall to the point-to-segment terms.
//
// Where the distance is 0 the square root has no derivative (as norm(v) at v = 0), and min,
// max have kinks where their arguments tie; elsewhere the gradient is the expression's.

#include <array>

#include "lang/builtins.h"
#include "lang/lowerer.h"

namespace lc::lang {

using runtime::Op;

namespace {

/// mm^2: a point-to-segment segment with |b - a|^2 below this is treated as (nearly) a point.
constexpr double kEps2 = 1e-12;
/// mm^4: the guard on den = |u|^2 |v|^2 - (u.v)^2 of segments_distance.
constexpr double kEps4 = 1e-24;

using Vec3 = std::array<Elem, 3>;

/// Scalar arithmetic on Elems for the geometry formulas. Units are checked once, on the
/// arguments (lengths); the intermediate products are plain numbers, distances lengths.
class GeometryOps {
 public:
  GeometryOps(ValueOps& ops, Site s) : ops_(ops), s_(s) {}

  Elem constant(double v) { return ops_.constant(v, Dim::kScalar); }
  Elem add(Elem a, Elem b) { return ops_.binary(Op::kAdd, a, b, Dim::kScalar, s_); }
  Elem sub(Elem a, Elem b) { return ops_.binary(Op::kSub, a, b, Dim::kScalar, s_); }
  Elem mul(Elem a, Elem b) { return ops_.binary(Op::kMul, a, b, Dim::kScalar, s_); }
  Elem div(Elem a, Elem b) { return ops_.binary(Op::kDiv, a, b, Dim::kScalar, s_); }
  Elem min(Elem a, Elem b) { return ops_.binary(Op::kMin, a, b, Dim::kScalar, s_); }
  Elem max(Elem a, Elem b) { return ops_.binary(Op::kMax, a, b, Dim::kScalar, s_); }
  Elem clamp01(Elem x) { return min(max(x, constant(0)), constant(1)); }

  Vec3 sub(const Vec3& a, const Vec3& b) {
    return {sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2])};
  }
  /// a + k * v
  Vec3 axpy(const Vec3& a, Elem k, const Vec3& v) {
    return {add(a[0], mul(k, v[0])), add(a[1], mul(k, v[1])), add(a[2], mul(k, v[2]))};
  }
  Elem dot(const Vec3& a, const Vec3& b) {
    return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]));
  }
  /// |v|, a length.
  Elem length(const Vec3& v) {
    Elem sum = ops_.unary(Op::kSqr, v[0], Dim::kScalar, s_);
    for (int i = 1; i < 3; ++i) sum = add(sum, ops_.unary(Op::kSqr, v[i], Dim::kScalar, s_));
    return ops_.unary(Op::kSqrt, sum, Dim::kLength, s_);
  }
  /// num / den clamped to [0, 1], for den >= 0: min(max(num, 0), den) / max(den, eps), then
  /// clamp01 (see the file comment: never a division by zero, exact when den >= eps).
  Elem ratio01(Elem num, Elem den, double eps) {
    return clamp01(div(min(max(num, constant(0)), den), max(den, constant(eps))));
  }

  /// Distance from p to the segment a-b.
  Elem pointSegment(const Vec3& a, const Vec3& b, const Vec3& p) {
    const Vec3 d = sub(b, a), w = sub(p, a);
    const Elem t = ratio01(dot(w, d), dot(d, d), kEps2);
    return length(axpy(w, neg(t), d));
  }

  /// Distance between the segments a-b and c-d.
  Elem segmentSegment(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 u = sub(b, a), v = sub(d, c), w0 = sub(a, c);
    const Elem A = dot(u, u), B = dot(u, v), C = dot(v, v), D = dot(u, w0), E = dot(v, w0);
    const Elem den = sub(mul(A, C), mul(B, B));
    const Elem s = ratio01(sub(mul(B, E), mul(C, D)), den, kEps4);
    const Elem t = ratio01(sub(mul(A, E), mul(B, D)), den, kEps4);
    const Elem candidate = length(axpy(axpy(w0, s, u), neg(t), v));  // P(s) - Q(t)
    Elem best = candidate;
    best = min(best, pointSegment(c, d, a));
    best = min(best, pointSegment(c, d, b));
    best = min(best, pointSegment(a, b, c));
    best = min(best, pointSegment(a, b, d));
    return {best.node, Dim::kLength};
  }

 private:
  Elem neg(Elem x) { return ops_.unary(Op::kNeg, x, Dim::kScalar, s_); }

  ValueOps& ops_;
  Site s_;
};

}  // namespace

Value Lowerer::lowerGeometry(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  const std::string name = fn.name;
  const Site s = site(e);
  std::vector<Vec3> points;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const Value& v = args[k];
    if (!v.isVector() || v.rows != 3) {
      error(e.arg(k).range, name + " expects points, vectors of 3 lengths (mm), got " +
                                v.shapePhrase() +
                                (v.isMatrix() && v.rows == 4 && v.cols == 4
                                     ? "; a frame's origin is [x_of(F), y_of(F), z_of(F)]"
                                     : ""));
      return Value::error();
    }
    Vec3 p;
    for (std::size_t i = 0; i < 3; ++i) {
      const Elem x = v.elems[i];
      // The rule of `+` and norm (ValueOps::unify): a plain number next to lengths is mm,
      // so a point may move with t; only an angle is refused.
      if (x.dim == Dim::kAngle) {
        error(e.arg(k).range, name + " expects points in mm, but element " + std::to_string(i + 1) +
                                  " is an angle; a point is 3 lengths, such as the origin "
                                  "[x_of(F), y_of(F), z_of(F)] of a frame F, or numbers in mm, "
                                  "such as [-1800 + 3600 * t, 800, 0] for one moving in time");
        return Value::error();
      }
      p[i] = {x.node, Dim::kLength};
    }
    points.push_back(p);
  }
  GeometryOps g(ops_, s);
  const Elem r = points.size() == 3 ? g.pointSegment(points[0], points[1], points[2])
                                    : g.segmentSegment(points[0], points[1], points[2], points[3]);
  return Value::scalar({r.node, Dim::kLength});
}

}  // namespace lc::lang
