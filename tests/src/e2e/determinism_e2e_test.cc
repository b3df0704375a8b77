// Determinism (issue 6): the same spec gives byte-identical outputs, run measurements aside, for
// --threads 1 and --threads 2: lcrun decompose, lcrun recover and the full run.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"
#include "tests/src/e2e/output_compare.h"

namespace lc::testing {
namespace {

const std::string kPuma = std::string(LC_SOURCE_DIR) + "/specs/puma560.lc";
const std::string kReachable = std::string(LC_SOURCE_DIR) + "/specs/puma560_reachable.lc";

/// Runs `lcrun <command...> --threads T --out DIR/tT` for T = 1 and 2, expects success and the
/// same outputs.
void expectThreadIndependent(const std::string& tag, std::vector<std::string> command) {
  TempDir dir(tag);
  for (const char* t : {"1", "2"}) {
    std::vector<std::string> args = command;
    for (const char* a : {"--quiet", "--threads"}) args.push_back(a);
    args.push_back(t);
    args.push_back("--out");
    args.push_back((dir.path() / (std::string("t") + t)).string());
    const ProcessResult r = runLcrun(args, dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  expectSameOutputs(dir.path() / "t1", dir.path() / "t2");
}

TEST(Determinism, DecomposeCertified) {
  expectThreadIndependent("det_decompose", {"decompose", kPuma, "--set", "n_d=8"});
}

TEST(Determinism, DecomposeFast) {
  expectThreadIndependent("det_decompose_fast",
                          {"decompose", kPuma, "--set", "n_d=8", "--containment", "fast"});
}

TEST(Determinism, Recover) {
  expectThreadIndependent("det_recover", {"recover", kReachable, "--set", "n_d=8"});
}

TEST(Determinism, FullRun) {
  expectThreadIndependent("det_run", {kReachable, "--set", "n_d=8", "--export-cells"});
}

}  // namespace
}  // namespace lc::testing
