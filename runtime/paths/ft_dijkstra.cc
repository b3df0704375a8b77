#include "runtime/paths/ft_dijkstra.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "ir/units.h"
#include "runtime/paths/paged.h"
#include "runtime/paths/sorted_min.h"

namespace lc::runtime {

namespace {

/// A discovered vertex: its label = perf value `value` + the label of its parent, whose dense
/// rank is parent_rank (-1 for V0: the parent is the empty label of a virtual root). 16 bytes:
/// the heap is the search's largest structure after its per-vertex arrays.
struct HeapEntry {
  LabelStore::Label label;
  int32_t parent_rank;
  uint32_t value;  ///< value index (index order is value order)
  uint32_t vertex;
};
static_assert(sizeof(HeapEntry) == 16);
static_assert(TreeParts{}.max_label_nodes == LabelStore::kMaxNodes);

/// Sorted-minimum comparison of two heap entries, +1 if a is better. O(1) when the ranks of
/// the parents decide (exact, by sorted_min.h's rules): equal ranks mean equal parent labels A,
/// and x + A beats y + A iff x > y (the only differing values are x and y; at the smaller one
/// its holder has more copies); if A beats B and x >= y then x + A >= y + A > y + B (extension
/// keeps the order). Otherwise, the rarer case, the label trees decide (O(log K)).
int compareEntries(const LabelStore& store, const HeapEntry& a, const HeapEntry& b) {
  if (a.parent_rank == b.parent_rank) return a.value > b.value ? 1 : (a.value < b.value ? -1 : 0);
  if (a.parent_rank < b.parent_rank && a.value >= b.value) return 1;
  if (b.parent_rank < a.parent_rank && b.value >= a.value) return -1;
  return store.compare(a.label, b.label);
}

/// The largest perf, NaN when no vertex has one.
double maxPerf(std::span<const double> perf) {
  double m = kNaN;
  for (double p : perf) {
    if (!std::isnan(p) && (std::isnan(m) || p > m)) m = p;
  }
  return m;
}

StageResult labelStoreFull(uint64_t max_nodes) {
  return {StageStatus::kError, "the path search needs more than " + std::to_string(max_nodes) +
                                   " label nodes; a coarser lattice (smaller n_d) needs fewer"};
}

/// The search from the sources (ascending vertices with a perf), as the header describes.
/// Per vertex it keeps the value index and the parent, which also says whether the vertex was
/// discovered (a source's parent is itself until the search ends): a settled neighbour and
/// one still in the heap are both passed over (the first settled neighbour is the parent), so
/// nothing else per vertex is needed. A vertex's label lives only in its heap entry; the
/// dense rank counts the distinct labels popped so far (equal labels pop consecutively).
SortedMinTree searchFrom(const PerfIndex& perf, const NeighbourFn& neighbours, int max_degree,
                         std::vector<uint32_t> sources, const RunControl* control, TreeParts keep) {
  const uint32_t n = perf.size();
  SortedMinTree tree;
  tree.max_perf = perf.max_perf;
  tree.parent.assign(n, kNoVertex);
  if (keep.ranks) tree.rank.assign(n, -1);
  if (std::isnan(tree.max_perf)) return tree;
  LabelStore store(static_cast<uint32_t>(perf.values.size()), keep.max_label_nodes);
  // Max-heap on labels; among equal labels the smaller vertex id pops first.
  auto worse = [&store](const HeapEntry& a, const HeapEntry& b) {
    const int c = compareEntries(store, a, b);
    return c != 0 ? c < 0 : a.vertex > b.vertex;
  };
  PagedHeap<HeapEntry, decltype(worse)> heap(worse);
  for (uint32_t v : sources) {
    tree.v0.push_back(v);
    tree.parent[v] = v;  // discovered; kNoVertex again when the search ends
    const uint32_t x = perf.valueIndex(v);
    heap.push({store.insert(LabelStore::kEmpty, x), -1, x, v});
  }
  // Every return below: the sources' parents back to kNoVertex.
  const auto finish = [&tree](StageResult status) {
    for (uint32_t v : tree.v0) tree.parent[v] = kNoVertex;
    tree.status = std::move(status);
    return std::move(tree);
  };
  if (store.full()) return finish(labelStoreFull(keep.max_label_nodes));

  std::vector<uint32_t> nb(static_cast<std::size_t>(std::max(max_degree, 1)));
  int32_t rank = -1;
  LabelStore::Label previous = LabelStore::kEmpty;  // no real label is empty
  while (!heap.empty()) {
    const HeapEntry top = heap.top();  // copied: its label passes to the children
    heap.pop();
    const uint32_t u = top.vertex;
    if (top.label != previous) ++rank;  // equal labels pop consecutively (non-increasing order)
    previous = top.label;
    if (keep.ranks) tree.rank[u] = rank;
    ++tree.reached;
    if (keep.order) tree.order.push_back(u);
    // The label store is the one structure no estimate can bound well beforehand (labels
    // share nodes, so it stays far below its worst case of 24 x log2(cells) bytes per cell
    // unless every perf is distinct): it is checked as it grows, against what the memory
    // budget leaves, before its next doubling could pass it.
    if (control && (tree.reached & 0x3ff) == 0 &&
        2 * static_cast<uint64_t>(store.bytes()) > control->memory_left) {
      const auto mib = [](uint64_t b) {
        return std::to_string((b * 10 + (1u << 19)) / (1u << 20) / 10) + "." +
               std::to_string((b * 10 + (1u << 19)) / (1u << 20) % 10) + " MiB";
      };
      return finish({StageStatus::kOutOfMemoryBudget,
                     "the path search's labels take " + mib(store.bytes()) +
                         " and would grow past the " + mib(control->memory_left) +
                         " the memory budget leaves them (" + std::to_string(tree.reached) +
                         " of " + std::to_string(n) + " cells settled); raise --max-memory"});
    }
    if (control && (tree.reached & 0xffff) == 1) {  // the first pop, then every 65536
      if (control->stopRequested()) return finish(control->stopResult("the path search"));
      if (control->progress) control->progress("paths", tree.reached, n);
    }
    const int deg = neighbours(u, nb.data());
    for (int i = 0; i < deg; ++i) {
      const uint32_t v = nb[static_cast<std::size_t>(i)];
      // Discovered before (settled or in the heap): its parent is already its best.
      if (v >= n || !perf.has(v) || tree.parent[v] != kNoVertex) continue;
      tree.parent[v] = u;  // first settled neighbour: v's final label
      const uint32_t x = perf.valueIndex(v);
      heap.push({store.insert(top.label, x), rank, x, v});
    }
    if (store.full()) return finish(labelStoreFull(keep.max_label_nodes));
  }
  return finish({});
}

}  // namespace

PerfIndex indexPerf(std::span<const double> perf) {
  PerfIndex out;
  out.max_perf = maxPerf(perf);
  // The distinct values, merged chunk by chunk (a chunk at least as large as the values so
  // far: O(N log N) in all, without a copy of every perf value at once).
  std::vector<double> chunk, merged;
  const auto flush = [&] {
    std::sort(chunk.begin(), chunk.end());
    chunk.erase(std::unique(chunk.begin(), chunk.end()), chunk.end());
    merged.clear();
    std::set_union(out.values.begin(), out.values.end(), chunk.begin(), chunk.end(),
                   std::back_inserter(merged));
    out.values.swap(merged);
    chunk.clear();
  };
  for (double p : perf) {
    if (std::isnan(p)) continue;
    chunk.push_back(p);
    if (chunk.size() >= std::max<std::size_t>(std::size_t{1} << 16, out.values.size())) flush();
  }
  flush();
  out.values.shrink_to_fit();
  out.reset(perf.size(), out.values.size());
  for (std::size_t v = 0; v < perf.size(); ++v) {
    if (std::isnan(perf[v])) continue;
    out.set(static_cast<uint32_t>(v),
            static_cast<uint32_t>(std::lower_bound(out.values.begin(), out.values.end(), perf[v]) -
                                  out.values.begin()));
  }
  return out;
}

std::vector<double> expandPerf(const PerfIndex& index) {
  std::vector<double> perf(index.size(), kNaN);
  for (uint32_t v = 0; v < index.size(); ++v) {
    if (index.has(v)) perf[v] = index.at(v);
  }
  return perf;
}

void PerfIndex::reset(std::size_t n, std::size_t distinct) {
  // The largest code of a width is the "no value" mark, so a width holds distinct - 1 < mark.
  width_ = distinct <= 0xff ? 1 : (distinct <= 0xffff ? 2 : 4);
  bytes_.assign(n * static_cast<std::size_t>(width_), 0xff);  // every byte 0xff: no value
}

void PerfIndex::set(uint32_t v, uint32_t value_index) {
  const std::size_t at = std::size_t{v} * static_cast<std::size_t>(width_);
  switch (width_) {
    case 1:
      bytes_[at] = static_cast<uint8_t>(value_index);
      break;
    case 2: {
      const auto x = static_cast<uint16_t>(value_index);
      std::memcpy(&bytes_[at], &x, 2);
      break;
    }
    default:
      std::memcpy(&bytes_[at], &value_index, 4);
  }
}

SortedMinTree sortedMinDijkstra(const PerfIndex& perf, const NeighbourFn& neighbours,
                                int max_degree, const RunControl* control, double v0_tolerance,
                                TreeParts keep) {
  std::vector<uint32_t> sources;
  for (uint32_t v = 0; v < perf.size(); ++v) {
    if (perf.has(v) && perf.at(v) >= perf.max_perf - v0_tolerance) sources.push_back(v);
  }
  return searchFrom(perf, neighbours, max_degree, std::move(sources), control, keep);
}

SortedMinTree sortedMinDijkstraFrom(const PerfIndex& perf, const NeighbourFn& neighbours,
                                    int max_degree, std::span<const uint32_t> sources,
                                    const RunControl* control, TreeParts keep) {
  std::vector<uint32_t> v0;
  for (uint32_t v : sources) {
    if (v < perf.size() && perf.has(v)) v0.push_back(v);
  }
  std::sort(v0.begin(), v0.end());
  v0.erase(std::unique(v0.begin(), v0.end()), v0.end());
  return searchFrom(perf, neighbours, max_degree, std::move(v0), control, keep);
}

SortedMinTree sortedMinDijkstra(std::span<const double> perf, const NeighbourFn& neighbours,
                                int max_degree, const RunControl* control, double v0_tolerance,
                                TreeParts keep) {
  return sortedMinDijkstra(indexPerf(perf), neighbours, max_degree, control, v0_tolerance, keep);
}

SortedMinTree sortedMinDijkstraFrom(std::span<const double> perf, const NeighbourFn& neighbours,
                                    int max_degree, std::span<const uint32_t> sources,
                                    const RunControl* control, TreeParts keep) {
  return sortedMinDijkstraFrom(indexPerf(perf), neighbours, max_degree, sources, control, keep);
}

bool reachedVertex(const SortedMinTree& tree, uint32_t v) {
  if (!tree.status.ok() || v >= tree.parent.size()) return false;
  return tree.parent[v] != kNoVertex || std::binary_search(tree.v0.begin(), tree.v0.end(), v);
}

std::vector<uint32_t> pathToV0(const SortedMinTree& tree, uint32_t from) {
  std::vector<uint32_t> path;
  if (!reachedVertex(tree, from)) return path;
  for (uint32_t v = from; v != kNoVertex; v = tree.parent[v]) path.push_back(v);
  return path;
}

NeighbourFn latticeNeighbours(const Lattice& lat) {
  return [&lat](uint32_t v, uint32_t* out) {
    int k = 0;
    for (int j = 0; j < lat.dims(); ++j) {
      for (int dir : {-1, 1}) {
        const CellId w = lat.neighbour(v, j, dir);
        if (w != kNoCell) out[k++] = w;
      }
    }
    return k;
  };
}

}  // namespace lc::runtime
