// Constraints: comparisons become literals h <= 0, and/or keep their tree, and `not` is pushed
// to the literals (De Morgan; not (a <= b) is a >= b). Constraint sets are closed: `<` means
// `<=` and `>` means `>=` (a cell either lies in the closed set or it does not; the boundary
// has no volume), so not (a <= b) is the closed a >= b. An `if` condition chooses a value
// at every point, so there the boundary matters: `<` and `>` are strict (conditionTest).

#include <cmath>
#include <numbers>

#include "lang/lowerer.h"
#include "lang/operators.h"

namespace lc::lang {

using runtime::Op;

namespace {

/// The common angle in radians (pi/6, pi/4, ..., 2 pi) that |v| is within 1% of, or 0. A plain
/// number compared with an angle is degrees, so `q[1] <= 1.57` bounds q[1] by 1.57deg: such a
/// number was probably meant in radians.
double radianLookAlike(double v) {
  constexpr double kPi = std::numbers::pi;
  for (double r : {kPi / 6, kPi / 4, kPi / 3, kPi / 2, 2 * kPi / 3, 3 * kPi / 4, 5 * kPi / 6, kPi,
                   3 * kPi / 2, 2 * kPi}) {
    if (std::abs(std::abs(v) - r) <= 0.01 * r) return v < 0 ? -r : r;
  }
  return 0;
}

}  // namespace

// angle(u, v) <= c with c in [0, pi] holds exactly where u . v >= cos(c) |u| |v| (cos falls
// on [0, pi]; both hold for a zero vector), and c <= angle where u . v <= cos(c) |u| |v|. The
// product form has enclosures that stay tight where atan2's and sqrt's collapse (sqrt's
// derivative is unbounded at a zero cross product), while atan2's is the tighter one where
// u's length is constant but its enclosure is not (a rotation's column). cos(c) is rounded
// outwards (up for <=, down for >=): the literal can only be stricter than written.
std::optional<NodeId> Lowerer::angleLiteral(const Elem& x, const Elem& y, uint32_t origin) {
  double c = 0;
  const bool angle_below = dag_.isConstant(y.node, &c);  // angle - c <= 0
  if (!angle_below && !dag_.isConstant(x.node, &c)) return std::nullopt;
  const auto it = env_.angles.find({&dag_, angle_below ? x.node : y.node});
  if (it == env_.angles.end() || !(c >= 0 && c <= std::numbers::pi)) return std::nullopt;
  const AngleParts& a = it->second;
  // Stricter means a larger cos(c) |u| |v| for <=, a smaller one for >=.
  const double up = angle_below ? 2.0 : -2.0;
  double cos_c = std::nextafter(std::cos(c), up);
  if (a.unit_column) {  // |u| |v| within kUnitSlack of 1: take its stricter end
    const bool larger = angle_below == (cos_c > 0);
    cos_c = std::nextafter(cos_c * (larger ? 1 + kUnitSlack : 1 - kUnitSlack), up);
  }
  const NodeId norms = dag_.binary(Op::kMul, dag_.unary(Op::kSqrt, a.norm2_u, origin),
                                   dag_.unary(Op::kSqrt, a.norm2_v, origin), origin);
  const NodeId bound = dag_.binary(Op::kMul, dag_.constant(cos_c), norms, origin);
  return angle_below ? dag_.binary(Op::kSub, bound, a.dot, origin)
                     : dag_.binary(Op::kSub, a.dot, bound, origin);
}

void Lowerer::warnRadianLookAlike(const Elem& angle, const Elem& plain, const Expr& at) {
  double v = 0;
  if (angle.dim != Dim::kAngle || plain.dim != Dim::kFree || !dag_.isConstant(plain.node, &v)) {
    return;
  }
  const double r = radianLookAlike(v);
  if (r == 0 || !env_.radian_warnings.insert(at.range.begin).second) return;
  env_.diags->warning(env_.file, at.range,
                      "the plain number " + formatNumber(v) +
                          " is compared with an angle, so it means " + formatNumber(v) +
                          "deg; if it is in radians, write " + formatNumber(v) + "rad (about " +
                          formatNumber(std::round(r * 180 / std::numbers::pi)) + "deg)");
}

std::optional<uint32_t> Lowerer::lowerCond(const Expr& e, const Bindings* b,
                                           const LowerContext& ctx, bool negate, CondTree* tree) {
  using Kind = CondTree::Kind;
  if (e.kind == ExprKind::kError) return std::nullopt;
  if (e.kind == ExprKind::kBool) {
    return tree->add({e.boolean != negate ? Kind::kTrue : Kind::kFalse, 0, e.range, {}});
  }
  if (e.kind == ExprKind::kUnary && e.unary_op == UnaryOp::kNot) {
    return lowerCond(e.arg(0), b, ctx, !negate, tree);
  }
  if (e.kind == ExprKind::kBinary &&
      (e.binary_op == BinaryOp::kAnd || e.binary_op == BinaryOp::kOr)) {
    const bool is_and = (e.binary_op == BinaryOp::kAnd) != negate;  // De Morgan
    const Kind kind = is_and ? Kind::kAnd : Kind::kOr;
    const auto lhs = lowerCond(e.arg(0), b, ctx, negate, tree);
    const auto rhs = lowerCond(e.arg(1), b, ctx, negate, tree);
    if (!lhs || !rhs) return std::nullopt;
    CondTree::Node n{kind, 0, e.range, {}};
    for (uint32_t c : {*lhs, *rhs}) {
      // a and (b and c) is one conjunction of three.
      if (tree->nodes[c].kind == kind) {
        const std::vector<uint32_t> grand = tree->nodes[c].children;
        n.children.insert(n.children.end(), grand.begin(), grand.end());
      } else {
        n.children.push_back(c);
      }
    }
    return tree->add(std::move(n));
  }
  if (isComparison(e)) return lowerCompare(e, b, ctx, negate, tree);
  const Value v = lower(e, b, ctx);
  if (v.ok()) {
    error(e.range, "expected a constraint (such as 'prox >= t'), got " +
                       (v.isScalar() ? std::string("a number") : v.shapePhrase()));
  }
  return std::nullopt;
}

std::optional<uint32_t> Lowerer::lowerCompare(const Expr& e, const Bindings* b,
                                              const LowerContext& ctx, bool negate,
                                              CondTree* tree) {
  using Kind = CondTree::Kind;
  const BinaryOp op = e.binary_op;
  if (isComparison(e.arg(0))) {
    error(e.op_range, std::string("comparisons cannot be chained; write 'a ") +
                          binaryOpSpelling(e.arg(0).binary_op) + " b and b " +
                          binaryOpSpelling(op) + " c'");
    return std::nullopt;
  }
  if (op == BinaryOp::kEq && !ctx.allow_eq) {
    error(e.op_range,
          "'==' is only allowed in faults; a task or condition is made of inequalities (<=, >=)");
    return std::nullopt;
  }
  if (op == BinaryOp::kEq && negate) {
    error(e.op_range, "cannot negate '==' (a != b is not a closed set)");
    return std::nullopt;
  }
  Value lhs = lower(e.arg(0), b, ctx);
  Value rhs = lower(e.arg(1), b, ctx);
  if (!lhs.ok() || !rhs.ok()) return std::nullopt;
  // Comparisons take scalars (docs/language.md): `position(q) <= goal` is not "every
  // coordinate", it is a mistake.
  if (!lhs.isScalar() || !rhs.isScalar()) {
    const bool vectors = !lhs.isMatrix() && !rhs.isMatrix();
    error(e.op_range, "cannot compare " + lhs.shapePhrase() + " and " + rhs.shapePhrase() +
                          "; a constraint compares numbers: compare " +
                          (vectors ? "one coordinate, e.g. x_of(a) <= x_of(b), or a distance, "
                                     "e.g. norm(a - b) <= r"
                                   : "single elements, e.g. m[1, 4] <= x"));
    return std::nullopt;
  }
  warnRadianLookAlike(lhs.elem(), rhs.elem(), e.arg(1));
  warnRadianLookAlike(rhs.elem(), lhs.elem(), e.arg(0));
  const Site s = site(e);
  // x <= y with (x, y) = (lhs, rhs) for < and <=, (rhs, lhs) for > and >=; not swaps them.
  const bool swap = binaryOpInfo(op).lhs_below == negate;
  std::vector<uint32_t> lits;
  for (std::size_t i = 0; i < lhs.size(); ++i) {
    Elem x = lhs.elems[i], y = rhs.elems[i];
    if (!ops_.unify(x, y, "compare", s)) return std::nullopt;
    if (swap) std::swap(x, y);
    const bool strict = binaryOpInfo(op).strict != negate;
    const NodeId h = dag_.binary(Op::kSub, x.node, y.node, s.origin);
    const uint32_t lit = tree->add({Kind::kLiteral, h, e.range, {}, strict, x.dim});
    const std::optional<NodeId> product =
        op == BinaryOp::kEq ? std::nullopt : angleLiteral(x, y, s.origin);
    if (!product) {
      lits.push_back(lit);
    } else {
      // Equivalent literals: the or holds where each does, and containment proves it where
      // either form's enclosure does.
      CondTree::Node alt{Kind::kLiteral, *product, e.range, {}, strict, Dim::kScalar};
      alt.alternative = true;
      const uint32_t a = tree->add(std::move(alt));
      lits.push_back(tree->add({Kind::kOr, 0, e.range, {lit, a}}));
    }
    if (op == BinaryOp::kEq) {
      lits.push_back(tree->add({Kind::kLiteral,
                                dag_.binary(Op::kSub, y.node, x.node, s.origin),
                                e.range,
                                {},
                                false,
                                x.dim}));
    }
  }
  if (lits.size() == 1) return lits[0];
  return tree->add({Kind::kAnd, 0, e.range, std::move(lits)});
}

NodeId Lowerer::robustness(const CondTree& tree, uint32_t node) {
  const CondTree::Node& n = tree.nodes[node];
  switch (n.kind) {
    case CondTree::Kind::kLiteral:
      return n.h;
    case CondTree::Kind::kTrue:
      return dag_.constant(-1);
    case CondTree::Kind::kFalse:
      return dag_.constant(1);
    case CondTree::Kind::kAnd:
    case CondTree::Kind::kOr: {
      const Op op = n.kind == CondTree::Kind::kAnd ? Op::kMax : Op::kMin;
      NodeId acc = robustness(tree, n.children[0]);
      for (std::size_t i = 1; i < n.children.size(); ++i) {
        acc = dag_.binary(op, acc, robustness(tree, n.children[i]));
      }
      return acc;
    }
  }
  return dag_.constant(1);
}

NodeId Lowerer::conditionTest(const CondTree& tree, uint32_t node) {
  const CondTree::Node& n = tree.nodes[node];
  if (n.kind == CondTree::Kind::kLiteral && n.strict) {
    // h < 0 as a value that is <= 0 exactly there: -1 where h < 0, +1 where h >= 0 or h is
    // NaN (select takes its last operand when the test fails, NaN included).
    const NodeId yes = dag_.constant(-1), no = dag_.constant(1);
    return dag_.select(n.h, dag_.select(dag_.unary(Op::kNeg, n.h), no, yes), no);
  }
  if (n.kind != CondTree::Kind::kAnd && n.kind != CondTree::Kind::kOr) {
    return robustness(tree, node);
  }
  const Op op = n.kind == CondTree::Kind::kAnd ? Op::kMax : Op::kMin;
  NodeId acc = conditionTest(tree, n.children[0]);
  for (std::size_t i = 1; i < n.children.size(); ++i) {
    acc = dag_.binary(op, acc, conditionTest(tree, n.children[i]));
  }
  return acc;
}

}  // namespace lc::lang
