// End to end: fig4.svg and slice.svg name only the paths that exist, and say why a path is
// missing (no FT path: the paths stage's message; no JI baseline: the spec asks for none).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/src/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

/// Two regions of joint 1 that no face joins (q1 <= -30 deg, q1 >= 30 deg; the joints do not
/// wrap); utility rises with q1, so V0 lies in the right one and the start in the left one has
/// no FT path. No baseline.
constexpr const char* kSpec = R"(joints 1..2
let prox = (q[1] / 1deg + 180) / 360
task {
  prox >= t
  q[1] <= -30deg or q[1] >= 30deg
}
grid { n_d = 12 }
fault frozen(j) for j in 1..2
path ft from [-105, 15]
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
            std::string::npos) << said;

  // slice.svg through the start cell, the start drawn, no path, the reason under the title.
  const std::string slice = readFile(out / "slice.svg");
  EXPECT_EQ(slice.find("class=\"path\""), std::string::npos);
  EXPECT_NE(slice.find("the start cell: blue circle"), std::string::npos);
  EXPECT_NE(slice.find(">no fault tolerant path: the start cell"), std::string::npos) << slice;

  // And no trajectory: results.json gives the same reason.
  EXPECT_FALSE(results["trajectory"]["written"].get<bool>());
  EXPECT_EQ(results["trajectory"]["reason"], why);
  EXPECT_FALSE(fs::exists(out / "ft_trajectory.json"));
  EXPECT_NE(r.out.find("no FT trajectory files: no fault tolerant path"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lc::testing
