#pragma once
// The data report.html shows (docs/outputs.md, "report.html"), as one JSON object built from a
// run's results as its files hold them: results.json, ft_trajectory.json and the stored
// recovery motions (read with the code `lcrun query` answers with, so a recovery motion on the
// page is the one `lcrun query --trajectory` writes). The robot's frame origins are computed
// here for every configuration the page draws, so the page does no kinematics. Nothing in it
// depends on the thread count or the clock: the page is the same for any --threads.

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"

namespace lc::cli {

/// The origins of frames 0..n at q (radians; mm, base frame), false where they are not finite.
using FrameOriginsFn =
    std::function<bool(std::span<const double> q, std::vector<std::array<double, 3>>* origins)>;

/// What the run's cell table says of one cell, for the heat map.
struct CellFacts {
  std::string verdict;  ///< "inside", "outside", "unknown"
  double util_lo = 0;   ///< NaN unless inside
  double util_hi = 0;
};
using CellFactsFn = std::function<CellFacts(runtime::CellId cell)>;

/// The inputs, each optional but `results`.
struct ReportSources {
  const nlohmann::json* results = nullptr;        ///< results.json
  const nlohmann::json* ft_trajectory = nullptr;  ///< ft_trajectory.json; null: none written
  const runtime::RecoveryStore* store = nullptr;  ///< the time-free recovery motions
  const runtime::TimeRecoveryStore* time_store = nullptr;  ///< a time-extended run's
  FrameOriginsFn frames;                                   ///< empty: the spec has no robot model
  std::string no_robot;                                    ///< why there are no frames
  std::array<double, 3> goal_mm{};                         ///< settings { goal }, when has_goal
  bool has_goal = false;
  CellFactsFn cells;          ///< empty: verdicts from the store only, no util
  std::string cells_missing;  ///< why `cells` is empty
};

/// The page's data: "spec", "facts" (results.json without its "run" object), "joints", "robot",
/// "ft" and "ji" (steps and the timed motion with frame origins), "recovery" (per FT step and
/// fault: L, L_lo, the waypoints of the recovery motion, their frame origins), "heat" (the
/// slice through the FT path's start cell: per cell verdict, util, L_w, worst fault; the path
/// on it), "time" (a time-extended run: per slice the heat map through the FT path's cell there,
/// and the FT and JI steps' frame origins), "faults", "limits" (what the page does not show).
nlohmann::json reportData(const ReportSources& sources);

}  // namespace lc::cli
