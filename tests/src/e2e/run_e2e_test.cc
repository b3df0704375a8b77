// End to end: `lcrun SPEC` on both Puma specs, the Puma from URDF, the Panda (URDF) and the UR5
// at a small n_d, checking the files' contracts (issue 5) and that the FT path's mean Lw is at
// least the JI path's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using lc::testing::splitCsvLine;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

Csv readCsv(const fs::path& p) {
  Csv csv;
  std::istringstream in(readFile(p));
  std::string line;
  if (std::getline(in, line)) csv.header = splitCsvLine(line);
  while (std::getline(in, line)) csv.rows.push_back(splitCsvLine(line));
  return csv;
}

std::size_t countOf(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// Runs lcrun on the spec at n_d = 10 (or with `sets`) into a fresh folder; returns the folder.
fs::path runPipeline(const std::string& spec, const std::string& tag,
                     const std::string& sets = "--set n_d=10") {
  const fs::path out = fs::path(LC_BINARY_DIR) / "e2e" / tag;
  fs::remove_all(out);
  const std::string cmd = lc::testing::lcrunPath() + " " + LC_SOURCE_DIR + "/" + spec + " " + sets +
                          " --threads 2 --export-cells --out " + out.string() + " > " +
                          out.string() + ".stdout 2> " + out.string() + ".stderr";
  fs::create_directories(out.parent_path());
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << readFile(out.string() + ".stderr");
  return out;
}

void checkStep(const json& step, std::size_t n_joints) {
  for (const char* key : {"step", "cell", "x", "q_deg", "util", "util_hi", "Lw", "perf",
                          "worst_fault", "recovery_endpoint", "position", "in_cell"}) {
    EXPECT_TRUE(step.contains(key)) << "step lacks \"" << key << "\": " << step.dump();
  }
  EXPECT_EQ(step["q_deg"].size(), n_joints);
  if (!step["recovery_endpoint"].is_null()) {
    EXPECT_TRUE(step["recovery_endpoint"].contains("cell"));
    EXPECT_EQ(step["recovery_endpoint"]["q_deg"].size(), n_joints);
  }
}

/// Every path step agrees with cells.csv (cell id -> util_lo, util_hi, Lw, worst fault).
void checkAgainstCells(const json& path, const Csv& cells) {
  const int id = cells.col("id"), ulo = cells.col("util_lo"), uhi = cells.col("util_hi"),
            lw = cells.col("Lw"), wf = cells.col("worst_fault");
  ASSERT_GE(id, 0);
  ASSERT_GE(lw, 0) << "cells.csv has no Lw column";
  for (const json& s : path) {
    const auto cell = s["cell"].get<std::size_t>();
    ASSERT_LT(cell, cells.rows.size());
    const auto& row = cells.rows[cell];
    ASSERT_EQ(std::stoul(row[static_cast<std::size_t>(id)]), cell);
    EXPECT_EQ(row[static_cast<std::size_t>(cells.col("status"))], "inside");
    EXPECT_EQ(std::stod(row[static_cast<std::size_t>(ulo)]), s["util"].get<double>());
    EXPECT_EQ(std::stod(row[static_cast<std::size_t>(uhi)]), s["util_hi"].get<double>());
    if (!s["Lw"].is_null()) {
      EXPECT_EQ(std::stod(row[static_cast<std::size_t>(lw)]), s["Lw"].get<double>());
      EXPECT_EQ(row[static_cast<std::size_t>(wf)], s["worst_fault"].get<std::string>());
    }
  }
}

/// `ft_ge_ji`: also check that the FT path's mean Lw is at least the JI path's (true of the
/// Puma runs; not a property of the method: the FT path maximises the sorted minimum of perf
/// over inside cells, JI samples may lie outside every inside cell).
void checkRun(const fs::path& out, std::size_t n = 5, bool ft_ge_ji = true) {
  for (const char* f : {"results.json", "ft_path.csv", "ji_path.csv", "cells.csv", "fig4.svg",
                        "slice.svg", "recovery.lcrec"}) {
    ASSERT_TRUE(fs::exists(out / f)) << f;
  }
  const json r = json::parse(readFile(out / "results.json"));
  for (const char* key : {"ft_path", "ji_path", "summary", "run", "cells", "faults"}) {
    EXPECT_TRUE(r.contains(key)) << "results.json lacks \"" << key << "\"";
  }
  EXPECT_TRUE(r["run"].contains("timings_s")) << r["run"].dump();
  for (const char* stage : {"compile", "decompose", "recovery", "paths", "write", "total"}) {
    EXPECT_TRUE(r["run"]["timings_s"].contains(stage)) << stage;
  }
  const json& s = r["summary"];
  for (const char* key : {"ft_mean_Lw", "ji_mean_Lw", "max_Lw_gap", "max_Lw_gap_step",
                          "ft_first_Lw1_step", "ji_first_Lw1_step"}) {
    EXPECT_TRUE(s.contains(key)) << "summary lacks \"" << key << "\"";
  }
  ASSERT_FALSE(r["ft_path"].empty());
  EXPECT_EQ(r["ft_path"].size(), r["ji_path"].size());
  for (const json& st : r["ft_path"]) checkStep(st, n);
  for (const json& st : r["ji_path"]) checkStep(st, n);
  if (ft_ge_ji) {
    EXPECT_GE(s["ft_mean_Lw"].get<double>(), s["ji_mean_Lw"].get<double>());
  }
  // FT: consecutive cells share a face; the last one has the maximal perf.
  const json& ft = r["ft_path"];
  for (std::size_t i = 0; i + 1 < ft.size(); ++i) {
    int d = 0;
    for (std::size_t j = 0; j < n; ++j)
      d += std::abs(ft[i]["x"][j].get<int>() - ft[i + 1]["x"][j].get<int>());
    EXPECT_EQ(d, 1) << "steps " << i + 1 << ", " << i + 2;
  }
  // V0: perf within 1e-12 of the maximum (docs/semantics.md 6).
  EXPECT_GE(ft.back()["perf"].get<double>(), r["paths"]["v0"]["max_perf"].get<double>() - 1e-12);

  const Csv cells = readCsv(out / "cells.csv");
  checkAgainstCells(r["ft_path"], cells);
  checkAgainstCells(r["ji_path"], cells);
  for (const char* f : {"ft_path.csv", "ji_path.csv"}) {
    const Csv p = readCsv(out / f);
    const json& steps = r[std::string(f) == "ft_path.csv" ? "ft_path" : "ji_path"];
    ASSERT_EQ(p.rows.size(), steps.size()) << f;
    for (const char* col :
         {"step", "cell", "util", "util_hi", "Lw", "perf", "worst_fault", "endpoint_cell"}) {
      EXPECT_GE(p.col(col), 0) << f << " lacks column " << col;
    }
    std::size_t q_cols = 0;  // q<k>_deg, one per task joint (k the robot joint number)
    for (const std::string& h : p.header) {
      q_cols += h.size() > 5 && h[0] == 'q' && h.substr(h.size() - 4) == "_deg" &&
                std::isdigit(static_cast<unsigned char>(h[1]));
    }
    EXPECT_EQ(q_cols, n) << f;
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
      EXPECT_EQ(p.rows[i].size(), p.header.size()) << f << " row " << i + 1;
      EXPECT_EQ(std::stoul(p.rows[i][static_cast<std::size_t>(p.col("cell"))]),
                steps[i]["cell"].get<std::size_t>());
    }
  }
  const std::string svg = readFile(out / "fig4.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(countOf(svg, "<g"), countOf(svg, "</g>"));
  EXPECT_GE(countOf(svg, "<polyline"), 4u + 4u);  // four series and four legend swatches
  EXPECT_EQ(countOf(svg, "<text"), countOf(svg, "</text>"));
  // slice.svg: one rect per cell of the slice (14 x 14 or so at n_d = 10), the path polyline.
  const std::string slice = readFile(out / "slice.svg");
  EXPECT_EQ(slice.rfind("<?xml", 0), 0u);
  EXPECT_EQ(countOf(slice, "<polyline"), 1u);
  EXPECT_EQ(countOf(slice, "<text"), countOf(slice, "</text>"));
  std::size_t slice_cells = 1;
  for (const json& ax : r["lattice"]) slice_cells = std::max<std::size_t>(slice_cells, ax["count"]);
  EXPECT_GT(countOf(slice, "<rect"), slice_cells);
}

/// The terminal output of a runPipeline run.
std::string stdoutOf(const fs::path& out) { return readFile(out.string() + ".stdout"); }

TEST(RunEndToEnd, LiteralPumaSpec) {
  const fs::path out = runPipeline("specs/puma560.lc", "puma560");
  checkRun(out);
  // It declares the paper's experiment, but n_d = 10 is not the paper's 20: no paper column,
  // and the table says why (issue 16 item 8).
  const std::string text = stdoutOf(out);
  EXPECT_EQ(text.find("beside the paper"), std::string::npos) << text;
  EXPECT_NE(text.find("no paper column: the spec declares 'reproduces = paper_section5'"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("the lattice is n_d = 10"), std::string::npos) << text;
  const json r = json::parse(readFile(out / "results.json"));
  EXPECT_EQ(r["paths"]["paper_comparison"]["shown"], false);
  EXPECT_EQ(r["paths"]["paper_comparison"]["differences"].size(), 1u)
      << r["paths"]["paper_comparison"].dump();
  EXPECT_NEAR(r["summary"]["mean_Lw_difference_mm"].get<double>(),
              r["summary"]["mean_Lw_difference"].get<double>() * 1826, 1e-9);
}

// A Puma spec with another goal, and the obstacle spec: never the paper's figures beside them.
TEST(RunEndToEnd, MovedGoalAndObstacleGetNoPaperColumn) {
  const fs::path moved = runPipeline("specs/puma560.lc", "puma560_moved_goal",
                                     "--set n_d=8 --set goal=[55,-430,1372]");
  std::string text = stdoutOf(moved);
  EXPECT_EQ(text.find("beside the paper"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.907"), std::string::npos) << text;  // the paper's mean Lw FT
  EXPECT_NE(text.find("the goal is (55, -430, 1372) mm, the paper's (55, -430, 1472)"),
            std::string::npos)
      << text;
  const fs::path obstacle =
      runPipeline("specs/puma560_obstacle.lc", "puma560_obstacle_table", "--set n_d=8");
  text = stdoutOf(obstacle);
  EXPECT_NE(text.find("FT path vs joint-interpolated (JI) motion:"), std::string::npos) << text;
  EXPECT_EQ(text.find("beside the paper"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.907"), std::string::npos) << text;
  EXPECT_EQ(text.find("no paper column"), std::string::npos) << text;  // declares nothing
  const json r = json::parse(readFile(obstacle / "results.json"));
  EXPECT_TRUE(r["paths"]["paper_comparison"].is_null());
}

TEST(RunEndToEnd, PumaFromUrdf) { checkRun(runPipeline("specs/puma560_urdf.lc", "puma560_urdf")); }

// The Panda (URDF, 4 moving joints) and the UR5 (DH, 4 moving joints) with their orientation
// cones widened to 60 degrees so that cells of 20 and 22.5 degrees can lie inside them (with
// n_d = 12 none is certified inside: the cone's enclosure over a 30 degree cell is too wide).
TEST(RunEndToEnd, PandaReachSpec) {
  checkRun(runPipeline("specs/panda_reach.lc", "panda_reach", "--set n_d=18 --set cone=60deg"), 4);
}

// At this coarse n_d the UR5's JI path keeps Lw 0.964 while 5 of its 16 samples lie in no
// inside cell; the FT path (inside cells only) dips to 0.793 on its way: mean Lw FT < JI here.
TEST(RunEndToEnd, Ur5PickSpec) {
  checkRun(runPipeline("specs/ur5_pick.lc", "ur5_pick", "--set n_d=16 --set cone=60deg"), 4, false);
}

TEST(RunEndToEnd, ReachablePumaSpec) {
  checkRun(runPipeline("specs/puma560_reachable.lc", "puma560_reachable"));
}

}  // namespace

// --version names the commit the binary was built from (generated at every build,
// cmake/write_version.cmake), not the one its build folder was configured at: a checkpoint
// records it, and a stale name would let a resume mix two builds' chunks.
TEST(RunEndToEnd, VersionNamesTheCommitOfTheTree) {
  lc::testing::TempDir dir("version");
  std::string commit;
  if (FILE* git = ::popen(
          ("git -C '" + std::string(LC_SOURCE_DIR) + "' rev-parse --short=12 HEAD 2>/dev/null")
              .c_str(),
          "r")) {
    char line[64] = {};
    if (std::fgets(line, sizeof line, git)) commit = line;
    ::pclose(git);
  }
  commit = commit.substr(0, commit.find('\n'));
  if (commit.empty()) commit = "unknown";  // not built from a git tree
  const lc::testing::ProcessResult r = lc::testing::runLcrun({"--version"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(commit " + commit + ")"), std::string::npos) << r.out;
}
