// The op table (ir/op_table.h) against scalar evaluation (ir/scalar_ops.h): every fact a row
// states is checked on sampled operands, in both directions where the fact is exact (a flag
// that is set must be needed somewhere, one that is clear must never be).

#include "ir/op_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "ir/scalar_ops.h"
#include "ir/units.h"

namespace lc::runtime {
namespace {

/// Finite operands: signs, both zeros, the edges of the domains, a tie or two.
const std::vector<double> kFinite = {-2, -1, -0.5, -0.0, 0.0, 0.5, 1, 2, 3};
/// powi exponents.
const std::vector<int32_t> kExponents = {-3, -2, -1, 0, 1, 2, 3};

struct Args {
  double a, b, c;
  int32_t n;
};

/// Evaluates op on args; powi takes its exponent from n, every other op ignores n.
double eval(Op op, const Args& x) { return applyOp(op, x.a, x.b, x.c, static_cast<uint32_t>(x.n)); }

/// Every combination of sampled values for the op's operands (the exponent too for powi).
std::vector<Args> samples(Op op, const std::vector<double>& values) {
  const OpInfo& info = opInfo(op);
  const std::vector<double> unused = {0.0};
  const auto& as = info.arity > 0 ? values : unused;
  const auto& bs = info.arity > 1 ? values : unused;
  const auto& cs = info.arity > 2 ? values : unused;
  const std::vector<int32_t> n0 = {0};
  const auto& ns = info.immediate_b ? kExponents : n0;
  std::vector<Args> out;
  for (double a : as)
    for (double b : bs)
      for (double c : cs)
        for (int32_t n : ns) out.push_back({a, b, c, n});
  return out;
}

double& operand(Args& x, int k) { return k == 0 ? x.a : k == 1 ? x.b : x.c; }

bool sameValue(double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }

std::string show(Op op, const Args& x) {
  return std::string(opName(op)) + "(" + std::to_string(x.a) + ", " + std::to_string(x.b) + ", " +
         std::to_string(x.c) + "; n=" + std::to_string(x.n) + ")";
}

TEST(OpTable, OneRowPerOpWithWellFormedFacts) {
  EXPECT_EQ(kOpCount, static_cast<int>(Op::kGate) + 1);
  std::set<std::string> names;
  for (int i = 0; i < kOpCount; ++i) {
    const Op op = kAllOps[i];
    const OpInfo& info = opInfo(op);
    EXPECT_EQ(static_cast<int>(op), i);
    EXPECT_TRUE(names.insert(info.name).second) << "duplicate name " << info.name;
    EXPECT_FALSE(std::string(info.name).empty());
    EXPECT_GE(info.arity, 0);
    EXPECT_LE(info.arity, 3);
    EXPECT_EQ(info.absorbs >> info.arity, 0) << info.name << " absorbs at an operand it lacks";
    if (info.immediate_b) {
      EXPECT_EQ(info.arity, 1) << info.name;
    }
    if (info.commutative) {
      EXPECT_EQ(info.arity, 2) << info.name;
    }
    if (info.conditional) {
      EXPECT_GE(info.arity, 2) << info.name;
    }
    if (info.conditional) {
      EXPECT_EQ(info.smoothness, Smoothness::kJumps) << info.name;
    }
  }
  EXPECT_STREQ(opName(Op::kAtan2), "atan2");
  EXPECT_EQ(operandCount(Op::kSelect), 3);
}

TEST(OpTable, ArityIsTheOperandsScalarEvaluationReads) {
  for (Op op : kAllOps) {
    const OpInfo& info = opInfo(op);
    // Operands beyond the arity (and powi's b as a double) never change the result.
    // Const and var return a (the value loaded from the pool or the variables).
    const int first_unused = std::max(info.arity, 1);
    for (const Args& x : samples(op, kFinite)) {
      const double v = eval(op, x);
      for (int k = first_unused; k < 3; ++k) {
        if (info.immediate_b && k == 1) continue;  // b is the exponent n, sampled separately
        for (double other : {-7.0, 0.25, kInf, kNaN}) {
          Args y = x;
          operand(y, k) = other;
          EXPECT_TRUE(sameValue(eval(op, y), v)) << show(op, y) << " reads operand " << k;
        }
      }
    }
    // Every operand within the arity changes the result somewhere (slot ops only: const and
    // var read a pool index or a variable index, not a slot).
    for (int k = 0; k < info.arity; ++k) {
      bool changes = false;
      for (const Args& x : samples(op, kFinite)) {
        Args y = x;
        operand(y, k) += 0.25;
        changes |= !sameValue(eval(op, x), eval(op, y));
      }
      EXPECT_TRUE(changes) << opName(op) << " never reads operand " << k;
    }
  }
}

TEST(OpTable, CommutativeOpsGiveEqualResultsWithSwappedOperands) {
  std::vector<double> values = kFinite;
  for (double v : {kInf, -kInf, kNaN, 1e308}) values.push_back(v);
  for (Op op : kAllOps) {
    const OpInfo& info = opInfo(op);
    if (info.arity != 2) continue;
    bool all_equal = true;
    for (const Args& x : samples(op, values)) {
      const Args swapped{x.b, x.a, x.c, x.n};
      const bool equal = sameValue(eval(op, x), eval(op, swapped));
      if (info.commutative) {
        EXPECT_TRUE(equal) << show(op, x);
      }
      all_equal &= equal;
    }
    if (!info.commutative) {
      EXPECT_FALSE(all_equal) << opName(op) << " commutes: say so";
    }
  }
}

/// Where std::pow extends the real power the tape's pow stands for (Domain::kPowBase): a
/// negative base to an integer power, and 0^0 = 1.
bool libmExtendsPow(Op op, const Args& x) {
  return op == Op::kPow && ((x.a < 0 && x.b == std::trunc(x.b)) || (x.a == 0 && x.b == 0));
}

TEST(OpTable, DomainIsWhereScalarEvaluationIsDefined) {
  std::vector<double> values = kFinite;
  for (double v : {1e300, -1e300, 1.5, -1.5, 1e-300}) values.push_back(v);
  for (Op op : kAllOps) {
    for (const Args& x : samples(op, values)) {
      const double v = eval(op, x);
      if (inDomain(op, x.a, x.b, x.n)) {
        EXPECT_FALSE(std::isnan(v)) << show(op, x) << " is NaN inside the domain";
      } else if (!libmExtendsPow(op, x)) {
        EXPECT_FALSE(std::isfinite(v)) << show(op, x) << " is finite outside the domain";
      }
    }
  }
}

TEST(OpTable, AbsorbingOperandsAreExactlyThoseWhereNonFiniteValuesCanVanish) {
  for (Op op : kAllOps) {
    const OpInfo& info = opInfo(op);
    for (int k = 0; k < info.arity; ++k) {
      bool vanishes = false;
      for (const Args& x : samples(op, kFinite)) {
        for (double bad : {kInf, -kInf, kNaN}) {
          Args y = x;
          operand(y, k) = bad;
          vanishes |= std::isfinite(eval(op, y));
        }
      }
      const bool listed = (info.absorbs >> k) & 1;
      EXPECT_EQ(listed, vanishes) << opName(op) << " operand " << k
                                  << (vanishes ? ": a non-finite value vanishes, not listed"
                                               : ": listed, but never vanishes");
    }
  }
}

TEST(OpTable, RangeBoundsHoldForFiniteOperands) {
  std::vector<double> values = kFinite;
  for (double v : {1e300, -1e300, 1e-300, 1.5707963267948966, 1e16, -7.25}) values.push_back(v);
  for (Op op : kAllOps) {
    const double bound = opInfo(op).range_bound;
    if (!(bound < kInf)) continue;
    for (const Args& x : samples(op, values)) {
      const double v = eval(op, x);
      EXPECT_TRUE(std::fabs(v) <= bound) << show(op, x) << " = " << v << " beyond " << bound;
    }
  }
}

/// Smoothness from one-sided difference quotients at interior points of the domain: a smooth
/// op's left and right quotients agree everywhere, a kinked op's differ somewhere while it
/// stays continuous, an op with jumps jumps somewhere.
TEST(OpTable, SmoothnessMatchesDifferenceQuotients) {
  constexpr double h = 1e-6;
  for (Op op : kAllOps) {
    const OpInfo& info = opInfo(op);
    if (info.arity == 0) continue;
    bool kink = false, jump = false;
    for (const Args& x : samples(op, kFinite)) {
      for (int k = 0; k < info.arity; ++k) {
        Args lo = x, hi = x;
        operand(lo, k) -= h;
        operand(hi, k) += h;
        if (!inDomain(op, lo.a, lo.b, lo.n) || !inDomain(op, x.a, x.b, x.n) ||
            !inDomain(op, hi.a, hi.b, hi.n)) {
          continue;  // a domain boundary, not its interior
        }
        const double f0 = eval(op, x), fl = eval(op, lo), fh = eval(op, hi);
        const double step = std::max(std::fabs(fh - f0), std::fabs(f0 - fl));
        if (!(step < 1e-3)) {
          jump = true;
          continue;
        }
        const double dl = (f0 - fl) / h, dr = (fh - f0) / h;
        if (std::fabs(dl - dr) > 1e-4 * (1 + std::fabs(dl) + std::fabs(dr))) kink = true;
      }
    }
    switch (info.smoothness) {
      case Smoothness::kSmooth:
        EXPECT_FALSE(kink || jump) << opName(op) << " is not smooth";
        break;
      case Smoothness::kKinks:
        EXPECT_TRUE(kink) << opName(op) << " has no kink";
        EXPECT_FALSE(jump) << opName(op) << " jumps";
        break;
      case Smoothness::kJumps:
        EXPECT_TRUE(jump) << opName(op) << " never jumps";
        break;
    }
  }
}

}  // namespace
}  // namespace lc::runtime
