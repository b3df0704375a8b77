// PointCache (runtime/optim/point_cache.h): a hit is the exact point's value, never a
// neighbour's; an overwritten entry misses; points are told apart by every coordinate's bits.
#include "runtime/optim/point_cache.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace lc::runtime {
namespace {

TEST(PointCache, HitsOnlyTheExactPoint) {
  PointCache cache(3, 64);
  const std::vector<double> a = {0.1, -0.2, 0.3};
  EXPECT_EQ(cache.find(a), nullptr);
  cache.insert(a, 42.0);
  ASSERT_NE(cache.find(a), nullptr);
  EXPECT_EQ(*cache.find(a), 42.0);
  std::vector<double> b = a;
  b[2] = std::nextafter(b[2], 1.0);  // one ulp away is another point
  EXPECT_EQ(cache.find(b), nullptr);
  std::vector<double> z = {0.0, 0.0, 0.0}, nz = {0.0, -0.0, 0.0};
  cache.insert(z, 1.0);
  EXPECT_EQ(cache.find(nz), nullptr);  // -0 and +0 are kept apart (bit patterns)
}

TEST(PointCache, EveryHitIsTheValueStoredForThatPoint) {
  // Many more points than entries: collisions overwrite, and a hit must still be exact.
  PointCache cache(5, 32);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> k(0, 3);
  auto f = [](const std::vector<double>& x) {
    return x[0] + 10 * x[1] + 100 * x[2] + 1e3 * x[3] + 1e4 * x[4];
  };
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<double> x(5);
    for (double& v : x) v = k(rng);
    if (const double* h = cache.find(x)) {
      ++hits;
      EXPECT_EQ(*h, f(x));
    } else {
      cache.insert(x, f(x));
    }
  }
  EXPECT_GT(hits, 300);  // 32 entries for 1024 points: about 20000 * 32 / 1024 hits
}

TEST(PointCache, AnEntryHoldsWidthValues) {
  // Value and gradient per point (the utility bounder's local runs): all of them come back,
  // and only for the exact point, with collisions (16 entries for 100 points).
  PointCache cache(2, 16, 3);
  EXPECT_EQ(cache.width(), 3u);
  auto f = [](double a, double b) { return std::vector<double>{a * b, b, a}; };
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> k(0, 9);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::vector<double> x = {static_cast<double>(k(rng)), static_cast<double>(k(rng) - 5)};
    if (const double* h = cache.find(x)) {
      ++hits;
      EXPECT_EQ(std::vector<double>(h, h + 3), f(x[0], x[1]));
    } else {
      cache.insert(x, f(x[0], x[1]));
    }
  }
  EXPECT_GT(hits, 100);  // at most about 4000 * 16 / 100 (hash collisions take some)
}

TEST(PointCache, Cacheable) {
  EXPECT_FALSE(PointCache::cacheable(0));
  EXPECT_TRUE(PointCache::cacheable(1));
  EXPECT_TRUE(PointCache::cacheable(PointCache::kMaxDims));
  EXPECT_FALSE(PointCache::cacheable(PointCache::kMaxDims + 1));
}

}  // namespace
}  // namespace lc::runtime
