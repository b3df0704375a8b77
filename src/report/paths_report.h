#pragma once
// The paths stage in files (docs/paths.md): "ft_path", "ji_path", "summary" and the
// stage's details for results.json, ft_path.csv / ji_path.csv, and the terminal comparison
// with the paper's section 5 figures. Numbers are written in shortest round-trip form.

#include <nlohmann/json.hpp>
#include <string>

#include "ir/compiled_spec.h"
#include "runtime/paths/ft_paths.h"

namespace lc::cli {

/// Radians as degrees for a file: the shortest decimal (up to 9 places) whose radians, as the
/// language converts them (deg * pi / 180), are `rad` itself, else rad * 180 / pi. A typed
/// 15 deg prints 15, not 14.999999999999998, and every printed value reads back to the same
/// radians.
double printDegrees(double rad);
/// printDegrees, but a decimal whose radians are within `ulps` units in the last place of `rad`
/// also counts: a lattice plane computed from the lattice's origin and width (150 deg as
/// 2.617993877991494, not radians(150)) prints 150.
double printDegreesNear(double rad, int ulps);

/// One step as JSON: "step" (1-based), "cell", "x", "q_deg" (cell centre), "sample_q_deg",
/// "in_cell", "util" (= util_lo), "util_hi", "Lw", "perf", "worst_fault",
/// "recovery_endpoint" {"cell", "q_deg", "hops", "position"} and "position" (mm, when known).
/// NaN values are null.
nlohmann::json stepJson(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice,
                        const runtime::PathStep& step, int index);

/// The FT motion's end (docs/paths.md): {"from", "q_deg", "util", "goal_reached", "util_gap",
/// "Lw", "position", "goal_distance_mm"}; null when there is no FT path.
nlohmann::json ftEndJson(const runtime::CompiledSpec& spec, const runtime::FtEnd& end);

/// The "summary" object (ft_mean_Lw, ji_mean_Lw, max_Lw_gap, max_Lw_gap_step,
/// ft_first_Lw1_step, ji_first_Lw1_step: 1-based, null if never; and more), without timings.
nlohmann::json summaryJson(const runtime::CompiledSpec& spec, const runtime::PathsResult& r);

/// Adds "ft_path", "ji_path", "summary", "paths" (start, V0, JI target, messages) to `out`.
void addPathsJson(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice,
                  const runtime::PathsResult& r, nlohmann::json* out);

/// results.json paths.paper_comparison: null when the spec declares no reproduction, else
/// {"declared", "where", "shown", "differences"} (src/report/paper_experiment.h).
nlohmann::json paperComparisonJson(const runtime::CompiledSpec& spec);

/// CSV of a path: header step,cell,q1_deg..qn_deg,sample_q1_deg..sample_qn_deg,in_cell,
/// violates,sample_util,snap_distance_deg,util,util_hi,Lw,perf,worst_fault,
/// endpoint_cell,endpoint_hops,endpoint_q1_deg..endpoint_qn_deg (+ x_mm,y_mm,z_mm and
/// endpoint_x_mm.. when the spec has positions). Empty fields where a value is undefined.
std::string pathCsv(const runtime::CompiledSpec& spec, const std::vector<runtime::PathStep>& p);

/// The terminal comparison of FT and JI (a fixed-width table), with the paper's figures beside
/// them only for the paper's experiment; a spec that declares it but differs gets the reasons.
std::string comparisonTable(const runtime::CompiledSpec& spec, const runtime::PathsResult& r);

}  // namespace lc::cli
