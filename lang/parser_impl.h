#pragma once
// The parser's internals, shared by parser.cc (tokens, errors, recovery, the spec loop),
// parser_expr.cc (expressions, one precedence table) and parser_items.cc (items and blocks).
// Not part of the front end's interface: include lang/parser.h instead.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/ast.h"
#include "lang/compile_guard.h"
#include "lang/diagnostics.h"
#include "lang/source_file.h"
#include "lang/token.h"

namespace lc::lang {

/// Deepest recursion of the expression parser (parentheses, brackets, unary operators).
inline constexpr int kMaxNesting = 100;

class Parser {
 public:
  /// `guard` (may be null) is asked every kGuardEvery tokens (lang/compile_guard.h).
  Parser(const SourceFile& file, DiagnosticEngine& diags, const CompileGuard* guard = nullptr);

  SpecAst parseSpec();
  ExprPtr parseWholeExpression();

 private:
  // --- tokens (parser.cc)
  const Token& cur() const { return toks_[pos_]; }
  const Token& prev() const { return toks_[pos_ > 0 ? pos_ - 1 : 0]; }
  const Token& peekAt(std::size_t k) const;
  bool check(TokenKind k) const { return cur().kind == k; }
  bool match(TokenKind k);
  const Token& advance();
  std::string_view text(const Token& t) const { return file_.slice(t.range); }
  uint32_t lineOf(const Token& t) const { return file_.lineCol(t.range.begin).line; }
  /// "')'", "name 'goal'", "number '3'", "'task'", "end of line".
  std::string describe(const Token& t) const;
  bool atLineEnd() const;
  void skipNewlines();

  // --- errors and recovery (parser.cc)
  void errorAt(SourceRange range, std::string message);
  /// Reports at the current token (a lexical error token reports its own message instead);
  /// at an end of line or file the caret goes just after the previous token.
  void errorAtCurrent(std::string message);
  /// "unexpected X; <what>" at the current token, with hints for common slips.
  void unexpected(std::string_view what);
  bool expect(TokenKind kind, std::string_view after);
  /// Expects `close`; else "expected ')' to close '(' at line N" (or `opener` if given).
  bool expectClose(TokenKind close, const Token& open, std::string_view opener = {});
  void expectLineEnd();
  void syncItem();
  void syncInBlock();

  // --- expressions (parser_expr.cc)
  ExprPtr parseExpr();
  ExprPtr parseSubExpr(int limit);
  ExprPtr parseSuffixed();
  ExprPtr parsePrimary();
  ExprPtr parseNumber();
  ExprPtr parseParens();
  ExprPtr parseVector();
  ExprPtr parseIf();
  ExprPtr parseCall(ExprPtr callee);
  ExprPtr parseIndex(ExprPtr base);
  ExprPtr parseRange(std::string_view context);
  ExprPtr parseJointRef();
  ExprPtr finishRange(ExprPtr lo);  ///< at '..': lo '..' expr
  bool parseArgs(TokenKind close, const Token& open, std::vector<ExprPtr>* out);
  ExprPtr makeError(SourceRange range);
  ExprPtr makeLeaf(ExprKind kind, SourceRange range);
  /// Fills height and range from the operands; reports and returns kError if too tall.
  ExprPtr finish(ExprPtr e);

  // --- items (parser_items.cc)
  void parseItem(SpecAst* ast);
  Ident parseName(std::string_view after);
  // Item parsers, one per item keyword (parseItem dispatches through a table of them).
  ItemNode parseRobot(const Token& keyword);
  ItemNode parseJoints(const Token& keyword);
  ItemNode parseParam(const Token& keyword);
  ItemNode parseLet(const Token& keyword);
  ItemNode parseDef(const Token& keyword);
  ItemNode parseTask(const Token& keyword);
  ItemNode parseFault(const Token& keyword);
  ItemNode parseSettingsItem(const Token& keyword);
  ItemNode parsePerf(const Token& keyword);
  ItemNode parsePath(const Token& keyword);
  ItemNode parseBaseline(const Token& keyword);
  bool parseConstraintBlock(const Token& keyword, std::vector<ExprPtr>* out);
  bool parseSettingBlock(const Token& keyword, std::vector<Setting>* out);
  bool parseBlock(const Token& keyword, bool settings, const std::function<void()>& entry);
  void endOfEntry(bool settings, std::string_view what);
  void parseBinding(std::string_view keyword, Ident* name, ExprPtr* value);
  bool openBrace(const Token& keyword);
  Setting parseSetting();
  void parseForClause(std::vector<ForClause>* out);

  /// The guard stopped the compile: one error at the current token, then the end of the file.
  void stop(const std::string& why);

  const SourceFile& file_;
  DiagnosticEngine& diags_;
  const CompileGuard* guard_ = nullptr;
  std::vector<Token> toks_;
  std::size_t pos_ = 0;
  bool stopped_ = false;  ///< the guard stopped the parse: no more errors are reported
  bool panic_ = false;    ///< an error was reported; stay quiet until the next sync point
  int depth_ = 0;         ///< current expression nesting
  int errors_ = 0;        ///< errors this parser reported
};

}  // namespace lc::lang
