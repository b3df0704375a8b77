#include "lang/lexer.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace lc::lang {
namespace {

// "kind:text" for every token but the final end of file, newline tokens as "NL".
std::vector<std::string> lex(const std::string& text) {
  SourceFile f("t.lc", text);
  std::vector<std::string> out;
  for (const Token& t : lexAll(f)) {
    if (t.kind == TokenKind::kEof) break;
    if (t.kind == TokenKind::kNewline) {
      out.push_back("NL");
    } else if (t.kind == TokenKind::kError) {
      out.push_back("ERR:" + std::string(f.slice(t.range)));
    } else {
      out.push_back(std::string(f.slice(t.range)));
    }
  }
  return out;
}

Token single(const std::string& text) {
  SourceFile f("t.lc", text);
  const std::vector<Token> toks = lexAll(f);
  EXPECT_EQ(toks.size(), 2u) << text;
  return toks.at(0);
}

using V = std::vector<std::string>;

TEST(Lexer, SplitsAnItemIntoTokens) {
  EXPECT_EQ(lex("param goal = [55, -430, 1472]   # mm\n"),
            (V{"param", "goal", "=", "[", "55", ",", "-", "430", ",", "1472", "]", "NL"}));
}

TEST(Lexer, ClassifiesKeywordsAndNames) {
  SourceFile f("t.lc", "task taskx fault frozen and or not if then else for in from settings");
  const std::vector<Token> t = lexAll(f);
  EXPECT_EQ(t[0].kind, TokenKind::kTask);
  EXPECT_EQ(t[1].kind, TokenKind::kIdent);
  EXPECT_EQ(t[2].kind, TokenKind::kFault);
  EXPECT_EQ(t[3].kind, TokenKind::kIdent);  // frozen is a name: the resolver knows it
  EXPECT_EQ(t[4].kind, TokenKind::kAnd);
  EXPECT_EQ(t[13].kind, TokenKind::kSettings);
}

TEST(Lexer, ReadsNumbersWithUnitsAndExponents) {
  EXPECT_EQ(lex("0 12 0.5 1e-6 2.5E+3 30deg 0.5rad 1e2deg"),
            (V{"0", "12", "0.5", "1e-6", "2.5E+3", "30deg", "0.5rad", "1e2deg"}));
  EXPECT_EQ(single("30deg").kind, TokenKind::kNumber);
}

TEST(Lexer, RangeIsNotAFraction) {
  EXPECT_EQ(lex("1..5"), (V{"1", "..", "5"}));
  EXPECT_EQ(lex("j+1..5"), (V{"j", "+", "1", "..", "5"}));
}

TEST(Lexer, MalformedNumbersAreErrorTokens) {
  const struct {
    const char* text;
    LexError error;
  } cases[] = {
      {"1.2.3", LexError::kTooManyDots},  {"5.", LexError::kBadFraction},
      {"1e", LexError::kMissingExponent}, {"1e+", LexError::kMissingExponent},
      {"08", LexError::kLeadingZero},     {"30mm", LexError::kBadSuffix},
      {".5", LexError::kLeadingDot},      {"2degx", LexError::kBadSuffix},
  };
  for (const auto& c : cases) {
    const Token t = single(c.text);
    EXPECT_EQ(t.kind, TokenKind::kError) << c.text;
    EXPECT_EQ(t.error, c.error) << c.text;
    EXPECT_EQ(t.range.end, std::string(c.text).size()) << c.text << ": one token for all of it";
  }
}

TEST(Lexer, ErrorMessagesQuoteTheLexeme) {
  EXPECT_EQ(lexErrorMessage(LexError::kTooManyDots, "1.2.3"),
            "too many decimal points in number '1.2.3'");
  EXPECT_EQ(lexErrorMessage(LexError::kLeadingDot, ".5"),
            "a number must start with a digit: write '0.5'");
}

TEST(Lexer, ReadsStringsWithEscapes) {
  SourceFile f("t.lc", R"("a\"b\\c\n")");
  const std::vector<Token> t = lexAll(f);
  ASSERT_EQ(t[0].kind, TokenKind::kString);
  EXPECT_EQ(decodeString(f.slice(t[0].range)), "a\"b\\c\n");
}

TEST(Lexer, UnterminatedStringStopsAtTheEndOfItsLine) {
  SourceFile f("t.lc", "robot r = \"abc\njoints 1");
  const std::vector<Token> t = lexAll(f);
  ASSERT_EQ(t[3].kind, TokenKind::kError);
  EXPECT_EQ(t[3].error, LexError::kUnterminatedString);
  EXPECT_EQ(f.slice(t[3].range), "\"abc");
  EXPECT_EQ(t[4].kind, TokenKind::kNewline);
  EXPECT_EQ(t[5].kind, TokenKind::kJoints);
}

TEST(Lexer, BadEscapeIsReportedAtTheEscapeAndLexingResumesAfterTheString) {
  SourceFile f("t.lc", "\"a\\qb\" x");
  const std::vector<Token> t = lexAll(f);
  ASSERT_EQ(t[0].kind, TokenKind::kError);
  EXPECT_EQ(t[0].error, LexError::kBadEscape);
  EXPECT_EQ(f.slice(t[0].range), "\\q");
  EXPECT_EQ(f.slice(t[1].range), "x");
}

TEST(Lexer, StrayCharactersAreErrorTokens) {
  EXPECT_EQ(lex("a @ b ! c"), (V{"a", "ERR:@", "b", "ERR:!", "c"}));
  EXPECT_EQ(lex("x \xc3\xa9 y"), (V{"x", "ERR:\xc3\xa9", "y"}));  // one error per character
  EXPECT_EQ(lex("a\x01"), (V{"a", "ERR:\x01"}));
  EXPECT_EQ(lex("a != b"), (V{"a", "!=", "b"}));
}

TEST(Lexer, CommentsAndBlankLinesGiveOneNewline) {
  EXPECT_EQ(lex("\n\n# head\na\n\n  # c\n\nb # tail"), (V{"a", "NL", "b"}));
}

// A run of blank and comment lines is scanned once, not once per newline (issue 16: 200,000
// newlines took 24 s). Two million lines lex in milliseconds when linear; the old quadratic
// scan needs about 2e12 steps for them and never finishes within the test's timeout.
TEST(Lexer, LongRunsOfBlankAndCommentLinesLexInLinearTime) {
  std::string text = "a";
  for (int i = 0; i < 1000000; ++i) text += "\n";
  for (int i = 0; i < 1000000; ++i) text += "# c\n";
  text += "b";
  EXPECT_EQ(lex(text), (V{"a", "NL", "b"}));
  std::string in_brackets = "f(";
  for (int i = 0; i < 2000000; ++i) in_brackets += "\n";
  in_brackets += ")";
  EXPECT_EQ(lex(in_brackets), (V{"f", "(", ")"}));
}

TEST(Lexer, NewlinesInsideBracketsAreIgnored) {
  EXPECT_EQ(lex("f(a,\n  b)\nx"), (V{"f", "(", "a", ",", "b", ")", "NL", "x"}));
  EXPECT_EQ(lex("[1\n,2\n]\n"), (V{"[", "1", ",", "2", "]", "NL"}));
}

TEST(Lexer, BracesKeepNewlines) {
  EXPECT_EQ(lex("task {\n a\n}"), (V{"task", "{", "NL", "a", "NL", "}"}));
}

TEST(Lexer, OperatorAtLineEndContinuesTheLine) {
  EXPECT_EQ(lex("a +\n b"), (V{"a", "+", "b"}));
  EXPECT_EQ(lex("a and\n b"), (V{"a", "and", "b"}));
  EXPECT_EQ(lex("x =\n 1"), (V{"x", "=", "1"}));
  EXPECT_EQ(lex("a <= # why\n b"), (V{"a", "<=", "b"}));
}

TEST(Lexer, AndOrThenElseAtLineStartContinueThePreviousLine) {
  EXPECT_EQ(lex("a\n  or b"), (V{"a", "or", "b"}));
  EXPECT_EQ(lex("if c\n then a\n # x\n else b"), (V{"if", "c", "then", "a", "else", "b"}));
  EXPECT_EQ(lex("a\norb"), (V{"a", "NL", "orb"}));
}

TEST(Lexer, ItemKeywordEndsAnUnclosedBracket) {
  EXPECT_EQ(lex("param x = (1\nparam y = 2"),
            (V{"param", "x", "=", "(", "1", "NL", "param", "y", "=", "2"}));
}

TEST(Lexer, RangesAreByteOffsets) {
  SourceFile f("t.lc", "let  x =\t30deg");
  const std::vector<Token> t = lexAll(f);
  EXPECT_EQ(t[1].range.begin, 5u);
  EXPECT_EQ(t[1].range.end, 6u);
  EXPECT_EQ(t[3].range.begin, 9u);
  EXPECT_EQ(t[3].range.end, 14u);
  EXPECT_EQ(t[4].kind, TokenKind::kEof);
  EXPECT_EQ(t[4].range.begin, 14u);
}

}  // namespace
}  // namespace lc::lang
