// computeRecovery over the spec's fault list, and FCT|w of a static fault (docs/semantics.md 4):
// one more containment pass over the inside cells, with the same engine and mode as the task's
// decomposition. The slice algorithms themselves are in recovery.cc.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "runtime/cells/containment.h"
#include "runtime/exec/bytes.h"
#include "runtime/exec/parallel_chunks.h"
#include "runtime/recovery/recovery.h"
#include "runtime/exec/work_pool.h"

namespace lc::runtime {

namespace {
constexpr uint64_t kChunk = 64;  // cells per work item: small enough to balance, cancel quickly
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool isNaNBits(double v) { return std::memcmp(&v, &kNaN, sizeof v) == 0; }

/// A fault's recovery for the other processes and the checkpoint: per cell one byte, 0 for a
/// cell without a recovery (kRecNotApplicable, L and L_lo the NaN every fault starts from),
/// else 1 and its next hop, L and L_lo; then the counts. About 21 bytes per inside cell.
ChunkBytes encodeFault(const FaultRecovery& f) {
  ByteWriter w;
  const std::size_t n = f.next.size();
  w.put<uint64_t>(n);
  for (std::size_t c = 0; c < n; ++c) {
    const bool none = f.next[c] == kRecNotApplicable && isNaNBits(f.L[c]) && isNaNBits(f.L_lo[c]);
    w.put<uint8_t>(none ? 0 : 1);
    if (none) continue;
    w.put<int32_t>(f.next[c]);
    w.put<double>(f.L[c]);
    w.put<double>(f.L_lo[c]);
  }
  w.put<uint32_t>(f.components);
  w.put<uint64_t>(f.applicable);
  w.put<uint64_t>(f.violated);
  return std::move(w.bytes());
}

bool decodeFault(const ChunkBytes& bytes, std::size_t cells, FaultRecovery* f) {
  ByteReader r(bytes, 0);
  if (r.get<uint64_t>() != cells) return false;
  f->next.assign(cells, kRecNotApplicable);
  f->L.assign(cells, kNaN);
  f->L_lo.assign(cells, kNaN);
  for (std::size_t c = 0; c < cells && r.ok(); ++c) {
    const auto tag = r.get<uint8_t>();
    if (tag == 0) continue;
    if (tag != 1) return false;
    f->next[c] = r.get<int32_t>();
    f->L[c] = r.get<double>();
    f->L_lo[c] = r.get<double>();
    if (f->next[c] < kRecViolated || f->next[c] >= static_cast<int64_t>(cells)) return false;
  }
  f->components = r.get<uint32_t>();
  f->applicable = r.get<uint64_t>();
  f->violated = r.get<uint64_t>();
  return r.ok() && r.pos() == bytes.size();
}
}  // namespace

StageResult staticFaultRegion(const CompiledSpec& spec, const CellTable& table,
                              const FaultSpec& fault, const ContainmentOptions& options,
                              const RunControl& control, std::vector<uint8_t>* region) {
  if (fault.kind != FaultSpec::Kind::kStatic) {
    return {StageStatus::kError, "fault '" + fault.name + "' is not a static fault"};
  }
  std::string invalid;
  if (!options.IsValid(&invalid)) return {StageStatus::kError, "fault region: " + invalid};
  const Lattice& lat = table.lattice;
  const uint64_t n = lat.cellCount();
  region->assign(n, 0);
  const uint64_t chunks = (n + kChunk - 1) / kChunk;
  ProgressCounter progress(control, "fault region", chunks);
  struct Worker {
    std::unique_ptr<ContainmentEngine> engine;
    std::vector<Interval> box;
  };
  const bool finished = forEachIndexParallel(
      chunks, control,
      [&] {
        return Worker{std::make_unique<ContainmentEngine>(spec, options),
                      std::vector<Interval>(static_cast<std::size_t>(lat.dims()))};
      },
      [&](Worker& w, uint64_t chunk) -> bool {
        const uint64_t end = std::min(n, (chunk + 1) * kChunk);
        for (uint64_t c = chunk * kChunk; c < end; ++c) {
          const auto id = static_cast<CellId>(c);
          if (!table.inside(id)) continue;
          if (control.stopRequested()) return false;  // per cell: a stop acts within a chunk
          lat.box(id, w.box);
          // A fault is applicable only where the cell is inside FCT|w (eq. 8's w_i(q) <= 0):
          // "unknown" counts as not inside, as for the task.
          const ContainmentVerdict v = w.engine->classify(fault.constraint, w.box, &control);
          if (v.stopped) return false;
          (*region)[c] = v.status == CellStatus::kInside;
        }
        progress.add(1);
        return true;
      });
  if (!finished) return control.stopResult("fault region");
  progress.finish();
  return {};
}

bool RecoveryOptions::IsValid(std::string* error) const {
  if (containment.IsValid(error)) return true;
  *error = "RecoveryOptions.containment." + error->substr(error->find('.') + 1);
  return false;
}

StageResult computeRecovery(const CompiledSpec& spec, const CellTable& table,
                            const RecoveryOptions& options, const RunControl& control,
                            RecoveryResult* out) {
  std::string invalid;
  if (!options.IsValid(&invalid)) return {StageStatus::kError, "recovery: " + invalid};
  if (static_cast<std::size_t>(table.lattice.dims()) != spec.joints.size()) {
    return {StageStatus::kError, "recovery: the cell table has " +
                                     std::to_string(table.lattice.dims()) + " joints, the spec " +
                                     std::to_string(spec.joints.size())};
  }
  if (spec.faults.size() > 0x7fff) return {StageStatus::kError, "recovery: too many faults"};
  uint64_t total = 0;  // progress unit: one slice (a static fault is one slice)
  for (const FaultSpec& f : spec.faults) {
    total += f.kind == FaultSpec::Kind::kFrozen ? sliceCount(table.lattice, f.frozen) : 1;
  }
  RecoveryWorkspace workspace(table);
  out->faults.assign(spec.faults.size(), FaultRecovery{});
  // One fault: its slices in parallel (control.threads), `progress` counting them.
  const auto recoverFault = [&](std::size_t w, ProgressCounter* progress) {
    const FaultSpec& f = spec.faults[w];
    StageResult r;
    if (f.kind == FaultSpec::Kind::kFrozen) {
      r = recoverFrozen(table, f.frozen, control, &out->faults[w], progress, &workspace);
    } else {
      std::vector<uint8_t> region;
      r = staticFaultRegion(spec, table, f, options.containment, control, &region);
      if (r.ok()) r = recoverInRegion(table, region, control, &out->faults[w], progress,
                            &workspace);
    }
    if (!r.ok() && r.status == StageStatus::kError) r.message += " (fault '" + f.name + "')";
    return r;
  };
  if (!control.exchange) {
    ProgressCounter progress(control, "recovery", total);
    for (std::size_t w = 0; w < spec.faults.size(); ++w) {
      if (StageResult r = recoverFault(w, &progress); !r.ok()) return r;
    }
    progress.finish();
  } else {
    // Shared with other processes: one fault per chunk, claimed by one thread of each process
    // (a fault uses every thread for its slices); the bar counts faults. Not checkpointed:
    // writing the faults costs more than computing them again (Puma n_d = 20: 0.6 s against
    // 0.18 s, docs/scaling.md).
    StageResult failed;
    RunControl pass = control;
    pass.threads = 1;
    const std::size_t cells = table.lattice.cellCount();
    const PassShape shape{"recovery", spec.faults.size(), 1, /*to_every_rank=*/false,
                          /*checkpointed=*/false};
    StageResult r = runSharedChunks(
        shape, pass, "recovery",
        [&](int) {
          return [&](uint64_t begin, uint64_t end) {
            for (uint64_t w = begin; w < end; ++w) {
              if (StageResult e = recoverFault(static_cast<std::size_t>(w), nullptr); !e.ok()) {
                if (e.status == StageStatus::kError && failed.ok()) failed = e;
                return false;
              }
            }
            return true;
          };
        },
        [&](uint64_t w, uint64_t, uint64_t) { return encodeFault(out->faults[w]); },
        [&](uint64_t w, uint64_t, uint64_t, const ChunkBytes& bytes) {
          return decodeFault(bytes, cells, &out->faults[w]);
        });
    if (!failed.ok()) return failed;
    if (!r.ok()) return r;
    // The other processes hold only the faults they computed: the root goes on alone.
    if (!control.exchange->isRoot()) return {};
  }
  combineWorstCase(table.lattice.cellCount(), out, spec.longevity);
  return {};
}

}  // namespace lc::runtime
