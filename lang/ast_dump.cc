// dumpAst: the parse tree as S-expressions, for tests and `lcrun check --dump-ast`.

#include <charconv>
#include <string>
#include <type_traits>

#include "lang/ast.h"
#include "lang/operators.h"

namespace lc::lang {
namespace {

std::string numberText(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string rangeText(SourceRange r) {
  return "@" + std::to_string(r.begin) + "-" + std::to_string(r.end);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

class Dumper {
 public:
  explicit Dumper(bool ranges) : ranges_(ranges) {}

  std::string expr(const Expr& e) {
    std::string s = exprBody(e);
    if (ranges_) s += rangeText(e.range);
    return s;
  }

  std::string ident(const Ident& id) { return ranges_ ? id.text + rangeText(id.range) : id.text; }

  std::string list(const std::vector<ExprPtr>& es) {
    std::string s;
    for (const auto& e : es) s += " " + (e ? expr(*e) : std::string("<null>"));
    return s;
  }

  std::string settings(const std::vector<Setting>& ss) {
    std::string s;
    for (const auto& st : ss) {
      s += " (" + ident(st.key) + " " + (st.value ? expr(*st.value) : "<null>") + ")";
    }
    return s;
  }

  std::string item(const Item& it) {
    std::string s = std::visit([this](const auto& n) { return node(n); }, it.node);
    if (ranges_) s += rangeText(it.range);
    return s;
  }

 private:
  std::string exprBody(const Expr& e) {
    switch (e.kind) {
      case ExprKind::kNumber: {
        std::string s = numberText(e.number);
        if (e.unit == Unit::kDeg) s += "deg";
        if (e.unit == Unit::kRad) s += "rad";
        return s;
      }
      case ExprKind::kBool:
        return e.boolean ? "true" : "false";
      case ExprKind::kString:
        return quoted(e.text);
      case ExprKind::kName:
        return e.text;
      case ExprKind::kUnary:
        return std::string("(") + (e.unary_op == UnaryOp::kNeg ? "-" : "not") + list(e.args) + ")";
      case ExprKind::kBinary:
        return std::string("(") + binaryOpSpelling(e.binary_op) + list(e.args) + ")";
      case ExprKind::kCall:
        return "(call " + e.text + list(e.args) + ")";
      case ExprKind::kIndex:
        return "(index" + list(e.args) + ")";
      case ExprKind::kVector:
        return "(vector" + list(e.args) + ")";
      case ExprKind::kIf:
        return "(if" + list(e.args) + ")";
      case ExprKind::kRange:
        return "(range" + list(e.args) + ")";
      case ExprKind::kError:
        return "<error>";
    }
    return "<?>";
  }

  std::string node(const RobotItem& n) {
    return "(robot " + ident(n.name) + " " + quoted(n.path) + settings(n.options) + ")";
  }
  std::string node(const JointsItem& n) { return "(joints" + list(n.entries) + ")"; }
  std::string node(const ParamItem& n) {
    return "(param " + ident(n.name) + " " + expr(*n.value) + ")";
  }
  std::string node(const LetItem& n) {
    return "(let " + ident(n.name) + " " + expr(*n.value) + ")";
  }
  std::string node(const DefItem& n) {
    std::string s = "(def " + ident(n.name) + " (";
    for (std::size_t i = 0; i < n.params.size(); ++i) s += (i ? " " : "") + ident(n.params[i]);
    return s + ") " + expr(*n.body) + ")";
  }
  std::string node(const TaskItem& n) { return "(task" + list(n.constraints) + ")"; }
  std::string node(const FaultItem& n) {
    std::string s = "(fault " + ident(n.name);
    if (n.has_args) s += " (args" + list(n.args) + ")";
    for (const auto& f : n.fors) s += " (for " + ident(f.var) + " " + expr(*f.range) + ")";
    if (n.has_block) s += " (block" + list(n.constraints) + ")";
    return s + ")";
  }
  std::string node(const GridItem& n) { return "(grid" + settings(n.settings) + ")"; }
  std::string node(const SettingsItem& n) { return "(settings" + settings(n.settings) + ")"; }
  std::string node(const OutputItem& n) { return "(output" + settings(n.settings) + ")"; }
  std::string node(const PerfItem& n) { return "(perf " + expr(*n.value) + ")"; }
  std::string node(const PathItem& n) {
    return "(path " + ident(n.name) + " " + expr(*n.start) + (n.end ? " to " + expr(*n.end) : "") +
           settings(n.options) + ")";
  }
  std::string node(const BaselineItem& n) {
    return "(baseline " + ident(n.method) + (n.target ? " to " + expr(*n.target) : "") + ")";
  }

  bool ranges_;
};

}  // namespace

std::string dumpExpr(const Expr& expr, bool ranges) { return Dumper(ranges).expr(expr); }

std::string dumpAst(const SpecAst& ast, bool ranges) {
  Dumper d(ranges);
  std::string out;
  for (const auto& it : ast.items) out += d.item(it) + "\n";
  return out;
}

}  // namespace lc::lang
