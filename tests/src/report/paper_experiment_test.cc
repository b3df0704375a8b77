// The paper's comparison column (issue 16 item 8): only a spec that declares
// `settings { reproduces = paper_section5 }` and is the paper's experiment gets it; a spec that
// declares it but differs gets the list of what differs; the terminal tables are goldens.

#include "src/report/paper_experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "src/pipeline/compile_spec.h"
#include "src/report/paths_report.h"

namespace lc::cli {
namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Compiles specs/<name>.lc (text optionally edited) with --set values; fails the test on errors.
runtime::CompiledSpec compileSpec(const std::string& name, std::vector<std::string> sets = {},
                                  const std::string& from = "", const std::string& to = "") {
  const std::string path = std::string(LC_SOURCE_DIR) + "/specs/" + name + ".lc";
  std::string text = readFile(path);
  if (!from.empty()) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  lang::CompileOptions options;
  for (std::string& s : sets) options.overrides.push_back({std::move(s)});
  lang::CompileResult r = lang::compileSpecText(path, text, options);
  std::string errors;
  for (const auto& d : r.diags.all()) errors += d.message + "\n";
  EXPECT_TRUE(r.ok()) << errors;
  return std::move(r.spec);
}

bool mentions(const PaperComparison& c, const std::string& what) {
  for (const std::string& d : c.differences) {
    if (d.find(what) != std::string::npos) return true;
  }
  return false;
}

std::string joined(const PaperComparison& c) {
  std::string s;
  for (const std::string& d : c.differences) s += d + "\n";
  return s;
}

TEST(PaperExperiment, ThePapersSpecIsTheExperiment) {
  for (const char* name : {"puma560", "puma560_urdf"}) {
    const runtime::CompiledSpec spec = compileSpec(name);
    ASSERT_TRUE(spec.report.goal_mm.has_value()) << name;
    EXPECT_EQ(*spec.report.goal_mm, (std::array<double, 3>{55, -430, 1472}));
    EXPECT_EQ(spec.report.distance_scale_mm, 1826);
    const PaperComparison c = comparePaperExperiment(spec);
    EXPECT_TRUE(c.declared) << name;
    EXPECT_TRUE(c.shown()) << name << ":\n" << joined(c);
  }
}

TEST(PaperExperiment, SpecsThatDoNotDeclareItAreNotCompared) {
  for (const char* name :
       {"puma560_obstacle", "puma560_reachable", "puma560_faults", "planar3r_reach"}) {
    const PaperComparison c = comparePaperExperiment(compileSpec(name));
    EXPECT_FALSE(c.declared) << name;
    EXPECT_FALSE(c.shown()) << name;
  }
}

TEST(PaperExperiment, ADistanceScaleFromAComputedParamIsKnown) {
  // settings { distance_scale = d_max } with d_max = max_over_q(..): known after the extremum
  // round (the first round skips it silently).
  const lang::CompileResult r =
      compileAndReport(std::string(LC_SOURCE_DIR) + "/specs/planar2r_dmax.lc", {});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.spec.report.distance_scale_mm, 2300, 1e-6);
  ASSERT_TRUE(r.spec.report.goal_mm.has_value());
  EXPECT_EQ(*r.spec.report.goal_mm, (std::array<double, 3>{300, 400, 0}));
}

TEST(PaperExperiment, AMovedGoalIsNotTheExperiment) {
  const PaperComparison c =
      comparePaperExperiment(compileSpec("puma560", {"goal=[55, -430, 1372]"}));
  EXPECT_TRUE(c.declared);
  EXPECT_FALSE(c.shown());
  EXPECT_TRUE(mentions(c, "the goal is (55, -430, 1372) mm, the paper's (55, -430, 1472)"))
      << joined(c);
  EXPECT_TRUE(mentions(c, "not the paper's proximity")) << joined(c);
}

TEST(PaperExperiment, TheGoalOfTheTaskIsCheckedNotOnlyTheReportsGoal) {
  // The report's goal still says the paper's point, the task reaches for another: caught by
  // evaluating the task's utility, not by reading names.
  const PaperComparison c = comparePaperExperiment(
      compileSpec("puma560", {}, "let prox = (d_max - norm(p - goal)) / d_max",
                  "let prox = (d_max - norm(p - goal - [0, 0, 1])) / d_max"));
  EXPECT_FALSE(c.shown());
  EXPECT_TRUE(mentions(c, "not the paper's proximity")) << joined(c);
  EXPECT_FALSE(mentions(c, "the goal is")) << joined(c);
}

TEST(PaperExperiment, AnObstacleIsNotTheExperiment) {
  const PaperComparison c = comparePaperExperiment(compileSpec(
      "puma560", {}, "  prox >= t ", "  norm(p - [300, -300, 600]) >= 300\n  prox >= t "));
  EXPECT_FALSE(c.shown());
  EXPECT_TRUE(mentions(c, "the task has 2 constraints")) << joined(c);
}

TEST(PaperExperiment, EveryOtherPartOfTheExperimentIsChecked) {
  EXPECT_TRUE(mentions(comparePaperExperiment(compileSpec("puma560", {"n_d=10"})),
                       "the lattice is n_d = 10"));
  EXPECT_TRUE(mentions(comparePaperExperiment(compileSpec("puma560", {"d_max=1800"})),
                       "the distance scale is 1800 mm"));
  EXPECT_TRUE(
      mentions(comparePaperExperiment(compileSpec("puma560", {}, "for j in 1..5", "for j in 1..4")),
               "frozen(1) .. frozen(5)"));
  EXPECT_TRUE(
      mentions(comparePaperExperiment(compileSpec("puma560", {}, "[-171, -171, 27, 153, -27]",
                                                  "[-170, -171, 27, 153, -27]")),
               "does not start at"));
  EXPECT_TRUE(mentions(comparePaperExperiment(compileSpec("puma560", {}, "grid { n_d = n_d }",
                                                          "grid { n_d = n_d }\nperf = Lw")),
                       "perf is the spec's own"));
  EXPECT_TRUE(
      mentions(comparePaperExperiment(compileSpec("puma560", {}, "[-171, -171, 27, 153, -27]",
                                                  "[-171, -171, 27, 153, -27] to "
                                                  "[-135, -9, 27, 153, -27]")),
               "the path names its end"));
  // Another robot: the DH table's a2 changed (the start position moves).
  const std::string yaml = readFile(std::string(LC_SOURCE_DIR) + "/specs/robots/puma560.yaml");
  const fs::path dir = fs::path(LC_BINARY_DIR) / "paper_experiment_test";
  fs::create_directories(dir);
  std::string other = yaml;
  other.replace(other.find("a: 432"), 6, "a: 431");
  std::ofstream(dir / "other.yaml") << other;
  std::string quoted = "\"";
  quoted += (dir / "other.yaml").string();
  quoted += '"';
  const PaperComparison c =
      comparePaperExperiment(compileSpec("puma560", {}, "\"robots/puma560.yaml\"", quoted));
  EXPECT_TRUE(mentions(c, "not the paper's Puma 560 kinematics")) << joined(c);
}

/// A fixed paths result of 20 steps (numbers chosen, not computed: the tables' layout is what
/// the goldens pin).
runtime::PathsResult fixedResult() {
  runtime::PathsResult r;
  for (int i = 0; i < 20; ++i) {
    runtime::PathStep ft, ji;
    ft.util_lo = 0.2 + 0.01 * i;
    ji.util_lo = 0.25 + 0.03 * i;
    ft.Lw = i < 13 ? 0.8 : 1.0;
    ji.Lw = i < 18 ? 0.7 : 1.0;
    r.ft.push_back(ft);
    r.ji.push_back(ji);
  }
  auto& s = r.summary;
  s.ft_mean_Lw = (13 * 0.8 + 7) / 20;
  s.ji_mean_Lw = (18 * 0.7 + 2) / 20;
  s.max_Lw_gap = 0.3;
  s.max_Lw_gap_step = 14;
  s.ft_first_Lw1_step = s.ft_Lw1_to_end_step = 14;
  s.ji_first_Lw1_step = s.ji_Lw1_to_end_step = 19;
  r.has_ft = true;
  return r;
}

void expectGolden(const std::string& actual, const std::string& name) {
  const fs::path golden = fs::path(LC_SOURCE_DIR) / "tests/src/report/golden" / name;
  const fs::path written = fs::path(LC_BINARY_DIR) / "paper_experiment_test" / name;
  fs::create_directories(written.parent_path());
  // The declaration's place is printed with the spec's path: the goldens hold it relative.
  std::string text = actual;
  const std::string root = std::string(LC_SOURCE_DIR) + "/";
  for (std::size_t at = text.find(root); at != std::string::npos; at = text.find(root, at)) {
    text.erase(at, root.size());
  }
  std::ofstream(written) << text;
  EXPECT_EQ(text, readFile(golden))
      << "actual table written to " << written << " (copy it over " << golden << " if intended)";
}

TEST(PaperExperiment, ThePapersSpecGetsThePaperColumn) {
  const std::string table = comparisonTable(compileSpec("puma560"), fixedResult());
  EXPECT_NE(table.find("beside the paper's section 5"), std::string::npos);
  expectGolden(table, "paper_table_puma560.txt");
}

TEST(PaperExperiment, ADeclaredSpecThatDiffersSaysWhyItHasNoPaperColumn) {
  const std::string table =
      comparisonTable(compileSpec("puma560", {"goal=[55, -430, 1372]"}), fixedResult());
  EXPECT_EQ(table.find("beside the paper"), std::string::npos);
  EXPECT_EQ(table.find("0.907"), std::string::npos);  // the paper's mean Lw FT
  expectGolden(table, "paper_table_moved_goal.txt");
}

}  // namespace
}  // namespace lc::cli
