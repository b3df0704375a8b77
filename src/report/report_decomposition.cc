#include "src/report/report_decomposition.h"

#include <fmt/core.h>

#include <cmath>

namespace lc::cli {

namespace {

// JSON has no NaN or infinity: they become null (not computed / no certificate).
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json resultsHeaderJson(const runtime::CompiledSpec& spec) {
  const std::string hash = fmt::format("{:016x}", spec.hash);
  nlohmann::json params = nlohmann::json::array();
  for (const runtime::ParamValue& p : spec.params) {
    nlohmann::json j = {
        {"name", p.name},
        {"value", p.value.size() == 1 ? nlohmann::json(p.value[0]) : nlohmann::json(p.value)},
        {"overridden", p.overridden}};
    if (!p.computed.empty()) {
      j["computed"] = {
          {"by", p.computed}, {"bound", p.bound}, {"certified", p.certified}, {"at_deg", p.at_deg}};
    }
    params.push_back(std::move(j));
  }
  return {{"spec", {{"name", spec.name}, {"path", spec.source_path}, {"hash", hash}}},
          {"n_d", ndJson(spec.grid)},
          {"params", std::move(params)}};
}

nlohmann::json ndJson(const runtime::GridSpec& grid) {
  return grid.byJoint() ? nlohmann::json(grid.n_d_joints) : nlohmann::json(grid.n_d);
}

nlohmann::json latticeJson(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice) {
  nlohmann::json axes = nlohmann::json::array();
  for (int j = 0; j < lattice.dims(); ++j) {
    const runtime::LatticeAxis& ax = lattice.axis(j);
    // Degrees from the lattice index (Lattice::planeDeg), so that round edges stay round.
    axes.push_back({{"joint", spec.joints[j].name},
                    {"lo_deg", lattice.planeDeg(j, ax.k0)},
                    {"width_deg", 360.0 / ax.n_d},
                    {"count", ax.count},
                    {"k0", ax.k0},
                    {"origin_deg", lattice.originDeg()},
                    {"wraps", ax.wraps}});  // a continuous joint (docs/semantics.md 3)
  }
  return axes;
}

const char* containmentModeName(runtime::ContainmentMode mode) {
  return mode == runtime::ContainmentMode::kFast ? "fast" : "certified";
}

void addDecompositionReport(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                            const runtime::DecomposeOptions& options,
                            const runtime::DecomposeStats& stats, nlohmann::json* results) {
  nlohmann::json& r = *results;
  r["cells"] = {{"in_limits", stats.in_limits},
                {"inside", stats.inside},
                {"outside", stats.outside},
                {"mixed", stats.mixed},
                {"unknown", stats.unknown}};
  r["lattice"] = latticeJson(spec, table.lattice);
  const bool certified = options.containment.mode == runtime::ContainmentMode::kCertified;
  r["containment"] = {
      {"mode", containmentModeName(options.containment.mode)},
      {"split_depth", certified ? nlohmann::json(options.containment.split_depth) : nullptr},
      {"certified_gap", number(stats.containment_gap)},
      {"unknown", stats.unknown},
      {"boxes", stats.boxes},
      {"failed_nlopt_runs", stats.failed_nlopt_runs}};
  r["util_bounds"] = {{"certified_gap_lo", number(stats.util_lo_gap)},
                      {"certified_gap_hi", number(stats.util_hi_gap)},
                      {"undecided_cells", stats.util_undecided},
                      {"util_lo", options.certify_util ? "proven lower bound of the cell minimum"
                                                       : "optimiser's value (not proved)"},
                      {"util_lo_from_bound",
                       options.certify_util ? nlohmann::json(stats.util_lo_from_bound) : nullptr}};
  r["memory"] = {{"cell_table_bytes_per_cell", stats.table_bytes_per_cell}};
}

}  // namespace lc::cli
