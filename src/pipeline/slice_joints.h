#pragma once
// --slice-joints J1,J2 resolved against the spec: which two task joints slice.svg spans.

#include <string>
#include <utility>
#include <vector>

#include "ir/compiled_spec.h"

namespace lc::cli {

/// The two joints `words` name: robot joint numbers (1-based, as in the spec's `joints`
/// clause) or joint names, each a task joint, two different ones. Returns the 0-based task
/// joints (a < b); false with *error ("--slice-joints: ...") on anything else, a spec with
/// fewer than two task joints included.
bool resolveSliceJoints(const runtime::CompiledSpec& spec, const std::vector<std::string>& words,
                        std::pair<int, int>* axes, std::string* error);

}  // namespace lc::cli
