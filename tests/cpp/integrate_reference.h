// Independent long-double reference for the emission-absorption integral along
// one segment, for the integrator tests. It evaluates the transfer function
// itself (linear scans, no TFTable) and integrates the colour over the optical
// depth u: C = sum over pieces of T_piece * int_0^U c(t(u)) e^{-u} du.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "zsweep/zsweep.h"

namespace zsweep_test {

using LD = long double;

struct RefPoint {
  LD s, r, g, b, tau;
};
struct RefResult {
  LD r = 0, g = 0, b = 0, T = 1;
};

inline std::vector<RefPoint> refPoints(const zsweep::TransferFunction& tf) {
  std::vector<RefPoint> p;
  for (const auto& q : tf.points) p.push_back({q.s, q.r, q.g, q.b, (LD)q.tau * (LD)tf.scale});
  return p;
}

// Gauss-Legendre nodes and weights on [-1, 1], by Newton on the Legendre recurrence.
struct GaussLegendre {
  static constexpr int kN = 12;
  LD x[kN], w[kN];
  GaussLegendre() {
    const LD pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < kN; ++i) {
      LD z = std::cos(pi * (i + 0.75L) / (kN + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        LD p0 = 1, p1 = z;
        for (int k = 2; k <= kN; ++k) {
          const LD p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1, p1 = p2;
        }
        dp = kN * (z * p1 - p0) / (z * z - 1);
        const LD dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

inline const GaussLegendre& gl() {
  static const GaussLegendre g;
  return g;
}

// Integral of f over [lo, hi] of a 3-vector, adaptively bisected until the
// halves agree with the whole to tol (absolute).
template <class F>
void glPanel(const F& f, LD lo, LD hi, LD out[3]) {
  const GaussLegendre& g = gl();
  const LD c = (lo + hi) / 2, h = (hi - lo) / 2;
  out[0] = out[1] = out[2] = 0;
  for (int i = 0; i < GaussLegendre::kN; ++i) {
    LD v[3];
    f(c + h * g.x[i], v);
    for (int k = 0; k < 3; ++k) out[k] += g.w[i] * h * v[k];
  }
}

template <class F>
void adaptive(const F& f, LD lo, LD hi, const LD whole[3], LD tol, int depth, LD acc[3]) {
  const LD mid = (lo + hi) / 2;
  LD l[3], r[3];
  glPanel(f, lo, mid, l);
  glPanel(f, mid, hi, r);
  LD err = 0;
  for (int k = 0; k < 3; ++k) err = std::max(err, std::fabs(l[k] + r[k] - whole[k]));
  if (err <= tol || depth >= 60) {
    for (int k = 0; k < 3; ++k) acc[k] += l[k] + r[k];
    return;
  }
  adaptive(f, lo, mid, l, tol, depth + 1, acc);
  adaptive(f, mid, hi, r, tol, depth + 1, acc);
}

template <class F>
void integrate3(const F& f, LD lo, LD hi, LD acc[3]) {
  // Panels graded in u (e^{-u} varies on a unit scale); relative tolerance.
  const LD cuts[] = {0, 0.25L, 0.5L, 1, 2, 4, 8, 16, 32, 64, 100};
  for (size_t i = 0; i + 1 < sizeof cuts / sizeof cuts[0]; ++i) {
    const LD a = std::max(lo, cuts[i]), b = std::min(hi, cuts[i + 1]);
    if (!(a < b)) continue;
    LD whole[3];
    glPanel(f, a, b, whole);
    const LD scale = std::max({std::fabs(whole[0]), std::fabs(whole[1]), std::fabs(whole[2])});
    adaptive(f, a, b, whole, scale * 1e-16L + 1e-300L, 0, acc);
  }
}

// One linear piece with optical depths A (front) and B (back): the weights of
// front and back colour, wf = int (1 - x(u)) e^{-u} du, wb = int x(u) e^{-u} du,
// x(u) the fraction of the piece at which the optical depth reaches u.
inline void refWeights(LD A, LD B, LD* wf, LD* wb) {
  *wf = *wb = 0;
  const LD U = (A + B) / 2;
  if (U == 0) return;
  auto f = [&](LD u, LD v[3]) {
    const LD disc = std::max<LD>(0, A * A + 2 * (B - A) * u);
    const LD x = std::min<LD>(1, 2 * u / (A + std::sqrt(disc)));
    const LD e = std::exp(-u);
    v[0] = (1 - x) * e, v[1] = x * e, v[2] = 0;
  };
  LD acc[3] = {0, 0, 0};
  integrate3(f, 0, std::min<LD>(U, 100), acc);
  *wf = acc[0], *wb = acc[1];
}

// The same weights by composite Gauss-Legendre over the piece itself, wf = int_0^1
// (1 - x) tau(x) e^{-phi(x)} dx, wb = int_0^1 x tau(x) e^{-phi(x)} dx (positive
// integrands, no cancellation): 5e-19 relative against mpmath for max(A, B) <= 50,
// where the integrand is smooth on every panel (one panel per 2 units of depth).
inline void refWeightsGL(LD A, LD B, LD* wf, LD* wb) {
  const GaussLegendre& g = gl();
  const int panels = 1 + static_cast<int>(std::ceil(std::max(A, B) / 2));
  LD sf = 0, sb = 0;
  for (int p = 0; p < panels; ++p) {
    const LD h = 1.0L / panels, c = (p + 0.5L) * h;
    for (int i = 0; i < GaussLegendre::kN; ++i) {
      const LD x = c + h / 2 * g.x[i];
      const LD e = g.w[i] * h / 2 * (A + (B - A) * x) * std::exp(-(A * x + (B - A) * x * x / 2));
      sf += (1 - x) * e;
      sb += x * e;
    }
  }
  *wf = sf, *wb = sb;
}

// The contract's value at s: linear between points, constant beyond the ends,
// the later point at a step.
inline RefPoint refEval(const std::vector<RefPoint>& p, LD s) {
  int last = -1;
  for (size_t i = 0; i < p.size(); ++i)
    if (p[i].s <= s) last = (int)i;
  if (last < 0) return p.front();
  if (last + 1 == (int)p.size()) return p.back();
  const RefPoint &a = p[last], &b = p[last + 1];
  const LD w = (s - a.s) / (b.s - a.s);
  return {s, a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b), a.tau + w * (b.tau - a.tau)};
}

// The linear function of s that holds on the open interval around mid (mid is
// no breakpoint), evaluated at s (possibly the interval's closed end).
inline RefPoint refLineAt(const std::vector<RefPoint>& p, LD mid, LD s) {
  if (mid < p.front().s) return p.front();
  if (mid > p.back().s) return p.back();
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    if (p[i].s < mid && mid < p[i + 1].s) {
      const RefPoint &a = p[i], &b = p[i + 1];
      const LD w = (s - a.s) / (b.s - a.s);
      return {s, a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b), a.tau + w * (b.tau - a.tau)};
    }
  }
  return refEval(p, mid);
}

// The segment: scalar s0 (front) to s1 (back) linearly over path length len.
inline void refSegment(const std::vector<RefPoint>& p, LD s0, LD s1, LD len, RefResult& acc) {
  if (len <= 0) return;
  std::vector<LD> cuts{s0, s1};
  if (s0 != s1)
    for (const auto& q : p)
      if (q.s > std::min(s0, s1) && q.s < std::max(s0, s1)) cuts.push_back(q.s);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  if (s0 > s1) std::reverse(cuts.begin(), cuts.end());
  const size_t pieces = s0 == s1 ? 1 : cuts.size() - 1;
  for (size_t i = 0; i < pieces; ++i) {
    RefPoint f, k;
    LD L;
    if (s0 == s1) {
      f = k = refEval(p, s0);
      L = len;
    } else {
      const LD p0 = cuts[i], p1 = cuts[i + 1], mid = (p0 + p1) / 2;
      f = refLineAt(p, mid, p0);
      k = refLineAt(p, mid, p1);
      L = len * (p1 - p0) / (s1 - s0);
    }
    const LD A = f.tau * L, B = k.tau * L;
    LD wf, wb;
    refWeights(A, B, &wf, &wb);
    acc.r += acc.T * (f.r * wf + k.r * wb);
    acc.g += acc.T * (f.g * wf + k.g * wb);
    acc.b += acc.T * (f.b * wf + k.b * wb);
    acc.T *= std::exp(-(A + B) / 2);
  }
}

}  // namespace zsweep_test
