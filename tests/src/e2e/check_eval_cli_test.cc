// `lcrun check` and `lcrun eval` end to end (the lcrun of lcrunPath()).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

// Runs lcrun with `args` (shell words) from the source tree; stdout captured, stderr dropped.
CliRun lcrun(const std::string& args) {
  const std::string cmd =
      "cd '" LC_SOURCE_DIR "' && '" + lc::testing::lcrunPath() + "' " + args + " 2>/dev/null";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

TEST(CheckCli, SummaryForTheReferenceSpec) {
  const CliRun r = lcrun("check specs/puma560.lc");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("joints   5: waist shoulder elbow wrist1 wrist2"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("faults   5"), std::string::npos) << r.out;
}

TEST(CheckCli, HelpListsTheCommands) {
  const CliRun r = lcrun("help");
  EXPECT_EQ(r.status, 0);
  for (const char* command : {"run", "check", "eval", "decompose", "recover", "query"}) {
    EXPECT_NE(r.out.find(std::string("  ") + command), std::string::npos) << command << r.out;
  }
  const CliRun q = lcrun("help query");
  EXPECT_EQ(q.status, 0);
  EXPECT_NE(q.out.find("--pretty"), std::string::npos) << q.out;
}

// Issue 16: `1 >= 2` made "task 0 constraints", and "joint limits from the robot model are
// kept" was printed with joint_limits = false.
TEST(CheckCli, SummarySaysWhatTheTaskAndTheLatticeAre) {
  const std::string dir = std::string(LC_BINARY_DIR) + "/e2e/check_summary";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& body) {
    std::ofstream(dir + "/" + name)
        << "robot puma = \"" LC_SOURCE_DIR "/specs/robots/puma560.yaml\"\njoints 1..5\n"
        << body;
    return "check '" + dir + "/" + name + "'";
  };
  CliRun r = lcrun(write("false.lc", "task { 1 >= 2 }\n"));
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("task     always false (its constraints are constant; no configuration "
                       "satisfies it)"),
            std::string::npos)
      << r.out;
  r = lcrun(write("two.lc", "task {\n  q[1] <= 10deg\n  q[2] >= 0deg or q[3] >= 0deg\n}\n"));
  EXPECT_NE(r.out.find("task     3 comparisons (joint limits from the robot model are kept by "
                       "the lattice)"),
            std::string::npos)
      << r.out;
  r = lcrun(write("nolimits.lc", "task { q[1] <= 10deg }\nsettings { joint_limits = false }\n"));
  EXPECT_NE(r.out.find("task     1 comparison (joint_limits = false: the lattice spans one turn "
                       "of every joint)"),
            std::string::npos)
      << r.out;
}

TEST(CheckCli, DumpTapeAndErrors) {
  const CliRun r = lcrun("check specs/puma560.lc --dump-tape");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("# tape"), std::string::npos);
  EXPECT_EQ(lcrun("check specs/puma560.lc --set n_d=0").status, 1);
  EXPECT_EQ(lcrun("check specs/no_such_spec.lc").status, 1);
}

TEST(EvalCli, PaperStartPosition) {
  const CliRun r = lcrun("eval specs/puma560.lc --at=-171,-171,27,153,-27");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["q_deg"], nlohmann::json({-171.0, -171.0, 27.0, 153.0, -27.0}));
  EXPECT_NEAR(j["position"][0].get<double>(), 101.6, 0.1);
  EXPECT_NEAR(j["position"][1].get<double>(), 155.7, 0.1);
  EXPECT_NEAR(j["position"][2].get<double>(), 216.0, 0.1);
  EXPECT_FALSE(j["in_limits"].get<bool>());  // q1 = -171 is outside +-160 (docs/semantics.md 8)
  const double p[3] = {j["position"][0], j["position"][1], j["position"][2]};
  const double dist = std::hypot(p[0] - 55, p[1] + 430, p[2] - 1472);
  EXPECT_NEAR(j["util"].get<double>(), (1826 - dist) / 1826, 1e-12);
  EXPECT_NEAR(j["phi"].get<double>(), -(1826 - dist) / 1826, 1e-12);
  EXPECT_EQ(j["grad_util"].size(), 5u);
  ASSERT_EQ(j["literals"].size(), 1u);
  EXPECT_EQ(j["literals"][0]["text"], "prox >= t");
}

/// A literal's margin h is printed in the literal's own unit: `q[1] <= 30deg`
/// at q1 = 10 deg is 20 degrees inside, not -0.349 (radians); a length in mm.
TEST(EvalCli, LiteralMarginsAreInTheLiteralsUnit) {
  const std::string dir = std::string(LC_BINARY_DIR) + "/e2e/eval_units";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/units.lc")
      << "robot puma = \"" LC_SOURCE_DIR "/specs/robots/puma560.yaml\"\njoints 1..5\n"
      << "task {\n  q[1] <= 30deg\n  norm(position(q)) <= 5000\n  cos(q[2]) <= 2\n}\n";
  const CliRun r = lcrun("eval '" + dir + "/units.lc' --at=10,0,0,0,0");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["literals"].size(), 3u) << r.out;
  EXPECT_NEAR(j["literals"][0]["h"].get<double>(), -20.0, 1e-9) << r.out;
  EXPECT_EQ(j["literals"][0]["unit"], "deg");
  EXPECT_EQ(j["literals"][1]["unit"], "mm");
  EXPECT_LT(j["literals"][1]["h"].get<double>(), -1000.0);
  EXPECT_EQ(j["literals"][2]["unit"], "");
  EXPECT_NEAR(j["literals"][2]["h"].get<double>(), -1.0, 1e-12);
}

TEST(EvalCli, GradientIsPerDegree) {
  const CliRun a = lcrun("eval specs/puma560.lc --at=10,-20,30,40,50");
  const CliRun b = lcrun("eval specs/puma560.lc --at=10,-20,30.001,40,50");
  ASSERT_EQ(a.status, 0);
  ASSERT_EQ(b.status, 0);
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  const double fd = (jb["util"].get<double>() - ja["util"].get<double>()) / 0.001;
  EXPECT_NEAR(ja["grad_util"][2].get<double>(), fd, 1e-6);
}

// A time-extended spec is evaluated at --t (at t = 0 when none is given, and the answer says
// so); its literals of t read that time. A time-free spec has no time to give.
TEST(EvalCli, TimeExtendedSpecsAreEvaluatedAtTheGivenTime) {
  const std::string spec = "eval specs/planar2r_time_window.lc --at=60,0";
  const CliRun at0 = lcrun(spec);
  const CliRun at4 = lcrun(spec + " --t 0.4");
  ASSERT_EQ(at0.status, 0);
  ASSERT_EQ(at4.status, 0);
  const nlohmann::json j0 = nlohmann::json::parse(at0.out), j4 = nlohmann::json::parse(at4.out);
  EXPECT_EQ(j0["t"], 0.0);
  EXPECT_EQ(j0["t_from"], "default (t = 0)");
  EXPECT_EQ(j4["t"], 0.4);
  EXPECT_EQ(j4["t_from"], "given");
  // The zone y >= 600 mm is closed for 0.3 < t < 0.6 and the arm at q1 = 60 deg is in it.
  EXPECT_TRUE(j0["in_fct"].get<bool>()) << at0.out;
  EXPECT_FALSE(j4["in_fct"].get<bool>()) << at4.out;
  EXPECT_NEAR(j4["phi"].get<double>(), 0.1, 1e-12) << at4.out;  // min(t - 0.3, 0.6 - t, ..)
  EXPECT_NEAR(j4["literals"][1]["h"].get<double>(), 0.1, 1e-12) << at4.out;  // t <= 0.3
  EXPECT_EQ(lcrun(spec + " --t 1.5").status, 2);                             // outside [0, T]
  EXPECT_EQ(lcrun(spec + " --t=-0.1").status, 2);
  EXPECT_EQ(lcrun("eval specs/planar3r_faults.lc --at=0,0,0 --t 0.5").status, 2);
  EXPECT_EQ(lcrun("eval specs/planar3r_faults.lc --at=0,0,0").out.find("\"t\""), std::string::npos);
}

TEST(EvalCli, UsageErrors) {
  EXPECT_EQ(lcrun("eval specs/puma560.lc --at=1,2,3").status, 2);
  EXPECT_EQ(lcrun("eval specs/puma560.lc --at=1,x,3,4,5").status, 2);
  EXPECT_EQ(lcrun("eval specs/puma560.lc").status, 2);
}

}  // namespace

namespace {

// max_over_q end to end: the planar 2R arm's farthest distance from a goal 500 mm from the
// base is 500 + 1800 = 2300 mm (specs/planar2r_dmax.lc), found with its certificate, shown by
// `check`, used by the run and recorded in results.json; --set skips the computation.
TEST(CheckCli, ComputedParamIsShownAndExported) {
  const CliRun r = lcrun("check specs/planar2r_dmax.lc");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("computed d_max = max_over_q(...) = 2300 (certified: true maximum <= 2300."),
            std::string::npos)
      << r.out;
  const CliRun set = lcrun("check specs/planar2r_dmax.lc --set d_max=1826");
  EXPECT_EQ(set.status, 0);
  EXPECT_EQ(set.out.find("computed"), std::string::npos) << set.out;
  EXPECT_NE(set.out.find("--set    d_max = 1826"), std::string::npos) << set.out;

  const std::string dir = std::string(LC_BINARY_DIR) + "/e2e/planar2r_dmax";
  std::filesystem::remove_all(dir);  // a folder an older build left is not lcrun's to replace
  const CliRun run = lcrun("decompose specs/planar2r_dmax.lc --quiet --out '" + dir + "'");
  ASSERT_EQ(run.status, 0);
  std::ifstream in(dir + "/results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json* d_max = nullptr;
  for (const auto& p : j.at("params")) {
    if (p.at("name") == "d_max") d_max = &p;
  }
  ASSERT_NE(d_max, nullptr) << j.dump();
  EXPECT_NEAR(d_max->at("value").get<double>(), 2300.0, 1e-6);
  const auto& c = d_max->at("computed");
  EXPECT_EQ(c.at("by"), "max_over_q");
  EXPECT_TRUE(c.at("certified").get<bool>());
  EXPECT_GE(c.at("bound").get<double>(), 2300.0 - 1e-6);
  EXPECT_LE(c.at("bound").get<double>(), 2300.0 * (1 + 1e-4) + 1e-6);
  EXPECT_NEAR(c.at("at_deg")[0].get<double>(), std::atan2(-400.0, -300.0) * 180 / M_PI, 1e-3);
  EXPECT_NEAR(c.at("at_deg")[1].get<double>(), 0.0, 1e-3);
}

}  // namespace
