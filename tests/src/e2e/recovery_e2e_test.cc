// End to end: `lcrun recover` on the Puma spec at n_d = 8 and `lcrun query` on its output,
// against the same pipeline run in memory (compile, decompose, computeRecovery): the stored
// file, cells.csv's recovery columns, results.json's fault list and every queried path agree
// with the in-memory result; damaged or foreign files and bad queries are refused clearly.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/cells/decompose.h"
#include "runtime/recovery/recovery.h"
#include "runtime/recovery/recovery_store.h"
#include "src/pipeline/pipeline_args.h"
#include "tests/src/e2e/lcrun_process.h"

namespace lc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::splitCsvLine;

constexpr double kRadToDeg = 180.0 / M_PI;
const char* kSpec = "specs/puma560.lc";

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CmdResult {
  int rc = -1;
  std::string out, err;
};

/// A scratch path of this test process: ctest runs each test as its own process, in parallel,
/// so shared names would race (one process's remove_all under another's run).
fs::path scratch(const std::string& name) {
  return fs::path(LC_BINARY_DIR) / "e2e" / ("recovery_" + std::to_string(::getpid())) / name;
}

/// Removes this process's scratch folder when the test binary exits.
struct ScratchCleanup {
  ~ScratchCleanup() {
    std::error_code ec;
    fs::remove_all(scratch("x").parent_path(), ec);
  }
} scratch_cleanup;

/// Runs lcrun with the arguments (shell-quoted by the caller) and captures both streams.
CmdResult lcrun(const std::string& args) {
  static int counter = 0;
  const fs::path base = scratch("cmd" + std::to_string(counter++));
  fs::create_directories(base.parent_path());
  const std::string cmd = lc::testing::lcrunPath() + " " + args + " > " + base.string() +
                          ".out 2> " + base.string() + ".err";
  CmdResult r;
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(base.string() + ".out");
  r.err = readFile(base.string() + ".err");
  return r;
}

double csvNumber(const std::string& field) {
  return field.empty() ? std::nan("") : std::strtod(field.c_str(), nullptr);
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// The pipeline once, in the lcrun process and in memory.
class RecoveryE2E : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratch("puma8"));
    fs::remove_all(*dir_);
    const CmdResult r =
        lcrun("recover " + std::string(LC_SOURCE_DIR) + "/" + kSpec +
              " --set n_d=8 --containment fast --threads 2 --quiet --out " + dir_->string());
    ASSERT_EQ(r.rc, 0) << r.err;
    lang::CompileOptions options;
    options.overrides.push_back({"n_d=8"});
    compiled_ = new lang::CompileResult(
        lang::compileSpecFile(std::string(LC_SOURCE_DIR) + "/" + kSpec, options));
    ASSERT_TRUE(compiled_->ok());
    cli::DecomposeRequest request;
    request.containment = runtime::ContainmentMode::kFast;
    const runtime::DecomposeOptions decompose_options =
        cli::decomposeOptions(compiled_->spec, request);
    runtime::RunControl control;
    control.threads = 2;
    table_ = new runtime::CellTable;
    runtime::DecomposeStats stats;
    ASSERT_TRUE(
        runtime::decompose(compiled_->spec, decompose_options, control, table_, &stats).ok());
    rec_ = new runtime::RecoveryResult;
    runtime::RecoveryOptions rec_options;
    rec_options.containment = decompose_options.containment;
    ASSERT_TRUE(
        runtime::computeRecovery(compiled_->spec, *table_, rec_options, control, rec_).ok());
    full_ = new std::vector<runtime::FaultRecovery>;
    for (const runtime::FaultMotions& f : rec_->faults) {
      full_->push_back(runtime::expandFault(table_->lattice, f));
    }
  }
  static void TearDownTestSuite() {
    delete full_;
    delete rec_;
    delete table_;
    delete compiled_;
    delete dir_;
  }
  const runtime::CompiledSpec& spec() const { return compiled_->spec; }
  std::string store() const { return (*dir_ / "recovery.lcrec").string(); }

  static fs::path* dir_;
  static lang::CompileResult* compiled_;
  static runtime::CellTable* table_;
  static runtime::RecoveryResult* rec_;
  static std::vector<runtime::FaultRecovery>* full_;  ///< rec_'s faults, a value per cell
};

fs::path* RecoveryE2E::dir_ = nullptr;
lang::CompileResult* RecoveryE2E::compiled_ = nullptr;
runtime::CellTable* RecoveryE2E::table_ = nullptr;
runtime::RecoveryResult* RecoveryE2E::rec_ = nullptr;
std::vector<runtime::FaultRecovery>* RecoveryE2E::full_ = nullptr;

TEST_F(RecoveryE2E, StoredFileMatchesTheInMemoryResult) {
  runtime::RecoveryStore s;
  const runtime::StageResult r = runtime::loadRecoveryStore(store(), &s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(s.spec_hash, spec().hash);
  ASSERT_EQ(s.faults.size(), 5u);
  for (int w = 0; w < 5; ++w) {
    EXPECT_EQ(s.faults[w].name, "frozen(" + std::to_string(w + 1) + ")");
    const runtime::FaultRecovery back = s.expand(w);
    EXPECT_EQ(back.next, (*full_)[w].next) << w;
    for (std::size_t c = 0; c < back.L.size(); ++c) {
      ASSERT_TRUE(same(back.L[c], (*full_)[w].L[c]) && same(back.L_lo[c], (*full_)[w].L_lo[c]));
    }
  }
}

TEST_F(RecoveryE2E, CellsCsvCarriesLwWorstFaultAndLPerFault) {
  std::istringstream in(readFile(*dir_ / "cells.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = splitCsvLine(line);
  auto col = [&](const std::string& name) {
    return static_cast<int>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const int id = col("id"), lw = col("Lw"), worst = col("worst_fault");
  ASSERT_LT(lw, static_cast<int>(header.size()));
  ASSERT_LT(worst, static_cast<int>(header.size()));
  std::vector<int> L(5);
  for (int w = 0; w < 5; ++w) {
    L[w] = col("L_frozen(" + std::to_string(w + 1) + ")");
    ASSERT_LT(L[w], static_cast<int>(header.size()));
  }
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    const auto c = static_cast<std::size_t>(std::stoul(f[id]));
    ASSERT_TRUE(same(csvNumber(f[lw]), rec_->Lw[c])) << line;
    const int wf = rec_->worst_fault[c];
    EXPECT_EQ(f[worst], wf < 0 ? "" : spec().faults[wf].name) << line;
    for (int w = 0; w < 5; ++w) ASSERT_TRUE(same(csvNumber(f[L[w]]), (*full_)[w].L[c])) << line;
    ++rows;
  }
  EXPECT_EQ(rows, table_->lattice.cellCount());
}

TEST_F(RecoveryE2E, ResultsJsonListsFaultsAndHistogram) {
  const json r = json::parse(readFile(*dir_ / "results.json"));
  ASSERT_EQ(r["faults"].size(), 5u);
  for (int w = 0; w < 5; ++w) {
    EXPECT_EQ(r["faults"][w]["name"], spec().faults[w].name);
    EXPECT_EQ(r["faults"][w]["kind"], "frozen");
    EXPECT_EQ(r["faults"][w]["joints"], json::array({w + 1}));
    EXPECT_EQ(r["faults"][w]["applicable"], (*full_)[w].applicable);
    EXPECT_EQ(r["faults"][w]["components"], (*full_)[w].components);
  }
  uint64_t with_lw = 0;
  for (double v : rec_->Lw) with_lw += std::isnan(v) ? 0 : 1;
  uint64_t sum = 0;
  for (const json& n : r["Lw_histogram"]["counts"]) sum += n.get<uint64_t>();
  EXPECT_EQ(sum, with_lw);
  EXPECT_EQ(r["Lw_histogram"]["cells"], with_lw);
}

TEST_F(RecoveryE2E, QueryMatchesInMemoryPathsForRandomCells) {
  std::mt19937 rng(42);
  std::vector<runtime::CellId> inside;
  for (runtime::CellId c = 0; c < table_->lattice.cellCount(); ++c) {
    if (table_->inside(c)) inside.push_back(c);
  }
  ASSERT_FALSE(inside.empty());
  std::vector<double> centre(5);
  for (int k = 0; k < 40; ++k) {
    const runtime::CellId c = inside[rng() % inside.size()];
    const int w = static_cast<int>(rng() % 5);
    table_->lattice.centre(c, centre);
    std::string at;
    for (double v : centre) at += (at.empty() ? "" : ",") + std::to_string(v * kRadToDeg);
    const CmdResult r = lcrun("query " + dir_->string() + " --at " + at + " --fault 'frozen(" +
                              std::to_string(w + 1) + ")'");
    ASSERT_EQ(r.rc, 0) << r.err;
    const json q = json::parse(r.out);
    EXPECT_EQ(q["cell"], c);
    std::vector<runtime::CellId> path{c};
    while ((*full_)[w].next[path.back()] >= 0) path.push_back((*full_)[w].next[path.back()]);
    EXPECT_EQ(q["cells"].get<std::vector<runtime::CellId>>(), path);
    EXPECT_EQ(q["target"], path.back());
    EXPECT_EQ(q["L"].get<double>(), (*full_)[w].L[c]);
    EXPECT_EQ(q["L_lo"].get<double>(), (*full_)[w].L_lo[c]);
    ASSERT_EQ(q["q_deg"].size(), path.size());
    table_->lattice.centre(path.back(), centre);
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR(q["q_deg"].back()[j].get<double>(), centre[j] * kRadToDeg, 1e-9);
  }
}

TEST_F(RecoveryE2E, QueryAcceptsTheFaultNameSpacedAsWritten) {
  const std::string at = " --at 0,0,0,0,0";
  const CmdResult a = lcrun("query " + dir_->string() + at + " --fault 'frozen(2)'");
  const CmdResult b = lcrun("query " + dir_->string() + at + " --fault 'frozen( 2 )'");
  ASSERT_EQ(a.rc, 0) << a.err;
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(b.out.find("\"fault\":\"frozen(2)\""), std::string::npos) << b.out;
  // One line by default; --pretty indents the same answer.
  EXPECT_EQ(std::count(a.out.begin(), a.out.end(), '\n'), 1) << a.out;
  const CmdResult pretty = lcrun("query " + dir_->string() + at + " --fault 'frozen(2)' --pretty");
  ASSERT_EQ(pretty.rc, 0) << pretty.err;
  EXPECT_GT(std::count(pretty.out.begin(), pretty.out.end(), '\n'), 10) << pretty.out;
  EXPECT_EQ(json::parse(pretty.out), json::parse(a.out));
}

TEST_F(RecoveryE2E, QueryWithoutAFaultGivesTheCellsStatus) {
  std::vector<double> centre(5);
  for (runtime::CellId c = 0; c < table_->lattice.cellCount(); c += 97) {
    if (!table_->inside(c)) continue;
    table_->lattice.centre(c, centre);
    std::string at;
    for (double v : centre) at += (at.empty() ? "" : ",") + std::to_string(v * kRadToDeg);
    const CmdResult r = lcrun("query " + dir_->string() + " --at " + at);
    ASSERT_EQ(r.rc, 0) << r.err;
    const json q = json::parse(r.out);
    EXPECT_EQ(q["cell"], c);
    EXPECT_EQ(q["status"], "inside");
    int worst = 0;  // eq. 8, the first fault on ties
    for (int w = 1; w < 5; ++w) {
      if ((*full_)[w].L[c] < (*full_)[worst].L[c]) worst = w;
    }
    EXPECT_EQ(q["Lw"].get<double>(), (*full_)[worst].L[c]);
    EXPECT_EQ(q["worst_fault"], "frozen(" + std::to_string(worst + 1) + ")");
    EXPECT_TRUE(q.contains("perf"));
  }
}

TEST_F(RecoveryE2E, QueryRefusesBadRequests) {
  CmdResult r = lcrun("query " + dir_->string() + " --at 0,0,0,0,0 --fault 'frozen(7)'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("unknown fault 'frozen(7)'; did you mean 'frozen(1)'?"), std::string::npos)
      << r.err;
  r = lcrun("query " + dir_->string() + " --at 170,0,0,0,0 --fault 'frozen(2)'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("lies in no cell"), std::string::npos) << r.err;
  r = lcrun("query " + dir_->string() + " --at 0,0 --fault 'frozen(2)'");
  EXPECT_EQ(r.rc, 2);
  // A cell that is not inside: no fault is applicable there. With a smaller d_max the far
  // cells have prox < 0 and fall outside FCT (same lattice).
  const fs::path small = scratch("puma8_dmax900");
  r = lcrun("recover " + std::string(LC_SOURCE_DIR) + "/" + kSpec +
            " --set n_d=8 --set d_max=900 --containment fast --threads 2 --quiet --out " +
            small.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream csv(readFile(small / "cells.csv"));
  std::string line;
  std::getline(csv, line);
  long out_cell = -1;
  while (out_cell < 0 && std::getline(csv, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    if (f[6] != "inside") out_cell = std::stol(f[0]);
  }
  ASSERT_GE(out_cell, 0) << "d_max = 900 leaves every cell inside";
  std::vector<double> centre(5);
  table_->lattice.centre(static_cast<runtime::CellId>(out_cell), centre);
  std::string at;
  for (double v : centre) at += (at.empty() ? "" : ",") + std::to_string(v * kRadToDeg);
  r = lcrun("query " + small.string() + " --at " + at + " --fault 'frozen(3)'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("fault 'frozen(3)' is not applicable at cell " + std::to_string(out_cell) +
                       ": the cell is not inside the task's feasible set (it is outside or "
                       "undecided: recovery.lcrec does not record which, cells.csv does); the "
                       "nearest inside cell is "),
            std::string::npos)
      << r.err;
  r = lcrun("query " + small.string() + " --at " + at);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json status = json::parse(r.out);
  EXPECT_EQ(status["status"], "not inside");
  EXPECT_NE(status["message"].get<std::string>().find("the nearest inside cell is "),
            std::string::npos)
      << r.out;
}

TEST_F(RecoveryE2E, QueryRefusesDamagedAndForeignFiles) {
  const std::string bytes = readFile(store());
  const fs::path dir = scratch("damaged");
  fs::create_directories(dir);
  const std::string file = (dir / "recovery.lcrec").string();
  auto query = [&] {
    return lcrun("query " + dir.string() + " --at 0,-90,90,0,0 --fault 'frozen(2)'");
  };
  std::ofstream(file, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  CmdResult r = query();
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("'" + file + "' is truncated: expected " + std::to_string(bytes.size()) +
                       " bytes, found " + std::to_string(bytes.size() / 2)),
            std::string::npos)
      << r.err;
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 1;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bad;
  r = query();
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("checksum mismatch: the file is corrupted"), std::string::npos) << r.err;
  fs::remove(file);
  r = query();
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("cannot read '" + file + "'"), std::string::npos) << r.err;
  r = lcrun("query " + dir_->string() + " --at 0,-90,90,0,0 --fault 'frozen(2)' --spec " +
            LC_SOURCE_DIR + "/" + kSpec + " --set n_d=10");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("was written for another spec"), std::string::npos) << r.err;
  r = lcrun("query " + dir_->string() + " --at 0,-90,90,0,0 --fault 'frozen(2)' --spec " +
            LC_SOURCE_DIR + "/" + kSpec + " --set n_d=8");
  EXPECT_EQ(r.err.find("another spec"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lc

namespace lc {
namespace {

/// specs/planar3r_reach.lc: links 1000, 800, 600 mm, goal (1200, 0) mm, d_max 3600 (every cell
/// inside, so each slice is one component), n_d = 12 (30 deg cells). L(c, frozen(j)) is the
/// best proximity over the configurations with q[j] in c's interval, worked out by hand:
/// - frozen(1): the elbow sits at E = 1000 (cos q1, sin q1) and the tip reaches the annulus
///   [200, 1400] mm around E; |G - E|^2 = 2440000 - 2400000 cos q1, so L = 1 iff the interval
///   meets |q1| <= acos(0.2) = 78.46 deg, else L = 1 - (|G - E(q*)| - 1400) / 3600 with q* the
///   interval end nearest 0;
/// - frozen(2): links 1-2 rigid, r2 = sqrt(1640000 + 1600000 cos q2), reach [|r2 - 600|,
///   r2 + 600]: L = 1 iff the interval meets |q2| <= acos(-0.8) = 143.13 deg, else
///   L = 1 - (600 - r2(q*)) / 3600;
/// - frozen(3): reach [|1000 - r3|, 1000 + r3] with r3 in [200, 1400] always holds 1200: L = 1.
double handL(int joint, int x) {
  const double lo = -180.0 + 30.0 * x, hi = lo + 30.0;
  const double q = (lo <= 0 && hi >= 0) ? 0 : std::min(std::abs(lo), std::abs(hi));
  const double c = std::cos(q * M_PI / 180.0);
  if (joint == 1) {
    if (c >= 0.2) return 1.0;
    return 1.0 - (std::sqrt(2440000.0 - 2400000.0 * c) - 1400.0) / 3600.0;
  }
  if (joint == 2) {
    if (c >= -0.8) return 1.0;
    return 1.0 - (600.0 - std::sqrt(1640000.0 + 1600000.0 * c)) / 3600.0;
  }
  return 1.0;
}

TEST(RecoveryE2EPlanar3R, FrozenJointLongevitiesByHand) {
  const fs::path out = scratch("planar3r");
  const CmdResult r = lcrun(
      std::string("recover ") + LC_SOURCE_DIR +
      "/specs/planar3r_reach.lc --containment fast --threads 2 --quiet --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream in(readFile(out / "cells.csv"));
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line,
            "id,x1,x2,x3,status,util_lo,util_hi,Lw,worst_fault,L_frozen(1),L_frozen(2),"
            "L_frozen(3),L_lo_frozen(1),L_lo_frozen(2),L_lo_frozen(3),deciding_literal");
  int rows = 0, not_one = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    ASSERT_EQ(f[4], "inside") << line;
    const int x[3] = {std::stoi(f[1]), std::stoi(f[2]), std::stoi(f[3])};
    double lw = 2;
    for (int j = 1; j <= 3; ++j) {
      const double expected = handL(j, x[j - 1]);
      // The optimiser's util_hi is within 1e-6 (goal_tol) of the true maximum.
      EXPECT_NEAR(csvNumber(f[8 + j]), expected, 1e-6) << "frozen(" << j << ") " << line;
      lw = std::min(lw, expected);
    }
    EXPECT_NEAR(csvNumber(f[7]), lw, 1e-6) << line;
    not_one += lw < 1 - 1e-6;
    ++rows;
  }
  EXPECT_EQ(rows, 12 * 12 * 12);
  // Lw < 1 exactly where q1's or q2's interval lies beyond the hand thresholds: x1 in
  // {0, 1, 2, 9, 10, 11} (6 of 12) or x2 in {0, 11} (2 of 12).
  EXPECT_EQ(not_one, 12 * 12 * 12 - 6 * 10 * 12);
}

}  // namespace
}  // namespace lc
