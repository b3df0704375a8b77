#pragma once
// The time-extended decomposition (docs/semantics.md 9, paper 4.1 with the time axis): a
// containment verdict for every space-time cell (c, k), t being one more box variable.
//
// Work per q-cell c, shared by its n_t slices (the formula's literals by TimeUse):
//  - a literal without t is decided once over c and its verdict reused for every slice;
//  - a progress literal a*t + h(q, 0) <= 0 holds on (c, k) iff max_c h(q, 0) + a*t_hi <= 0:
//    one bound of max_c h(q, 0) (a point value and a certified upper bound) decides it for
//    every slice;
//  - only a literal varying otherwise with t is decided per (c, k), over the (q, t) box.
// The verdicts combine through the formula (and: outside if a child is proved to fail on the
// whole box, "not inside" if a point fails a child, inside if all are; or: inside if a child
// is). A cell found not inside is then settled over its (q, t) box (outside by the formula's
// interval bound, mixed by its samples, else unknown: docs/semantics.md 3's four verdicts).
// When the combination leaves (c, k) undecided (an or whose children are all outside or
// unknown, an unknown literal) the whole formula is classified over the (q, t) box by the
// engine of docs/semantics.md 3. Each q-cell's result depends on it alone: identical for any
// thread count.

#include <cstdint>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"
#include "runtime/exec/run_control.h"
#include "runtime/time/time_table.h"

namespace lc::runtime {

struct TimeDecomposeStats {
  uint64_t q_cells = 0, cells = 0, inside = 0, outside = 0, mixed = 0, unknown = 0;
  std::vector<uint64_t> inside_per_slice;
  /// Certified mode: largest (phi upper bound - largest phi found) over the unknown cells
  /// without a violation found; NaN in fast mode.
  double containment_gap = 0;
  uint64_t literal_decisions = 0;  ///< per-literal verdicts computed (all kinds)
  uint64_t varying_decisions = 0;  ///< of which per space-time cell (TimeUse::kVarying)
  /// Interval bounds of a varying literal over a range of slices (one per tree node tested);
  /// a slice proved inside by one is not classified on its own.
  uint64_t varying_range_bounds = 0;
  uint64_t whole_formula_calls = 0;  ///< (c, k) classified as a whole (undecided by literals)
  double seconds = 0;
};

/// Bytes the time-extended pipeline keeps for `space_time_cells` (status; U and L_w; hops and
/// L per fault; a custom perf; the recovery file while writing).
uint64_t estimateTimeBytes(const CompiledSpec& spec, uint64_t space_time_cells);

/// Space-time cells of the spec: q-cells x n_t, saturating; *overflow when over 2^64.
uint64_t spaceTimeCells(const CompiledSpec& spec, bool* overflow);

/// The memory guard, before anything is allocated: kOutOfMemoryBudget with a message naming
/// n_d, n_t, the space-time cell count and the bytes, or ok.
StageResult checkTimeBudget(const CompiledSpec& spec, uint64_t max_memory_bytes, int threads);

/// Classifies spec.task over every space-time cell. On any status but kOk *out is empty.
StageResult decomposeTime(const CompiledSpec& spec, const DecomposeOptions& options,
                          const RunControl& control, TimeTable* out, TimeDecomposeStats* stats);

/// FCT|w of a static fault (its constraint may use t): *region[id] = 1 where (c, k) is inside
/// `table` and the fault's formula is proved (certified) / found (fast) to hold on its box.
StageResult classifyFaultRegion(const CompiledSpec& spec, const Formula& constraint,
                                const TimeTable& table, const DecomposeOptions& options,
                                const RunControl& control, std::vector<uint8_t>* region);

}  // namespace lc::runtime
