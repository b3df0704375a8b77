// Interval arithmetic against dense sampling: on many random boxes (narrow, wide, negative,
// straddling 0, around poles, huge) every sampled double result of the operation must lie in
// the enclosure. Plus exact special cases (extrema detection, poles, domain clipping).

#include "runtime/eval/interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace lc::runtime {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Boxes of every flavour the evaluators meet.
std::vector<Interval> randomBoxes(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Interval> boxes = {{0, 0},        {-1, 1},          {0, M_PI},
                                 {-M_PI, M_PI}, {M_PI_2, M_PI_2}, {1e-300, 1e-290},
                                 {-5, -4},      {1, 1e6},         {-1e8, 1e8}};
  for (int i = 0; i < n; ++i) {
    const int kind = i % 7;
    double c = 0, w = 0;
    switch (kind) {
      case 0:
        c = 20 * u(rng) - 10;
        w = std::pow(10.0, -8 + 5 * u(rng));
        break;  // narrow
      case 1:
        c = 20 * u(rng) - 10;
        w = 20 * u(rng);
        break;  // wide
      case 2:
        c = -50 * u(rng) - 0.1;
        w = 5 * u(rng);
        break;  // negative
      case 3:
        c = u(rng) - 0.5;
        w = 0.5 + 3 * u(rng);
        break;  // straddles 0
      case 4:
        c = M_PI_2 + M_PI * std::floor(10 * u(rng) - 5);
        w = 0.3 * u(rng);
        break;  // pole
      case 5:
        c = (u(rng) < 0.5 ? -1 : 1) * std::pow(10.0, 3 + 9 * u(rng));
        w = 1e3 * u(rng);
        break;
      default:
        c = 4 * u(rng) - 2;
        w = 2 * u(rng);
        break;  // ~[-1, 1]
    }
    boxes.push_back({c - w / 2, c + w / 2});
  }
  return boxes;
}

/// k-th of n sample points of a box: both endpoints, then uniform.
double samplePoint(Interval b, int k, int n, std::mt19937_64& rng) {
  if (k == 0) return b.lo;
  if (k == n - 1) return b.hi;
  std::uniform_real_distribution<double> u(b.lo, b.hi);
  return b.lo == b.hi ? b.lo : u(rng);
}

struct UnaryCase {
  std::string name;
  std::function<Interval(Interval)> interval_fn;
  std::function<double(double)> double_fn;
  std::function<bool(double)> in_domain;
};

void checkUnary(const UnaryCase& op) {
  std::mt19937_64 rng(42);
  const int kSamples = 300;
  int checked = 0;
  for (Interval box : randomBoxes(rng, 700)) {
    const Interval r = op.interval_fn(box);
    ASSERT_LE(r.lo, r.hi) << op.name << " [" << box.lo << ", " << box.hi << "]";
    for (int k = 0; k < kSamples; ++k) {
      const double x = samplePoint(box, k, kSamples, rng);
      if (!op.in_domain(x)) continue;
      const double v = op.double_fn(x);
      if (std::isnan(v)) continue;
      ++checked;
      ASSERT_TRUE(r.contains(v)) << op.name << "(" << x << ") = " << v << " not in [" << r.lo
                                 << ", " << r.hi << "] for box [" << box.lo << ", " << box.hi
                                 << "]";
    }
  }
  EXPECT_GT(checked, 1000) << op.name;
}

auto always = [](double) { return true; };

TEST(Interval, ElementaryFunctionsEncloseSamplesOnRandomBoxes) {
  const std::vector<UnaryCase> cases = {
      {"neg", [](Interval a) { return -a; }, [](double x) { return -x; }, always},
      {"sqr", [](Interval a) { return sqr(a); }, [](double x) { return x * x; }, always},
      {"sqrt", [](Interval a) { return sqrt(a); }, [](double x) { return std::sqrt(x); },
       [](double x) { return x >= 0; }},
      {"exp", [](Interval a) { return exp(a); }, [](double x) { return std::exp(x); }, always},
      {"log", [](Interval a) { return log(a); }, [](double x) { return std::log(x); },
       [](double x) { return x > 0; }},
      {"sin", [](Interval a) { return sin(a); }, [](double x) { return std::sin(x); }, always},
      {"cos", [](Interval a) { return cos(a); }, [](double x) { return std::cos(x); }, always},
      {"tan", [](Interval a) { return tan(a); }, [](double x) { return std::tan(x); }, always},
      {"asin", [](Interval a) { return asin(a); }, [](double x) { return std::asin(x); },
       [](double x) { return x >= -1 && x <= 1; }},
      {"acos", [](Interval a) { return acos(a); }, [](double x) { return std::acos(x); },
       [](double x) { return x >= -1 && x <= 1; }},
      {"atan", [](Interval a) { return atan(a); }, [](double x) { return std::atan(x); }, always},
      {"abs", [](Interval a) { return abs(a); }, [](double x) { return std::fabs(x); }, always},
  };
  for (const UnaryCase& c : cases) checkUnary(c);
}

TEST(Interval, IntegerPowersEncloseSamplesForEvenOddAndNegativeExponents) {
  for (int n : {-5, -4, -3, -2, -1, 1, 2, 3, 4, 5, 7, 10, 13}) {
    checkUnary({"powInt " + std::to_string(n), [n](Interval a) { return powInt(a, n); },
                [n](double x) { return std::pow(x, n); }, [](double x) { return x != 0; }});
  }
  EXPECT_EQ(powInt(Interval(-3, 2), 0).lo, 1);
  EXPECT_EQ(powInt(Interval(-3, 2), 0).hi, 1);
}

struct BinaryCase {
  std::string name;
  std::function<Interval(Interval, Interval)> interval_fn;
  std::function<double(double, double)> double_fn;
  std::function<bool(double, double)> in_domain;
};

void checkBinary(const BinaryCase& op) {
  std::mt19937_64 rng(7);
  const std::vector<Interval> boxes = randomBoxes(rng, 120);
  const int kSamples = 12;
  int checked = 0;
  for (Interval bx : boxes) {
    for (std::size_t j = 0; j < boxes.size(); j += 3) {
      const Interval by = boxes[j];
      const Interval r = op.interval_fn(bx, by);
      ASSERT_LE(r.lo, r.hi) << op.name;
      for (int k = 0; k < kSamples; ++k) {
        for (int l = 0; l < kSamples; ++l) {
          const double x = samplePoint(bx, k, kSamples, rng);
          const double y = samplePoint(by, l, kSamples, rng);
          if (!op.in_domain(x, y)) continue;
          const double v = op.double_fn(x, y);
          if (std::isnan(v)) continue;
          ++checked;
          ASSERT_TRUE(r.contains(v)) << op.name << "(" << x << ", " << y << ") = " << v
                                     << " not in [" << r.lo << ", " << r.hi << "] for [" << bx.lo
                                     << ", " << bx.hi << "] x [" << by.lo << ", " << by.hi << "]";
        }
      }
    }
  }
  EXPECT_GT(checked, 10000) << op.name;
}

auto always2 = [](double, double) { return true; };

TEST(Interval, ArithmeticEnclosesSamplesOnRandomBoxPairs) {
  const std::vector<BinaryCase> cases = {
      {"add", [](Interval a, Interval b) { return a + b; },
       [](double x, double y) { return x + y; }, always2},
      {"sub", [](Interval a, Interval b) { return a - b; },
       [](double x, double y) { return x - y; }, always2},
      {"mul", [](Interval a, Interval b) { return a * b; },
       [](double x, double y) { return x * y; }, always2},
      {"div", [](Interval a, Interval b) { return a / b; },
       [](double x, double y) { return x / y; }, [](double, double y) { return y != 0; }},
      {"min", [](Interval a, Interval b) { return min(a, b); },
       [](double x, double y) { return std::min(x, y); }, always2},
      {"max", [](Interval a, Interval b) { return max(a, b); },
       [](double x, double y) { return std::max(x, y); }, always2},
      {"pow", [](Interval a, Interval b) { return pow(a, b); },
       [](double x, double y) { return std::pow(x, y); },
       [](double x, double y) { return x > 0 || (x == 0 && y > 0); }},
  };
  for (const BinaryCase& c : cases) checkBinary(c);
}

TEST(Interval, Atan2EnclosesSamplesIncludingBoxesOnTheBranchCutAndOrigin) {
  checkBinary({"atan2", [](Interval y, Interval x) { return atan2(y, x); },
               [](double y, double x) { return std::atan2(y, x); }, always2});
  // Explicit boxes around the cut: touching from above, from below, crossing, at the origin.
  for (Interval y : {Interval(0, 1), Interval(-1, 0), Interval(-1, 1), Interval(-1e-9, 1e-9)}) {
    for (Interval x : {Interval(-2, -1), Interval(-1, 0), Interval(-1, 1)}) {
      const Interval r = atan2(y, x);
      EXPECT_LE(r.lo, -M_PI);
      EXPECT_GE(r.hi, M_PI);
      EXPECT_TRUE(r.contains(std::atan2(-0.0, x.lo)));
    }
  }
}

TEST(Interval, SinAndCosDetectExtremaInsideTheBox) {
  EXPECT_EQ(sin(Interval(0, M_PI)).hi, 1);
  EXPECT_LT(sin(Interval(0, M_PI)).lo, 1e-15);
  EXPECT_GT(sin(Interval(0.1, 0.2)).lo, 0.09);
  EXPECT_LT(sin(Interval(0.1, 0.2)).hi, 0.2);
  EXPECT_EQ(cos(Interval(3, 3.3)).lo, -1);
  EXPECT_LT(cos(Interval(3, 3.3)).hi, -0.98);
  EXPECT_EQ(cos(Interval(-0.1, 0.1)).hi, 1);
  // A box between two extrema gets no extremum, also far from 0.
  const double k = 1000 * M_PI;
  EXPECT_LT(sin(Interval(k + 0.1, k + 0.2)).hi, 0.21);
  EXPECT_GT(sin(Interval(k + 0.1, k + 0.2)).lo, 0.09);
  EXPECT_EQ(sin(Interval(-kInf, 0)).lo, -1);
  EXPECT_EQ(sin(Interval(0, 7)).hi, 1);
  EXPECT_EQ(sin(Interval(0, 7)).lo, -1);
}

TEST(Interval, TanIsEntireAcrossAPoleAndTightBetweenPoles) {
  const Interval across = tan(Interval(1.5, 1.6));
  EXPECT_EQ(across.lo, -kInf);
  EXPECT_EQ(across.hi, kInf);
  const Interval between = tan(Interval(0, 1));
  EXPECT_LE(between.lo, 0);
  EXPECT_GT(between.lo, -1e-15);
  EXPECT_NEAR(between.hi, std::tan(1.0), 1e-14);
}

TEST(Interval, DomainFunctionsClipTheirArguments) {
  EXPECT_EQ(sqrt(Interval(-1, 4)).lo, 0);
  EXPECT_NEAR(sqrt(Interval(-1, 4)).hi, 2, 1e-15);
  EXPECT_EQ(log(Interval(0, 1)).lo, -kInf);
  EXPECT_NEAR(asin(Interval(-2, 2)).hi, M_PI_2, 1e-15);
  EXPECT_NEAR(acos(Interval(-2, 2)).hi, M_PI, 1e-15);
  EXPECT_GE(acos(Interval(-2, 2)).lo, 0);
}

TEST(Interval, DivisionByAnIntervalContainingZeroIsEntire) {
  const Interval r = Interval(1, 2) / Interval(-1, 1);
  EXPECT_EQ(r.lo, -kInf);
  EXPECT_EQ(r.hi, kInf);
  EXPECT_EQ((Interval(1, 2) / Interval(0, 1)).hi, kInf);
  const Interval q = Interval(1, 2) / Interval(4, 8);
  EXPECT_LE(q.lo, 0.125);
  EXPECT_GE(q.hi, 0.5);
  EXPECT_LT(q.hi, 0.5 + 1e-15);
}

TEST(Interval, PowersOfBoxesStraddlingZero) {
  const Interval even = powInt(Interval(-2, 3), 2);
  EXPECT_LE(even.lo, 0);
  EXPECT_GE(even.lo, -1e-300);
  EXPECT_GE(even.hi, 9);
  const Interval odd = powInt(Interval(-2, 3), 3);
  EXPECT_LE(odd.lo, -8);
  EXPECT_GE(odd.hi, 27);
  EXPECT_EQ(powInt(Interval(-2, 3), -1).lo, -kInf);
  const Interval neg_even = powInt(Interval(-2, 3), -2);
  EXPECT_EQ(neg_even.hi, kInf);
  EXPECT_GT(neg_even.lo, 0.1);
  EXPECT_LE(neg_even.lo, 1.0 / 9);
}

TEST(Interval, SignsSurviveRoundingAndExactZerosStayExact) {
  // sqrt(x^2 + y^2) over a box around the origin must not look like a domain error.
  const Interval s = sqr(Interval(-1, 1)) + sqr(Interval(-2, 0.5));
  EXPECT_EQ(s.lo, 0);
  EXPECT_EQ((Interval(0, 1) * Interval(0, 3)).lo, 0);
  EXPECT_EQ((Interval(-2, -1) * Interval(-3, 0)).lo, 0);
  EXPECT_EQ((Interval(-2, 0) * Interval(0, 3)).hi, 0);
  EXPECT_EQ((Interval(0, 1) - Interval(-1, 0)).lo, 0);
  const Interval z = Interval(0.0) * Interval(0.3, 0.7) + Interval(0.0);
  EXPECT_EQ(z.lo, 0);
  EXPECT_EQ(z.hi, 0);
  const Interval x(0.1, 0.2);
  EXPECT_EQ((x + Interval(0.0)).lo, x.lo);
  EXPECT_EQ((x - Interval(0.0)).hi, x.hi);
  EXPECT_LT((Interval(-1, 0.5) + Interval(0.25)).lo, -0.75);  // mixed signs: still outward
}

TEST(Interval, ZeroTimesEntireIsZeroAndRoundingIsOutward) {
  const Interval z = Interval(0) * Interval::entire();
  EXPECT_LE(z.lo, 0);
  EXPECT_GE(z.hi, 0);
  EXPECT_GT(z.lo, -1e-300);
  const Interval s = Interval(0.1) + Interval(0.2);
  EXPECT_LT(s.lo, 0.1 + 0.2);
  EXPECT_GT(s.hi, 0.1 + 0.2);
  EXPECT_TRUE(abs(Interval(-3, 2)).lo == 0 && abs(Interval(-3, 2)).hi == 3);
  EXPECT_TRUE(min(Interval(1, 5), Interval(2, 3)).lo == 1 &&
              min(Interval(1, 5), Interval(2, 3)).hi == 3);
  EXPECT_TRUE(max(Interval(1, 5), Interval(2, 3)).lo == 2 &&
              max(Interval(1, 5), Interval(2, 3)).hi == 5);
}

}  // namespace
}  // namespace lc::runtime
