#pragma once
// The answer of `lcrun query` from a stored recovery file, built in one place for the program
// (src/cli/cmd_query.cc) and the Python module (Run.query): which fault a name means, which cell a
// configuration lies in, and the recovery motion as JSON (docs/semantics.md 5, 9).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "runtime/paths/trajectory.h"
#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"

namespace lc::cli {

/// The index in `fault_names` of the fault `name` means (spaces ignored, frozen joints in any
/// order: "frozen(3, 2)" is frozen(2,3)), else -1 with *error "unknown fault '...'; did you mean
/// '...'? (faults in this file: ...)".
int findStoredFault(const std::vector<std::string>& fault_names, const std::string& name,
                    std::string* error);

/// The cell of `lattice` holding at_deg (one angle in degrees per axis), else kNoCell with
/// *error "the point (...) deg lies in no cell of the lattice: joint j at ... is outside ...".
runtime::CellId cellAtDeg(const runtime::Lattice& lattice, const std::vector<double>& at_deg,
                          std::string* error);

/// The time-free answer for fault w from `cell` (the cell holding at_deg): fault, at_deg,
/// cell, frozen_joints, violated, L, L_lo and their meanings, cells, q_deg (waypoints, the
/// frozen joints held at at_deg), steps, target. *path gets the stored motion. False with
/// *error when the fault is not applicable at the cell (it is not inside the task).
bool timeFreeQueryAnswer(const runtime::RecoveryStore& store, int w, runtime::CellId cell,
                         const std::vector<double>& at_deg, nlohmann::json* answer,
                         runtime::StoredPath* path, std::string* error);

/// The stored motion `p` of fault w as a timed joint trajectory (docs/trajectories.md): from
/// at_deg through its cells to the target's centre, the frozen joints held at their at_deg
/// values (docs/semantics.md 5). What `lcrun query --trajectory` writes and report.html plays.
runtime::StageResult recoveryTrajectory(const runtime::RecoveryStore& store, int w,
                                        const runtime::StoredPath& p,
                                        const std::vector<double>& at_deg,
                                        const runtime::TrajectoryOptions& options,
                                        runtime::Trajectory* traj);

/// The time-extended answer at time t (>= 0) for fault w from `cell`: the space-time cell, its
/// status, U, L_w and the motion as (cell, slice) hops. False with *error when t is after the
/// horizon ("<t_text> is after the horizon of this run: ...") or the fault is not applicable.
bool timeQueryAnswer(const runtime::TimeRecoveryStore& store, int w, runtime::CellId cell, double t,
                     const std::string& t_text, const std::vector<double>& at_deg,
                     nlohmann::json* answer, std::string* error);

/// A query without --fault: the time-free cell's verdict as the file records it ("inside", or
/// "not inside" with the nearest inside cell), and inside: L_w and the worst fault (eq. 8),
/// Lw_lo and its fault (the guaranteed figure); perf null (results.json has it).
nlohmann::json timeFreeStatusAnswer(const runtime::RecoveryStore& store, runtime::CellId cell,
                                    const std::vector<double>& at_deg);

/// A query without --fault at time t: the space-time cell, its verdict, and inside: U, L_w and
/// the worst fault. False with *error when t is after the horizon.
bool timeStatusAnswer(const runtime::TimeRecoveryStore& store, runtime::CellId cell, double t,
                      const std::string& t_text, const std::vector<double>& at_deg,
                      nlohmann::json* answer, std::string* error);

}  // namespace lc::cli
