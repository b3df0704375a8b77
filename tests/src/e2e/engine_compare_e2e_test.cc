// The certified decomposition against the engine it replaced (issue 13): verdicts and utility
// brackets of `lcrun decompose` on three specs, compared with cells.csv written by lcrun at
// commit 88d6c30 (the last commit before the speed-up; tests/src/e2e/golden/engine_88d6c30/,
// columns id,status,util_lo,util_hi). What may differ, and by how much (docs/semantics.md 3):
// - a verdict never changes from inside, and one that was outside (then: "a violating point was
//   found") stays not inside: outside, mixed or unknown (the four verdicts, docs/semantics.md
//   3); unknown may become decided;
// - util_hi is a value attained in the cell: the same to 1e-9;
// - util_lo is a proven lower bound (or a value the certificate puts within goal_tol of the
//   minimum): it may be tighter (larger) than before, never looser by more than goal_tol, and
//   it stays <= util_hi.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

struct Row {
  std::string status;
  double lo = NAN, hi = NAN;
};

double number(const std::string& s) { return s.empty() || s == "nan" ? NAN : std::stod(s); }

/// id -> row of a cells.csv: the golden's 4 columns or lcrun's (id, x1..xn, status, lo, hi, ...).
std::map<long, Row> readRows(const fs::path& p, int status_column) {
  std::istringstream in(readFile(p));
  std::string line;
  std::getline(in, line);
  std::map<long, Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    Row r;
    r.status = f.at(status_column);
    r.lo = number(f.at(status_column + 1));
    r.hi = number(f.at(status_column + 2));
    rows[std::stol(f.at(0))] = r;
  }
  return rows;
}

void compareWithGolden(const std::string& spec, int n_d, int joints, double goal_tol) {
  std::ostringstream trace;  // (operator+ on short strings here trips GCC 12's -Warray-bounds)
  trace << spec << " at n_d = " << n_d;
  SCOPED_TRACE(trace.str());
  TempDir dir("engine_compare_" + spec);
  const fs::path out = dir.path() / "out";
  const fs::path spec_path = fs::path(LC_SOURCE_DIR) / "specs" / (spec + ".lc");
  std::string set = "n_d=";
  set += std::to_string(n_d);
  const ProcessResult r =
      runLcrun({"decompose", spec_path.string(), "--set", set, "--quiet", "--out", out.string()},
               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::map<long, Row> now = readRows(out / "cells.csv", 1 + joints);
  const std::map<long, Row> before =
      readRows(fs::path(LC_SOURCE_DIR) / "tests/src/e2e/golden/engine_88d6c30" /
                   (spec + "_nd" + std::to_string(n_d) + ".csv"),
               1);
  ASSERT_EQ(now.size(), before.size());
  int inside = 0, decided_now = 0;
  for (const auto& [id, b] : before) {
    const Row& n = now.at(id);
    SCOPED_TRACE("cell " + std::to_string(id));
    if (b.status == "outside") {
      ASSERT_TRUE(n.status == "outside" || n.status == "mixed" || n.status == "unknown")
          << n.status;
    } else if (b.status != "unknown") {
      ASSERT_EQ(n.status, b.status);
    } else if (n.status != "unknown") {
      ++decided_now;
    }
    if (n.status != "inside") continue;
    ++inside;
    ASSERT_TRUE(std::isfinite(n.lo) && std::isfinite(n.hi));
    EXPECT_LE(n.lo, n.hi);
    if (b.status != "inside") continue;
    EXPECT_NEAR(n.hi, b.hi, 1e-9 * std::max(1.0, std::fabs(b.hi)));
    EXPECT_GE(n.lo, b.lo - goal_tol) << "util_lo looser than the previous engine's";
  }
  EXPECT_GT(inside, 0);
  std::printf("%s n_d = %d: %d inside, %d unknown cells decided now\n", spec.c_str(), n_d, inside,
              decided_now);
}

// goal_tol is 1e-6 in all three (the default).
TEST(EngineCompare, Puma560) { compareWithGolden("puma560", 8, 5, 1e-6); }
TEST(EngineCompare, Puma560Obstacle) { compareWithGolden("puma560_obstacle", 8, 5, 1e-6); }
TEST(EngineCompare, Planar3rFaults) { compareWithGolden("planar3r_faults", 12, 3, 1e-6); }

}  // namespace
}  // namespace lc::testing
