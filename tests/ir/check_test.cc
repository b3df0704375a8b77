// LC_CHECK (ir/check.h): a holding check builds no message; a broken one prints file:line, the
// condition and what broke, then ends the process through the program's handler or abort().

#include "ir/check.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace lc {
namespace {

int g_messages_built = 0;

std::string countedMessage() {
  ++g_messages_built;
  return "built";
}

TEST(Check, AHoldingCheckBuildsNoMessage) {
  LC_CHECK(2 + 2 == 4, countedMessage());
  EXPECT_EQ(g_messages_built, 0);
}

TEST(CheckDeathTest, ABrokenCheckPrintsWhereAndWhatThenAborts) {
  const int n = 5;
  EXPECT_DEATH(LC_CHECK(2 + 2 == n, "arithmetic gave " + std::to_string(n)),
               "^internal error: tests/ir/check_test.cc:[0-9]+: check '2 \\+ 2 == n' failed: "
               "arithmetic gave 5\n");
}

TEST(CheckDeathTest, WithoutAHandlerTheProcessAborts) {
  EXPECT_EXIT(LC_CHECK(false, "no handler"), ::testing::KilledBySignal(SIGABRT),
              "check 'false' failed: no handler");
}

void exitLikeLcrun() { std::_Exit(3); }

TEST(CheckDeathTest, TheProgramsHandlerDecidesHowTheProcessEnds) {
  EXPECT_EXIT(
      {
        setCheckFailureHandler(exitLikeLcrun);
        LC_CHECK(false, "handled");
      },
      ::testing::ExitedWithCode(3), "check 'false' failed: handled");
}

void returningHandler() {}

TEST(CheckDeathTest, AHandlerThatReturnsStillEndsTheProcess) {
  EXPECT_EXIT(
      {
        setCheckFailureHandler(returningHandler);
        LC_CHECK(1 > 2, "returned");
      },
      ::testing::KilledBySignal(SIGABRT), "check '1 > 2' failed: returned");
}

}  // namespace
}  // namespace lc
