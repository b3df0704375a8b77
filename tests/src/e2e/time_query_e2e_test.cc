// End to end: `lcrun run` on the time-extended specs writes recovery.lcrec (format version 6)
// and `lcrun query OUT --at Q --t T --fault F` answers from it; checked against the same
// pipeline run in memory (compile, decomposeTime, computeTimeRecovery) for random space-time
// cells; bad times, a file of the other mode, damaged and foreign files are refused clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/time/time_decompose.h"
#include "runtime/time/time_recovery.h"
#include "runtime/time/time_store.h"
#include "src/pipeline/pipeline_args.h"
#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

using nlohmann::json;

constexpr double kRadToDeg = 180.0 / M_PI;

/// One spec run by lcrun into a folder and in memory.
struct TimeRunFixture {
  std::unique_ptr<TempDir> dir;
  lang::CompileResult compiled;
  runtime::TimeTable table;
  runtime::TimeRecoveryResult rec;
  std::string out() const { return dir->str() + "/out"; }
};

std::unique_ptr<TimeRunFixture> runBoth(const std::string& spec) {
  auto f = std::make_unique<TimeRunFixture>();
  f->dir = std::make_unique<TempDir>("time_query");
  const std::string path = std::string(LC_SOURCE_DIR) + "/specs/" + spec;
  const ProcessResult r =
      runLcrun({"run", path, "--out", f->out(), "--threads", "2", "--quiet"}, f->dir->path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  f->compiled = lang::compileSpecFile(path, {});
  EXPECT_TRUE(f->compiled.ok());
  const runtime::DecomposeOptions options =
      cli::decomposeOptions(f->compiled.spec, cli::DecomposeRequest{});
  runtime::RunControl control;
  control.threads = 2;
  runtime::TimeDecomposeStats stats;
  EXPECT_TRUE(runtime::decomposeTime(f->compiled.spec, options, control, &f->table, &stats).ok());
  EXPECT_TRUE(
      runtime::computeTimeRecovery(f->compiled.spec, f->table, options, control, &f->rec).ok());
  return f;
}

std::string degList(const std::vector<double>& rad) {
  std::string s;
  for (double v : rad) s += (s.empty() ? "" : ",") + std::to_string(v * kRadToDeg);
  return s;
}

ProcessResult query(const TimeRunFixture& f, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"query", f.out()};
  args.insert(args.end(), extra.begin(), extra.end());
  return runLcrun(args, f.dir->path());
}

/// The query of (centre of c, middle of slice k) under fault w against the in-memory result.
void expectQueryMatches(const TimeRunFixture& f, runtime::CellId c, int k, int w) {
  const runtime::CompiledSpec& spec = f.compiled.spec;
  std::vector<double> centre(static_cast<std::size_t>(f.table.lattice.dims()));
  f.table.lattice.centre(c, centre);
  const double t = 0.5 * (f.table.tLo(k) + f.table.tHi(k));
  const ProcessResult r =
      query(f, {"--at", degList(centre), "--t", std::to_string(t), "--fault", spec.faults[w].name});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json q = json::parse(r.out);
  const runtime::StId s = f.table.id(c, k);
  EXPECT_EQ(q["cell"], c);
  EXPECT_EQ(q["k"], k);
  EXPECT_EQ(q["status"], "inside");
  EXPECT_EQ(q["t_lo"].get<double>(), f.table.tLo(k));
  EXPECT_EQ(q["U"].get<double>(), runtime::sliceEnd(f.table, f.rec.U.last[s]));
  EXPECT_EQ(q["Lw"].get<double>(), runtime::sliceEnd(f.table, f.rec.lw_last[s]));
  EXPECT_EQ(q["worst_fault"], spec.faults[f.rec.worst[s]].name);
  const runtime::SliceRecursion& fr = f.rec.faults[w].rec;
  EXPECT_EQ(q["L"].get<double>(), runtime::sliceEnd(f.table, fr.last[s]));
  if (fr.last[s] < 0) {
    EXPECT_TRUE(q["violated"].get<bool>());
    EXPECT_TRUE(q["cells"].empty());
    return;
  }
  EXPECT_FALSE(q["violated"].get<bool>());
  const std::vector<runtime::StId> hops = runtime::followHops(f.table, fr, c, k);
  std::vector<runtime::CellId> cells;
  std::vector<int> slices;
  for (runtime::StId h : hops) {
    cells.push_back(f.table.cellOf(h));
    slices.push_back(f.table.sliceOf(h));
  }
  EXPECT_EQ(q["cells"].get<std::vector<runtime::CellId>>(), cells);
  EXPECT_EQ(q["slices"].get<std::vector<int>>(), slices);
  EXPECT_EQ(q["target"], cells.back());
  EXPECT_EQ(q["target_k"], slices.back());
  EXPECT_EQ(q["steps"], cells.size() - 1);
  EXPECT_EQ(q["q_deg"].size(), cells.size());
}

void queryRandomCells(const TimeRunFixture& f, uint32_t seed) {
  std::vector<runtime::StId> inside;
  for (runtime::StId s = 0; s < f.table.size(); ++s) {
    if (f.table.status[s] == runtime::CellStatus::kInside) inside.push_back(s);
  }
  ASSERT_FALSE(inside.empty());
  std::mt19937 rng(seed);
  const std::size_t faults = f.compiled.spec.faults.size();
  for (int i = 0; i < 25; ++i) {
    const runtime::StId s = inside[rng() % inside.size()];
    expectQueryMatches(f, f.table.cellOf(s), f.table.sliceOf(s), static_cast<int>(rng() % faults));
  }
}

TEST(TimeQuery, WindowSpecMatchesInMemoryPathsForRandomCells) {
  const auto f = runBoth("planar2r_time_window.lc");
  queryRandomCells(*f, 11);
  // A frozen joint stays at the --at value on every waypoint, never a cell centre.
  const ProcessResult r = query(*f, {"--at", "61,14", "--t", "0", "--fault", "frozen(1)"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json q = json::parse(r.out);
  EXPECT_EQ(q["frozen_joints"], json::array({1}));
  for (const json& p : q["q_deg"]) EXPECT_EQ(p[0].get<double>(), 61.0);
  EXPECT_EQ(q["L"].get<double>(), 0.3);  // a frozen shoulder in the zone: the zone closes at 0.3
}

TEST(TimeQuery, DeadlineSpecAnswersAStaticFaultThatUsesTime) {
  const auto f = runBoth("planar3r_deadline.lc");
  queryRandomCells(*f, 12);
  // A space-time cell the shelf (closing from t = 0.75) violates at once.
  const int shelf = 3;
  ASSERT_EQ(f->compiled.spec.faults[shelf].name, "shelf");
  bool found = false;
  for (runtime::StId s = 0; s < f->table.size() && !found; ++s) {
    if (f->table.status[s] != runtime::CellStatus::kInside ||
        f->rec.faults[shelf].rec.last[s] >= 0) {
      continue;
    }
    found = true;
    expectQueryMatches(*f, f->table.cellOf(s), f->table.sliceOf(s), shelf);
  }
  EXPECT_TRUE(found);
}

TEST(TimeQuery, RefusesBadTimesAndTheOtherMode) {
  const auto f = runBoth("planar2r_time_window.lc");
  struct Case {
    std::string t;
    int exit_code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"nan", 2, "--t: 'nan' is not a finite number"},
      {"inf", 2, "--t: 'inf' is not a finite number"},
      {"-0.1", 2, "--t: -0.1 is before t = 0 (times are in [0, T])"},
      {"soon", 2, "--t: 'soon' is not a number"},
      {"0.2,0.3", 2, "--t: '0.2,0.3' gives 2 values; give one time in [0, T]"},
      {"1.5", 1, "--t: 1.5 is after the horizon of this run: its 10 slices cover [0, 1]"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = query(*f, {"--at", "60,15", "--t=" + c.t, "--fault", "frozen(1)"});
    EXPECT_EQ(r.exit_code, c.exit_code) << c.t;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.t << ": " << r.err;
  }
  // At the horizon itself: the last slice.
  ProcessResult r = query(*f, {"--at", "60,15", "--t", "1", "--fault", "frozen(2)"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["k"], 9);
  // A time-extended file answers only at a time.
  r = query(*f, {"--at", "60,15", "--fault", "frozen(1)"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holds a time-extended run (format version 6): it answers at a time, so "
                       "give one (lcrun query ... --t T)"),
            std::string::npos)
      << r.err;
  // A space-time cell that is not inside: q2 = 105 deg breaks |q2| <= 95 (its cell, q2 in
  // [90, 120] deg, holds points on both sides: mixed).
  r = query(*f, {"--at", "0,105", "--t", "0.5", "--fault", "frozen(1)"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not applicable at cell"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", slice 5 (t in [0.5, 0.6]): the space-time cell is not inside"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(it is mixed); the nearest inside cell is "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" deg away) in that slice"), std::string::npos) << r.err;
  // Without --fault: the space-time cell's status as the file records it.
  r = query(*f, {"--at", "0,105", "--t", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["status"], "mixed");
  r = query(*f, {"--at", "60,15", "--t", "1"});  // inside: frozen(2) answered there above
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json inside = json::parse(r.out);
  EXPECT_EQ(inside["status"], "inside");
  EXPECT_TRUE(inside.contains("Lw") && inside.contains("worst_fault") && inside.contains("U"))
      << r.out;
  // A time-free file refuses --t.
  TempDir free_dir("time_query_free");
  const std::string free_out = free_dir.str() + "/out";
  r = runLcrun({"recover", std::string(LC_SOURCE_DIR) + "/specs/planar3r_faults.lc", "--out",
                free_out, "--threads", "2", "--quiet"},
               free_dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runLcrun({"query", free_out, "--at", "0,0,0", "--t", "0.5", "--fault", "frozen(1)"},
               free_dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holds a time-free run (format version 4): it has no time axis, query it "
                       "without --t"),
            std::string::npos)
      << r.err;
}

TEST(TimeQuery, RefusesDamagedTruncatedAndForeignTimeFiles) {
  const auto f = runBoth("planar2r_time_window.lc");
  const std::string bytes = readFile(f->out() + "/recovery.lcrec");
  const fs::path dir = f->dir->path() / "damaged";
  fs::create_directories(dir);
  const std::vector<std::string> at = {"--at", "60,15", "--t", "0.5", "--fault", "frozen(1)"};
  auto ask = [&](const fs::path& file) {
    std::vector<std::string> args = {"query", file.string()};
    args.insert(args.end(), at.begin(), at.end());
    return runLcrun(args, f->dir->path());
  };
  writeFile(dir / "short.lcrec", bytes.substr(0, bytes.size() / 2));
  ProcessResult r = ask(dir / "short.lcrec");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is truncated: expected " + std::to_string(bytes.size()) + " bytes"),
            std::string::npos)
      << r.err;
  std::string flipped = bytes;
  flipped[bytes.size() - 100] ^= 0x01;
  writeFile(dir / "flipped.lcrec", flipped);
  r = ask(dir / "flipped.lcrec");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("checksum mismatch: the file is corrupted"), std::string::npos) << r.err;
  // --spec of another spec: the hash differs.
  r = query(*f, {"--at", "60,15", "--t", "0.5", "--fault", "frozen(1)", "--spec",
                 std::string(LC_SOURCE_DIR) + "/specs/planar2r_time_window.lc", "--set", "n_t=5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("was written for another spec"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rerun lcrun run"), std::string::npos) << r.err;
  r = query(*f, {"--at", "60,15", "--t", "0.05", "--fault", "frozen(1)", "--spec",
                 std::string(LC_SOURCE_DIR) + "/specs/planar2r_time_window.lc"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace lc::testing
