#pragma once
// arm.svg: the arm as a stick figure (the origins of frame(q, 0..n), joined) in a top view (x-y)
// and a side view (x-z), each at one scale for both of its axes, in mm: at the FT path's start,
// faintly at a few configurations along the FT path, and at the end of the worst fault's
// recovery motion from the start cell (docs/semantics.md 5: the target cell's centre, the frozen
// joints held at their start values). The link origins come from lang::CompileResult::frames_tape,
// the robot's forward kinematics as the compiler lowered it (the stages' tape has the tool point
// only). Plain SVG 1.1, like fig4.svg.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/paths/ft_paths.h"
#include "runtime/paths/trajectory.h"
#include "runtime/recovery/recovery_result.h"
#include "runtime/time/time_paths.h"

namespace lc::cli {

/// What arm.svg draws (configurations in radians, one value per task joint).
struct ArmPicture {
  std::vector<double> start;   ///< where both motions start (paths.motion_start)
  bool start_snapped = false;  ///< the path's start was snapped into an inside cell
  std::vector<std::vector<double>>
      along;                         ///< FT path configurations after the start (the end last)
  std::vector<double> recovery_end;  ///< empty: no recovery motion drawn (`notes` say why)
  std::string recovery_label;        ///< "frozen(2): end of its recovery motion, 3 steps"
  std::vector<std::string> notes;    ///< what is missing and why, said under the title
  std::vector<double> along_times;   ///< time-extended: the task's time of each `along`
};

/// The picture of a time-free run: the start (`paths.motion_start`), the FT path (at most 8
/// configurations: trajectory points when there is a trajectory, else the path's cells'
/// configurations), the worst fault's recovery end from the start cell.
ArmPicture armPicture(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice,
                      const runtime::RecoveryResult& recovery, const runtime::PathsResult& paths,
                      const runtime::Trajectory* trajectory);

/// The picture of a time-extended run: the start, the FT path at most 8 configurations along
/// its slice-timed trajectory (else its steps), each labelled with its time in `along_times`;
/// no recovery motion (notes say so, and that obstacles and windows, being constraints, are not
/// drawn).
ArmPicture armPictureTime(const runtime::TimePathsResult& paths,
                          const runtime::Trajectory* trajectory);

/// The origins of frames 0..n at q (mm, base frame) from `frames` (CompileResult::frames_tape);
/// false if it has no outputs (no robot), q has not one value per variable, or a value is not
/// finite.
bool frameOrigins(const runtime::Tape& frames, std::span<const double> q,
                  std::vector<std::array<double, 3>>* origins);

/// The figure. `frames`: CompileResult::frames_tape of a spec with a robot.
std::string armSvg(const runtime::CompiledSpec& spec, const runtime::Tape& frames,
                   const ArmPicture& picture);

}  // namespace lc::cli
