// The checkpoint (runtime/exec/checkpoint.h) and the shared chunk loop over it
// (runSharedChunks with a LocalExchange): records read back whole, a torn tail dropped, other
// passes and bad records refused, and a pass resumed from any set of finished chunks decoding
// to the state of a pass computed in one go.
#include "runtime/exec/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "runtime/exec/bytes.h"
#include "runtime/exec/parallel_chunks.h"

namespace lc::runtime {
namespace {

namespace fs = std::filesystem;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(LC_BINARY_DIR) / "test_tmp" /
           ("checkpoint_unit_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_.parent_path());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::unique_ptr<Checkpoint> open(bool resume, const CheckpointIdentity& id = {"v", "s", "p"}) {
    std::unique_ptr<Checkpoint> c;
    const StageResult r = Checkpoint::open(dir_.string(), id, resume, &c);
    EXPECT_TRUE(r.ok()) << r.message;
    return c;
  }
  /// A new checkpoint whose first pass (kShape) logs `records`, in order; closed on return.
  void writeLog(const std::vector<std::pair<uint64_t, std::string>>& records);
  fs::path dir_;
};

const PassShape kShape{"pass", 100, 10};

void CheckpointTest::writeLog(const std::vector<std::pair<uint64_t, std::string>>& records) {
  auto c = open(false);
  EncodedChunks none;
  ASSERT_TRUE(c->beginPass(kShape, &none).ok());
  EXPECT_TRUE(none.empty());
  for (const auto& [chunk, bytes] : records) {
    std::string error;
    ASSERT_TRUE(c->append(chunk, bytes, &error)) << error;
  }
}

TEST_F(CheckpointTest, RecordsAreReadBackAfterAResume) {
  // Chunk 7 logged twice: read once.
  ASSERT_NO_FATAL_FAILURE(writeLog({{7, "seven"}, {2, ""}, {7, "seven"}}));
  auto c = open(true);
  EncodedChunks got;
  ASSERT_TRUE(c->beginPass(kShape, &got).ok());
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, 2u);
  EXPECT_EQ(got[0].second, "");
  EXPECT_EQ(got[1].first, 7u);
  EXPECT_EQ(got[1].second, "seven");
  EXPECT_EQ(c->resumedChunks(), 2u);
  EXPECT_EQ(c->chunks(), 10u);
}

TEST_F(CheckpointTest, ATornTailIsDroppedAndAppendingGoesOnAfterTheWholeRecords) {
  ASSERT_NO_FATAL_FAILURE(writeLog({{1, "one"}, {3, "three"}}));
  const fs::path log = dir_ / "pass-0.log";
  const auto size = fs::file_size(log);
  // Every cut inside the last record loses that record only.
  for (uintmax_t cut = size - 1; cut > size - 3 * 8 - 5; cut -= 3) {
    fs::resize_file(log, cut);
    auto c = open(true);
    EncodedChunks got;
    ASSERT_TRUE(c->beginPass(kShape, &got).ok());
    ASSERT_EQ(got.size(), 1u) << "cut at " << cut;
    EXPECT_EQ(got[0].second, "one");
    std::string error;
    ASSERT_TRUE(c->append(3, "three", &error));  // the resumed run finishes chunk 3 again
    c.reset();
    EXPECT_EQ(fs::file_size(log), size);
  }
  // A flipped byte in a record is a bad checksum: that record and everything after it go.
  {
    std::fstream f(log, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 10));
    f.put('X');
  }
  auto c = open(true);
  EncodedChunks got;
  ASSERT_TRUE(c->beginPass(kShape, &got).ok());
  EXPECT_EQ(got.size(), 1u);
}

TEST_F(CheckpointTest, AnotherPassIsRefused) {
  ASSERT_NO_FATAL_FAILURE(writeLog({}));
  auto c = open(true);
  EncodedChunks got;
  const StageResult r = c->beginPass(PassShape{"pass", 100, 20}, &got);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message.find("is of pass 'pass' over 100 items in chunks of 10, this run's pass 0 is "
                           "'pass' over 100 items in chunks of 20"),
            std::string::npos)
      << r.message;
}

TEST_F(CheckpointTest, AChunkOutOfRangeIsRefused) {
  ASSERT_NO_FATAL_FAILURE(writeLog({{10, "x"}}));
  auto c = open(true);
  EncodedChunks got;
  const StageResult r = c->beginPass(kShape, &got);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message.find("chunk 10 is out of range"), std::string::npos) << r.message;
}

TEST_F(CheckpointTest, IdentityMismatchNamesWhatDiffers) {
  open(false, {"lcrun 1", "spec a", "params a"});
  for (const auto& [id, what] : std::vector<std::pair<CheckpointIdentity, std::string>>{
           {{"lcrun 2", "spec a", "params a"}, "another lcrun version"},
           {{"lcrun 1", "spec b", "params a"}, "another spec"},
           {{"lcrun 1", "spec a", "params b"}, "another set of params"}}) {
    std::unique_ptr<Checkpoint> c;
    const StageResult r = Checkpoint::open(dir_.string(), id, true, &c);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message.find(what), std::string::npos) << r.message;
  }
  std::unique_ptr<Checkpoint> c;
  EXPECT_FALSE(Checkpoint::open(dir_.string(), {"lcrun 1", "spec a", "params a"}, false, &c).ok());
  EXPECT_TRUE(Checkpoint::open(dir_.string(), {"lcrun 1", "spec a", "params a"}, true, &c).ok());
}

TEST_F(CheckpointTest, AnIdentityFileThatIsNotOursIsRefused) {
  open(false);
  std::ofstream(dir_ / "checkpoint.id", std::ios::binary) << "not a checkpoint";
  std::unique_ptr<Checkpoint> c;
  const StageResult r = Checkpoint::open(dir_.string(), {"v", "s", "p"}, true, &c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message.find("checkpoint.id' is not an lcrun checkpoint"), std::string::npos)
      << r.message;
}

/// A pass over `n` items writing out[i] = f(i) and a per-chunk sum, through a LocalExchange
/// on `checkpoint`; with `stop_after` chunks done it asks to stop (a kill, as far as the
/// checkpoint can tell).
StageResult squares(Checkpoint* checkpoint, uint64_t n, int threads, uint64_t stop_after,
                    std::vector<uint64_t>* out, std::vector<uint64_t>* sums) {
  LocalExchange exchange(checkpoint);
  std::atomic<bool> cancel{false};
  std::atomic<uint64_t> done{0};
  RunControl control;
  control.threads = threads;
  control.cancel = &cancel;
  control.exchange = &exchange;
  const PassShape shape{"squares", n, 7};
  out->assign(n, 0);
  sums->assign(shape.chunks(), 0);
  return runSharedChunks(
      shape, control, "squares",
      [&](int) {
        return [&](uint64_t begin, uint64_t end) {
          for (uint64_t i = begin; i < end; ++i) {
            (*out)[i] = i * i;
            (*sums)[begin / 7] += i * i;
          }
          if (done.fetch_add(1) + 1 >= stop_after) cancel = true;
          return true;
        };
      },
      [&](uint64_t c, uint64_t begin, uint64_t end) {
        ByteWriter w;
        for (uint64_t i = begin; i < end; ++i) w.put<uint64_t>((*out)[i]);
        w.put<uint64_t>((*sums)[c]);
        return std::move(w.bytes());
      },
      [&](uint64_t c, uint64_t begin, uint64_t end, const ChunkBytes& bytes) {
        ByteReader r(bytes, 0);
        for (uint64_t i = begin; i < end; ++i) (*out)[i] = r.get<uint64_t>();
        (*sums)[c] = r.get<uint64_t>();
        return r.ok() && r.pos() == bytes.size();
      });
}

TEST_F(CheckpointTest, AResumedPassDecodesToTheStateOfAnUninterruptedOne) {
  std::vector<uint64_t> want, want_sums;
  {
    auto c = open(false);
    ASSERT_TRUE(squares(c.get(), 1000, 2, UINT64_MAX, &want, &want_sums).ok());
  }
  std::mt19937 rng(7);
  for (int round = 0; round < 6; ++round) {
    fs::remove_all(dir_);
    const uint64_t stop_after = 1 + rng() % 140;
    SCOPED_TRACE("stopped after " + std::to_string(stop_after) + " chunks");
    std::vector<uint64_t> out, sums;
    {
      auto c = open(false);
      const StageResult r = squares(c.get(), 1000, 1 + round % 2, stop_after, &out, &sums);
      EXPECT_EQ(r.status, StageStatus::kCancelled);
    }
    auto c = open(true);
    ASSERT_TRUE(squares(c.get(), 1000, 2, UINT64_MAX, &out, &sums).ok());
    EXPECT_EQ(out, want);
    EXPECT_EQ(sums, want_sums);
    EXPECT_GE(c->resumedChunks(), std::min<uint64_t>(stop_after, 143));
  }
}

}  // namespace
}  // namespace lc::runtime
