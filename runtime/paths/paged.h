#pragma once
// Growing arrays that never copy themselves, for the path search's two structures of unknown
// size (ft_dijkstra.cc): its frontier (PagedHeap) and the label store's nodes (sorted_min.h).
//
// Why not std::vector / std::priority_queue: a vector grows by doubling and copies itself as it
// does, so E entries hold the next power of two at or above E, and 1.5 times that while it
// reallocates: 1.5x to 3x the entries, and the frontier and the label store are the search's
// largest structures after its per-vertex arrays. Pages are allocated as the array grows and never
// copied: it holds its largest size rounded up to a page.

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace lc::runtime {

/// An append-only array of T in pages of 2^kPageShift entries.
template <class T, int kPageShift = 14>
class PagedVector {
 public:
  static constexpr std::size_t kPageEntries = std::size_t{1} << kPageShift;

  std::size_t size() const { return size_; }
  /// Bytes of the pages held.
  std::size_t bytes() const { return pages_.size() * kPageEntries * sizeof(T); }
  T& operator[](std::size_t i) { return pages_[i >> kPageShift][i & (kPageEntries - 1)]; }
  const T& operator[](std::size_t i) const {
    return pages_[i >> kPageShift][i & (kPageEntries - 1)];
  }
  void push_back(const T& x) {
    if (size_ == pages_.size() * kPageEntries) pages_.emplace_back(new T[kPageEntries]);
    (*this)[size_++] = x;
  }
  /// Drops the last entry (its page stays allocated for the next push).
  void pop_back() { --size_; }

 private:
  std::vector<std::unique_ptr<T[]>> pages_;
  std::size_t size_ = 0;
};

/// A binary heap on a PagedVector: top() is an entry no other is better than. Its pops come
/// out in the order of `Worse` (a strict weak order: worse(a, b) when a ranks below b); with a
/// total order, as the search's (ties by vertex id), any heap pops the same sequence as
/// std::priority_queue.
template <class T, class Worse, int kPageShift = 14>
class PagedHeap {
 public:
  explicit PagedHeap(Worse worse) : worse_(std::move(worse)) {}

  bool empty() const { return a_.size() == 0; }
  std::size_t size() const { return a_.size(); }
  /// Bytes of the pages held (the largest size so far, rounded up to a page).
  std::size_t bytes() const { return a_.bytes(); }
  const T& top() const { return a_[0]; }

  void push(const T& x) {
    a_.push_back(x);
    siftUp(a_.size() - 1, x);
  }

  void pop() {
    const T last = a_[a_.size() - 1];
    a_.pop_back();
    if (a_.size() > 0) siftDown(last);
  }

 private:
  /// Places x at hole i or above it, moving worse parents down.
  void siftUp(std::size_t i, const T& x) {
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!worse_(a_[parent], x)) break;
      a_[i] = a_[parent];
      i = parent;
    }
    a_[i] = x;
  }

  /// Places x (the former last entry) from the root's hole down, moving the better child up.
  void siftDown(const T& x) {
    const std::size_t n = a_.size();
    std::size_t i = 0;
    while (true) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && worse_(a_[child], a_[child + 1])) ++child;
      if (!worse_(x, a_[child])) break;
      a_[i] = a_[child];
      i = child;
    }
    a_[i] = x;
  }

  PagedVector<T, kPageShift> a_;
  Worse worse_;
};

}  // namespace lc::runtime
