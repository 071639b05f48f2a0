// Watertight scan conversion of one triangle at pixel centres.
//
// Vertices are snapped to 1/1024 pixel, so every edge function is an exact
// integer in double arithmetic. Each edge is evaluated in a canonical
// direction (lexicographic order of its endpoints), so two triangles sharing
// an edge see exactly opposite values. A sample lying exactly on an edge is
// resolved as if it were moved by the infinitesimal (eps^2, eps): a symbolic
// perturbation applied the same way everywhere, so a ray through a shared
// edge or vertex is counted by exactly one triangle of each fan or edge pair.
#pragma once

#include <algorithm>
#include <cmath>

namespace zsweep {

constexpr double kSubpixel = 1024.0;
// Screen coordinates must stay within [-kGuardBand, size + kGuardBand] for the
// edge functions to be exact; larger triangles are clipped first. With sizes
// up to kMaxImageSize, snapped coordinates stay below 2^25 and every product
// of two differences below 2^52, exact in double.
constexpr double kGuardBand = 4096.0;
constexpr int kMaxImageSize = 16384;

// A vertex in pixel units (x right, y down) with two attributes that are
// affine in screen space (depth-like a1, scalar-like a2).
struct RasterVertex {
  double x, y;
  double a1, a2;
};

namespace raster_detail {
struct Edge {
  double e0;      // value at the first sample of the bounding box
  double dx, dy;  // increment per pixel step in x and in y
  bool tie_in;    // whether E == 0 counts as inside
};

inline Edge makeEdge(double ax, double ay, double bx, double by, double rx, double ry, double sx0, double sy0,
                     bool* degenerate) {
  // Canonical direction: from the lexicographically smaller endpoint.
  if (bx < ax || (bx == ax && by < ay)) {
    std::swap(ax, bx);
    std::swap(ay, by);
  }
  const double ex = bx - ax, ey = by - ay;
  auto E = [&](double px, double py) { return ex * (py - ay) - ey * (px - ax); };
  const double side = E(rx, ry);  // the triangle's side of this edge
  if (side == 0) *degenerate = true;
  const double sgn = side > 0 ? 1.0 : -1.0;
  // Perturbation (eps^2, eps) changes E by ex*eps - ey*eps^2.
  const double pert = ex > 0 ? 1.0 : -1.0;  // ex == 0 implies ey > 0 here
  Edge e;
  e.e0 = sgn * E(sx0, sy0);
  e.dx = sgn * (-ey) * kSubpixel;
  e.dy = sgn * ex * kSubpixel;
  e.tie_in = sgn * pert > 0;
  return e;
}

inline bool inside(double v, bool tie_in) { return v > 0 || (v == 0 && tie_in); }

// Pixel index of a snapped coordinate, clamped in double first so no value
// (however far off screen after a degenerate camera) overflows an int.
inline int firstPixel(double q) { return int(std::ceil(std::min(1e9, std::max(-1e9, (q - kSubpixel / 2) / kSubpixel)))); }
inline int lastPixel(double q) { return int(std::floor(std::min(1e9, std::max(-1e9, (q - kSubpixel / 2) / kSubpixel)))); }
inline bool finite3(const double a[3]) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }
}  // namespace raster_detail

// Calls sink(ix, iy, a1, a2) for every pixel whose centre the triangle covers.
// Attributes are interpolated with the unsnapped vertex positions and clamped
// to the vertices' range (an edge-on sliver may cover a sample its exact plane
// would extrapolate wildly at).
// Only pixels in the inclusive rectangle [rx0, rx1] x [ry0, ry1] are visited.
// Returns false if the triangle covers no pixel of it; *box (if given) gets
// the rectangle of rows and columns scanned, which holds every covered pixel.
template <class Sink>
inline bool rasterTriangle(const RasterVertex v[3], int rx0, int ry0, int rx1, int ry1, Sink&& sink,
                           int box[4] = nullptr) {
  using namespace raster_detail;
  double qx[3], qy[3];
  for (int i = 0; i < 3; ++i) {
    qx[i] = std::nearbyint(v[i].x * kSubpixel);
    qy[i] = std::nearbyint(v[i].y * kSubpixel);
  }
  const double half = kSubpixel / 2;
  if (!finite3(qx) || !finite3(qy)) return false;  // a vertex the view cannot place covers nothing
  double minx = std::min({qx[0], qx[1], qx[2]}), maxx = std::max({qx[0], qx[1], qx[2]});
  double miny = std::min({qy[0], qy[1], qy[2]}), maxy = std::max({qy[0], qy[1], qy[2]});
  int ix0 = std::max(rx0, firstPixel(minx));
  int ix1 = std::min(rx1, lastPixel(maxx));
  int iy0 = std::max(ry0, firstPixel(miny));
  int iy1 = std::min(ry1, lastPixel(maxy));
  if (ix0 > ix1 || iy0 > iy1) return false;

  const double sx0 = ix0 * kSubpixel + half, sy0 = iy0 * kSubpixel + half;
  bool degenerate = false;
  Edge e[3] = {makeEdge(qx[1], qy[1], qx[2], qy[2], qx[0], qy[0], sx0, sy0, &degenerate),
               makeEdge(qx[2], qy[2], qx[0], qy[0], qx[1], qy[1], sx0, sy0, &degenerate),
               makeEdge(qx[0], qy[0], qx[1], qy[1], qx[2], qy[2], sx0, sy0, &degenerate)};
  if (degenerate) return false;  // zero snapped area: no generic ray crosses it
  if (box) {
    box[0] = ix0; box[1] = iy0; box[2] = ix1; box[3] = iy1;
  }

  // Attribute planes from the unsnapped positions.
  const double x10 = v[1].x - v[0].x, y10 = v[1].y - v[0].y;
  const double x20 = v[2].x - v[0].x, y20 = v[2].y - v[0].y;
  const double det = x10 * y20 - x20 * y10;
  double g1x = 0, g1y = 0, g2x = 0, g2y = 0;
  if (det != 0 && std::isfinite(1.0 / det)) {
    const double inv = 1.0 / det;
    const double d1a = v[1].a1 - v[0].a1, d1b = v[2].a1 - v[0].a1;
    const double d2a = v[1].a2 - v[0].a2, d2b = v[2].a2 - v[0].a2;
    g1x = (d1a * y20 - d1b * y10) * inv;
    g1y = (d1b * x10 - d1a * x20) * inv;
    g2x = (d2a * y20 - d2b * y10) * inv;
    g2y = (d2b * x10 - d2a * x20) * inv;
  }
  const double lo1 = std::min({v[0].a1, v[1].a1, v[2].a1}), hi1 = std::max({v[0].a1, v[1].a1, v[2].a1});
  const double lo2 = std::min({v[0].a2, v[1].a2, v[2].a2}), hi2 = std::max({v[0].a2, v[1].a2, v[2].a2});

  // Per row, the span where all three edge functions pass, found by exact
  // evaluation (the values are integers), so slivers cost their area, not
  // their bounding box.
  const int nx = ix1 - ix0;
  auto emit = [&](int ix, int iy) {
    const double cx = ix + 0.5 - v[0].x, cy = iy + 0.5 - v[0].y;
    double a1 = v[0].a1 + g1x * cx + g1y * cy;
    double a2 = v[0].a2 + g2x * cx + g2y * cy;
    a1 = std::min(hi1, std::max(lo1, a1));
    a2 = std::min(hi2, std::max(lo2, a2));
    sink(ix, iy, a1, a2);
  };
  if (nx < 4) {
    // Narrow: test every sample of the box (the span search would cost more).
    for (int iy = iy0; iy <= iy1; ++iy) {
      const double dyr = iy - iy0;
      double w0 = e[0].e0 + dyr * e[0].dy, w1 = e[1].e0 + dyr * e[1].dy, w2 = e[2].e0 + dyr * e[2].dy;
      for (int ix = ix0; ix <= ix1; ++ix, w0 += e[0].dx, w1 += e[1].dx, w2 += e[2].dx)
        if (inside(w0, e[0].tie_in) && inside(w1, e[1].tie_in) && inside(w2, e[2].tie_in)) emit(ix, iy);
    }
    return true;
  }
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double dyr = iy - iy0;
    int lo = 0, hi = nx;
    for (int k = 0; k < 3 && lo <= hi; ++k) {
      const double w = e[k].e0 + dyr * e[k].dy, d = e[k].dx;
      const bool tie = e[k].tie_in;
      if (d == 0) {
        if (!inside(w, tie)) hi = -1;
      } else if (d > 0) {  // passes from some i on
        double g = std::ceil(-w / d);
        int i = !(g > 0) ? 0 : g > nx + 1 ? nx + 1 : int(g);  // NaN-safe
        while (i > 0 && inside(w + (i - 1) * d, tie)) --i;
        while (i <= nx && !inside(w + i * d, tie)) ++i;
        lo = std::max(lo, i);
      } else {  // passes up to some i
        double g = std::floor(w / -d);
        int i = !(g > -1) ? -1 : g > nx ? nx : int(g);  // NaN-safe
        while (i < nx && inside(w + (i + 1) * d, tie)) ++i;
        while (i >= 0 && !inside(w + i * d, tie)) --i;
        hi = std::min(hi, i);
      }
    }
    for (int i = lo; i <= hi; ++i) emit(ix0 + i, iy);
  }
  return true;
}

template <class Sink>
inline bool rasterTriangle(const RasterVertex v[3], int width, int height, Sink&& sink) {
  return rasterTriangle(v, 0, 0, width - 1, height - 1, static_cast<Sink&&>(sink));
}

// Pixel rectangle a triangle may cover (inclusive; empty if x1 < x0).
inline void rasterBounds(const RasterVertex v[3], int* x0, int* y0, int* x1, int* y1) {
  double qx[3], qy[3];
  for (int i = 0; i < 3; ++i) {
    qx[i] = std::nearbyint(v[i].x * kSubpixel);
    qy[i] = std::nearbyint(v[i].y * kSubpixel);
  }
  using namespace raster_detail;
  if (!finite3(qx) || !finite3(qy)) {
    *x0 = *y0 = 0;
    *x1 = *y1 = -1;
    return;
  }
  *x0 = firstPixel(std::min({qx[0], qx[1], qx[2]}));
  *x1 = lastPixel(std::max({qx[0], qx[1], qx[2]}));
  *y0 = firstPixel(std::min({qy[0], qy[1], qy[2]}));
  *y1 = lastPixel(std::max({qy[0], qy[1], qy[2]}));
}

}  // namespace zsweep
