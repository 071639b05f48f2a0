// Watertightness of the scan conversion: rays through shared edges and
// vertices are counted by exactly one triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sweep/raster.h"

using namespace zsweep;

namespace {

void cover(std::vector<int>& count, int w, int h, double x0, double y0, double x1, double y1, double x2, double y2) {
  RasterVertex v[3] = {{x0, y0, 0, 0}, {x1, y1, 0, 0}, {x2, y2, 0, 0}};
  rasterTriangle(v, w, h, [&](int ix, int iy, double, double) { ++count[iy * w + ix]; });
}

}  // namespace

TEST(Raster, FanAroundVertexOnPixelCentre) {
  const int W = 40, H = 40;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<int> count(W * H, 0);
    const double cx = 20.5, cy = 20.5;  // a pixel centre
    int n = 3 + trial % 9;
    std::vector<double> ang(n);
    std::uniform_real_distribution<double> U(0, 2 * M_PI);
    for (double& a : ang) a = U(rng);
    std::sort(ang.begin(), ang.end());
    // Make sure consecutive angles are < pi apart so the fan is a star polygon.
    for (int i = 0; i < n; ++i) ang[i] = 2 * M_PI * (i + 0.5 * (ang[i] / (2 * M_PI))) / n;
    std::vector<double> px(n), py(n);
    std::uniform_real_distribution<double> R(6, 15);
    for (int i = 0; i < n; ++i) {
      double r = R(rng);
      // Some outer vertices exactly on pixel centres too.
      px[i] = cx + r * std::cos(ang[i]);
      py[i] = cy + r * std::sin(ang[i]);
      if (i % 2 == 0) {
        px[i] = std::floor(px[i]) + 0.5;
        py[i] = std::floor(py[i]) + 0.5;
      }
    }
    for (int i = 0; i < n; ++i) {
      int j = (i + 1) % n;
      cover(count, W, H, cx, cy, px[i], py[i], px[j], py[j]);
    }
    EXPECT_EQ(count[20 * W + 20], 1) << "centre vertex pixel, fan of " << n;
    for (int p = 0; p < W * H; ++p) ASSERT_LE(count[p], 1) << "pixel " << p << " counted twice";
    // Pixels inside the disc the fan's outer polygon contains are covered once.
    double inr = 1e9;
    for (int i = 0; i < n; ++i) {
      int j = (i + 1) % n;
      double ex = px[j] - px[i], ey = py[j] - py[i];
      inr = std::min(inr, std::fabs(ex * (cy - py[i]) - ey * (cx - px[i])) / std::hypot(ex, ey));
    }
    for (int iy = 0; iy < H; ++iy)
      for (int ix = 0; ix < W; ++ix) {
        double dx = ix + 0.5 - cx, dy = iy + 0.5 - cy;
        if (std::hypot(dx, dy) < inr - 1e-6) ASSERT_EQ(count[iy * W + ix], 1) << ix << "," << iy;
      }
  }
}

TEST(Raster, GridTriangulationWithVerticesOnPixelCentres) {
  // A 12x12 grid of squares with corners on pixel centres, each split along a
  // random diagonal: every pixel centre strictly inside is covered exactly once,
  // including those on the shared edges and vertices.
  const int W = 64, H = 64;
  std::mt19937 rng(3);
  std::vector<int> count(W * H, 0);
  const double step = 4.0;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) {
      double x0 = 5.5 + i * step, y0 = 5.5 + j * step, x1 = x0 + step, y1 = y0 + step;
      if (rng() & 1) {
        cover(count, W, H, x0, y0, x1, y0, x1, y1);
        cover(count, W, H, x0, y0, x1, y1, x0, y1);
      } else {
        cover(count, W, H, x0, y0, x1, y0, x0, y1);
        cover(count, W, H, x1, y0, x1, y1, x0, y1);
      }
    }
  for (int iy = 0; iy < H; ++iy)
    for (int ix = 0; ix < W; ++ix) {
      double x = ix + 0.5, y = iy + 0.5;
      int c = count[iy * W + ix];
      ASSERT_LE(c, 1);
      if (x > 5.5 && x < 53.5 && y > 5.5 && y < 53.5) ASSERT_EQ(c, 1) << ix << "," << iy;
      if (x < 5.5 || x > 53.5 || y < 5.5 || y > 53.5) ASSERT_EQ(c, 0) << ix << "," << iy;
    }
}

TEST(Raster, SharedEdgeThroughPixelCentresBothWindings) {
  const int W = 32, H = 32;
  std::vector<int> count(W * H, 0);
  // Edge from (2.5, 2.5) to (29.5, 29.5) passes through 28 pixel centres.
  cover(count, W, H, 2.5, 2.5, 29.5, 29.5, 29.5, 2.5);  // clockwise
  cover(count, W, H, 2.5, 2.5, 2.5, 29.5, 29.5, 29.5);  // counter-clockwise
  for (int k = 3; k < 29; ++k) EXPECT_EQ(count[k * W + k], 1) << "diagonal pixel " << k;
  for (int p = 0; p < W * H; ++p) ASSERT_LE(count[p], 1);
}

TEST(Raster, AttributesInterpolateAndClamp) {
  RasterVertex v[3] = {{0, 0, 1.0, 10.0}, {10, 0, 2.0, 20.0}, {0, 10, 3.0, 30.0}};
  int n = 0;
  rasterTriangle(v, 16, 16, [&](int ix, int iy, double a1, double a2) {
    double x = ix + 0.5, y = iy + 0.5;
    EXPECT_NEAR(a1, 1.0 + 0.1 * x + 0.2 * y, 1e-12);
    EXPECT_NEAR(a2, 10.0 + 1.0 * x + 2.0 * y, 1e-12);
    ++n;
  });
  EXPECT_GT(n, 30);
}

TEST(Raster, DegenerateTriangleCoversNothing) {
  RasterVertex v[3] = {{0.5, 0.5, 0, 0}, {5.5, 5.5, 0, 0}, {10.5, 10.5, 0, 0}};
  int n = 0;
  rasterTriangle(v, 16, 16, [&](int, int, double, double) { ++n; });
  EXPECT_EQ(n, 0);
}

namespace {

// The coverage rule evaluated sample by sample in int64 on the snapped
// vertices: inside iff every edge, taken from its lexicographically smaller
// end, has E > 0 on the triangle's side, or E == 0 where the perturbation
// (eps^2, eps) of the sample points inside. Degenerate (zero snapped area):
// nothing.
bool coveredByRule(const int64_t qx[3], const int64_t qy[3], int ix, int iy) {
  const int64_t sx = int64_t(ix) * 1024 + 512, sy = int64_t(iy) * 1024 + 512;
  for (int k = 0; k < 3; ++k) {
    int64_t ax = qx[(k + 1) % 3], ay = qy[(k + 1) % 3], bx = qx[(k + 2) % 3], by = qy[(k + 2) % 3];
    if (bx < ax || (bx == ax && by < ay)) {
      std::swap(ax, bx);
      std::swap(ay, by);
    }
    const int64_t ex = bx - ax, ey = by - ay;
    const int64_t side = ex * (qy[k] - ay) - ey * (qx[k] - ax);
    if (side == 0) return false;
    const int64_t E = (side > 0 ? 1 : -1) * (ex * (sy - ay) - ey * (sx - ax));
    if (E < 0) return false;
    // dE = ex * eps - ey * eps^2: the sign of ex, or of -ey when ex == 0.
    const int64_t pert = (side > 0 ? 1 : -1) * (ex != 0 ? ex : -ey);
    if (E == 0 && pert < 0) return false;
  }
  return true;
}

}  // namespace

// Every size class of the rasterizer (8x8 masks in integer and double lanes,
// row masks, span search), unclipped and clipped to a rectangle, gives
// exactly the samples of the rule; vertices on the sample lattice and on
// shared axis-aligned lines make the ties common.
TEST(Raster, SameSamplesAsTheRuleInEverySizeClass) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  int tested = 0, covered = 0;
  for (int t = 0; t < 20000; ++t) {
    const double size = std::pow(2.0, -2 + 8 * U(rng));  // 1/4 px to 64 px
    const double cx = 40 + 20 * U(rng), cy = 40 + 20 * U(rng);
    RasterVertex v[3];
    for (auto& p : v) {
      p.x = cx + size * (U(rng) - 0.5);
      p.y = cy + size * (U(rng) - 0.5);
      if (rng() % 3 == 0) p.x = std::floor(p.x) + 0.5;  // on a column of sample centres
      if (rng() % 3 == 0) p.y = std::floor(p.y) + 0.5;
      p.a1 = p.a2 = 0;
    }
    if (rng() % 4 == 0) v[1].x = v[0].x;  // an axis-aligned edge
    const bool clip = rng() % 2 == 0;
    const int rx0 = clip ? int(cx) - 3 : 0, ry0 = clip ? int(cy) - 2 : 0;
    const int rx1 = clip ? int(cx) + 2 : 127, ry1 = clip ? int(cy) + 4 : 127;
    int64_t qx[3], qy[3];
    for (int i = 0; i < 3; ++i) {
      qx[i] = int64_t(std::nearbyint(v[i].x * 1024));
      qy[i] = int64_t(std::nearbyint(v[i].y * 1024));
    }
    std::vector<char> got(128 * 128, 0);
    rasterTriangle(v, rx0, ry0, rx1, ry1, [&](int ix, int iy, double, double) {
      ASSERT_TRUE(ix >= rx0 && ix <= rx1 && iy >= ry0 && iy <= ry1);
      ASSERT_EQ(got[iy * 128 + ix], 0) << "sample emitted twice";
      got[iy * 128 + ix] = 1;
    });
    for (int iy = ry0; iy <= ry1; ++iy)
      for (int ix = rx0; ix <= rx1; ++ix) {
        const bool want = coveredByRule(qx, qy, ix, iy);
        covered += want;
        ASSERT_EQ(bool(got[iy * 128 + ix]), want) << "triangle " << t << " sample " << ix << "," << iy;
      }
    ++tested;
  }
  EXPECT_EQ(tested, 20000);
  EXPECT_GT(covered, 100000);  // the cases do cover samples
}
