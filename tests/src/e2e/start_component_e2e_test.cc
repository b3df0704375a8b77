// End to end: the FT path goes to the best cell the start can reach (docs/semantics.md 6,
// revised). A planar 2R task feasible only for |q1| >= 45 deg splits the inside cells into two
// components; utility grows with q1, so the global V0 lies in the far one. Checked against
// components computed here by breadth-first search over cells.csv.
#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

constexpr const char* kTwoComponents =
    "robot arm = \"arm.yaml\"\n"
    "joints 1..2\n"
    "task {\n"
    "  q[1] <= -45deg or q[1] >= 45deg\n"
    "  (q[1] + 180deg) / 360deg >= t\n"
    "}\n"
    "grid { n_d = 12 }\n"
    "path ft from [-100, 0]\n";

struct Cell {
  long id = 0;
  int x1 = 0, x2 = 0;
  double perf = 0;  // no faults: eq. 15's 1 + util_lo
};

/// The inside cells of cells.csv by lattice index.
std::map<std::pair<int, int>, Cell> insideCells(const fs::path& csv) {
  std::map<std::pair<int, int>, Cell> out;
  std::istringstream in(readFile(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "id,x1,x2,status,util_lo,util_hi,Lw,worst_fault,deciding_literal");
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    if (f[3] != "inside") continue;
    Cell c{std::stol(f[0]), std::stoi(f[1]), std::stoi(f[2]), 1 + std::stod(f[4])};
    out[{c.x1, c.x2}] = c;
  }
  return out;
}

/// Face-connected components (no wrap: neither joint is continuous): cell -> component number.
std::map<std::pair<int, int>, int> components(const std::map<std::pair<int, int>, Cell>& cells) {
  std::map<std::pair<int, int>, int> comp;
  int next = 0;
  for (const auto& [key, cell] : cells) {
    if (comp.count(key)) continue;
    std::deque<std::pair<int, int>> queue{key};
    comp[key] = next;
    while (!queue.empty()) {
      const auto [a, b] = queue.front();
      queue.pop_front();
      for (const auto& n :
           {std::pair{a - 1, b}, std::pair{a + 1, b}, std::pair{a, b - 1}, std::pair{a, b + 1}}) {
        if (cells.count(n) && !comp.count(n)) {
          comp[n] = next;
          queue.push_back(n);
        }
      }
    }
    ++next;
  }
  return comp;
}

TEST(StartComponent, FtPathGoesToTheBestCellOfTheStartsComponent) {
  TempDir dir("start_component");
  writeFile(dir.path() / "two.lc", kTwoComponents);
  fs::copy_file(fs::path(LC_SOURCE_DIR) / "specs/robots/planar2r.yaml", dir.path() / "arm.yaml");
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun(
      {(dir.path() / "two.lc").string(), "--export-cells", "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto cells = insideCells(out / "cells.csv");
  const auto comp = components(cells);
  const nlohmann::json results = nlohmann::json::parse(readFile(out / "results.json"));
  const nlohmann::json& paths = results["paths"];
  ASSERT_TRUE(paths["has_ft_path"].get<bool>());
  // The start's component and the others, by brute force.
  const long start = paths["start"]["cell"].get<long>();
  int start_comp = -1;
  for (const auto& [key, c] : cells) {
    if (c.id == start) start_comp = comp.at(key);
  }
  ASSERT_GE(start_comp, 0);
  std::map<int, uint64_t> size;
  std::map<int, double> best;
  for (const auto& [key, c] : cells) {
    ++size[comp.at(key)];
    best[comp.at(key)] = std::max(best[comp.at(key)], c.perf);
  }
  ASSERT_EQ(size.size(), 2u);  // the task's two bands
  const int other = 1 - start_comp;
  ASSERT_GT(best[other], best[start_comp] + 0.1);  // the global V0 lies elsewhere
  // V0: the start component's cells of maximal perf; the path ends at one of them.
  const double goal_tol = paths["goal_tol"].get<double>();
  uint64_t v0 = 0;
  std::set<long> v0_ids;
  for (const auto& [key, c] : cells) {
    if (comp.at(key) == start_comp && c.perf >= best[start_comp] - goal_tol) {
      ++v0;
      v0_ids.insert(c.id);
    }
  }
  const nlohmann::json& v = paths["v0"];
  EXPECT_EQ(v["cells"].get<uint64_t>(), v0);
  EXPECT_DOUBLE_EQ(v["perf"].get<double>(), best[start_comp]);
  EXPECT_DOUBLE_EQ(v["max_perf"].get<double>(), best[other]);
  EXPECT_EQ(v["start_component_cells"].get<uint64_t>(), size[start_comp]);
  EXPECT_DOUBLE_EQ(v["elsewhere"]["perf"].get<double>(), best[other]);
  EXPECT_EQ(v["elsewhere"]["component_cells"].get<uint64_t>(), size[other]);
  EXPECT_EQ(paths["reached_cells"].get<uint64_t>(), size[start_comp]);
  const nlohmann::json& ft = results["ft_path"];
  ASSERT_FALSE(ft.empty());
  EXPECT_TRUE(v0_ids.count(ft.back()["cell"].get<long>()));
  // The terminal says where the better cells are, beside the path.
  EXPECT_NE(r.out.find("V0: " + std::to_string(v0) + " cells of perf 1.25;"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("V0 is the best the start can reach: its component has " +
                       std::to_string(size[start_comp]) + " inside cells; a better perf, 1.91667,"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("no fault tolerant path"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lc::testing
