// The tile's pixel lists and the constant-time transfer-function cursor used
// by compositing, each against a plain model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "integrate/tf_lookup.h"
#include "sweep/pixel_lists.h"

namespace zsweep {
namespace {

// Random inserts and front consumption on a few pixels, enough to force
// block growth and compaction, checked against sorted std::vectors.
TEST(PixelLists, MatchesSortedModelThroughGrowthAndCompaction) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  PixelLists L;
  for (int round = 0; round < 3; ++round) {  // reset keeps the arena: reuse must be clean
    L.reset(4, 2);
    std::vector<std::vector<ListEntry>> model(8);
    for (int step = 0; step < 20000; ++step) {
      const uint32_t p = rng() % 8;
      if (U(rng) < 0.6) {
        // Mostly increasing depths (as in a sweep), sometimes earlier ones.
        const double z = step * 1e-3 - (U(rng) < 0.3 ? U(rng) : 0.0);
        const uint32_t flags = rng() % 8;
        auto& m = model[p];
        auto it = std::upper_bound(m.begin(), m.end(), z, [](double a, const ListEntry& e) { return a < e.z; });
        const uint32_t expect_depth = uint32_t(m.end() - it);
        m.insert(it, {z, float(p), flags});
        uint32_t count;
        EXPECT_EQ(L.insert(p, z, float(p), flags, &count), expect_depth);
        EXPECT_EQ(count, uint32_t(m.size()));
      } else {
        const uint32_t n = L.count(p) ? rng() % (L.count(p) + 1) : 0;
        model[p].erase(model[p].begin(), model[p].begin() + n);
        L.consume(p, n);
      }
      const auto& m = model[p];
      ASSERT_EQ(L.count(p), m.size());
      EXPECT_EQ(L.headZ(p), m.empty() ? std::numeric_limits<double>::infinity() : m.front().z);
      const ListEntry* e = L.entries(p);
      for (size_t i = 0; i < m.size(); ++i) {
        ASSERT_EQ(e[i].z, m[i].z);
        ASSERT_EQ(e[i].flags, m[i].flags);
      }
    }
  }
}

TEST(PixelLists, OnlyCoveredPixelsTakeBlocks) {
  PixelLists L;
  L.reset(32, 32);
  const size_t empty = L.bytes();
  uint32_t count;
  L.insert(5, 1.0, 0.f, 0, &count);
  EXPECT_EQ(count, 1u);
  EXPECT_GT(L.bytes(), empty);
  EXPECT_LE(L.bytes(), empty + 2 * PixelLists::kFirstBlock * sizeof(ListEntry) + 64);
}

void expectSameCursor(const TFTable& tf, const TFLookup& lk, double s) {
  const detail::Cursor a = detail::cursorAt(tf, s), b = lk.at(s);
  ASSERT_EQ(a.u, b.u) << "s = " << s;
  ASSERT_EQ(a.at_point, b.at_point) << "s = " << s;
  // Bit for bit: compositing must not depend on which path found the cursor.
  const double va[4] = {a.v.r, a.v.g, a.v.b, a.v.t}, vb[4] = {b.v.r, b.v.g, b.v.b, b.v.t};
  for (int k = 0; k < 4; ++k)
    if (!(std::isnan(va[k]) && std::isnan(vb[k]))) ASSERT_EQ(va[k], vb[k]) << "s = " << s << " channel " << k;
  // A scalar strictly inside an interval: that interval, and the same cursor from it.
  const uint32_t u = lk.interval(s);
  if (u == 0) {
    ASSERT_TRUE(a.at_point || a.u == 0 || a.u == tf.size()) << "s = " << s;
    return;
  }
  ASSERT_EQ(u, a.u) << "s = " << s;
  ASSERT_FALSE(a.at_point);
  const detail::Cursor c = lk.inInterval(u, s);
  const double vc[4] = {c.v.r, c.v.g, c.v.b, c.v.t};
  for (int k = 0; k < 4; ++k) ASSERT_EQ(va[k], vc[k]) << "s = " << s << " channel " << k;
}

// A lookup rebuilt for a transfer function without two distinct points keeps
// nothing of the previous one's intervals.
TEST(TFLookup, RebuiltForOnePointForgetsIntervals) {
  TransferFunction many, one;
  for (int i = 0; i < 5; ++i) many.points.push_back({double(i), 0.1 * i, 0.2, 0.3, 1.0 + i});
  one.points.push_back({2.0, 0.5, 0.5, 0.5, 1.0});
  TFTable a, b;
  ASSERT_TRUE(TFTable::build(many, &a).ok());
  ASSERT_TRUE(TFTable::build(one, &b).ok());
  TFLookup lk;
  lk.build(a);
  EXPECT_EQ(lk.interval(1.5), 2u);
  lk.build(b);
  for (double s : {-1.0, 1.5, 2.0, 2.5, 7.0}) {
    EXPECT_EQ(lk.interval(s), 0u) << s;
    expectSameCursor(b, lk, s);
  }
}

TEST(TFLookup, SameCursorAsBinarySearch) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  for (int t = 0; t < 200; ++t) {
    TransferFunction f;
    const int n = 1 + int(rng() % 9);
    double s = (U(rng) - 0.5) * std::pow(10.0, int(rng() % 7) - 3);
    for (int i = 0; i < n; ++i) {
      f.points.push_back({s, U(rng), U(rng), U(rng), U(rng) * 3});
      const double r = U(rng);
      // Steps (repeated s), points closer than a bin, and wide gaps.
      s += r < 0.2 ? 0.0 : r < 0.4 ? 1e-9 * std::fabs(s + 1) : U(rng) * std::pow(10.0, int(rng() % 5) - 2);
    }
    TFTable tf;
    ASSERT_TRUE(TFTable::build(f, &tf).ok());
    TFLookup lk;
    lk.build(tf);
    const double lo = f.points.front().s, hi = f.points.back().s, w = hi - lo;
    for (const TFPoint& p : f.points) {
      expectSameCursor(tf, lk, p.s);
      expectSameCursor(tf, lk, std::nextafter(p.s, -1e300));
      expectSameCursor(tf, lk, std::nextafter(p.s, 1e300));
    }
    for (int i = 0; i < 2000; ++i) expectSameCursor(tf, lk, lo - 0.1 * w + U(rng) * 1.2 * w);
    expectSameCursor(tf, lk, std::numeric_limits<double>::quiet_NaN());
    expectSameCursor(tf, lk, std::numeric_limits<double>::infinity());
    expectSameCursor(tf, lk, -std::numeric_limits<double>::infinity());
  }
}

}  // namespace
}  // namespace zsweep
