// lcrun under mpirun (issue 14, docs/scaling.md): every output byte-identical to the
// single-process run for 2 and 3 ranks (3 oversubscribed on a 2-core machine) with 1 and 2
// threads per rank; a rank killed mid-run ends the job with a non-zero exit and no output under
// its final name; a job killed at random moments resumes (with another rank count) to the
// single-process outputs; a bad spec is reported once.
//
// Built only with MPI (LC_TEST_MPI), and run against the Release lcrun only: scripts/test.sh
// points LC_TEST_LCRUN at the sanitizer build, which has no MPI. CI runs as root, so the runs
// set OpenMPI's OMPI_ALLOW_RUN_AS_ROOT variables.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"
#include "tests/src/e2e/output_compare.h"

namespace lc::testing {
namespace {

#ifdef LC_TEST_MPI

const std::string kSpecs = std::string(LC_SOURCE_DIR) + "/specs/";

/// Skips unless the lcrun under test is the Release build's (the one built with MPI).
#define SKIP_UNLESS_MPI_LCRUN()                                                    \
  do {                                                                             \
    if (testingAnotherLcrun()) {                                                   \
      GTEST_SKIP() << "LC_TEST_LCRUN is set: the MPI tests run the Release lcrun"; \
    }                                                                              \
  } while (0)

/// `mpirun -n ranks [--oversubscribe] --bind-to none lcrun args...` as argv.
std::vector<std::string> mpiArgv(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {LC_MPIEXEC, "-n", std::to_string(ranks), "--bind-to", "none"};
  if (ranks > 2) argv.push_back("--oversubscribe");
  argv.push_back(LCRUN_PATH);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

/// Starts argv (argv[0] a path) with stdout/stderr to files, in a process group of its own (a
/// failed test kills the whole job); returns the pid.
pid_t startArgv(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ::setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
  return startProgram(argv, out, err, {}, /*own_group=*/true);
}

/// Waits at most `seconds` for pid; kills its process group and fails if it is still running.
int waitWithin(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
    }
    if (std::chrono::steady_clock::now() > end) {
      ::kill(-pid, SIGKILL);
      waitExitCode(pid);
      ADD_FAILURE() << "the MPI job did not end within " << seconds << " s (a hang)";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

ProcessResult runArgv(const std::vector<std::string>& argv, const fs::path& scratch,
                      double seconds = 240) {
  ProcessResult r;
  r.exit_code =
      waitWithin(startArgv(argv, scratch / "mpi_out.txt", scratch / "mpi_err.txt"), seconds);
  r.out = readFile(scratch / "mpi_out.txt");
  r.err = readFile(scratch / "mpi_err.txt");
  return r;
}

/// The parent pid of process `pid` (from /proc/PID/stat), or -1.
pid_t parentOf(const std::string& pid) {
  const std::string stat = readFile(fs::path("/proc") / pid / "stat");
  const std::size_t close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return -1;
  std::istringstream rest(stat.substr(close + 1));
  std::string state;
  long ppid = -1;
  rest >> state >> ppid;
  return static_cast<pid_t>(ppid);
}

/// The lcrun processes of rank `rank` of the job `mpirun` started (its children: another test
/// may be running an MPI job beside this one), found by their OMPI_COMM_WORLD_RANK.
std::vector<pid_t> ranksPids(pid_t mpirun, int rank) {
  std::vector<pid_t> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (readFile(e.path() / "comm").rfind("lcrun", 0) != 0) continue;
    if (parentOf(name) != mpirun) continue;
    const std::string env = readFile(e.path() / "environ");
    const std::string want = std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank);
    for (std::size_t at = 0; at < env.size();) {
      const std::size_t next = env.find('\0', at);
      if (env.compare(at, (next == std::string::npos ? env.size() : next) - at, want) == 0) {
        pids.push_back(static_cast<pid_t>(std::stol(name)));
        break;
      }
      if (next == std::string::npos) break;
      at = next + 1;
    }
  }
  return pids;
}

struct Case {
  const char* name;
  std::vector<std::string> args;  // without --out
};

const std::vector<Case> kCases = {
    {"planar_faults", {kSpecs + "planar3r_faults.lc", "--export-cells"}},
    {"puma_run", {kSpecs + "puma560_reachable.lc", "--set", "n_d=8", "--export-cells"}},
    {"puma_static_fault", {kSpecs + "puma560_obstacle.lc", "--set", "n_d=6", "--export-cells"}},
    {"puma_decompose_fast",
     {"decompose", kSpecs + "puma560.lc", "--set", "n_d=8", "--containment", "fast"}},
    {"time_extended", {kSpecs + "puma560_moving_obstacle.lc", "--set", "n_d=6"}},
};

class MpiSameOutputs : public ::testing::TestWithParam<Case> {};

TEST_P(MpiSameOutputs, AnyRanksAndThreadsGiveTheSingleProcessBytes) {
  SKIP_UNLESS_MPI_LCRUN();
  const Case& c = GetParam();
  TempDir dir(std::string("mpi_") + c.name);
  std::vector<std::string> args = c.args;
  for (const char* a : {"--quiet", "--threads", "2", "--out"}) args.push_back(a);
  const ProcessResult single = runLcrun(
      [&] {
        auto a = args;
        a.push_back((dir.path() / "single").string());
        return a;
      }(),
      dir.path());
  ASSERT_EQ(single.exit_code, 0) << single.err;
  for (int ranks : {2, 3}) {
    for (const char* threads : {"1", "2"}) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks x " + threads + " threads");
      const fs::path out = dir.path() / ("r" + std::to_string(ranks) + "t" + threads);
      std::vector<std::string> a = args;
      a[a.size() - 2] = threads;  // --threads T --out
      a.push_back(out.string());
      const ProcessResult r = runArgv(mpiArgv(ranks, a), dir.path());
      ASSERT_EQ(r.exit_code, 0) << r.err;
      expectSameOutputs(dir.path() / "single", out);
      const nlohmann::json facts = nlohmann::json::parse(readFile(out / "results.json"))["run"];
      EXPECT_EQ(facts["ranks"], ranks);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Specs, MpiSameOutputs, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           return std::string(p.param.name);
                         });

const std::vector<std::string> kLongRun = {kSpecs + "puma560.lc", "--set", "n_d=12", "--quiet",
                                           "--export-cells"};
const std::vector<std::string> kLong = [] {
  std::vector<std::string> a = kLongRun;
  a.insert(a.end(), {"--threads", "1"});
  return a;
}();

/// `args` with its n_d=... replaced by n_d=`nd`.
std::vector<std::string> withNd(std::vector<std::string> args, int nd) {
  for (std::string& x : args) {
    if (x.rfind("n_d=", 0) == 0) x = "n_d=" + std::to_string(nd);
  }
  return args;
}

std::vector<std::string> withOut(std::vector<std::string> args, const fs::path& out,
                                 const std::vector<std::string>& more = {}) {
  args.push_back("--out");
  args.push_back(out.string());
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

/// Waits until rank `rank` of the job `mpirun` started is running (at most 30 s); its pid, or
/// -1.
pid_t waitForRank(pid_t mpirun, int rank) {
  for (int i = 0; i < 1500; ++i) {
    const std::vector<pid_t> p = ranksPids(mpirun, rank);
    if (p.size() == 1) return p[0];
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

TEST(Mpi, AKilledRankEndsTheJobWithoutOutputs) {
  SKIP_UNLESS_MPI_LCRUN();
  TempDir dir("mpi_kill_rank");
  const fs::path out = dir.path() / "out";
  // n_d = 18: about 15 s on 2 ranks, so the kill lands in the decomposition even on a busy
  // machine (rank 1 ends after recovery: a kill after that would change nothing).
  const pid_t job = startArgv(mpiArgv(2, withOut(withNd(kLong, 18), out)), dir.path() / "o.txt",
                              dir.path() / "e.txt");
  const pid_t worker = waitForRank(job, 1);
  ASSERT_GT(worker, 0) << "rank 1 never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ::kill(worker, SIGKILL);
  const int code = waitWithin(job, 60);
  const std::string err = readFile(dir.path() / "e.txt");
  EXPECT_NE(code, 0) << err;
  EXPECT_NE(err.find("rank 1"), std::string::npos) << err;
  for (const char* f : {"results.json", "cells.csv", "manifest.json", "recovery.lcrec"}) {
    EXPECT_FALSE(fs::exists(out / f)) << f << " written by a failed job";
  }
}

TEST(Mpi, AJobKilledAtRandomMomentsResumesWithAnyRanks) {
  SKIP_UNLESS_MPI_LCRUN();
  TempDir dir("mpi_resume");
  const fs::path ref = dir.path() / "ref";
  // n_d = 14: with issue 13's speed-up a whole n_d = 12 run took 0.8 s, and a kill drawn from
  // the job's start could land before the checkpoint existed (a resume then rightly refuses).
  // The moment is drawn from when checkpoint.id appears, so every kill hits a started checkpoint.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(runLcrun(withOut(withNd(kLongRun, 14), ref, {"--threads", "2"}), dir.path()).exit_code,
            0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<double> when(0.1 * seconds, 0.6 * seconds);
  uint64_t resumed = 0;
  // Killed under 2 ranks; resumed under 3, then under 1 (plain lcrun).
  const std::vector<int> resume_ranks = {3, 1};
  for (std::size_t round = 0; round < resume_ranks.size(); ++round) {
    const fs::path out = dir.path() / ("out" + std::to_string(round));
    const fs::path ck = dir.path() / ("ck" + std::to_string(round));
    const double delay = when(rng);
    SCOPED_TRACE("rank 0 killed after " + std::to_string(delay) + " s (a plain run takes " +
                 std::to_string(seconds) + " s); resumed with " +
                 std::to_string(resume_ranks[round]) + " ranks");
    const std::vector<std::string> args =
        withOut(withNd(kLong, 14), out, {"--checkpoint", ck.string()});
    const pid_t job = startArgv(mpiArgv(2, args), dir.path() / "o.txt", dir.path() / "e.txt");
    const pid_t root = waitForRank(job, 0);
    ASSERT_GT(root, 0);
    for (int i = 0; i < 3000 && !fs::exists(ck / "checkpoint.id"); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(fs::exists(ck / "checkpoint.id")) << "the job never started its checkpoint";
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(root, SIGKILL);
    EXPECT_NE(waitWithin(job, 60), -1);
    std::vector<std::string> again = args;
    again.push_back("--resume");
    const ProcessResult r = resume_ranks[round] == 1
                                ? runLcrun(again, dir.path())
                                : runArgv(mpiArgv(resume_ranks[round], again), dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expectSameOutputs(ref, out);
    resumed +=
        nlohmann::json::parse(readFile(out / "results.json"))["run"]["checkpoint"]["resumed_chunks"]
            .get<uint64_t>();
  }
  EXPECT_GT(resumed, 0u);
}

TEST(Mpi, ATimeLimitStopsTheJobWithItsCodeAndAResumeFinishesIt) {
  SKIP_UNLESS_MPI_LCRUN();
  TempDir dir("mpi_time_limit");
  const fs::path ref = dir.path() / "ref", out = dir.path() / "out", ck = dir.path() / "ck";
  // n_d = 14 (about 3 s on one thread per rank): with issue 13's speed-up n_d = 12 took about
  // 0.7 s on 2 ranks, too close to the limit below.
  ASSERT_EQ(runLcrun(withOut(withNd(kLongRun, 14), ref, {"--threads", "2"}), dir.path()).exit_code,
            0);
  const std::vector<std::string> args =
      withOut(withNd(kLong, 14), out, {"--checkpoint", ck.string()});
  std::vector<std::string> limited = args;
  limited.insert(limited.end(), {"--time-limit", "0.6"});
  const ProcessResult stopped = runArgv(mpiArgv(2, limited), dir.path());
  EXPECT_EQ(stopped.exit_code, 124) << stopped.err;
  EXPECT_NE(stopped.err.find("time limit reached during"), std::string::npos) << stopped.err;
  EXPECT_FALSE(fs::exists(out / "results.json"));
  std::vector<std::string> again = args;
  again.push_back("--resume");
  const ProcessResult r = runArgv(mpiArgv(2, again), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectSameOutputs(ref, out);
}

TEST(Mpi, ABadSpecIsReportedOnce) {
  SKIP_UNLESS_MPI_LCRUN();
  TempDir dir("mpi_bad_spec");
  const fs::path spec = dir.path() / "bad.lc";
  writeFile(spec, "task { q[1] <= }\n");
  const ProcessResult r =
      runArgv(mpiArgv(3, {spec.string(), "--out", (dir.path() / "o").string()}), dir.path());
  EXPECT_NE(r.exit_code, 0);
  const std::string diag = "error: expected expression";
  const std::size_t first = r.err.find(diag);
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(diag, first + 1), std::string::npos) << "reported more than once:\n"
                                                            << r.err;
}

TEST(Mpi, AWrongCheckpointIsRefusedWithItsReason) {
  SKIP_UNLESS_MPI_LCRUN();
  TempDir dir("mpi_wrong_checkpoint");
  const fs::path ck = dir.path() / "ck";
  const std::vector<std::string> base = {"decompose", kSpecs + "puma560.lc", "--quiet",
                                         "--checkpoint", ck.string()};
  ASSERT_EQ(runArgv(mpiArgv(2, withOut(base, dir.path() / "a", {"--set", "n_d=6"})), dir.path())
                .exit_code,
            0);
  const ProcessResult r = runArgv(
      mpiArgv(2, withOut(base, dir.path() / "b", {"--set", "n_d=7", "--resume"})), dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is of another set of params"), std::string::npos) << r.err;
}

#else

TEST(Mpi, NotBuilt) {
  GTEST_SKIP() << "lcrun was built without MPI (LC_MPI=OFF or no libopenmpi-dev)";
}

#endif

}  // namespace
}  // namespace lc::testing
