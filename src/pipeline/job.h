#pragma once
// The processes one lcrun run is made of (docs/scaling.md): this process alone, or the ranks of
// an MPI job (`mpirun -n K lcrun SPEC`: src/mpi/mpi_job.h). Every rank runs the same pipeline;
// the chunked passes of the decomposition are shared through the job's exchange
// (runtime/exec/chunk_exchange.h), and only rank 0 (the root) prints, writes checkpoints and
// writes the outputs.

#include <cstdint>
#include <memory>
#include <string>

#include "runtime/exec/checkpoint.h"
#include "runtime/exec/chunk_exchange.h"

namespace lc::cli {

class Job {
 public:
  virtual ~Job() = default;
  virtual int rank() const { return 0; }
  virtual int ranks() const { return 1; }
  bool isRoot() const { return rank() == 0; }
  /// Worker threads per process when --threads is not given.
  virtual int defaultThreads() const;
  /// A warning when `threads` workers would share fewer cores (an MPI rank bound to a core),
  /// else "".
  virtual std::string threadsWarning(int threads) const {
    (void)threads;
    return "";
  }
  /// The exchange the decomposition's passes share their chunks through: a single process
  /// needs one only for a checkpoint (may be null: then none).
  virtual std::unique_ptr<runtime::ChunkExchange> makeExchange(runtime::Checkpoint* checkpoint);
  /// Collective, before anything is computed: `code` is this process's start (kExitOk: ready).
  /// Returns the code every process goes on with: the root's if it failed, else that of the
  /// first rank that failed (whose message then reaches the terminal), else kExitOk.
  virtual int agreeToStart(int code) { return code; }
  /// What rank 0 exchanged with the other ranks so far (0 for a single process).
  virtual uint64_t messages() const { return 0; }
  virtual uint64_t messageBytes() const { return 0; }
};

/// The exchange of one process: over `checkpoint`, or null without one (its threads then need
/// none). Job::makeExchange's default, and the root's once the other ranks have left.
std::unique_ptr<runtime::ChunkExchange> singleProcessExchange(runtime::Checkpoint* checkpoint);

/// The job this process belongs to (a single-process Job unless main() set another).
Job& currentJob();
/// Set by main() for the duration of the run (nullptr: back to the single-process job).
void setCurrentJob(Job* job);

}  // namespace lc::cli
