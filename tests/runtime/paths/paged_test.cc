#include "runtime/paths/paged.h"

#include <gtest/gtest.h>

#include <functional>
#include <queue>
#include <random>
#include <vector>

namespace lc::runtime {
namespace {

// The label store's nodes (sorted_min.h): entries keep their values across page boundaries,
// and the array holds whole pages only as it grows (a popped entry's page stays).
TEST(PagedVector, KeepsEntriesAcrossPagesAndHoldsWholePages) {
  PagedVector<uint64_t, 3> a;  // pages of 8 entries
  for (uint64_t i = 0; i < 21; ++i) a.push_back(i * i);
  ASSERT_EQ(a.size(), 21u);
  for (uint64_t i = 0; i < 21; ++i) ASSERT_EQ(a[i], i * i);
  EXPECT_EQ(a.bytes(), 24 * sizeof(uint64_t));
  a[9] = 7;
  a.pop_back();
  a.push_back(5);
  EXPECT_EQ(a[9], 7u);
  EXPECT_EQ(a[20], 5u);
  EXPECT_EQ(a.bytes(), 24 * sizeof(uint64_t));
}

// The path search's frontier (ft_dijkstra.cc): pushes and pops interleaved at random over
// pages of 4 entries (the heap crosses page boundaries both ways) pop the same sequence as
// std::priority_queue, ties included (equal keys, the order of `worse` alone decides values).
TEST(PagedHeap, PopsWhatAPriorityQueuePopsAcrossPages) {
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> key(0, 40);
  std::bernoulli_distribution push(0.6);
  const auto worse = [](int a, int b) { return a < b; };
  PagedHeap<int, decltype(worse), 2> heap(worse);
  std::priority_queue<int, std::vector<int>, decltype(worse)> expect(worse);
  std::size_t largest = 0;
  for (int step = 0; step < 4000; ++step) {
    if (expect.empty() || push(rng)) {
      const int k = key(rng);
      heap.push(k);
      expect.push(k);
    } else {
      ASSERT_EQ(heap.top(), expect.top()) << "step " << step;
      heap.pop();
      expect.pop();
    }
    ASSERT_EQ(heap.size(), expect.size());
    largest = std::max(largest, expect.size());
  }
  while (!expect.empty()) {
    ASSERT_EQ(heap.top(), expect.top());
    heap.pop();
    expect.pop();
  }
  EXPECT_TRUE(heap.empty());
  // It holds its largest size rounded up to a page, nothing more.
  EXPECT_EQ(heap.bytes(), (largest + 3) / 4 * 4 * sizeof(int));
}

}  // namespace
}  // namespace lc::runtime
