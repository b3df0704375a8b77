// Expressions: precedence climbing over the one operator table, lang/operators.h (Lua's
// lparser.c subexpr), then suffixes (calls, indexing) and primaries.

#include <algorithm>
#include <charconv>
#include <system_error>

#include "lang/lexer.h"
#include "lang/operators.h"
#include "lang/parser_impl.h"

namespace lc::lang {
namespace {

/// Counts parse-function nesting; the limit turns a pathological input into one error.
class DepthGuard {
 public:
  explicit DepthGuard(int* depth) : depth_(depth) { ++*depth_; }
  ~DepthGuard() { --*depth_; }
  bool tooDeep() const { return *depth_ > kMaxNesting; }

 private:
  int* depth_;
};

}  // namespace

ExprPtr Parser::makeLeaf(ExprKind kind, SourceRange range) {
  auto e = std::make_unique<Expr>();
  e->kind = kind;
  e->range = range;
  e->op_range = range;
  return e;
}

ExprPtr Parser::makeError(SourceRange range) { return makeLeaf(ExprKind::kError, range); }

ExprPtr Parser::finish(ExprPtr e) {
  uint32_t h = 0;
  for (const auto& a : e->args) h = std::max(h, a->height);
  e->height = h + 1;
  if (e->height > kMaxExprHeight) {
    errorAt(e->range, "expression is too complex (more than " + std::to_string(kMaxExprHeight) +
                          " nested operations); split it with 'let'");
    return makeError(e->range);
  }
  return e;
}

// expr -> subexpr(0)
ExprPtr Parser::parseExpr() { return parseSubExpr(0); }

// subexpr -> ( '-' subexpr(7) | 'not' subexpr(3) | suffixedexp ) { binop subexpr(right) }
//   where binop binds tighter than `limit` (the precedence table above)
ExprPtr Parser::parseSubExpr(int limit) {
  DepthGuard guard(&depth_);
  if (guard.tooDeep()) {
    errorAtCurrent("expression nested too deeply (more than " + std::to_string(kMaxNesting) +
                   " levels)");
    return makeError(cur().range);
  }
  ExprPtr e;
  if (check(TokenKind::kMinus) || check(TokenKind::kNot)) {
    const Token op = advance();
    const bool neg = op.kind == TokenKind::kMinus;
    ExprPtr operand = parseSubExpr(neg ? kNegPriority : kNotPriority);
    e = makeLeaf(ExprKind::kUnary, {op.range.begin, operand->range.end});
    e->op_range = op.range;
    e->unary_op = neg ? UnaryOp::kNeg : UnaryOp::kNot;
    e->args.push_back(std::move(operand));
    e = finish(std::move(e));
  } else {
    e = parseSuffixed();
  }
  for (const BinaryOpInfo* rule = binaryOpOfToken(cur().kind); rule && rule->left_priority > limit;
       rule = binaryOpOfToken(cur().kind)) {
    const Token op = advance();
    if (op.kind == TokenKind::kBangEq) {
      errorAt(op.range,
              "'!=' is not supported: a constraint 'a != b' has no interior; write "
              "'a < b or a > b'");
    } else if (rule->kind == OperatorKind::kComparison && isComparison(*e)) {
      errorAt(op.range, "comparisons cannot be chained; write 'a < b and b < c'");
    }
    ExprPtr rhs = parseSubExpr(rule->right_priority);
    ExprPtr bin = makeLeaf(ExprKind::kBinary, {e->range.begin, rhs->range.end});
    bin->op_range = op.range;
    bin->binary_op = rule->op;
    bin->args.push_back(std::move(e));
    bin->args.push_back(std::move(rhs));
    e = finish(std::move(bin));
  }
  return e;
}

// suffixedexp -> primary { '(' args ')' | '[' expr [ ',' expr ] ']' }
ExprPtr Parser::parseSuffixed() {
  ExprPtr e = parsePrimary();
  for (;;) {
    if (check(TokenKind::kLParen)) {
      if (e->kind != ExprKind::kName) {
        errorAtCurrent("only a named function can be called");
        return e;
      }
      e = parseCall(std::move(e));
    } else if (check(TokenKind::kLBracket)) {
      e = parseIndex(std::move(e));
    } else {
      return e;
    }
  }
}

// call -> NAME '(' [ expr { ',' expr } ] ')'
ExprPtr Parser::parseCall(ExprPtr callee) {
  const Token open = advance();
  ExprPtr call = makeLeaf(ExprKind::kCall, callee->range);
  call->text = std::move(callee->text);
  call->op_range = callee->range;
  if (!check(TokenKind::kRParen)) parseArgs(TokenKind::kRParen, open, &call->args);
  expectClose(TokenKind::kRParen, open);
  call->range.end = prev().range.end;
  return finish(std::move(call));
}

// index -> suffixedexp '[' expr [ ',' expr ] ']'   (1-based; v[i], m[i, j])
ExprPtr Parser::parseIndex(ExprPtr base) {
  const Token open = advance();
  ExprPtr idx = makeLeaf(ExprKind::kIndex, base->range);
  idx->args.push_back(std::move(base));
  parseArgs(TokenKind::kRBracket, open, &idx->args);
  if (idx->args.size() > 3) {
    errorAt({idx->args[3]->range.begin, idx->args.back()->range.end},
            "too many indices: a vector takes v[i] and a matrix m[i, j]");
  }
  expectClose(TokenKind::kRBracket, open);
  idx->range.end = prev().range.end;
  idx->op_range = {open.range.begin, prev().range.end};
  return finish(std::move(idx));
}

// args -> expr { ',' expr }
bool Parser::parseArgs(TokenKind close, const Token& open, std::vector<ExprPtr>* out) {
  do {
    out->push_back(parseExpr());
    if (panic_) return false;
  } while (match(TokenKind::kComma));
  if (!check(close) && check(TokenKind::kSemicolon) && open.kind == TokenKind::kLBracket) {
    errorAtCurrent("unexpected ';' in a vector; write a matrix as rows: [[1, 2], [3, 4]]");
    // Skip to this vector's ']' so that recovery does not take ';' for the end of the item.
    int nest = 0;
    while (!check(TokenKind::kEof) && !check(TokenKind::kNewline) && !isItemKeyword(cur().kind)) {
      if (nest == 0 && check(close)) break;
      const TokenKind k = advance().kind;
      if (k == TokenKind::kLBracket || k == TokenKind::kLParen) ++nest;
      if ((k == TokenKind::kRBracket || k == TokenKind::kRParen) && nest > 0) --nest;
    }
    return false;
  }
  return true;
}

// primary -> NUMBER | STRING | 'true' | 'false' | NAME | '(' expr ')' | vector | ifexp
ExprPtr Parser::parsePrimary() {
  const Token& t = cur();
  if (t.kind == TokenKind::kNumber) return parseNumber();
  if (t.kind == TokenKind::kString) {
    ExprPtr e = makeLeaf(ExprKind::kString, t.range);
    e->text = decodeString(text(t));
    advance();
    return e;
  }
  if (t.kind == TokenKind::kTrue || t.kind == TokenKind::kFalse) {
    ExprPtr e = makeLeaf(ExprKind::kBool, t.range);
    e->boolean = t.kind == TokenKind::kTrue;
    advance();
    return e;
  }
  if (t.kind == TokenKind::kIdent) {
    ExprPtr e = makeLeaf(ExprKind::kName, t.range);
    e->text = std::string(text(t));
    advance();
    return e;
  }
  if (t.kind == TokenKind::kLParen) return parseParens();
  if (t.kind == TokenKind::kLBracket) return parseVector();
  if (t.kind == TokenKind::kIf) return parseIf();
  if (t.kind == TokenKind::kError) {
    errorAtCurrent("");
    return makeError(advance().range);
  }
  const bool line_ended = pos_ > 0 && lineOf(t) != file_.lineCol(prev().range.end).line;
  if (atLineEnd() || check(TokenKind::kRBrace) || isItemKeyword(t.kind) || line_ended) {
    errorAtCurrent("expected expression");
  } else if (t.kind == TokenKind::kFor || t.kind == TokenKind::kIn || t.kind == TokenKind::kFrom) {
    errorAtCurrent("expected expression, found keyword '" + std::string(text(t)) + "'");
  } else {
    errorAtCurrent("expected expression, found " + describe(t));
  }
  return makeError(t.range);
}

// NUMBER -> digits [ '.' digits ] [ exponent ] [ 'deg' | 'rad' ]
ExprPtr Parser::parseNumber() {
  const Token t = advance();
  std::string_view s = text(t);
  ExprPtr e = makeLeaf(ExprKind::kNumber, t.range);
  if (s.ends_with("deg") || s.ends_with("rad")) {
    e->unit = s.ends_with("deg") ? Unit::kDeg : Unit::kRad;
    s.remove_suffix(3);
  }
  e->is_integer = e->unit == Unit::kNone && s.find_first_of(".eE") == std::string_view::npos;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), e->number);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    errorAt(t.range, "number '" + std::string(text(t)) + "' is out of range");
    return makeError(t.range);
  }
  if (check(TokenKind::kIdent) && (text(cur()) == "deg" || text(cur()) == "rad") &&
      cur().range.begin > t.range.end) {
    errorAt({t.range.begin, cur().range.end},
            "a unit is written right after its number, without a space: '" + std::string(text(t)) +
                std::string(text(cur())) + "'");
    advance();
  }
  return e;
}

// primary -> '(' expr ')'
ExprPtr Parser::parseParens() {
  const Token open = advance();
  ExprPtr e = parseExpr();
  expectClose(TokenKind::kRParen, open);
  e->range = {open.range.begin, prev().range.end};  // the parentheses belong to the operand
  return e;
}

// vector -> '[' expr { ',' expr } ']'   (a matrix is a vector of rows: [[1, 2], [3, 4]])
ExprPtr Parser::parseVector() {
  const Token open = advance();
  ExprPtr v = makeLeaf(ExprKind::kVector, open.range);
  if (check(TokenKind::kRBracket)) {
    errorAt({open.range.begin, cur().range.end}, "empty vector '[]'");
    advance();
    return makeError({open.range.begin, prev().range.end});
  }
  parseArgs(TokenKind::kRBracket, open, &v->args);
  expectClose(TokenKind::kRBracket, open);
  v->range.end = prev().range.end;
  return finish(std::move(v));
}

// ifexp -> 'if' expr 'then' expr 'else' expr
ExprPtr Parser::parseIf() {
  const Token kw = advance();
  ExprPtr e = makeLeaf(ExprKind::kIf, kw.range);
  e->args.push_back(parseExpr());
  if (!panic_ && !match(TokenKind::kThen)) {
    errorAtCurrent("expected 'then' after the condition of 'if' at line " +
                   std::to_string(lineOf(kw)));
  }
  e->args.push_back(parseExpr());
  if (!panic_ && !match(TokenKind::kElse)) {
    errorAtCurrent("expected 'else' to complete 'if' at line " + std::to_string(lineOf(kw)) +
                   " (an 'if' expression needs both branches)");
  }
  e->args.push_back(parseExpr());
  e->range.end = e->args.back()->range.end;
  return finish(std::move(e));
}

// range -> expr '..' expr
ExprPtr Parser::parseRange(std::string_view context) {
  ExprPtr lo = parseExpr();
  if (!panic_ && !check(TokenKind::kDotDot)) {
    errorAtCurrent("expected '..' in the range of " + std::string(context) +
                   " (as in 'for j in 1..5')");
  }
  if (panic_) return makeError(lo->range);
  return finishRange(std::move(lo));
}

// jointref -> expr [ '..' expr ]
ExprPtr Parser::parseJointRef() {
  ExprPtr lo = parseExpr();
  if (panic_ || !check(TokenKind::kDotDot)) return lo;
  return finishRange(std::move(lo));
}

ExprPtr Parser::finishRange(ExprPtr lo) {
  const Token op = advance();  // '..'
  ExprPtr hi = parseExpr();
  ExprPtr r = makeLeaf(ExprKind::kRange, {lo->range.begin, hi->range.end});
  r->op_range = op.range;
  r->args.push_back(std::move(lo));
  r->args.push_back(std::move(hi));
  return finish(std::move(r));
}

}  // namespace lc::lang
