#include "lang/lowerer.h"

#include <cmath>
#include <numbers>
#include <set>

#include "lang/operators.h"

namespace lc::lang {

using runtime::Op;

const Value* Bindings::find(const std::string& name) const {
  for (const Bindings* b = this; b; b = b->parent) {
    for (const auto& [n, v] : b->values) {
      if (n == name) return &v;
    }
  }
  return nullptr;
}

bool isConstantValue(const Dag& dag, const Value& v) {
  if (!v.ok()) return false;
  for (const Elem& e : v.elems) {
    if (!dag.isConstant(e.node)) return false;
  }
  return true;
}

ConstValue toConst(const Dag& dag, const Value& v) {
  ConstValue c{v.kind, v.rows, v.cols, {}, {}};
  for (const Elem& e : v.elems) {
    double x = 0;
    dag.isConstant(e.node, &x);
    c.values.push_back(x);
    c.dims.push_back(e.dim);
  }
  return c;
}

Lowerer::Lowerer(SpecEnv& env, Dag& dag, LowerContext base)
    : env_(env), dag_(dag), base_(base), ops_(dag, *env.diags, env.file) {}

void Lowerer::error(SourceRange r, std::string message) { ops_.error(r, std::move(message)); }

uint32_t Lowerer::origin(const Expr& e) {
  const auto it = origins_.find(&e);
  if (it != origins_.end()) return it->second;
  runtime::Origin o{env_.file->where(e.range.begin), std::string(env_.file->slice(e.range))};
  const uint32_t index = dag_.addOrigin(std::move(o));
  origins_.emplace(&e, index);
  return index;
}

Site Lowerer::site(const Expr& e) { return {e.op_range, origin(e)}; }

Value Lowerer::materialize(const ConstValue& c) {
  Value v{c.kind, c.rows, c.cols, {}};
  for (std::size_t i = 0; i < c.values.size(); ++i) {
    v.elems.push_back({dag_.constant(c.values[i]), c.dims[i]});
  }
  return v;
}

std::optional<long long> Lowerer::constantInteger(const Value& v, SourceRange range,
                                                  const char* what) {
  if (!v.ok()) return std::nullopt;
  double x = 0;
  if (!v.isScalar() || !dag_.isConstant(v.elem().node, &x) || x != std::floor(x) ||
      std::abs(x) > 1e9 || v.elem().dim == Dim::kAngle || v.elem().dim == Dim::kLength) {
    std::string got =
        !v.isScalar()                         ? v.shapePhrase()
        : !dag_.isConstant(v.elem().node, &x) ? "an expression that depends on the joints"
        : (v.elem().dim == Dim::kAngle || v.elem().dim == Dim::kLength) ? dimPhrase(v.elem().dim)
                                                                        : formatNumber(x);
    error(range, std::string(what) + " must be a constant integer, got " + got);
    return std::nullopt;
  }
  return static_cast<long long>(x);
}

void Lowerer::overBudget(const Expr& e, bool nodes) {
  env_.over_budget = true;
  const std::string limit = nodes ? "more than " + std::to_string(kMaxDagNodes) + " operations"
                                  : "more than " + std::to_string(kMaxLowerSteps) + " steps";
  if (!outer_call_) {
    error(e.range, nodes ? "the compiled spec grows to " + limit + " here"
                         : "compiling the spec takes " + limit + " here");
    return;
  }
  error(outer_call_->op_range,
        "expanding this call of '" + outer_call_->text + "' " +
            (nodes ? "makes " + limit : "takes " + limit) +
            " (a def is copied wherever it is called, so a def that calls another twice "
            "doubles the work at every level)");
}

Value Lowerer::lower(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  if (env_.over_budget) return Value::error();
  if (++env_.lower_steps > kMaxLowerSteps || dag_.size() > kMaxDagNodes) {
    overBudget(e, dag_.size() > kMaxDagNodes);
    return Value::error();
  }
  if (env_.guard && env_.lower_steps % kGuardEvery == 0) {
    if (const std::optional<std::string> why = (*env_.guard)(0)) {
      env_.over_budget = true;
      error(e.range, "the compile stopped here: " + *why);
      return Value::error();
    }
  }
  switch (e.kind) {
    case ExprKind::kNumber:
      return lowerNumber(e);
    case ExprKind::kName:
      return lowerName(e, b, ctx);
    case ExprKind::kUnary:
      if (e.unary_op == UnaryOp::kNot) {
        error(e.op_range, "'not' applies to constraints, not to numbers");
        return Value::error();
      }
      return ops_.neg(lower(e.arg(0), b, ctx), site(e));
    case ExprKind::kBinary:
      return lowerBinary(e, b, ctx);
    case ExprKind::kCall:
      return lowerCall(e, b, ctx);
    case ExprKind::kIndex:
      return lowerIndex(e, b, ctx);
    case ExprKind::kVector:
      return lowerVector(e, b, ctx);
    case ExprKind::kIf:
      return lowerIf(e, b, ctx);
    case ExprKind::kBool:
      error(e.range, "'" + std::string(e.boolean ? "true" : "false") +
                         "' is not a number (true and false are setting values)");
      return Value::error();
    case ExprKind::kString:
      error(e.range, "a string is not a number");
      return Value::error();
    case ExprKind::kRange:
      error(e.range, "a range 'lo..hi' is only allowed in 'joints' and 'for' clauses");
      return Value::error();
    case ExprKind::kError:
      return Value::error();
  }
  return Value::error();
}

Value Lowerer::lowerNumber(const Expr& e) {
  switch (e.unit) {
    case Unit::kDeg:
      return Value::scalar({dag_.constant(e.number * std::numbers::pi / 180.0), Dim::kAngle});
    case Unit::kRad:
      return Value::scalar({dag_.constant(e.number), Dim::kAngle});
    case Unit::kNone:
      return Value::scalar({dag_.constant(e.number), Dim::kFree});
  }
  return Value::error();
}

Value Lowerer::jointVector() {
  std::vector<Elem> q;
  for (int j = 0; j < env_.joints.robot_joints; ++j) {
    const int task = env_.joints.task_of_robot[j];
    q.push_back(
        {task >= 0 ? dag_.variable(static_cast<uint32_t>(task)) : dag_.constant(0), Dim::kAngle});
  }
  return Value::vector(std::move(q));
}

Value Lowerer::lowerName(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  const std::string& name = e.text;
  if (b) {
    if (const Value* v = b->find(name)) return *v;
  }
  if (name == "q" || name == "t") {
    const bool allowed = name == "q" ? ctx.allow_q && base_.allow_q : ctx.allow_t && base_.allow_t;
    if (!allowed) {
      const char* construct = !base_.allow_q ? base_.construct : ctx.construct;
      error(e.range, "'" + name + "' cannot be used in " + construct +
                         (name == "q" ? " (it must not depend on the joints)"
                                      : " (it must not depend on time)"));
      return Value::error();
    }
    if (name == "t") return Value::scalar({dag_.variable(env_.joints.timeVar()), Dim::kScalar});
    if (env_.joints.robot_joints == 0) return Value::error();  // no joints: reported elsewhere
    return jointVector();
  }
  const Symbol* sym = env_.symbols->find(name);
  if (!sym || sym->kind == SymbolKind::kDef || env_.symbols->isCyclic(name)) {
    return Value::error();
  }
  return sym->kind == SymbolKind::kParam ? paramValue(*sym) : letValue(*sym);
}

bool Lowerer::isPending(const Symbol& sym) const {
  if (env_.symbols->isCyclic(sym.name)) return false;
  if (sym.kind == SymbolKind::kLet) return !lets_.count(sym.name);
  if (sym.kind != SymbolKind::kParam || env_.params.count(sym.name)) return false;
  const auto it = env_.params_in_progress.find(sym.name);
  return it == env_.params_in_progress.end() || !it->second;
}

// Depth-first over "the value of X names Y" with an explicit stack, then lowering in post-order
// (dependencies first): each one's own names are then done, so a chain of 10,000 lets or
// params costs no call depth (a recursive lowering would overflow the stack).
void Lowerer::lowerDependencies(const Symbol& root) {
  struct Frame {
    const Symbol* sym;
    std::size_t next = 0;
  };
  std::vector<Frame> frames{{&root}};
  std::set<const Symbol*> seen{&root};
  std::vector<const Symbol*> order;
  while (!frames.empty()) {
    Frame& f = frames.back();
    const std::vector<const Symbol*>& refs = env_.symbols->valueRefs(f.sym->name);
    if (f.next < refs.size()) {
      const Symbol* r = refs[f.next++];
      if (isPending(*r) && seen.insert(r).second) frames.push_back({r});
      continue;
    }
    order.push_back(f.sym);
    frames.pop_back();
  }
  order.pop_back();  // the root: the caller lowers it
  for (const Symbol* s : order) {
    if (s->kind == SymbolKind::kParam) {
      paramValue(*s);
    } else {
      letValue(*s);
    }
  }
}

Value Lowerer::letValue(const Symbol& sym) {
  const auto it = lets_.find(sym.name);
  if (it != lets_.end()) return it->second ? *it->second : Value::error();
  lowerDependencies(sym);
  lets_[sym.name] = std::nullopt;
  // A let is pure and lexically global: lowered once, with no local bindings.
  const Value v = lower(*sym.let->value, nullptr, LowerContext{});
  lets_[sym.name] = v;
  return v;
}

Value Lowerer::lowerBinary(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  if (binaryOpInfo(e.binary_op).kind != OperatorKind::kArithmetic) {
    error(e.op_range, std::string("'") + binaryOpSpelling(e.binary_op) +
                          "' makes a constraint, which cannot be used as a number "
                          "(constraints belong in task, fault and if conditions)");
    return Value::error();
  }
  const Value lhs = lower(e.arg(0), b, ctx);
  const Value rhs = lower(e.arg(1), b, ctx);
  const Site s = site(e);
  switch (e.binary_op) {
    case BinaryOp::kAdd:
      return ops_.add(lhs, rhs, s);
    case BinaryOp::kSub:
      return ops_.sub(lhs, rhs, s);
    case BinaryOp::kMul:
      return ops_.mul(lhs, rhs, s);
    case BinaryOp::kDiv:
      return ops_.div(lhs, rhs, s);
    case BinaryOp::kPow:
      return ops_.pow(lhs, rhs, s);
    case BinaryOp::kLess:
    case BinaryOp::kLessEq:
    case BinaryOp::kGreater:
    case BinaryOp::kGreaterEq:
    case BinaryOp::kEq:
    case BinaryOp::kAnd:
    case BinaryOp::kOr:
      break;  // refused above
  }
  return Value::error();
}

Value Lowerer::lowerIndex(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  const Value base = lower(e.arg(0), b, ctx);
  std::vector<long long> idx;
  for (std::size_t i = 1; i < e.args.size(); ++i) {
    const auto k = constantInteger(lower(e.arg(i), b, ctx), e.arg(i).range, "an index");
    if (!k) return Value::error();
    idx.push_back(*k);
  }
  if (!base.ok()) return Value::error();
  if (base.isScalar()) {
    error(e.op_range, "a scalar cannot be indexed");
    return Value::error();
  }
  auto check = [&](long long k, uint32_t n, const char* what, const Expr& at) {
    if (k >= 1 && k <= n) return true;
    error(at.range, "index " + std::to_string(k) + " is out of range for " + base.shapePhrase() +
                        " (" + what + " are numbered 1.." + std::to_string(n) + ")");
    return false;
  };
  if (base.isVector()) {
    if (idx.size() != 1) {
      error(e.op_range, base.shapePhrase() + " takes one index, not " + std::to_string(idx.size()));
      return Value::error();
    }
    const bool is_q =
        e.arg(0).kind == ExprKind::kName && e.arg(0).text == "q" && !(b && b->find("q"));
    if (is_q && (idx[0] < 1 || idx[0] > base.rows)) {
      error(e.arg(1).range, "q[" + std::to_string(idx[0]) + "] does not exist: the joints are " +
                                "q[1]..q[" + std::to_string(base.rows) + "]");
      return Value::error();
    }
    if (!check(idx[0], base.rows, "elements", e.arg(1))) return Value::error();
    if (is_q && env_.joints.task_of_robot[idx[0] - 1] < 0) {
      error(e.range, "joint " + std::to_string(idx[0]) +
                         " is not a task joint (it is fixed at 0); list it in 'joints' to use it");
      return Value::error();
    }
    return Value::scalar(base.elems[idx[0] - 1]);
  }
  if (!check(idx[0], base.rows, "rows", e.arg(1))) return Value::error();
  if (idx.size() == 1) {  // m[i]: row i as a vector
    std::vector<Elem> row(base.elems.begin() + (idx[0] - 1) * base.cols,
                          base.elems.begin() + idx[0] * base.cols);
    return Value::vector(std::move(row));
  }
  if (!check(idx[1], base.cols, "columns", e.arg(2))) return Value::error();
  return Value::scalar(base.elems[(idx[0] - 1) * base.cols + (idx[1] - 1)]);
}

Value Lowerer::lowerVector(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  if (e.args.empty()) {
    error(e.range, "an empty vector '[]' has no use");
    return Value::error();
  }
  std::vector<Value> items;
  bool ok = true;
  for (const ExprPtr& a : e.args) {
    items.push_back(lower(*a, b, ctx));
    ok = ok && items.back().ok();
  }
  if (!ok) return Value::error();
  if (items[0].isScalar()) {
    std::vector<Elem> elems;
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (!items[i].isScalar()) {
        error(e.arg(i).range, "element " + std::to_string(i + 1) + " is " + items[i].shapePhrase() +
                                  "; the elements of a vector are numbers (a matrix is a "
                                  "vector of rows)");
        return Value::error();
      }
      elems.push_back(items[i].elem());
    }
    return Value::vector(std::move(elems));
  }
  if (!items[0].isVector()) {
    error(e.arg(0).range,
          "a matrix row must be a vector of numbers, not " + items[0].shapePhrase());
    return Value::error();
  }
  std::vector<Elem> elems;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].isVector() || items[i].rows != items[0].rows) {
      error(e.arg(i).range, "row " + std::to_string(i + 1) + " is " + items[i].shapePhrase() +
                                " but row 1 is " + items[0].shapePhrase() +
                                "; the rows of a matrix have one length");
      return Value::error();
    }
    elems.insert(elems.end(), items[i].elems.begin(), items[i].elems.end());
  }
  return Value::matrix(static_cast<uint32_t>(items.size()), items[0].rows, std::move(elems));
}

Value Lowerer::lowerIf(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  CondTree tree;
  LowerContext cond_ctx = ctx;
  cond_ctx.allow_eq = false;
  const auto root = lowerCond(e.arg(0), b, cond_ctx, false, &tree);
  Value then_v = lower(e.arg(1), b, ctx);
  Value else_v = lower(e.arg(2), b, ctx);
  if (!root || !then_v.ok() || !else_v.ok()) return Value::error();
  if (!then_v.sameShape(else_v)) {
    error(e.op_range, "the branches of 'if' differ in shape: " + then_v.shapePhrase() + " and " +
                          else_v.shapePhrase());
    return Value::error();
  }
  const NodeId h = conditionTest(tree, *root);
  const Site s = site(e);
  for (std::size_t i = 0; i < then_v.size(); ++i) {
    Elem& x = then_v.elems[i];
    Elem y = else_v.elems[i];
    if (!ops_.unify(x, y, "choose between", s)) return Value::error();
    x.node = dag_.select(h, x.node, y.node, s.origin);
  }
  return then_v;
}

}  // namespace lc::lang
