#include "runtime/paths/sorted_min.h"

#include <algorithm>

namespace lc::runtime {

int compareSortedMin(std::span<const double> a, std::span<const double> b) {
  std::vector<double> za(a.begin(), a.end());
  std::vector<double> zb(b.begin(), b.end());
  std::sort(za.begin(), za.end());
  std::sort(zb.begin(), zb.end());
  const std::size_t n = std::min(za.size(), zb.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (za[i] > zb[i]) return 1;  // larger first difference wins
    if (za[i] < zb[i]) return -1;
  }
  if (za.size() == zb.size()) return 0;
  return za.size() < zb.size() ? 1 : -1;  // a prefix: the shorter path ranks higher
}

namespace {
uint64_t mix(uint64_t x) {  // splitmix64 finaliser: bucket choice only, never equality
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

LabelStore::LabelStore(uint32_t universe_size, uint64_t max_nodes) : max_nodes_(max_nodes) {
  while ((uint64_t{1} << levels_) < universe_size) ++levels_;
  keys_.push_back(0);  // node 0: the all-zero node at every level
  table_.assign(1024, 0);
}

// The table is rebuilt from the nodes, not from the old table: the old one is freed before
// the new one is allocated (no moment holds both, which would be the search's peak). Where a
// node lands depends only on the keys and their order, so it stays
// deterministic, and a lookup finds a key wherever it landed.
void LabelStore::grow() {
  const std::size_t slots = table_.size() * 2;
  std::vector<uint32_t>().swap(table_);
  table_.assign(slots, 0);
  const std::size_t mask = slots - 1;
  for (uint32_t id = 1; id < keys_.size(); ++id) {
    std::size_t slot = mix(keys_[id]) & mask;
    while (table_[slot] != 0) slot = (slot + 1) & mask;
    table_[slot] = id;
  }
}

LabelStore::Label LabelStore::intern(uint64_t k) {
  if (k == 0) return kEmpty;  // two empty children: the empty node itself
  if (2 * (keys_.size() + 1) > table_.size()) grow();
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = mix(k) & mask;
  while (table_[slot] != 0) {
    if (keys_[table_[slot]] == k) return table_[slot];  // exact key equality
    slot = (slot + 1) & mask;
  }
  if (keys_.size() >= max_nodes_) {
    full_ = true;
    return kEmpty;
  }
  const Label id = static_cast<Label>(keys_.size());
  keys_.push_back(k);
  table_[slot] = id;
  return id;
}

LabelStore::Label LabelStore::insert(Label label, uint32_t value_index) {
  // Walk down, remembering the path, then rebuild it bottom-up through the intern table.
  Label path[64];
  Label n = label;
  for (int level = levels_; level > 0; --level) {
    path[level] = n;
    const uint64_t k = keys_[n];
    n = ((value_index >> (level - 1)) & 1u) ? rightOf(k) : leftOf(k);
  }
  const uint64_t old_count = n == kEmpty ? 0 : leftOf(keys_[n]);
  Label built = intern(((old_count + 1) << 32) | kLeafTag);
  for (int level = 1; level <= levels_; ++level) {
    const uint64_t k = keys_[path[level]];
    const bool right = (value_index >> (level - 1)) & 1u;
    const uint64_t l = right ? leftOf(k) : built;
    const uint64_t r = right ? built : rightOf(k);
    built = intern((l << 32) | r);
  }
  return full_ ? kEmpty : built;
}

int LabelStore::compare(Label a, Label b) const {
  if (a == b) return 0;
  for (int level = levels_; level > 0; --level) {
    const uint64_t ka = keys_[a];
    const uint64_t kb = keys_[b];
    // Smaller values decide first: if the left halves differ the answer lies there.
    if (leftOf(ka) != leftOf(kb)) {
      a = leftOf(ka);
      b = leftOf(kb);
    } else {
      a = rightOf(ka);
      b = rightOf(kb);
    }
  }
  const uint64_t ca = a == kEmpty ? 0 : leftOf(keys_[a]);
  const uint64_t cb = b == kEmpty ? 0 : leftOf(keys_[b]);
  return ca < cb ? 1 : -1;  // a != b here, so the counts differ: fewer copies wins
}

uint32_t LabelStore::count(Label label, uint32_t value_index) const {
  Label n = label;
  for (int level = levels_; level > 0; --level) {
    const uint64_t k = keys_[n];
    n = ((value_index >> (level - 1)) & 1u) ? rightOf(k) : leftOf(k);
  }
  return n == kEmpty ? 0 : leftOf(keys_[n]);
}

}  // namespace lc::runtime
