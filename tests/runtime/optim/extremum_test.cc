// findExtremum (the solver behind max_over_q / min_over_q) against brute force: on random
// two-variable trigonometric functions the value is attained at the reported point, is no
// worse than a dense grid's best (the global optimum is found), and the certified bound lies
// beyond every grid value; minimisation mirrors it; undefined expressions are refused.

#include "runtime/optim/extremum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ir/units.h"
#include "runtime/eval/tape_eval.h"

namespace lc::runtime {
namespace {

/// Builds a tape one instruction at a time (out == index), output = the last instruction.
struct TapeBuilder {
  Tape tape;
  explicit TapeBuilder(uint32_t n_vars) { tape.n_vars = n_vars; }
  uint32_t add(Op op, uint32_t a = 0, uint32_t b = 0) {
    const auto i = static_cast<uint32_t>(tape.code.size());
    tape.code.push_back({op, i, a, b, 0});
    tape.origin.push_back(kNoOrigin);
    tape.n_slots = i + 1;
    return i;
  }
  uint32_t constant(double v) {
    tape.constants.push_back(v);
    return add(Op::kConst, static_cast<uint32_t>(tape.constants.size() - 1));
  }
  Tape finish(uint32_t out) {
    tape.outputs = {out};
    tape.output_names = {"f"};
    for (uint32_t i = 0; i < tape.n_vars; ++i) tape.var_names.push_back("x" + std::to_string(i));
    return tape;
  }
};

/// f(x, y) = a sin(b x) cos(c y) + d x - e y^2
Tape wavy(double a, double b, double c, double d, double e) {
  TapeBuilder t(2);
  const uint32_t x = t.add(Op::kVar, 0), y = t.add(Op::kVar, 1);
  const uint32_t s = t.add(Op::kSin, t.add(Op::kMul, t.constant(b), x));
  const uint32_t co = t.add(Op::kCos, t.add(Op::kMul, t.constant(c), y));
  const uint32_t wave = t.add(Op::kMul, t.constant(a), t.add(Op::kMul, s, co));
  const uint32_t lin = t.add(Op::kAdd, wave, t.add(Op::kMul, t.constant(d), x));
  return t.finish(t.add(Op::kSub, lin, t.add(Op::kMul, t.constant(e), t.add(Op::kSqr, y))));
}

double valueAt(const Tape& tape, std::span<const double> x) {
  ValueEvaluator ev(tape);
  double v = 0;
  ev.eval(x, std::span<double>(&v, 1));
  return v;
}

TEST(Extremum, RandomFunctionsAgainstADenseGrid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 3.0);
  for (int trial = 0; trial < 12; ++trial) {
    const Tape tape = wavy(u(rng), u(rng), u(rng), u(rng) - 1.6, 0.1 * u(rng));
    const std::vector<Interval> box = {{-2.0 + 0.1 * trial, 1.5}, {-1.0, 2.5 - 0.05 * trial}};
    for (Sense sense : {Sense::kMaximise, Sense::kMinimise}) {
      const double s = sense == Sense::kMaximise ? 1 : -1;
      // Brute force: a 601 x 601 grid.
      double grid_best = -kInf;
      constexpr int kSteps = 600;
      ValueEvaluator ev(tape);
      for (int i = 0; i <= kSteps; ++i) {
        for (int j = 0; j <= kSteps; ++j) {
          const double x[2] = {box[0].lo + box[0].width() * i / kSteps,
                               box[1].lo + box[1].width() * j / kSteps};
          double v = 0;
          ev.eval(x, std::span<double>(&v, 1));
          grid_best = std::max(grid_best, s * v);
        }
      }
      const ExtremumResult r = findExtremum(tape, 0, sense, box);
      ASSERT_TRUE(r.ok) << r.error;
      SCOPED_TRACE("trial " + std::to_string(trial) + (s > 0 ? " max" : " min"));
      ASSERT_EQ(r.at.size(), 2u);
      EXPECT_TRUE(box[0].contains(r.at[0]) && box[1].contains(r.at[1]));
      EXPECT_EQ(valueAt(tape, r.at), r.value);   // attained where it says
      EXPECT_GE(s * r.value, grid_best - 1e-9);  // at least as good as the grid
      EXPECT_GE(s * r.bound, s * r.value);       // the bound is beyond the value
      EXPECT_GE(s * r.bound, grid_best);         // and beyond every grid value
      EXPECT_TRUE(r.certified);                  // 2 variables: within 1e-4
      EXPECT_LE(s * (r.bound - r.value), 1e-4 * std::max(1.0, std::abs(r.value)) + 1e-12);
    }
  }
}

TEST(Extremum, CornerMaximumOfAMonotoneFunction) {
  // f = x0 + 2 x1 - x2 on [0,1]^3: maximum 3 at (1, 1, 0), minimum -1 at (0, 0, 1).
  TapeBuilder t(3);
  const uint32_t x0 = t.add(Op::kVar, 0), x1 = t.add(Op::kVar, 1), x2 = t.add(Op::kVar, 2);
  const uint32_t sum = t.add(Op::kAdd, x0, t.add(Op::kMul, t.constant(2), x1));
  const Tape tape = t.finish(t.add(Op::kSub, sum, x2));
  const std::vector<Interval> box(3, Interval(0, 1));
  const ExtremumResult hi = findExtremum(tape, 0, Sense::kMaximise, box);
  ASSERT_TRUE(hi.ok);
  EXPECT_EQ(hi.value, 3);
  EXPECT_EQ(hi.at, (std::vector<double>{1, 1, 0}));
  EXPECT_TRUE(hi.certified);
  const ExtremumResult lo = findExtremum(tape, 0, Sense::kMinimise, box);
  ASSERT_TRUE(lo.ok);
  EXPECT_EQ(lo.value, -1);
  EXPECT_LE(lo.bound, -1);
  EXPECT_GE(lo.bound, -1 - 1e-4);
}

TEST(Extremum, DeterministicForTheSameInput) {
  const Tape tape = wavy(1.3, 2.7, 1.9, 0.4, 0.05);
  const std::vector<Interval> box = {{-3, 3}, {-3, 3}};
  const ExtremumResult a = findExtremum(tape, 0, Sense::kMaximise, box);
  const ExtremumResult b = findExtremum(tape, 0, Sense::kMaximise, box);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.at, b.at);
  EXPECT_EQ(a.bound, b.bound);
  EXPECT_EQ(a.boxes, b.boxes);
}

TEST(Extremum, UndefinedEverywhereIsRefused) {
  TapeBuilder t(1);
  const uint32_t x = t.add(Op::kVar, 0);
  const uint32_t neg = t.add(Op::kSub, t.constant(-1), t.add(Op::kSqr, x));  // -1 - x^2
  const Tape tape = t.finish(t.add(Op::kSqrt, neg));
  const ExtremumResult r = findExtremum(tape, 0, Sense::kMaximise, std::vector<Interval>{{-1, 1}});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("not finite at any of"), std::string::npos) << r.error;
}

TEST(Extremum, AStopIsAskedDuringTheSampling) {
  // On a long expression the sampling alone takes seconds: the stop is asked there too, every
  // 64 samples and before each local run, not only in the branch and bound after it.
  const Tape tape = wavy(1.0, 3.0, 2.0, 0.1, 0.05);
  const std::vector<Interval> box = {{-3, 3}, {-3, 3}};
  for (int answer_at : {1, 2, 5}) {
    SCOPED_TRACE("stop at ask " + std::to_string(answer_at));
    ExtremumOptions o;
    int asks = 0;
    o.should_stop = [&] { return ++asks >= answer_at; };
    const ExtremumResult r = findExtremum(tape, 0, Sense::kMaximise, box, o);
    EXPECT_TRUE(r.stopped);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(asks, answer_at);
    EXPECT_LE(r.evals, 64 * (answer_at - 1)) << "evaluations after the stop was asked for";
  }
}

TEST(Extremum, BudgetExhaustedStillGivesASoundBound) {
  const Tape tape = wavy(1.0, 9.0, 7.0, 0.05, 0.01);  // many near-equal peaks: slow to certify
  const std::vector<Interval> box = {{-3, 3}, {-3, 3}};
  ExtremumOptions o;
  o.max_boxes = 50;
  o.rel_tol = 1e-12;
  const ExtremumResult r = findExtremum(tape, 0, Sense::kMaximise, box, o);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.certified);
  EXPECT_LE(r.boxes, 51u);
  EXPECT_GT(r.bound, r.value);
  // Still a bound: no grid point exceeds it.
  ValueEvaluator ev(tape);
  for (int i = 0; i <= 300; ++i) {
    for (int j = 0; j <= 300; ++j) {
      const double x[2] = {-3 + 6.0 * i / 300, -3 + 6.0 * j / 300};
      double v = 0;
      ev.eval(x, std::span<double>(&v, 1));
      ASSERT_LE(v, r.bound);
    }
  }
}

TEST(Extremum, LargeExpressionsGetFewerBoxes) {
  // f = sum_k sin(k x0 + x1) / k, k = 1..150: about 600 instructions.
  TapeBuilder t(2);
  const uint32_t x0 = t.add(Op::kVar, 0), x1 = t.add(Op::kVar, 1);
  uint32_t sum = t.constant(0);
  for (int k = 1; k <= 150; ++k) {
    const uint32_t arg = t.add(Op::kAdd, t.add(Op::kMul, t.constant(k), x0), x1);
    sum = t.add(Op::kAdd, sum, t.add(Op::kDiv, t.add(Op::kSin, arg), t.constant(k)));
  }
  const Tape tape = t.finish(sum);
  ExtremumOptions o;
  o.rel_tol = 1e-15;  // never certified: the budget decides
  o.max_work = 2e6;   // a tenth of the default's scale, to keep the test fast
  const ExtremumResult r =
      findExtremum(tape, 0, Sense::kMaximise, std::vector<Interval>{{-3, 3}, {-3, 3}}, o);
  ASSERT_TRUE(r.ok);
  const std::size_t budget =
      static_cast<std::size_t>(o.max_work / static_cast<double>(tape.code.size()));
  EXPECT_LT(budget, o.max_boxes);
  EXPECT_LE(r.boxes, budget + 1);
  EXPECT_GE(r.boxes, budget - 1);
  EXPECT_GE(r.bound, r.value);
}

TEST(Extremum, BadBoxIsRefused) {
  const Tape tape = wavy(1, 1, 1, 0, 0);
  EXPECT_FALSE(findExtremum(tape, 0, Sense::kMaximise, std::vector<Interval>{{0, 1}}).ok);
  EXPECT_FALSE(
      findExtremum(tape, 0, Sense::kMaximise, std::vector<Interval>{{0, kInf}, {0, 1}}).ok);
}

}  // namespace
}  // namespace lc::runtime
