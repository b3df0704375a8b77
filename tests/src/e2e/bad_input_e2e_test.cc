// Bad input of every kind (issue 6): each case runs the lcrun binary on a broken spec, robot
// YAML, command line or stored file and asserts the exit code (1: bad input, 2: usage) and that
// stderr holds the expected message with its location. `{dir}` in arguments, files and
// expectations is the case's fresh folder, `{src}` the repository.
// LC_PRINT_ACTUAL=1 prints what lcrun said, for writing new cases.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "tests/src/e2e/bad_input_cases.h"
#include "tests/src/e2e/bad_input_cli_cases.h"
#include "tests/src/e2e/bad_input_spec_cases.h"
#include "tests/src/e2e/bad_input_store_cases.h"
#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

std::string substitute(std::string s, const std::string& dir) {
  const std::map<std::string, std::string> vars = {{"{dir}", dir}, {"{src}", LC_SOURCE_DIR}};
  for (const auto& [key, value] : vars) {
    for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size())) {
      s.replace(p, key.size(), value);
    }
  }
  return s;
}

/// Runs the case's setup commands (each an lcrun invocation that must succeed), e.g. a
/// decomposition whose stored file a later query reads.
void runSetup(const BadInputCase& c, const TempDir& dir, const TempDir& scratch) {
  for (const auto& setup : c.setup) {
    std::vector<std::string> args;
    for (const std::string& a : setup) args.push_back(substitute(a, dir.str()));
    const ProcessResult r = runLcrun(args, scratch.path());
    ASSERT_EQ(r.exit_code, 0) << "setup failed: " << r.err;
  }
}

std::vector<BadInputCase> badInputCases() {
  std::vector<BadInputCase> all = specCases();
  for (const auto& more : {cliCases(), storeCases()})
    all.insert(all.end(), more.begin(), more.end());
  return all;
}

}  // namespace

void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name; }

namespace {

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, LocatedMessageAndExitCode) {
  const BadInputCase& c = GetParam();
  // Neutral folder names: a case's name must not satisfy its own expectations.
  TempDir dir("bad");
  TempDir scratch("bad_io");
  std::map<std::string, std::string> files = {{"arm.yaml", kArmYaml}};
  if (!c.spec.empty()) files["s.lc"] = c.spec;
  for (const auto& [name, text] : c.files) files[name] = text;
  for (const auto& [name, text] : files) writeFile(dir.path() / name, substitute(text, dir.str()));
  ASSERT_NO_FATAL_FAILURE(runSetup(c, dir, scratch));
  for (const auto& [name, bytes] : c.edits) {
    ASSERT_NO_FATAL_FAILURE(bytes(dir.path() / name));
  }
  std::vector<std::string> args;
  for (const std::string& a : c.args) args.push_back(substitute(a, dir.str()));
  const ProcessResult r = runLcrun(args, scratch.path());
  if (std::getenv("LC_PRINT_ACTUAL")) {
    std::cout << "---- " << c.name << " exit " << r.exit_code << "\n" << r.err << r.out;
  }
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  ASSERT_FALSE(c.expect.empty()) << "a case must say what it expects";
  for (const std::string& e : c.expect) {
    const std::string want = substitute(e, dir.str());
    EXPECT_NE((r.err + r.out).find(want), std::string::npos)
        << "expected in the output: " << want << "\nstderr was:\n"
        << r.err;
  }
  // Never a crash report, never an internal error.
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(All, BadInput, ::testing::ValuesIn(badInputCases()),
                         [](const ::testing::TestParamInfo<BadInputCase>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
}  // namespace lc::testing
