// End to end: `path ft from [..] to [..]` (docs/semantics.md 6): V0 is the inside cell holding
// the named end, the FT path ends there, results.json says so; an end in no inside cell stops
// the run with an error at the end's place.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

/// Two joints (no robot), 30 deg cells; the task keeps out of the joint-space box |q1|, |q2| <
/// 20 deg and its utility rises with q1 (V0 by perf lies at q1 near 180 deg).
constexpr const char* kSpec = R"(joints 1..2
let prox = (q[1] / 1deg + 180) / 360
task {
  prox >= t
  q[1] <= -20deg or q[1] >= 20deg or q[2] <= -20deg or q[2] >= 20deg
}
grid { n_d = 12 }
fault frozen(j) for j in 1..2
path ft from [-105, 15]%TO%
baseline joint_interpolated
)";

struct EndRun {
  ProcessResult process;
  json results;
};

EndRun runWithEnd(const TempDir& dir, const std::string& to) {
  std::string text = kSpec;
  text.replace(text.find("%TO%"), 4, to);
  const fs::path spec = dir.path() / "ends.lc";
  writeFile(spec, text);
  const std::string out = (dir.path() / "out").string();
  EndRun r;
  r.process = runLcrun({spec.string(), "--threads", "2", "--out", out}, dir.path());
  if (r.process.exit_code == 0) r.results = json::parse(readFile(fs::path(out) / "results.json"));
  return r;
}

TEST(PathEndE2E, TheFtPathEndsInTheCellOfTheNamedEnd) {
  TempDir dir("path_end");
  const EndRun by_perf = runWithEnd(dir, "");
  ASSERT_EQ(by_perf.process.exit_code, 0) << by_perf.process.err;
  EXPECT_EQ(by_perf.results["paths"]["v0"]["rule"],
            "max perf within goal_tol in the start's component");
  EXPECT_TRUE(by_perf.results["paths"]["end"].is_null());
  const double by_perf_q1 = by_perf.results["ft_path"].back()["q_deg"][0];
  EXPECT_GT(by_perf_q1, 150);  // the best utility lies at q1 near 180 deg

  const EndRun named = runWithEnd(dir, " to [75, -75]");
  ASSERT_EQ(named.process.exit_code, 0) << named.process.err;
  const json& paths = named.results["paths"];
  EXPECT_EQ(paths["v0"]["rule"], "the path's end");
  EXPECT_EQ(paths["v0"]["cells"], 1u);
  const json& last = named.results["ft_path"].back();
  EXPECT_EQ(paths["end"]["cell"], last["cell"]);
  EXPECT_EQ(last["q_deg"], json::array({75.0, -75.0}));  // the centre of the end's cell
  EXPECT_EQ(named.results["ft_path"].front()["q_deg"], json::array({-105.0, 15.0}));
  EXPECT_EQ(paths["end"]["q_deg"], json::array({75.0, -75.0}));
  EXPECT_NE(named.process.out.find("V0: the path's end, cell"), std::string::npos)
      << named.process.out;
  // Consecutive cells share a face (one joint index differs by one).
  const json& ft = named.results["ft_path"];
  for (std::size_t i = 0; i + 1 < ft.size(); ++i) {
    int d = 0;
    for (std::size_t j = 0; j < 2; ++j) {
      d += std::abs(ft[i]["x"][j].get<int>() - ft[i + 1]["x"][j].get<int>());
    }
    EXPECT_EQ(d, 1) << "steps " << i + 1 << ", " << i + 2;
  }
}

TEST(PathEndE2E, AnEndInNoInsideCellIsALocatedError) {
  TempDir dir("path_end_outside");
  // (10, 10) deg lies in the keep-out box: its cell [0, 30]^2 is not inside.
  const EndRun r = runWithEnd(dir, " to [10, 10]");
  EXPECT_NE(r.process.exit_code, 0);
  EXPECT_NE(r.process.err.find("ends.lc:9:28: the end of path 'ft', (10, 10) deg, is in no "
                               "inside cell: the cell holding it"),
            std::string::npos)
      << r.process.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "results.json"));
}

}  // namespace
}  // namespace lc::testing
