// computeRecovery over the spec's fault list, and FCT|w of a static fault (docs/semantics.md 4):
// one more containment pass over the inside cells, with the same engine and mode as the task's
// decomposition. The slice algorithms themselves are in recovery.cc.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/cells/containment.h"
#include "runtime/exec/bytes.h"
#include "runtime/exec/parallel_chunks.h"
#include "runtime/exec/work_pool.h"
#include "runtime/recovery/recovery.h"

namespace lc::runtime {

namespace {
constexpr uint64_t kChunk = 64;  // cells per work item: small enough to balance, cancel quickly

/// A fault's recovery for the other processes (FaultMotions as kept): the codes, the targets
/// with their L and L_lo, the counts (the root's combineWorstCase sums them). About 1 byte per
/// cell.
ChunkBytes encodeFault(const FaultMotions& f) {
  ByteWriter w;
  w.put<uint64_t>(f.code.size());
  w.putBytes(f.code.data(), f.code.size());
  w.put<uint64_t>(f.targets.size());
  for (std::size_t k = 0; k < f.targets.size(); ++k) {
    w.put<uint32_t>(f.targets[k]);
    w.put<double>(f.target_L[k]);
    w.put<double>(f.target_L_lo[k]);
  }
  w.put<uint32_t>(f.components);
  w.put<uint64_t>(f.applicable);
  w.put<uint64_t>(f.violated);
  return std::move(w.bytes());
}

bool decodeFault(const ChunkBytes& bytes, std::size_t cells, FaultMotions* f) {
  ByteReader r(bytes, 0);
  if (r.get<uint64_t>() != cells) return false;
  const std::string_view code = r.getBytes(cells);
  if (!r.ok()) return false;
  f->code.assign(code.begin(), code.end());
  const auto n_targets = r.get<uint64_t>();
  if (!r.ok() || n_targets > cells) return false;
  f->targets.resize(n_targets);
  f->target_L.resize(n_targets);
  f->target_L_lo.resize(n_targets);
  for (std::size_t k = 0; k < n_targets && r.ok(); ++k) {
    f->targets[k] = r.get<uint32_t>();
    f->target_L[k] = r.get<double>();
    f->target_L_lo[k] = r.get<double>();
    if (f->targets[k] >= cells || f->code[f->targets[k]] != kCodeTarget ||
        (k > 0 && f->targets[k] <= f->targets[k - 1])) {
      return false;
    }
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
          const ContainmentVerdict v = w.engine->classifyInside(fault.constraint, w.box, &control);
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
  auto workspace = std::make_unique<RecoveryWorkspace>(table);  // freed before the worst case
  out->faults.assign(spec.faults.size(), FaultMotions{});
  // One fault: its slices in parallel (control.threads), `progress` counting them, written
  // straight into the codes and targets kept.
  const auto recoverFault = [&](std::size_t w, ProgressCounter* progress) {
    const FaultSpec& f = spec.faults[w];
    StageResult r;
    FaultMotions* kept = &out->faults[w];
    if (f.kind == FaultSpec::Kind::kFrozen) {
      r = recoverFrozen(table, f.frozen, control, kept, progress, workspace.get());
    } else {
      std::vector<uint8_t> region;
      r = staticFaultRegion(spec, table, f, options.containment, control, &region);
      if (r.ok()) r = recoverInRegion(table, region, control, kept, progress, workspace.get());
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
    // writing the faults costs more than computing them again (docs/scaling.md).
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
  workspace.reset();
  combineWorstCase(table.lattice, out, spec.longevity);
  return {};
}

}  // namespace lc::runtime
