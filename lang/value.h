#pragma once
// The compile-time value of an expression: a shaped array (scalar, vector, matrix) of scalar
// DAG nodes, each with a dimension (Dim) for the unit checks. Vectors and matrices are unrolled
// here, so what reaches the DAG is scalar operations only.
//
// Unit rules (docs/language.md "Units"; the checks live in lang/value_ops.cc):
// - kAngle: q, `30deg`, `0.5rad`, asin/acos/atan/atan2 results. Radians inside the DAG; the
//   language reads and prints degrees.
// - kLength: position(q), the translation column of frame(q, k) (mm).
// - kFree: a constant written without a unit (`30`, a param `= [55, -430, 1472]`). It takes
//   the dimension of what it meets: next to an angle (+, -, min, max, comparisons, if
//   branches, sin/cos/tan arguments, angle settings) it is DEGREES.
// - kScalar: any other number (dimensionless or of a unit lcrun does not track: prox, t,
//   sin(x), areas).
// Free values are constant DAG nodes (so "free meets angle" converts by folding), except the
// choice of `if` between two of them, which converts by a product.

#include <cstdint>
#include <string>
#include <vector>

#include "lang/dag.h"

namespace lc::lang {

enum class Dim : uint8_t { kFree, kScalar, kAngle, kLength };

/// "an angle", "a length", "a plain number", ... for messages.
const char* dimPhrase(Dim d);

struct Elem {
  NodeId node = 0;
  Dim dim = Dim::kScalar;
};

struct Value {
  enum class Kind : uint8_t { kError, kScalar, kVector, kMatrix };
  Kind kind = Kind::kError;
  uint32_t rows = 0;        ///< vector: its length; matrix: rows; scalar: 1
  uint32_t cols = 0;        ///< matrix: columns; otherwise 1
  std::vector<Elem> elems;  ///< row-major

  static Value error() { return {}; }
  static Value scalar(Elem e) { return {Kind::kScalar, 1, 1, {e}}; }
  static Value vector(std::vector<Elem> es) {
    const auto n = static_cast<uint32_t>(es.size());
    return {Kind::kVector, n, 1, std::move(es)};
  }
  static Value matrix(uint32_t r, uint32_t c, std::vector<Elem> es) {
    return {Kind::kMatrix, r, c, std::move(es)};
  }

  bool ok() const { return kind != Kind::kError; }
  bool isScalar() const { return kind == Kind::kScalar; }
  bool isVector() const { return kind == Kind::kVector; }
  bool isMatrix() const { return kind == Kind::kMatrix; }
  const Elem& elem() const { return elems[0]; }  ///< the scalar's element
  std::size_t size() const { return elems.size(); }
  bool sameShape(const Value& o) const {
    return kind == o.kind && rows == o.rows && cols == o.cols;
  }
  /// "a scalar", "a vector of 3", "a 4x4 matrix".
  std::string shapePhrase() const;
};

}  // namespace lc::lang
