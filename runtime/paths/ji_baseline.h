#pragma once
// The joint-interpolated (JI) baseline (docs/semantics.md 7): the straight line in joint space
// from the motion's start to the JI target, the best util NLopt finds, sampled as many times
// as the FT path has steps.

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/paths/ft_paths.h"
#include "runtime/paths/probes.h"

namespace lc::runtime {

/// r->ji_target, r->ji (each sample's q, cell, violation and snap) and the baseline's
/// warnings, from r->motion_start and r->perf; r->ji stays empty when a sample cannot snap.
void buildJi(const CompiledSpec& spec, const CellTable& cells, PositionProbe& probe,
             PathsResult* r);

}  // namespace lc::runtime
