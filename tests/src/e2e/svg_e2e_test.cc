// End to end: the pictures of runs with extreme horizons stay small and finish, and a horizon
// whose time slices have no width in doubles is refused at the setting.
#include <gtest/gtest.h>

#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

/// A two-joint spec: time-free (a progress constraint) or, with `n_t`, time-extended (a
/// literal `t >= 0` that holds everywhere).
std::string spec(const std::string& n_t) {
  return "joints 1..2\n"
         "let prox = (q[1] / 1deg + 180) / 360\n" +
         (n_t.empty() ? std::string("task { prox >= t }\n")
                      : "task {\n  q[1] >= -170deg\n  t >= 0\n}\n") +
         "grid { n_d = 8 " + n_t +
         " }\n"
         "fault frozen(j) for j in 1..2\n"
         "path ft from [-100, 10]\n"
         "baseline joint_interpolated to [100, 10]\n";
}

TEST(SvgE2E, HugeHorizonsGiveSmallPictures) {
  TempDir dir("svg_horizon");
  for (const char* horizon : {"1e6", "1e9", "1e300"}) {
    for (const char* grid : {"", "n_t = 4"}) {
      const fs::path file = dir.path() / "h.lc";
      writeFile(file, spec(grid) + "settings { horizon = " + horizon + " }\n");
      const fs::path out = dir.path() / "out";
      const ProcessResult r =
          runLcrun({file.string(), "--out", out.string(), "--time-limit", "60"}, dir.path());
      ASSERT_EQ(r.exit_code, 0) << horizon << " " << grid << ": " << r.err;
      for (const char* svg : {"fig4.svg", "time.svg", "slice.svg"}) {
        if (!fs::exists(out / svg)) continue;
        EXPECT_LT(fs::file_size(out / svg), 200000u) << horizon << " " << grid << " " << svg;
        EXPECT_EQ(readFile(out / svg).find("nan"), std::string::npos) << svg;
      }
    }
  }
}

TEST(SvgE2E, HorizonWithoutSliceWidthsIsRefusedAtTheSetting) {
  TempDir dir("svg_tiny_horizon");
  const fs::path file = dir.path() / "tiny.lc";
  const std::string text = spec("n_t = 20") + "settings { horizon = 5e-324 }\n";
  writeFile(file, text);
  const fs::path out = dir.path() / "out";
  const ProcessResult r = runLcrun({file.string(), "--out", out.string()}, dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("tiny.lc:11:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cut into 20 time slices leaves slice 0 without a width in doubles"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "results.json"));
  // `check` says the same.
  EXPECT_EQ(runLcrun({"check", file.string()}, dir.path()).exit_code, 1);
}

}  // namespace
}  // namespace lc::testing
