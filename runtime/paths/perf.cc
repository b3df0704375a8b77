#include "runtime/paths/perf.h"

#include <array>

#include "runtime/eval/tape_eval.h"

namespace lc::runtime {

StageResult computePerf(const PerfSpec& perf_spec, double horizon, double goal_tol,
                        const CellTable& cells, std::span<const double> Lw,
                        std::vector<double>* perf) {
  const std::size_t n = cells.status.size();
  if (Lw.size() != n) {
    perf->assign(n, std::nan(""));
    return {StageStatus::kError, "perf: Lw has the wrong number of cells"};
  }
  // Lw may be *perf's own array (in place): each cell's Lw is read before its perf is written.
  perf->resize(n);
  if (perf_spec.is_default) {
    for (std::size_t c = 0; c < n; ++c) {
      (*perf)[c] = cells.status[c] != CellStatus::kInside
                       ? std::nan("")
                       : defaultPerf(Lw[c], cells.util_lo[c], horizon, goal_tol);
    }
    return {};
  }
  if (perf_spec.tape.n_vars != 3 || perf_spec.tape.outputs.size() != 1) {
    return {StageStatus::kError, perf_spec.where +
                                     ": perf must be one expression of Lw, util, "
                                     "util_hi"};
  }
  ValueEvaluator eval(perf_spec.tape);
  std::array<double, 3> x{};
  std::array<double, 1> out{};
  for (std::size_t c = 0; c < n; ++c) {
    if (cells.status[c] != CellStatus::kInside) {
      (*perf)[c] = std::nan("");
      continue;
    }
    x = {std::isnan(Lw[c]) ? kLwNoFault : Lw[c], cells.util_lo[c], cells.util_hi[c]};
    eval.eval(x, out);
    if (!std::isfinite(out[0])) {
      return {StageStatus::kError, perf_spec.where + ": perf is not a finite number at cell " +
                                       std::to_string(c) + " (Lw = " + std::to_string(x[0]) +
                                       ", util = " + std::to_string(x[1]) +
                                       ", util_hi = " + std::to_string(x[2]) + ")"};
    }
    (*perf)[c] = out[0];
  }
  return {};
}

}  // namespace lc::runtime
