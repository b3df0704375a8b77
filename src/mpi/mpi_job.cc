#include "src/mpi/mpi_job.h"

#include <fcntl.h>
#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "runtime/exec/bytes.h"
#include "runtime/exec/work_pool.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/terminal.h"

namespace lc::cli {

namespace {

using runtime::ByteReader;
using runtime::ByteWriter;
using runtime::ChunkBytes;
using runtime::EncodedChunks;
using runtime::PassShape;
using runtime::StageResult;
using runtime::StageStatus;

}  // namespace

void MpiTraffic::add(uint64_t payload_bytes) {
  messages.fetch_add(1, std::memory_order_relaxed);
  bytes.fetch_add(payload_bytes, std::memory_order_relaxed);
}

namespace {

enum Tag : int { kTagClaim = 1, kTagGrant = 2, kTagResult = 3, kTagDone = 4 };
constexpr uint64_t kNoChunk = UINT64_MAX;
/// MPI counts are int: large broadcasts go in pieces of at most this many bytes.
constexpr std::size_t kPiece = std::size_t{1} << 30;

/// This rank's real stderr (a non-root rank's fd 2 is captured or silenced: MpiJob).
int g_real_stderr = 2;

[[noreturn]] void abortJob(const std::string& message) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string text = "lcrun: rank " + std::to_string(rank) + ": " + message + "\n";
  [[maybe_unused]] const ssize_t w = ::write(g_real_stderr, text.data(), text.size());
  MPI_Abort(MPI_COMM_WORLD, kExitInternal);
  std::_Exit(kExitInternal);
}

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  abortJob(std::string("MPI ") + what +
           " failed: " + std::string(text, static_cast<std::size_t>(len)));
}

/// Broadcasts `bytes` from rank 0 (resized on the others).
void broadcast(std::string* bytes) {
  uint64_t size = bytes->size();
  check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcast");
  bytes->resize(static_cast<std::size_t>(size));
  for (std::size_t at = 0; at < size; at += kPiece) {
    const int n = static_cast<int>(std::min<std::size_t>(kPiece, size - at));
    check(MPI_Bcast(bytes->data() + at, n, MPI_BYTE, 0, MPI_COMM_WORLD), "broadcast");
  }
}

/// The exchange of an MPI job (see mpi_job.h). One object per run, on every rank.
class MpiExchange final : public runtime::ChunkExchange {
 public:
  MpiExchange(int rank, int ranks, runtime::Checkpoint* checkpoint, MpiTraffic* traffic)
      : rank_(rank),
        ranks_(ranks),
        checkpoint_(rank == 0 ? checkpoint : nullptr),
        traffic_(traffic) {}

  bool encodes(const PassShape&) const override { return true; }
  bool isRoot() const override { return rank_ == 0; }

  StageResult beginPass(const PassShape& shape, const runtime::RunControl& control,
                        runtime::ProgressCounter* progress, runtime::ChunkDecoder decode) override {
    shape_ = shape;
    decode_ = std::move(decode);
    decoded_.assign(shape.chunks(), 0);
    control_ = &control;
    progress_ = progress;
    mine_.assign(shape.chunks(), 0);
    no_more_ = false;
    queue_.clear();
    stopping_ = false;
    worker_stop_ = -1;
    // The root's checkpoint may refuse the pass: every rank learns it before any chunk moves.
    StageResult r;
    if (rank_ == 0) r = ledger_.begin(shape, shape.checkpointed ? checkpoint_ : nullptr, progress);
    r = shareStatus(r);
    if (!r.ok()) return r;
    if (rank_ == 0) service_ = std::thread([this] { serve(); });
    return {};
  }

  bool claim(uint64_t* chunk) override {
    if (rank_ == 0) {
      if (stopping_) return false;
      return ledger_.next(*control_, chunk);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty() && !no_more_) {
      // A grant is a batch of chunks (guided: large while much is left, single chunks at the
      // end), so short chunks do not wait for a round trip each.
      completeSends(/*all=*/false);
      check(MPI_Send(nullptr, 0, MPI_BYTE, 0, kTagClaim, MPI_COMM_WORLD), "send");
      MPI_Status st;
      check(MPI_Probe(0, kTagGrant, MPI_COMM_WORLD, &st), "probe");
      int count = 0;
      check(MPI_Get_count(&st, MPI_UINT64_T, &count), "count");
      std::vector<uint64_t> grant(static_cast<std::size_t>(count));
      check(MPI_Recv(grant.data(), count, MPI_UINT64_T, 0, kTagGrant, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "receive");
      if (grant.empty()) no_more_ = true;
      for (auto it = grant.rbegin(); it != grant.rend(); ++it) queue_.push_back(*it);
    }
    if (queue_.empty()) return false;
    *chunk = queue_.back();
    queue_.pop_back();
    return true;
  }

  void deliver(uint64_t chunk, ChunkBytes bytes) override {
    if (rank_ == 0) {
      mine_[chunk] = 1;  // each chunk is claimed by one thread: no two threads write one byte
      ledger_.finish(chunk, std::move(bytes), shape_.to_every_rank);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    mine_[chunk] = 1;
    ByteWriter w;
    w.put<uint64_t>(chunk);
    w.putBytes(bytes.data(), bytes.size());
    // Sent without waiting for rank 0 to take it (it polls): the buffer lives until the send
    // completes (completeSends).
    sends_.emplace_back(std::make_unique<std::string>(std::move(w.bytes())), MPI_REQUEST_NULL);
    const std::string& b = *sends_.back().first;
    if (b.size() > static_cast<std::size_t>(INT32_MAX)) abortJob("a chunk of over 2 GiB");
    check(MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD,
                    &sends_.back().second),
          "send");
  }

  StageResult endPass(bool local_ok, EncodedChunks* to_decode) override {
    to_decode->clear();
    StageResult r;
    if (rank_ == 0) {
      if (!local_ok) stopping_ = true;  // the root's own threads stopped: grant no more
      service_.join();
      if (checkpoint_ && shape_.checkpointed) checkpoint_->endPass();
      if (std::string e = ledger_.checkpointError(); !e.empty()) {
        r = {StageStatus::kError, e};
      } else if (worker_stop_ >= 0) {
        r = {StageStatus::kCancelled, "rank " + std::to_string(worker_stop_) + " stopped"};
      } else if (!local_ok || !ledger_.allDone()) {
        r = control_->stopResult(shape_.name);
      }
    } else {
      const uint8_t ok = local_ok && queue_.empty() ? 1 : 0;  // a granted chunk left: stopped
      std::lock_guard<std::mutex> lock(mutex_);
      completeSends(/*all=*/true);
      queue_.clear();
      check(MPI_Send(&ok, 1, MPI_BYTE, 0, kTagDone, MPI_COMM_WORLD), "send");
    }
    r = shareStatus(r);
    if (!r.ok()) return r;
    if (rank_ == 0) {
      EncodedChunks kept = ledger_.takeKept();
      if (shape_.to_every_rank) {
        ByteWriter w;
        w.put<uint64_t>(kept.size());
        for (const auto& [c, bytes] : kept) {
          w.put<uint64_t>(c);
          w.putString(bytes);
        }
        broadcast(&w.bytes());
        traffic_->add(w.bytes().size() * static_cast<uint64_t>(ranks_ - 1));
      }
      for (auto& [c, bytes] : kept) {
        if (!mine_[c] && !decoded_[c]) to_decode->emplace_back(c, std::move(bytes));  // resumed
      }
      return {};
    }
    if (!shape_.to_every_rank) return {};
    std::string all;
    broadcast(&all);
    ByteReader rd(all, 0);
    const uint64_t n = rd.get<uint64_t>();
    for (uint64_t i = 0; i < n && rd.ok(); ++i) {
      const uint64_t c = rd.get<uint64_t>();
      std::string bytes = rd.getString(all.size());
      if (rd.ok() && c < mine_.size() && !mine_[c]) to_decode->emplace_back(c, std::move(bytes));
    }
    if (!rd.ok())
      return {StageStatus::kError, "the chunks of " + shape_.name + " from rank 0 are malformed"};
    return {};
  }

 private:
  /// Frees the buffers of finished result sends (all: waits for every one). Under mutex_.
  void completeSends(bool all) {
    auto done = [](std::pair<std::unique_ptr<std::string>, MPI_Request>& s, bool wait) {
      int flag = 0;
      if (wait) {
        check(MPI_Wait(&s.second, MPI_STATUS_IGNORE), "wait");
        return true;
      }
      check(MPI_Test(&s.second, &flag, MPI_STATUS_IGNORE), "test");
      return flag != 0;
    };
    std::erase_if(sends_, [&](auto& s) { return done(s, all); });
  }

  /// How many chunks the next grant holds: guided self-scheduling (a share of what is left,
  /// down to one chunk near the end, so that the ranks finish together).
  uint64_t grantSize() const {
    const uint64_t left = shape_.chunks() - std::min(shape_.chunks(), ledger_.doneCount());
    const uint64_t share = left / (4 * static_cast<uint64_t>(ranks_) *
                                   static_cast<uint64_t>(std::max(control_->threads, 1)));
    return std::clamp<uint64_t>(share, 1, 64);
  }

  /// Rank 0's status to every rank (kind and message).
  StageResult shareStatus(StageResult r) {
    ByteWriter w;
    w.put<int32_t>(static_cast<int32_t>(r.status));
    w.putString(r.message);
    broadcast(&w.bytes());
    ByteReader rd(w.bytes(), 0);
    r.status = static_cast<StageStatus>(rd.get<int32_t>());
    r.message = rd.getString(w.bytes().size());
    return r;
  }

  /// Rank 0's service thread: answers claims, takes results, until every other rank is done.
  void serve() {
    int done = 0;
    std::string buf;
    while (done < ranks_ - 1) {
      MPI_Status st;
      int flag = 0;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "probe");
      if (!flag) {
        // A sleeping poll, not a blocking receive: OpenMPI's blocking calls spin, and this
        // thread shares rank 0's cores with its workers.
        std::this_thread::sleep_for(std::chrono::microseconds(1000));
        continue;
      }
      int count = 0;
      check(MPI_Get_count(&st, MPI_BYTE, &count), "count");
      buf.resize(static_cast<std::size_t>(count));
      check(MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "receive");
      switch (st.MPI_TAG) {
        case kTagClaim: {
          std::vector<uint64_t> grant;
          for (uint64_t n = grantSize(), c = 0; grant.size() < n; grant.push_back(c)) {
            if (stopping_ || worker_stop_ >= 0 || !ledger_.next(*control_, &c)) break;
          }
          check(MPI_Send(grant.data(), static_cast<int>(grant.size()), MPI_UINT64_T, st.MPI_SOURCE,
                         kTagGrant, MPI_COMM_WORLD),
                "send");
          traffic_->add(grant.size() * sizeof(uint64_t));  // the claim itself is empty
          break;
        }
        case kTagResult: {
          ByteReader rd(buf, 0);
          const uint64_t c = rd.get<uint64_t>();
          if (!rd.ok() || c >= shape_.chunks())
            abortJob("a malformed chunk from rank " + std::to_string(st.MPI_SOURCE));
          ChunkBytes bytes = buf.substr(sizeof(uint64_t));
          traffic_->add(buf.size());
          // Decoded as it comes (its cells are no one else's), so rank 0 holds the bytes only
          // when it must broadcast them.
          if (!decode_(c, bytes))
            abortJob("a malformed chunk from rank " + std::to_string(st.MPI_SOURCE));
          decoded_[c] = 1;
          ledger_.finish(c, std::move(bytes), /*keep=*/shape_.to_every_rank);
          if (progress_) progress_->add(shape_.end(c) - shape_.begin(c));
          break;
        }
        case kTagDone:
          if (count != 1 || buf[0] != 1) worker_stop_ = st.MPI_SOURCE;
          ++done;
          break;
        default:
          abortJob("an unexpected message (tag " + std::to_string(st.MPI_TAG) + ") from rank " +
                   std::to_string(st.MPI_SOURCE));
      }
    }
  }

  int rank_, ranks_;
  runtime::Checkpoint* checkpoint_;
  MpiTraffic* traffic_;
  runtime::ChunkLedger ledger_;  // rank 0
  runtime::ChunkDecoder decode_;
  std::vector<uint8_t> decoded_;  ///< rank 0: chunks decoded as they arrived
  PassShape shape_;
  const runtime::RunControl* control_ = nullptr;
  runtime::ProgressCounter* progress_ = nullptr;
  std::vector<uint8_t> mine_;    ///< chunks this rank computed in this pass
  std::mutex mutex_;             ///< other ranks: one thread in MPI at a time
  bool no_more_ = false;         ///< other ranks: rank 0 has no chunk left for this one
  std::vector<uint64_t> queue_;  ///< other ranks: granted chunks not begun (last = next)
  /// Other ranks: result sends in flight, with their buffers.
  std::vector<std::pair<std::unique_ptr<std::string>, MPI_Request>> sends_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> worker_stop_{-1};  ///< a rank whose threads stopped part-way
  std::thread service_;
};

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end && *end == '\0' && n > 0 && n < 1 << 20 ? static_cast<int>(n) : fallback;
}

}  // namespace

bool launchedByMpiLauncher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

MpiJob::MpiJob(int* argc, char*** argv) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "lcrun: MPI_Init_thread failed\n");
    std::exit(kExitInternal);
  }
  if (provided < MPI_THREAD_SERIALIZED) {
    abortJob("this MPI library does not support MPI_THREAD_SERIALIZED, which lcrun needs");
  }
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
  if (rank_ != 0) {
    // Only rank 0 talks to the user: stdout goes nowhere, stderr is kept until agreeToStart
    // knows whether this rank failed on its own.
    std::fflush(stdout);
    std::fflush(stderr);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, 1);
      ::close(null);
    }
    std::FILE* tmp = std::tmpfile();
    saved_stderr_ = ::dup(2);
    if (saved_stderr_ >= 0) g_real_stderr = saved_stderr_;
    if (tmp && saved_stderr_ >= 0) {
      captured_ = ::dup(::fileno(tmp));
      ::dup2(captured_, 2);
      std::fclose(tmp);
    }
  }
}

MpiJob::~MpiJob() { MPI_Finalize(); }

namespace {
/// The cores this process may run on (its affinity mask; all cores when it cannot be read).
int boundCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return hardwareThreads();
  return std::max(1, CPU_COUNT(&set));
}
}  // namespace

int MpiJob::defaultThreads() const {
  // A launcher that bound this rank to some cores (mpirun binds to a core by default for up
  // to two ranks) decides: one thread per core it gave. Unbound: the node's cores shared among
  // its ranks.
  const int bound = boundCores();
  if (bound < hardwareThreads()) return bound;
  const int local = envInt("OMPI_COMM_WORLD_LOCAL_SIZE", envInt("SLURM_NTASKS_PER_NODE", 1));
  return std::max(1, hardwareThreads() / local);
}

std::string MpiJob::threadsWarning(int threads) const {
  const int bound = boundCores();
  if (threads <= bound) return "";
  return "rank 0 runs " + std::to_string(threads) + " threads but is bound to " +
         std::to_string(bound) + (bound == 1 ? " core" : " cores") +
         ": they share it; start mpirun with --bind-to none, or --map-by slot:PE=" +
         std::to_string(threads) + " (docs/scaling.md)";
}

std::unique_ptr<runtime::ChunkExchange> MpiJob::makeExchange(runtime::Checkpoint* checkpoint) {
  return std::make_unique<MpiExchange>(rank_, ranks_, checkpoint, &traffic_);
}

int MpiJob::agreeToStart(int code) {
  std::vector<int> codes(static_cast<std::size_t>(ranks_), 0);
  check(MPI_Allgather(&code, 1, MPI_INT, codes.data(), 1, MPI_INT, MPI_COMM_WORLD), "allgather");
  int agreed = codes[0];
  int failed_rank = 0;
  for (int r = 1; r < ranks_ && agreed == kExitOk; ++r) {
    if (codes[static_cast<std::size_t>(r)] != kExitOk) {
      agreed = codes[static_cast<std::size_t>(r)];
      failed_rank = r;
    }
  }
  if (rank_ != 0 && captured_ >= 0) {
    std::fflush(stderr);
    if (agreed != kExitOk && failed_rank == rank_) {
      // This rank failed where rank 0 did not (a file missing on its node, say): its own
      // messages are the explanation, shown once, on its real stderr.
      ::lseek(captured_, 0, SEEK_SET);
      std::string text;
      char buf[4096];
      for (ssize_t n; (n = ::read(captured_, buf, sizeof buf)) > 0;)
        text.append(buf, static_cast<std::size_t>(n));
      const std::string head = "lcrun: rank " + std::to_string(rank_) + " of " +
                               std::to_string(ranks_) + " could not start:\n";
      [[maybe_unused]] ssize_t w = ::write(saved_stderr_, head.data(), head.size());
      w = ::write(saved_stderr_, text.data(), text.size());
    }
    // From here this rank prints nothing (rank 0 reports the run); abortJob writes to the real
    // stderr kept in g_real_stderr.
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, 2);
      ::close(null);
    }
    ::close(captured_);
    captured_ = -1;
  }
  if (rank_ == 0 && code == kExitOk && agreed != kExitOk) {
    std::fprintf(stderr,
                 "lcrun: rank %d of %d could not start (its message follows); nothing was "
                 "computed\n",
                 failed_rank, ranks_);
  }
  return agreed;
}

}  // namespace lc::cli
