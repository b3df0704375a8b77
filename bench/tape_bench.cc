// Tape evaluation vs hand-written C++ (issue 2 benchmark): the Puma 560 util tape, value and
// value + gradient, against a hand-written standard-DH forward kinematics with the proximity
// of eq. 13 and an analytic gradient, on the same random points. Prints ns per evaluation and
// the ratios tape / hand-written (targets: <= 2.0 value, <= 2.5 with gradient; issue 13: <= 1.25
// value one point at a time, <= 1.4 with gradient).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "lang/diagnostics.h"
#include "runtime/eval/tape_eval.h"

namespace {

using lc::runtime::Op;

// specs/robots/puma560.yaml (standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha)), mm and degrees.
struct DhRow {
  double d, a, alpha_deg;
};
constexpr std::array<DhRow, 6> kPuma = {
    {{660.4, 0, 90}, {149.5, 432, 0}, {0, 0, -90}, {432, 0, 90}, {0, 0, -90}, {56.5, 0, 0}}};
constexpr std::array<double, 5> kLoDeg = {-160, -225, -45, -110, -100};
constexpr std::array<double, 5> kHiDeg = {160, 45, 225, 170, 100};
// The spec's goal and d_max (specs/puma560.lc), for the hand-written reference; the bench
// checks both agree on 4096 points before timing.
constexpr std::array<double, 3> kGoal = {55, -430, 1472};
constexpr double kDMax = 1826;
constexpr int kJoints = 5;  // joint 6 does not move the position (fixed at 0)

/// cos and sin of a DH twist, exact for multiples of 90 degrees (so the zeros fold away).
void twist(double alpha_deg, double* ca, double* sa) {
  const double r = std::fmod(alpha_deg, 360.0);
  if (r == 0) {
    *ca = 1;
    *sa = 0;
    return;
  }
  if (r == 90 || r == -270) {
    *ca = 0;
    *sa = 1;
    return;
  }
  if (r == -90 || r == 270) {
    *ca = 0;
    *sa = -1;
    return;
  }
  if (r == 180 || r == -180) {
    *ca = -1;
    *sa = 0;
    return;
  }
  *ca = std::cos(alpha_deg * M_PI / 180);
  *sa = std::sin(alpha_deg * M_PI / 180);
}

// ---------------------------------------------------------------------------------------------
// The tape: the `util` output of specs/puma560.lc as lcrun compiles it (compileSpecFile; util
// is the time-free reduction of `prox >= t`, i.e. prox = (d_max - |p(q) - goal|) / d_max, with
// p lowered by the front end's forward kinematics from the robot YAML), extracted alone.

bool buildUtilTape(lc::runtime::Tape* tape) {
  const std::string path = std::string(LC_SOURCE_DIR) + "/specs/puma560.lc";
  const lc::lang::CompileResult r = lc::lang::compileSpecFile(path, {});
  if (!r.ok()) {
    std::fprintf(stderr, "%s", lc::lang::renderAll(r.diags, false).c_str());
    return false;
  }
  if (r.spec.joints.size() != kJoints) {
    std::fprintf(stderr, "error: %s has %zu task joints, the bench expects %d\n", path.c_str(),
                 r.spec.joints.size(), kJoints);
    return false;
  }
  *tape = r.spec.tape.extract({r.spec.util_output});
  return true;
}

// ---------------------------------------------------------------------------------------------
// Hand-written reference.

struct Twists {
  std::array<double, 6> ca, sa;
  Twists() {
    for (int j = 0; j < 6; ++j) twist(kPuma[j].alpha_deg, &ca[j], &sa[j]);
  }
};
const Twists kTwist;

/// Position by applying the transforms to the flange point from the last joint backwards.
std::array<double, 3> handPosition(const double* q) {
  double x = 0, y = 0, z = kPuma[5].d;  // joint 6 at 0: T6 maps the origin to (0, 0, d6)
  for (int j = kJoints - 1; j >= 0; --j) {
    double st, ct;
    ::sincos(q[j], &st, &ct);
    const double ca = kTwist.ca[j], sa = kTwist.sa[j];
    const double u = ca * y - sa * z;  // Rx(alpha)
    const double w = sa * y + ca * z;
    const double xa = x + kPuma[j].a;  // Tx(a)
    x = ct * xa - st * u;              // Rz(theta), Tz(d)
    y = st * xa + ct * u;
    z = w + kPuma[j].d;
  }
  return {x, y, z};
}

double handUtil(const double* q) {
  const auto p = handPosition(q);
  const double dx = p[0] - kGoal[0], dy = p[1] - kGoal[1], dz = p[2] - kGoal[2];
  return (kDMax - std::sqrt(dx * dx + dy * dy + dz * dz)) / kDMax;
}

/// Value and gradient: frames forward, then d|p-g|/dq_i = z_{i-1} . ((p - o_{i-1}) x (p - g)) / r
/// (revolute joint i: dp/dq_i = z_{i-1} x (p - o_{i-1})).
double handUtilGrad(const double* q, double* grad) {
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, o[3] = {0, 0, 0};
  double z_axis[kJoints][3], origin[kJoints][3];
  for (int j = 0; j < 6; ++j) {
    if (j < kJoints) {
      for (int k = 0; k < 3; ++k) {
        z_axis[j][k] = R[k * 3 + 2];
        origin[j][k] = o[k];
      }
    }
    double st = 0, ct = 1;
    if (j < kJoints) ::sincos(q[j], &st, &ct);
    const double ca = kTwist.ca[j], sa = kTwist.sa[j], a = kPuma[j].a, dd = kPuma[j].d;
    const double T[9] = {ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca};
    const double t[3] = {a * ct, a * st, dd};
    double Rn[9];
    for (int r = 0; r < 3; ++r) {
      o[r] += R[r * 3] * t[0] + R[r * 3 + 1] * t[1] + R[r * 3 + 2] * t[2];
      for (int k = 0; k < 3; ++k) {
        Rn[r * 3 + k] = R[r * 3] * T[k] + R[r * 3 + 1] * T[3 + k] + R[r * 3 + 2] * T[6 + k];
      }
    }
    for (int k = 0; k < 9; ++k) R[k] = Rn[k];
  }
  const double e[3] = {o[0] - kGoal[0], o[1] - kGoal[1], o[2] - kGoal[2]};
  const double r = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  const double scale = -1.0 / (kDMax * r);
  for (int i = 0; i < kJoints; ++i) {
    const double v[3] = {o[0] - origin[i][0], o[1] - origin[i][1], o[2] - origin[i][2]};
    const double cx = v[1] * e[2] - v[2] * e[1], cy = v[2] * e[0] - v[0] * e[2],
                 cz = v[0] * e[1] - v[1] * e[0];
    grad[i] = scale * (z_axis[i][0] * cx + z_axis[i][1] * cy + z_axis[i][2] * cz);
  }
  return (kDMax - r) / kDMax;
}

// ---------------------------------------------------------------------------------------------

template <typename F>
double nsPerEval(std::size_t n_points, F&& body) {
  double best = 1e300;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    body();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / n_points);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  lc::runtime::Tape tape;
  if (!buildUtilTape(&tape)) return 1;
  if (argc > 1 && std::string(argv[1]) == "--dump-tape") {
    std::fputs(tape.dump().c_str(), stdout);
    return 0;
  }
  int n_trig = 0;
  for (const auto& ins : tape.code) n_trig += ins.op == Op::kSin || ins.op == Op::kCos;
  std::printf("util tape: %zu instructions (%d sin/cos), %zu constants\n", tape.code.size(), n_trig,
              tape.constants.size());

  const double deg = M_PI / 180;
  const double start[kJoints] = {-171 * deg, -171 * deg, 27 * deg, 153 * deg, -27 * deg};
  const auto p0 = handPosition(start);
  std::printf("paper start (-171,-171,27,153,-27) deg: position (%.1f, %.1f, %.1f) mm\n", p0[0],
              p0[1], p0[2]);

  constexpr std::size_t kPoints = 4096;
  std::mt19937_64 rng(12345);
  std::vector<double> xs(kPoints * kJoints);
  for (std::size_t p = 0; p < kPoints; ++p) {
    for (int j = 0; j < kJoints; ++j) {
      xs[p * kJoints + j] = std::uniform_real_distribution<double>(kLoDeg[j], kHiDeg[j])(rng) * deg;
    }
  }

  lc::runtime::ValueEvaluator value(tape);
  lc::runtime::GradientEvaluator gradient(tape);
  // Agreement before timing.
  double max_dv = 0, max_dg = 0;
  for (std::size_t p = 0; p < kPoints; ++p) {
    const double* q = &xs[p * kJoints];
    double tv, tg[kJoints], hg[kJoints], gv;
    value.eval({q, kJoints}, {&tv, 1});
    gradient.eval({q, kJoints}, 0, &gv, {tg, kJoints});
    const double hv = handUtilGrad(q, hg);
    max_dv = std::max({max_dv, std::fabs(tv - handUtil(q)), std::fabs(gv - hv)});
    for (int j = 0; j < kJoints; ++j) max_dg = std::max(max_dg, std::fabs(tg[j] - hg[j]));
  }
  std::printf("agreement on %zu points: max |util diff| %.3g, max |grad diff| %.3g (per rad)\n",
              kPoints, max_dv, max_dg);
  if (max_dv > 1e-12 || max_dg > 1e-12) {
    std::printf("error: tape and hand-written implementation disagree\n");
    return 1;
  }

  volatile double sink = 0;
  double acc = 0;
  const double hand_v = nsPerEval(kPoints, [&] {
    for (std::size_t p = 0; p < kPoints; ++p) acc += handUtil(&xs[p * kJoints]);
  });
  const double tape_v = nsPerEval(kPoints, [&] {
    double out;
    for (std::size_t p = 0; p < kPoints; ++p) {
      value.eval({&xs[p * kJoints], kJoints}, {&out, 1});
      acc += out;
    }
  });
  std::vector<double> batch_out(kPoints);
  const double tape_b = nsPerEval(kPoints, [&] {
    value.evalBatch(xs, kPoints, batch_out);
    acc += batch_out[kPoints - 1];
  });
  // evalEach: eval()'s values and status, four points per sweep (the decomposition's samples).
  std::vector<lc::runtime::EvalStatus> each_status(kPoints);
  const double tape_e = nsPerEval(kPoints, [&] {
    value.evalEach(xs, kPoints, batch_out, each_status);
    acc += batch_out[kPoints - 1];
  });
  const double hand_g = nsPerEval(kPoints, [&] {
    double g[kJoints];
    for (std::size_t p = 0; p < kPoints; ++p) acc += handUtilGrad(&xs[p * kJoints], g) + g[0];
  });
  const double tape_g = nsPerEval(kPoints, [&] {
    double g[kJoints], v;
    for (std::size_t p = 0; p < kPoints; ++p) {
      gradient.eval({&xs[p * kJoints], kJoints}, 0, &v, {g, kJoints});
      acc += v + g[0];
    }
  });
  // Interval enclosures over cells centred at the points: widths against the sampled range.
  lc::runtime::IntervalEvaluator intervals(tape);
  constexpr std::size_t kBoxes = 256;
  struct IntervalFigures {
    double half_deg, nat_ns, mv_ns, enc_ns, nat_width, mv_width, enc_width, sampled_width;
  };
  std::vector<IntervalFigures> figures;
  for (double half_deg : {9.0, 0.9}) {
    std::vector<lc::runtime::Interval> boxes(kBoxes * kJoints);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      boxes[i] = {xs[i] - half_deg * deg, xs[i] + half_deg * deg};
    }
    IntervalFigures f{half_deg, 0, 0, 0, 0, 0, 0, 0};
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t b = 0; b < kBoxes; ++b) {
      const lc::runtime::Interval* box = &boxes[b * kJoints];
      lc::runtime::Interval nat;
      intervals.eval({box, kJoints}, {&nat, 1});
      f.nat_width += nat.width() / kBoxes;
      f.mv_width += intervals.meanValue({box, kJoints}, 0).width() / kBoxes;
      f.enc_width += intervals.enclose({box, kJoints}, 0).width() / kBoxes;
      double lo = 1e300, hi = -1e300, q[kJoints];
      for (int k = 0; k < 2000; ++k) {
        for (int j = 0; j < kJoints; ++j) q[j] = box[j].lo + u(rng) * box[j].width();
        const double v = handUtil(q);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      f.sampled_width += (hi - lo) / kBoxes;
    }
    f.nat_ns = nsPerEval(kBoxes, [&] {
      lc::runtime::Interval nat;
      for (std::size_t b = 0; b < kBoxes; ++b) {
        intervals.eval({&boxes[b * kJoints], kJoints}, {&nat, 1});
        acc += nat.lo;
      }
    });
    f.mv_ns = nsPerEval(kBoxes, [&] {
      for (std::size_t b = 0; b < kBoxes; ++b) {
        acc += intervals.meanValue({&boxes[b * kJoints], kJoints}, 0).lo;
      }
    });
    f.enc_ns = nsPerEval(kBoxes, [&] {
      for (std::size_t b = 0; b < kBoxes; ++b) {
        acc += intervals.enclose({&boxes[b * kJoints], kJoints}, 0).lo;
      }
    });
    figures.push_back(f);
  }
  sink = acc;
  (void)sink;
  std::printf("%-34s %10s %10s %8s\n", "", "tape ns", "hand ns", "ratio");
  std::printf("%-34s %10.1f %10.1f %8.2f  (targets: <= 2.0 issue 2, <= 1.25 issue 13)\n",
              "value (eval, with status)", tape_v, hand_v, tape_v / hand_v);
  std::printf("%-34s %10.1f %10.1f %8.2f\n", "value (evalBatch)", tape_b, hand_v, tape_b / hand_v);
  std::printf("%-34s %10.1f %10.1f %8.2f\n", "value (evalEach, with status)", tape_e, hand_v,
              tape_e / hand_v);
  std::printf("%-34s %10.1f %10.1f %8.2f  (targets: <= 2.5 issue 2, <= 1.4 issue 13)\n",
              "value + gradient", tape_g, hand_g, tape_g / hand_g);
  std::printf("\ninterval enclosures of util over boxes (mean widths over %zu boxes)\n", kBoxes);
  std::printf("%-12s %10s %10s %10s %10s %10s %10s %10s\n", "box", "natural", "meanValue",
              "enclose", "natural", "meanValue", "enclose", "sampled");
  std::printf("%-12s %10s %10s %10s %10s %10s %10s %10s\n", "", "ns", "ns", "ns", "width", "width",
              "width", "range");
  for (const IntervalFigures& f : figures) {
    std::printf("+-%-4.1f deg   %10.1f %10.1f %10.1f %10.4f %10.4f %10.4f %10.4f\n", f.half_deg,
                f.nat_ns, f.mv_ns, f.enc_ns, f.nat_width, f.mv_width, f.enc_width, f.sampled_width);
  }
  return 0;
}
