#include "lang/kinematics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lc::lang {

void constantTrig(double angle, double* c, double* s) {
  constexpr double kQuarter = std::numbers::pi / 2;
  const double k = std::round(angle / kQuarter);
  if (std::fabs(angle - k * kQuarter) <= 1e-12 * std::max(1.0, std::fabs(angle))) {
    static constexpr double kCos[4] = {1, 0, -1, 0};
    static constexpr double kSin[4] = {0, 1, 0, -1};
    const int i = static_cast<int>(std::fmod(std::fmod(k, 4.0) + 4.0, 4.0));
    *c = kCos[i];
    *s = kSin[i];
    return;
  }
  *c = std::cos(angle);
  *s = std::sin(angle);
}

namespace {

using runtime::Op;

/// Plain doubles. Every joint angle is a value here, so it gets constantTrig's exact
/// quarter turns like constant nodes in the Dag do.
struct DoubleOps {
  using Value = double;
  Value c(double v) const { return v; }
  Value add(Value a, Value b) const { return a + b; }
  Value sub(Value a, Value b) const { return a - b; }
  Value mul(Value a, Value b) const { return a * b; }
  void trig(Value angle, Value* c, Value* s) const { constantTrig(angle, c, s); }
};

/// Dag nodes. Structural zeros and ones are skipped here (not left to the Dag's folding,
/// which only drops x*0 when x is known to be finite): FK values are sums of products of
/// sines, cosines and lengths, all finite.
struct DagOps {
  using Value = NodeId;
  Dag& dag;
  Value c(double v) const { return dag.constant(v); }
  bool is(Value x, double v) const {
    double k;
    return dag.isConstant(x, &k) && k == v;
  }
  Value add(Value a, Value b) const {
    if (is(a, 0)) return b;
    if (is(b, 0)) return a;
    return dag.binary(Op::kAdd, a, b);
  }
  Value sub(Value a, Value b) const {
    if (is(b, 0)) return a;
    return dag.binary(Op::kSub, a, b);
  }
  Value mul(Value a, Value b) const {
    if (is(a, 0) || is(b, 0)) return c(0);
    return dag.binary(Op::kMul, a, b);
  }
  void trig(Value angle, Value* cv, Value* sv) const {
    double k;
    if (dag.isConstant(angle, &k)) {
      double ck, sk;
      constantTrig(k, &ck, &sk);
      *cv = c(ck);
      *sv = c(sk);
      return;
    }
    *cv = dag.unary(Op::kCos, angle);
    *sv = dag.unary(Op::kSin, angle);
  }
};

/// A rigid transform as the top three rows of a 4x4 matrix, row-major: r[row][col], col 3 is
/// the translation.
template <class V>
struct Affine {
  V m[3][4];
};

/// The link transform of one joint (theta = joint angle + offset).
template <class Ops>
Affine<typename Ops::Value> linkTransform(const Ops& o, DhConvention conv, const RobotJoint& j,
                                          typename Ops::Value q) {
  using V = typename Ops::Value;
  V ct, st;
  o.trig(j.theta_offset == 0 ? q : o.add(q, o.c(j.theta_offset)), &ct, &st);
  double ca, sa;
  constantTrig(j.alpha, &ca, &sa);
  const V a = o.c(j.a), d = o.c(j.d), cav = o.c(ca), sav = o.c(sa), zero = o.c(0);
  if (conv == DhConvention::kStandard) {
    // Rz(theta) Tz(d) Tx(a) Rx(alpha)
    return {{{ct, o.sub(zero, o.mul(st, cav)), o.mul(st, sav), o.mul(a, ct)},
             {st, o.mul(ct, cav), o.sub(zero, o.mul(ct, sav)), o.mul(a, st)},
             {zero, sav, cav, d}}};
  }
  // Rx(alpha) Tx(a) Rz(theta) Tz(d)
  return {{{ct, o.sub(zero, st), zero, a},
           {o.mul(st, cav), o.mul(ct, cav), o.c(-sa), o.c(-sa * j.d)},
           {o.mul(st, sav), o.mul(ct, sav), cav, o.c(ca * j.d)}}};
}

/// x * y for rigid transforms (rows 0..2; row 3 is 0 0 0 1).
template <class Ops>
Affine<typename Ops::Value> compose(const Ops& o, const Affine<typename Ops::Value>& x,
                                    const Affine<typename Ops::Value>& y) {
  Affine<typename Ops::Value> r;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 4; ++k) {
      auto sum = o.add(o.add(o.mul(x.m[i][0], y.m[0][k]), o.mul(x.m[i][1], y.m[1][k])),
                       o.mul(x.m[i][2], y.m[2][k]));
      r.m[i][k] = k == 3 ? o.add(sum, x.m[i][3]) : sum;
    }
  }
  return r;
}

/// A URDF joint as x -> M(theta) x + t with M(theta) = K + cos(theta) L + sin(theta) N: the
/// origin's rotation R times Rot(a, theta) = a a^T + cos(theta) (I - a a^T) + sin(theta) [a]x
/// (Rodrigues), so K = R a a^T, L = R (I - a a^T), N = R [a]x are constants. With an axis along
/// a coordinate axis and R a signed permutation (rpy in quarter turns) most of their entries
/// are exact zeros, and a joint costs what a DH joint costs.
struct UrdfMotion {
  double k[3][3], l[3][3], n[3][3];
  double t[3];
};

UrdfMotion urdfMotion(const RobotJoint& j) {
  const auto& a = j.axis;
  const double cross[3][3] = {{0, -a[2], a[1]}, {a[2], 0, -a[0]}, {-a[1], a[0], 0}};
  UrdfMotion m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      double k = 0, l = 0, n = 0;
      for (int i = 0; i < 3; ++i) {
        const double rri = j.origin.r[r * 3 + i];
        if (rri == 0) continue;
        const double aa = a[i] * a[c];
        k += rri * aa;
        l += rri * ((i == c ? 1.0 : 0.0) - aa);
        n += rri * cross[i][c];
      }
      m.k[r][c] = k, m.l[r][c] = l, m.n[r][c] = n;
    }
    m.t[r] = j.origin.t[r];
  }
  return m;
}

/// Sum of coef[i] * v[i] with the zero coefficients left out.
template <class Ops>
typename Ops::Value dotConst(const Ops& o, const double (&coef)[3],
                             const std::array<typename Ops::Value, 3>& v) {
  auto sum = o.c(0);
  for (int i = 0; i < 3; ++i) {
    if (coef[i] != 0) sum = o.add(sum, o.mul(o.c(coef[i]), v[i]));
  }
  return sum;
}

/// M(theta) = K + cos L + sin N for one entry.
template <class Ops>
typename Ops::Value motionEntry(const Ops& o, const UrdfMotion& m, int r, int c,
                                typename Ops::Value ct, typename Ops::Value st) {
  return o.add(o.add(o.c(m.k[r][c]), o.mul(o.c(m.l[r][c]), ct)), o.mul(o.c(m.n[r][c]), st));
}

template <class Ops>
Affine<typename Ops::Value> urdfLink(const Ops& o, const RobotJoint& j, typename Ops::Value q) {
  typename Ops::Value ct, st;
  o.trig(j.theta_offset == 0 ? q : o.add(q, o.c(j.theta_offset)), &ct, &st);
  const UrdfMotion m = urdfMotion(j);
  Affine<typename Ops::Value> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.m[r][c] = motionEntry(o, m, r, c, ct, st);
    out.m[r][3] = o.c(m.t[r]);
  }
  return out;
}

template <class Ops>
Affine<typename Ops::Value> constantAffine(const Ops& o, const RigidTransform& t) {
  Affine<typename Ops::Value> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.m[r][c] = o.c(t.r[r * 3 + c]);
    out.m[r][3] = o.c(t.t[r]);
  }
  return out;
}

/// Origin of the tip link of a URDF chain, from the tip inwards: p = M_1 (... (M_n tip.t +
/// t_n) ...) + t_1, each M_i applied as K p + cos (L p) + sin (N p).
template <class Ops>
std::array<typename Ops::Value, 3> urdfPosition(const Ops& o, const RobotModel& robot,
                                                std::span<const typename Ops::Value> q) {
  using V = typename Ops::Value;
  std::array<V, 3> p = {o.c(robot.tip.t[0]), o.c(robot.tip.t[1]), o.c(robot.tip.t[2])};
  for (std::size_t i = robot.joints.size(); i-- > 0;) {
    const RobotJoint& j = robot.joints[i];
    V ct, st;
    o.trig(j.theta_offset == 0 ? q[i] : o.add(q[i], o.c(j.theta_offset)), &ct, &st);
    const UrdfMotion m = urdfMotion(j);
    std::array<V, 3> next;
    for (int r = 0; r < 3; ++r) {
      next[r] = o.add(o.add(o.add(dotConst(o, m.k[r], p), o.mul(ct, dotConst(o, m.l[r], p))),
                            o.mul(st, dotConst(o, m.n[r], p))),
                      o.c(m.t[r]));
    }
    p = next;
  }
  return p;
}

template <class V>
void checkArguments(const RobotModel& robot, std::span<const V> q, int k) {
  // Callers (the compiler) check frame indices and joint counts with located diagnostics;
  // reaching here with bad ones is a bug.
  if (q.size() != robot.joints.size()) {
    throw std::invalid_argument("forward kinematics: " + std::to_string(q.size()) +
                                " joint angles for a robot with " +
                                std::to_string(robot.joints.size()) + " joints");
  }
  if (k < 0 || k > static_cast<int>(robot.joints.size())) {
    throw std::invalid_argument("forward kinematics: frame " + std::to_string(k) + " outside 0.." +
                                std::to_string(robot.joints.size()));
  }
}

template <class Ops>
std::array<typename Ops::Value, 16> frameImpl(const Ops& o, const RobotModel& robot,
                                              std::span<const typename Ops::Value> q, int k) {
  checkArguments(robot, q, k);
  using V = typename Ops::Value;
  const V zero = o.c(0), one = o.c(1);
  Affine<V> t = {{{one, zero, zero, zero}, {zero, one, zero, zero}, {zero, zero, one, zero}}};
  for (int i = 0; i < k; ++i) {
    const auto link = robot.convention == DhConvention::kUrdf
                          ? urdfLink(o, robot.joints[i], q[i])
                          : linkTransform(o, robot.convention, robot.joints[i], q[i]);
    t = i == 0 ? link : compose(o, t, link);
  }
  if (robot.convention == DhConvention::kUrdf && k == static_cast<int>(robot.joints.size())) {
    t = compose(o, t, constantAffine(o, robot.tip));  // the tip link (docs/language.md)
  }
  std::array<V, 16> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) out[i * 4 + j] = t.m[i][j];
  }
  out[12] = zero, out[13] = zero, out[14] = zero, out[15] = one;
  return out;
}

/// Origin of the last frame, p = A_1 (A_2 (... (A_n 0))), applied from the tip inwards: each
/// joint is one rotation about z (4 mul, 2 add), at most one about x, and the translations,
/// instead of the 36 mul of a full 4x4 product per joint.
template <class Ops>
std::array<typename Ops::Value, 3> positionImpl(const Ops& o, const RobotModel& robot,
                                                std::span<const typename Ops::Value> q) {
  checkArguments(robot, q, static_cast<int>(robot.joints.size()));
  if (robot.convention == DhConvention::kUrdf) return urdfPosition(o, robot, q);
  using V = typename Ops::Value;
  V x = o.c(0), y = o.c(0), z = o.c(0);
  const auto rotX = [&](double alpha) {  // Rx(alpha) (x, y, z)
    double ca, sa;
    constantTrig(alpha, &ca, &sa);
    const V cav = o.c(ca), sav = o.c(sa);
    const V ny = o.sub(o.mul(cav, y), o.mul(sav, z));
    z = o.add(o.mul(sav, y), o.mul(cav, z));
    y = ny;
  };
  const auto rotZ = [&](const RobotJoint& j, V qi) {  // Rz(theta) (x, y, z)
    V ct, st;
    o.trig(j.theta_offset == 0 ? qi : o.add(qi, o.c(j.theta_offset)), &ct, &st);
    const V nx = o.sub(o.mul(ct, x), o.mul(st, y));
    y = o.add(o.mul(st, x), o.mul(ct, y));
    x = nx;
  };
  for (std::size_t i = robot.joints.size(); i-- > 0;) {
    const RobotJoint& j = robot.joints[i];
    if (robot.convention != DhConvention::kModified) {  // Rz(theta) Tz(d) Tx(a) Rx(alpha)
      rotX(j.alpha);
      x = o.add(x, o.c(j.a));
      z = o.add(z, o.c(j.d));
      rotZ(j, q[i]);
    } else {  // Rx(alpha) Tx(a) Rz(theta) Tz(d)
      z = o.add(z, o.c(j.d));
      rotZ(j, q[i]);
      x = o.add(x, o.c(j.a));
      rotX(j.alpha);
    }
  }
  return {x, y, z};
}

}  // namespace

FrameNodes lowerFrame(Dag& dag, const RobotModel& robot, std::span<const NodeId> joint_angles,
                      int k) {
  return frameImpl(DagOps{dag}, robot, joint_angles, k);
}

std::array<NodeId, 3> lowerPosition(Dag& dag, const RobotModel& robot,
                                    std::span<const NodeId> joint_angles) {
  return positionImpl(DagOps{dag}, robot, joint_angles);
}

std::array<double, 16> frameOf(const RobotModel& robot, std::span<const double> joint_angles,
                               int k) {
  return frameImpl(DoubleOps{}, robot, joint_angles, k);
}

std::array<double, 3> positionOf(const RobotModel& robot, std::span<const double> joint_angles) {
  return positionImpl(DoubleOps{}, robot, joint_angles);
}

}  // namespace lc::lang
