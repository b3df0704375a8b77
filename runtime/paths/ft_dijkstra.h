#pragma once
// Multi-source Dijkstra with the sorted-minimum order (paper 4.4-4.5, docs/semantics.md 6): for
// every vertex the best path to V0 (the vertices of maximal perf), as a parent pointer.
//
// Why it is exact and needs no path copies (the order's properties are proved in
// sorted_min.h: extension by a common cell preserves the order, and strictly worsens a path):
//  * Settled labels come out of the heap in non-increasing order (a new candidate x + L(u) is
//    strictly worse than L(u), the current maximum).
//  * All candidates into v are perf(v) + L(u) for settled neighbours u, and "+ perf(v)"
//    preserves the order, so v's best candidate is the one from its FIRST settled neighbour.
//    Later neighbours are never better: each vertex gets its final label when it is first
//    discovered, is pushed once, and the heap needs no decrease-key (at most V pushes/pops).
//  * Labels are persistent hash-consed multisets (LabelStore): creating v's label costs
//    O(log K) interned nodes, comparing two labels O(log K), exactly.
// Total: O(V log V log K + E) time, O(V log K) memory (K = distinct perf values).
// An optimal path never passes a V0 vertex before its end (truncating it there is strictly
// better), so V0 vertices are roots with label {perf(s)}.
//
// Deterministic tie-breaking: among equal labels the heap pops the smaller vertex id first;
// a vertex's parent is the smallest-id neighbour among those with the best label (all of them
// are settled before the vertex, since their label is strictly better than its own). That is
// its first settled neighbour: no label equal to the one being popped enters the heap while
// that label's vertices pop (a child's label is strictly worse), so they all pop in ascending
// id, and the first of them to reach the vertex has the smallest id.

#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <vector>

#include "runtime/cells/lattice.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime {

inline constexpr uint32_t kNoVertex = 0xffffffffu;
/// The default V0 tolerance: V0 = vertices with perf >= max perf - tolerance. The paths stage
/// passes the spec's goal_tol (docs/semantics.md 6 revised: ties within goal_tol all count).
inline constexpr double kV0Tolerance = 1e-12;

/// Writes the neighbours of v into out (capacity max_degree) and returns how many. May list
/// non-vertices (NaN perf); they are skipped.
using NeighbourFn = std::function<int(uint32_t v, uint32_t* out)>;

/// The face neighbours of a lattice's cells (at most 2 per joint), in (joint ascending, -1
/// before +1) order. The lattice must outlive the function.
NeighbourFn latticeNeighbours(const Lattice& lattice);

/// Which optional per-vertex arrays a search fills (the parent is always kept), and how many
/// label nodes it may make before it stops with kError.
struct TreeParts {
  bool order = true;                       ///< SortedMinTree::order (4 bytes per reached vertex)
  bool ranks = true;                       ///< SortedMinTree::rank (4 bytes per vertex)
  uint64_t max_label_nodes = 0xfffffffeu;  ///< LabelStore::kMaxNodes (tests lower it)
};

struct SortedMinTree {
  std::vector<uint32_t> parent;  ///< next vertex toward V0; kNoVertex at V0 and if unreached
  std::vector<int32_t> rank;     ///< dense rank of the optimal label (0 = best), -1 unreached;
                                 ///< when asked
  std::vector<uint32_t> order;   ///< settle order (reached vertices, best first), when asked
  uint64_t reached = 0;          ///< settled vertices (order's size when it is kept)
  std::vector<uint32_t> v0;      ///< the sources, ascending
  double max_perf = 0;           ///< NaN when no vertex has a perf
  StageResult status;
};

/// perf as the search reads it: per vertex an index into the distinct perf values (ascending;
/// index order is value order), kNoValue for a non-vertex (NaN perf). The index takes 1, 2 or
/// 4 bytes per vertex, the fewest that hold every value index and a mark for "no value" (a
/// spec's perf values repeat a lot: usually one byte).
class PerfIndex {
 public:
  static constexpr uint32_t kNoValue = 0xffffffffu;
  std::vector<double> values;
  double max_perf = 0;  ///< the largest perf (as given), NaN when no vertex has one

  /// n vertices, none with a value yet, for a universe of `distinct` values.
  void reset(std::size_t n, std::size_t distinct);
  void set(uint32_t v, uint32_t value_index);
  uint32_t size() const { return static_cast<uint32_t>(bytes_.size() / width_); }
  int width() const { return width_; }  ///< bytes per vertex
  uint32_t valueIndex(uint32_t v) const {
    switch (width_) {
      case 1:
        return bytes_[v] == 0xff ? kNoValue : bytes_[v];
      case 2: {
        uint16_t x;
        std::memcpy(&x, &bytes_[2 * std::size_t{v}], 2);
        return x == 0xffff ? kNoValue : x;
      }
      default: {
        uint32_t x;
        std::memcpy(&x, &bytes_[4 * std::size_t{v}], 4);
        return x;
      }
    }
  }
  bool has(uint32_t v) const { return valueIndex(v) != kNoValue; }
  double at(uint32_t v) const { return values[valueIndex(v)]; }

 private:
  int width_ = 4;
  std::vector<uint8_t> bytes_;  ///< per vertex, width_ bytes (native order)
};
PerfIndex indexPerf(std::span<const double> perf);
/// The perf indexPerf was made from (NaN for a non-vertex): the same values.
std::vector<double> expandPerf(const PerfIndex& index);

/// perf[v] NaN means v is not a vertex. Vertices not connected to V0 stay unreached. V0 is
/// every vertex within v0_tolerance of the maximum perf. `keep` says which of `order` and
/// `rank` to fill (the paths stage reads neither: the parents give the path, `reached` the
/// count). Per vertex the search keeps the parent and a value index (5 to 8 bytes; the rank's
/// 4 when asked), plus the heap and the label store.
SortedMinTree sortedMinDijkstra(std::span<const double> perf, const NeighbourFn& neighbours,
                                int max_degree, const RunControl* control = nullptr,
                                double v0_tolerance = kV0Tolerance, TreeParts keep = {});

/// The same search with V0 given: `sources` (a path's named end, docs/semantics.md 6: the
/// inside cell holding `path .. to [..]`); sources without a perf are ignored. max_perf is still
/// the maximum over all vertices (for reports).
SortedMinTree sortedMinDijkstraFrom(std::span<const double> perf, const NeighbourFn& neighbours,
                                    int max_degree, std::span<const uint32_t> sources,
                                    const RunControl* control = nullptr, TreeParts keep = {});

/// The same two searches over an index already made (the caller may free perf meanwhile).
SortedMinTree sortedMinDijkstra(const PerfIndex& perf, const NeighbourFn& neighbours,
                                int max_degree, const RunControl* control, double v0_tolerance,
                                TreeParts keep);
SortedMinTree sortedMinDijkstraFrom(const PerfIndex& perf, const NeighbourFn& neighbours,
                                    int max_degree, std::span<const uint32_t> sources,
                                    const RunControl* control, TreeParts keep);

/// Whether the search reached v (v is in V0 or has a parent). False for every vertex of a
/// search that stopped before its end (tree.status not ok).
bool reachedVertex(const SortedMinTree& tree, uint32_t v);

/// Reads the path from `from` to V0 by following parents (from first). Empty if unreached.
std::vector<uint32_t> pathToV0(const SortedMinTree& tree, uint32_t from);

}  // namespace lc::runtime
