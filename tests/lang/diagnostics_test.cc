#include "lang/diagnostics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace lc::lang {
namespace {

// The range of the first occurrence of `what` in the file (the tests write text, not offsets).
SourceRange rangeOf(const SourceFile& f, const std::string& what, std::size_t from = 0) {
  const std::size_t at = f.text().find(what, from);
  EXPECT_NE(at, std::string::npos) << what;
  return {static_cast<uint32_t>(at), static_cast<uint32_t>(at + what.size())};
}

TEST(Diagnostics, RendersTheStyleGuideExample) {
  // The clang-style example of the project's diagnostics (header column consistent with its line):
  // 'prox' defined on line 9, column 5, the misspelt use on line 12, column 3.
  std::string text;
  for (int i = 1; i <= 8; ++i) text += "# line " + std::to_string(i) + "\n";
  text += "let prox = 1\n\ntask {\n  prx >= t\n}\n";
  SourceFile f("specs/arm.lc", text);
  DiagnosticEngine diags;
  diags.error(&f, rangeOf(f, "prx"), "unknown name 'prx'; did you mean 'prox'?");
  diags.note(&f, rangeOf(f, "prox"), "'prox' defined here");
  const std::string expected =
      "specs/arm.lc:12:3: error: unknown name 'prx'; did you mean 'prox'?\n"
      "   12 |   prx >= t\n"
      "      |   ^~~\n"
      "specs/arm.lc:9:5: note: 'prox' defined here\n"
      "    9 | let prox = 1\n"
      "      |     ^~~~\n";
  EXPECT_EQ(renderDiagnostic(diags.all().at(0)), expected);
  EXPECT_EQ(renderAll(diags), expected + "1 error generated\n");
}

TEST(Diagnostics, GutterWidensForLongFiles) {
  std::string text;
  for (int i = 1; i < 12345; ++i) text += "\n";
  text += "x = y\n";
  SourceFile f("big.lc", text);
  DiagnosticEngine diags;
  diags.error(&f, rangeOf(f, "y"), "unknown name 'y'");
  EXPECT_EQ(renderAll(diags),
            "big.lc:12345:5: error: unknown name 'y'\n"
            " 12345 | x = y\n"
            "       |     ^\n"
            "1 error generated\n");
}

TEST(Diagnostics, ZeroWidthRangeShowsOnlyCaret) {
  SourceFile f("a.lc", "task {\n  x >= 1\n");
  DiagnosticEngine diags;
  const uint32_t eof = static_cast<uint32_t>(f.text().size());
  diags.error(&f, {eof, eof}, "expected '}'");
  // The end of the file is the start of an empty line 3.
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:3:1: error: expected '}'\n"
            "    3 |\n"
            "      | ^\n");
}

TEST(Diagnostics, CaretAtEndOfLine) {
  SourceFile f("a.lc", "let x = 1 +\nlet y = 2\n");
  DiagnosticEngine diags;
  diags.error(&f, {11, 11}, "expected an expression");
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:1:12: error: expected an expression\n"
            "    1 | let x = 1 +\n"
            "      |            ^\n");
}

TEST(Diagnostics, VeryLongLineShowsAWindowAroundTheCaret) {
  // A generated spec may hold megabytes on one line: the snippet shows 320 bytes of it, from
  // 100 before the caret, and "..." where it is cut (the underline cut with it).
  const std::string head = "let x = " + std::string(1000, '1');
  SourceFile f("a.lc", head + " + yy" + std::string(1000, ' ') + "+ 2\n");
  DiagnosticEngine diags;
  const uint32_t at = static_cast<uint32_t>(head.size() + 3);
  diags.error(&f, {at, at + 2}, "unknown name 'yy'");
  const std::string window = std::string(f.text()).substr(at - 100, 320);
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:1:1012: error: unknown name 'yy'\n"
            "    1 | ..." +
                window +
                "...\n"
                "      | " +
                std::string(103, ' ') + "^~\n");
  // Near the start of the line nothing is cut before the caret.
  DiagnosticEngine start;
  start.error(&f, {4, 5}, "x");
  const std::string rendered = renderDiagnostic(start.all()[0]);
  EXPECT_NE(rendered.find("    1 | let x = 111"), std::string::npos) << rendered;
  EXPECT_NE(rendered.find("...\n      |     ^\n"), std::string::npos) << rendered;
}

TEST(Diagnostics, MultiLineRangeUnderlinesToEndOfFirstLine) {
  SourceFile f("a.lc", "let v = [1,\n  2, 3]\n");
  DiagnosticEngine diags;
  const uint32_t b = static_cast<uint32_t>(f.text().find('['));
  const uint32_t e = static_cast<uint32_t>(f.text().find(']') + 1);
  diags.error(&f, {b, e}, "vector of 3 where 2 expected");
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:1:9: error: vector of 3 where 2 expected\n"
            "    1 | let v = [1,\n"
            "      |         ^~~\n");
}

TEST(Diagnostics, TabsExpandToEightColumns) {
  SourceFile f("a.lc", "\tx >= \tfoo\n");
  DiagnosticEngine diags;
  diags.error(&f, rangeOf(f, "foo"), "unknown name 'foo'");
  // Byte column 8; display: tab -> 8 spaces, "x >= " -> 13, tab -> 16.
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:1:8: error: unknown name 'foo'\n"
            "    1 |         x >=    foo\n"
            "      |                 ^~~\n");
}

TEST(Diagnostics, Utf8CountsOneColumnPerCharacter) {
  SourceFile f("a.lc", "# \xc3\xa9t\xc3\xa9\nlet \xce\xb8 = zz\n");
  DiagnosticEngine diags;
  diags.error(&f, rangeOf(f, "zz"), "unknown name 'zz'");
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:2:10: error: unknown name 'zz'\n"
            "    2 | let \xce\xb8 = zz\n"
            "      |         ^~\n");
}

TEST(Diagnostics, WithoutFileAndNotesWithoutLocation) {
  DiagnosticEngine diags;
  diags.error(nullptr, {}, "cannot open 'x.lc'");
  diags.note(nullptr, {}, "the spec path is relative to the working directory");
  diags.warning(nullptr, {}, "start snapped to the nearest inside cell");
  EXPECT_EQ(renderAll(diags),
            "error: cannot open 'x.lc'\n"
            "note: the spec path is relative to the working directory\n"
            "warning: start snapped to the nearest inside cell\n"
            "1 error generated\n");
  EXPECT_EQ(diags.errorCount(), 1);
}

TEST(Diagnostics, WarningsAloneHaveNoSummaryLine) {
  DiagnosticEngine diags;
  diags.warning(nullptr, {}, "unused parameter 'k'");
  EXPECT_FALSE(diags.hasErrors());
  EXPECT_EQ(renderAll(diags), "warning: unused parameter 'k'\n");
}

TEST(Diagnostics, CountsErrorsLikeClang) {
  SourceFile f("a.lc", "a b c\n");
  DiagnosticEngine diags;
  for (const char* n : {"a", "b", "c"}) diags.error(&f, rangeOf(f, n), std::string("bad ") + n);
  const std::string all = renderAll(diags);
  EXPECT_NE(all.find("\n3 errors generated\n"), std::string::npos) << all;
  EXPECT_EQ(all.rfind("a.lc:1:5: error: bad c\n"), all.find("a.lc:1:5"));
}

TEST(Diagnostics, ErrorLimitStopsWithOneMessage) {
  SourceFile f("a.lc", "x\n");
  DiagnosticEngine diags;
  diags.setErrorLimit(3);
  for (int i = 0; i < 10; ++i) {
    diags.error(&f, {0, 1}, "error " + std::to_string(i)).message += " (edited)";
    diags.note(nullptr, {}, "note " + std::to_string(i));
  }
  diags.warning(nullptr, {}, "late warning");
  ASSERT_EQ(diags.all().size(), 4u);
  EXPECT_EQ(diags.all()[2].message, "error 2 (edited)");
  EXPECT_EQ(diags.all()[2].notes.size(), 1u);
  EXPECT_EQ(diags.all()[3].message, "too many errors emitted, stopping now");
  EXPECT_EQ(diags.all()[3].file, nullptr);
  EXPECT_TRUE(diags.all()[3].notes.empty());
  EXPECT_EQ(diags.errorCount(), 4);
  const std::string all = renderAll(diags);
  EXPECT_NE(all.find("error: too many errors emitted, stopping now\n4 errors generated\n"),
            std::string::npos)
      << all;
}

TEST(Diagnostics, NoLimitWhenZero) {
  DiagnosticEngine diags;
  diags.setErrorLimit(0);
  for (int i = 0; i < 200; ++i) diags.error(nullptr, {}, "e");
  EXPECT_EQ(diags.all().size(), 200u);
}

TEST(Diagnostics, NoteBeforeAnyDiagnosticIsIgnored) {
  DiagnosticEngine diags;
  diags.note(nullptr, {}, "orphan");
  EXPECT_TRUE(diags.all().empty());
}

TEST(Diagnostics, RangesPastTheEndAreClamped) {
  SourceFile f("a.lc", "ab");
  DiagnosticEngine diags;
  diags.error(&f, {1, 999}, "bad");
  diags.error(&f, {999, 1000}, "worse");
  EXPECT_EQ(renderDiagnostic(diags.all()[0]),
            "a.lc:1:2: error: bad\n"
            "    1 | ab\n"
            "      |  ^\n");
  EXPECT_EQ(renderDiagnostic(diags.all()[1]),
            "a.lc:1:3: error: worse\n"
            "    1 | ab\n"
            "      |   ^\n");
}

TEST(Diagnostics, ColourWrapsPartsInAnsiCodes) {
  SourceFile f("a.lc", "xy\n");
  DiagnosticEngine diags;
  diags.error(&f, {0, 2}, "bad");
  const std::string c = renderDiagnostic(diags.all()[0], true);
  EXPECT_NE(c.find("\033[1;31merror:\033[0m"), std::string::npos);
  EXPECT_NE(c.find("\033[1;32m^~\033[0m"), std::string::npos);
  EXPECT_EQ(renderDiagnostic(diags.all()[0], false).find('\033'), std::string::npos);
}

TEST(ClosestName, FindsOneTypoAndSwaps) {
  const std::vector<std::string> names = {"prox", "goal", "d_max", "position"};
  EXPECT_EQ(closestName("prx", names), "prox");
  EXPECT_EQ(closestName("porx", names), "prox");  // adjacent swap counts 1
  EXPECT_EQ(closestName("postion", names), "position");
  EXPECT_EQ(closestName("dmax", names), "d_max");
  EXPECT_EQ(closestName("posiiton", names), "position");
}

TEST(ClosestName, RejectsFarAndExactAndTinyNames) {
  const std::vector<std::string> names = {"prox", "goal", "t", "q"};
  EXPECT_EQ(closestName("velocity", names), "");
  EXPECT_EQ(closestName("prox", names), "");  // exact: nothing to suggest
  EXPECT_EQ(closestName("x", names), "");     // one letter: every name would be "close"
  EXPECT_EQ(closestName("gaol", {"goal"}), "goal");
  EXPECT_EQ(closestName("gxxl", {"goal"}), "");                // distance 2 > max(1, 4/3)
  EXPECT_EQ(closestName("positn", {"position"}), "position");  // 2 <= 6/3
}

TEST(ClosestName, TieBreakIsIndependentOfOrder) {
  EXPECT_EQ(closestName("cat", {"cut", "bat"}), "bat");
  EXPECT_EQ(closestName("cat", {"bat", "cut"}), "bat");
}

// The full optimal-string-alignment matrix, as closestName computed it before issue 16.
std::size_t fullDistance(const std::string& x, const std::string& y) {
  const std::size_t n = x.size(), m = y.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (x[i - 1] == y[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && x[i - 1] == y[j - 2] && x[i - 2] == y[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

// The banded search accepts exactly what the full matrix accepts (random short names over a
// small alphabet, so that many pairs are close).
TEST(ClosestName, BandedSearchAgreesWithTheFullMatrix) {
  std::mt19937 rng(16);
  auto word = [&](std::size_t max_len) {
    std::string w(1 + rng() % max_len, 'a');
    for (char& c : w) c = static_cast<char>('a' + rng() % 3);
    return w;
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const std::string name = word(12), cand = word(12);
    const std::size_t limit = std::max<std::size_t>(1, name.size() / 3);
    const std::size_t d = fullDistance(name, cand);
    const bool close = d > 0 && d <= limit && d < name.size();
    EXPECT_EQ(closestName(name, {cand}), close ? cand : "") << name << " / " << cand;
  }
}

// Issue 16: one typo in a 20,000-character name took 15 s and 3.2 GB (a full matrix per
// candidate). Such a name gets no suggestion; a 64-character one still does.
TEST(ClosestName, LongNamesAreCutOff) {
  const std::string huge(20000, 'a');
  std::string typo = huge;
  typo[10000] = 'b';
  EXPECT_EQ(closestName(typo, {huge, huge + "c"}), "");
  const std::string long_name(kMaxSuggestedNameLength - 1, 'x');
  EXPECT_EQ(closestName(long_name + "y", {long_name + "z"}), long_name + "z");
  EXPECT_EQ(closestName(long_name + "yy", {long_name + "zy"}), "");
}

}  // namespace
}  // namespace lc::lang
