// Certificates as a user meets them (issue 16): a bound that overflowed the double range is no
// proof either way (docs/semantics.md 3: a non-finite bound is "undecided"), and a cell containment
// calls inside whose utility has no finite value is decided once, as unknown, instead of
// aborting the run in recovery.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

struct CellRow {
  std::vector<int> x;
  std::string status, util_lo, util_hi;
};

/// cells.csv rows (id,x1..xn,status,util_lo,util_hi[,...]) of a decomposition over `dims` joints.
std::vector<CellRow> readCells(const fs::path& p, int dims) {
  std::istringstream in(readFile(p));
  std::string line;
  std::getline(in, line);  // header
  std::vector<CellRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) f.push_back(item);
    while (static_cast<int>(f.size()) < dims + 4) f.push_back("");
    CellRow r;
    for (int j = 0; j < dims; ++j) r.x.push_back(std::stoi(f[1 + j]));
    r.status = f[1 + dims];
    r.util_lo = f[2 + dims];
    r.util_hi = f[3 + dims];
    rows.push_back(r);
  }
  return rows;
}

/// `lcrun decompose` of spec text (robot files are taken from specs/robots) in `mode`.
std::vector<CellRow> decomposeText(const TempDir& dir, const std::string& name,
                                   const std::string& text, const std::string& mode) {
  writeFile(dir.path() / (name + ".lc"), text);
  const fs::path out = dir.path() / (name + "_" + mode);
  const ProcessResult r = runLcrun({"decompose", (dir.path() / (name + ".lc")).string(), "--out",
                                    out.string(), "--quiet", "--containment", mode},
                                   dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return readCells(out / "cells.csv", 2);
}

// 1e308 * q1 (in degrees) overflows to -inf in h = 0 - 1e308 * q1/deg for q1 > 0: the task
// holds on every cell with q1 >= 0, where an overflowing point value or enclosure was read as
// a violation ("outside") before.
TEST(Certificate, OverflowIsNoProofOfOutside) {
  TempDir dir("overflow_outside");
  const std::string text = "robot arm = \"" + std::string(LC_SOURCE_DIR) +
                           "/specs/robots/planar2r.yaml\"\njoints 1..2\n"
                           "task {\n  1e308 * (q[1] / 1deg) >= 1e308 * t\n}\ngrid { n_d = 6 }\n";
  for (const char* mode : {"certified", "fast"}) {
    const std::vector<CellRow> cells = decomposeText(dir, "big", text, mode);
    ASSERT_EQ(cells.size(), 36u);
    for (const CellRow& c : cells) {
      // Lattice -180 + 60 k: x1 >= 3 is q1 in [0, 180] deg, where the task holds.
      if (c.x[0] >= 3) {
        EXPECT_NE(c.status, "outside") << mode << " cell x1 = " << c.x[0];
      }
    }
  }
}

// Links of 1e300 m: norm(position(q)) overflows at every point (`lcrun eval` rejects it), so
// no cell may be certified (or found) inside.
TEST(Certificate, OverflowIsNoProofOfInside) {
  TempDir dir("overflow_inside");
  writeFile(dir.path() / "huge.yaml",
            "name: huge\nunits: { length: m, angle: deg }\nconvention: standard_dh\njoints:\n"
            "  - { name: shoulder, d: 0, a: 1e300, alpha: 0, min: -180, max: 180 }\n"
            "  - { name: elbow,    d: 0, a: 1e300, alpha: 0, min: -180, max: 180 }\n");
  const std::string text =
      "robot arm = \"huge.yaml\"\njoints 1..2\n"
      "task {\n  norm(position(q)) >= 1000\n}\ngrid { n_d = 6 }\n";
  for (const char* mode : {"certified", "fast"}) {
    const std::vector<CellRow> cells = decomposeText(dir, "huge", text, mode);
    ASSERT_EQ(cells.size(), 36u);
    for (const CellRow& c : cells) EXPECT_NE(c.status, "inside") << mode;
  }
}

// Fast mode called cells inside whose utility bounder then met an infeasible point (util
// -inf); recovery aborted the whole run ("inside cell 506 has no finite util_lo/util_hi").
// Such a cell is unknown, counted in results.json util_bounds.undecided_cells.
TEST(Certificate, FastModeUndecidedUtilityIsUnknownNotAnAbort) {
  TempDir dir("fast_undecided");
  for (const char* n_d : {"n_d=7", "n_d=9"}) {
    const fs::path out = dir.path() / n_d;
    const ProcessResult r =
        runLcrun({std::string(LC_SOURCE_DIR) + "/specs/puma560_obstacle.lc", "--containment",
                  "fast", "--set", n_d, "--quiet", "--export-cells", "--out", out.string()},
                 dir.path());
    ASSERT_EQ(r.exit_code, 0) << n_d << "\n" << r.err;
    const nlohmann::json results = nlohmann::json::parse(readFile(out / "results.json"));
    const uint64_t undecided = results["util_bounds"]["undecided_cells"].get<uint64_t>();
    EXPECT_GE(undecided, 1u) << n_d;  // the cells that aborted the run before
    const nlohmann::json& cells = results["cells"];
    EXPECT_EQ(cells["inside"].get<uint64_t>() + cells["outside"].get<uint64_t>() +
                  cells["mixed"].get<uint64_t>() + cells["unknown"].get<uint64_t>(),
              cells["in_limits"].get<uint64_t>());
    EXPECT_GE(cells["unknown"].get<uint64_t>(), undecided);
    uint64_t inside = 0;
    for (const CellRow& c : readCells(out / "cells.csv", 5)) {
      if (c.status != "inside") continue;
      ++inside;
      EXPECT_FALSE(c.util_lo.empty() || c.util_hi.empty()) << n_d;
    }
    EXPECT_EQ(inside, cells["inside"].get<uint64_t>()) << n_d;
  }
}

}  // namespace
}  // namespace lc::testing
