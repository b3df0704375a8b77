#pragma once
// Name resolution of a parsed spec: the global names (param, let, def), the reserved ones (q,
// t, the built-ins), and a walk over every expression of every item that reports unknown names
// ("unknown name 'prx'; did you mean 'prox'?" + "note: 'prox' defined here"), redefinitions
// (with a note at the first definition), names used as the wrong kind (a function as a value,
// a value called as a function) and recursion among defs (with the cycle). Lowering
// (lang/lowerer.h) looks names up in the same table and never reports them again.

#include <map>
#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/diagnostics.h"

namespace lc::lang {

enum class SymbolKind : uint8_t { kParam, kLet, kDef };

struct Symbol {
  SymbolKind kind = SymbolKind::kParam;
  std::string name;
  SourceRange range;  ///< the name at its definition
  const ParamItem* param = nullptr;
  const LetItem* let = nullptr;
  const DefItem* def = nullptr;
};

/// Names that only exist inside one construct: def parameters, `for` loop variables, the perf
/// variables (Lw, util, util_lo, util_hi).
struct LocalScope {
  const LocalScope* parent = nullptr;
  std::vector<Ident> names;
  bool has(const std::string& name) const;
};

class SymbolTable {
 public:
  /// Collects the globals and checks every expression of the spec. Errors go to diags.
  void build(const SpecAst& ast, DiagnosticEngine& diags);

  const Symbol* find(const std::string& name) const;
  /// True if e is a bare name that is not a local, a global, q, t or a built-in: in
  /// `frozen(...)` it names a robot joint (or nothing: reported where the fault is lowered).
  bool isJointNameCandidate(const Expr& e, const LocalScope* locals) const;
  const std::map<std::string, Symbol>& all() const { return globals_; }
  /// True if the global is part of a definition cycle (recursive def, let defined in terms of
  /// itself; already reported): lowering skips it.
  bool isCyclic(const std::string& name) const;

  /// The params and lets that the value of param or let `name` names directly (not through
  /// def calls), each once per use, in the order of use. Lowering computes them first
  /// (lang/lowerer.cc), so a chain of names is never lowered by recursion.
  const std::vector<const Symbol*>& valueRefs(const std::string& name) const;

  /// Names of the perf expression's variables.
  static const std::vector<std::string>& perfNames();

 private:
  void declare(const Ident& name, Symbol symbol);
  void checkExpr(const Expr& e, const LocalScope* locals);
  void checkName(const Expr& e, const LocalScope* locals);
  void checkCall(const Expr& e, const LocalScope* locals);
  void checkItem(const Item& item);
  void checkCycles();
  /// The globals sym's value or body refers to, each with its first use.
  std::vector<std::pair<std::string, const Expr*>> refsOf(const Symbol& sym) const;
  /// "did you mean" for an unknown name (functions: an unknown function) among the locals,
  /// q, t and the globals (functions: the built-ins and defs); "" when the error limit is
  /// reached (the message would not be shown).
  std::string suggestion(const std::string& name, const LocalScope* locals, bool functions) const;
  /// The globals an expression refers to (names not shadowed by locals, and def calls), each
  /// with its first use.
  void collectRefs(const Expr& e, const LocalScope* locals,
                   std::vector<std::pair<std::string, const Expr*>>* out) const;

  const SourceFile* file_ = nullptr;
  DiagnosticEngine* diags_ = nullptr;
  std::map<std::string, Symbol> globals_;
  NameIndex value_names_;     ///< q, t, params and lets
  NameIndex function_names_;  ///< built-ins and defs
  std::map<std::string, bool> cyclic_;
  std::map<std::string, std::vector<const Symbol*>> value_refs_;
};

}  // namespace lc::lang
