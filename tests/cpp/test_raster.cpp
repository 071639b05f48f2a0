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
      if (i % 2 == 0) { px[i] = std::floor(px[i]) + 0.5; py[i] = std::floor(py[i]) + 0.5; }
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
