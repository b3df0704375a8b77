#include "lang/resolver.h"

#include <algorithm>

#include "lang/builtins.h"

namespace lc::lang {
namespace {

/// Settings whose value is a word, not an expression (checked where the setting is lowered).
bool isWordSetting(const std::string& key) {
  return key == "containment" || key == "longevity" || key == "reproduces";
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

}  // namespace

bool LocalScope::has(const std::string& name) const {
  for (const LocalScope* s = this; s; s = s->parent) {
    for (const Ident& id : s->names) {
      if (id.text == name) return true;
    }
  }
  return false;
}

const std::vector<std::string>& SymbolTable::perfNames() {
  static const std::vector<std::string> kNames = {"Lw",      "util", "util_lo",
                                                  "util_hi", "t_lo", "t_hi"};
  return kNames;
}

const Symbol* SymbolTable::find(const std::string& name) const {
  const auto it = globals_.find(name);
  return it == globals_.end() ? nullptr : &it->second;
}

bool SymbolTable::isCyclic(const std::string& name) const {
  const auto it = cyclic_.find(name);
  return it != cyclic_.end() && it->second;
}

void SymbolTable::declare(const Ident& name, Symbol symbol) {
  if (name.text == "q" || name.text == "t") {
    diags_->error(file_, name.range,
                  "'" + name.text + "' is reserved: it is " +
                      (name.text == "q" ? "the joint vector" : "time"));
    return;
  }
  if (findBuiltin(name.text)) {
    diags_->error(file_, name.range,
                  "'" + name.text + "' is a built-in function and cannot be redefined");
    return;
  }
  const auto [it, inserted] = globals_.emplace(name.text, symbol);
  if (!inserted) {
    diags_->error(file_, name.range, "redefinition of '" + name.text + "'");
    diags_->note(file_, it->second.range, "'" + name.text + "' first defined here");
  }
}

void SymbolTable::build(const SpecAst& ast, DiagnosticEngine& diags) {
  file_ = ast.file;
  diags_ = &diags;
  for (const Item& item : ast.items) {
    if (const auto* p = std::get_if<ParamItem>(&item.node)) {
      declare(p->name, {SymbolKind::kParam, p->name.text, p->name.range, p, nullptr, nullptr});
    } else if (const auto* l = std::get_if<LetItem>(&item.node)) {
      declare(l->name, {SymbolKind::kLet, l->name.text, l->name.range, nullptr, l, nullptr});
    } else if (const auto* d = std::get_if<DefItem>(&item.node)) {
      declare(d->name, {SymbolKind::kDef, d->name.text, d->name.range, nullptr, nullptr, d});
    }
  }
  std::vector<std::string> values = {"q", "t"}, functions;
  for (const Builtin& b : builtins()) functions.push_back(b.name);
  for (const auto& [name, sym] : globals_) {
    (sym.kind == SymbolKind::kDef ? functions : values).push_back(name);
  }
  value_names_ = NameIndex(std::move(values));
  function_names_ = NameIndex(std::move(functions));
  for (const Item& item : ast.items) checkItem(item);
  checkCycles();
}

void SymbolTable::checkItem(const Item& item) {
  std::visit(
      [&](const auto& node) {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<T, ParamItem> || std::is_same_v<T, LetItem>) {
          checkExpr(*node.value, nullptr);
        } else if constexpr (std::is_same_v<T, DefItem>) {
          LocalScope locals;
          for (const Ident& p : node.params) {
            if (p.text == "q" || p.text == "t") {
              diags_->error(file_, p.range,
                            "'" + p.text +
                                "' is reserved and cannot name a "
                                "parameter");
            } else if (locals.has(p.text)) {
              diags_->error(file_, p.range,
                            "duplicate parameter '" + p.text + "' in def '" + node.name.text + "'");
            }
            locals.names.push_back(p);
          }
          checkExpr(*node.body, &locals);
        } else if constexpr (std::is_same_v<T, TaskItem>) {
          for (const ExprPtr& c : node.constraints) checkExpr(*c, nullptr);
        } else if constexpr (std::is_same_v<T, FaultItem>) {
          LocalScope locals;
          for (const ForClause& f : node.fors) {
            checkExpr(*f.range, &locals);
            if (locals.has(f.var.text)) {
              diags_->error(file_, f.var.range,
                            "loop variable '" + f.var.text + "' is already bound in this fault");
            }
            locals.names.push_back(f.var);
          }
          for (const ExprPtr& a : node.args) {
            // frozen(elbow): a name that is nothing else may be a robot joint's; the fault's
            // lowering knows the robot and reports it if it is not (lang/lower_faults.cc).
            if (node.name.text == "frozen" && isJointNameCandidate(*a, &locals)) continue;
            checkExpr(*a, &locals);
          }
          for (const ExprPtr& c : node.constraints) checkExpr(*c, &locals);
        } else if constexpr (std::is_same_v<T, GridItem> || std::is_same_v<T, SettingsItem> ||
                             std::is_same_v<T, OutputItem>) {
          for (const Setting& s : node.settings) {
            if (!isWordSetting(s.key.text)) checkExpr(*s.value, nullptr);
          }
        } else if constexpr (std::is_same_v<T, PerfItem>) {
          LocalScope locals;
          for (const std::string& n : perfNames()) locals.names.push_back({n, {}});
          checkExpr(*node.value, &locals);
        } else if constexpr (std::is_same_v<T, PathItem>) {
          checkExpr(*node.start, nullptr);
          if (node.end) checkExpr(*node.end, nullptr);
          for (const Setting& s : node.options) checkExpr(*s.value, nullptr);
        } else if constexpr (std::is_same_v<T, BaselineItem>) {
          if (node.target) checkExpr(*node.target, nullptr);
        }
      },
      item.node);
}

bool SymbolTable::isJointNameCandidate(const Expr& e, const LocalScope* locals) const {
  return e.kind == ExprKind::kName && !(locals && locals->has(e.text)) && e.text != "q" &&
         e.text != "t" && !find(e.text) && !findBuiltin(e.text);
}

void SymbolTable::checkExpr(const Expr& e, const LocalScope* locals) {
  if (e.kind == ExprKind::kName) {
    checkName(e, locals);
    return;
  }
  if (e.kind == ExprKind::kCall) checkCall(e, locals);
  for (const ExprPtr& a : e.args) checkExpr(*a, locals);
}

std::string SymbolTable::suggestion(const std::string& name, const LocalScope* locals,
                                    bool functions) const {
  if (diags_->full()) return "";
  Suggestion best = (functions ? function_names_ : value_names_).closest(name);
  if (!functions) {
    std::vector<std::string> local_names;
    for (const LocalScope* s = locals; s; s = s->parent) {
      for (const Ident& id : s->names) local_names.push_back(id.text);
    }
    const Suggestion local = closestSuggestion(name, local_names);
    if (!local.name.empty() && (best.name.empty() || local.distance < best.distance ||
                                (local.distance == best.distance && local.name < best.name))) {
      best = local;
    }
  }
  return best.name;
}

void SymbolTable::checkName(const Expr& e, const LocalScope* locals) {
  const std::string& name = e.text;
  if ((locals && locals->has(name)) || name == "q" || name == "t") return;
  if (const Symbol* s = find(name)) {
    if (s->kind == SymbolKind::kDef) {
      diags_->error(file_, e.range, "'" + name + "' is a function; call it as " + name + "(...)");
      diags_->note(file_, s->range, "'" + name + "' defined here");
    }
    return;
  }
  if (findBuiltin(name)) {
    diags_->error(file_, e.range,
                  "'" + name + "' is a built-in function; call it as " + name + "(...)");
    return;
  }
  const std::string guess = suggestion(name, locals, false);
  if (guess.empty()) {
    diags_->error(file_, e.range, "unknown name " + quotedName(name));
    return;
  }
  diags_->error(file_, e.range,
                "unknown name " + quotedName(name) + "; did you mean '" + guess + "'?");
  if (const Symbol* s = find(guess)) diags_->note(file_, s->range, "'" + guess + "' defined here");
}

void SymbolTable::checkCall(const Expr& e, const LocalScope* locals) {
  const std::string& name = e.text;
  const std::size_t n = e.args.size();
  if (const Builtin* b = findBuiltin(name)) {
    const bool ok = static_cast<int>(n) >= b->min_args &&
                    (b->max_args < 0 || static_cast<int>(n) <= b->max_args);
    if (!ok) {
      diags_->error(
          file_, e.op_range,
          std::string(b->name) + " expects " + arityPhrase(*b) + ", got " + std::to_string(n));
    }
    return;
  }
  if ((locals && locals->has(name)) || name == "q" || name == "t") {
    diags_->error(file_, e.op_range, "'" + name + "' is not a function");
    return;
  }
  if (const Symbol* s = find(name)) {
    if (s->kind != SymbolKind::kDef) {
      diags_->error(file_, e.op_range, "'" + name + "' is not a function");
    } else if (s->def->params.size() != n) {
      diags_->error(file_, e.op_range,
                    "'" + name + "' expects " + plural(s->def->params.size(), "argument") +
                        ", got " + std::to_string(n));
    } else {
      return;
    }
    diags_->note(file_, s->range, "'" + name + "' defined here");
    return;
  }
  const std::string guess = suggestion(name, locals, true);
  diags_->error(file_, e.op_range,
                "unknown function " + quotedName(name) +
                    (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
  if (const Symbol* s = guess.empty() ? nullptr : find(guess)) {
    diags_->note(file_, s->range, "'" + guess + "' defined here");
  }
}

void SymbolTable::collectRefs(const Expr& e, const LocalScope* locals,
                              std::vector<std::pair<std::string, const Expr*>>* out) const {
  if (e.kind == ExprKind::kName || e.kind == ExprKind::kCall) {
    const bool shadowed = e.kind == ExprKind::kName && locals && locals->has(e.text);
    if (!shadowed && find(e.text)) out->emplace_back(e.text, &e);
  }
  for (const ExprPtr& a : e.args) collectRefs(*a, locals, out);
}

std::vector<std::pair<std::string, const Expr*>> SymbolTable::refsOf(const Symbol& sym) const {
  std::vector<std::pair<std::string, const Expr*>> refs;
  if (sym.kind == SymbolKind::kDef) {
    LocalScope locals;
    for (const Ident& p : sym.def->params) locals.names.push_back(p);
    collectRefs(*sym.def->body, &locals, &refs);
  } else {
    collectRefs(sym.kind == SymbolKind::kParam ? *sym.param->value : *sym.let->value, nullptr,
                &refs);
  }
  return refs;
}

namespace {

/// "a -> b -> c -> a" for the cycle stack[first..] -> ref; a long cycle shows its first and
/// last names only (a cycle of 100,000 lets must not make a 100,000-name message).
std::string cyclePath(const std::vector<const std::string*>& stack, std::size_t first,
                      const std::string& ref) {
  constexpr std::size_t kShown = 4;
  const std::size_t n = stack.size() - first;
  std::string path;
  for (std::size_t k = 0; k < n; ++k) {
    if (n > 2 * kShown && k == kShown) {
      path += "... (" + std::to_string(n - 2 * kShown) + " more) -> ";
      k = n - kShown;
    }
    path += *stack[first + k] + " -> ";
  }
  return path + ref;
}

/// A use of global `to` (by number) in another global's definition, at `at`.
struct GlobalRef {
  std::size_t to;
  const Expr* at;
};

/// Depth-first search over "global X refers to global Y", with an explicit stack (a chain of
/// 10,000 lets must not overflow the call stack). A reference to a global on the search path
/// closes a cycle. Every global of a strongly connected component with a cycle (Tarjan's
/// lowlinks) is cyclic. O(globals + references).
class CycleSearch {
 public:
  struct Closing {
    std::size_t target;  ///< the global the reference goes back to
    const Expr* at;
    std::string cycle;  ///< "a -> b -> a"
  };

  CycleSearch(const std::vector<const Symbol*>& syms,
              const std::vector<std::vector<GlobalRef>>& refs)
      : syms_(syms),
        refs_(refs),
        index_(syms.size(), kNone),
        lowlink_(syms.size(), 0),
        on_path_(syms.size(), kNone),
        in_component_(syms.size(), 0),
        self_loop_(syms.size(), 0) {}

  /// Searches from every global in number order.
  void run() {
    for (std::size_t root = 0; root < syms_.size(); ++root) {
      if (index_[root] != kNone) continue;
      enter(root);
      while (!frames_.empty()) {
        const std::size_t v = frames_.back().first;
        if (frames_.back().second < refs_[v].size()) {
          follow(v, refs_[v][frames_.back().second++]);
        } else {
          leave(v);
        }
      }
    }
  }

  std::vector<Closing> closings;    ///< every reference that closes a cycle, in search order
  std::vector<std::size_t> cyclic;  ///< the globals of components with a cycle

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  void enter(std::size_t v) {
    index_[v] = lowlink_[v] = counter_++;
    on_path_[v] = path_.size();
    path_.push_back(&syms_[v]->name);
    component_.push_back(v);
    in_component_[v] = 1;
    frames_.emplace_back(v, 0);
  }

  void follow(std::size_t v, const GlobalRef& r) {
    const std::size_t w = r.to;
    if (index_[w] == kNone) {
      enter(w);
      return;
    }
    if (in_component_[w]) lowlink_[v] = std::min(lowlink_[v], index_[w]);
    if (w == v) self_loop_[v] = 1;
    if (on_path_[w] != kNone) {
      closings.push_back({w, r.at, cyclePath(path_, on_path_[w], syms_[w]->name)});
    }
  }

  void leave(std::size_t v) {
    frames_.pop_back();
    on_path_[v] = kNone;
    path_.pop_back();
    if (!frames_.empty()) {
      const std::size_t parent = frames_.back().first;
      lowlink_[parent] = std::min(lowlink_[parent], lowlink_[v]);
    }
    if (lowlink_[v] != index_[v]) return;
    std::vector<std::size_t> members;
    do {
      members.push_back(component_.back());
      in_component_[component_.back()] = 0;
      component_.pop_back();
    } while (members.back() != v);
    if (members.size() > 1 || self_loop_[v]) {
      cyclic.insert(cyclic.end(), members.begin(), members.end());
    }
  }

  const std::vector<const Symbol*>& syms_;
  const std::vector<std::vector<GlobalRef>>& refs_;
  std::vector<std::size_t> index_, lowlink_, on_path_;
  std::vector<char> in_component_, self_loop_;
  std::vector<const std::string*> path_;  // the search path, as names (for cycle messages)
  std::vector<std::size_t> component_;    // Tarjan's stack
  std::vector<std::pair<std::size_t, std::size_t>> frames_;  // (global, next reference)
  std::size_t counter_ = 0;
};

}  // namespace

// Globals are numbered in name order, so the reports come in the same order for any spec
// layout. A cycle is reported at the reference that closes it.
void SymbolTable::checkCycles() {
  std::vector<const Symbol*> syms;
  std::map<std::string, std::size_t> number;
  for (const auto& [name, sym] : globals_) {
    number.emplace(name, syms.size());
    syms.push_back(&sym);
  }
  std::vector<std::vector<GlobalRef>> refs(syms.size());
  for (std::size_t i = 0; i < syms.size(); ++i) {
    for (const auto& [ref, expr] : refsOf(*syms[i])) {
      const std::size_t k = number.at(ref);
      refs[i].push_back({k, expr});
      if (syms[i]->kind != SymbolKind::kDef && expr->kind == ExprKind::kName &&
          syms[k]->kind != SymbolKind::kDef) {
        value_refs_[syms[i]->name].push_back(syms[k]);
      }
    }
  }
  CycleSearch search(syms, refs);
  search.run();
  for (const CycleSearch::Closing& c : search.closings) {
    const Symbol& target = *syms[c.target];
    const std::string& ref = target.name;
    if (target.kind == SymbolKind::kDef) {
      diags_->error(file_, c.at->op_range,
                    "recursive call of '" + ref + "' (" + c.cycle +
                        "); defs are expanded where they are called and cannot recurse");
    } else {
      diags_->error(file_, c.at->range,
                    "'" + ref + "' is defined in terms of itself (" + c.cycle + ")");
    }
    diags_->note(file_, target.range, "'" + ref + "' defined here");
  }
  for (std::size_t m : search.cyclic) cyclic_[syms[m]->name] = true;
}

const std::vector<const Symbol*>& SymbolTable::valueRefs(const std::string& name) const {
  static const std::vector<const Symbol*> kNone;
  const auto it = value_refs_.find(name);
  return it == value_refs_.end() ? kNone : it->second;
}

}  // namespace lc::lang
