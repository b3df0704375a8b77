// The sorted-minimum order (paper 4.5) and its Dijkstra (paper 4.4), against explicit lists and
// exhaustive enumeration of simple paths on small random graphs.
#include "runtime/paths/sorted_min.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ir/units.h"
#include "runtime/cells/lattice.h"
#include "runtime/paths/ft_dijkstra.h"

namespace lc::runtime {
namespace {

using List = std::vector<double>;

TEST(SortedMin, LargerFirstDifferenceWins) {
  // The worst cell decides first (paper: "penalises the use of nodes with bad performance").
  EXPECT_EQ(compareSortedMin(List{0.9, 0.5}, List{0.6, 0.6, 0.6}), -1);
  EXPECT_EQ(compareSortedMin(List{0.6, 0.6, 0.6}, List{0.9, 0.5}), 1);
  // Same minimum: the next value decides ("do not overly penalise if inevitable").
  EXPECT_EQ(compareSortedMin(List{0.5, 0.9}, List{0.8, 0.5}), 1);
  // Fewer copies of the common minimum wins: {0.5, 0.7} vs {0.5, 0.5}.
  EXPECT_EQ(compareSortedMin(List{0.7, 0.5}, List{0.5, 0.5}), 1);
}

TEST(SortedMin, PrefixRuleShorterPathWins) {
  EXPECT_EQ(compareSortedMin(List{0.5}, List{0.5, 0.9}), 1);
  EXPECT_EQ(compareSortedMin(List{0.9, 0.5}, List{0.5}), -1);
  EXPECT_EQ(compareSortedMin(List{}, List{0.1}), 1);
  // Not a prefix after sorting: {0.5, 0.9} vs {0.5, 0.7, 0.9}: 0.9 > 0.7 at index 1.
  EXPECT_EQ(compareSortedMin(List{0.9, 0.5}, List{0.5, 0.7, 0.9}), 1);
}

TEST(SortedMin, TiesAreExactMultisetEquality) {
  EXPECT_EQ(compareSortedMin(List{0.3, 0.7, 0.7}, List{0.7, 0.3, 0.7}), 0);
  // Exact doubles: a difference of one ulp is a difference.
  const double a = 0.7;
  const double b = std::nextafter(a, 1.0);
  EXPECT_EQ(compareSortedMin(List{a}, List{b}), -1);
}

TEST(SortedMin, ExtensionByACommonCellKeepsTheOrderAndWorsens) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> val(0, 4), len(0, 5);
  for (int trial = 0; trial < 2000; ++trial) {
    List a, b;
    for (int i = len(rng); i > 0; --i) a.push_back(0.25 * val(rng));
    for (int i = len(rng); i > 0; --i) b.push_back(0.25 * val(rng));
    const double x = 0.25 * val(rng);
    List ax = a, bx = b;
    ax.push_back(x);
    bx.push_back(x);
    EXPECT_EQ(compareSortedMin(ax, bx), compareSortedMin(a, b));
    EXPECT_EQ(compareSortedMin(a, ax), 1);
  }
}

TEST(LabelStore, AgreesWithTheReferenceComparison) {
  std::mt19937 rng(11);
  constexpr uint32_t kUniverse = 13;  // not a power of two on purpose
  LabelStore store(kUniverse);
  std::vector<LabelStore::Label> labels;
  std::vector<List> lists;
  std::uniform_int_distribution<uint32_t> val(0, kUniverse - 1);
  for (int i = 0; i < 300; ++i) {
    // Grow a random existing label (persistence: the old one must stay intact).
    std::size_t from = labels.empty() ? 0 : rng() % (labels.size() + 1);
    LabelStore::Label l = from < labels.size() ? labels[from] : LabelStore::kEmpty;
    List list = from < labels.size() ? lists[from] : List{};
    const uint32_t v = val(rng);
    labels.push_back(store.insert(l, v));
    list.push_back(static_cast<double>(v));
    lists.push_back(list);
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (uint32_t v = 0; v < kUniverse; ++v) {
      EXPECT_EQ(store.count(labels[i], v),
                static_cast<uint32_t>(std::count(lists[i].begin(), lists[i].end(), double(v))));
    }
    for (std::size_t j = 0; j < labels.size(); ++j) {
      ASSERT_EQ(store.compare(labels[i], labels[j]), compareSortedMin(lists[i], lists[j]))
          << i << " vs " << j;
      EXPECT_EQ(labels[i] == labels[j], compareSortedMin(lists[i], lists[j]) == 0);
    }
  }
}

// Interning across the store's growth: many intern-table rebuilds (from the nodes) and node
// pages later, a multiset inserted in another order is still the same node id, and a new one a
// new id.
TEST(LabelStore, InternsTheSameMultisetToOneIdAcrossGrowth) {
  std::mt19937 rng(17);
  LabelStore store(1000);
  std::uniform_int_distribution<uint32_t> val(0, 999);
  std::vector<std::vector<uint32_t>> sets;
  std::vector<LabelStore::Label> ids;
  for (int i = 0; i < 12000; ++i) {
    std::vector<uint32_t> values(1 + rng() % 4);
    LabelStore::Label l = LabelStore::kEmpty;
    for (uint32_t& v : values) l = store.insert(l, v = val(rng));
    sets.push_back(values);
    ids.push_back(l);
  }
  ASSERT_GT(store.nodeCount(), 2u * (1u << 14));  // more than two pages of nodes
  for (std::size_t i = 0; i < sets.size(); ++i) {
    LabelStore::Label l = LabelStore::kEmpty;
    for (auto it = sets[i].rbegin(); it != sets[i].rend(); ++it) l = store.insert(l, *it);
    ASSERT_EQ(l, ids[i]) << i;
  }
  // In the first order every node is found again: nothing new.
  const std::size_t nodes = store.nodeCount();
  for (std::size_t i = 0; i < sets.size(); ++i) {
    LabelStore::Label l = LabelStore::kEmpty;
    for (uint32_t v : sets[i]) l = store.insert(l, v);
    ASSERT_EQ(l, ids[i]) << i;
  }
  EXPECT_EQ(store.nodeCount(), nodes);
  const LabelStore::Label fresh = store.insert(ids[0], 999);
  EXPECT_NE(fresh, ids[0]);
  EXPECT_EQ(store.count(fresh, 999), store.count(ids[0], 999) + 1);
}

TEST(LabelStore, SingleValueUniverse) {
  LabelStore store(1);
  const auto one = store.insert(LabelStore::kEmpty, 0);
  const auto two = store.insert(one, 0);
  EXPECT_EQ(store.compare(one, two), 1);
  EXPECT_EQ(store.compare(two, one), -1);
  EXPECT_EQ(store.compare(two, store.insert(store.insert(LabelStore::kEmpty, 0), 0)), 0);
}

// ---- Dijkstra against exhaustive enumeration ---------------------------------------------

struct Graph {
  std::vector<double> perf;  // NaN: not a vertex
  std::vector<std::vector<uint32_t>> adj;
};

Graph randomGraph(std::mt19937& rng, int n) {
  Graph g;
  std::uniform_int_distribution<int> val(0, 5);
  std::bernoulli_distribution edge(0.35), hole(0.1);
  for (int v = 0; v < n; ++v) {
    g.perf.push_back(hole(rng) ? kNaN : 0.2 * val(rng));
  }
  g.adj.resize(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!edge(rng)) continue;
      g.adj[static_cast<std::size_t>(a)].push_back(static_cast<uint32_t>(b));
      g.adj[static_cast<std::size_t>(b)].push_back(static_cast<uint32_t>(a));
    }
  }
  return g;
}

/// Best perf list over all simple paths from `from` ending at a V0 vertex (empty optional-like:
/// found = false when there is none).
struct Best {
  bool found = false;
  List list;
};

Best bestByEnumeration(const Graph& g, uint32_t from, const std::vector<bool>& in_v0) {
  Best best;
  std::vector<bool> on(g.perf.size(), false);
  List current;
  std::function<void(uint32_t)> dfs = [&](uint32_t v) {
    on[v] = true;
    current.push_back(g.perf[v]);
    if (in_v0[v] && (!best.found || compareSortedMin(current, best.list) > 0)) {
      best.found = true;
      best.list = current;
    }
    for (uint32_t w : g.adj[v]) {
      if (!on[w] && !std::isnan(g.perf[w])) dfs(w);
    }
    current.pop_back();
    on[v] = false;
  };
  if (!std::isnan(g.perf[from])) dfs(from);
  return best;
}

TEST(SortedMinDijkstra, MatchesExhaustiveEnumerationOnRandomGraphs) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 300; ++trial) {
    const Graph g = randomGraph(rng, 3 + trial % 7);
    const auto n = static_cast<uint32_t>(g.perf.size());
    NeighbourFn nb = [&g](uint32_t v, uint32_t* out) {
      for (std::size_t i = 0; i < g.adj[v].size(); ++i) out[i] = g.adj[v][i];
      return static_cast<int>(g.adj[v].size());
    };
    const SortedMinTree tree = sortedMinDijkstra(g.perf, nb, static_cast<int>(n));
    ASSERT_TRUE(tree.status.ok());
    // The paths stage's form (no ranks, no order: the parents alone say who was reached) is
    // the same tree.
    const SortedMinTree bare = sortedMinDijkstra(g.perf, nb, static_cast<int>(n), nullptr,
                                                 kV0Tolerance, {.order = false, .ranks = false});
    EXPECT_EQ(bare.parent, tree.parent);
    EXPECT_EQ(bare.v0, tree.v0);
    EXPECT_EQ(bare.reached, tree.reached);
    EXPECT_TRUE(bare.rank.empty() && bare.order.empty());
    for (uint32_t v = 0; v < n; ++v) EXPECT_EQ(reachedVertex(bare, v), tree.rank[v] >= 0);
    std::vector<bool> in_v0(n, false);
    for (uint32_t s : tree.v0) in_v0[s] = true;
    for (uint32_t v = 0; v < n; ++v) {
      EXPECT_EQ(in_v0[v], !std::isnan(g.perf[v]) && g.perf[v] >= tree.max_perf - 1e-12);
    }
    std::vector<Best> best(n);
    for (uint32_t v = 0; v < n; ++v) best[v] = bestByEnumeration(g, v, in_v0);
    for (uint32_t v = 0; v < n; ++v) {
      const std::vector<uint32_t> path = pathToV0(tree, v);
      ASSERT_EQ(!path.empty(), best[v].found) << "trial " << trial << " vertex " << v;
      if (path.empty()) {
        EXPECT_EQ(tree.rank[v], -1);
        continue;
      }
      List got;
      for (uint32_t w : path) got.push_back(g.perf[w]);
      EXPECT_EQ(compareSortedMin(got, best[v].list), 0) << "trial " << trial << " vertex " << v;
      EXPECT_TRUE(in_v0[path.back()]);
      // Ranks order the optimal labels exactly.
      for (uint32_t w = 0; w < v; ++w) {
        if (!best[w].found) continue;
        const int c = compareSortedMin(best[v].list, best[w].list);
        EXPECT_EQ(c, tree.rank[v] < tree.rank[w] ? 1 : (tree.rank[v] == tree.rank[w] ? 0 : -1));
      }
      // Parent: the smallest-id neighbour among those with the best optimal label.
      if (in_v0[v]) {
        EXPECT_EQ(tree.parent[v], kNoVertex);
        continue;
      }
      uint32_t expect = kNoVertex;
      for (uint32_t u : g.adj[v]) {
        if (!best[u].found) continue;
        const int c = expect == kNoVertex ? 1 : compareSortedMin(best[u].list, best[expect].list);
        if (c > 0 || (c == 0 && u < expect)) expect = u;
      }
      EXPECT_EQ(tree.parent[v], expect) << "trial " << trial << " vertex " << v;
    }
  }
}

/// Checks a tree searched from one named end against exhaustive enumeration of the simple
/// paths that end there (docs/semantics.md 6: V0 = the end's cell alone): reachability, label
/// and that the path ends at the end.
void expectNamedEndMatchesEnumeration(const Graph& g, uint32_t end, const SortedMinTree& tree,
                                      const std::string& context) {
  const auto n = static_cast<uint32_t>(g.perf.size());
  std::vector<bool> in_v0(n, false);
  in_v0[end] = true;
  ASSERT_EQ(tree.v0, (std::vector<uint32_t>{end})) << context;
  for (uint32_t v = 0; v < n; ++v) {
    const Best best = bestByEnumeration(g, v, in_v0);
    const std::vector<uint32_t> path = pathToV0(tree, v);
    ASSERT_EQ(!path.empty(), best.found) << context << " vertex " << v;
    if (path.empty()) continue;
    List got;
    for (uint32_t w : path) got.push_back(g.perf[w]);
    EXPECT_EQ(compareSortedMin(got, best.list), 0) << context << " vertex " << v;
    EXPECT_EQ(path.back(), end) << context << " vertex " << v;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) EXPECT_NE(path[i], end) << context;
  }
}

TEST(SortedMinDijkstra, NamedEndMatchesExhaustiveEnumerationOnRandomGraphs) {
  std::mt19937 rng(2027);
  for (int trial = 0; trial < 200; ++trial) {
    const Graph g = randomGraph(rng, 3 + trial % 7);
    const auto n = static_cast<uint32_t>(g.perf.size());
    NeighbourFn nb = [&g](uint32_t v, uint32_t* out) {
      for (std::size_t i = 0; i < g.adj[v].size(); ++i) out[i] = g.adj[v][i];
      return static_cast<int>(g.adj[v].size());
    };
    const uint32_t end = static_cast<uint32_t>(trial) % n;
    if (std::isnan(g.perf[end])) {  // not a vertex: no source at all
      const uint32_t e[] = {end};
      EXPECT_TRUE(sortedMinDijkstraFrom(g.perf, nb, static_cast<int>(n), e).v0.empty());
      continue;
    }
    const uint32_t e[] = {end};
    expectNamedEndMatchesEnumeration(g, end,
                                     sortedMinDijkstraFrom(g.perf, nb, static_cast<int>(n), e),
                                     "trial " + std::to_string(trial));
  }
}

// A small planar grid (2 joints, 4 x 4 cells, some cells not inside), every cell in turn the
// named end: the lattice's face graph against enumeration.
TEST(SortedMinDijkstra, NamedEndMatchesEnumerationOnASmallPlanarGrid) {
  std::vector<JointSpec> joints(2, JointSpec{"q", 0, -kPi, kPi});
  const Lattice lat(joints, 4, -kPi);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> val(0, 4);
  std::bernoulli_distribution hole(0.2);
  for (int trial = 0; trial < 5; ++trial) {
    Graph g;
    for (CellId c = 0; c < lat.cellCount(); ++c) {
      g.perf.push_back(hole(rng) ? kNaN : 0.25 * val(rng));
    }
    const NeighbourFn nb = latticeNeighbours(lat);
    g.adj.resize(lat.cellCount());
    for (uint32_t v = 0; v < lat.cellCount(); ++v) {
      uint32_t out[4];
      const int deg = nb(v, out);
      g.adj[v].assign(out, out + deg);
    }
    for (uint32_t end = 0; end < lat.cellCount(); ++end) {
      if (std::isnan(g.perf[end])) continue;
      const uint32_t e[] = {end};
      expectNamedEndMatchesEnumeration(
          g, end, sortedMinDijkstraFrom(g.perf, nb, 4, e),
          "trial " + std::to_string(trial) + " end " + std::to_string(end));
    }
  }
}

TEST(SortedMinDijkstra, PrefersASaferDetourOverAShortRiskyPath) {
  // 0 - 1 - 3 (V0) with perf(1) = 0.2; 0 - 2 - 4 - 3 with 0.6, 0.6.
  Graph g;
  g.perf = {0.5, 0.2, 0.6, 0.9, 0.6};
  g.adj = {{1, 2}, {0, 3}, {0, 4}, {1, 4}, {2, 3}};
  NeighbourFn nb = [&g](uint32_t v, uint32_t* out) {
    for (std::size_t i = 0; i < g.adj[v].size(); ++i) out[i] = g.adj[v][i];
    return static_cast<int>(g.adj[v].size());
  };
  const SortedMinTree tree = sortedMinDijkstra(g.perf, nb, 4);
  EXPECT_EQ(pathToV0(tree, 0), (std::vector<uint32_t>{0, 2, 4, 3}));
  EXPECT_EQ(pathToV0(tree, 1), (std::vector<uint32_t>{1, 3}));
}

TEST(SortedMinDijkstra, NoVerticesGivesNaNMaximum) {
  const std::vector<double> perf(3, kNaN);
  const SortedMinTree tree = sortedMinDijkstra(
      perf, [](uint32_t, uint32_t*) { return 0; }, 1);
  EXPECT_TRUE(std::isnan(tree.max_perf));
  EXPECT_TRUE(tree.v0.empty());
  EXPECT_TRUE(pathToV0(tree, 0).empty());
}

}  // namespace
}  // namespace lc::runtime

namespace lc::runtime {
namespace {

// On a larger lattice graph (too big to enumerate) the tree must satisfy Bellman's equations:
// no neighbour's optimal path, extended by v, beats v's path, and v's parent is the smallest
// id among the neighbours that tie.
TEST(SortedMinDijkstra, SatisfiesBellmanOnALatticeWithManyTies) {
  std::vector<JointSpec> joints(3, JointSpec{"q", 0, -kPi, kPi});
  const Lattice lat(joints, 7, -kPi);  // 7^3 = 343 cells
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> val(0, 3);
  std::bernoulli_distribution hole(0.15);
  std::vector<double> perf(lat.cellCount());
  for (double& p : perf) p = hole(rng) ? kNaN : 0.25 * val(rng);
  const NeighbourFn nb = latticeNeighbours(lat);
  const SortedMinTree tree = sortedMinDijkstra(perf, nb, 6);
  auto listOf = [&](uint32_t v) {
    List l;
    for (uint32_t w : pathToV0(tree, v)) l.push_back(perf[w]);
    return l;
  };
  std::size_t checked = 0;
  for (uint32_t v = 0; v < lat.cellCount(); ++v) {
    if (tree.rank[v] < 0 || tree.parent[v] == kNoVertex) continue;
    const List mine = listOf(v);
    uint32_t out[6];
    const int deg = nb(v, out);
    for (int i = 0; i < deg; ++i) {
      const uint32_t u = out[i];
      if (tree.rank[u] < 0) continue;
      List via = listOf(u);
      via.push_back(perf[v]);
      const int c = compareSortedMin(mine, via);
      EXPECT_GE(c, 0) << v << " via " << u;
      if (c == 0 && tree.rank[u] < tree.rank[v]) {
        EXPECT_LE(tree.parent[v], u);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 500u);
}

/// A continuous joint (docs/semantics.md 3): a ring of 8 cells (45 deg), V0 at cell 7 (135 to
/// 180 deg), the start at cell 0 (-180 to -135). Across the seam the path is 0 -> 7; the other
/// way round it is 8 cells long, and with cell 3 outside it does not exist at all.
// The label store is checked as it grows against what the memory budget leaves it
// (RunControl::memory_left): past it the search stops with kOutOfMemoryBudget and says so;
// with room, the same tree as without a limit.
TEST(SortedMinDijkstra, LabelStoreStopsAtTheMemoryLeftForIt) {
  std::vector<JointSpec> joints(3, JointSpec{"q", 0, -kPi, kPi});
  const Lattice lat(joints, 24, -kPi);  // 24^3 = 13,824 cells, every perf distinct
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> val(0, 1);
  std::vector<double> perf(lat.cellCount());
  for (double& p : perf) p = val(rng);
  const NeighbourFn nb = latticeNeighbours(lat);
  const SortedMinTree free_tree = sortedMinDijkstra(perf, nb, 6);
  ASSERT_TRUE(free_tree.status.ok());
  RunControl tight;
  tight.memory_left = 64 << 10;
  const SortedMinTree stopped = sortedMinDijkstra(perf, nb, 6, &tight);
  EXPECT_EQ(stopped.status.status, StageStatus::kOutOfMemoryBudget);
  EXPECT_NE(stopped.status.message.find("the path search's labels take"), std::string::npos)
      << stopped.status.message;
  EXPECT_NE(stopped.status.message.find("raise --max-memory"), std::string::npos);
  // A stopped search's tree reaches nothing (its parents are those of a partial search).
  EXPECT_FALSE(reachedVertex(stopped, stopped.v0.front()));
  EXPECT_TRUE(pathToV0(stopped, 0).empty());
  RunControl roomy;
  roomy.memory_left = 1ull << 30;
  const SortedMinTree tree = sortedMinDijkstra(perf, nb, 6, &roomy);
  ASSERT_TRUE(tree.status.ok()) << tree.status.message;
  EXPECT_EQ(tree.parent, free_tree.parent);
  EXPECT_EQ(tree.rank, free_tree.rank);
}

// Node ids are 32-bit: a store that runs out says so and hands out the empty label instead
// of throwing; the labels made before stay valid.
TEST(LabelStore, AFullStoreSaysSoInsteadOfThrowing) {
  LabelStore store(8, /*max_nodes=*/6);
  const LabelStore::Label first = store.insert(LabelStore::kEmpty, 3);
  ASSERT_FALSE(store.full());
  LabelStore::Label l = first;
  for (uint32_t i = 0; i < 100 && !store.full(); ++i) l = store.insert(l, i % 8);
  EXPECT_TRUE(store.full());
  EXPECT_EQ(l, LabelStore::kEmpty);
  EXPECT_LE(store.nodeCount(), 6u);
  EXPECT_EQ(store.count(first, 3), 1u);
}

// Running out of label nodes is a limit of the lattice's size, not a bug: the search stops with
// a status naming it; with the default budget the same search finishes.
TEST(SortedMinDijkstra, RunningOutOfLabelNodesIsAStageErrorNotAnException) {
  std::vector<double> perf;  // a path of 12 vertices, every perf distinct
  for (int i = 0; i < 12; ++i) perf.push_back(0.05 * i);
  const NeighbourFn nb = [n = perf.size()](uint32_t v, uint32_t* out) {
    int k = 0;
    if (v > 0) out[k++] = v - 1;
    if (v + 1 < n) out[k++] = v + 1;
    return k;
  };
  TreeParts few;
  few.max_label_nodes = 20;
  const SortedMinTree full = sortedMinDijkstra(perf, nb, 2, nullptr, kV0Tolerance, few);
  EXPECT_EQ(full.status.status, StageStatus::kError);
  EXPECT_NE(full.status.message.find("more than 20 label nodes"), std::string::npos)
      << full.status.message;
  EXPECT_FALSE(reachedVertex(full, full.v0.front()));
  const SortedMinTree enough = sortedMinDijkstra(perf, nb, 2);
  ASSERT_TRUE(enough.status.ok()) << enough.status.message;
  EXPECT_EQ(enough.order.size(), perf.size());
}

// The search's perf index takes the fewest bytes per vertex that hold every value index and
// the "no value" mark: 255 distinct values in one byte, 256 in two, 65,536 in four; each
// reads back the perf it was made from.
TEST(PerfIndex, NarrowestWidthThatHoldsEveryValue) {
  for (const auto& [distinct, width] :
       std::vector<std::pair<uint32_t, int>>{{1, 1}, {255, 1}, {256, 2}, {65535, 2}, {65536, 4}}) {
    std::vector<double> perf;
    for (uint32_t i = 0; i < distinct; ++i) {
      perf.push_back(0.5 * ((i * 7919u) % distinct));  // every value once, shuffled
      if (i % 3 == 0) perf.push_back(kNaN);
    }
    const PerfIndex index = indexPerf(perf);
    ASSERT_EQ(index.width(), width) << distinct;
    ASSERT_EQ(index.size(), perf.size());
    ASSERT_EQ(index.values.size(), distinct);
    for (uint32_t v = 0; v < perf.size(); ++v) {
      if (std::isnan(perf[v])) {
        ASSERT_FALSE(index.has(v)) << distinct << " " << v;
      } else {
        ASSERT_EQ(index.at(v), perf[v]) << distinct << " " << v;
      }
    }
  }
}

TEST(SortedMinDijkstra, ContinuousJointPathCrossesTheSeam) {
  const std::vector<JointSpec> joints = {{"base", 0, -kPi, kPi, true}};
  const Lattice lat(joints, 8, -kPi);
  ASSERT_EQ(lat.cellCount(), 8u);
  const NeighbourFn nb = latticeNeighbours(lat);
  std::vector<double> perf = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.9};
  // Shortest: every cell has the same perf, the prefix rule takes the shorter path.
  EXPECT_EQ(pathToV0(sortedMinDijkstra(perf, nb, 2), 0), (std::vector<uint32_t>{0, 7}));
  EXPECT_EQ(pathToV0(sortedMinDijkstra(perf, nb, 2), 2), (std::vector<uint32_t>{2, 1, 0, 7}));
  // Feasible only across the seam: cell 6 is outside, so 0 .. 5 reach V0 only through it.
  perf[6] = kNaN;
  const SortedMinTree tree = sortedMinDijkstra(perf, nb, 2);
  EXPECT_EQ(pathToV0(tree, 5), (std::vector<uint32_t>{5, 4, 3, 2, 1, 0, 7}));
  // The same ring as an ordinary joint over -180..180 has no path from 5 at all.
  const std::vector<JointSpec> limited = {{"base", 0, -kPi, kPi}};
  const Lattice line(limited, 8, -kPi);
  EXPECT_TRUE(pathToV0(sortedMinDijkstra(perf, latticeNeighbours(line), 2), 5).empty());
}

}  // namespace
}  // namespace lc::runtime
