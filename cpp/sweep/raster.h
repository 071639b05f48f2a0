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
#include <cstdint>
#if defined(__wasm_simd128__)
#include <wasm_simd128.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "integrate/round_int.h"
#include "zsweep/limits.h"

#if defined(__GNUC__) || defined(__clang__)
#define ZSWEEP_INLINE __attribute__((always_inline))
#else
#define ZSWEEP_INLINE
#endif

namespace zsweep {

constexpr double kSubpixel = 1024.0;
// Screen coordinates must stay within [-kGuardBand, size + kGuardBand] for the
// edge functions to be exact; larger triangles are clipped first. With sizes
// up to kMaxImageSize, snapped coordinates stay below 2^25 and every product
// of two differences below 2^52, exact in double.
constexpr double kGuardBand = 4096.0;
constexpr int kMaxImageSize = int(limits::maxImageSize);
// Bounding boxes narrower than this many samples are tested sample by sample.
constexpr int kBoxTestWidth = 16;

// std::nearbyint(v * kSubpixel): the snapping of every vertex the rasterizer
// and the facing test use. Where nearbyint is a library call (x86-64 without
// SSE4.1), the same in the default rounding mode: adding and taking away 2^52
// rounds to an integer, ties to even; copysign keeps the sign of a zero;
// larger magnitudes (and infinities, NaN) are integers already.
inline double snapToSubpixel(double v) {
  const double x = v * kSubpixel;
#if defined(__SSE4_1__) || defined(__wasm__) || defined(__aarch64__)
  return std::nearbyint(x);  // one instruction here
#else
  constexpr double k2p52 = 4503599627370496.0;
  if (!(std::fabs(x) < k2p52)) return x;
  const double r = x >= 0 ? (x + k2p52) - k2p52 : (x - k2p52) + k2p52;
  return std::copysign(r, x);
#endif
}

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
  // E is an exact integer at every sample, so "E > 0, or E == 0 when the
  // perturbation says inside" is the single comparison E > th, th = -1/2 or 1/2.
  double th;
};

inline Edge makeEdge(double ax, double ay, double bx, double by, double rx, double ry, double sx0, double sy0,
                     bool* degenerate) {
  // The edge in the canonical direction (from the lexicographically smaller
  // endpoint) with E > 0 on the triangle's side, the perturbation (eps^2, eps)
  // breaking ties. Without the swap to that direction: E is an exact integer
  // from either endpoint, so flipping the direction only negates E and the
  // side's sign takes that back; the direction only shows in the tie rule.
  // No branch on the orientation: V8 compiles each select of a double to a
  // branch, and the edges' orientations are what it would mispredict on.
  const double ex = bx - ax, ey = by - ay;
  auto E = [&](double px, double py) { return ex * (py - ay) - ey * (px - ax); };
  const double side = E(rx, ry);  // the triangle's side of this edge
  *degenerate |= side == 0;
  const double sgn = std::copysign(1.0, side);
  // The perturbation changes canonical E by ex*eps - ey*eps^2: its sign is
  // that of ex, or of -ey where ex == 0, taken in the canonical direction;
  // times the side's sign in it, the direction cancels (ex, ey not both 0 here).
  // (ex == 0 is rare: that branch predicts well.)
  const double key = ex != 0 ? ex : -ey;
  Edge e;
  e.e0 = sgn * E(sx0, sy0);
  e.dx = sgn * (-ey) * kSubpixel;
  e.dy = sgn * ex * kSubpixel;
  e.th = std::copysign(0.5, -(key * side));  // -1/2 where the tie counts as inside
  return e;
}

// Pixel index of a snapped coordinate, clamped in double first so no value
// (however far off screen after a degenerate camera) overflows an int.
inline int firstPixel(double q) {
  return int(std::ceil(std::min(1e9, std::max(-1e9, (q - kSubpixel / 2) / kSubpixel))));
}
inline int lastPixel(double q) {
  return int(std::floor(std::min(1e9, std::max(-1e9, (q - kSubpixel / 2) / kSubpixel))));
}
typedef int32_t I4 __attribute__((vector_size(16)));
// Bit c set where lane c is all ones (the lanes of a vector compare).
inline uint32_t bitmask4(I4 v) {
#if defined(__wasm_simd128__)
  return uint32_t(wasm_i32x4_bitmask(v128_t(v)));
#elif defined(__SSE2__)
  return uint32_t(_mm_movemask_ps(_mm_castsi128_ps(__m128i(v))));
#else
  return uint32_t(v[0] & 1) | uint32_t(v[1] & 1) << 1 | uint32_t(v[2] & 1) << 2 | uint32_t(v[3] & 1) << 3;
#endif
}
typedef double D2 __attribute__((vector_size(16)));
// std::min(hi, x) and std::max(lo, x) in both lanes, NaN and all: one
// instruction each (V8 compiles a scalar clamp to compares and branches).
inline D2 clampMin(D2 hi, D2 x) {
#if defined(__wasm_simd128__)
  return __builtin_wasm_pmin_f64x2(hi, x);  // x < hi ? x : hi
#elif defined(__SSE2__)
  return D2(_mm_min_pd(__m128d(x), __m128d(hi)));
#else
  return D2{std::min(hi[0], x[0]), std::min(hi[1], x[1])};
#endif
}
inline D2 clampMax(D2 lo, D2 x) {
#if defined(__wasm_simd128__)
  return __builtin_wasm_pmax_f64x2(lo, x);  // lo < x ? x : lo
#elif defined(__SSE2__)
  return D2(_mm_max_pd(__m128d(x), __m128d(lo)));
#else
  return D2{std::max(lo[0], x[0]), std::max(lo[1], x[1])};
#endif
}
inline bool finite3(const double a[3]) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }
}  // namespace raster_detail

// Calls sink(ix, iy, a1, a2) for every pixel whose centre the triangle covers
// within the inclusive rectangle [ix0, ix1] x [iy0, iy1], which must be
// non-empty and the intersection of rasterBounds (so the snapped vertices are
// finite) with a rectangle of the image: callers that know the bounds from
// per-vertex data need not snap and round the box per face.
// Attributes are interpolated with the unsnapped vertex positions and clamped
// to the vertices' range (an edge-on sliver may cover a sample its exact plane
// would extrapolate wildly at).
// Returns false if the triangle's snapped area is zero (it covers nothing).
template <class Sink>
ZSWEEP_INLINE inline bool rasterTriangleInBox(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                                              int ix0, int iy0, int ix1, int iy1, Sink&& sink) {
  using namespace raster_detail;
  const RasterVertex* v[3] = {&v0, &v1, &v2};
  double qx[3], qy[3];
  for (int i = 0; i < 3; ++i) {
    qx[i] = snapToSubpixel(v[i]->x);
    qy[i] = snapToSubpixel(v[i]->y);
  }
  const double half = kSubpixel / 2;
  const double sx0 = ix0 * kSubpixel + half, sy0 = iy0 * kSubpixel + half;
  bool degenerate = false;
  Edge e[3] = {makeEdge(qx[1], qy[1], qx[2], qy[2], qx[0], qy[0], sx0, sy0, &degenerate),
               makeEdge(qx[2], qy[2], qx[0], qy[0], qx[1], qy[1], sx0, sy0, &degenerate),
               makeEdge(qx[0], qy[0], qx[1], qy[1], qx[2], qy[2], sx0, sy0, &degenerate)};
  if (degenerate) return false;  // zero snapped area: no generic ray crosses it

  // Attribute planes from the unsnapped positions.
  const double x10 = v1.x - v0.x, y10 = v1.y - v0.y;
  const double x20 = v2.x - v0.x, y20 = v2.y - v0.y;
  const double det = x10 * y20 - x20 * y10;
  double g1x = 0, g1y = 0, g2x = 0, g2y = 0;
  if (det != 0 && std::isfinite(1.0 / det)) {
    const double inv = 1.0 / det;
    const double d1a = v1.a1 - v0.a1, d1b = v2.a1 - v0.a1;
    const double d2a = v1.a2 - v0.a2, d2b = v2.a2 - v0.a2;
    g1x = (d1a * y20 - d1b * y10) * inv;
    g1y = (d1b * x10 - d1a * x20) * inv;
    g2x = (d2a * y20 - d2b * y10) * inv;
    g2y = (d2b * x10 - d2a * x20) * inv;
  }
  // Both attributes in the lanes of one vector, each lane the scalar operations' result.
  const D2 base = {v0.a1, v0.a2}, gx = {g1x, g2x}, gy = {g1y, g2y};
  const D2 at1 = {v1.a1, v1.a2}, at2 = {v2.a1, v2.a2};
  const D2 alo = clampMin(clampMin(base, at1), at2), ahi = clampMax(clampMax(base, at1), at2);

  // Per row, the span where all three edge functions pass, found by exact
  // evaluation (the values are integers), so slivers cost their area, not
  // their bounding box.
  const int nx = ix1 - ix0;
  // Inlined by force: clang (WASM) otherwise calls it once per pixel.
  auto emit = [&](int ix, int iy) ZSWEEP_INLINE {
    const double cx = ix + 0.5 - v0.x, cy = iy + 0.5 - v0.y;
    const D2 a = clampMin(ahi, clampMax(alo, base + gx * cx + gy * cy));
    sink(ix, iy, a[0], a[1]);
  };
  const int ny = iy1 - iy0;
  if (nx < 8 && ny < 8) {
    // Small (most faces of a fine mesh): every sample of an 8-wide box into a
    // 64-bit mask with fixed-length, branch-free loops, then one emit per set
    // bit. Which samples a triangle covers is what branches would mispredict
    // on. The edge values are integers below 2^53, exact in any order.
    const uint64_t cols = (uint64_t(2) << nx) - 1;
    uint64_t m = 0;
    bool fits = true;  // every edge value of the box below 2^30: int32 lanes are exact
    for (int k = 0; k < 3; ++k)
      fits &= std::fabs(e[k].e0) + 8 * (std::fabs(e[k].dx) + std::fabs(e[k].dy)) < 1073741824.0;
    if (fits) {
      // A triangle about the size of its box (not clipped from a larger one):
      // four samples per integer compare; E > th is E > -1 or E > 0.
      // Named vectors, not arrays: clang keeps arrays of them in memory. Three
      // conversions an edge, the lanes in integers (a WASM conversion of a
      // double costs V8 a range check).
      const I4 c4 = {0, 1, 2, 3};
      auto lanes = [&](const Edge& g, I4* lo, I4* hi, I4* d, I4* t) ZSWEEP_INLINE {
        const int32_t e0 = nearestInt32(g.e0), dx = nearestInt32(g.dx);
        *lo = c4 * dx + e0;
        *hi = *lo + 4 * dx;
        *d = I4{} + nearestInt32(g.dy);
        *t = I4{} - int32_t(g.th < 0);  // -1 or 0, without a select
      };
      I4 l0, l1, l2, h0, h1, h2, d0, d1, d2, t0, t1, t2;
      lanes(e[0], &l0, &h0, &d0, &t0);
      lanes(e[1], &l1, &h1, &d1, &t1);
      lanes(e[2], &l2, &h2, &d2, &t2);
      for (int r = 0; r <= ny; ++r) {
        const uint64_t row = bitmask4((l0 > t0) & (l1 > t1) & (l2 > t2)) | bitmask4((h0 > t0) & (h1 > t1) & (h2 > t2))
                                                                               << 4;
        m |= (row & cols) << (8 * r);
        l0 += d0;
        l1 += d1;
        l2 += d2;
        h0 += d0;
        h1 += d1;
        h2 += d2;
      }
    } else {
      double cx[3][8];
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 8; ++c) cx[k][c] = e[k].e0 + c * e[k].dx;
      const double t0 = e[0].th, t1 = e[1].th, t2 = e[2].th;
      for (int r = 0; r <= ny; ++r) {
        const double r0 = r * e[0].dy, r1 = r * e[1].dy, r2 = r * e[2].dy;
        uint64_t row = 0;
        for (int c = 0; c < 8; ++c)
          row |= uint64_t((cx[0][c] + r0 > t0) & (cx[1][c] + r1 > t1) & (cx[2][c] + r2 > t2)) << c;
        m |= (row & cols) << (8 * r);
      }
    }
    for (; m; m &= m - 1) {
      const int b = __builtin_ctzll(m);
      emit(ix0 + (b & 7), iy0 + (b >> 3));
    }
    return true;
  }
  if (nx < kBoxTestWidth) {
    // Narrow (most faces of a fine mesh): test every sample of the box, three
    // adds and compares each; the span search costs more per row than that.
    // The tests of a row go into a bit mask without a branch (whether a
    // sample is covered is what a branch would mispredict on); the covered
    // samples of a row are contiguous (the triangle is convex).
    const double t0 = e[0].th, t1 = e[1].th, t2 = e[2].th;
    for (int iy = iy0; iy <= iy1; ++iy) {
      const double dyr = iy - iy0;
      double w0 = e[0].e0 + dyr * e[0].dy, w1 = e[1].e0 + dyr * e[1].dy, w2 = e[2].e0 + dyr * e[2].dy;
      uint32_t mask = 0;
      for (int i = 0; i <= nx; ++i, w0 += e[0].dx, w1 += e[1].dx, w2 += e[2].dx)
        mask |= uint32_t((w0 > t0) & (w1 > t1) & (w2 > t2)) << i;
      if (!mask) continue;
      const int lo = __builtin_ctz(mask), hi = 31 - __builtin_clz(mask);
      for (int i = lo; i <= hi; ++i) emit(ix0 + i, iy);
    }
    return true;
  }
  // The reciprocals only guess the crossing; the exact tests around the guess
  // decide, so rounding in them cannot change the coverage.
  const double inv[3] = {e[0].dx != 0 ? 1.0 / e[0].dx : 0.0, e[1].dx != 0 ? 1.0 / e[1].dx : 0.0,
                         e[2].dx != 0 ? 1.0 / e[2].dx : 0.0};
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double dyr = iy - iy0;
    int lo = 0, hi = nx;
    for (int k = 0; k < 3 && lo <= hi; ++k) {
      const double w = e[k].e0 + dyr * e[k].dy, d = e[k].dx;
      const double th = e[k].th;
      if (d == 0) {
        if (!(w > th)) hi = -1;
      } else if (d > 0) {  // passes from some i on
        double g = std::ceil(-w * inv[k]);
        int i = !(g > 0) ? 0 : g > nx + 1 ? nx + 1 : int(g);  // NaN-safe
        while (i > 0 && w + (i - 1) * d > th) --i;
        while (i <= nx && !(w + i * d > th)) ++i;
        lo = std::max(lo, i);
      } else {  // passes up to some i
        double g = std::floor(-w * inv[k]);
        int i = !(g > -1) ? -1 : g > nx ? nx : int(g);  // NaN-safe
        while (i < nx && w + (i + 1) * d > th) ++i;
        while (i >= 0 && !(w + i * d > th)) --i;
        hi = std::min(hi, i);
      }
    }
    for (int i = lo; i <= hi; ++i) emit(ix0 + i, iy);
  }
  return true;
}

// Pixel rectangle a triangle may cover (inclusive; empty if x1 < x0).
inline void rasterBounds(const RasterVertex v[3], int* x0, int* y0, int* x1, int* y1) {
  double qx[3], qy[3];
  for (int i = 0; i < 3; ++i) {
    qx[i] = snapToSubpixel(v[i].x);
    qy[i] = snapToSubpixel(v[i].y);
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

// rasterTriangleInBox over the pixels of the inclusive rectangle
// [rx0, rx1] x [ry0, ry1]. Returns false if the triangle covers no pixel of it.
template <class Sink>
inline bool rasterTriangle(const RasterVertex v[3], int rx0, int ry0, int rx1, int ry1, Sink&& sink) {
  int x0, y0, x1, y1;
  rasterBounds(v, &x0, &y0, &x1, &y1);
  x0 = std::max(x0, rx0);
  y0 = std::max(y0, ry0);
  x1 = std::min(x1, rx1);
  y1 = std::min(y1, ry1);
  if (x0 > x1 || y0 > y1) return false;
  return rasterTriangleInBox(v[0], v[1], v[2], x0, y0, x1, y1, static_cast<Sink&&>(sink));
}

template <class Sink>
inline bool rasterTriangle(const RasterVertex v[3], int width, int height, Sink&& sink) {
  return rasterTriangle(v, 0, 0, width - 1, height - 1, static_cast<Sink&&>(sink));
}

}  // namespace zsweep
