#include "lang/lexer.h"

namespace lc::lang {
namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || isDigit(c); }

}  // namespace

Lexer::Lexer(const SourceFile& file) : text_(file.text()) {}

char Lexer::peek(uint32_t k) const {
  const std::size_t i = std::size_t{pos_} + k;
  return i < text_.size() ? text_[i] : '\0';
}

Token Lexer::make(TokenKind kind, uint32_t start) {
  Token t;
  t.kind = kind;
  t.range = {start, pos_};
  return t;
}

Token Lexer::error(LexError err, uint32_t start, uint32_t end) {
  Token t;
  t.kind = TokenKind::kError;
  t.error = err;
  t.range = {start, end};
  return t;
}

void Lexer::skipBlanks() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\r') {
      ++pos_;
    } else if (c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      return;
    }
  }
}

bool Lexer::lastTokenContinues() const { return continuesLine(last_); }

TokenKind Lexer::nextLineStart(uint32_t* first) const {
  // Look past blanks, comments and empty lines for the next line's first word.
  uint32_t i = pos_;
  while (i < text_.size()) {
    const char c = text_[i];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      ++i;
    } else if (c == '#') {
      while (i < text_.size() && text_[i] != '\n') ++i;
    } else {
      break;
    }
  }
  *first = i;
  uint32_t j = i;
  while (j < text_.size() && isIdentChar(text_[j])) ++j;
  return keywordKind(text_.substr(i, j - i));
}

Token Lexer::next() {
  for (;;) {
    skipBlanks();
    if (pos_ >= text_.size()) {
      last_ = TokenKind::kEof;
      Token t;
      t.range = {pos_, pos_};
      return t;
    }
    if (text_[pos_] == '\n') {
      const uint32_t at = pos_++;
      uint32_t first = pos_;
      const TokenKind next_kind = nextLineStart(&first);
      // Every newline of the run of blank and comment lines up to `first` would decide the
      // same way (same next line, same brackets, and after one newline token the rest are
      // swallowed), so the run is consumed here at once: lexing stays linear in the file size
      // (rescanning the run at each of its newlines would be quadratic).
      pos_ = first;
      // No item can start inside brackets: an item keyword at the start of a line means an
      // unclosed '(' or '[' before it, and the newline still ends that item.
      if (isItemKeyword(next_kind)) bracket_depth_ = 0;
      const bool joins = next_kind == TokenKind::kAnd || next_kind == TokenKind::kOr ||
                         next_kind == TokenKind::kThen || next_kind == TokenKind::kElse;
      if (bracket_depth_ > 0 || lastTokenContinues() || joins) continue;
      last_ = TokenKind::kNewline;
      Token t;
      t.kind = TokenKind::kNewline;
      t.range = {at, at + 1};
      return t;
    }
    Token t = scanToken();
    if (t.kind == TokenKind::kLParen || t.kind == TokenKind::kLBracket) {
      ++bracket_depth_;
    } else if (t.kind == TokenKind::kRParen || t.kind == TokenKind::kRBracket) {
      if (bracket_depth_ > 0) --bracket_depth_;
    } else if (t.kind == TokenKind::kLBrace || t.kind == TokenKind::kRBrace) {
      bracket_depth_ = 0;
    }
    last_ = t.kind;
    return t;
  }
}

Token Lexer::scanToken() {
  const uint32_t start = pos_;
  const char c = text_[pos_];
  if (isDigit(c)) return number(start);
  if (isIdentStart(c)) return word(start);
  if (c == '"') return string(start);
  ++pos_;
  auto two = [&](char second, TokenKind yes, TokenKind no) {
    if (peek() == second) {
      ++pos_;
      return make(yes, start);
    }
    return make(no, start);
  };
  switch (c) {
    case '(':
      return make(TokenKind::kLParen, start);
    case ')':
      return make(TokenKind::kRParen, start);
    case '[':
      return make(TokenKind::kLBracket, start);
    case ']':
      return make(TokenKind::kRBracket, start);
    case '{':
      return make(TokenKind::kLBrace, start);
    case '}':
      return make(TokenKind::kRBrace, start);
    case ',':
      return make(TokenKind::kComma, start);
    case ';':
      return make(TokenKind::kSemicolon, start);
    case '+':
      return make(TokenKind::kPlus, start);
    case '-':
      return make(TokenKind::kMinus, start);
    case '*':
      return make(TokenKind::kStar, start);
    case '/':
      return make(TokenKind::kSlash, start);
    case '^':
      return make(TokenKind::kCaret, start);
    case '<':
      return two('=', TokenKind::kLessEq, TokenKind::kLess);
    case '>':
      return two('=', TokenKind::kGreaterEq, TokenKind::kGreater);
    case '=':
      return two('=', TokenKind::kEqEq, TokenKind::kAssign);
    case '!':
      if (peek() == '=') {
        ++pos_;
        return make(TokenKind::kBangEq, start);
      }
      return error(LexError::kUnexpectedChar, start, pos_);
    case '.':
      if (peek() == '.') {
        ++pos_;
        return make(TokenKind::kDotDot, start);
      }
      if (isDigit(peek())) {
        while (isDigit(peek()) || isIdentChar(peek()) || peek() == '.') ++pos_;
        return error(LexError::kLeadingDot, start, pos_);
      }
      return error(LexError::kUnexpectedChar, start, pos_);
    default:
      break;
  }
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x80) {
    // One error for the whole run of non-ASCII bytes (a UTF-8 character is several bytes).
    while (static_cast<unsigned char>(peek()) >= 0x80) ++pos_;
    return error(LexError::kBadUtf8OrControl, start, pos_);
  }
  if (u < 0x20 || u == 0x7f) return error(LexError::kBadUtf8OrControl, start, pos_);
  return error(LexError::kUnexpectedChar, start, pos_);
}

// number -> digits [ '.' digits ] [ ('e'|'E') ['+'|'-'] digits ] [ 'deg' | 'rad' ]
Token Lexer::number(uint32_t start) {
  while (isDigit(peek())) ++pos_;
  const bool leading_zero = pos_ - start > 1 && text_[start] == '0';
  LexError err = LexError::kNone;
  if (peek() == '.' && peek(1) != '.') {  // "1..5" is a range, not a fraction
    ++pos_;
    if (!isDigit(peek())) {
      err = LexError::kBadFraction;
    }
    while (isDigit(peek())) ++pos_;
    if (peek() == '.' && isDigit(peek(1))) {
      while (isDigit(peek()) || peek() == '.') ++pos_;
      err = LexError::kTooManyDots;
    }
  }
  if (err == LexError::kNone && (peek() == 'e' || peek() == 'E')) {
    const char after = peek(1);
    const bool sign = after == '+' || after == '-';
    if (isDigit(after) || (sign && isDigit(peek(2)))) {
      pos_ += sign ? 2 : 1;
      while (isDigit(peek())) ++pos_;
    } else if (sign || !isIdentChar(after)) {
      pos_ += sign ? 2 : 1;
      err = LexError::kMissingExponent;
    }
  }
  if (isIdentStart(peek())) {
    const uint32_t suffix = pos_;
    while (isIdentChar(peek())) ++pos_;
    const std::string_view s = text_.substr(suffix, pos_ - suffix);
    if (err == LexError::kNone && s != "deg" && s != "rad") {
      err = (s[0] == 'e' || s[0] == 'E') && s.size() == 1 ? LexError::kMissingExponent
                                                          : LexError::kBadSuffix;
    }
  }
  if (err == LexError::kNone && leading_zero) err = LexError::kLeadingZero;
  if (err != LexError::kNone) return error(err, start, pos_);
  return make(TokenKind::kNumber, start);
}

// string -> '"' { char | '\' ( '"' | '\' | 'n' | 't' ) } '"'   (on one line)
Token Lexer::string(uint32_t start) {
  ++pos_;  // opening quote
  Token bad;
  while (pos_ < text_.size() && text_[pos_] != '"' && text_[pos_] != '\n') {
    if (text_[pos_] == '\\') {
      const char e = peek(1);
      if (e != '"' && e != '\\' && e != 'n' && e != 't' && bad.kind != TokenKind::kError) {
        const uint32_t len = (e == '\n' || e == '\0') ? 1 : 2;
        bad = error(LexError::kBadEscape, pos_, pos_ + len);
      }
      pos_ += (e == '\n' || e == '\0') ? 1 : 2;
      continue;
    }
    // A control byte (a NUL in a robot path would cut the path short).
    const auto u = static_cast<unsigned char>(text_[pos_]);
    if ((u < 0x20 && u != '\t') || u == 0x7f) {
      if (bad.kind != TokenKind::kError) bad = error(LexError::kControlInString, pos_, pos_ + 1);
    }
    ++pos_;
  }
  if (pos_ >= text_.size() || text_[pos_] != '"') {
    return error(LexError::kUnterminatedString, start, pos_);
  }
  ++pos_;  // closing quote
  // A bad escape or control byte is reported where it is; lexing resumes after the string.
  if (bad.kind == TokenKind::kError) return bad;
  return make(TokenKind::kString, start);
}

Token Lexer::word(uint32_t start) {
  while (isIdentChar(peek())) ++pos_;
  return make(keywordKind(text_.substr(start, pos_ - start)), start);
}

std::vector<Token> lexAll(const SourceFile& file, const CompileGuard* guard,
                          std::optional<std::string>* stopped) {
  Lexer lexer(file);
  std::vector<Token> out;
  for (;;) {
    out.push_back(lexer.next());
    if (out.back().kind == TokenKind::kEof) return out;
    if (guard && *guard && out.size() % kGuardEvery == 0) {
      // At a power of two the next token doubles the array: ask with that in hand.
      const uint64_t growth = out.size() == out.capacity() ? out.size() * sizeof(Token) : 0;
      if (std::optional<std::string> why = (*guard)(growth)) {
        if (stopped) *stopped = std::move(why);
        const uint32_t at = out.back().range.end;
        out.push_back(Token{TokenKind::kEof, LexError::kNone, SourceRange{at, at}});
        return out;
      }
    }
  }
}

std::string decodeString(std::string_view token_text) {
  std::string out;
  if (token_text.size() < 2) return out;
  const std::string_view body = token_text.substr(1, token_text.size() - 2);
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (body[i] == '\\' && i + 1 < body.size()) {
      const char e = body[++i];
      out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
    } else {
      out += body[i];
    }
  }
  return out;
}

}  // namespace lc::lang
