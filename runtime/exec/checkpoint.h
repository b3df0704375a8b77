#pragma once
// A checkpoint folder (`--checkpoint DIR`, docs/scaling.md): the finished chunks of every pass,
// kept as the run goes so that a run killed at any moment (SIGKILL, a lost node, --time-limit)
// continues with `--resume` and ends with the outputs of an uninterrupted run.
//
//   DIR/checkpoint.id     what the checkpoint belongs to (CheckpointIdentity), written once,
//                         atomically (write, then rename)
//   DIR/pass-<k>.log      pass k (0, 1, ... in the order the pipeline runs them): its shape,
//                         then one record per finished chunk, appended as the chunk finishes
//   DIR/checkpoint.lock   flock'ed by the run that has the checkpoint open: a second is refused
//
// A record is (chunk index, length, bytes, FNV-1a 64 of the three): a record cut short by a
// kill fails its checksum and is dropped (with everything after it) when the log is read back,
// so every record that is read is whole. Logs are synced at most once a second and at the end
// of each pass.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "runtime/exec/chunk_exchange.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime {

/// What a checkpoint belongs to. --resume is refused unless each is equal, naming the first
/// that differs with both values.
struct CheckpointIdentity {
  std::string version;  ///< lcrun's version and build
  std::string spec;     ///< the files the spec was compiled from, each with its digest
  std::string params;   ///< every setting that changes the results (--set, containment, ...)
};

class Checkpoint {
 public:
  /// resume = false: starts a checkpoint in `dir` (created if missing; refused if it already
  /// holds one: continue it with --resume or remove it). resume = true: reopens the one in
  /// `dir`, refused if there is none or it belongs to another version, spec or params. Either
  /// refused while another process holds the checkpoint open (DIR/checkpoint.lock).
  static StageResult open(const std::string& dir, const CheckpointIdentity& id, bool resume,
                          std::unique_ptr<Checkpoint>* out);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  /// The next pass: reads the chunks its log already holds into *finished (ascending, each
  /// once; none on a new checkpoint) and opens the log for appending. Refused if the log is of
  /// another pass (name, items or chunk size differ) or a chunk in it is out of range.
  StageResult beginPass(const PassShape& shape, EncodedChunks* finished);
  /// Appends a finished chunk. Thread-safe. False with *error if the write failed.
  bool append(uint64_t chunk, const ChunkBytes& bytes, std::string* error);
  /// Syncs and closes the pass's log.
  void endPass();
  const std::string& dir() const { return dir_; }
  /// Over the passes begun so far: their chunks, and those read back from the logs (a resume).
  uint64_t chunks() const { return chunks_; }
  uint64_t resumedChunks() const { return resumed_chunks_; }
  /// The chunks the logs hold now: those read back and those appended since.
  uint64_t keptChunks() {
    std::lock_guard<std::mutex> lock(mutex_);
    return resumed_chunks_ + appended_chunks_;
  }

 private:
  Checkpoint(std::string dir, int lock_fd) : dir_(std::move(dir)), lock_fd_(lock_fd) {}
  std::string dir_;
  int lock_fd_ = -1;  ///< DIR/checkpoint.lock, flock'ed while the checkpoint is open
  int pass_ = -1;     ///< the pass whose log is open (-1: none yet)
  int fd_ = -1;
  int64_t last_sync_ms_ = 0;
  uint64_t chunks_ = 0, resumed_chunks_ = 0, appended_chunks_ = 0;
  std::mutex mutex_;
};

}  // namespace lc::runtime
