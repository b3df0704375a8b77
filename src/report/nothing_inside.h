#pragma once
// Why nothing near the start is inside (docs/decomposition.md): per literal, in how many cells
// that are not inside it was the deciding one (the largest margin at the point of the largest
// phi found), the joints it depends on, and the hints that follow from the counts.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"

namespace lc::cli {

struct DecidingLiteral {
  uint32_t node = 0;  ///< in spec.task
  std::string text, where;
  uint64_t cells = 0;
  std::vector<std::string> joints;  ///< the task joints its h depends on
};

/// The literals that decided at least one cell, most cells first (ties: formula order).
std::vector<DecidingLiteral> decidingLiterals(const runtime::CompiledSpec& spec,
                                              const runtime::DecomposeStats& stats);

/// What to change, from the verdict counts and the deciding literals.
std::vector<std::string> nothingInsideHints(const runtime::CompiledSpec& spec,
                                            const runtime::DecomposeOptions& options,
                                            const runtime::DecomposeStats& stats,
                                            const std::vector<DecidingLiteral>& literals);

/// results.json `nothing_inside`: {reason, deciding_literals [{literal, where, cells, joints}],
/// hints}.
nlohmann::json nothingInsideJson(const runtime::CompiledSpec& spec,
                                 const runtime::DecomposeOptions& options,
                                 const runtime::DecomposeStats& stats, const std::string& reason);

/// The same for the terminal: one line per deciding literal, then the hints.
std::string nothingInsideText(const runtime::CompiledSpec& spec,
                              const runtime::DecomposeOptions& options,
                              const runtime::DecomposeStats& stats);

}  // namespace lc::cli
