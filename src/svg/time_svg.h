#pragma once
// The pictures of a time-extended run (docs/time.md):
//  - fig4.svg: U and L_w against time along the FT and JI paths (the paper's Fig. 4 with the
//    time axis: one point per slice, at the slice's middle);
//  - time.svg: one joint against time, the joint the FT path moves most. Column k is slice k;
//    its cells are the q-cells that share the FT path's cell of slice k in every other joint
//    (after the path's last slice, its last cell), coloured by L_w when inside, grey when
//    outside or unknown; the FT path (cell centres) and the JI baseline (its samples) on top.
//    Where an obstacle passes, the column turns grey and the path steps around it.

#include <string>

#include "ir/compiled_spec.h"
#include "runtime/exec/run_control.h"
#include "runtime/time/time_run.h"

namespace lc::cli {

using runtime::TimeRun;

std::string timeFig4Svg(const runtime::CompiledSpec& spec, const TimeRun& r);

/// The joint time.svg shows: the one whose lattice index the FT path changes most (first on
/// ties); without an FT path, the task joint with the most cells (first on ties).
int timeSvgJoint(const runtime::TimeTable& table, const runtime::TimePathsResult& paths);

/// The figure; "" when `control` (may be null) asks to stop while the cells are drawn.
std::string timeSvg(const runtime::CompiledSpec& spec, const TimeRun& r,
                    const runtime::RunControl* control = nullptr);

}  // namespace lc::cli
