#include "lang/token.h"

#include <array>
#include <cstddef>
#include <cstdio>
#include <iterator>
#include <string>
#include <utility>

namespace lc::lang {
namespace {

/// One row per TokenKind, in enum order (checked below).
struct TokenInfo {
  TokenKind kind;
  std::string_view name;   ///< in messages; a keyword's spelling
  bool keyword;            ///< `name` is the keyword's spelling
  bool continues = false;  ///< a line ending after it continues on the next line
};

constexpr TokenInfo kTokens[] = {
    {TokenKind::kEof, "end of file", false},
    {TokenKind::kError, "invalid token", false},
    // Blank lines collapse, and there is nothing to end before the first token.
    {TokenKind::kNewline, "end of line", false, true},
    {TokenKind::kNumber, "number", false},
    {TokenKind::kString, "string", false},
    {TokenKind::kIdent, "name", false},
    {TokenKind::kLParen, "(", false, true},
    {TokenKind::kRParen, ")", false},
    {TokenKind::kLBracket, "[", false, true},
    {TokenKind::kRBracket, "]", false},
    {TokenKind::kLBrace, "{", false},
    {TokenKind::kRBrace, "}", false},
    {TokenKind::kComma, ",", false, true},
    {TokenKind::kSemicolon, ";", false},
    {TokenKind::kDotDot, "..", false, true},
    {TokenKind::kAssign, "=", false, true},
    {TokenKind::kPlus, "+", false, true},
    {TokenKind::kMinus, "-", false, true},
    {TokenKind::kStar, "*", false, true},
    {TokenKind::kSlash, "/", false, true},
    {TokenKind::kCaret, "^", false, true},
    {TokenKind::kLess, "<", false, true},
    {TokenKind::kLessEq, "<=", false, true},
    {TokenKind::kGreater, ">", false, true},
    {TokenKind::kGreaterEq, ">=", false, true},
    {TokenKind::kEqEq, "==", false, true},
    {TokenKind::kBangEq, "!=", false, true},
    {TokenKind::kAnd, "and", true, true},
    {TokenKind::kOr, "or", true, true},
    {TokenKind::kNot, "not", true, true},
    {TokenKind::kIf, "if", true, true},
    {TokenKind::kThen, "then", true, true},
    {TokenKind::kElse, "else", true, true},
    {TokenKind::kTrue, "true", true},
    {TokenKind::kFalse, "false", true},
    {TokenKind::kFor, "for", true},
    {TokenKind::kIn, "in", true},
    {TokenKind::kFrom, "from", true},
    {TokenKind::kRobot, "robot", true},
    {TokenKind::kJoints, "joints", true},
    {TokenKind::kParam, "param", true},
    {TokenKind::kLet, "let", true},
    {TokenKind::kDef, "def", true},
    {TokenKind::kTask, "task", true},
    {TokenKind::kFault, "fault", true},
    {TokenKind::kGrid, "grid", true},
    {TokenKind::kPerf, "perf", true},
    {TokenKind::kPath, "path", true},
    {TokenKind::kBaseline, "baseline", true},
    {TokenKind::kOutput, "output", true},
    {TokenKind::kSettings, "settings", true},
};

constexpr bool tokensInEnumOrder() {
  for (std::size_t i = 0; i < std::size(kTokens); ++i) {
    if (static_cast<std::size_t>(kTokens[i].kind) != i) return false;
  }
  return std::size(kTokens) == static_cast<std::size_t>(TokenKind::kSettings) + 1;
}
static_assert(tokensInEnumOrder(), "kTokens needs one row per TokenKind, in enum order");

const TokenInfo& tokenInfo(TokenKind kind) { return kTokens[static_cast<std::size_t>(kind)]; }

// Common look-alikes pasted from documents, and what to write instead.
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kLookAlikes{{
    {"\u2264", "'<='"},
    {"\u2265", "'>='"},
    {"\u2260", "'a < b or a > b'"},
    {"\u2212", "'-'"},
    {"\u00d7", "'*'"},
    {"\u00b7", "'*'"},
    {"\u00b0", "'deg'"},
    {"\u2026", "'..'"},
}};

/// "0x00": the first byte of t in hex.
std::string byteHex(const std::string& t) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", t.empty() ? 0u : static_cast<unsigned char>(t[0]));
  return buf;
}

std::string nonAsciiMessage(const std::string& t) {
  if (!t.empty() && static_cast<unsigned char>(t[0]) < 0x80) {
    return "unexpected control character (byte " + byteHex(t) + ")";
  }
  for (const auto& [glyph, ascii] : kLookAlikes) {
    if (t == glyph) return "unexpected character '" + t + "'; write " + std::string(ascii);
  }
  return "unexpected non-ASCII character; only strings and comments may contain them";
}

}  // namespace

bool isItemKeyword(TokenKind kind) {
  return kind >= TokenKind::kRobot && kind <= TokenKind::kSettings;
}

TokenKind keywordKind(std::string_view text) {
  for (const TokenInfo& t : kTokens) {
    if (t.keyword && t.name == text) return t.kind;
  }
  return TokenKind::kIdent;
}

std::string_view tokenKindName(TokenKind kind) { return tokenInfo(kind).name; }

bool continuesLine(TokenKind kind) { return tokenInfo(kind).continues; }

std::string lexErrorMessage(LexError error, std::string_view text) {
  const std::string t(text);
  switch (error) {
    case LexError::kNone:
      break;
    case LexError::kUnexpectedChar:
      if (t == "!") return "unexpected character '!'; negation is 'not'";
      return "unexpected character '" + t + "'";
    case LexError::kUnterminatedString:
      return "unterminated string";
    case LexError::kBadEscape:
      return "invalid escape sequence '" + t + "' in string (escapes are \\\" \\\\ \\n \\t)";
    case LexError::kControlInString:
      return "control character (byte " + byteHex(t) + ") in string; a string holds text only";
    case LexError::kBadFraction:
      return "expected a digit after the decimal point in '" + t + "'";
    case LexError::kTooManyDots:
      return "too many decimal points in number '" + t + "'";
    case LexError::kMissingExponent:
      return "missing exponent digits in number '" + t + "'";
    case LexError::kLeadingZero:
      return "leading zeros are not allowed in number '" + t + "'";
    case LexError::kBadSuffix:
      return "invalid suffix on number '" + t + "'; the only units are 'deg' and 'rad'";
    case LexError::kLeadingDot:
      return "a number must start with a digit: write '0" + t + "'";
    case LexError::kBadUtf8OrControl:
      return nonAsciiMessage(t);
  }
  return "invalid token '" + t + "'";
}

}  // namespace lc::lang
