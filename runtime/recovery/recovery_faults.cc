// computeRecovery over the spec's fault list, and FCT|w of a static fault (docs/semantics.md 4):
// one more containment pass over the inside cells, with the same engine and mode as the task's
// decomposition. The slice algorithms themselves are in recovery.cc.
#include <string>
#include <vector>

#include "runtime/cells/containment.h"
#include "runtime/recovery/recovery.h"
#include "runtime/exec/work_pool.h"

namespace lc::runtime {

namespace {
constexpr uint64_t kChunk = 64;  // cells per work item: small enough to balance, cancel quickly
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
  ProgressCounter progress(control, "recovery", total);
  RecoveryWorkspace workspace(table);
  out->faults.assign(spec.faults.size(), FaultRecovery{});
  for (std::size_t w = 0; w < spec.faults.size(); ++w) {
    const FaultSpec& f = spec.faults[w];
    StageResult r;
    if (f.kind == FaultSpec::Kind::kFrozen) {
      r = recoverFrozen(table, f.frozen, control, &out->faults[w], &progress, &workspace);
    } else {
      std::vector<uint8_t> region;
      r = staticFaultRegion(spec, table, f, options.containment, control, &region);
      if (r.ok()) r = recoverInRegion(table, region, control, &out->faults[w], &progress,
                            &workspace);
    }
    if (!r.ok()) {
      if (r.status == StageStatus::kError) r.message += " (fault '" + f.name + "')";
      return r;
    }
  }
  combineWorstCase(table.lattice.cellCount(), out, spec.longevity);
  progress.finish();
  return {};
}

}  // namespace lc::runtime
