#pragma once
// The sorted-minimum order on paths (paper 4.5, docs/semantics.md 6) and the persistent label
// store that lets Dijkstra compare paths exactly without copying them.
//
// Order. A path's label is the multiset of perf values of its cells. Sort each label
// ascending and compare lexicographically: the larger first difference wins; if one list is a
// prefix of the other the shorter path wins. Equivalently (pad the sorted lists with +inf):
//   A beats B  <=>  at the smallest value y whose multiplicity differs, m_A(y) < m_B(y).
// Proof: let i be the first index where the sorted lists differ, A[i] > B[i] (or A ended, i.e.
// A[i] = +inf); y = B[i]. Below y both lists hold the same elements (the common prefix), and
// A holds one fewer copy of y than B. Conversely the smallest differing multiplicity locates
// the first differing index. Two consequences used by Dijkstra (ft_dijkstra.h):
//   (1) adding a value x to both labels adds 1 to both multiplicities at x: the order (and
//       ties) are preserved exactly under extension by a common cell;
//   (2) A + {x} vs A: the only differing value is x, where A has fewer: A strictly wins, so
//       extending a path strictly worsens it.
// Perf values are compared as exact doubles (no tolerance): the order is then a total
// preorder, deterministic, and ties mean bitwise-equal multisets. A tolerance would make
// "equal" non-transitive and Dijkstra's correctness argument would break.

#include <cstdint>
#include <span>
#include <vector>

#include "runtime/paths/paged.h"

namespace lc::runtime {

/// Reference comparison of two explicit perf lists (any order; copies and sorts them).
/// Returns +1 if `a` ranks higher (is better), -1 if `b` does, 0 if the sorted lists are equal.
/// O((n + m) log(n + m)). Used by tests and for small inputs; Dijkstra uses LabelStore.
int compareSortedMin(std::span<const double> a, std::span<const double> b);

/// Persistent multisets over a fixed universe of values, hash-consed so that equality of any
/// two sub-multisets is one integer comparison. Each label is the root of a segment tree over
/// the universe's value indices; inserting a value copies one root-to-leaf path (O(log K) new
/// or shared nodes). Nodes are interned by their children's ids, so (by induction on the
/// level) two nodes at the same level have the same id iff they hold the same counts: the
/// comparison below is exact, not probabilistic.
///
/// Not thread safe (single Dijkstra); memory 8 bytes per created node (paged: no copy as it
/// grows) plus its intern table's 4 per slot (2 to 4 slots per node).
class LabelStore {
 public:
  using Label = uint32_t;
  static constexpr Label kEmpty = 0;                  ///< the empty multiset (every count zero)
  static constexpr uint64_t kMaxNodes = 0xfffffffeu;  ///< node ids are 32-bit

  /// `universe_size` distinct values, referred to by index 0..universe_size-1 in ascending
  /// value order (index order IS value order). At most max_nodes nodes (tests lower it).
  explicit LabelStore(uint32_t universe_size, uint64_t max_nodes = kMaxNodes);

  /// label + {value_index}; `label` stays valid (persistence). When the node budget runs out
  /// it returns kEmpty and full() turns true: a limit a huge lattice can reach, not a bug, so
  /// the caller stops with a status (the labels made so far stay valid).
  Label insert(Label label, uint32_t value_index);
  bool full() const { return full_; }
  /// Sorted-minimum comparison: +1 if a is better, -1 if b is, 0 if equal. O(log K): walk down
  /// both trees, into the left half whenever the left halves differ (smaller values decide
  /// first), to the leaf of the smallest differing value; fewer copies there wins.
  int compare(Label a, Label b) const;
  /// Multiplicity of value_index in the label (tests, O(log K)).
  uint32_t count(Label label, uint32_t value_index) const;
  std::size_t nodeCount() const { return keys_.size(); }
  /// Bytes its arrays hold; the next growth at most doubles it.
  std::size_t bytes() const { return keys_.bytes() + table_.capacity() * sizeof(uint32_t); }

 private:
  static constexpr uint32_t kLeafTag = 0xffffffffu;
  uint64_t key(Label n) const { return keys_[n]; }
  static uint32_t leftOf(uint64_t k) { return static_cast<uint32_t>(k >> 32); }
  static uint32_t rightOf(uint64_t k) { return static_cast<uint32_t>(k); }
  Label intern(uint64_t key);
  void grow();

  uint64_t max_nodes_;
  bool full_ = false;
  int levels_ = 0;               ///< tree depth: 2^levels_ >= universe size
  PagedVector<uint64_t> keys_;   ///< per node: left << 32 | right, or count << 32 | kLeafTag
  std::vector<uint32_t> table_;  ///< open addressing over node ids (0 = empty slot)
};

}  // namespace lc::runtime
