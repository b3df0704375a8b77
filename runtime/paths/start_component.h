#pragma once
// V0 within the start's component of the face graph (docs/semantics.md 6, revised): a robot
// cannot leave the component of inside cells it starts in, so the FT path goes to the cells of
// maximal perf there. When a better perf lies in another component, the reports say so.

#include <cstdint>
#include <span>
#include <vector>

#include "ir/units.h"
#include "runtime/cells/lattice.h"

namespace lc::runtime {

/// One component of the face graph over the vertices (perf not NaN): its size and max perf.
struct ComponentFacts {
  uint64_t cells = 0;
  double max_perf = kNaN;
};

/// The component of `start` (a vertex); *mark (sized like perf, zeroed by the caller or null)
/// gets 1 at each of its cells.
ComponentFacts componentOf(const Lattice& lattice, std::span<const double> perf, CellId start,
                           std::vector<uint8_t>* mark);

struct StartComponentV0 {
  std::vector<uint32_t> v0;  ///< ascending: the component's cells within tol of its max perf
  ComponentFacts start;      ///< the start's component
  /// The best perf outside the start's component when it beats the start's by more than tol
  /// (else NaN), and the size of the component of the lowest cell that has it (else 0).
  double elsewhere_perf = kNaN;
  uint64_t elsewhere_cells = 0;
};

/// V0 of a path from `start` (an inside cell) without a named end; `tol` is the spec's
/// goal_tol (ties within it all count).
StartComponentV0 startComponentV0(const Lattice& lattice, std::span<const double> perf,
                                  CellId start, double tol);

}  // namespace lc::runtime
