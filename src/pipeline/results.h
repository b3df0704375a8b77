#pragma once
// results.json for what a run computed (docs/outputs.md): the report sections of src/report/
// in order, and the run's own facts under "run" only; and the choices the pictures and the
// results share (slice.svg's joints, whether arm.svg and slice.svg are drawn).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "src/pipeline/pipeline.h"
#include "src/svg/arm_svg.h"

namespace lc::cli {

/// slice.svg needs a start cell (an FT path, or a start that snapped to an inside cell: the
/// picture then says why there is no path) and at least two task joints (a time-extended run
/// draws time.svg instead).
bool hasSlicePlot(const PipelineRun& run);

/// arm.svg needs the robot's frames (a spec with a robot) and a start (a path block); a
/// time-extended run draws none (docs/paths.md).
bool plansArmPlot(const PipelineRun& run);
/// What arm.svg draws for the run (time-free or time-extended).
ArmPicture runArmPicture(const PipelineRun& run);

/// The two task joints slice.svg spans and how they were chosen (for its subtitle and
/// results.json "slice"): --slice-joints, else sliceAxes through the start cell.
std::pair<std::pair<int, int>, std::string> sliceJoints(const PipelineRun& run);

/// The spec, the decomposition, then (as reached) the faults and longevity, the paths; process
/// facts (timings, threads, memory) under "run" only, so everything else is byte-identical
/// across runs and thread counts.
nlohmann::json buildResults(const PipelineRun& run, uint64_t store_bytes);

}  // namespace lc::cli
