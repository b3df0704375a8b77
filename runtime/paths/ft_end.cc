#include "runtime/paths/ft_end.h"

#include <cmath>

namespace lc::runtime {

FtEnd describeFtEnd(const CompiledSpec& spec, const Lattice& lattice, CellId last_cell,
                    const std::vector<double>& named_end, double last_Lw, PositionProbe& probe) {
  FtEnd e;
  e.known = true;
  e.from_spec = !named_end.empty();
  e.q = named_end;
  if (!e.from_spec) {
    e.q.resize(static_cast<std::size_t>(lattice.dims()));
    lattice.centre(last_cell, e.q);
    e.centre_deg.resize(e.q.size());
    lattice.centreDeg(last_cell, e.centre_deg);
  }
  TaskProbe task(spec);
  task.violates(e.q, &e.util);  // the end lies in an inside cell: only its utility is read
  e.goal_reached = e.util >= spec.horizon - spec.goal_tol;
  e.Lw = last_Lw;
  e.position = probe.at(e.q);
  if (spec.report.goal_mm && e.position) {
    const auto& x = *e.position;
    const auto& g = *spec.report.goal_mm;
    e.goal_distance_mm = std::hypot(x[0] - g[0], x[1] - g[1], x[2] - g[2]);
  }
  return e;
}

}  // namespace lc::runtime
