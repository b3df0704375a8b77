#include "runtime/paths/start_component.h"

#include <cmath>
#include <deque>

#include "runtime/paths/ft_dijkstra.h"

namespace lc::runtime {

ComponentFacts componentOf(const Lattice& lattice, std::span<const double> perf, CellId start,
                           std::vector<uint8_t>* mark) {
  std::vector<uint8_t> own;
  std::vector<uint8_t>& seen = mark ? *mark : own;
  if (seen.size() != perf.size()) seen.assign(perf.size(), 0);
  ComponentFacts f;
  std::deque<CellId> queue{start};
  seen[start] = 1;
  f.max_perf = perf[start];
  std::vector<uint32_t> nb(static_cast<std::size_t>(2 * lattice.dims()));
  const NeighbourFn next = latticeNeighbours(lattice);
  while (!queue.empty()) {
    const CellId c = queue.front();
    queue.pop_front();
    ++f.cells;
    f.max_perf = std::max(f.max_perf, perf[c]);
    const int deg = next(c, nb.data());
    for (int i = 0; i < deg; ++i) {
      const CellId w = nb[static_cast<std::size_t>(i)];
      if (seen[w] || std::isnan(perf[w])) continue;
      seen[w] = 1;
      queue.push_back(w);
    }
  }
  return f;
}

StartComponentV0 startComponentV0(const Lattice& lattice, std::span<const double> perf,
                                  CellId start, double tol) {
  StartComponentV0 r;
  std::vector<uint8_t> mark(perf.size(), 0);
  r.start = componentOf(lattice, perf, start, &mark);
  CellId best_elsewhere = kNoCell;
  for (std::size_t c = 0; c < perf.size(); ++c) {
    if (std::isnan(perf[c])) continue;
    if (mark[c]) {
      if (perf[c] >= r.start.max_perf - tol) r.v0.push_back(static_cast<uint32_t>(c));
    } else if (perf[c] > r.start.max_perf + tol &&
               (best_elsewhere == kNoCell || perf[c] > perf[best_elsewhere])) {
      best_elsewhere = static_cast<CellId>(c);  // the lowest id of the best value
    }
  }
  if (best_elsewhere != kNoCell) {
    r.elsewhere_perf = perf[best_elsewhere];
    r.elsewhere_cells = componentOf(lattice, perf, best_elsewhere, nullptr).cells;
  }
  return r;
}

}  // namespace lc::runtime
