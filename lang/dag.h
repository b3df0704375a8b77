#pragma once
// The hash-consed scalar expression DAG the compiler lowers a spec into (ibex / CasADi SX).
// Every node is one scalar operation (runtime::Op); structurally equal nodes are shared
// (common subexpressions), operations on constants are folded, trivial identities simplified
// (x+0, x*1, x*0 with finite x, --x; values are preserved exactly except that these may flip
// the sign of a zero). emit() flattens the nodes reachable from the chosen
// outputs into a runtime::Tape in dependency order.

#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "ir/tape.h"

namespace lc::lang {

using NodeId = uint32_t;

class Dag {
 public:
  /// Variables are joint angles (radians) and time: the simplifier assumes |x| <= kVarBound
  /// when it proves a node finite (for x*0 -> 0); inputs beyond that are outside the contract.
  static constexpr double kVarBound = 1e150;

  NodeId constant(double v);
  NodeId variable(uint32_t index);  ///< q[index] (0-based); the time variable gets its own index
  /// Unary op (kNeg, kSqr, kSqrt, kExp, kLog, kSin, kCos, kTan, kAsin, kAcos, kAtan, kAbs).
  NodeId unary(runtime::Op op, NodeId a, uint32_t origin = runtime::kNoOrigin);
  /// Binary op (kAdd, kSub, kMul, kDiv, kPow, kAtan2, kMin, kMax, kGate).
  NodeId binary(runtime::Op op, NodeId a, NodeId b, uint32_t origin = runtime::kNoOrigin);
  NodeId powInt(NodeId a, int n, uint32_t origin = runtime::kNoOrigin);
  NodeId select(NodeId cond, NodeId then_v, NodeId else_v, uint32_t origin = runtime::kNoOrigin);

  /// Registers a source origin (for runtime NaN / domain diagnostics); returns its index.
  uint32_t addOrigin(runtime::Origin origin);

  bool isConstant(NodeId n, double* value = nullptr) const;
  /// True if node n depends on variable `var`.
  bool dependsOn(NodeId n, uint32_t var) const;
  runtime::Op op(NodeId n) const { return nodes_[n].op; }
  std::span<const NodeId> operands(NodeId n) const;
  std::size_t size() const { return nodes_.size(); }

  /// Flattens the nodes reachable from `outputs` into a tape with n_vars variables (any
  /// variable index >= n_vars must not be reachable). Constants go to the pool.
  runtime::Tape emit(std::span<const NodeId> outputs, std::span<const std::string> output_names,
                     uint32_t n_vars, std::span<const std::string> var_names) const;

  /// Substitutes variable `var` by the constant `value` in node n (e.g. t = 0); returns the
  /// new node (shared where unchanged).
  NodeId substitute(NodeId n, uint32_t var, double value);

 private:
  struct Node {
    runtime::Op op;
    uint32_t a = 0, b = 0, c = 0;  ///< operands (NodeIds), kConst: index into constants_,
                                   ///< kVar: variable index, kPowInt b: exponent
    uint32_t origin = runtime::kNoOrigin;
  };
  struct NodeHash {
    std::size_t operator()(const Node& n) const;
  };
  struct NodeEq {
    bool operator()(const Node& x, const Node& y) const;
  };
  NodeId intern(Node n);
  /// A sound bound on |value| over all inputs with |variable| <= kVarBound, +inf if the node
  /// may be infinite or NaN (then x*0 is not simplified).
  double magnitudeBound(const Node& n) const;
  uint64_t varMask(const Node& n) const;
  NodeId rebuild(NodeId n, const std::vector<NodeId>& map);
  static constexpr NodeId kNoNode = 0xffffffffu;
  /// Moves a negated operand of a product, quotient or sum outwards; kNoNode if none applies.
  NodeId pushNegation(runtime::Op op, NodeId a, NodeId b, uint32_t origin);

  std::vector<Node> nodes_;
  std::vector<double> bound_;       ///< per node: magnitudeBound
  std::vector<uint64_t> var_mask_;  ///< per node: bit min(var, 63) for each variable reached
  std::unordered_map<uint64_t, NodeId> const_index_;  ///< constant bit pattern -> node
  std::vector<double> constants_;
  std::vector<runtime::Origin> origins_;
  std::unordered_map<Node, NodeId, NodeHash, NodeEq> index_;
};

}  // namespace lc::lang
