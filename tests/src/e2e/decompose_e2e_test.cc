// End-to-end `lcrun decompose` (issue 3 CLI contract) and the decomposition of compiled specs
// against dense sampling: hand counts of the planar specs, byte-identical cells.csv for 1 and
// 2 threads, the memory guard, and interrupted runs that leave nothing behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/cells/decompose.h"
#include "runtime/eval/tape_eval.h"
#include "src/report/cells_csv.h"
#include "tests/src/e2e/lcrun_process.h"

namespace {

namespace fs = std::filesystem;

std::string tempDir(const std::string& name) {
  const fs::path p = fs::path(LC_BINARY_DIR) / "e2e_decompose" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

std::string spec(const std::string& name) { return std::string(LC_SOURCE_DIR) + "/specs/" + name; }

/// Runs lcrun with the arguments; returns its exit status, stderr in *err.
int lcrun(const std::string& args, std::string* err = nullptr, const std::string& prefix = "") {
  // One file per call: ctest runs this binary's cases in parallel processes, and a shared
  // file let one case read another's stderr (an ASan run failed MemoryGuardRefusesWithFigures
  // with an empty message).
  static int calls = 0;
  const std::string log =
      fs::path(LC_BINARY_DIR) / "e2e_decompose" /
      ("stderr_" + std::to_string(::getpid()) + "_" + std::to_string(++calls) + ".txt");
  fs::create_directories(fs::path(log).parent_path());
  const std::string cmd = prefix + lc::testing::lcrunPath() + " " + args + " >/dev/null 2>" + log;
  const int rc = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, int> statusCounts(const std::string& csv, std::string* header) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, *header);
  std::map<std::string, int> counts;
  std::size_t status_col = 0;
  for (std::size_t pos = 0, col = 0; pos != std::string::npos; ++col) {
    const std::size_t next = header->find(',', pos);
    if (header->substr(pos, next == std::string::npos ? next : next - pos) == "status")
      status_col = col;
    pos = next == std::string::npos ? next : next + 1;
  }
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    if (line.back() == ',') f.push_back("");
    counts[f.at(status_col)]++;  // id,x1,...,xn,status,...
  }
  return counts;
}

// specs/planar2r_reach.lc: inside iff the q2 interval lies in [-94.997, 94.997] deg (see the
// spec's header): 72, 288 and 648 inside cells at n_d = 12, 24, 36.
TEST(DecomposeE2e, PlanarReachHandCount) {
  const std::pair<int, int> cases[] = {{12, 72}, {24, 288}, {36, 648}};
  for (auto [n_d, inside] : cases) {
    for (const char* mode : {"fast", "certified"}) {
      const std::string out = tempDir("reach_" + std::to_string(n_d) + mode);
      std::string err;
      ASSERT_EQ(lcrun("decompose " + spec("planar2r_reach.lc") + " --set n_d=" +
                          std::to_string(n_d) + " --containment " + mode + " --quiet --out " + out,
                      &err),
                0)
          << err;
      std::string header;
      auto counts = statusCounts(readFile(out + "/cells.csv"), &header);
      EXPECT_EQ(header, "id,x1,x2,status,util_lo,util_hi,deciding_literal");
      EXPECT_EQ(counts["inside"], inside) << n_d << " " << mode;
      EXPECT_EQ(counts["unknown"], 0) << n_d << " " << mode;
      const auto j = nlohmann::json::parse(readFile(out + "/results.json"));
      EXPECT_EQ(j["cells"]["in_limits"], n_d * n_d);
      EXPECT_EQ(j["cells"]["inside"], inside);
      EXPECT_EQ(j["containment"]["mode"], mode);
      EXPECT_EQ(j["lattice"][1]["lo_deg"], -180.0);
      EXPECT_EQ(j["lattice"][1]["count"], n_d);
    }
  }
}

// specs/planar2r_halfplanes.lc: q1 <= -45 deg or q2 >= 50 deg: 80 inside cells at n_d = 12.
TEST(DecomposeE2e, HalfPlaneDisjunctionHandCount) {
  const std::string out = tempDir("halfplanes");
  std::string err;
  ASSERT_EQ(lcrun("decompose " + spec("planar2r_halfplanes.lc") + " --quiet --out " + out, &err), 0)
      << err;
  std::string header;
  auto counts = statusCounts(readFile(out + "/cells.csv"), &header);
  EXPECT_EQ(counts["inside"], 80);
  // Of the 64 others, the 15 that either line crosses (q1 cell [-60, -30] deg below q2 = 30 deg,
  // q2 cell [30, 60] deg right of q1 = -60 deg, and their common cell) are mixed; no point of
  // the 7 x 7 beyond both lines holds the task: outside.
  EXPECT_EQ(counts["mixed"], 15);
  EXPECT_EQ(counts["outside"], 49);
  EXPECT_EQ(counts["unknown"], 0);
}

TEST(DecomposeE2e, ByteIdenticalForOneAndTwoThreads) {
  for (const char* mode : {"fast", "certified"}) {
    const std::string a = tempDir(std::string("threads1") + mode);
    const std::string b = tempDir(std::string("threads2") + mode);
    const std::string common =
        "decompose " + spec("puma560_obstacle.lc") + " --set n_d=8 --quiet --containment " + mode;
    std::string err;
    ASSERT_EQ(lcrun(common + " --threads 1 --out " + a, &err), 0) << err;
    ASSERT_EQ(lcrun(common + " --threads 2 --out " + b, &err), 0) << err;
    const std::string csv_a = readFile(a + "/cells.csv");
    EXPECT_GT(csv_a.size(), 1000u);
    EXPECT_TRUE(csv_a == readFile(b + "/cells.csv")) << mode;
    std::string header;
    auto counts = statusCounts(csv_a, &header);
    EXPECT_GT(counts["inside"], 0);
    EXPECT_GT(counts["outside"] + counts["mixed"], 0);  // the obstacle removes a visible share
  }
}

TEST(DecomposeE2e, MemoryGuardRefusesWithFigures) {
  const std::string out = tempDir("guard");
  std::string err;
  EXPECT_EQ(
      lcrun("decompose " + spec("puma560.lc") + " --set n_d=50 --max-memory 512M --out " + out,
            &err),
      1);
  EXPECT_NE(err.find("cells"), std::string::npos) << err;
  EXPECT_NE(err.find("512 MiB"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(lcrun("decompose " + spec("puma560.lc") + " --max-memory lots --out " + out, &err), 2);
  EXPECT_NE(err.find("lots"), std::string::npos) << err;
}

TEST(DecomposeE2e, InterruptedRunWritesNothing) {
  const std::string out = tempDir("interrupted");
  std::string err;
  EXPECT_EQ(
      lcrun("decompose " + spec("puma560_obstacle.lc") + " --time-limit 0.2 --quiet --out " + out,
            &err),
      124);
  EXPECT_NE(err.find("time limit"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out + "/cells.csv"));
  // Ctrl-C (SIGINT) half a second in: exit 130, no output, no temporaries.
  // (Under heavy load the signal may arrive before the handler is installed: the process
  // then dies of SIGINT, which is also a clean stop with no output.)
  const int rc = lcrun("decompose " + spec("puma560_obstacle.lc") + " --quiet --out " + out, &err,
                       "timeout --preserve-status -s INT 1.5 ");
  EXPECT_TRUE(rc == 130 || rc == -1) << rc << " " << err;
  EXPECT_FALSE(fs::exists(out + "/cells.csv"));
  EXPECT_FALSE(fs::exists(out + "/results.json"));
}

/// `spec_name` compiled at `n_d` and decomposed in-process (default options, 2 threads).
struct Decomposed {
  lc::lang::CompileResult compiled;
  lc::runtime::CellTable table;
  lc::runtime::DecomposeStats stats;
};
void decomposeSpec(const std::string& spec_name, int n_d, Decomposed* d) {
  lc::lang::CompileOptions copt;
  copt.overrides.push_back({"n_d=" + std::to_string(n_d)});
  d->compiled = lc::lang::compileSpecFile(spec(spec_name), copt);
  ASSERT_TRUE(d->compiled.ok());
  lc::runtime::RunControl control;
  control.threads = 2;
  ASSERT_TRUE(lc::runtime::decompose(d->compiled.spec, lc::runtime::DecomposeOptions{}, control,
                                     &d->table, &d->stats)
                  .ok());
}

/// A fixed-seed uniform [0, 1) sequence (64-bit LCG).
struct Uniform {
  uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  }
};

/// Sample k of a cell into q: its corners first (k < 32; bit j of k picks joint j's side, for
/// up to 5 joints), then uniform points.
void samplePoint(std::span<const lc::runtime::Interval> box, int k, Uniform& uniform,
                 std::vector<double>& q) {
  for (std::size_t j = 0; j < q.size(); ++j) {
    const double u = k < 32 ? ((k >> (j % 5)) & 1) : uniform();
    q[j] = box[j].lo + u * box[j].width();
  }
}

// In-process on the compiled Puma obstacle spec: every sampled point of an inside cell satisfies
// the task (certified: phi <= 0 exactly at every sample), and util_lo / util_hi bracket every
// sampled utility within 1e-9.
TEST(DecomposeE2e, PumaObstacleInsideCellsHoldAtSamples) {
  Decomposed d;
  ASSERT_NO_FATAL_FAILURE(decomposeSpec("puma560_obstacle.lc", 6, &d));
  const lc::runtime::CompiledSpec& s = d.compiled.spec;
  const lc::runtime::CellTable& table = d.table;
  ASSERT_GT(d.stats.inside, 0u);
  ASSERT_GT(d.stats.outside + d.stats.mixed, 0u);
  lc::runtime::ValueEvaluator value(s.tape);
  std::vector<double> out(s.tape.outputs.size()), q(s.joints.size());
  std::vector<lc::runtime::Interval> box(s.joints.size());
  Uniform uniform{12345};
  for (lc::runtime::CellId c = 0; c < table.lattice.cellCount(); ++c) {
    if (!table.inside(c)) continue;
    table.lattice.box(c, box);
    for (int k = 0; k < 64; ++k) {
      samplePoint(box, k, uniform, q);
      value.eval(q, out);
      EXPECT_LE(out[s.phi_output], 0.0) << "cell " << c;
      EXPECT_GE(out[s.util_output], table.util_lo[c] - 1e-9) << "cell " << c;
      EXPECT_LE(out[s.util_output], table.util_hi[c] + 1e-9) << "cell " << c;
    }
  }
}

// The certified engine of issue 13 (certificate before the minimum's search, bisection for the
// minimum only, incremental halves, lattice-vertex cache, batched samples) on the Puma 560 task
// itself at n_d = 12 (26,880 cells, 30 deg): every inside cell's util_lo lies below every
// sampled utility (it is a proven lower bound, so no sample may fall under it beyond rounding)
// and the task holds at every sample; 400 cells, 256 samples each (all 32 corners, then uniform).
TEST(DecomposeE2e, PumaUtilLoIsBelowEverySample) {
  Decomposed d;
  ASSERT_NO_FATAL_FAILURE(decomposeSpec("puma560.lc", 12, &d));
  const lc::runtime::CompiledSpec& s = d.compiled.spec;
  const lc::runtime::CellTable& table = d.table;
  ASSERT_GT(d.stats.inside, 1000u);
  lc::runtime::ValueEvaluator value(s.tape);
  std::vector<double> out(s.tape.outputs.size()), q(s.joints.size());
  std::vector<lc::runtime::Interval> box(s.joints.size());
  Uniform uniform{777};
  const uint64_t cells = table.lattice.cellCount64();
  int checked = 0;
  for (int pick = 0; pick < 400; ++pick) {
    const auto c = static_cast<lc::runtime::CellId>(uniform() * static_cast<double>(cells));
    if (!table.inside(c)) continue;
    ++checked;
    table.lattice.box(c, box);
    double lowest = INFINITY;
    for (int k = 0; k < 256; ++k) {
      samplePoint(box, k, uniform, q);
      value.eval(q, out);
      ASSERT_LE(out[s.phi_output], 0.0) << "cell " << c;
      lowest = std::min(lowest, out[s.util_output]);
    }
    ASSERT_LE(table.util_lo[c], lowest + 1e-12) << "cell " << c;
    ASSERT_LE(table.util_lo[c], table.util_hi[c]) << "cell " << c;
  }
  EXPECT_GT(checked, 300);
}

}  // namespace
