#pragma once
// Sharing a chunked pass (runChunks of runtime/exec/parallel_chunks.h) beyond this process's
// threads: with other processes (MPI ranks: src/mpi/mpi_job.h) and with a checkpoint that
// keeps finished chunks across a kill (runtime/exec/checkpoint.h).
//
// A pass is a fixed partition of its items (cells) into chunks. Whoever computes a chunk
// encodes its result (the cells' values and the chunk's tallies) into bytes; the exchange hands
// chunks out (dynamically: a process that gets hard chunks does not hold the others up),
// collects the bytes and, when the pass ends, gives each process the chunks it did not compute
// to decode. A chunk's result depends only on the chunk, so the decoded state is the same
// whoever computed what, and whether a chunk was computed in this run or before a --resume.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "runtime/exec/run_control.h"

namespace lc::runtime {

class Checkpoint;
class ProgressCounter;

/// A pass: `items` items in chunks of `chunk` (the last one shorter), named for messages, the
/// progress bar and the checkpoint (which refuses a pass whose name or shape changed).
struct PassShape {
  std::string name;
  uint64_t items = 0;
  uint64_t chunk = 1;
  /// Every process needs every chunk's result after the pass (the next pass or stage reads
  /// them); false for a process's last pass, whose results only the root goes on with.
  bool to_every_rank = true;
  /// Kept in a checkpoint (false: a pass cheaper to compute again than to write, recovery's).
  bool checkpointed = true;
  uint64_t chunks() const { return (items + chunk - 1) / chunk; }
  uint64_t begin(uint64_t c) const { return c * chunk; }
  uint64_t end(uint64_t c) const { return std::min(items, (c + 1) * chunk); }
};

/// One chunk's encoded result (runtime/exec/bytes.h writes and reads it).
using ChunkBytes = std::string;
/// Chunks by index, ascending.
using EncodedChunks = std::vector<std::pair<uint64_t, ChunkBytes>>;
/// Writes a chunk's bytes back into the pass's state; false: malformed. Safe to call for one
/// chunk while threads compute others (chunks are disjoint).
using ChunkDecoder = std::function<bool(uint64_t chunk, const ChunkBytes& bytes)>;

/// Where a pass's chunks come from and where their results go. One pass at a time; claim and
/// deliver are thread-safe, beginPass and endPass are called by one thread of every process
/// (collectively, in the same order, with the same shapes).
class ChunkExchange {
 public:
  virtual ~ChunkExchange() = default;
  /// Whether the pass must encode its chunks (false: one process, the pass not checkpointed:
  /// its threads' own results are all there is).
  virtual bool encodes(const PassShape& shape) const = 0;
  /// Rank 0 of the job (the only process that prints and writes), or the only process.
  virtual bool isRoot() const = 0;
  /// Starts a pass. `progress` (may be null) counts the items finished elsewhere (other
  /// processes, the checkpoint), so that the root's bar shows the whole job. `decode` may be
  /// called during the pass for chunks that arrive from elsewhere (the MPI root decodes them
  /// as they come instead of holding their bytes). Fails (a checkpoint that does not match,
  /// an unreadable log) with the reason.
  virtual StageResult beginPass(const PassShape& shape, const RunControl& control,
                                ProgressCounter* progress, ChunkDecoder decode) = 0;
  /// The next chunk for this process; false when none is left or the job is stopping.
  virtual bool claim(uint64_t* chunk) = 0;
  /// A finished chunk: its bytes when encodes(shape), else empty. Called for every claimed chunk
  /// that was finished.
  virtual void deliver(uint64_t chunk, ChunkBytes bytes) = 0;
  /// Ends the pass. local_ok: this process's threads finished every chunk they claimed.
  /// kOk when every chunk of the pass is done; then *to_decode holds the chunks this process
  /// did not compute or decode itself (on the root; on every process with
  /// PassShape::to_every_rank).
  /// Else the status every process returns (the root's stop, or why another rank stopped).
  virtual StageResult endPass(bool local_ok, EncodedChunks* to_decode) = 0;
};

/// The coordinator's record of the current pass: which chunks are done, the next one to hand
/// out, the bytes it keeps and the checkpoint it appends to. The single-process exchange below
/// and the MPI root (src/mpi/mpi_job.cc) are both built on it.
class ChunkLedger {
 public:
  /// Starts `shape`: with a checkpoint, reads the chunks it already holds (done, their bytes
  /// kept, counted in `progress`) and appends every chunk finished from now on.
  StageResult begin(const PassShape& shape, Checkpoint* checkpoint, ProgressCounter* progress);
  /// The next chunk not done, or false when none is left or `control` asks to stop.
  bool next(const RunControl& control, uint64_t* chunk);
  /// Records a finished chunk; `keep`: keep its bytes (else only the checkpoint gets them).
  /// Thread-safe.
  void finish(uint64_t chunk, ChunkBytes bytes, bool keep);
  uint64_t doneCount() const { return done_count_.load(); }
  bool allDone() const { return doneCount() == shape_.chunks(); }
  /// The kept chunks, moved out, ascending.
  EncodedChunks takeKept();
  /// The first checkpoint write that failed ("" if none): the pass then fails with it.
  std::string checkpointError() const;
  const PassShape& shape() const { return shape_; }

 private:
  PassShape shape_;
  Checkpoint* checkpoint_ = nullptr;
  std::vector<uint8_t> done_;     // written under mutex_; next() reads it without: a chunk's entry
                                  // changes only after the chunk was handed out
  std::vector<ChunkBytes> kept_;  // by chunk; empty when not kept
  std::atomic<uint64_t> next_{0};
  std::atomic<uint64_t> done_count_{0};
  mutable std::mutex mutex_;
  std::string checkpoint_error_;
};

/// One process: its threads claim every chunk; with a checkpoint, finished chunks go to it and
/// the chunks it held at the start are decoded at the end.
class LocalExchange final : public ChunkExchange {
 public:
  explicit LocalExchange(Checkpoint* checkpoint) : checkpoint_(checkpoint) {}
  bool encodes(const PassShape& shape) const override {
    return checkpoint_ != nullptr && shape.checkpointed;
  }
  bool isRoot() const override { return true; }
  StageResult beginPass(const PassShape& shape, const RunControl& control,
                        ProgressCounter* progress, ChunkDecoder decode) override;
  bool claim(uint64_t* chunk) override;
  void deliver(uint64_t chunk, ChunkBytes bytes) override;
  StageResult endPass(bool local_ok, EncodedChunks* to_decode) override;

 private:
  Checkpoint* checkpoint_;
  ChunkLedger ledger_;
  const RunControl* control_ = nullptr;
};

}  // namespace lc::runtime
