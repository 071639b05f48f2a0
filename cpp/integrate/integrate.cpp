// Ray-segment integrators: transfer-function table, exact linear-piece
// integration with breakpoint splitting, and the seed paper's closed form.
#include "integrate/integrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "integrate/special.h"

namespace zsweep {

namespace {

std::string pointError(size_t i, const char* what, double v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "transfer function point %zu: %s (%.17g)", i, what, v);
  return buf;
}

// Colour and tau of one transfer-function point or interpolated value.
struct Value {
  double r, g, b, t;
};

inline Value pointValue(const TFTable& tf, size_t i) {
  return {tf.r_[i], tf.g_[i], tf.b_[i], tf.tau_[i]};
}

// Linear interpolation between points i-1 and i, which have s_[i-1] < s_[i].
inline Value lerpValue(const TFTable& tf, size_t i, double s) {
  const double w = (s - tf.s_[i - 1]) * tf.inv_ds_[i];
  const size_t j = i - 1;
  return {tf.r_[j] + w * (tf.r_[i] - tf.r_[j]), tf.g_[j] + w * (tf.g_[i] - tf.g_[j]),
          tf.b_[j] + w * (tf.b_[i] - tf.b_[j]), tf.tau_[j] + w * (tf.tau_[i] - tf.tau_[j])};
}

// Branch-free binary searches (the branches of std::upper_bound mispredict
// on random input): number of points with s_[i] <= s, resp. s_[i] < s.
inline size_t upperBound(const std::vector<double>& v, double s) {
  const double* base = v.data();
  size_t n = v.size();
  while (n > 1) {
    const size_t half = n / 2;
    base = base[half - 1] <= s ? base + half : base;
    n -= half;
  }
  return static_cast<size_t>(base - v.data()) + (n == 1 && base[0] <= s);
}
inline size_t lowerBound(const std::vector<double>& v, double s) {
  const double* base = v.data();
  size_t n = v.size();
  while (n > 1) {
    const size_t half = n / 2;
    base = base[half - 1] < s ? base + half : base;
    n -= half;
  }
  return static_cast<size_t>(base - v.data()) + (n == 1 && base[0] < s);
}

// Value at s from the interval [i-1, i] that contains it (i = 0 or n: constant ends).
inline Value valueIn(const TFTable& tf, size_t i, double s) {
  if (i == 0) return pointValue(tf, 0);
  if (i == tf.s_.size()) return pointValue(tf, i - 1);
  return lerpValue(tf, i, s);
}

// Value on the right of s (the contract's value at s: the later point holds at a
// step). *ub = first index with s_[i] > s.
inline Value rightLimit(const TFTable& tf, double s, size_t* ub) {
  *ub = upperBound(tf.s_, s);
  return valueIn(tf, *ub, s);
}

// Value on the left of s (the first point holds at a step). *lb = first index with s_[i] >= s.
inline Value leftLimit(const TFTable& tf, double s, size_t* lb) {
  *lb = lowerBound(tf.s_, s);
  return valueIn(tf, *lb, s);
}

// Composes one linear piece of path length len, front value f, back value k.
inline void composePiece(const Value& f, const Value& k, double len, RayAccum& acc) {
  const double a = f.t * len, b = k.t * len;
  if (a == 0 && b == 0) return;  // invisible: zeta = 1, no colour
  double wf, wb, zeta;
  linearSegmentWeights(a, b, &wf, &wb, &zeta);
  acc.r += acc.T * (f.r * wf + k.r * wb);
  acc.g += acc.T * (f.g * wf + k.g * wb);
  acc.b += acc.T * (f.b * wf + k.b * wb);
  acc.T *= zeta;
}

}  // namespace

Status TFTable::build(const TransferFunction& tf, TFTable* out) {
  const auto bad = [](std::string m) { return Status::error(StatusCode::InvalidTransferFunction, std::move(m)); };
  if (tf.points.empty()) return bad("transfer function has no points");
  if (!std::isfinite(tf.scale) || tf.scale < 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "transfer function scale must be finite and >= 0 (%.17g)", tf.scale);
    return bad(buf);
  }
  const size_t n = tf.points.size();
  TFTable t;
  t.s_.resize(n), t.r_.resize(n), t.g_.resize(n), t.b_.resize(n), t.tau_.resize(n), t.inv_ds_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const TFPoint& p = tf.points[i];
    if (!std::isfinite(p.s)) return bad(pointError(i, "s is not finite", p.s));
    if (i > 0 && p.s < tf.points[i - 1].s) return bad(pointError(i, "s is less than the previous point's s", p.s));
    const double rgb[3] = {p.r, p.g, p.b};
    static const char* const kNames[3] = {"r is not in [0, 1]", "g is not in [0, 1]", "b is not in [0, 1]"};
    for (int c = 0; c < 3; ++c)  // also rejects NaN
      if (!(rgb[c] >= 0 && rgb[c] <= 1)) return bad(pointError(i, kNames[c], rgb[c]));
    if (!std::isfinite(p.tau)) return bad(pointError(i, "tau is not finite", p.tau));
    if (p.tau < 0) return bad(pointError(i, "tau is negative", p.tau));
    const double tau = p.tau * tf.scale;
    if (!std::isfinite(tau)) return bad(pointError(i, "tau * scale overflows", p.tau));
    t.s_[i] = p.s, t.r_[i] = p.r, t.g_[i] = p.g, t.b_[i] = p.b, t.tau_[i] = tau;
    if (i > 0 && p.s > tf.points[i - 1].s) {
      const double inv = 1.0 / (p.s - tf.points[i - 1].s);
      // Points closer than 1/DBL_MAX: interpolate as a step (the later point holds).
      t.inv_ds_[i] = std::isfinite(inv) ? inv : 0.0;
    }
  }
  *out = std::move(t);
  return Status::success();
}

void TFTable::eval(double s, double rgbt[4]) const {
  if (s_.empty()) {  // an unbuilt table is invisible
    rgbt[0] = rgbt[1] = rgbt[2] = rgbt[3] = 0;
    return;
  }
  size_t ub;
  const Value v = rightLimit(*this, s, &ub);
  rgbt[0] = v.r, rgbt[1] = v.g, rgbt[2] = v.b, rgbt[3] = v.t;
}

double TFTable::maxTau(double lo, double hi) const {
  if (s_.empty()) return 0;
  if (lo > hi) std::swap(lo, hi);
  if (!(lo <= hi)) return std::numeric_limits<double>::infinity();  // NaN: never claim invisible
  // Piecewise linear: the maximum is at an end or at a point inside. Points
  // exactly at lo or hi count with both sides of a step (a safe overestimate).
  size_t lb, lb2;
  double m = std::max(leftLimit(*this, lo, &lb).t, leftLimit(*this, hi, &lb2).t);
  size_t ub;
  m = std::max(m, rightLimit(*this, hi, &ub).t);
  for (size_t i = lb; i < s_.size() && s_[i] <= hi; ++i) m = std::max(m, tau_[i]);
  // Interpolation can round a few ulps above its end values: cover that, keep 0 as 0.
  return m * (1 + 1e-15);
}

void linearSegmentWeights(double a, double b, double* wf, double* wb, double* zeta) {
  const double hi = a > b ? a : b;
  if (hi <= special::kThinMax) {
    if (hi == 0) {
      *wf = 0, *wb = 0, *zeta = 1;
      return;
    }
    if (a == b) {
      // wf = sum (-1)^(k+1) a^k/(k+1)!, wb = sum (-1)^(k+1) k a^k/(k+1)!; 11 terms: < 1e-17 relative.
      *wf = a * (1.0 / 2 - a * (1.0 / 6 - a * (1.0 / 24 - a * (1.0 / 120 - a * (1.0 / 720 - a * (1.0 / 5040 -
            a * (1.0 / 40320 - a * (1.0 / 362880 - a * (1.0 / 3628800 - a * (1.0 / 39916800 - a / 479001600))))))))));
      *wb = a * (1.0 / 2 - a * (2.0 / 6 - a * (3.0 / 24 - a * (4.0 / 120 - a * (5.0 / 720 - a * (6.0 / 5040 -
            a * (7.0 / 40320 - a * (8.0 / 362880 - a * (9.0 / 3628800 - a * (10.0 / 39916800 - a * 11.0 / 479001600))))))))));
    } else {
      special::thinWeights(a, b, wf, wb);
    }
    // wf + wb = 1 - zeta exactly; this is as accurate as exp and costs nothing.
    *zeta = 1.0 - (*wf + *wb);
    return;
  }
  if (!(hi <= 1e200)) {
    // Opaque at the front (also for NaN): Psi < 1e-99, so wf = 1 and wb = 0 to that accuracy.
    *wf = 1, *wb = 0, *zeta = 0;
    return;
  }
  const double m = 0.5 * (a + b);
  const double z = std::exp(-m);
  double psi;
  if (a == b) {
    psi = (1.0 - z) / a;  // a > kThinMax: no harmful cancellation
  } else if (b > a) {
    // Psi = sqrt(pi) s [erfcx(a s) - zeta erfcx(b s)], s = 1/sqrt(2 (b - a)).
    // erfcx(b s) <= erfcx(a s), so the second term is negligible once zeta < 1e-17.
    const double s = 1.0 / std::sqrt(2.0 * (b - a));
    double e = special::erfcx(a * s);
    if (m < 40) e -= z * special::erfcx(b * s);
    psi = 1.7724538509055160273 * s * e;
  } else {
    // Psi = 2 s [F(a s) - zeta F(b s)], s = 1/sqrt(2 (a - b)). F(b s) / F(a s) is at most
    // about max(a / b, 1.1 sqrt(m)), so past m = 40 the second term is < 1e-15 relative.
    const double s = 1.0 / std::sqrt(2.0 * (a - b));
    double f = special::dawson(a * s);
    if (m < 40) f -= z * special::dawson(b * s);
    psi = 2.0 * s * f;
  }
  *wf = 1.0 - psi;
  *wb = psi - z;
  *zeta = z;
}

void integrateExact(const TFTable& tf, double s0, double s1, double len, RayAccum& acc) {
  if (!(len > 0) || acc.T == 0 || tf.s_.empty()) return;
  if (s0 == s1) {
    size_t ub;
    const Value v = rightLimit(tf, s0, &ub);
    composePiece(v, v, len, acc);
    return;
  }
  if (!(s0 == s0 && s1 == s1)) return;  // NaN scalar: nothing to integrate
  const double inv = 1.0 / (s1 - s0);
  const size_t n = tf.s_.size();
  double x = 0;  // fraction of the segment done
  Value front;
  size_t k;
  // One binary search for the front; the breakpoints inside are then walked
  // one by one (each costs a piece anyway) up to the back.
  if (s0 < s1) {
    front = rightLimit(tf, s0, &k);  // k: first point with s > s0
    while (k < n && tf.s_[k] < s1) {
      size_t k2 = k;
      while (k2 + 1 < n && tf.s_[k2 + 1] == tf.s_[k]) ++k2;  // a step: points k..k2 share s
      const double xk = (tf.s_[k] - s0) * inv;
      composePiece(front, pointValue(tf, k), len * (xk - x), acc);
      front = pointValue(tf, k2);
      x = xk;
      k = k2 + 1;
      if (acc.T == 0) return;
    }
    // k: first point with s >= s1; the back takes the left limit at s1.
  } else {
    front = leftLimit(tf, s0, &k);  // k: first point with s >= s0; walk down from k - 1
    while (k > 0 && tf.s_[k - 1] > s1) {
      const size_t k2 = k - 1;
      size_t k1 = k2;
      while (k1 > 0 && tf.s_[k1 - 1] == tf.s_[k2]) --k1;  // a step: points k1..k2 share s
      const double xk = (tf.s_[k2] - s0) * inv;
      composePiece(front, pointValue(tf, k2), len * (xk - x), acc);
      front = pointValue(tf, k1);
      x = xk;
      k = k1;
      if (acc.T == 0) return;
    }
    // k: first point with s > s1; the back takes the right limit at s1.
  }
  const Value back = valueIn(tf, k, s1);
  composePiece(front, back, len * (1.0 - x), acc);
}

void integratePaper(const TFTable& tf, double s0, double s1, double len, RayAccum& acc) {
  if (!(len > 0) || acc.T == 0 || tf.s_.empty()) return;
  double f[4], k[4];
  tf.eval(s0, f);
  tf.eval(s1, k);
  const double oc = f[3], on = k[3], dz = len;
  const double Oc = 1.0 - acc.T;
  const double dz2 = dz * dz / 24.0;
  const double cf[3] = {f[0] * oc, f[1] * oc, f[2] * oc};
  const double cn[3] = {k[0] * on, k[1] * on, k[2] * on};
  double* out[3] = {&acc.r, &acc.g, &acc.b};
  for (int c = 0; c < 3; ++c) {
    // C_n - C_c = 1/2 (c_c + c_n)(1 - O_c) dz - 1/24 (3 c_c o_c + 5 c_n o_c + c_c o_n + 3 c_n o_n) dz^2.
    const double inc = 0.5 * (cf[c] + cn[c]) * (1.0 - Oc) * dz -
                       dz2 * (3 * cf[c] * oc + 5 * cn[c] * oc + cf[c] * on + 3 * cn[c] * on);
    // Clamp: the paper's opacity is linear in z, so past O = 1 its (1 - O) goes
    // negative and so can this increment; a pixel never loses colour.
    if (inc > 0) *out[c] += inc;
  }
  // O_n = O_c + 1/2 (o_c + o_n) dz, clamped to 1 (T = 1 - O in [0, 1]).
  const double On = Oc + 0.5 * (oc + on) * dz;
  acc.T = On >= 1.0 ? 0.0 : 1.0 - On;
}

}  // namespace zsweep
