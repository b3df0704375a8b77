#pragma once
// Memos of libm's sine and cosine at exact arguments. SinCosMemo: one small direct-mapped
// table per sincos step of a tape (the point evaluators). memoSin / memoCos: one table per
// thread for each (the interval and affine evaluators' endpoint and centre values, which sit
// on the same lattice).
// The decomposition evaluates util at points whose joint values repeat: every cell's
// samples sit at the same relative places, so along each joint only a few values occur per
// lattice row, and a local run's coordinates clipped to the box are the box's bounds. A hit
// costs a hash and two loads instead of a libm call. Keys are the
// argument's bit pattern and every entry holds sincos of its own key (entries start at 0,
// whose sine and cosine are exactly 0 and 1), so a hit gives exactly the bits a call would:
// results never change, whatever was evaluated before (determinism for any --threads).

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lc::runtime {

/// The entry of a 2^bits-entry direct-mapped memo for an argument's bit pattern (Fibonacci
/// hashing: the top bits of key * 2^64 / phi).
constexpr std::size_t memoEntry(uint64_t key, unsigned bits) {
  return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ull) >> (64 - bits));
}

class SinCosMemo {
 public:
  static constexpr unsigned kBits = 11;  ///< 2048 entries per table (48 KiB)
  explicit SinCosMemo(std::size_t tables = 0) : entries_(tables << kBits) {}
  std::size_t tables() const { return entries_.size() >> kBits; }

  /// sin(x) and cos(x) as ::sincos gives them, from table `table` (< tables).
  void sincos(std::size_t table, double x, double* s, double* c) {
    const uint64_t key = std::bit_cast<uint64_t>(x);
    Entry& e = entries_[(table << kBits) + memoEntry(key, kBits)];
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

namespace detail {

/// A thread's memo of one function; constant-initialised (an entry starts at +0.0 and the
/// function's value there), so reading it costs no guard.
template <double (*F)(double), int kAtZero>
struct ThreadMemo {
  static constexpr unsigned kBits = 11;
  struct Entry {
    uint64_t key = 0;
    double value = kAtZero;
  };
  Entry entries[std::size_t{1} << kBits];

  double operator()(double x) {
    const uint64_t key = std::bit_cast<uint64_t>(x);
    Entry& e = entries[memoEntry(key, kBits)];
    if (e.key != key) {
      e.value = F(x);
      e.key = key;
    }
    return e.value;
  }
};

inline double libmSin(double x) { return std::sin(x); }
inline double libmCos(double x) { return std::cos(x); }

}  // namespace detail

/// std::sin(x), bit for bit, from this thread's memo.
inline double memoSin(double x) {
  static thread_local detail::ThreadMemo<detail::libmSin, 0> memo;
  return memo(x);
}

/// std::cos(x), bit for bit, from this thread's memo.
inline double memoCos(double x) {
  static thread_local detail::ThreadMemo<detail::libmCos, 1> memo;
  return memo(x);
}

}  // namespace lc::runtime
