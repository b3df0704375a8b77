// "did you mean" at scale: the indexed search gives closestName's answer, stops at the error
// limit, stays bounded on specs with very many names, and long names are clipped in messages.
// The generated specs would take minutes with a search over every name for every typo; ctest's
// TIMEOUT for the lang tests (tests/CMakeLists.txt) turns such a regression into a failure.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "tests/lang/compile_helpers.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::messages;

TEST(NameIndex, AgreesWithClosestName) {
  const std::vector<std::string> names = {"prox",  "goal", "d_max", "position", "t",       "q",
                                          "goal2", "gaol", "bat",   "cut",      "prox_hi", "pos"};
  const NameIndex index(names);
  for (const char* query : {"prx", "porx", "postion", "dmax", "posiiton", "velocity", "prox", "x",
                            "gxxl", "positn", "cat", "goal_", "prox_h", "poss", "go"}) {
    const Suggestion s = index.closest(query);
    EXPECT_EQ(s.name, closestName(query, names)) << query;
    EXPECT_EQ(s.name, closestSuggestion(query, names).name) << query;
    EXPECT_EQ(s.distance, closestSuggestion(query, names).distance) << query;
  }
}

TEST(NameIndex, StopsAtItsBudget) {
  std::vector<std::string> names;
  for (int i = 0; i < 1000; ++i) names.push_back("name_" + std::to_string(100000 + i));
  const NameIndex index(names);
  EXPECT_EQ(index.closest("nmae_100999").name, "name_100999");
  // One cell: the first candidate is looked at, and nothing after it.
  EXPECT_EQ(index.closest("nmae_100999", 1).name, "");
  EXPECT_EQ(index.closest("name_10000", 1).name, "name_100000");
}

TEST(QuotedName, ClipsLongNamesAndSaysHowLong) {
  EXPECT_EQ(quotedName("prox"), "'prox'");
  EXPECT_EQ(quotedName(std::string(64, 'a')), "'" + std::string(64, 'a') + "'");
  EXPECT_EQ(quotedName(std::string(10 * 1024 * 1024, 'x')),
            "'" + std::string(32, 'x') + "...' (a name of 10485760 characters)");
}

/// `count` lets named prefix + six digits, and a task using `typos` of them misspelt (the
/// prefix's last two letters swapped): each typo is one adjacent swap from its let.
std::string manyNamesSpec(const std::string& prefix, int count, int typos) {
  std::string text = "joints 1..2\n";
  auto name = [&](int i) {
    std::string digits = std::to_string(100000 + i);
    return prefix + digits;
  };
  for (int i = 0; i < count; ++i) text += "let " + name(i) + " = " + std::to_string(i) + "\n";
  text += "task {\n";
  std::string typo_prefix = prefix;
  std::swap(typo_prefix[typo_prefix.size() - 2], typo_prefix[typo_prefix.size() - 3]);
  for (int i = 0; i < typos; ++i)
    text += "  " + typo_prefix + std::to_string(100000 + i) + " >= 0\n";
  return text + "}\n";
}

TEST(DidYouMean, HundredTyposAmongHundredThousandLongNames) {
  const std::string prefix = "a_rather_long_descriptive_name_for_a_generated_quantity_";
  const CompileResult r = compile(manyNamesSpec(prefix, 100000, 100));
  const std::vector<std::string> m = messages(r);
  // 50 errors, each with its "defined here" note, then the stop.
  ASSERT_EQ(m.size(), 101u);
  EXPECT_EQ(m.back(), "too many errors emitted, stopping now");
  std::string typo = prefix;
  std::swap(typo[typo.size() - 2], typo[typo.size() - 3]);
  EXPECT_EQ(m[0],
            "100003:3: unknown name '" + typo + "100000'; did you mean '" + prefix + "100000'?");
  EXPECT_EQ(m[98],
            "100052:3: unknown name '" + typo + "100049'; did you mean '" + prefix + "100049'?");
}

TEST(DidYouMean, HundredTyposAmongHundredThousandShortNames) {
  const CompileResult r = compile(manyNamesSpec("name_", 100000, 100));
  const std::vector<std::string> m = messages(r);
  ASSERT_EQ(m.size(), 101u);
  EXPECT_EQ(m[0], "100003:3: unknown name 'naem_100000'; did you mean 'name_100000'?");
}

TEST(DidYouMean, HugeUnknownNameIsClipped) {
  const std::string big(10 * 1024 * 1024, 'x');
  const CompileResult r = compile("joints 1..2\ntask { " + big + " >= 0 }\n");
  const std::vector<std::string> m = messages(r);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0],
            "2:8: unknown name '" + std::string(32, 'x') + "...' (a name of 10485760 characters)");
}

}  // namespace
}  // namespace lc::lang
