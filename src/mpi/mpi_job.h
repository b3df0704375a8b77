#pragma once
// lcrun as an MPI program (OpenMPI; docs/scaling.md). main() makes an MpiJob when a launcher
// started the process (mpirun, mpiexec, srun with PMIx): plain `lcrun SPEC` never initialises
// MPI.
//
// Every rank runs the same pipeline. In a shared pass (runtime/exec/chunk_exchange.h) rank 0
// hands out chunks on request (dynamic assignment: one request and one grant per chunk,
// answered by a service thread on rank 0 while its own threads compute), the other ranks send
// each finished chunk's bytes to rank 0, and when the pass ends rank 0 broadcasts every chunk
// to every rank (or keeps them, on a rank's last pass), so that all ranks hold the same table.
// Only rank 0 prints, checkpoints and writes outputs: the other ranks' stdout goes nowhere and
// their stderr is kept and shown only if they fail on their own (agreeToStart).
//
// Threads: MPI_THREAD_SERIALIZED. On rank 0 only the service thread calls MPI during a pass;
// on the other ranks the worker threads call it one at a time (a mutex).

#include <atomic>
#include <cstdint>

#include "src/pipeline/job.h"

namespace lc::cli {

/// Rank 0's count of what the job's passes moved (results received, grants sent, broadcasts
/// counted once per receiving rank; the status words of each pass not counted): the figures
/// results.json's run.communication and docs/scaling.md's cost model use.
struct MpiTraffic {
  std::atomic<uint64_t> messages{0}, bytes{0};
  void add(uint64_t payload_bytes);
};

/// Whether an MPI launcher started this process (its environment says so).
bool launchedByMpiLauncher();

class MpiJob final : public Job {
 public:
  /// MPI_Init_thread; on failure prints why and exits with kExitInternalError.
  MpiJob(int* argc, char*** argv);
  /// MPI_Finalize.
  ~MpiJob() override;
  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }
  /// The cores of this node shared among its ranks (OMPI_COMM_WORLD_LOCAL_SIZE).
  int defaultThreads() const override;
  std::string threadsWarning(int threads) const override;
  std::unique_ptr<runtime::ChunkExchange> makeExchange(runtime::Checkpoint* checkpoint) override;
  int agreeToStart(int code) override;
  uint64_t messages() const override { return traffic_.messages.load(); }
  uint64_t messageBytes() const override { return traffic_.bytes.load(); }

 private:
  int rank_ = 0, ranks_ = 1;
  MpiTraffic traffic_;
  int saved_stderr_ = -1;  ///< a non-root rank's real stderr while its own is captured
  int captured_ = -1;      ///< the file its stderr goes to
};

}  // namespace lc::cli
