#include "lang/token.h"

#include <array>
#include <cstdio>
#include <string>
#include <utility>

namespace lc::lang {
namespace {

constexpr std::array<std::pair<std::string_view, TokenKind>, 24> kKeywords{{
    {"and", TokenKind::kAnd},         {"or", TokenKind::kOr},
    {"not", TokenKind::kNot},         {"if", TokenKind::kIf},
    {"then", TokenKind::kThen},       {"else", TokenKind::kElse},
    {"true", TokenKind::kTrue},       {"false", TokenKind::kFalse},
    {"for", TokenKind::kFor},         {"in", TokenKind::kIn},
    {"from", TokenKind::kFrom},       {"robot", TokenKind::kRobot},
    {"joints", TokenKind::kJoints},   {"param", TokenKind::kParam},
    {"let", TokenKind::kLet},         {"def", TokenKind::kDef},
    {"task", TokenKind::kTask},       {"fault", TokenKind::kFault},
    {"grid", TokenKind::kGrid},       {"perf", TokenKind::kPerf},
    {"path", TokenKind::kPath},       {"baseline", TokenKind::kBaseline},
    {"output", TokenKind::kOutput},   {"settings", TokenKind::kSettings},
}};

// Common look-alikes pasted from documents, and what to write instead.
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kLookAlikes{{
    {"\u2264", "'<='"}, {"\u2265", "'>='"}, {"\u2260", "'a < b or a > b'"},
    {"\u2212", "'-'"},  {"\u00d7", "'*'"},  {"\u00b7", "'*'"},  {"\u00b0", "'deg'"},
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
  for (const auto& [spelling, kind] : kKeywords) {
    if (spelling == text) return kind;
  }
  return TokenKind::kIdent;
}

std::string_view tokenKindName(TokenKind kind) {
  for (const auto& [spelling, k] : kKeywords) {
    if (k == kind) return spelling;
  }
  switch (kind) {
    case TokenKind::kEof: return "end of file";
    case TokenKind::kError: return "invalid token";
    case TokenKind::kNewline: return "end of line";
    case TokenKind::kNumber: return "number";
    case TokenKind::kString: return "string";
    case TokenKind::kIdent: return "name";
    case TokenKind::kLParen: return "(";
    case TokenKind::kRParen: return ")";
    case TokenKind::kLBracket: return "[";
    case TokenKind::kRBracket: return "]";
    case TokenKind::kLBrace: return "{";
    case TokenKind::kRBrace: return "}";
    case TokenKind::kComma: return ",";
    case TokenKind::kSemicolon: return ";";
    case TokenKind::kDotDot: return "..";
    case TokenKind::kAssign: return "=";
    case TokenKind::kPlus: return "+";
    case TokenKind::kMinus: return "-";
    case TokenKind::kStar: return "*";
    case TokenKind::kSlash: return "/";
    case TokenKind::kCaret: return "^";
    case TokenKind::kLess: return "<";
    case TokenKind::kLessEq: return "<=";
    case TokenKind::kGreater: return ">";
    case TokenKind::kGreaterEq: return ">=";
    case TokenKind::kEqEq: return "==";
    case TokenKind::kBangEq: return "!=";
    default: return "?";
  }
}

std::string lexErrorMessage(LexError error, std::string_view text) {
  const std::string t(text);
  switch (error) {
    case LexError::kNone: break;
    case LexError::kUnexpectedChar:
      if (t == "!") return "unexpected character '!'; negation is 'not'";
      return "unexpected character '" + t + "'";
    case LexError::kUnterminatedString: return "unterminated string";
    case LexError::kBadEscape:
      return "invalid escape sequence '" + t + "' in string (escapes are \\\" \\\\ \\n \\t)";
    case LexError::kControlInString:
      return "control character (byte " + byteHex(t) + ") in string; a string holds text only";
    case LexError::kBadFraction:
      return "expected a digit after the decimal point in '" + t + "'";
    case LexError::kTooManyDots: return "too many decimal points in number '" + t + "'";
    case LexError::kMissingExponent: return "missing exponent digits in number '" + t + "'";
    case LexError::kLeadingZero:
      return "leading zeros are not allowed in number '" + t + "'";
    case LexError::kBadSuffix:
      return "invalid suffix on number '" + t + "'; the only units are 'deg' and 'rad'";
    case LexError::kLeadingDot:
      return "a number must start with a digit: write '0" + t + "'";
    case LexError::kBadUtf8OrControl: return nonAsciiMessage(t);
  }
  return "invalid token '" + t + "'";
}

}  // namespace lc::lang
