// Faults (docs/semantics.md 4): anchored `frozen(j, ...)` faults, static `NAME { constraints }`
// faults, and `for` families of either (one FaultSpec per binding, clauses nested left to
// right; a later range may use earlier variables: `k in j+1..5`).

#include <algorithm>

#include "lang/spec_builder.h"
#include "lang/time_reduction.h"

namespace lc::lang {
namespace {

constexpr long long kMaxFaults = 10000;

std::string joinInts(const std::vector<long long>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + std::to_string(v[i]);
  return out;
}

}  // namespace

void SpecBuilder::lowerFaults() {
  for (const Item& item : ast_.items) {
    const auto* f = std::get_if<FaultItem>(&item.node);
    if (!f) continue;
    const bool frozen = f->name.text == "frozen";
    if (frozen && f->has_block) {
      error(f->name.range,
            "frozen(...) is an anchored fault and takes no block; a static fault "
            "is written NAME { constraints }");
      continue;
    }
    if (frozen && !f->has_args) {
      error(f->name.range,
            "frozen needs the joints it freezes, e.g. frozen(2) or frozen(j) for "
            "j in 1..5");
      continue;
    }
    if (!frozen && !f->has_block) {
      error(f->name.range, "unknown fault '" + f->name.text +
                               "': write frozen(j) for a frozen joint, or " + f->name.text +
                               " { constraints } for a static fault");
      continue;
    }
    Bindings bound;
    const std::size_t faults_before = spec_.faults.size();
    const int errors_before = diags_.errorCount();
    empty_range_.reset();
    expandFault(*f, 0, &bound, file_.where(item.range.begin));
    if (empty_range_ && spec_.faults.size() == faults_before &&
        diags_.errorCount() == errors_before) {
      diags_.warning(&file_, empty_range_->first,
                     "the range " + empty_range_->second +
                         " is empty, so this line declares "
                         "no fault");
    }
  }
}

void SpecBuilder::expandFault(const FaultItem& f, std::size_t clause, Bindings* bound,
                              const std::string& where) {
  if (clause == f.fors.size()) {
    if (f.name.text == "frozen") {
      addFrozenFault(f, bound, where);
    } else {
      addStaticFault(f, bound, where);
    }
    return;
  }
  const ForClause& fc = f.fors[clause];
  if (fc.range->kind != ExprKind::kRange) {
    if (fc.range->kind != ExprKind::kError) {
      error(fc.range->range, "expected a range lo..hi after 'in'");
    }
    return;
  }
  LowerContext ctx{false, false, false, "a fault's for clause"};
  const auto lo = lowerer_->constantInteger(lowerer_->lower(fc.range->arg(0), bound, ctx),
                                            fc.range->arg(0).range, "a range bound");
  const auto hi = lowerer_->constantInteger(lowerer_->lower(fc.range->arg(1), bound, ctx),
                                            fc.range->arg(1).range, "a range bound");
  if (!lo || !hi) return;
  if (*lo > *hi && !empty_range_) {
    empty_range_.emplace(fc.range->range, std::to_string(*lo) + ".." + std::to_string(*hi));
  }
  if (*hi - *lo >= kMaxFaults) {
    error(fc.range->range, "this range gives more than " + std::to_string(kMaxFaults) + " faults");
    return;
  }
  for (long long k = *lo; k <= *hi; ++k) {
    if (static_cast<long long>(spec_.faults.size()) >= kMaxFaults) return;
    Bindings inner{bound,
                   {{fc.var.text,
                     Value::scalar(lowerer_->ops().constant(static_cast<double>(k), Dim::kFree))}}};
    const int errors = diags_.errorCount();
    expandFault(f, clause + 1, &inner, where);
    if (diags_.errorCount() > errors) return;  // one binding's errors are enough
  }
}

void SpecBuilder::addFrozenFault(const FaultItem& f, const Bindings* bound,
                                 const std::string& where) {
  LowerContext ctx{false, false, false, "a fault's joint list"};
  std::vector<long long> joints;
  for (const ExprPtr& a : f.args) {
    const bool is_bound = bound && bound->find(a->text);
    if (!is_bound && symbols_.isJointNameCandidate(*a, nullptr)) {
      const auto j = jointByName(*a, bound);
      if (!j) return;
      joints.push_back(*j);
      continue;
    }
    const auto j =
        lowerer_->constantInteger(lowerer_->lower(*a, bound, ctx), a->range, "a frozen joint");
    if (!j) return;
    joints.push_back(*j);
  }
  std::vector<long long> sorted = joints;
  std::sort(sorted.begin(), sorted.end());
  const std::string name = "frozen(" + joinInts(joints) + ")";
  runtime::FaultSpec fault{
      "frozen(" + joinInts(sorted) + ")", runtime::FaultSpec::Kind::kFrozen, {}, {}, where};
  const JointLayout& layout = env_.joints;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const long long j = joints[i];
    const SourceRange at = f.args[i]->range;
    if (j < 1 || j > layout.robot_joints || layout.task_of_robot[j - 1] < 0) {
      std::string tasks;
      for (int r : layout.robot_of_task)
        tasks += (tasks.empty() ? "" : ", ") + std::to_string(r + 1);
      error(at, name + ": joint " + std::to_string(j) +
                    " is not a task joint (the task joints "
                    "are " +
                    tasks + ")");
      return;
    }
    if (std::count(joints.begin(), joints.end(), j) > 1) {
      error(at, name + " freezes joint " + std::to_string(j) + " twice");
      return;
    }
    fault.frozen.push_back(layout.task_of_robot[j - 1]);
  }
  std::sort(fault.frozen.begin(), fault.frozen.end());
  addFault(std::move(fault), f.name.range);
}

std::optional<long long> SpecBuilder::jointByName(const Expr& name, const Bindings* bound) {
  std::vector<std::string> joints;
  for (const RobotJoint& j : robot_.joints) joints.push_back(j.name);
  if (has_robot_) {
    const auto it = std::find(joints.begin(), joints.end(), name.text);
    if (it != joints.end()) return (it - joints.begin()) + 1;
  } else if (env_.joints.robot_failed) {
    return std::nullopt;  // the model's errors say why
  }
  // A typo of a joint, a loop variable or a global.
  std::vector<std::string> candidates = joints;
  for (const Bindings* b = bound; b; b = b->parent) {
    for (const auto& [n, v] : b->values) candidates.push_back(n);
  }
  for (const auto& [n, sym] : symbols_.all()) {
    if (sym.kind != SymbolKind::kDef) candidates.push_back(n);
  }
  const std::string guess = closestName(name.text, candidates);
  error(name.range, (has_robot_ ? "unknown joint or name '" : "unknown name '") + name.text + "'" +
                        (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
  if (const Symbol* s = guess.empty() ? nullptr : symbols_.find(guess)) {
    note(s->range, "'" + guess + "' defined here");
  }
  return std::nullopt;
}

void SpecBuilder::addStaticFault(const FaultItem& f, const Bindings* bound,
                                 const std::string& where) {
  std::string name = f.name.text;
  LowerContext ctx{true, true, true, "a fault"};  // t allowed: docs/semantics.md 9
  if (f.has_args) {
    std::vector<long long> values;
    for (const ExprPtr& a : f.args) {
      const auto v = lowerer_->constantInteger(lowerer_->lower(*a, bound, ctx), a->range,
                                               "a fault's argument");
      if (!v) return;
      values.push_back(*v);
    }
    name += "(" + joinInts(values) + ")";
  }
  if (!task_ok_) return;  // the tape has no task to add the fault to
  CondTree tree;
  CondTree::Node all{CondTree::Kind::kAnd, 0, {}, {}};
  const int errors_before = diags_.errorCount();
  bool ok = true;
  for (const ExprPtr& c : f.constraints) {
    const auto n = lowerer_->lowerCond(*c, bound, ctx, false, &tree);
    ok = ok && n.has_value();
    if (n) all.children.push_back(*n);
  }
  if (!ok || diags_.errorCount() > errors_before) return;
  if (all.children.empty()) {
    error(f.name.range, "static fault '" + name + "' has no constraints");
    return;
  }
  const uint32_t root = tree.add(std::move(all));
  CondTree simple;
  const uint32_t simple_root = simplifyCond(dag_, tree, root, lowerer_->ops(), &simple);
  // A fault that uses t makes the spec time-extended (docs/semantics.md 9: static faults may use t
  // there; the time-free reduction has none for a fault).
  for (const CondTree::Node& n : simple.nodes) {
    if (fault_time_reason_.empty() && n.kind == CondTree::Kind::kLiteral &&
        dag_.dependsOn(n.h, env_.joints.timeVar())) {
      fault_time_reason_ =
          "fault " + name + "'s '" + std::string(file_.slice(n.range)) + "' uses t";
      fault_time_where_ = file_.where(n.range.begin);
    }
  }
  runtime::FaultSpec fault{name,
                           runtime::FaultSpec::Kind::kStatic,
                           {},
                           buildFormula(simple, simple_root, "fault." + name),
                           where};
  addFault(std::move(fault), f.name.range);
}

void SpecBuilder::addFault(runtime::FaultSpec fault, SourceRange range) {
  for (const auto& [name, first] : fault_names_) {
    if (name == fault.name) {
      error(range, "fault '" + fault.name + "' is declared twice");
      note(first, "first declared here");
      return;
    }
  }
  fault_names_.emplace_back(fault.name, range);
  spec_.faults.push_back(std::move(fault));
}

}  // namespace lc::lang
