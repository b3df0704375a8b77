// End to end: report.html is one file of the run's set (listed in the manifest), loads nothing
// (no http/https resource), stays within its size bound, holds the data of the run's other
// files, and `lcrun report OUT` writes the same page for the finished run. --no-report and
// `output { report = false }` leave it out and change nothing else. A spec without a robot and
// a time-extended run get a page that says what it does not show; a time-extended run's has a
// slider over its slices. (tests/browser/ checks the
// page in a real browser.)
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

/// The page's data (the JSON in its lc-data script element).
json pageData(const std::string& html) {
  const std::string open = "<script id=\"lc-data\" type=\"application/json\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = html.find("</script>", a);
  return json::parse(html.substr(a + open.size(), b - a - open.size()), nullptr, false);
}

/// An attribute, CSS url() or import naming a web resource (three.js holds a namespace name and
/// loaders the page never calls; the browser test watches the page's requests).
bool hasResourceReference(const std::string& html) {
  for (const char* bad : {"src=\"http", "src='http", "href=\"http", "href='http", "url(http",
                          "url('http", "url(\"http", "import(\"http"}) {
    if (html.find(bad) != std::string::npos) return true;
  }
  return false;
}

std::string specPath(const char* name) { return std::string(LC_SOURCE_DIR) + "/specs/" + name; }

TEST(ReportHtmlE2E, InTheSetSelfContainedSmallAndFromTheRunsFiles) {
  TempDir dir("report_html");
  const fs::path out = dir.path() / "out";
  const ProcessResult r =
      runLcrun({specPath("puma560.lc"), "--set", "n_d=8", "--out", out.string(), "--threads", "2"},
               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report.html"), std::string::npos) << r.out;
  const json manifest = json::parse(readFile(out / "manifest.json"));
  EXPECT_TRUE(manifest["files"].contains("report.html"));
  const std::string html = readFile(out / "report.html");
  EXPECT_FALSE(hasResourceReference(html));
  // three.js with its licence beside it, no CDN.
  EXPECT_NE(html.find("Permission is hereby granted, free of charge"), std::string::npos);
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos);
  // <= 5 MB at n_d = 20 (docs/benchmarks.md), so 2 MB at n_d = 8.
  EXPECT_LE(html.size(), 2u << 20);
  const json data = pageData(html);
  ASSERT_TRUE(data.is_object());
  EXPECT_TRUE(data["robot"]["has_frames"].get<bool>());
  EXPECT_TRUE(data["limits"].empty()) << data["limits"];
  EXPECT_FALSE(data["facts"].contains("run"));  // no timings: the same page for any --threads
  // The FT motion is ft_trajectory.json's; each point has one frame origin per frame.
  const json traj = json::parse(readFile(out / "ft_trajectory.json"));
  const json& ft = data["ft"]["motion"];
  ASSERT_EQ(ft["q"].size(), traj["points"].size());
  for (std::size_t k = 0; k < ft["q"].size(); ++k) {
    EXPECT_EQ(ft["q"][k], traj["points"][k]["positions"]) << k;
    EXPECT_EQ(ft["frames"][k].size(), 7u) << k;  // base, 5 task joints, the sixth (0) and tool
  }
  EXPECT_EQ(ft["waypoint_indices"], traj["waypoint_indices"]);
  // One recovery entry per FT step and fault, with the stored L.
  const json results = json::parse(readFile(out / "results.json"));
  ASSERT_EQ(data["recovery"].size(), results["ft_path"].size());
  for (const json& step : data["recovery"]) EXPECT_EQ(step["faults"].size(), 5u);
  EXPECT_EQ(data["heat"]["axes"][0]["joint"], results["slice"]["joints"][0]);
}

TEST(ReportHtmlE2E, ReportCommandWritesTheRunsPage) {
  TempDir dir("report_cmd");
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(runLcrun({specPath("planar3r_faults.lc"), "--out", out.string(), "--export-cells"},
                     dir.path())
                .exit_code,
            0);
  const fs::path again = dir.path() / "again.html";
  const ProcessResult r =
      runLcrun({"report", out.string(), "--output", again.string()}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(readFile(out / "report.html") == readFile(again)) << "lcrun report differs";

  // Without cells.csv the heat map has no util and says why; the motions are the same.
  fs::remove(out / "cells.csv");
  ASSERT_EQ(runLcrun({"report", out.string(), "--output", again.string()}, dir.path()).exit_code,
            0);
  const json a = pageData(readFile(out / "report.html")), b = pageData(readFile(again));
  EXPECT_EQ(a["recovery"], b["recovery"]);
  EXPECT_EQ(a["ft"], b["ft"]);
  EXPECT_NE(b["heat"]["util_from"].get<std::string>().find("no cells.csv"), std::string::npos);
}

// `lcrun report OUT` into the run's folder: the page joins the set (the manifest lists it with
// its size), so the next run into the folder replaces it instead of refusing an unknown file.
TEST(ReportHtmlE2E, ReportIntoTheFolderJoinsItsSet) {
  TempDir dir("report_set");
  const fs::path out = dir.path() / "out";
  const std::vector<std::string> run = {specPath("planar3r_faults.lc"), "--quiet", "--out",
                                        out.string()};
  std::vector<std::string> without = run;
  without.push_back("--no-report");
  ASSERT_EQ(runLcrun(without, dir.path()).exit_code, 0);
  ASSERT_EQ(runLcrun({"report", out.string()}, dir.path()).exit_code, 0);
  const json manifest = json::parse(readFile(out / "manifest.json"));
  ASSERT_TRUE(manifest["files"].contains("report.html")) << manifest.dump();
  EXPECT_EQ(manifest["files"]["report.html"]["bytes"].get<uint64_t>(),
            fs::file_size(out / "report.html"));
  const ProcessResult again = runLcrun(run, dir.path());
  EXPECT_EQ(again.exit_code, 0) << again.err;
  const ProcessResult q = runLcrun({"query", out.string(), "--at=170,-170,170"}, dir.path());
  EXPECT_EQ(q.exit_code, 0) << q.err;
}

TEST(ReportHtmlE2E, ReportCommandRefusesWhatIsNoRunOrAnotherSpec) {
  TempDir dir("report_bad");
  ProcessResult r = runLcrun({"report", dir.path().string()}, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holds no results.json"), std::string::npos) << r.err;
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(runLcrun({specPath("planar3r_faults.lc"), "--out", out.string()}, dir.path()).exit_code,
            0);
  r = runLcrun({"report", out.string(), "--spec", specPath("planar3r_reach.lc")}, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not the spec"), std::string::npos) << r.err;
}

TEST(ReportHtmlE2E, NoReportLeavesItOutAndChangesNothingElse) {
  TempDir dir("report_off");
  const fs::path spec = dir.path() / "off.lc";
  std::string text = readFile(specPath("planar3r_faults.lc"));
  const std::string robot = "\"robots/";
  text.replace(text.find(robot), robot.size(), "\"" + specPath("robots/"));
  writeFile(spec, text + "\noutput { report = false }\n");
  const fs::path with = dir.path() / "with", without = dir.path() / "without",
                 off = dir.path() / "off";
  ASSERT_EQ(
      runLcrun({specPath("planar3r_faults.lc"), "--out", with.string()}, dir.path()).exit_code, 0);
  const ProcessResult r = runLcrun(
      {specPath("planar3r_faults.lc"), "--out", without.string(), "--no-report"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("report.html"), std::string::npos) << r.out;
  ASSERT_EQ(runLcrun({spec.string(), "--out", off.string()}, dir.path()).exit_code, 0);
  EXPECT_FALSE(fs::exists(without / "report.html"));
  EXPECT_FALSE(fs::exists(off / "report.html"));
  for (const auto& e : fs::directory_iterator(with)) {
    const std::string name = e.path().filename().string();
    if (name == "report.html" || name == "manifest.json") continue;
    if (name == "results.json") {  // the same results; "run" holds the timings
      json a = json::parse(readFile(e.path())), b = json::parse(readFile(without / name));
      a.erase("run");
      b.erase("run");
      EXPECT_EQ(a, b);
      continue;
    }
    EXPECT_TRUE(readFile(e.path()) == readFile(without / name)) << name;
  }
  json m_with = json::parse(readFile(with / "manifest.json"));
  json m_without = json::parse(readFile(without / "manifest.json"));
  m_with["files"].erase("report.html");
  for (json* m : {&m_with, &m_without}) {
    m->erase("run_id");
    m->erase("staging");
    (*m)["files"].erase("results.json");
  }
  EXPECT_EQ(m_with, m_without);
}

TEST(ReportHtmlE2E, WithoutRobotOrTimeThePageSaysWhatItDoesNotShow) {
  TempDir dir("report_limits");
  const fs::path abstract = dir.path() / "a", timed = dir.path() / "t";
  ASSERT_EQ(runLcrun({std::string(LC_SOURCE_DIR) + "/tests/browser/abstract2.lc", "--out",
                      abstract.string()},
                     dir.path())
                .exit_code,
            0);
  json data = pageData(readFile(abstract / "report.html"));
  EXPECT_FALSE(data["robot"]["has_frames"].get<bool>());
  ASSERT_EQ(data["limits"].size(), 1u);
  EXPECT_NE(data["limits"][0].get<std::string>().find("no 3-D view"), std::string::npos);
  EXPECT_TRUE(data["ft"]["motion"]["frames"].is_null());
  EXPECT_FALSE(data["recovery"].is_null());

  ASSERT_EQ(runLcrun({specPath("planar2r_time_window.lc"), "--out", timed.string()}, dir.path())
                .exit_code,
            0);
  data = pageData(readFile(timed / "report.html"));
  EXPECT_TRUE(data["time_extended"].get<bool>());
  ASSERT_FALSE(data["limits"].empty());
  EXPECT_NE(data["limits"][0].get<std::string>().find("time-extended run"), std::string::npos);
  EXPECT_TRUE(data["recovery"].is_null());
  // The time slider's slices: one per slice of the run, each naming the FT step shown there.
  const json results = json::parse(readFile(timed / "results.json"));
  ASSERT_TRUE(data["time"].is_object());
  ASSERT_EQ(data["time"]["slices"].size(), results["time"]["n_t"].get<std::size_t>());
  EXPECT_EQ(data["time"]["ft"]["rows"], results["paths"]["ft"]["steps"]);
  for (const json& slice : data["time"]["slices"]) EXPECT_EQ(slice["cells"].size(), 144u);
}

}  // namespace
}  // namespace lc::testing
