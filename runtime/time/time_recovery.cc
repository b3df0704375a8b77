#include "runtime/time/time_recovery.h"

#include <chrono>

#include "runtime/time/time_decompose.h"

namespace lc::runtime {

namespace {

std::vector<uint8_t> insideMask(const TimeTable& table) {
  std::vector<uint8_t> m(table.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = table.status[i] == CellStatus::kInside;
  return m;
}

StageResult stoppedResult(const RunControl& control) {
  const bool cancelled = control.cancel && control.cancel->load();
  return {cancelled ? StageStatus::kCancelled : StageStatus::kTimeLimit,
          std::string("time-extended recovery") +
              (cancelled ? " interrupted" : " stopped by the time limit")};
}

}  // namespace

uint64_t movableJoints(const FaultSpec& fault, int dims) {
  uint64_t m = dims >= 64 ? ~0ull : (1ull << dims) - 1;
  if (fault.kind == FaultSpec::Kind::kFrozen) {
    for (int j : fault.frozen) m &= ~(1ull << j);
  }
  return m;
}

StageResult computeTimeRecovery(const CompiledSpec& spec, const TimeTable& table,
                                const DecomposeOptions& options, const RunControl& control,
                                TimeRecoveryResult* out) {
  const auto t0 = std::chrono::steady_clock::now();
  *out = TimeRecoveryResult();
  const int dims = table.lattice.dims();
  const std::vector<uint8_t> inside = insideMask(table);
  const uint64_t all = ~0ull;  // no fault: every joint moves
  const uint64_t total = spec.faults.size() + 1;
  if (control.progress) control.progress("recovery", 0, total);
  if (!sliceRecursion(table.lattice, table.n_t, inside, all, control, &out->U)) {
    return stoppedResult(control);
  }
  out->lw_last = out->U.last;
  out->worst.assign(table.size(), -1);
  for (std::size_t f = 0; f < spec.faults.size(); ++f) {
    if (control.progress) control.progress("recovery", f + 1, total);
    const FaultSpec& fault = spec.faults[f];
    TimeFault tf;
    if (fault.kind == FaultSpec::Kind::kFrozen) {
      if (!sliceRecursion(table.lattice, table.n_t, inside, movableJoints(fault, dims), control,
                          &tf.rec)) {
        return stoppedResult(control);
      }
    } else {
      std::vector<uint8_t> region;
      if (StageResult r =
              classifyFaultRegion(spec, fault.constraint, table, options, control, &region);
          !r.ok()) {
        return r;
      }
      if (!sliceRecursion(table.lattice, table.n_t, region, movableJoints(fault, dims), control,
                          &tf.rec)) {
        return stoppedResult(control);
      }
      for (StId s = 0; s < table.size(); ++s) {
        if (inside[s] && !region[s]) {
          ++tf.violated;
          tf.violated_slice0 += s < table.qCells();
        }
      }
    }
    // eq. 8: L_w = min over faults (the first on ties); every fault applies at every inside
    // cell (a violated one with L = 0).
    for (StId s = 0; s < table.size(); ++s) {
      if (!inside[s]) continue;
      const int16_t l = tf.rec.last[s];
      if (out->worst[s] < 0 || l < out->lw_last[s]) {
        out->lw_last[s] = l;
        out->worst[s] = static_cast<int16_t>(f);
      }
    }
    out->faults.push_back(std::move(tf));
  }
  if (control.progress) control.progress("recovery", total, total);
  out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {};
}

std::vector<StId> followHops(const TimeTable& table, const SliceRecursion& rec, CellId c, int k) {
  std::vector<StId> out;
  StId s = table.id(c, k);
  for (;;) {
    out.push_back(s);
    const int8_t hop = rec.hop[s];
    if (hop == kHopEnd) return out;
    const CellId next = applyMove(table.lattice, table.cellOf(s), hop);
    s = table.id(next, table.sliceOf(s) + 1);
  }
}

}  // namespace lc::runtime
