// Evaluators over random tapes: gradients against central finite differences, interval and
// mean-value enclosures against sampled values, EvalStatus locating the failing instruction.

#include "runtime/eval/tape_eval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ir/scalar_ops.h"
#include "runtime/eval/threaded_program.h"
#include "tests/runtime/tape_builder.h"

namespace lc::runtime {
namespace {

using testing::TapeBuilder;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kVars = 3;

/// A random tape over kVars variables whose operations stay inside their domains for every
/// input (arguments are shaped first: sqrt(1 + a^2), log(2 + sin a), asin(0.5 sin a), ...).
/// With `smooth` false it also uses abs, min, max, select and gate.
Tape randomTape(std::mt19937_64& rng, int n_ops, bool smooth) {
  TapeBuilder t(kVars);
  std::vector<uint32_t> pool;
  for (uint32_t i = 0; i < kVars; ++i) pool.push_back(t.var(i));
  pool.push_back(t.constant(0.75));
  pool.push_back(t.constant(-1.25));
  const uint32_t one = t.constant(1), two = t.constant(2), half = t.constant(0.5);
  auto pick = [&] {
    return pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
  };
  const int n_kinds = smooth ? 17 : 22;
  for (int i = 0; i < n_ops; ++i) {
    const uint32_t a = pick(), b = pick();
    uint32_t r = 0;
    switch (std::uniform_int_distribution<int>(0, n_kinds - 1)(rng)) {
      case 0:
        r = t.op(Op::kAdd, a, b);
        break;
      case 1:
        r = t.op(Op::kSub, a, b);
        break;
      case 2:
        r = t.op(Op::kMul, a, t.op(Op::kSin, b));
        break;
      case 3:
        r = t.op(Op::kDiv, a, t.op(Op::kAdd, one, t.op(Op::kSqr, b)));
        break;
      case 4:
        r = t.op(Op::kSin, a);
        break;
      case 5:
        r = t.op(Op::kCos, a);
        break;
      case 6:
        r = t.op(Op::kExp, t.op(Op::kSin, a));
        break;
      case 7:
        r = t.op(Op::kSqrt, t.op(Op::kAdd, one, t.op(Op::kSqr, a)));
        break;
      case 8:
        r = t.op(Op::kLog, t.op(Op::kAdd, two, t.op(Op::kSin, a)));
        break;
      case 9:
        r = t.op(Op::kAsin, t.op(Op::kMul, half, t.op(Op::kSin, a)));
        break;
      case 10:
        r = t.op(Op::kAcos, t.op(Op::kMul, half, t.op(Op::kCos, a)));
        break;
      case 11:
        r = t.op(Op::kAtan, a);
        break;
      case 12:
        r = t.op(Op::kTan, t.op(Op::kMul, half, t.op(Op::kAtan, a)));
        break;
      case 13:
        r = t.op(Op::kAtan2, a, t.op(Op::kAdd, two, t.op(Op::kSin, b)));
        break;
      case 14:
        r = t.powi(t.op(Op::kAtan, a), 3);
        break;
      case 15:
        r = t.powi(t.op(Op::kAdd, two, t.op(Op::kSin, a)), -2);
        break;
      case 16:
        r = t.op(Op::kPow, t.op(Op::kAdd, two, t.op(Op::kSin, a)), t.op(Op::kCos, b));
        break;
      case 17:
        r = t.op(Op::kAbs, a);
        break;
      case 18:
        r = t.op(Op::kMin, a, b);
        break;
      case 19:
        r = t.op(Op::kMax, a, b);
        break;
      case 20:
        r = t.op(Op::kSelect, t.op(Op::kSub, a, b), a, t.op(Op::kSin, b));
        break;
      default:
        r = t.op(Op::kGate, t.op(Op::kSub, a, b), t.op(Op::kCos, a));
        break;
    }
    if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) r = t.op(Op::kAtan, r);  // tame growth
    pool.push_back(r);
  }
  t.output(pool.back(), "f");
  t.output(pool[pool.size() - 2], "g");
  return t.take();
}

std::vector<double> randomPoint(std::mt19937_64& rng, double scale = 2.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> x(kVars);
  for (double& v : x) v = u(rng);
  return x;
}

/// Sums of products in every shape the fusers know (a*b + c, a*b - c, c - a*b, a*b +- c*d) over
/// a small pool of sin(x_i), `sums` of them, the last the output "f". squares: some products
/// are squares a*a. reads_between: every third sum puts a read of the pool between its two
/// products (a factor may be read there). keep_products: every product is also an output, so
/// none is single-use and none can be fused.
Tape sumsOfProducts(std::mt19937_64& rng, int sums, bool squares, bool reads_between,
                    bool keep_products = false) {
  TapeBuilder t(kVars);
  std::vector<uint32_t> pool, products;
  for (uint32_t i = 0; i < kVars; ++i) pool.push_back(t.op(Op::kSin, t.var(i)));
  auto pick = [&] {
    return pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
  };
  for (int i = 0; i < sums; ++i) {
    const uint32_t m1 =
        squares && i % 3 == 0 ? t.op(Op::kSqr, pick()) : t.op(Op::kMul, pick(), pick());
    if (reads_between && i % 3 == 1) pool.push_back(t.op(Op::kAdd, pick(), pick()));
    const uint32_t m2 =
        squares && i % 4 == 1 ? t.op(Op::kSqr, pick()) : t.op(Op::kMul, pick(), pick());
    products.push_back(m1);
    products.push_back(m2);
    const uint32_t c = pick();
    switch (i % 5) {
      case 0:
        pool.push_back(t.op(Op::kAdd, m1, c));
        break;
      case 1:
        pool.push_back(t.op(Op::kSub, m1, c));
        break;
      case 2:
        pool.push_back(t.op(Op::kSub, c, m2));
        break;
      case 3:
        pool.push_back(t.op(Op::kAdd, m1, m2));
        break;
      default:
        pool.push_back(t.op(Op::kSub, m1, m2));
        break;
    }
  }
  t.output(pool.back(), "f");
  if (keep_products) {
    for (std::size_t k = 0; k < products.size(); ++k)
      t.output(products[k], "p" + std::to_string(k));
  }
  return t.take();
}

TEST(GradientEvaluator, MatchesCentralFiniteDifferencesOnRandomTapes) {
  std::mt19937_64 rng(1);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Tape tape = randomTape(rng, 25, /*smooth=*/true);
    ValueEvaluator value(tape);
    GradientEvaluator gradient(tape);
    for (int p = 0; p < 10; ++p) {
      const std::vector<double> x = randomPoint(rng);
      double f = 0;
      std::vector<double> g(kVars);
      ASSERT_TRUE(gradient.eval(x, 0, &f, g).ok);
      double out[2];
      ASSERT_TRUE(value.eval(x, out).ok);
      EXPECT_EQ(f, out[0]);
      for (uint32_t i = 0; i < kVars; ++i) {
        const double h = 1e-6;
        std::vector<double> xp = x, xm = x;
        xp[i] += h;
        xm[i] -= h;
        double fp[2], fm[2];
        value.eval(xp, fp);
        value.eval(xm, fm);
        const double fd = (fp[0] - fm[0]) / (2 * h);
        ASSERT_NEAR(g[i], fd, 1e-5 * (1 + std::fabs(fd) + std::fabs(f)))
            << "trial " << trial << " var " << i << "\n"
            << tape.dump();
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 5000);
}

TEST(GradientEvaluator, SubgradientsAtKinksAreDeterministic) {
  TapeBuilder t(2);
  const uint32_t x = t.var(0), y = t.var(1);
  t.output(t.op(Op::kAbs, x), "abs");
  t.output(t.op(Op::kMin, x, y), "min");
  t.output(t.op(Op::kMax, x, y), "max");
  t.output(t.op(Op::kSelect, x, y, t.op(Op::kNeg, y)), "select");
  t.output(t.op(Op::kGate, x, y), "gate");
  const Tape tape = t.take();
  GradientEvaluator ge(tape);
  const std::vector<double> at = {0.0, 0.0};
  std::vector<double> g(2);
  double v;
  ge.eval(at, 0, &v, g);
  EXPECT_EQ(g[0], 0);  // |x|' at 0
  ge.eval(at, 1, &v, g);
  EXPECT_EQ(g[0], 1);  // tie: min takes a
  EXPECT_EQ(g[1], 0);
  ge.eval(at, 2, &v, g);
  EXPECT_EQ(g[0], 1);
  ge.eval(at, 3, &v, g);
  EXPECT_EQ(g[0], 0);  // the condition gets nothing
  EXPECT_EQ(g[1], 1);  // 0 <= 0: the then-branch
  ge.eval(std::vector<double>{1.0, 2.0}, 4, &v, g);
  EXPECT_EQ(v, -kInf);
  EXPECT_EQ(g[1], 0);
}

/// Points of a box: corners first, then uniform samples.
std::vector<double> boxSample(const std::vector<Interval>& box, int k, std::mt19937_64& rng) {
  std::vector<double> x(box.size());
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (k < 8) {
      x[i] = (k >> i) & 1 ? box[i].hi : box[i].lo;
    } else {
      x[i] = std::uniform_real_distribution<double>(box[i].lo, box[i].hi)(rng);
    }
  }
  return x;
}

std::vector<Interval> randomBox(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Interval> box(kVars);
  const double w = std::pow(10.0, -4 + 4.5 * u(rng));
  for (Interval& b : box) {
    const double c = 6 * u(rng) - 3;
    b = {c - w * u(rng), c + w * u(rng)};
  }
  return box;
}

TEST(IntervalEvaluator, NaturalMeanValueAndGradientEnclosuresContainSamples) {
  std::mt19937_64 rng(2);
  int checked = 0, tighter = 0, monotone_tighter = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Tape tape = randomTape(rng, 20, /*smooth=*/trial % 2 == 0);
    ValueEvaluator value(tape);
    GradientEvaluator gradient(tape);
    IntervalEvaluator ie(tape);
    for (int b = 0; b < 4; ++b) {
      const std::vector<Interval> box = randomBox(rng);
      Interval natural[2];
      ASSERT_TRUE(ie.eval(box, natural)) << tape.dump();
      Interval nat_g;
      std::vector<Interval> genc(kVars);
      ie.evalGradient(box, 0, &nat_g, genc);
      EXPECT_EQ(nat_g.lo, natural[0].lo);
      EXPECT_EQ(nat_g.hi, natural[0].hi);
      const Interval mv = ie.meanValue(box, 0);
      EXPECT_TRUE(mv.lo >= natural[0].lo && mv.hi <= natural[0].hi);  // never wider
      const Interval enc = ie.enclose(box, 0);
      EXPECT_TRUE(enc.lo >= mv.lo && enc.hi <= mv.hi);
      if (enc.width() < mv.width()) ++monotone_tighter;
      if (mv.width() < 0.5 * natural[0].width()) ++tighter;
      for (int k = 0; k < 60; ++k) {
        const std::vector<double> x = boxSample(box, k, rng);
        double out[2];
        value.eval(x, out);
        std::vector<double> g(kVars);
        double f;
        gradient.eval(x, 0, &f, g);
        // NaN (e.g. sin of a failed gate's -inf) is no value: enclosures hold where defined.
        if (std::isnan(out[0]) || std::isnan(out[1])) continue;
        ASSERT_TRUE(natural[0].contains(out[0]) && natural[1].contains(out[1]))
            << "f = " << out[0] << " in [" << natural[0].lo << ", " << natural[0].hi
            << "], g = " << out[1] << " in [" << natural[1].lo << ", " << natural[1].hi << "] at ("
            << x[0] << ", " << x[1] << ", " << x[2] << ") trial " << trial << "\n"
            << tape.dump();
        ASSERT_TRUE(mv.contains(out[0])) << "f = " << out[0] << " not in [" << mv.lo << ", "
                                         << mv.hi << "] trial " << trial << "\n"
                                         << tape.dump();
        ASSERT_TRUE(enc.contains(out[0])) << "f = " << out[0] << " not in [" << enc.lo << ", "
                                          << enc.hi << "] trial " << trial << "\n"
                                          << tape.dump();
        for (uint32_t i = 0; i < kVars; ++i) {
          if (std::isfinite(g[i])) {
            ASSERT_TRUE(genc[i].contains(g[i])) << "trial " << trial << " var " << i;
          }
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50000);
  EXPECT_GT(tighter, 20);  // the centred form pays off on small boxes
  EXPECT_GT(monotone_tighter, 20);
}

TEST(IntervalEvaluator, MeanValueFormIsTighterOnSmallBoxesWithDependency) {
  // f = x^2 - x: natural extension suffers from the dependency; the centred form does not.
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  t.output(t.op(Op::kSub, t.op(Op::kSqr, x), x), "f");
  const Tape tape = t.take();
  IntervalEvaluator ie(tape);
  const std::vector<Interval> box = {Interval(0.99, 1.01)};
  Interval natural;
  ie.eval(box, {&natural, 1});
  const Interval mv = ie.meanValue(box, 0);
  EXPECT_LT(mv.width(), 0.5 * natural.width());
  EXPECT_TRUE(mv.contains(0.99 * 0.99 - 0.99));
  EXPECT_TRUE(mv.contains(1.01 * 1.01 - 1.01));
}

TEST(IntervalEvaluator, ReportsDomainViolationsAndGateSemantics) {
  TapeBuilder t(2);
  const uint32_t x = t.var(0), y = t.var(1);
  t.output(t.op(Op::kSqrt, x), "sqrt");
  t.output(t.op(Op::kGate, x, y), "gate");
  const Tape tape = t.take();
  IntervalEvaluator ie(tape);
  Interval out[2];
  EXPECT_TRUE(ie.eval(std::vector<Interval>{{1, 4}, {2, 3}}, out));
  EXPECT_FALSE(ie.eval(std::vector<Interval>{{-1, 4}, {2, 3}}, out));
  EXPECT_EQ(out[0].lo, 0);
  EXPECT_EQ(out[1].lo, -kInf);  // undecided gate: [-inf, v.hi]
  EXPECT_EQ(out[1].hi, 3);
  ie.eval(std::vector<Interval>{{1, 4}, {2, 3}}, out);  // the constraint x <= 0 fails
  EXPECT_EQ(out[1].lo, -kInf);
  EXPECT_EQ(out[1].hi, -kInf);
  ie.eval(std::vector<Interval>{{-4, -1}, {2, 3}}, out);  // holds: the value itself
  EXPECT_EQ(out[1].lo, 2);
  EXPECT_EQ(out[1].hi, 3);
}

TEST(IntervalEvaluator, DomainViolationsInABranchRuledOutOnTheBoxDoNotCount) {
  // if x <= 0 then sqrt(-x) else sqrt(x), and a gate whose value is log(-x).
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  const uint32_t neg_x = t.op(Op::kNeg, x);
  t.output(t.op(Op::kSelect, x, t.op(Op::kSqrt, neg_x), t.op(Op::kSqrt, x)), "piecewise");
  t.output(t.op(Op::kGate, x, t.op(Op::kLog, neg_x)), "gated");
  const Tape tape = t.take();
  IntervalEvaluator ie(tape);
  Interval out[2];
  EXPECT_TRUE(ie.eval(std::vector<Interval>{{1, 4}}, out));  // select: else; gate: fails
  EXPECT_TRUE(out[0].contains(1) && out[0].contains(2) && out[0].hi < 2.01);
  EXPECT_TRUE(ie.eval(std::vector<Interval>{{-4, -1}}, out));  // select: then; gate: holds
  EXPECT_FALSE(ie.eval(std::vector<Interval>{{-1, 4}}, out));  // undecided: both count
  Interval v;
  std::vector<Interval> g(1);
  EXPECT_TRUE(ie.evalGradient(std::vector<Interval>{{1, 4}}, 0, &v, g));
  EXPECT_TRUE(g[0].contains(0.25) && g[0].contains(0.5) && g[0].hi < 0.51);
  EXPECT_FALSE(ie.evalGradient(std::vector<Interval>{{-1, 4}}, 0, &v, g));
  const Interval mv = ie.meanValue(std::vector<Interval>{{1.0, 1.1}}, 0);
  EXPECT_TRUE(mv.contains(1) && mv.contains(std::sqrt(1.1)));
  EXPECT_LT(mv.width(), 0.06);
}

TEST(ValueEvaluator, StatusPointsAtTheInstructionThatFirstFailed) {
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  const uint32_t zero = t.constant(0);
  const uint32_t s = t.op(Op::kSqrt, x);                                // sqrt(-1) at x = -1
  const uint32_t l = t.op(Op::kLog, t.op(Op::kAdd, x, t.constant(1)));  // log(0) at x = -1
  const uint32_t d = t.op(Op::kDiv, t.op(Op::kAdd, x, t.constant(1)), t.op(Op::kMul, x, zero));
  const uint32_t after = t.op(Op::kAdd, s, l);  // NaN + -inf: not the first failure
  t.output(after, "sum");
  t.output(l, "log");
  t.output(d, "div");
  const Tape tape = t.take();
  ValueEvaluator ve(tape);
  double out[3];
  EvalStatus st = ve.eval(std::vector<double>{-1.0}, out);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, s);
  EXPECT_TRUE(std::isnan(out[0]));

  // log(0) alone.
  TapeBuilder t2(1);
  const uint32_t x2 = t2.var(0);
  t2.output(t2.op(Op::kExp, t2.op(Op::kLog, x2)), "f");
  const Tape tape2 = t2.take();
  ValueEvaluator ve2(tape2);
  st = ve2.eval(std::vector<double>{0.0}, out);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, 1u);

  // 0/0: (x + 1) / (x * 0) at x = -1.
  TapeBuilder t3(1);
  const uint32_t x3 = t3.var(0);
  const uint32_t num = t3.op(Op::kAdd, x3, t3.constant(1));
  const uint32_t den = t3.op(Op::kMul, x3, t3.constant(0));
  const uint32_t q = t3.op(Op::kDiv, num, den);
  t3.output(q, "q");
  const Tape tape3 = t3.take();
  ValueEvaluator ve3(tape3);
  st = ve3.eval(std::vector<double>{-1.0}, out);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, q);
  EXPECT_TRUE(ve3.eval(std::vector<double>{1.0}, out).ok == false);  // 2/0 = inf also fails
  GradientEvaluator ge3(tape3);
  std::vector<double> g(1);
  double v;
  EXPECT_EQ(ge3.eval(std::vector<double>{-1.0}, 0, &v, g).bad_instr, q);
}

/// One-variable tape with one output, built by `body`.
template <typename F>
Tape singleOutput(F&& body) {
  TapeBuilder t(1);
  t.output(body(t, t.var(0)), "f");
  return t.take();
}

TEST(ValueEvaluator, FindsFailuresThatLaterOperationsAbsorb) {
  // atan(sqrt(x) * 1e300 * 1e10) is finite at x = 4 although the product overflowed;
  // 1 / exp(x) is 0 at x = 1000 (exp overflowed); (x*x)*x + 1 is fused into one step yet its
  // product overflows.
  uint32_t product = 0, expo = 0, cube = 0;
  const Tape t1 = singleOutput([&](TapeBuilder& t, uint32_t x) {
    const uint32_t scaled = t.op(Op::kMul, t.op(Op::kSqrt, x), t.constant(1e300));
    product = t.op(Op::kMul, scaled, t.constant(1e10));
    return t.op(Op::kAtan, product);
  });
  const Tape t2 = singleOutput([&](TapeBuilder& t, uint32_t x) {
    expo = t.op(Op::kExp, x);
    return t.op(Op::kDiv, t.constant(1), expo);
  });
  const Tape t3 = singleOutput([&](TapeBuilder& t, uint32_t x) {
    cube = t.op(Op::kMul, t.op(Op::kMul, x, x), x);
    return t.op(Op::kAdd, cube, t.constant(1));
  });
  double out;
  ValueEvaluator v1(t1), v2(t2), v3(t3);
  EvalStatus st = v1.eval(std::vector<double>{4.0}, {&out, 1});
  EXPECT_EQ(out, std::atan(kInf));
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, product);
  EXPECT_TRUE(v1.eval(std::vector<double>{1e-30}, {&out, 1}).ok);
  st = v2.eval(std::vector<double>{1000.0}, {&out, 1});
  EXPECT_EQ(out, 0);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, expo);
  EXPECT_TRUE(v2.eval(std::vector<double>{2.0}, {&out, 1}).ok);
  st = v3.eval(std::vector<double>{1e110}, {&out, 1});
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, cube);
}

TEST(ValueEvaluator, FindsFailuresThatMinAndMaxAbsorb) {
  // min(1 / x, 3) is 3 at x = 0 and max(log(x), -1) is -1: min(inf, 3) and max(-inf, -1) drop
  // the infinity, yet the division and the log failed (the op table lists min and max as
  // absorbing; the evaluator used to miss these).
  uint32_t quotient = 0, logarithm = 0;
  const Tape t1 = singleOutput([&](TapeBuilder& t, uint32_t x) {
    quotient = t.op(Op::kDiv, t.constant(1), x);
    return t.op(Op::kMin, quotient, t.constant(3));
  });
  const Tape t2 = singleOutput([&](TapeBuilder& t, uint32_t x) {
    logarithm = t.op(Op::kLog, x);
    return t.op(Op::kMax, logarithm, t.constant(-1));
  });
  double out = 0;
  ValueEvaluator v1(t1), v2(t2);
  EvalStatus st = v1.eval(std::vector<double>{0.0}, {&out, 1});
  EXPECT_EQ(out, 3);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, quotient);
  EXPECT_TRUE(v1.eval(std::vector<double>{2.0}, {&out, 1}).ok);
  st = v2.eval(std::vector<double>{0.0}, {&out, 1});
  EXPECT_EQ(out, -1);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, logarithm);
  GradientEvaluator g1(t1);
  double grad = 0;
  st = g1.eval(std::vector<double>{0.0}, 0, &out, {&grad, 1});
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, quotient);
}

/// For every op with a domain: the interval evaluator reports a violation on each sampled box
/// that holds a point outside the op's scalar domain (ir/op_table.h inDomain), and none on a
/// box inside it.
TEST(IntervalEvaluator, DomainChecksAgreeWithTheScalarDomain) {
  const std::vector<Interval> boxes = {{-2, -1}, {-1, 1},    {-0.5, 0.5}, {0, 1}, {0.5, 2},
                                       {1, 3},   {-3, 0},    {2, 2},      {0, 0}, {-1, -1},
                                       {1, 1},   {1.5, 1.6}, {-0.25, 0},  {3, 4}};
  for (Op op : kAllOps) {
    const OpInfo& info = opInfo(op);
    if (info.domain == Domain::kAll || info.arity == 0) continue;
    for (int32_t n : {-2, 3}) {
      if (!info.immediate_b && n != 3) continue;
      for (const Interval& a : boxes) {
        for (const Interval& b : boxes) {
          if (info.arity < 2 && &b != &boxes[0]) continue;
          TapeBuilder t(2);
          const uint32_t x = t.var(0), y = t.var(1);
          const uint32_t r = info.immediate_b ? t.powi(x, n) : t.op(op, x, y);
          t.output(r, "f");
          const Tape tape = t.take();
          IntervalEvaluator ie(tape);
          Interval out;
          const bool ok = ie.eval(std::vector<Interval>{a, b}, {&out, 1});
          bool outside = false;
          for (int i = 0; i <= 64; ++i) {
            for (int j = 0; j <= (info.arity > 1 ? 64 : 0); ++j) {
              const double xa = a.lo + (a.hi - a.lo) * i / 64.0;
              const double xb = b.lo + (b.hi - b.lo) * j / 64.0;
              outside |= !inDomain(op, xa, xb, n);
            }
          }
          const std::string what = std::string(opName(op)) + " over [" + std::to_string(a.lo) +
                                   ", " + std::to_string(a.hi) + "] x [" + std::to_string(b.lo) +
                                   ", " + std::to_string(b.hi) + "]";
          if (outside) {
            EXPECT_FALSE(ok) << what << " holds a point outside the domain";
          } else if (info.domain != Domain::kNoPole) {
            EXPECT_TRUE(ok) << what << " lies inside the domain";
          }
        }
      }
    }
  }
  // tan: a box around the pole pi/2 is a violation, one away from it is not.
  TapeBuilder t(1);
  t.output(t.op(Op::kTan, t.var(0)), "tan");
  const Tape tape = t.take();
  IntervalEvaluator ie(tape);
  Interval out;
  EXPECT_FALSE(ie.eval(std::vector<Interval>{{1.5, 1.6}}, {&out, 1}));
  EXPECT_TRUE(ie.eval(std::vector<Interval>{{1.4, 1.5}}, {&out, 1}));
}

TEST(ValueEvaluator, FusedProductsRoundExactlyLikeSeparateInstructions) {
  // Dot products in every shape the fuser knows (a*b + c, a*b - c, c - a*b, a*b +- c*d, with
  // squares a*a among the products), compared bit for bit with the unfused gradient
  // evaluator's values.
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Tape tape = sumsOfProducts(rng, 30, /*squares=*/true, /*reads_between=*/false);
    ValueEvaluator ve(tape);
    GradientEvaluator ge(tape);
    for (int p = 0; p < 5; ++p) {
      const std::vector<double> x = randomPoint(rng);
      double v = 0, w = 0;
      std::vector<double> g(kVars);
      ve.eval(x, {&v, 1});
      ge.eval(x, 0, &w, g);
      EXPECT_EQ(std::bit_cast<uint64_t>(v), std::bit_cast<uint64_t>(w));
    }
  }
}

/// The tape's values at x by the reference semantics: every instruction in tape order,
/// unfused (ir/scalar_ops.h), as the status check's reference sweep computes them.
std::vector<double> referenceSlots(const Tape& tape, const std::vector<double>& x) {
  std::vector<double> s(tape.n_slots, 0.0);
  for (const Instr& in : tape.code) {
    const int n = operandCount(in.op);
    const double a = n > 0 ? s[in.a] : in.op == Op::kVar ? x[in.a] : tape.constants[in.a];
    s[in.out] = applyOp(in.op, a, n > 1 ? s[in.b] : 0.0, n > 2 ? s[in.c] : 0.0, in.b);
  }
  return s;
}

/// Negated single-use products -(a * b) (fused into one value step), among products that are
/// read twice (not fused), over sin(x_i), summed into the output "f".
Tape negatedProducts(std::mt19937_64& rng, int n) {
  TapeBuilder t(kVars);
  std::vector<uint32_t> pool;
  for (uint32_t i = 0; i < kVars; ++i) pool.push_back(t.op(Op::kSin, t.var(i)));
  auto pick = [&] {
    return pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
  };
  uint32_t sum = pick();
  for (int i = 0; i < n; ++i) {
    const uint32_t m = t.op(Op::kMul, pick(), pick());
    const uint32_t r = t.op(Op::kNeg, m);
    if (i % 3 == 2) pool.push_back(t.op(Op::kAdd, m, pick()));  // m read twice: kept apart
    pool.push_back(r);
    sum = t.op(i % 2 ? Op::kSub : Op::kAdd, sum, r);
  }
  t.output(sum, "f");
  return t.take();
}

/// Random tapes of every kind the tests build: mixed operations, sums of products, negated
/// products.
std::vector<Tape> threadingTapes(std::mt19937_64& rng) {
  std::vector<Tape> tapes;
  for (int k = 0; k < 20; ++k) tapes.push_back(negatedProducts(rng, 12));
  for (int k = 0; k < 40; ++k) tapes.push_back(randomTape(rng, 30, /*smooth=*/k % 2 == 0));
  for (int k = 0; k < 40; ++k) {
    tapes.push_back(sumsOfProducts(rng, 20, /*squares=*/k % 2 == 0, /*reads_between=*/k % 3 == 0));
  }
  return tapes;
}

// The threaded order runs every step once, after the steps whose slots it reads, and a
// handler takes an operand from the register only where the previous step left that very
// slot there.
TEST(ThreadedProgram, EveryStepFollowsWhatItReadsAndTheRegisterHoldsWhatItReads) {
  std::mt19937_64 rng(21);
  int from_register = 0, moved = 0;
  for (const Tape& tape : threadingTapes(rng)) {
    const EvalProgram program(tape, EvalProgram::Fusion::kValue);
    const std::vector<ThreadedStep> threaded = threadProgram(program, tape.n_slots);
    ASSERT_EQ(threaded.size(), program.code.size() + 1);
    EXPECT_EQ(threaded.back().handler, kHEnd);
    std::vector<char> written(tape.n_slots, 0);  // constants and variables are there first
    for (const Instr& in : tape.code) {
      if (in.op == Op::kConst || in.op == Op::kVar) written[in.out] = 1;
    }
    std::vector<uint32_t> outs, program_outs;
    uint32_t in_register = EvalProgram::kNoSlot;
    for (std::size_t k = 0; k + 1 < threaded.size(); ++k) {
      const ThreadedStep& st = threaded[k];
      const uint32_t operands[4] = {st.a, st.b, st.c, st.d};
      const int n = stepOperandCount(st.op);
      for (int i = 0; i < n; ++i)
        EXPECT_TRUE(written[operands[i]]) << "step " << k << " operand " << i;
      const bool register_code = st.handler < kHOther;
      const int variant = register_code ? st.handler % 5 : 0;  // 0: slots; 1..4: a..d
      if (variant > 0) {
        ASSERT_LE(variant, n);
        EXPECT_EQ(operands[variant - 1], in_register) << "step " << k;
        ++from_register;
      }
      written[st.out] = 1;
      if (st.op == Code::kSinCos) written[st.c] = 1;
      outs.push_back(st.out);
      program_outs.push_back(program.code[k].out);
      moved += st.out != program.code[k].out;
      in_register = st.handler < kHSinCosC    ? st.out  // register codes, the rarer ops, sine
                    : st.handler == kHSinCosC ? st.c
                                              : EvalProgram::kNoSlot;
    }
    std::sort(outs.begin(), outs.end());
    std::sort(program_outs.begin(), program_outs.end());
    EXPECT_EQ(outs, program_outs);
  }
  // The test covers what it checks: operands from the register, and reordered steps.
  EXPECT_GT(from_register, 500);
  EXPECT_GT(moved, 50);
}

// The threaded sweep (register operands, reordered steps, fused products) gives the bits of
// the tape's instructions run one by one in tape order, signed zeros included (x = 0, pi).
TEST(ValueEvaluator, ThreadedSweepGivesTheBitsOfTheInstructionsInTapeOrder) {
  std::mt19937_64 rng(22);
  int neg_products = 0;
  for (const Tape& tape : threadingTapes(rng)) {
    for (const Step& st : EvalProgram(tape, EvalProgram::Fusion::kValue).code) {
      neg_products += st.op == Code::kNegMul;
    }
    ValueEvaluator ve(tape);
    for (int p = 0; p < 10; ++p) {
      std::vector<double> x = randomPoint(rng, p < 4 ? 2.0 : 40.0);
      if (p >= 8) x[rng() % kVars] = p == 8 ? 0.0 : M_PI;
      const std::vector<double> ref = referenceSlots(tape, x);
      std::vector<double> out(tape.outputs.size());
      ve.eval(x, out);
      for (std::size_t k = 0; k < out.size(); ++k) {
        EXPECT_EQ(std::bit_cast<uint64_t>(out[k]), std::bit_cast<uint64_t>(ref[tape.outputs[k]]));
      }
    }
  }
  EXPECT_GT(neg_products, 100);
}

// A tape that writes a slot twice (not what the front end emits, but a tape the evaluators
// accept) keeps its order, and the register still holds what the previous step wrote.
TEST(ValueEvaluator, ATapeThatWritesASlotTwiceKeepsItsOrder) {
  // sin x + sin x overwrites the slot of cos x, which x * cos x reads first: scheduled behind
  // the sine it reads, the sum would come before both.
  Tape tape;
  tape.n_vars = 1;
  tape.n_slots = 4;
  tape.code = {{Op::kVar, 0, 0, 0, 0},
               {Op::kSin, 1, 0, 0, 0},
               {Op::kCos, 2, 0, 0, 0},
               {Op::kMul, 3, 0, 2, 0},
               {Op::kAdd, 2, 1, 1, 0}};
  tape.outputs = {3, 2};
  tape.output_names = {"f", "g"};
  const EvalProgram program(tape, EvalProgram::Fusion::kValue);
  EXPECT_FALSE(program.single_assignment);
  const std::vector<ThreadedStep> threaded = threadProgram(program, tape.n_slots);
  ASSERT_EQ(threaded.size(), program.code.size() + 1);
  for (std::size_t k = 0; k < program.code.size(); ++k)
    EXPECT_EQ(threaded[k].out, program.code[k].out);
  ValueEvaluator ve(tape);
  for (double x : {0.3, -1.7, 2.5}) {
    double out[2];
    ve.eval(std::vector<double>{x}, out);
    EXPECT_EQ(std::bit_cast<uint64_t>(out[0]), std::bit_cast<uint64_t>(x * std::cos(x)));
    EXPECT_EQ(std::bit_cast<uint64_t>(out[1]), std::bit_cast<uint64_t>(std::sin(x) + std::sin(x)));
  }
}

TEST(ValueEvaluator, TheBranchNotTakenMayBeUndefined) {
  // if x <= 0 then sqrt(-x) else sqrt(x): one sqrt is NaN at every x != 0, never an error;
  // likewise log(-x) under a gate x <= 0 that fails. min propagates NaN, so min(sqrt(x), 5)
  // at x = -1 is an error.
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  const uint32_t neg_x = t.op(Op::kNeg, x);
  t.output(t.op(Op::kSelect, x, t.op(Op::kSqrt, neg_x), t.op(Op::kSqrt, x)), "piecewise");
  const uint32_t log_neg = t.op(Op::kLog, neg_x);
  t.output(t.op(Op::kGate, x, log_neg), "gated");
  const Tape tape = t.take();
  ValueEvaluator ve(tape);
  double out[2];
  EXPECT_TRUE(ve.eval(std::vector<double>{-4.0}, out).ok);
  EXPECT_EQ(out[0], 2);
  EXPECT_EQ(out[1], std::log(4.0));
  EXPECT_TRUE(ve.eval(std::vector<double>{9.0}, out).ok);
  EXPECT_EQ(out[0], 3);
  EXPECT_EQ(out[1], -kInf);
  const EvalStatus st = ve.eval(std::vector<double>{0.0}, out);  // log(0) in the taken branch
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.bad_instr, log_neg);
  GradientEvaluator ge(tape);
  std::vector<double> g(1);
  double v;
  EXPECT_TRUE(ge.eval(std::vector<double>{-1.0}, 0, &v, g).ok);
  EXPECT_EQ(g[0], -0.5);
  EXPECT_FALSE(ge.eval(std::vector<double>{0.0}, 1, &v, g).ok);

  uint32_t root = 0;
  const Tape tape2 = singleOutput([&](TapeBuilder& b, uint32_t y) {
    root = b.op(Op::kSqrt, y);
    return b.op(Op::kMin, root, b.constant(5));
  });
  ValueEvaluator ve2(tape2);
  const EvalStatus st2 = ve2.eval(std::vector<double>{-1.0}, {out, 1});
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_FALSE(st2.ok);
  EXPECT_EQ(st2.bad_instr, root);
}

TEST(ValueEvaluator, GateMinusInfinityIsAValueNotAnError) {
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  const uint32_t gate = t.op(Op::kGate, x, t.op(Op::kSin, x));
  t.output(t.op(Op::kMin, gate, t.constant(3)), "util");
  const Tape tape = t.take();
  ValueEvaluator ve(tape);
  double out;
  EXPECT_TRUE(ve.eval(std::vector<double>{1.0}, {&out, 1}).ok);
  EXPECT_EQ(out, -kInf);
  EXPECT_TRUE(ve.eval(std::vector<double>{-1.0}, {&out, 1}).ok);
  EXPECT_EQ(out, std::sin(-1.0));
}

TEST(ValueEvaluator, BatchAgreesWithPointwiseAndSinCosFusionIsExact) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Tape tape = randomTape(rng, 30, false);
    ValueEvaluator ve(tape);
    const std::size_t n = 17;
    std::vector<double> xs;
    for (std::size_t p = 0; p < n; ++p) {
      for (double v : randomPoint(rng)) xs.push_back(v);
    }
    std::vector<double> batch(n * 2);
    ve.evalBatch(xs, n, batch);
    for (std::size_t p = 0; p < n; ++p) {
      double out[2];
      ve.eval(std::span<const double>(xs).subspan(p * kVars, kVars), out);
      EXPECT_EQ(std::bit_cast<uint64_t>(out[0]), std::bit_cast<uint64_t>(batch[2 * p]));
      EXPECT_EQ(std::bit_cast<uint64_t>(out[1]), std::bit_cast<uint64_t>(batch[2 * p + 1]));
    }
  }
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  t.output(t.op(Op::kCos, x), "c");  // cos before sin: fused at the cos
  t.output(t.op(Op::kSin, x), "s");
  const Tape tape = t.take();
  ValueEvaluator ve(tape);
  for (double v : {0.3, -2.0, 1e5, 7.25}) {
    double out[2];
    ve.eval(std::vector<double>{v}, out);
    EXPECT_EQ(out[0], std::cos(v));
    EXPECT_EQ(out[1], std::sin(v));
  }
}

// evalEach is eval() at every point, bit for bit, status included: random tapes (with
// undefined points among the random ones) and point counts that do not fill the last sweep.
TEST(ValueEvaluator, EvalEachIsEvalAtEveryPoint) {
  std::mt19937_64 rng(9);
  int bad = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Tape tape = randomTape(rng, 30, false);
    ValueEvaluator each(tape), one(tape);
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 11);
    std::vector<double> xs;
    for (std::size_t p = 0; p < n; ++p) {
      for (double v : randomPoint(rng)) xs.push_back(v);
    }
    std::vector<double> got(n * 2);
    std::vector<EvalStatus> st(n);
    each.evalEach(xs, n, got, st);
    for (std::size_t p = 0; p < n; ++p) {
      double out[2];
      const EvalStatus want = one.eval(std::span<const double>(xs).subspan(p * kVars, kVars), out);
      EXPECT_EQ(std::bit_cast<uint64_t>(out[0]), std::bit_cast<uint64_t>(got[2 * p]));
      EXPECT_EQ(std::bit_cast<uint64_t>(out[1]), std::bit_cast<uint64_t>(got[2 * p + 1]));
      EXPECT_EQ(want.ok, st[p].ok);
      EXPECT_EQ(want.overflow, st[p].overflow);
      if (!want.ok) {
        EXPECT_EQ(want.bad_instr, st[p].bad_instr);
        ++bad;
      }
    }
  }
  // Undefined and overflowing points among defined ones (outputs: 1e308 * x - 1 overflows
  // for x > ~1.8; sqrt(x) - 1 is undefined for x < 0).
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  t.output(t.op(Op::kSub, t.op(Op::kMul, t.constant(1e308), x), t.constant(1)), "big");
  t.output(t.op(Op::kSub, t.op(Op::kSqrt, x), t.constant(1)), "root");
  const Tape tape = t.take();
  ValueEvaluator each(tape), one(tape);
  const std::vector<double> xs = {0.5, -1, 3, 0.25, 1, -0.5, 2.5};
  std::vector<double> got(2 * xs.size());
  std::vector<EvalStatus> st(xs.size());
  each.evalEach(xs, xs.size(), got, st);
  for (std::size_t p = 0; p < xs.size(); ++p) {
    double out[2];
    const EvalStatus want = one.eval(std::span<const double>(&xs[p], 1), out);
    EXPECT_EQ(std::bit_cast<uint64_t>(out[0]), std::bit_cast<uint64_t>(got[2 * p])) << xs[p];
    EXPECT_EQ(std::bit_cast<uint64_t>(out[1]), std::bit_cast<uint64_t>(got[2 * p + 1])) << xs[p];
    EXPECT_EQ(want.ok, st[p].ok) << xs[p];
    EXPECT_EQ(want.overflow, st[p].overflow) << xs[p];
    EXPECT_EQ(want.bad_instr, st[p].bad_instr) << xs[p];
    bad += want.ok ? 0 : 1;
  }
  EXPECT_GE(bad, 4);  // -1, -0.5 undefined; 3, 2.5 overflow
}

// A double overflow (finite operands in the domain, a result past the double range) is told
// apart from an undefined value, at points and over boxes (issue 16: an overflowed bound was
// read as a proof). Outputs: 0 = 1e308 * x - 1 (overflows for x > ~1.8), 1 = sqrt(x) - 1
// (undefined for x < 0), 2 = a gate whose -inf is a value, not an overflow.
TEST(Evaluators, OverflowIsToldApartFromDomainErrors) {
  TapeBuilder t(1);
  const uint32_t x = t.var(0);
  t.output(t.op(Op::kSub, t.op(Op::kMul, t.constant(1e308), x), t.constant(1)), "big");
  t.output(t.op(Op::kSub, t.op(Op::kSqrt, x), t.constant(1)), "sqrt");
  t.output(t.op(Op::kGate, x, t.constant(2)), "gate");
  const Tape tape = t.take();
  ValueEvaluator ve(tape);
  double out[3];
  EvalStatus st = ve.eval(std::vector<double>{1.0}, out);
  EXPECT_TRUE(st.ok);  // the gate's -inf (x > 0: its constraint fails) is a value
  st = ve.eval(std::vector<double>{10.0}, out);
  EXPECT_FALSE(st.ok);
  EXPECT_TRUE(st.overflow);
  EXPECT_EQ(out[0], kInf);
  st = ve.eval(std::vector<double>{-1.0}, out);
  EXPECT_FALSE(st.ok);
  EXPECT_FALSE(st.overflow);  // sqrt(-1): undefined
  GradientEvaluator ge(tape);
  double v = 0, g = 0;
  st = ge.eval(std::vector<double>{10.0}, 0, &v, std::span<double>(&g, 1));
  EXPECT_FALSE(st.ok);
  EXPECT_TRUE(st.overflow);

  IntervalEvaluator ie(tape);
  Interval box[3];
  EXPECT_TRUE(ie.eval(std::vector<Interval>{{0, 1}}, box));
  EXPECT_FALSE(ie.overflowed(0));
  EXPECT_FALSE(ie.overflowed(2));  // the gate is undecided on [0, 1]: [-inf, 2] is a value
  EXPECT_TRUE(ie.eval(std::vector<Interval>{{0, 10}}, box));  // no domain error ...
  EXPECT_TRUE(ie.overflowed(0));                              // ... but an overflow
  EXPECT_FALSE(ie.overflowed(1));  // sqrt(x) - 1 does not depend on the product
  EXPECT_FALSE(ie.eval(std::vector<Interval>{{-1, 1}}, box));  // sqrt: a domain error
  EXPECT_FALSE(ie.overflowed(1));
}

}  // namespace
}  // namespace lc::runtime

namespace lc::runtime {
namespace {

// SinCosMemo (runtime/eval/sincos_memo.h): every answer is ::sincos's, bit for bit, whatever
// was asked before (repeats, collisions in a table, -0, NaN, infinities, huge arguments).
TEST(SinCosMemo, EveryAnswerIsLibmsBits) {
  SinCosMemo memo(2);
  std::mt19937_64 rng(11);
  std::vector<double> pool = {0.0,     -0.0,         1e300,
                              -1e-310, std::nan(""), std::numeric_limits<double>::infinity(),
                              M_PI,    -M_PI / 2};
  std::uniform_real_distribution<double> u(-7, 7);
  for (int i = 0; i < 5000; ++i) pool.push_back(u(rng));  // more arguments than entries
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  for (int i = 0; i < 40000; ++i) {
    const double x = pool[pick(rng)];
    double s, c, ws, wc;
    memo.sincos(static_cast<std::size_t>(i % 2), x, &s, &c);
    ::sincos(x, &ws, &wc);
    ASSERT_EQ(std::bit_cast<uint64_t>(s), std::bit_cast<uint64_t>(ws)) << x;
    ASSERT_EQ(std::bit_cast<uint64_t>(c), std::bit_cast<uint64_t>(wc)) << x;
    // The per-thread memos of the interval and affine evaluators, likewise.
    ASSERT_EQ(std::bit_cast<uint64_t>(memoSin(x)), std::bit_cast<uint64_t>(std::sin(x))) << x;
    ASSERT_EQ(std::bit_cast<uint64_t>(memoCos(x)), std::bit_cast<uint64_t>(std::cos(x))) << x;
  }
  EXPECT_EQ(memoCos(0.0), 1.0);  // an entry never written holds +0's value
  EXPECT_EQ(std::bit_cast<uint64_t>(memoSin(-0.0)), std::bit_cast<uint64_t>(-0.0));
}

// The evaluators with a memo (shared by a value and a gradient evaluator, as the utility
// bounder shares it) give the same bits as without, on points whose coordinates repeat.
TEST(SinCosMemo, EvaluatorsGiveTheSameBitsWithIt) {
  TapeBuilder t(2);
  const uint32_t a = t.var(0), b = t.var(1), ab = t.op(Op::kAdd, a, b);
  const uint32_t f = t.op(Op::kAdd, t.op(Op::kMul, t.op(Op::kSin, a), t.op(Op::kCos, ab)),
                          t.op(Op::kMul, t.op(Op::kCos, a), t.op(Op::kSin, ab)));
  t.output(f, "f");
  const Tape tape = t.take();
  ValueEvaluator plain(tape), memoised(tape);
  GradientEvaluator plain_grad(tape), memoised_grad(tape);
  ASSERT_EQ(memoised.sinCosSteps(), 2u);
  SinCosMemo memo(memoised.sinCosSteps());
  memoised.memoiseSinCos(&memo);
  memoised_grad.memoiseSinCos(&memo);
  const std::vector<double> values = {0.0, -0.0, 0.3, -1.25, 2.0, 1e6, M_PI};
  std::vector<double> xs;
  for (int round = 0; round < 3; ++round) {
    for (double u : values) {
      for (double v : values) {
        xs.push_back(u);
        xs.push_back(v);
      }
    }
  }
  const std::size_t n = xs.size() / 2;
  std::vector<double> each(n), want(n);
  std::vector<EvalStatus> st(n);
  memoised.evalEach(xs, n, each, st);
  for (std::size_t p = 0; p < n; ++p) {
    const std::span<const double> x = std::span<const double>(xs).subspan(2 * p, 2);
    double got = 0, vg = 0, wg = 0, g[2], wgr[2];
    memoised.eval(x, std::span<double>(&got, 1));
    plain.eval(x, std::span<double>(&want[p], 1));
    memoised_grad.eval(x, 0, &vg, g);
    plain_grad.eval(x, 0, &wg, wgr);
    EXPECT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(want[p]));
    EXPECT_EQ(std::bit_cast<uint64_t>(each[p]), std::bit_cast<uint64_t>(want[p]));
    EXPECT_EQ(std::bit_cast<uint64_t>(vg), std::bit_cast<uint64_t>(wg));
    for (int j = 0; j < 2; ++j)
      EXPECT_EQ(std::bit_cast<uint64_t>(g[j]), std::bit_cast<uint64_t>(wgr[j]));
  }
  // A memo with too few tables is not used (the evaluator keeps calling libm).
  SinCosMemo small(1);
  memoised.memoiseSinCos(&small);
  double v = 0;
  memoised.eval(std::vector<double>{0.3, 2.0}, std::span<double>(&v, 1));
  double w = 0;
  plain.eval(std::vector<double>{0.3, 2.0}, std::span<double>(&w, 1));
  EXPECT_EQ(std::bit_cast<uint64_t>(v), std::bit_cast<uint64_t>(w));
}

}  // namespace
}  // namespace lc::runtime

namespace lc::runtime {
namespace {

// The gradient evaluator fuses a product into its sum only where the reverse sweep then adds
// the same numbers in the same order (EvalProgram::Fusion::kGradient): its value and gradient
// are bit for bit those of the same tape with every product kept apart (each product also an
// output, so none is single-use). Random sums of products over a small pool, so that factors
// are shared and read between a product and its sum.
TEST(GradientEvaluator, FusedProductsGiveTheUnfusedBits) {
  int fused_somewhere = 0;
  for (int trial = 0; trial < 150; ++trial) {
    // The same random tape twice (the same seed), the second with every product kept apart.
    auto build = [trial](bool keep_products) {
      std::mt19937_64 rng(1000 + trial);
      return sumsOfProducts(rng, 12, /*squares=*/false, /*reads_between=*/true, keep_products);
    };
    const Tape fused_tape = build(false), plain_tape = build(true);
    GradientEvaluator fused(fused_tape), plain(plain_tape);
    fused_somewhere += fused.steps() < plain.steps();
    std::mt19937_64 rng(7 + trial);
    for (int p = 0; p < 4; ++p) {
      const std::vector<double> x = randomPoint(rng);
      double v = 0, w = 0;
      std::vector<double> g(kVars), h(kVars);
      fused.eval(x, 0, &v, g);
      plain.eval(x, 0, &w, h);
      ASSERT_EQ(std::bit_cast<uint64_t>(v), std::bit_cast<uint64_t>(w)) << "trial " << trial;
      for (uint32_t j = 0; j < kVars; ++j) {
        ASSERT_EQ(std::bit_cast<uint64_t>(g[j]), std::bit_cast<uint64_t>(h[j]))
            << "trial " << trial << " d/dx" << j;
      }
    }
  }
  EXPECT_GT(fused_somewhere, 100);  // most tapes fuse something
}

}  // namespace
}  // namespace lc::runtime
