#pragma once
// Tokens of the .lc language (docs/language.md, "Lexical structure"). A token is small: its kind,
// an error code for error tokens, and its byte range in the SourceFile; the text is always
// SourceFile::slice(range). The lexer never throws: a malformed lexeme becomes a kError token
// whose `error` says what is wrong (clox's error tokens), and the parser reports it.

#include <cstdint>
#include <string>
#include <string_view>

#include "lang/source_file.h"

namespace lc::lang {

/// Every kind has a row in lang/token.cc (its name in messages, keyword spelling, line rule).
enum class TokenKind : uint8_t {
  kEof,
  kError,    ///< a malformed lexeme; Token::error says why
  kNewline,  ///< ends an item or a constraint (not emitted inside () or [] or after an operator)
  kNumber,   ///< 12, 0.5, 1e-6, 30deg, 0.5rad (the unit suffix is part of the token)
  kString,   ///< "robots/puma560.yaml" (range includes the quotes)
  kIdent,
  // Punctuation and operators.
  kLParen,
  kRParen,
  kLBracket,
  kRBracket,
  kLBrace,
  kRBrace,
  kComma,
  kSemicolon,
  kDotDot,
  kAssign,  // , ; .. =
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kCaret,  // + - * / ^
  kLess,
  kLessEq,
  kGreater,
  kGreaterEq,
  kEqEq,
  kBangEq,  // < <= > >= == !=
  // Keywords.
  kAnd,
  kOr,
  kNot,
  kIf,
  kThen,
  kElse,
  kTrue,
  kFalse,
  kFor,
  kIn,
  kFrom,
  kRobot,
  kJoints,
  kParam,
  kLet,
  kDef,
  kTask,
  kFault,
  kGrid,
  kPerf,
  kPath,
  kBaseline,
  kOutput,
  kSettings,
};

/// Why a kError token is malformed.
enum class LexError : uint8_t {
  kNone,
  kUnexpectedChar,      ///< a character that starts no token ('@', '$', a lone '!', '.')
  kUnterminatedString,  ///< '"' without a closing '"' on the same line
  kBadEscape,           ///< "\q": only \" \\ \n \t are escapes
  kControlInString,     ///< a control byte (other than tab) inside a string, e.g. a NUL
  kBadFraction,         ///< "5." not followed by a digit
  kTooManyDots,         ///< "1.2.3"
  kMissingExponent,     ///< "1e", "1e+"
  kLeadingZero,         ///< "08": a decimal integer part may not start with 0
  kBadSuffix,           ///< "30mm": only deg and rad may follow a number
  kLeadingDot,          ///< ".5": write 0.5
  kBadUtf8OrControl,    ///< a control byte (other than tab / CR) or a non-ASCII byte outside a
                        ///< string or comment
};

struct Token {
  TokenKind kind = TokenKind::kEof;
  LexError error = LexError::kNone;
  SourceRange range;
};

/// The spelling used in messages: "'}'", "'task'", "a number", "end of file", ...
std::string_view tokenKindName(TokenKind kind);
/// True if a line ending right after a token of this kind does not end the line: after an
/// operator, an opening bracket, a comma, `if`, `then`, `else` (docs/language.md 1, "Newlines").
bool continuesLine(TokenKind kind);
/// True for the keywords that start an item (robot, joints, param, ..., settings).
bool isItemKeyword(TokenKind kind);
/// The keyword spelled `text`, or kIdent if `text` is not a keyword.
TokenKind keywordKind(std::string_view text);
/// The message for a lexical error whose token text is `text`, e.g.
/// "too many decimal points in number '1.2.3'".
std::string lexErrorMessage(LexError error, std::string_view text);

}  // namespace lc::lang
