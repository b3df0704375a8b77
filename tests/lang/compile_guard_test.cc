// The compile guard (lang/compile_guard.h): the lexer, the parser and the lowerer ask it as they
// go and stop with one located error when it answers; the file is checked before it is read.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "lang/compiler.h"
#include "lang/lexer.h"
#include "tests/lang/compile_helpers.h"

namespace lc::lang::testing {
namespace {

/// A guard that answers "stop" from its n-th question on, counting the questions.
struct CountingGuard {
  int answer_from = 0;
  int asked = 0;
  uint64_t largest_more = 0;
  CompileGuard guard() {
    return [this](uint64_t more) -> std::optional<std::string> {
      ++asked;
      largest_more = std::max(largest_more, more);
      if (asked >= answer_from) return std::string("told to stop");
      return std::nullopt;
    };
  }
};

CompileResult compileGuarded(const std::string& text, const CompileGuard& guard) {
  CompileOptions options;
  options.guard = guard;
  return compileSpecText(std::string(LC_SOURCE_DIR) + "/specs/test_spec.lc", text, options);
}

std::string manyLets(int n) {
  std::string text = kPumaHeader;
  for (int i = 0; i < n; ++i)
    text += "let a" + std::to_string(i) + " = q[1] + " + std::to_string(i) + "deg\n";
  return text + "task { q[1] <= 1rad }\n";
}

std::string doublingDefs(int levels) {
  std::string text = kPumaHeader + "def f0(x) = sin(x) * 1rad + x\n";
  for (int k = 1; k <= levels; ++k) {
    const std::string p = std::to_string(k - 1);
    text += "def f" + std::to_string(k) + "(x) = f" + p + "(f" + p + "(x))\n";
  }
  return text + "task { f" + std::to_string(levels) + "(q[1]) <= 1rad }\n";
}

TEST(CompileGuard, NeverAskedAndNeverStoppingChangesNothing) {
  CountingGuard never{1 << 30};
  const std::string text = manyLets(50);
  const CompileResult guarded = compileGuarded(text, never.guard());
  const CompileResult plain = compile(text);
  ASSERT_TRUE(guarded.ok()) << joined(guarded);
  EXPECT_EQ(guarded.spec.hash, plain.spec.hash);
  EXPECT_EQ(guarded.spec.tape.dump(), plain.spec.tape.dump());
}

TEST(CompileGuard, LexerStopsAndSaysWhy) {
  const SourceFile file("x.lc", std::string(3 * kGuardEvery, 'a') + "\n");  // one token
  CountingGuard g{1};
  const CompileGuard guard = g.guard();
  std::optional<std::string> why;
  EXPECT_EQ(lexAll(file, &guard, &why).size(), 3u);  // a word, a newline, kEof: not asked
  EXPECT_FALSE(why);
  std::string many;
  for (uint64_t i = 0; i < 3 * kGuardEvery; ++i) many += "a ";
  const SourceFile big("y.lc", many);
  const std::vector<Token> toks = lexAll(big, &guard, &why);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "told to stop");
  EXPECT_EQ(toks.size(), kGuardEvery + 1);  // stopped at the first question, then kEof
  EXPECT_EQ(toks.back().kind, TokenKind::kEof);
}

TEST(CompileGuard, ParserStopsWithOneLocatedError) {
  // 4,000 lets are about 40,000 tokens: the lexer asks 9 times; the 12th question is the
  // parser's third, at a token about line 1,200.
  CountingGuard g{12};
  const CompileResult r = compileGuarded(manyLets(4000), g.guard());
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diags.all().size(), 1u) << joined(r);
  const Diagnostic& d = r.diags.all().front();
  EXPECT_EQ(d.message, "the compile stopped here: told to stop");
  ASSERT_NE(d.file, nullptr);
  const uint32_t line = d.file->lineCol(d.range.begin).line;
  EXPECT_GT(line, 3u);
  EXPECT_LT(line, 4000u);
}

TEST(CompileGuard, LowererStopsWhereItIs) {
  // 2^12 calls of f0: tens of thousands of lowering steps, so the lowerer asks several times.
  CountingGuard none{1 << 30};
  const CompileResult full = compileGuarded(doublingDefs(12), none.guard());
  ASSERT_TRUE(full.ok()) << joined(full);
  const int asked = none.asked;
  ASSERT_GT(asked, 3);
  CountingGuard g{asked - 1};  // stop at the last question but one: inside the lowering
  const CompileResult r = compileGuarded(doublingDefs(12), g.guard());
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diags.all().size(), 1u) << joined(r);
  EXPECT_EQ(r.diags.all().front().message, "the compile stopped here: told to stop");
  EXPECT_NE(r.diags.all().front().file, nullptr);
}

TEST(CompileGuard, FileIsCheckedBeforeItIsRead) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lc_compile_guard";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "spec.lc";
  const std::string text = manyLets(10);
  std::ofstream(path) << text;
  CountingGuard g{1};
  CompileOptions options;
  options.guard = g.guard();
  const CompileResult r = compileSpecFile(path.string(), options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(g.asked, 1);
  EXPECT_EQ(g.largest_more, text.size());
  EXPECT_NE(firstError(r).find("cannot read spec"), std::string::npos) << joined(r);
  EXPECT_NE(firstError(r).find("told to stop"), std::string::npos) << joined(r);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lc::lang::testing
