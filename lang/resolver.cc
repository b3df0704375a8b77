#include "lang/resolver.h"

#include <algorithm>

#include "lang/builtins.h"

namespace lc::lang {
namespace {

/// Settings whose value is a word, not an expression (checked where the setting is lowered).
bool isWordSetting(const std::string& key) { return key == "containment" || key == "longevity"; }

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
  static const std::vector<std::string> kNames = {"Lw", "util", "util_lo", "util_hi"};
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
              diags_->error(file_, p.range, "'" + p.text + "' is reserved and cannot name a "
                                                           "parameter");
            } else if (locals.has(p.text)) {
              diags_->error(file_, p.range, "duplicate parameter '" + p.text + "' in def '" +
                                                node.name.text + "'");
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
              diags_->error(file_, f.var.range, "loop variable '" + f.var.text +
                                                    "' is already bound in this fault");
            }
            locals.names.push_back(f.var);
          }
          for (const ExprPtr& a : node.args) checkExpr(*a, &locals);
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
          for (const Setting& s : node.options) checkExpr(*s.value, nullptr);
        }
      },
      item.node);
}

void SymbolTable::checkExpr(const Expr& e, const LocalScope* locals) {
  if (e.kind == ExprKind::kName) {
    checkName(e, locals);
    return;
  }
  if (e.kind == ExprKind::kCall) checkCall(e, locals);
  for (const ExprPtr& a : e.args) checkExpr(*a, locals);
}

std::vector<std::string> SymbolTable::candidates(const LocalScope* locals, bool functions) const {
  std::vector<std::string> out;
  if (functions) {
    for (const Builtin& b : builtins()) out.push_back(b.name);
  } else {
    out = {"q", "t"};
    for (const LocalScope* s = locals; s; s = s->parent) {
      for (const Ident& id : s->names) out.push_back(id.text);
    }
  }
  for (const auto& [name, sym] : globals_) {
    if ((sym.kind == SymbolKind::kDef) == functions) out.push_back(name);
  }
  return out;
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
  const std::string guess = closestName(name, candidates(locals, false));
  if (guess.empty()) {
    diags_->error(file_, e.range, "unknown name '" + name + "'");
    return;
  }
  diags_->error(file_, e.range, "unknown name '" + name + "'; did you mean '" + guess + "'?");
  if (const Symbol* s = find(guess)) diags_->note(file_, s->range, "'" + guess + "' defined here");
}

void SymbolTable::checkCall(const Expr& e, const LocalScope* locals) {
  const std::string& name = e.text;
  const std::size_t n = e.args.size();
  if (const Builtin* b = findBuiltin(name)) {
    const bool ok = static_cast<int>(n) >= b->min_args &&
                    (b->max_args < 0 || static_cast<int>(n) <= b->max_args);
    if (!ok) {
      diags_->error(file_, e.op_range, std::string(b->name) + " expects " + arityPhrase(*b) +
                                           ", got " + std::to_string(n));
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
      diags_->error(file_, e.op_range, "'" + name + "' expects " +
                                           plural(s->def->params.size(), "argument") + ", got " +
                                           std::to_string(n));
    } else {
      return;
    }
    diags_->note(file_, s->range, "'" + name + "' defined here");
    return;
  }
  const std::string guess = closestName(name, candidates(locals, true));
  diags_->error(file_, e.op_range,
                "unknown function '" + name + "'" +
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

void SymbolTable::checkCycles() {
  std::map<std::string, int> state;  // 0 new, 1 on the stack, 2 done
  std::vector<std::string> stack;
  for (const auto& [name, sym] : globals_) {
    if (state[name] == 0) visit(name, &stack, &state);
  }
}

// Depth-first search over "global X refers to global Y"; a reference to a global on the
// stack closes a cycle, reported at that reference.
bool SymbolTable::visit(const std::string& name, std::vector<std::string>* stack,
                        std::map<std::string, int>* state) {
  (*state)[name] = 1;
  stack->push_back(name);
  const Symbol& sym = globals_.at(name);
  std::vector<std::pair<std::string, const Expr*>> refs;
  if (sym.kind == SymbolKind::kDef) {
    LocalScope locals;
    for (const Ident& p : sym.def->params) locals.names.push_back(p);
    collectRefs(*sym.def->body, &locals, &refs);
  } else {
    collectRefs(sym.kind == SymbolKind::kParam ? *sym.param->value : *sym.let->value, nullptr,
                &refs);
  }
  for (const auto& [ref, expr] : refs) {
    const int s = (*state)[ref];
    if (s == 2) continue;
    if (s == 0) {
      visit(ref, stack, state);
      continue;
    }
    const auto first = std::find(stack->begin(), stack->end(), ref);
    std::string path;
    for (auto it = first; it != stack->end(); ++it) {
      path += *it + " -> ";
      cyclic_[*it] = true;
    }
    path += ref;
    const Symbol& target = globals_.at(ref);
    if (target.kind == SymbolKind::kDef) {
      diags_->error(file_, expr->op_range,
                    "recursive call of '" + ref + "' (" + path +
                        "); defs are expanded where they are called and cannot recurse");
    } else {
      diags_->error(file_, expr->range,
                    "'" + ref + "' is defined in terms of itself (" + path + ")");
    }
    diags_->note(file_, target.range, "'" + ref + "' defined here");
  }
  stack->pop_back();
  (*state)[name] = 2;
  return true;
}

}  // namespace lc::lang
