#include "lang/value_ops.h"

#include <charconv>
#include <cmath>
#include <numbers>

namespace lc::lang {

using runtime::Op;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

constexpr const char* kAngleHint =
    "; multiply the plain number by 1deg or 1rad to say it is an angle";
constexpr const char* kToNumberHint = "; divide the angle by 1deg or 1rad to make it a number";

/// Dimension of a * b, or nullptr-free message on a mismatch.
bool mulDim(Dim a, Dim b, Dim* out, std::string* message) {
  if (a == Dim::kFree) {
    *out = b;
    return true;
  }
  if (b == Dim::kFree) {
    *out = a;
    return true;
  }
  if (a == Dim::kAngle || b == Dim::kAngle) {
    const Dim other = a == Dim::kAngle ? b : a;
    if (other == Dim::kScalar) {
      *out = Dim::kAngle;
      return true;
    }
    *message = std::string("cannot multiply an angle and ") + dimPhrase(other) + kToNumberHint;
    if (other == Dim::kAngle) *message = std::string("cannot multiply two angles") + kToNumberHint;
    return false;
  }
  if (a == Dim::kLength && b == Dim::kLength) {
    *out = Dim::kScalar;
    return true;
  }
  *out = (a == Dim::kLength || b == Dim::kLength) ? Dim::kLength : Dim::kScalar;
  return true;
}

/// Dimension of a / b.
bool divDim(Dim a, Dim b, Dim* out, std::string* message) {
  if (b == Dim::kFree) {
    *out = a;
    return true;
  }
  if (b == Dim::kAngle) {
    if (a == Dim::kAngle) {
      *out = Dim::kScalar;
      return true;
    }
    *message = std::string("cannot divide ") + dimPhrase(a) + " by an angle" + kToNumberHint;
    return false;
  }
  if (a == Dim::kAngle) {
    if (b == Dim::kScalar) {
      *out = Dim::kAngle;
      return true;
    }
    *message = std::string("cannot divide an angle by ") + dimPhrase(b) + kToNumberHint;
    return false;
  }
  if (a == Dim::kLength && b == Dim::kScalar) {
    *out = Dim::kLength;
    return true;
  }
  *out = Dim::kScalar;  // length/length, x/length, plain/plain
  return true;
}

}  // namespace

std::string formatNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void ValueOps::error(SourceRange range, std::string message) {
  diags_.error(file_, range, std::move(message));
}

Elem ValueOps::withDim(Elem e, Dim d) {
  if (e.dim != Dim::kFree || d == Dim::kFree) return e;
  double v = 0;
  if (d == Dim::kAngle && dag_.isConstant(e.node, &v)) return {dag_.constant(v * kDegToRad), d};
  // A number without unit that is not a constant: `if c then 30 else 45` chose between two.
  if (d == Dim::kAngle) return {dag_.binary(Op::kMul, e.node, dag_.constant(kDegToRad)), d};
  return {e.node, d};
}

bool ValueOps::unify(Elem& a, Elem& b, const char* verb, Site s) {
  if (a.dim == b.dim) return true;
  if (a.dim == Dim::kFree) {
    a = withDim(a, b.dim);
    return true;
  }
  if (b.dim == Dim::kFree) {
    b = withDim(b, a.dim);
    return true;
  }
  const bool angle = a.dim == Dim::kAngle || b.dim == Dim::kAngle;
  const Dim other = a.dim == Dim::kAngle ? b.dim : a.dim;
  if (!angle) {
    // A length next to a plain number: lcrun cannot tell a ratio from millimetres, so it
    // accepts it (the result is a length).
    a.dim = b.dim = Dim::kLength;
    return true;
  }
  std::string message =
      std::string(verb) == "subtract"
          ? std::string("cannot subtract ") + dimPhrase(b.dim) + " from " + dimPhrase(a.dim)
          : std::string("cannot ") + verb + " " + dimPhrase(a.dim) + " and " + dimPhrase(b.dim);
  if (other == Dim::kScalar) message += kAngleHint;
  error(s.range, message);
  return false;
}

bool ValueOps::checkConstantDomain(Op op, NodeId a, NodeId b, Site s) {
  double x = 0, y = 0;
  const bool ca = dag_.isConstant(a, &x);
  const bool cb = runtime::operandCount(op) >= 2 && dag_.isConstant(b, &y);
  std::string message;
  const std::string name = runtime::opName(op);
  switch (runtime::opInfo(op).domain) {
    case runtime::Domain::kAll:
    case runtime::Domain::kNoPole:
      break;  // tan of a double is finite
    case runtime::Domain::kNonZeroB:
      if (cb && y == 0) message = "division by zero";
      break;
    case runtime::Domain::kNonNegativeA:
      if (ca && x < 0) message = name + " of a negative number (" + formatNumber(x) + ")";
      break;
    case runtime::Domain::kPositiveA:
      if (ca && x <= 0) message = name + " of a number <= 0 (" + formatNumber(x) + ")";
      break;
    case runtime::Domain::kUnitA:
      if (ca && (x < -1 || x > 1)) {
        message = name + " of a number outside [-1, 1] (" + formatNumber(x) + ")";
      }
      break;
    case runtime::Domain::kPowBase:
    case runtime::Domain::kPowIntBase:
      // The language's power also takes a negative base to an integer power (folded to powi).
      if (ca && cb && x < 0 && y != std::floor(y)) {
        message = "negative number (" + formatNumber(x) + ") to a fractional power";
      } else if (ca && cb && x == 0 && y < 0) {
        message = "zero to a negative power (division by zero)";
      }
      break;
  }
  if (message.empty()) return true;
  error(s.range, message);
  return false;
}

Elem ValueOps::nonFinite(Site s, Dim result) {
  error(s.range, "this constant expression is not a finite number (it overflows)");
  return {dag_.constant(0), result};
}

Elem ValueOps::unary(Op op, Elem a, Dim result, Site s) {
  if (!checkConstantDomain(op, a.node, a.node, s)) return {dag_.constant(0), result};
  const NodeId n = dag_.unary(op, a.node, s.origin);
  // The Dag folds constants only to finite results: a constant operand with a non-constant
  // result overflowed (exp(1000)).
  if (dag_.isConstant(a.node) && !dag_.isConstant(n)) return nonFinite(s, result);
  return {n, result};
}

Elem ValueOps::binary(Op op, Elem a, Elem b, Dim result, Site s) {
  if (!checkConstantDomain(op, a.node, b.node, s)) return {dag_.constant(0), result};
  const NodeId n = dag_.binary(op, a.node, b.node, s.origin);
  if (dag_.isConstant(a.node) && dag_.isConstant(b.node) && !dag_.isConstant(n)) {
    return nonFinite(s, result);
  }
  return {n, result};
}

std::optional<Elem> ValueOps::addElems(Elem a, Elem b, bool subtract, const char* verb, Site s) {
  if (!unify(a, b, verb, s)) return std::nullopt;
  return binary(subtract ? Op::kSub : Op::kAdd, a, b, a.dim, s);
}

std::optional<Elem> ValueOps::mulElems(Elem a, Elem b, Site s) {
  Dim d;
  std::string message;
  if (!mulDim(a.dim, b.dim, &d, &message)) {
    error(s.range, message);
    return std::nullopt;
  }
  return binary(Op::kMul, a, b, d, s);
}

Value ValueOps::neg(const Value& a, Site s) {
  if (!a.ok()) return a;
  Value r = a;
  for (Elem& e : r.elems) e = unary(Op::kNeg, e, e.dim, s);
  return r;
}

Value ValueOps::additive(const Value& a, const Value& b, bool subtract, Site s) {
  if (!a.ok() || !b.ok()) return Value::error();
  const char* verb = subtract ? "subtract" : "add";
  if (!a.sameShape(b)) {
    error(s.range, subtract ? "cannot subtract " + b.shapePhrase() + " from " + a.shapePhrase()
                            : "cannot add " + a.shapePhrase() + " and " + b.shapePhrase());
    return Value::error();
  }
  Value r = a;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto e = addElems(a.elems[i], b.elems[i], subtract, verb, s);
    if (!e) return Value::error();
    r.elems[i] = *e;
  }
  return r;
}

Value ValueOps::mul(const Value& a, const Value& b, Site s) {
  if (!a.ok() || !b.ok()) return Value::error();
  if (a.isScalar() || b.isScalar()) {
    const Value& scalar = a.isScalar() ? a : b;
    Value r = a.isScalar() ? b : a;
    for (Elem& e : r.elems) {
      const auto p = a.isScalar() ? mulElems(scalar.elem(), e, s) : mulElems(e, scalar.elem(), s);
      if (!p) return Value::error();
      e = *p;
    }
    return r;
  }
  if (a.isVector() && b.isVector()) {
    error(s.range, "cannot multiply two vectors; use dot(a, b) or cross(a, b)");
    return Value::error();
  }
  if (a.isMatrix() && a.cols == b.rows) return matrixProduct(a, b, s);
  error(s.range, "cannot multiply " + a.shapePhrase() + " by " + b.shapePhrase() +
                     (a.isMatrix() ? " (sizes do not match)" : ""));
  return Value::error();
}

Value ValueOps::matrixProduct(const Value& a, const Value& b, Site s) {
  const uint32_t n = a.rows, m = b.isVector() ? 1 : b.cols, k = a.cols;
  std::vector<Elem> out;
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = 0; j < m; ++j) {
      std::optional<Elem> sum;
      for (uint32_t l = 0; l < k; ++l) {
        const auto p = mulElems(a.elems[i * k + l], b.elems[l * m + j], s);
        if (!p) return Value::error();
        sum = sum ? addElems(*sum, *p, false, "add", s) : p;
        if (!sum) return Value::error();
      }
      out.push_back(*sum);
    }
  }
  return b.isVector() ? Value::vector(std::move(out)) : Value::matrix(n, m, std::move(out));
}

Value ValueOps::div(const Value& a, const Value& b, Site s) {
  if (!a.ok() || !b.ok()) return Value::error();
  if (!b.isScalar()) {
    error(s.range, "cannot divide by " + b.shapePhrase());
    return Value::error();
  }
  Value r = a;
  for (Elem& e : r.elems) {
    Dim d;
    std::string message;
    if (!divDim(e.dim, b.elem().dim, &d, &message)) {
      error(s.range, message);
      return Value::error();
    }
    e = binary(Op::kDiv, e, b.elem(), d, s);
  }
  return r;
}

Value ValueOps::pow(const Value& a, const Value& b, Site s) {
  if (!a.ok() || !b.ok()) return Value::error();
  if (!a.isScalar() || !b.isScalar()) {
    error(s.range, "'^' needs scalars, not " + (a.isScalar() ? b : a).shapePhrase());
    return Value::error();
  }
  const Elem x = a.elem(), y = b.elem();
  if (y.dim == Dim::kAngle || y.dim == Dim::kLength) {
    error(s.range, std::string("the exponent must be a plain number, not ") + dimPhrase(y.dim));
    return Value::error();
  }
  if (x.dim == Dim::kAngle) {
    error(s.range, std::string("cannot raise an angle to a power") + kToNumberHint);
    return Value::error();
  }
  const Dim d = x.dim == Dim::kFree && y.dim == Dim::kFree ? Dim::kFree : Dim::kScalar;
  double e = 0;
  if (dag_.isConstant(y.node, &e) && e == std::floor(e) && std::abs(e) <= 64) {
    double base = 0;
    if (e < 0 && dag_.isConstant(x.node, &base) && base == 0) {
      error(s.range, "zero to a negative power (division by zero)");
      return Value::error();
    }
    const NodeId n = dag_.powInt(x.node, static_cast<int>(e), s.origin);
    if (dag_.isConstant(x.node) && !dag_.isConstant(n)) return Value::scalar(nonFinite(s, d));
    return Value::scalar({n, d});
  }
  return Value::scalar(binary(Op::kPow, x, y, d, s));
}

}  // namespace lc::lang
