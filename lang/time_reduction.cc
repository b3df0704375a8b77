#include "lang/time_reduction.h"

#include <limits>
#include <unordered_map>
#include <vector>

namespace lc::lang {

using runtime::Op;
using Kind = CondTree::Kind;

namespace {

struct Simplifier {
  const Dag& dag;
  const CondTree& in;
  ValueOps& ops;
  CondTree& out;

  uint32_t run(uint32_t node) {
    const CondTree::Node& n = in.nodes[node];
    if (n.kind == Kind::kLiteral) {
      double h = 0;
      if (!dag.isConstant(n.h, &h)) return out.add(n);
      const bool holds = h <= 0;
      ops.diags().warning(ops.file(), n.range,
                          std::string("this constraint does not depend on q or t: it is always ") +
                              (holds ? "true" : "false"));
      return out.add({holds ? Kind::kTrue : Kind::kFalse, 0, n.range, {}});
    }
    if (n.kind != Kind::kAnd && n.kind != Kind::kOr) return out.add(n);
    // and: true children drop out, a false child decides; or: the other way round.
    const Kind neutral = n.kind == Kind::kAnd ? Kind::kTrue : Kind::kFalse;
    const Kind absorbing = n.kind == Kind::kAnd ? Kind::kFalse : Kind::kTrue;
    CondTree::Node merged{n.kind, 0, n.range, {}};
    for (uint32_t c : n.children) {
      const uint32_t s = run(c);
      const Kind k = out.nodes[s].kind;
      if (k == absorbing) return out.add({absorbing, 0, n.range, {}});
      if (k == neutral) continue;
      if (k == n.kind) {
        const std::vector<uint32_t> grand = out.nodes[s].children;
        merged.children.insert(merged.children.end(), grand.begin(), grand.end());
      } else {
        merged.children.push_back(s);
      }
    }
    if (merged.children.empty()) return out.add({neutral, 0, n.range, {}});
    if (merged.children.size() == 1) return merged.children[0];
    return out.add(std::move(merged));
  }
};

// Unreachable from SpecBuilder (such a literal makes the spec time-extended first); kept so
// that reduceTime's contract holds for any caller.
constexpr const char* kTimeExtended =
    "this use of 't' needs the time-extended decomposition (docs/semantics.md section 9); the "
    "time-free "
    "reduction accepts t only as a progress constraint 'a*t <= f(q)' with a constant a > 0";

}  // namespace

uint32_t simplifyCond(const Dag& dag, const CondTree& in, uint32_t root, ValueOps& ops,
                      CondTree* out) {
  Simplifier s{dag, in, ops, *out};
  return s.run(root);
}

namespace {

/// The operands linearInTime needs for node n (children first, in this order), or nullopt if n
/// cannot be linear in t whatever its operands are. Only called for nodes that depend on t.
std::optional<std::vector<NodeId>> linearOperands(const Dag& dag, NodeId n) {
  const Op op = dag.op(n);
  const auto args = dag.operands(n);
  if (op == Op::kVar) return std::vector<NodeId>{};
  if (op == Op::kNeg) return std::vector<NodeId>{args[0]};
  if (op == Op::kAdd || op == Op::kSub) return std::vector<NodeId>{args[0], args[1]};
  double c = 0;
  if (op == Op::kMul) {
    const bool left_const = dag.isConstant(args[0], &c);
    if (!left_const && !dag.isConstant(args[1], &c)) return std::nullopt;
    return std::vector<NodeId>{args[left_const ? 1 : 0]};
  }
  if (op == Op::kDiv && dag.isConstant(args[1], &c) && c != 0) {
    return std::vector<NodeId>{args[0]};
  }
  return std::nullopt;
}

/// n's decomposition from its operands' (all known in `done`).
std::optional<LinearInTime> combineLinear(
    Dag& dag, NodeId n, const std::unordered_map<NodeId, std::optional<LinearInTime>>& done) {
  const Op op = dag.op(n);
  if (op == Op::kVar) return LinearInTime{1, dag.constant(0)};
  // Copy the operands: the calls below add nodes, which may reallocate the Dag's storage that
  // dag.operands() points into.
  const auto operand_span = dag.operands(n);
  const std::vector<NodeId> args(operand_span.begin(), operand_span.end());
  const auto sub = [&](NodeId a) { return done.at(a); };
  if (op == Op::kNeg) {
    const auto a = sub(args[0]);
    if (!a) return std::nullopt;
    return LinearInTime{-a->slope, dag.unary(Op::kNeg, a->rest)};
  }
  if (op == Op::kAdd || op == Op::kSub) {
    const auto a = sub(args[0]);
    const auto b = sub(args[1]);
    if (!a || !b) return std::nullopt;
    const double slope = op == Op::kAdd ? a->slope + b->slope : a->slope - b->slope;
    return LinearInTime{slope, dag.binary(op, a->rest, b->rest)};
  }
  double c = 0;
  if (op == Op::kMul) {
    const bool left_const = dag.isConstant(args[0], &c);
    if (!left_const) dag.isConstant(args[1], &c);
    const auto a = sub(args[left_const ? 1 : 0]);
    if (!a) return std::nullopt;
    return LinearInTime{c * a->slope, dag.binary(Op::kMul, dag.constant(c), a->rest)};
  }
  dag.isConstant(args[1], &c);  // kDiv by a nonzero constant (linearOperands checked)
  const auto a = sub(args[0]);
  if (!a) return std::nullopt;
  return LinearInTime{a->slope / c, dag.binary(Op::kDiv, a->rest, args[1])};
}

}  // namespace

// Post-order over the cone of n with an explicit stack and one result per node: a chain of
// 100,000 lets adding to t has that depth (a recursion would overflow the stack), and
// a node used twice (let a2 = a1 + a1) is decomposed once. Operands are visited in the order
// the recursive definition visits them, so the nodes are created in the same order.
std::optional<LinearInTime> linearInTime(Dag& dag, NodeId n, uint32_t t_var) {
  std::unordered_map<NodeId, std::optional<LinearInTime>> done;
  std::vector<std::pair<NodeId, bool>> stack{{n, false}};  // (node, operands pushed)
  while (!stack.empty()) {
    const auto [m, expanded] = stack.back();
    stack.pop_back();
    if (done.count(m)) continue;
    if (!dag.dependsOn(m, t_var)) {
      done.emplace(m, LinearInTime{0, m});
      continue;
    }
    if (expanded) {
      done.emplace(m, combineLinear(dag, m, done));
      continue;
    }
    const auto operands = linearOperands(dag, m);
    if (!operands) {
      done.emplace(m, std::nullopt);
      continue;
    }
    stack.emplace_back(m, true);
    for (auto it = operands->rbegin(); it != operands->rend(); ++it) stack.emplace_back(*it, false);
  }
  return done.at(n);
}

namespace {

struct Reducer {
  Dag& dag;
  CondTree& tree;
  uint32_t t_var;
  NodeId big_t;
  ValueOps& ops;
  bool ok = true;

  // util and phi of one node (children first).
  std::pair<NodeId, NodeId> run(uint32_t i) {
    CondTree::Node& n = tree.nodes[i];
    switch (n.kind) {
      case Kind::kTrue:
        return {big_t, dag.constant(-1)};
      case Kind::kFalse:
        return {dag.constant(-std::numeric_limits<double>::infinity()), dag.constant(1)};
      case Kind::kLiteral:
        return literal(n);
      case Kind::kAnd:
      case Kind::kOr:
        break;
    }
    const bool is_and = n.kind == Kind::kAnd;
    const std::vector<uint32_t> children = n.children;  // `n` may move as the tree grows
    auto [util, phi] = run(children[0]);
    for (std::size_t c = 1; c < children.size(); ++c) {
      const auto [u, p] = run(children[c]);
      util = dag.binary(is_and ? Op::kMin : Op::kMax, util, u);
      phi = dag.binary(is_and ? Op::kMax : Op::kMin, phi, p);
    }
    return {util, phi};
  }

  std::pair<NodeId, NodeId> literal(CondTree::Node& n) {
    const auto lin = linearInTime(dag, n.h, t_var);
    if (!lin) {
      ops.error(n.range, kTimeExtended);
      ok = false;
      return {big_t, big_t};
    }
    if (lin->slope < 0) {
      ops.error(n.range,
                "this constraint bounds 't' from below; the time-free reduction "
                "accepts only progress constraints 'a*t <= f(q)' with a > 0");
      ok = false;
      return {big_t, big_t};
    }
    n.h = lin->slope == 0 ? lin->rest : dag.substitute(n.h, t_var, 0.0);
    if (lin->slope == 0) return {dag.binary(Op::kGate, n.h, big_t), n.h};  // T or -inf
    // a*t + rest <= 0  <=>  t <= -rest / a
    NodeId f = dag.unary(Op::kNeg, lin->rest);
    if (lin->slope != 1) f = dag.binary(Op::kDiv, f, dag.constant(lin->slope));
    return {dag.binary(Op::kMin, f, big_t), n.h};
  }
};

}  // namespace

bool reduceTime(Dag& dag, CondTree* tree, uint32_t root, uint32_t t_var, double horizon,
                ValueOps& ops, TimeReduction* out) {
  Reducer r{dag, *tree, t_var, dag.constant(horizon), ops};
  const auto [util, phi] = r.run(root);
  out->util = util;
  out->phi = phi;
  return r.ok;
}

}  // namespace lc::lang
