#pragma once
// A memo of sincos at exact arguments, one small direct-mapped table per sincos step of a
// tape. The decomposition evaluates util at points whose joint values repeat: every cell's
// samples sit at the same relative places, so along each joint only a few values occur per
// lattice row, and a local run's coordinates clipped to the box are the box's bounds. libm's
// sincos is about a fifth of a certified run; a hit costs a hash and two loads. Keys are the
// argument's bit pattern and every entry holds sincos of its own key (entries start at 0,
// whose sine and cosine are exactly 0 and 1), so a hit gives exactly the bits a call would:
// results never change, whatever was evaluated before (determinism for any --threads).

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lc::runtime {

class SinCosMemo {
 public:
  static constexpr unsigned kBits = 11;  ///< 2048 entries per table (48 KiB)
  explicit SinCosMemo(std::size_t tables = 0) : entries_(tables << kBits) {}
  std::size_t tables() const { return entries_.size() >> kBits; }

  /// sin(x) and cos(x) as ::sincos gives them, from table `table` (< tables).
  void sincos(std::size_t table, double x, double* s, double* c) {
    const uint64_t key = std::bit_cast<uint64_t>(x);
    Entry& e = entries_[(table << kBits) + ((key * 0x9e3779b97f4a7c15ull) >> (64 - kBits))];
    if (e.key != key) {
      ::sincos(x, &e.sin, &e.cos);
      e.key = key;
    }
    *s = e.sin;
    *c = e.cos;
  }

 private:
  struct Entry {
    uint64_t key = 0;  // +0.0
    double sin = 0.0, cos = 1.0;
  };
  std::vector<Entry> entries_;
};

}  // namespace lc::runtime
