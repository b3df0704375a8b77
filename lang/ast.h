#pragma once
// The parse tree of a .lc spec (docs/language.md). Every node carries the SourceRange of the
// text it came from, so the resolver and the compiler can locate every diagnostic. The tree is
// purely syntactic: names are not resolved, shapes and units not checked, numbers not converted
// (30deg stays 30 with Unit::kDeg). Only the parser builds it; it owns its nodes.
//
// Expressions are one tagged struct (Expr, switch on Expr::kind); items are a std::variant of
// one struct per item kind (std::visit or std::get_if on Item::node), in source order.

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "lang/source_file.h"

namespace lc::lang {

// ---------------------------------------------------------------------------------------------
// Expressions

enum class ExprKind : uint8_t {
  kNumber,  ///< number, unit (deg/rad/none)
  kBool,    ///< true / false (setting values such as `export_cells = true`)
  kString,  ///< text (decoded, no quotes): setting values such as `directory = "out/x"`
  kName,    ///< text: a name (q, t, goal, frozen, fast, ...)
  kUnary,   ///< unary_op, args = [operand]
  kBinary,  ///< binary_op, args = [lhs, rhs]
  kCall,    ///< text = callee name (op_range = its range), args = arguments
  kIndex,   ///< args = [base, i] or [base, i, j] (1-based, as written); op_range = '[' .. ']'
  kVector,  ///< args = elements of [a, b, c]. A matrix is a vector of row vectors:
            ///< [[1, 2], [3, 4]] (the resolver checks that the rows have equal length)
  kIf,      ///< if c then a else b: args = [c, a, b]
  kRange,   ///< lo..hi (inclusive): args = [lo, hi]; only in `joints` and `for` clauses
  kError,   ///< a syntax error was reported here; the parser went on (never reaches a
            ///< compiler when the parse had errors)
};

enum class Unit : uint8_t { kNone, kDeg, kRad };

enum class UnaryOp : uint8_t { kNeg, kNot };

/// Binary operators; their facts (token, spelling, precedence, kind) are the rows of
/// lang/operators.h. Comparisons build constraints; kEq is only meaningful in faults (the
/// lowering rejects it elsewhere). There is no '!=' (the parser reports it).
enum class BinaryOp : uint8_t {
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kLess,
  kLessEq,
  kGreater,
  kGreaterEq,
  kEq,
  kAnd,
  kOr,
};

/// The tallest expression tree the parser accepts (recursive walks stay shallow).
inline constexpr uint32_t kMaxExprHeight = 256;

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
  ExprKind kind = ExprKind::kError;
  SourceRange range;     ///< the whole expression, e.g. "norm(p - goal)"
  SourceRange op_range;  ///< kUnary/kBinary: the operator; kCall: the callee name; kIndex:
                         ///< the brackets "[i]"; otherwise == range
  // kNumber
  double number = 0;  ///< the value as written (30deg -> 30, Unit::kDeg)
  Unit unit = Unit::kNone;
  bool is_integer = false;  ///< written with digits only (no '.', no exponent, no unit)
  // kBool
  bool boolean = false;
  // kName, kCall (callee), kString (decoded contents)
  std::string text;
  UnaryOp unary_op = UnaryOp::kNeg;
  BinaryOp binary_op = BinaryOp::kAdd;
  std::vector<ExprPtr> args;  ///< operands, see ExprKind
  /// 1 + the tallest operand's height (1 for a leaf). The parser rejects expressions taller
  /// than kMaxExprHeight, so recursive walks over any tree it returns are bounded.
  uint32_t height = 1;

  const Expr& arg(std::size_t i) const { return *args[i]; }
};

// ---------------------------------------------------------------------------------------------
// Items (top-level declarations and blocks)

struct Ident {
  std::string text;
  SourceRange range;
};

/// `name = value` inside grid / settings / output blocks and after `path ... from ...`; a
/// per-joint setting names its joint between them: `range q1 = [-90deg, 90deg]`.
struct Setting {
  Ident key;
  Ident joint;    ///< `range q1 = [..]`: the joint a per-joint setting is for (else empty)
  ExprPtr value;  ///< an expression, a name (fast, certified), a string or true/false
  SourceRange range;
};

/// robot NAME = "path"   (path relative to the spec's folder)
/// robot NAME = "x.urdf" { base = "link0"  tip = "hand" }   (a URDF's chain; options optional)
struct RobotItem {
  Ident name;
  std::string path;  ///< decoded
  SourceRange path_range;
  std::vector<Setting> options;  ///< the { ... } after the path, if any
};

/// joints 1..5  |  joints 1, 2, 4..6   (1-based robot joint numbers, or joint names)
struct JointsItem {
  std::vector<ExprPtr> entries;  ///< each a kRange or a single expression
};

/// param NAME = expr   (overridable with --set NAME=value)
struct ParamItem {
  Ident name;
  ExprPtr value;
};

/// let NAME = expr
struct LetItem {
  Ident name;
  ExprPtr value;
};

/// def NAME(a, b) = expr
struct DefItem {
  Ident name;
  std::vector<Ident> params;
  ExprPtr body;
};

/// task { one constraint per line }   (the lines are joined by `and`)
struct TaskItem {
  std::vector<ExprPtr> constraints;
};

/// `for VAR in lo..hi` in a fault template.
struct ForClause {
  Ident var;
  ExprPtr range;  ///< kRange
};

/// fault NAME { constraints }                       static fault (has_block)
/// fault frozen(2, 3)                               anchored fault (has_args)
/// fault frozen(j) for j in 1..5                    template: one fault per binding
/// fault frozen(j, k) for j in 1..5, k in j+1..5    nested clauses, left to right
/// The grammar allows args, for-clauses and a block together; the resolver decides what is
/// meaningful (frozen(...) is anchored; a block is static).
struct FaultItem {
  Ident name;
  bool has_args = false;
  std::vector<ExprPtr> args;
  std::vector<ForClause> fors;
  bool has_block = false;
  std::vector<ExprPtr> constraints;  ///< lines of the block, joined by `and`
};

/// grid { n_d = 20  origin = -180deg  containment = certified  split_depth = 8 }
struct GridItem {
  std::vector<Setting> settings;
};

/// settings { horizon = 1  goal_tol = 1e-6  joint_limits = true }
struct SettingsItem {
  std::vector<Setting> settings;
};

/// output { directory = "out/puma560"  export_cells = true }
struct OutputItem {
  std::vector<Setting> settings;
};

/// perf { expr }  |  perf = expr   (an expression of Lw, util, util_hi, ...)
struct PerfItem {
  ExprPtr value;
};

/// path NAME from [a, b, c] [snap_max = 2 ...]   (start in degrees unless written rad)
struct PathItem {
  Ident name;
  ExprPtr start;
  ExprPtr end;                   ///< `to [..]`, or null (V0 by perf)
  std::vector<Setting> options;  ///< e.g. snap_max (in cell widths)
};

/// baseline joint_interpolated [to expr]
struct BaselineItem {
  Ident method;
  ExprPtr target;  ///< null unless `to [..]` is written
};

using ItemNode =
    std::variant<RobotItem, JointsItem, ParamItem, LetItem, DefItem, TaskItem, FaultItem, GridItem,
                 SettingsItem, OutputItem, PerfItem, PathItem, BaselineItem>;

struct Item {
  SourceRange range;    ///< the whole item, keyword to end (closing brace included)
  SourceRange keyword;  ///< the leading keyword ("task", "fault", ...)
  ItemNode node;
};

struct SpecAst {
  const SourceFile* file = nullptr;
  std::vector<Item> items;  ///< in source order
};

/// A readable S-expression dump of the tree, one item per line (tests, --dump-ast), e.g.
///   (param goal (vector 55 (- 430) 1472))
/// With `ranges`, each node is followed by @begin-end (byte offsets).
std::string dumpAst(const SpecAst& ast, bool ranges = false);
std::string dumpExpr(const Expr& expr, bool ranges = false);

}  // namespace lc::lang
