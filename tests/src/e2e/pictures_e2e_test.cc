// End to end: fig4.svg and slice.svg name only the paths that exist, and say why a path is
// missing (no FT path: the paths stage's message; no JI baseline: the spec asks for none).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

/// Two regions of joint 1 that no face joins (q1 <= -30 deg, q1 >= 30 deg; the joints do not
/// wrap); the path's end lies in the right one, so the start in the left one has no FT path
/// (without an end V0 would be the best cell the start reaches). No baseline.
constexpr const char* kSpec = R"(joints 1..2
let prox = (q[1] / 1deg + 180) / 360
task {
  prox >= t
  q[1] <= -30deg or q[1] >= 30deg
}
grid { n_d = 12 }
fault frozen(j) for j in 1..2
path ft from [-105, 15] to [150, 15]
)";

TEST(PicturesE2E, MissingPathsGetNoLegendEntryButAReason) {
  TempDir dir("pictures");
  const fs::path spec = dir.path() / "split.lc";
  writeFile(spec, kSpec);
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun({spec.string(), "--out", out.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json results = json::parse(readFile(out / "results.json"));
  ASSERT_FALSE(results["paths"]["has_ft_path"].get<bool>());
  const std::string why = results["paths"]["ft_message"];
  EXPECT_NE(why.find("no fault tolerant path"), std::string::npos) << why;

  const std::string fig4 = readFile(out / "fig4.svg");
  EXPECT_EQ(fig4.find("FT  worst-case L_w"), std::string::npos);
  EXPECT_EQ(fig4.find("JI  worst-case L_w"), std::string::npos);
  // The legend column's wrapped lines, joined, say why each path is missing.
  const std::string marker = "class=\"missing\">";
  std::string said;
  for (std::size_t p = fig4.find(marker); p != std::string::npos; p = fig4.find(marker, p + 1)) {
    const std::size_t from = p + marker.size();
    said += (said.empty() ? "" : " ") + fig4.substr(from, fig4.find('<', from) - from);
  }
  EXPECT_NE(said.find("no FT path: " + why), std::string::npos) << said;
  EXPECT_NE(said.find("no JI baseline: the spec has no `baseline joint_interpolated`"),
            std::string::npos)
      << said;

  // slice.svg through the start cell, the start drawn, no path, the reason under the title.
  const std::string slice = readFile(out / "slice.svg");
  EXPECT_EQ(slice.find("class=\"path\""), std::string::npos);
  EXPECT_NE(slice.find("the start cell: blue circle"), std::string::npos);
  EXPECT_NE(slice.find(">no fault tolerant path: the path's end"), std::string::npos) << slice;

  // And no trajectory: results.json gives the same reason.
  EXPECT_FALSE(results["trajectory"]["written"].get<bool>());
  EXPECT_EQ(results["trajectory"]["reason"], why);
  EXPECT_FALSE(fs::exists(out / "ft_trajectory.json"));
  EXPECT_NE(r.out.find("no FT trajectory files: no fault tolerant path"), std::string::npos)
      << r.out;
}

/// Three joints without a robot (names q[1], q[2], q[3]); utility rises along joint 2.
constexpr const char* kSpec3 = R"(joints 1..3
let prox = (q[2] / 1deg + 180) / 360
task { prox >= t }
grid { n_d = 8 }
fault frozen(j) for j in 1..3
path ft from [0, -90, 0]
)";

TEST(PicturesE2E, SliceJointsChooseTheSlicesAxes) {
  TempDir dir("slice_joints");
  const fs::path spec = dir.path() / "three.lc";
  writeFile(spec, kSpec3);
  const fs::path out = dir.path() / "out";
  const ProcessResult r =
      runLcrun({spec.string(), "--out", out.string(), "--slice-joints", "3, q[1]"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string slice = readFile(out / "slice.svg");
  EXPECT_NE(slice.find(">q[1] (deg)</text>"), std::string::npos) << slice;
  EXPECT_NE(slice.find(">q[3] (deg)</text>"), std::string::npos) << slice;
  EXPECT_EQ(slice.find(">q[2] (deg)</text>"), std::string::npos) << slice;
  EXPECT_NE(
      slice.find("joints chosen by --slice-joints; other joints at the start cell's: q[2] = "),
      std::string::npos)
      << slice;
  // Ticks at round angles: a full turn every 90 deg.
  for (const char* tick :
       {">-180</text>", ">-90</text>", ">0</text>", ">90</text>", ">180</text>"}) {
    EXPECT_NE(slice.find(tick), std::string::npos) << tick;
  }
  const json results = json::parse(readFile(out / "results.json"));
  EXPECT_EQ(results["slice"]["joints"], json({"q[1]", "q[3]"}));
  EXPECT_EQ(results["slice"]["robot_joints"], json({1, 3}));
  EXPECT_EQ(results["slice"]["chosen"], "joints chosen by --slice-joints");

  // Without the option the slice picks joint 2 (L_w varies along it) and says so.
  const fs::path out2 = dir.path() / "out2";
  ASSERT_EQ(runLcrun({spec.string(), "--out", out2.string()}, dir.path()).exit_code, 0);
  const json auto_results = json::parse(readFile(out2 / "results.json"));
  EXPECT_EQ(auto_results["slice"]["chosen"], "joints where L_w varies most through the start cell");
  EXPECT_NE(readFile(out2 / "slice.svg").find(">q[2] (deg)</text>"), std::string::npos);
}

TEST(PicturesE2E, BadSliceJointsAreUsageErrors) {
  TempDir dir("slice_joints_bad");
  const fs::path spec = dir.path() / "three.lc";
  writeFile(spec, kSpec3);
  const fs::path one = dir.path() / "one.lc";
  writeFile(one, "joints 1\ntask { q[1] >= 0deg }\ngrid { n_d = 8 }\npath ft from [10]\n");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{spec.string(), "--slice-joints", "2,2"},
       "--slice-joints: '2,2' names joint 2 (q[2]) twice"},
      {{spec.string(), "--slice-joints", "2"}, "--slice-joints: '2' is not two joints J1,J2"},
      {{spec.string(), "--slice-joints", "4,1"},
       "--slice-joints: '4' is not a task joint of " + spec.string()},
      {{spec.string(), "--slice-joints", "elbow,1"}, "'elbow' is not a task joint"},
      {{one.string(), "--slice-joints", "1,2"}, "has one task joint (1 (q[1])); a slice needs two"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> a = args;
    const fs::path out = dir.path() / "out";
    a.insert(a.end(), {"--out", out.string()});
    const ProcessResult r = runLcrun(a, dir.path());
    EXPECT_EQ(r.exit_code, 2) << args[2] << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "results.json"));
  }
}

}  // namespace
}  // namespace lc::testing
