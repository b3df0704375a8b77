#pragma once
// The .lc lexer (docs/language.md, "Lexical structure"). Turns a SourceFile into tokens; never
// throws and never reports: malformed lexemes become TokenKind::kError tokens (the parser
// reports them where they stand).
//
// Newlines are tokens, because they end items and constraints, except where a line obviously
// continues:
//   - inside ( ) and [ ] (braces do not suppress newlines; they also reset the bracket depth,
//     since no bracket may contain a brace, which keeps one unclosed '(' from eating the file);
//   - after a token that needs a right operand: a binary operator, `and`, `or`, `not`, ',',
//     '=', '..', `if`, `then`, `else`, '(' or '[';
//   - before a line whose first token is `and`, `or`, `then` or `else`.
// A line that starts with an item keyword (`param`, `task`, ...) always ends the line before
// it, even inside brackets: an unclosed '(' must not swallow the items after it.
// Runs of blank lines and comment lines give one newline token; no newline token is emitted
// before the first token of the file.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/compile_guard.h"
#include "lang/source_file.h"
#include "lang/token.h"

namespace lc::lang {

class Lexer {
 public:
  explicit Lexer(const SourceFile& file);
  /// The next token; kEof (repeatedly) at the end.
  Token next();

 private:
  Token scanToken();
  Token number(uint32_t start);
  Token string(uint32_t start);
  Token word(uint32_t start);
  Token make(TokenKind kind, uint32_t start);
  Token error(LexError err, uint32_t start, uint32_t end);
  /// Skips spaces, tabs, CRs and comments (not newlines).
  void skipBlanks();
  /// After a newline at pos_: the keyword kind of the next non-blank line's first word
  /// (kIdent if it is not a keyword or not a word); *first is that word's offset (the end of
  /// the run of blanks, comments and newlines from pos_).
  TokenKind nextLineStart(uint32_t* first) const;
  bool lastTokenContinues() const;
  char peek(uint32_t k = 0) const;

  std::string_view text_;
  uint32_t pos_ = 0;
  int bracket_depth_ = 0;
  TokenKind last_ = TokenKind::kNewline;  ///< the last emitted kind (kNewline at the start)
};

/// All tokens of `file`, ending with one kEof.
/// With a guard (lang/compile_guard.h; may be null), asked every kGuardEvery tokens: when it
/// answers, the tokens end there (with kEof) and *stopped holds why.
std::vector<Token> lexAll(const SourceFile& file, const CompileGuard* guard = nullptr,
                          std::optional<std::string>* stopped = nullptr);

/// The decoded contents of a string token (quotes removed, escapes applied). The token must be
/// a well-formed kString.
std::string decodeString(std::string_view token_text);

}  // namespace lc::lang
