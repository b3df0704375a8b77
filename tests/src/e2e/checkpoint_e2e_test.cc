// Checkpoints and --resume (issue 14, docs/scaling.md), one process: a run killed at random
// moments (SIGKILL: nothing runs after it; --time-limit: the clean stop) and resumed with the
// same command plus --resume ends with the outputs of an uninterrupted run, byte for byte
// (results.json without its "run" measurements); a checkpoint of another spec, other params
// or another lcrun version is refused, naming which. The random delays are printed (the
// SCOPED_TRACE) so that a failure can be replayed.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "runtime/exec/bytes.h"
#include "runtime/exec/checkpoint.h"
#include "tests/src/e2e/lcrun_process.h"
#include "tests/src/e2e/output_compare.h"

namespace lc::testing {
namespace {

const std::string kPuma = std::string(LC_SOURCE_DIR) + "/specs/puma560.lc";
const std::string kReachable = std::string(LC_SOURCE_DIR) + "/specs/puma560_reachable.lc";
const std::string kMovingObstacle =
    std::string(LC_SOURCE_DIR) + "/specs/puma560_moving_obstacle.lc";

std::vector<std::string> plus(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

nlohmann::json runFacts(const fs::path& out) {
  return nlohmann::json::parse(readFile(out / "results.json"))["run"];
}

/// The reference run (no checkpoint), timed; then `rounds` runs with --checkpoint killed by
/// SIGKILL at a random moment, each resumed (killed again while it resumes, on odd rounds,
/// then resumed to the end) and compared with the reference.
void killAndResume(const std::string& tag, const std::vector<std::string>& args, int rounds) {
  if (testingAnotherLcrun()) rounds = std::min(rounds, 1);  // the sanitizer build: one round
  TempDir dir(tag);
  const fs::path ref = dir.path() / "ref";
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessResult full = runLcrun(plus(args, {"--out", ref.string()}), dir.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(full.exit_code, 0) << full.err;
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<double> when(0.3 * seconds, 0.9 * seconds);
  uint64_t resumed = 0;
  for (int round = 0; round < rounds; ++round) {
    const fs::path out = dir.path() / ("run" + std::to_string(round));
    const fs::path ck = dir.path() / ("ck" + std::to_string(round));
    const std::vector<std::string> with_ck =
        plus(args, {"--out", out.string(), "--checkpoint", ck.string()});
    const int kills = round % 2 == 0 ? 1 : 2;
    for (int k = 0; k < kills; ++k) {
      const double delay = when(rng);
      SCOPED_TRACE("SIGKILL " + std::to_string(k) + " after " + std::to_string(delay) + " s of a " +
                   std::to_string(seconds) + " s run");
      const pid_t pid = startLcrun(k == 0 ? with_ck : plus(with_ck, {"--resume"}),
                                   dir.path() / "o.txt", dir.path() / "e.txt");
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      ::kill(pid, SIGKILL);
      const int code = waitExitCode(pid);
      EXPECT_TRUE(code == 128 + SIGKILL || code == 0) << code << readFile(dir.path() / "e.txt");
    }
    const ProcessResult r = runLcrun(plus(with_ck, {"--resume"}), dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expectSameOutputs(ref, out);
    const nlohmann::json facts = runFacts(out);
    ASSERT_TRUE(facts.contains("checkpoint")) << facts.dump();
    resumed += facts["checkpoint"]["resumed_chunks"].get<uint64_t>();
  }
  // Resumes that found nothing to resume would check only the outputs of fresh runs.
  EXPECT_GT(resumed, 0u);
}

const std::vector<std::string> kDecompose = {"decompose", kPuma,       "--set", "n_d=11",
                                             "--quiet",   "--threads", "2"};
const std::vector<std::string> kRun = {kReachable,  "--set", "n_d=11",        "--quiet",
                                       "--threads", "2",     "--export-cells"};

TEST(Checkpoint, DecomposeKilledAndResumed) { killAndResume("ck_decompose", kDecompose, 2); }
TEST(Checkpoint, RunKilledAndResumed) { killAndResume("ck_run", kRun, 2); }

TEST(Checkpoint, TimeExtendedRunKilledAndResumed) {
  killAndResume("ck_time", {kMovingObstacle, "--set", "n_d=8", "--quiet", "--threads", "2"}, 2);
}

TEST(Checkpoint, TimeLimitThenResumeGivesTheSameOutputs) {
  TempDir dir("ck_time_limit");
  const fs::path ref = dir.path() / "ref", out = dir.path() / "out", ck = dir.path() / "ck";
  // n_d = 14: long enough for the limit below (1.2 s in a Release build; n_d = 11 took 0.4 s
  // after issue 13's speed-up, so a 0.4 s limit could miss it). Under the sanitizers n_d = 11
  // is still several times the 1.5 s limit.
  std::vector<std::string> run = kRun;
  for (std::string& a : run) {
    if (a.rfind("n_d=", 0) == 0 && !testingAnotherLcrun()) a = "n_d=14";
  }
  ASSERT_EQ(runLcrun(plus(run, {"--out", ref.string()}), dir.path()).exit_code, 0);
  const std::vector<std::string> args =
      plus(run, {"--out", out.string(), "--checkpoint", ck.string()});
  // Stopped inside the decomposition (the run takes ~1.2 s, several times that under the
  // sanitizers), late enough that some chunks are in the checkpoint.
  const std::string limit = testingAnotherLcrun() ? "1.5" : "0.4";
  const ProcessResult stopped = runLcrun(plus(args, {"--time-limit", limit}), dir.path());
  ASSERT_EQ(stopped.exit_code, 124) << stopped.err;
  EXPECT_FALSE(fs::exists(out / "results.json"));
  const ProcessResult r = runLcrun(plus(args, {"--resume"}), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectSameOutputs(ref, out);
  EXPECT_GT(runFacts(out)["checkpoint"]["resumed_chunks"].get<uint64_t>(), 0u);
  // A finished checkpoint resumes at once to the same outputs.
  const fs::path again = dir.path() / "again";
  const ProcessResult r2 = runLcrun(
      plus(run, {"--out", again.string(), "--checkpoint", ck.string(), "--resume"}), dir.path());
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  expectSameOutputs(ref, again);
  const nlohmann::json facts = runFacts(again)["checkpoint"];
  EXPECT_EQ(facts["resumed_chunks"], facts["chunks"]);
}

/// A checkpoint made by `lcrun decompose kPuma --set n_d=6` in dir/ck.
fs::path makeCheckpoint(const TempDir& dir) {
  const fs::path ck = dir.path() / "ck";
  const ProcessResult r = runLcrun({"decompose", kPuma, "--set", "n_d=6", "--quiet", "--out",
                                    (dir.path() / "first").string(), "--checkpoint", ck.string()},
                                   dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return ck;
}

ProcessResult resume(const TempDir& dir, const fs::path& ck, const std::string& spec,
                     const std::string& nd) {
  return runLcrun({"decompose", spec, "--set", nd, "--quiet", "--out",
                   (dir.path() / "second").string(), "--checkpoint", ck.string(), "--resume"},
                  dir.path());
}

TEST(Checkpoint, OtherParamsAreRefused) {
  TempDir dir("ck_other_params");
  const fs::path ck = makeCheckpoint(dir);
  const ProcessResult r = resume(dir, ck, kPuma, "n_d=7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is of another set of params"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("n_d=6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("n_d=7"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "second"));
}

TEST(Checkpoint, OtherSpecIsRefused) {
  TempDir dir("ck_other_spec");
  const fs::path ck = makeCheckpoint(dir);
  // The same spec file name with one more comment: another spec (its digest differs).
  const fs::path copy = dir.path() / "puma560.lc";
  writeFile(copy, readFile(kPuma) + "\n# edited\n");
  fs::copy(std::string(LC_SOURCE_DIR) + "/specs/robots", dir.path() / "robots",
           fs::copy_options::recursive);
  const ProcessResult r = resume(dir, ck, copy.string(), "n_d=6");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is of another spec"), std::string::npos) << r.err;
}

TEST(Checkpoint, OtherVersionIsRefused) {
  TempDir dir("ck_other_version");
  const fs::path ck = dir.path() / "ck";
  std::unique_ptr<runtime::Checkpoint> c;
  ASSERT_TRUE(runtime::Checkpoint::open(ck.string(),
                                        {"lcrun 0.0.1 (commit 000000000000)", "x", "y"}, false, &c)
                  .ok());
  c.reset();
  const ProcessResult r = resume(dir, ck, kPuma, "n_d=6");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is of another lcrun version: it was written for\n  lcrun 0.0.1"),
            std::string::npos)
      << r.err;
}

TEST(Checkpoint, AnExistingCheckpointIsNotOverwritten) {
  TempDir dir("ck_exists");
  const fs::path ck = makeCheckpoint(dir);
  const ProcessResult r = runLcrun({"decompose", kPuma, "--set", "n_d=6", "--quiet", "--out",
                                    (dir.path() / "second").string(), "--checkpoint", ck.string()},
                                   dir.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("already holds a checkpoint: add --resume"), std::string::npos) << r.err;
}

TEST(Checkpoint, AForgedTallyBehindAGoodChecksumIsRefused) {
  TempDir dir("ck_forged_tally");
  const fs::path ck = makeCheckpoint(dir);
  std::string log = readFile(ck / "pass-0.log");
  runtime::ByteReader h(log, 8);  // after the magic: format, pass name, items, chunk, checksum
  h.get<uint32_t>();
  h.getString(1 << 20);
  const uint64_t items = h.get<uint64_t>(), chunk = h.get<uint64_t>();
  h.get<uint64_t>();
  ASSERT_TRUE(h.ok());
  const std::size_t record = h.pos();
  runtime::ByteReader r(log, record);
  const uint64_t c = r.get<uint64_t>(), len = r.get<uint64_t>();
  ASSERT_TRUE(r.ok());
  const std::size_t body = r.pos();
  // The record's cells' verdicts (one byte each) and deciding literals (two bytes each: a
  // decompose writes cells.csv), then the tally: inside, outside, mixed, unknown.
  const uint64_t cells = std::min(chunk, items - c * chunk);
  const uint64_t forged = uint64_t{1} << 63;
  std::memcpy(log.data() + body + 3 * cells, &forged, 8);
  const uint64_t sum = runtime::fnv1a64(std::string_view(log).substr(record, 16 + len));
  std::memcpy(log.data() + body + len, &sum, 8);
  writeFile(ck / "pass-0.log", log);
  const ProcessResult res = resume(dir, ck, kPuma, "n_d=6");
  EXPECT_EQ(res.exit_code, 1) << res.err;
  EXPECT_NE(res.err.find("chunk " + std::to_string(c) +
                         " read from the checkpoint (or received from another process) is "
                         "damaged"),
            std::string::npos)
      << res.err;
  EXPECT_FALSE(fs::exists(dir.path() / "second"));
}

TEST(Checkpoint, ASecondWriterIsRefused) {
  TempDir dir("ck_second_writer");
  const fs::path ck = dir.path() / "ck";
  // The first run holds the checkpoint open through its write phase, paused 1.5 s a file.
  ::setenv("LCRUN_TEST_WRITE_PAUSE_MS", "1500", 1);
  const pid_t first = startLcrun({"decompose", kPuma, "--set", "n_d=6", "--quiet", "--out",
                                  (dir.path() / "first").string(), "--checkpoint", ck.string()},
                                 dir.path() / "o.txt", dir.path() / "e.txt");
  ::unsetenv("LCRUN_TEST_WRITE_PAUSE_MS");
  for (int i = 0; i < 200 && !fs::exists(ck / "checkpoint.id"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const ProcessResult second = resume(dir, ck, kPuma, "n_d=6");
  EXPECT_EQ(waitExitCode(first), 0) << readFile(dir.path() / "e.txt");
  EXPECT_NE(second.exit_code, 0);
  EXPECT_NE(
      second.err.find("checkpoint '" + ck.string() + "' is in use: another lcrun is writing it"),
      std::string::npos)
      << second.err;
  EXPECT_FALSE(fs::exists(dir.path() / "second"));
  // Once the first is done, the lock is free.
  EXPECT_EQ(resume(dir, ck, kPuma, "n_d=6").exit_code, 0);
}

TEST(Checkpoint, ResumeNeedsACheckpoint) {
  TempDir dir("ck_resume_without");
  const ProcessResult none = runLcrun({"decompose", kPuma, "--set", "n_d=6", "--quiet", "--out",
                                       (dir.path() / "o").string(), "--resume"},
                                      dir.path());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--resume needs --checkpoint DIR"), std::string::npos) << none.err;
  const ProcessResult empty = resume(dir, dir.path() / "empty", kPuma, "n_d=6");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("holds no checkpoint"), std::string::npos) << empty.err;
}

}  // namespace
}  // namespace lc::testing
