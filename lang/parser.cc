// The parser's token handling, error reporting and panic-mode recovery, and the entry points.
// Expressions are in parser_expr.cc, items and blocks in parser_items.cc.

#include "lang/parser.h"

#include "lang/lexer.h"
#include "lang/parser_impl.h"

namespace lc::lang {

Parser::Parser(const SourceFile& file, DiagnosticEngine& diags, const CompileGuard* guard)
    : file_(file), diags_(diags), guard_(guard && *guard ? guard : nullptr) {
  std::optional<std::string> why;
  toks_ = lexAll(file, guard_, &why);
  if (why) {
    pos_ = toks_.size() - 1;  // where the lexer stopped
    stop(*why);
  }
}

void Parser::stop(const std::string& why) {
  // Reported where the parse (or the lexer) stands; then the parse jumps to the end of the
  // file, quietly (no "expected ..." errors for what it no longer reads).
  diags_.error(&file_, toks_[pos_].range, "the compile stopped here: " + why);
  ++errors_;
  stopped_ = true;
  pos_ = toks_.size() - 1;
}

const Token& Parser::peekAt(std::size_t k) const {
  const std::size_t i = pos_ + k;
  return i < toks_.size() ? toks_[i] : toks_.back();
}

bool Parser::match(TokenKind k) {
  if (!check(k)) return false;
  advance();
  return true;
}

const Token& Parser::advance() {
  const Token& t = toks_[pos_];
  if (pos_ + 1 < toks_.size()) ++pos_;  // the final kEof is never passed
  if (guard_ && pos_ % kGuardEvery == 0) {
    if (const std::optional<std::string> why = (*guard_)(0)) stop(*why);
  }
  return t;
}

bool Parser::atLineEnd() const {
  return check(TokenKind::kNewline) || check(TokenKind::kSemicolon) || check(TokenKind::kEof);
}

void Parser::skipNewlines() {
  while (check(TokenKind::kNewline) || check(TokenKind::kSemicolon)) advance();
}

std::string Parser::describe(const Token& t) const {
  const std::string s(text(t));
  if (t.kind == TokenKind::kIdent) return "name '" + s + "'";
  if (t.kind == TokenKind::kNumber) return "number '" + s + "'";
  if (t.kind == TokenKind::kString) return "string " + s;
  if (t.kind == TokenKind::kNewline || t.kind == TokenKind::kEof) {
    return std::string(tokenKindName(t.kind));
  }
  return "'" + s + "'";
}

void Parser::errorAt(SourceRange range, std::string message) {
  if (panic_ || stopped_) return;  // one error per broken construct; the next sync point re-arms
  panic_ = true;
  ++errors_;
  diags_.error(&file_, range, std::move(message));
}

void Parser::errorAtCurrent(std::string message) {
  const Token& t = cur();
  if (t.kind == TokenKind::kError) {
    errorAt(t.range, lexErrorMessage(t.error, text(t)));
    return;
  }
  // Something is missing: point just after the previous token when the current one is on a
  // later line (or is the end of the line), as clang does for a missing ';'.
  std::size_t last = pos_;
  while (last > 0 && (toks_[last - 1].kind == TokenKind::kNewline ||
                      toks_[last - 1].kind == TokenKind::kSemicolon)) {
    --last;
  }
  const uint32_t prev_end = last > 0 ? toks_[last - 1].range.end : 0;
  const bool other_line = last > 0 && (t.kind == TokenKind::kNewline || t.kind == TokenKind::kEof ||
                                       lineOf(t) != file_.lineCol(prev_end).line);
  if (other_line) {
    const uint32_t at = prev_end;
    errorAt({at, at}, std::move(message));
    return;
  }
  errorAt(t.range, std::move(message));
}

void Parser::unexpected(std::string_view what) {
  const Token& t = cur();
  std::string msg = "unexpected " + describe(t);
  if (t.kind == TokenKind::kDotDot) {
    msg += "; ranges 'a..b' are allowed only in 'joints' and in 'for' clauses";
  } else if (t.kind == TokenKind::kAssign) {
    msg += "; a constraint compares with '<=', '>=', '<', '>' or '=='";
  } else if (t.kind == TokenKind::kIdent && (text(t) == "deg" || text(t) == "rad")) {
    msg += "; write the unit right after the number, as in '30deg'";
  } else {
    msg += "; ";
    msg += what;
  }
  if (t.kind == TokenKind::kError) {
    errorAtCurrent("");  // the lexical error's own message
  } else {
    errorAt(t.range, std::move(msg));
  }
}

bool Parser::expect(TokenKind kind, std::string_view after) {
  if (match(kind)) return true;
  std::string msg =
      "expected '" + std::string(tokenKindName(kind)) + "' after " + std::string(after);
  if (!atLineEnd()) msg += ", found " + describe(cur());
  errorAtCurrent(std::move(msg));
  return false;
}

bool Parser::expectClose(TokenKind close, const Token& open, std::string_view opener) {
  if (match(close)) return true;
  std::string msg = "expected '" + std::string(tokenKindName(close)) + "' to close ";
  msg += opener.empty() ? "'" + std::string(text(open)) + "'" : std::string(opener);
  msg += " at line " + std::to_string(lineOf(open));
  errorAtCurrent(std::move(msg));
  return false;
}

void Parser::expectLineEnd() {
  if (atLineEnd()) {
    if (!check(TokenKind::kEof)) advance();
    return;
  }
  unexpected("expected end of line");
}

// Top-level recovery: skip the rest of the broken item, with the brackets and braced block it
// opened, up to the end of its line or the next item keyword.
void Parser::syncItem() {
  panic_ = false;
  int nest = 0;
  while (!check(TokenKind::kEof) && !isItemKeyword(cur().kind)) {
    const TokenKind k = advance().kind;
    if (k == TokenKind::kLBrace || k == TokenKind::kLParen || k == TokenKind::kLBracket) ++nest;
    if ((k == TokenKind::kRBrace || k == TokenKind::kRParen || k == TokenKind::kRBracket) &&
        nest > 0) {
      --nest;
    }
    if (nest == 0 && (k == TokenKind::kNewline || k == TokenKind::kSemicolon)) return;
  }
}

// Recovery inside a block: skip to the next line, or stop before its '}' or an item keyword.
void Parser::syncInBlock() {
  panic_ = false;
  int nest = 0;
  while (!check(TokenKind::kEof) && !(nest == 0 && check(TokenKind::kRBrace)) &&
         !isItemKeyword(cur().kind)) {
    const TokenKind k = advance().kind;
    if (k == TokenKind::kLParen || k == TokenKind::kLBracket) ++nest;
    if ((k == TokenKind::kRParen || k == TokenKind::kRBracket) && nest > 0) --nest;
    if (k == TokenKind::kRBrace) nest = 0;
    if (nest == 0 && (k == TokenKind::kNewline || k == TokenKind::kSemicolon)) return;
  }
}

// spec -> { NEWLINE } { item ( NEWLINE | ';' | EOF ) { NEWLINE } } EOF
SpecAst Parser::parseSpec() {
  SpecAst ast;
  ast.file = &file_;
  for (;;) {
    skipNewlines();
    if (check(TokenKind::kEof)) break;
    if (isItemKeyword(cur().kind)) {
      parseItem(&ast);
      if (!panic_) expectLineEnd();
    } else {
      const bool assignment = check(TokenKind::kIdent) && peekAt(1).kind == TokenKind::kAssign;
      if (assignment) {
        const std::string name(text(cur()));
        errorAtCurrent("unexpected name '" + name +
                       "' at the start of an item; did you mean 'param " + name +
                       " = ...' or 'let " + name + " = ...'?");
      } else {
        unexpected(
            "expected an item: robot, joints, param, let, def, task, fault, grid, "
            "settings, perf, path, baseline or output");
      }
      advance();  // always make progress
    }
    if (panic_) syncItem();
  }
  return ast;
}

// whole_expr -> { NEWLINE } expr { NEWLINE } EOF
ExprPtr Parser::parseWholeExpression() {
  skipNewlines();
  ExprPtr e = parseExpr();
  skipNewlines();
  if (!check(TokenKind::kEof)) unexpected("expected end of the expression");
  return e;
}

SpecAst parseSpec(const SourceFile& file, DiagnosticEngine& diags, const CompileGuard* guard) {
  return Parser(file, diags, guard).parseSpec();
}

ExprPtr parseExpression(const SourceFile& file, DiagnosticEngine& diags) {
  const int before = diags.errorCount();
  ExprPtr e = Parser(file, diags).parseWholeExpression();
  if (diags.errorCount() != before) return nullptr;
  return e;
}

}  // namespace lc::lang
