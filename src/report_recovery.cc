#include "src/report_recovery.h"

#include <algorithm>
#include <cmath>

namespace lc::cli {

using runtime::FaultSpec;

namespace {

nlohmann::json faultJson(const FaultSpec& spec, const runtime::FaultRecovery& rec) {
  nlohmann::json f;
  f["name"] = spec.name;
  f["kind"] = spec.kind == FaultSpec::Kind::kFrozen ? "frozen" : "static";
  nlohmann::json joints = nlohmann::json::array();
  for (int j : spec.frozen) joints.push_back(j + 1);
  f["joints"] = joints;
  f["applicable"] = rec.applicable;
  f["components"] = rec.components;
  double sum = 0;  // in cell id order: the same sum for any thread count
  uint64_t n = 0;
  for (double L : rec.L) {
    if (std::isnan(L)) continue;
    sum += L;
    ++n;
  }
  f["mean_L"] = n > 0 ? nlohmann::json(sum / static_cast<double>(n)) : nlohmann::json(nullptr);
  return f;
}

nlohmann::json histogramJson(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                             const runtime::RecoveryResult& result) {
  const double lo = 0, hi = spec.horizon;
  const double width = (hi - lo) / kLwHistogramBins;
  std::vector<uint64_t> counts(kLwHistogramBins, 0);
  uint64_t cells = 0, at_goal = 0, none = 0;
  for (std::size_t c = 0; c < result.Lw.size(); ++c) {
    const double lw = result.Lw[c];
    if (std::isnan(lw)) {
      if (table.inside(static_cast<runtime::CellId>(c))) ++none;
      continue;
    }
    ++cells;
    if (lw >= spec.horizon - spec.goal_tol) ++at_goal;
    const double u = std::floor((lw - lo) / width);
    counts[static_cast<std::size_t>(std::clamp(u, 0.0, kLwHistogramBins - 1.0))] += 1;
  }
  return {{"lo", lo}, {"hi", hi}, {"bins", kLwHistogramBins}, {"counts", counts},
          {"cells", cells}, {"at_goal", at_goal}, {"no_fault_applicable", none}};
}

}  // namespace

nlohmann::json recoveryReportJson(const runtime::CompiledSpec& spec,
                                  const runtime::CellTable& table,
                                  const runtime::RecoveryResult& result) {
  nlohmann::json faults = nlohmann::json::array();
  for (std::size_t w = 0; w < spec.faults.size(); ++w) {
    faults.push_back(faultJson(spec.faults[w], result.faults[w]));
  }
  return {{"faults", faults}, {"Lw_histogram", histogramJson(spec, table, result)}};
}

uint64_t recoveryResultBytes(const runtime::RecoveryResult& result) {
  uint64_t bytes = result.Lw.size() * sizeof(double) + result.worst_fault.size() * sizeof(int16_t);
  for (const runtime::FaultRecovery& f : result.faults) {
    bytes += f.next.size() * sizeof(int32_t) + (f.L.size() + f.L_lo.size()) * sizeof(double);
  }
  return bytes;
}

nlohmann::json recoveryStageJson(const runtime::RecoveryResult& result, uint64_t store_bytes) {
  const double cell_faults =
      static_cast<double>(result.Lw.size()) * static_cast<double>(result.faults.size());
  return {{"recovery_stage",
           {{"result_bytes", recoveryResultBytes(result)},
            {"store_bytes", store_bytes},
            {"store_bytes_per_cell_fault",
             cell_faults > 0 ? nlohmann::json(store_bytes / cell_faults) : nullptr}}}};
}

}  // namespace lc::cli
