#include "src/report/report_recovery.h"

#include <algorithm>
#include <cmath>

namespace lc::cli {

using runtime::FaultSpec;

namespace {

/// The mean of L (or L_lo) over the cells with a value, from the sum in cell id order (the same
/// for any thread count); null when no cell has one.
nlohmann::json meanOf(double sum, uint64_t n) {
  return n > 0 ? nlohmann::json(sum / static_cast<double>(n)) : nlohmann::json(nullptr);
}

/// The warning of a static fault that no inside cell survives, "" otherwise.
std::string noSurvivorWarning(const FaultSpec& spec, const runtime::FaultMotions& rec) {
  if (spec.kind != FaultSpec::Kind::kStatic || rec.applicable > 0 || rec.violated == 0) return "";
  return (spec.where.empty() ? "" : spec.where + ": ") + "fault '" + spec.name +
         "' leaves no inside cell: its constraints cannot be shown to hold on any of the " +
         std::to_string(rec.violated) +
         " inside cells (always false, or an equality with no interior), so L = 0 and L_w = 0 "
         "everywhere";
}

nlohmann::json faultJson(const FaultSpec& spec, const runtime::FaultMotions& rec) {
  nlohmann::json f;
  f["name"] = spec.name;
  f["kind"] = spec.kind == FaultSpec::Kind::kFrozen ? "frozen" : "static";
  nlohmann::json joints = nlohmann::json::array();
  for (int j : spec.frozen) joints.push_back(j + 1);
  f["joints"] = joints;
  f["applicable"] = rec.applicable;
  f["violated"] = rec.violated;
  f["components"] = rec.components;
  f["mean_L"] = meanOf(rec.sum_L, rec.applicable + rec.violated);
  f["mean_L_lo"] = meanOf(rec.sum_L_lo, rec.applicable + rec.violated);
  const std::string warning = noSurvivorWarning(spec, rec);
  f["warning"] = warning.empty() ? nlohmann::json(nullptr) : nlohmann::json(warning);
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
  return {{"lo", lo},       {"hi", hi},           {"bins", kLwHistogramBins},   {"counts", counts},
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
  return {{"longevity", spec.longevity == runtime::Longevity::kGuaranteed ? "guaranteed" : "paper"},
          {"faults", faults},
          {"Lw_histogram", histogramJson(spec, table, result)}};
}

std::vector<std::string> recoveryWarnings(const runtime::CompiledSpec& spec,
                                          const runtime::RecoveryResult& result) {
  std::vector<std::string> out;
  for (std::size_t w = 0; w < spec.faults.size() && w < result.faults.size(); ++w) {
    std::string m = noSurvivorWarning(spec.faults[w], result.faults[w]);
    if (!m.empty()) out.push_back(std::move(m));
  }
  return out;
}

std::string violatedFaultLines(const runtime::CompiledSpec& spec,
                               const runtime::RecoveryResult& result) {
  std::string out;
  for (std::size_t w = 0; w < spec.faults.size() && w < result.faults.size(); ++w) {
    if (spec.faults[w].kind != FaultSpec::Kind::kStatic) continue;
    const runtime::FaultMotions& f = result.faults[w];
    out += "  " + spec.faults[w].name + ": violates the task at once in " +
           std::to_string(f.violated) + " of " + std::to_string(f.violated + f.applicable) +
           " inside cells (L = 0 there)\n";
  }
  return out;
}

uint64_t recoveryResultBytes(const runtime::RecoveryResult& result) {
  uint64_t bytes = result.Lw.size() * sizeof(double) + result.worst_fault.size() * sizeof(int16_t);
  for (const runtime::FaultMotions& f : result.faults) bytes += f.bytes();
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
