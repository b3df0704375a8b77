#pragma once
// The binary operators: one row per BinaryOp with every fact the parser, the tree dump and the
// lowering need (Lua's priority[]), so a new operator is one row here plus its lowering.

#include <cstddef>
#include <cstdint>
#include <iterator>

#include "lang/ast.h"
#include "lang/token.h"

namespace lc::lang {

enum class OperatorKind : uint8_t {
  kArithmetic,  ///< + - * / ^: a value
  kComparison,  ///< < <= > >= ==: a literal of a constraint
  kLogical,     ///< and, or: combines constraints
};

struct BinaryOpInfo {
  BinaryOp op;
  TokenKind token;
  const char* spelling;  ///< as written, for messages and dumps
  /// Precedence climbing: an operator extends an operand while its left priority exceeds the
  /// caller's limit, and parses its right operand with the right priority. Left-associative
  /// operators have left == right; `^` is right-associative (right < left).
  int left_priority;
  int right_priority;
  OperatorKind kind;
  /// Comparisons: the literal is lhs - rhs <= 0 (<, <=, ==) rather than rhs - lhs <= 0.
  bool lhs_below = false;
  /// Comparisons: < and >, strict where the boundary matters (`if` conditions).
  bool strict = false;
};

/// In BinaryOp order (checked below), loosest first within each kind.
inline constexpr BinaryOpInfo kBinaryOps[] = {
    {BinaryOp::kAdd, TokenKind::kPlus, "+", 5, 5, OperatorKind::kArithmetic},
    {BinaryOp::kSub, TokenKind::kMinus, "-", 5, 5, OperatorKind::kArithmetic},
    {BinaryOp::kMul, TokenKind::kStar, "*", 6, 6, OperatorKind::kArithmetic},
    {BinaryOp::kDiv, TokenKind::kSlash, "/", 6, 6, OperatorKind::kArithmetic},
    // Unary '-' sits between '*' and '^' (kNegPriority): `-x^2` is `-(x^2)`, `2^-1` is 2^(-1).
    {BinaryOp::kPow, TokenKind::kCaret, "^", 9, 8, OperatorKind::kArithmetic},
    {BinaryOp::kLess, TokenKind::kLess, "<", 4, 4, OperatorKind::kComparison, true, true},
    {BinaryOp::kLessEq, TokenKind::kLessEq, "<=", 4, 4, OperatorKind::kComparison, true, false},
    {BinaryOp::kGreater, TokenKind::kGreater, ">", 4, 4, OperatorKind::kComparison, false, true},
    {BinaryOp::kGreaterEq, TokenKind::kGreaterEq, ">=", 4, 4, OperatorKind::kComparison, false,
     false},
    {BinaryOp::kEq, TokenKind::kEqEq, "==", 4, 4, OperatorKind::kComparison, true, false},
    // `not` sits between 'and' and the comparisons (kNotPriority): `not a < b` is `not (a < b)`.
    {BinaryOp::kAnd, TokenKind::kAnd, "and", 2, 2, OperatorKind::kLogical},
    {BinaryOp::kOr, TokenKind::kOr, "or", 1, 1, OperatorKind::kLogical},
};

/// The operand priorities of the prefix operators (see BinaryOpInfo::left_priority).
inline constexpr int kNotPriority = 3;
inline constexpr int kNegPriority = 7;

constexpr bool binaryOpsInEnumOrder() {
  for (std::size_t i = 0; i < std::size(kBinaryOps); ++i) {
    if (static_cast<std::size_t>(kBinaryOps[i].op) != i) return false;
  }
  return std::size(kBinaryOps) == static_cast<std::size_t>(BinaryOp::kOr) + 1;
}
static_assert(binaryOpsInEnumOrder(), "kBinaryOps needs one row per BinaryOp, in enum order");

constexpr const BinaryOpInfo& binaryOpInfo(BinaryOp op) {
  return kBinaryOps[static_cast<std::size_t>(op)];
}

/// "+", "<=", "and", ...
constexpr const char* binaryOpSpelling(BinaryOp op) { return binaryOpInfo(op).spelling; }

/// The row of the binary operator token `kind`, or nullptr. `!=` parses as `==` (so the
/// parser stays in step after reporting it).
constexpr const BinaryOpInfo* binaryOpOfToken(TokenKind kind) {
  if (kind == TokenKind::kBangEq) return &binaryOpInfo(BinaryOp::kEq);
  for (const BinaryOpInfo& row : kBinaryOps) {
    if (row.token == kind) return &row;
  }
  return nullptr;
}

/// True if e is a comparison (a < b, a <= b, ..., a == b).
inline bool isComparison(const Expr& e) {
  return e.kind == ExprKind::kBinary && binaryOpInfo(e.binary_op).kind == OperatorKind::kComparison;
}

}  // namespace lc::lang
