#include "runtime/exec/chunk_exchange.h"

#include "runtime/exec/checkpoint.h"
#include "runtime/exec/work_pool.h"

namespace lc::runtime {

StageResult ChunkLedger::begin(const PassShape& shape, Checkpoint* checkpoint,
                               ProgressCounter* progress) {
  shape_ = shape;
  checkpoint_ = checkpoint;
  checkpoint_error_.clear();
  const uint64_t chunks = shape.chunks();
  done_.assign(chunks, 0);
  kept_.assign(chunks, ChunkBytes());
  next_ = 0;
  done_count_ = 0;
  if (!checkpoint) return {};
  EncodedChunks finished;
  if (StageResult r = checkpoint->beginPass(shape, &finished); !r.ok()) return r;
  for (auto& [c, bytes] : finished) {
    done_[c] = 1;
    kept_[c] = std::move(bytes);
    ++done_count_;
    if (progress) progress->add(shape.end(c) - shape.begin(c));
  }
  return {};
}

bool ChunkLedger::next(const RunControl& control, uint64_t* chunk) {
  for (;;) {
    if (control.stopRequested()) return false;
    const uint64_t c = next_.fetch_add(1, std::memory_order_relaxed);
    if (c >= done_.size()) return false;
    if (!done_[c]) {  // done_ of a chunk not handed out yet is only set by begin()
      *chunk = c;
      return true;
    }
  }
}

void ChunkLedger::finish(uint64_t chunk, ChunkBytes bytes, bool keep) {
  std::string error;
  const bool logged = !checkpoint_ || checkpoint_->append(chunk, bytes, &error);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!logged && checkpoint_error_.empty()) checkpoint_error_ = error;
  if (done_[chunk]) return;
  done_[chunk] = 1;
  if (keep) kept_[chunk] = std::move(bytes);
  ++done_count_;
}

EncodedChunks ChunkLedger::takeKept() {
  std::lock_guard<std::mutex> lock(mutex_);
  EncodedChunks out;
  for (uint64_t c = 0; c < kept_.size(); ++c) {
    if (kept_[c].empty()) continue;
    out.emplace_back(c, std::move(kept_[c]));
    kept_[c] = ChunkBytes();
  }
  return out;
}

std::string ChunkLedger::checkpointError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return checkpoint_error_;
}

StageResult LocalExchange::beginPass(const PassShape& shape, const RunControl& control,
                                     ProgressCounter* progress, ChunkDecoder) {
  control_ = &control;
  return ledger_.begin(shape, shape.checkpointed ? checkpoint_ : nullptr, progress);
}

bool LocalExchange::claim(uint64_t* chunk) { return ledger_.next(*control_, chunk); }

void LocalExchange::deliver(uint64_t chunk, ChunkBytes bytes) {
  ledger_.finish(chunk, std::move(bytes), /*keep=*/false);
}

StageResult LocalExchange::endPass(bool local_ok, EncodedChunks* to_decode) {
  to_decode->clear();
  if (checkpoint_ && ledger_.shape().checkpointed) checkpoint_->endPass();
  if (std::string e = ledger_.checkpointError(); !e.empty()) return {StageStatus::kError, e};
  if (!local_ok || !ledger_.allDone()) return control_->stopResult(ledger_.shape().name);
  *to_decode = ledger_.takeKept();  // the chunks the checkpoint held at the start
  return {};
}

}  // namespace lc::runtime
