// The hash-consed scalar DAG: interning, constant folding, local simplification, emission to
// a flat tape, substitution of a variable by a constant.

#include "lang/dag.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ir/scalar_ops.h"

namespace lc::lang {

using runtime::Op;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void dagInvariant(const char* what) {
  std::fprintf(stderr, "internal error: expression DAG: %s\n", what);
  std::abort();
}

bool isUnary(Op op) { return runtime::operandCount(op) == 1 && !runtime::opInfo(op).immediate_b; }
bool isBinary(Op op) { return runtime::operandCount(op) == 2; }

/// Bound-propagation result guarded against NaN (0 * inf) and overflow.
double finiteOrInf(double b) { return b == b && b < kInf ? b : kInf; }

}  // namespace

std::size_t Dag::NodeHash::operator()(const Node& n) const {
  uint64_t h = static_cast<uint64_t>(n.op) * 0x9e3779b97f4a7c15ull;
  for (uint64_t v : {uint64_t{n.a}, uint64_t{n.b}, uint64_t{n.c}}) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  return static_cast<std::size_t>(h);
}

bool Dag::NodeEq::operator()(const Node& x, const Node& y) const {
  return x.op == y.op && x.a == y.a && x.b == y.b && x.c == y.c;  // origins do not matter
}

double Dag::magnitudeBound(const Node& n) const {
  auto b = [&](uint32_t id) { return bound_[id]; };
  switch (n.op) {
    case Op::kConst:
      return finiteOrInf(std::fabs(constants_[n.a]));
    case Op::kVar:
      return kVarBound;
    case Op::kAdd:
    case Op::kSub:
      return finiteOrInf(b(n.a) + b(n.b));
    case Op::kMul:
      return finiteOrInf(b(n.a) * b(n.b));
    case Op::kNeg:
    case Op::kAbs:
      return b(n.a);
    case Op::kSqr:
      return finiteOrInf(b(n.a) * b(n.a));
    case Op::kPowInt: {
      const auto e = static_cast<int32_t>(n.b);
      return e >= 0 ? finiteOrInf(std::pow(b(n.a), e)) : kInf;
    }
    case Op::kSin:
    case Op::kCos:
    case Op::kAtan:
      return b(n.a) < kInf ? runtime::opInfo(n.op).range_bound : kInf;
    case Op::kAtan2:
      return b(n.a) < kInf && b(n.b) < kInf ? runtime::opInfo(n.op).range_bound : kInf;
    case Op::kExp:
      return b(n.a) < 700 ? finiteOrInf(std::exp(b(n.a)) * 1.01) : kInf;
    case Op::kMin:
    case Op::kMax:
      return std::max(b(n.a), b(n.b));
    case Op::kSelect:
      return std::max(b(n.b), b(n.c));
    case Op::kDiv:  // division, powers, roots, logs, tan, gates: may be non-finite
    case Op::kPow:
    case Op::kSqrt:
    case Op::kLog:
    case Op::kTan:
    case Op::kAsin:
    case Op::kAcos:
    case Op::kGate:
      return kInf;
  }
  return kInf;
}

uint64_t Dag::varMask(const Node& n) const {
  if (n.op == Op::kConst) return 0;
  if (n.op == Op::kVar) return uint64_t{1} << std::min<uint32_t>(n.a, 63);
  const int k = runtime::operandCount(n.op);
  uint64_t m = var_mask_[n.a];
  if (k > 1) m |= var_mask_[n.b];
  if (k > 2) m |= var_mask_[n.c];
  return m;
}

NodeId Dag::intern(Node n) {
  auto it = index_.find(n);
  if (it != index_.end()) {
    Node& existing = nodes_[it->second];
    if (existing.origin == runtime::kNoOrigin) existing.origin = n.origin;
    return it->second;
  }
  const auto id = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(n);
  bound_.push_back(magnitudeBound(n));
  var_mask_.push_back(varMask(n));
  index_.emplace(n, id);
  return id;
}

NodeId Dag::constant(double v) {
  const auto bits = std::bit_cast<uint64_t>(v);
  auto it = const_index_.find(bits);
  if (it != const_index_.end()) return it->second;
  constants_.push_back(v);
  const NodeId id = intern(Node{Op::kConst, static_cast<uint32_t>(constants_.size() - 1)});
  const_index_.emplace(bits, id);
  return id;
}

NodeId Dag::variable(uint32_t index) { return intern(Node{Op::kVar, index}); }

uint32_t Dag::addOrigin(runtime::Origin origin) {
  origins_.push_back(std::move(origin));
  return static_cast<uint32_t>(origins_.size() - 1);
}

bool Dag::isConstant(NodeId n, double* value) const {
  if (nodes_[n].op != Op::kConst) return false;
  if (value) *value = constants_[nodes_[n].a];
  return true;
}

std::span<const NodeId> Dag::operands(NodeId n) const {
  const Node& node = nodes_[n];
  const int k = runtime::operandCount(node.op);
  return {&node.a, static_cast<std::size_t>(k)};  // a, b, c are laid out consecutively
}

NodeId Dag::unary(Op op, NodeId a, uint32_t origin) {
  if (!isUnary(op)) dagInvariant("unary() called with a non-unary op");
  double ca;
  if (isConstant(a, &ca)) {
    const double v = runtime::applyOp(op, ca, 0, 0, 0);
    if (std::isfinite(v)) return constant(v);  // non-finite: keep, the compiler reports it
  }
  const Node& na = nodes_[a];
  if (op == Op::kNeg && na.op == Op::kNeg) return na.a;              // --x = x
  if (op == Op::kAbs && (na.op == Op::kAbs || na.op == Op::kNeg)) {  // |(|x|)|, |-x|
    return na.op == Op::kAbs ? a : unary(Op::kAbs, na.a, origin);
  }
  return intern(Node{op, a, 0, 0, origin});
}

NodeId Dag::binary(Op op, NodeId a, NodeId b, uint32_t origin) {
  if (!isBinary(op)) dagInvariant("binary() called with a non-binary op");
  if (runtime::opInfo(op).commutative && a > b) std::swap(a, b);
  double ca = 0, cb = 0;
  const bool ka = isConstant(a, &ca), kb = isConstant(b, &cb);
  if (ka && kb) {
    const double v = runtime::applyOp(op, ca, cb, 0, 0);
    if (std::isfinite(v)) return constant(v);
  }
  const bool a_finite = bound_[a] < kInf, b_finite = bound_[b] < kInf;
  switch (op) {
    case Op::kAdd:
      if (ka && ca == 0) return b;
      if (kb && cb == 0) return a;
      break;
    case Op::kSub:
      if (kb && cb == 0) return a;
      if (ka && ca == 0) return unary(Op::kNeg, b, origin);
      if (a == b && a_finite) return constant(0.0);
      break;
    case Op::kMul:
      if (ka && ca == 1) return b;
      if (kb && cb == 1) return a;
      if ((ka && ca == 0 && b_finite) || (kb && cb == 0 && a_finite)) return constant(0.0);
      if (ka && ca == -1) return unary(Op::kNeg, b, origin);
      if (kb && cb == -1) return unary(Op::kNeg, a, origin);
      break;
    case Op::kDiv:
      if (kb && cb == 1) return a;
      if (kb && cb == -1) return unary(Op::kNeg, a, origin);
      break;
    case Op::kPow:
      if (kb && cb == 1) return a;
      if (kb && cb == 0) return constant(1.0);  // pow(x, 0) = 1 for every x
      if (kb && cb == std::trunc(cb) && std::fabs(cb) <= 64) {
        return powInt(a, static_cast<int>(cb), origin);
      }
      break;
    case Op::kMin:
    case Op::kMax:
      if (a == b) return a;
      break;
    case Op::kGate:
      if (ka && ca <= 0) return b;  // the constraint holds everywhere
      break;
    case Op::kAtan2:  // no identity used
    case Op::kConst:  // not binary: refused above
    case Op::kVar:
    case Op::kNeg:
    case Op::kSqr:
    case Op::kPowInt:
    case Op::kSqrt:
    case Op::kExp:
    case Op::kLog:
    case Op::kSin:
    case Op::kCos:
    case Op::kTan:
    case Op::kAsin:
    case Op::kAcos:
    case Op::kAtan:
    case Op::kAbs:
    case Op::kSelect:
      break;
  }
  const NodeId pushed = pushNegation(op, a, b, origin);
  if (pushed != kNoNode) return pushed;
  return intern(Node{op, a, b, 0, origin});
}

NodeId Dag::pushNegation(Op op, NodeId a, NodeId b, uint32_t origin) {
  // Negations move outwards through products and quotients and turn sums into differences,
  // where they cost nothing: (-x)*y = -(x*y), x/(-y) = -(x/y), x + (-y) = x - y and
  // x - (-y) = x + y hold bit for bit in IEEE arithmetic (sign of zero included).
  const bool neg_a = nodes_[a].op == Op::kNeg, neg_b = nodes_[b].op == Op::kNeg;
  if (!neg_a && !neg_b) return kNoNode;
  const NodeId ia = neg_a ? nodes_[a].a : a, ib = neg_b ? nodes_[b].a : b;
  switch (op) {
    case Op::kMul:
    case Op::kDiv: {
      const NodeId inner = binary(op, ia, ib, origin);
      return neg_a && neg_b ? inner : unary(Op::kNeg, inner, origin);
    }
    case Op::kAdd:
      // -x + -y becomes (-x) - y, not -(x + y): those differ in the sign of a zero sum.
      return neg_b ? binary(Op::kSub, a, ib, origin) : binary(Op::kSub, b, ia, origin);
    case Op::kSub:
      return neg_b ? binary(Op::kAdd, a, ib, origin) : kNoNode;
    case Op::kConst:  // no negation moves through these
    case Op::kVar:
    case Op::kNeg:
    case Op::kSqr:
    case Op::kPowInt:
    case Op::kPow:
    case Op::kSqrt:
    case Op::kExp:
    case Op::kLog:
    case Op::kSin:
    case Op::kCos:
    case Op::kTan:
    case Op::kAsin:
    case Op::kAcos:
    case Op::kAtan:
    case Op::kAtan2:
    case Op::kAbs:
    case Op::kMin:
    case Op::kMax:
    case Op::kSelect:
    case Op::kGate:
      return kNoNode;
  }
  return kNoNode;
}

NodeId Dag::powInt(NodeId a, int n, uint32_t origin) {
  if (n == 1) return a;
  if (n == 0) return constant(1.0);  // x^0 = 1, as pow and powIntValue define it
  if (n == 2) return unary(Op::kSqr, a, origin);
  double ca;
  if (isConstant(a, &ca)) {
    const double v = runtime::powIntValue(ca, n);
    if (std::isfinite(v)) return constant(v);
  }
  return intern(Node{Op::kPowInt, a, static_cast<uint32_t>(n), 0, origin});
}

NodeId Dag::select(NodeId cond, NodeId then_v, NodeId else_v, uint32_t origin) {
  double cc;
  if (isConstant(cond, &cc)) return cc <= 0 ? then_v : else_v;
  if (then_v == else_v) return then_v;
  return intern(Node{Op::kSelect, cond, then_v, else_v, origin});
}

bool Dag::dependsOn(NodeId n, uint32_t var) const {
  const uint64_t bit = uint64_t{1} << std::min<uint32_t>(var, 63);
  if ((var_mask_[n] & bit) == 0) return false;
  if (var < 63) return true;
  // Bit 63 stands for every variable >= 63: look for this one.
  std::vector<char> live(n + 1, 0);
  live[n] = 1;
  for (NodeId i = n + 1; i-- > 0;) {
    if (!live[i]) continue;
    const Node& node = nodes_[i];
    if (node.op == Op::kVar && node.a == var) return true;
    for (NodeId o : operands(i)) live[o] = 1;
  }
  return false;
}

NodeId Dag::rebuild(NodeId n, const std::vector<NodeId>& map) {
  const Node node = nodes_[n];  // copy: the node vector may grow below
  if (node.op == Op::kSelect) return select(map[node.a], map[node.b], map[node.c], node.origin);
  if (node.op == Op::kPowInt) return powInt(map[node.a], static_cast<int32_t>(node.b), node.origin);
  if (isBinary(node.op)) return binary(node.op, map[node.a], map[node.b], node.origin);
  return unary(node.op, map[node.a], node.origin);
}

NodeId Dag::substitute(NodeId n, uint32_t var, double value) {
  if (!dependsOn(n, var)) return n;
  // Operands always precede their users, so one ascending sweep over the cone of n visits
  // every node after its operands (memoised in `map`).
  std::vector<char> live(n + 1, 0);
  live[n] = 1;
  for (NodeId i = n + 1; i-- > 0;) {
    if (!live[i]) continue;
    for (NodeId o : operands(i)) live[o] = 1;
  }
  std::vector<NodeId> map(n + 1);
  for (NodeId i = 0; i <= n; ++i) {
    if (!live[i]) continue;
    const Op op = nodes_[i].op;
    if (!dependsOn(i, var)) {
      map[i] = i;
    } else if (op == Op::kVar) {
      map[i] = constant(value);
    } else {
      map[i] = rebuild(i, map);
    }
  }
  return map[n];
}

runtime::Tape Dag::emit(std::span<const NodeId> outputs, std::span<const std::string> output_names,
                        uint32_t n_vars, std::span<const std::string> var_names) const {
  std::vector<char> live(nodes_.size(), 0);
  for (NodeId o : outputs) live.at(o) = 1;
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    if (!live[i]) continue;
    for (NodeId o : operands(static_cast<NodeId>(i))) live[o] = 1;
  }
  runtime::Tape t;
  t.n_vars = n_vars;
  t.var_names.assign(var_names.begin(), var_names.end());
  std::vector<uint32_t> slot(nodes_.size(), runtime::kNoOrigin);
  std::vector<uint32_t> origin_map(origins_.size(), runtime::kNoOrigin);
  for (NodeId i = 0; i < nodes_.size(); ++i) {
    if (!live[i]) continue;
    const Node& n = nodes_[i];
    runtime::Instr ins{n.op, static_cast<uint32_t>(t.code.size()), 0, 0, 0};
    if (n.op == Op::kConst) {
      ins.a = static_cast<uint32_t>(t.constants.size());  // constants are unique nodes already
      t.constants.push_back(constants_[n.a]);
    } else if (n.op == Op::kVar) {
      if (n.a >= n_vars) dagInvariant("emit: a variable beyond n_vars is reachable");
      ins.a = n.a;
    } else {
      const int k = runtime::operandCount(n.op);
      ins.a = slot[n.a];
      ins.b = k > 1 ? slot[n.b] : n.b;  // kPowInt keeps its exponent
      ins.c = k > 2 ? slot[n.c] : 0;
    }
    uint32_t o = n.origin;
    if (o != runtime::kNoOrigin) {
      if (origin_map[o] == runtime::kNoOrigin) {
        origin_map[o] = static_cast<uint32_t>(t.origins.size());
        t.origins.push_back(origins_[o]);
      }
      o = origin_map[o];
    }
    slot[i] = ins.out;
    t.code.push_back(ins);
    t.origin.push_back(o);
  }
  t.n_slots = static_cast<uint32_t>(t.code.size());
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    t.outputs.push_back(slot[outputs[k]]);
    t.output_names.push_back(k < output_names.size() ? output_names[k] : std::string());
  }
  return t;
}

}  // namespace lc::lang
