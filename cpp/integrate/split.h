// Internal: transfer-function lookups and the breakpoint-splitting walk shared
// by the exact and the table integrators.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "integrate/integrate.h"

namespace zsweep {
namespace detail {

// Colour and tau of one transfer-function point or interpolated value.
struct Value {
  double r, g, b, t;
};

inline Value pointValue(const TFTable& tf, size_t i) { return {tf.r_[i], tf.g_[i], tf.b_[i], tf.tau_[i]}; }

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

// Composes one linear piece of path length len, front value f, back value k,
// with W(a, b, &wf, &wb, &zeta) giving the colour weights.
template <class W>
inline void composePiece(const Value& f, const Value& k, double len, RayAccum& acc, W weights) {
  const double a = f.t * len, b = k.t * len;
  if (a == 0 && b == 0) return;  // invisible: zeta = 1, no colour
  double wf, wb, zeta;
  weights(a, b, &wf, &wb, &zeta);
  acc.r += acc.T * (f.r * wf + k.r * wb);
  acc.g += acc.T * (f.g * wf + k.g * wb);
  acc.b += acc.T * (f.b * wf + k.b * wb);
  acc.T *= zeta;
}

// The walk over the breakpoints strictly inside a segment from s0 to s1
// (s0 != s1, neither NaN) of path length len: piece(front, back, length) for
// each piece before the last, from *front and *k as rightLimit (s0 < s1) or
// leftLimit (s0 > s1) gives them at s0. The walk stops early where piece
// returns false (then false). After it, *front is the last piece's front, *k
// the index valueIn takes for its back value at s1, and *x the fraction of
// the segment done. One binary search for the front (the caller's); the
// breakpoints inside are walked one by one (each costs a piece anyway).
template <class Piece>
inline bool walkBreakpoints(const TFTable& tf, double s0, double s1, double len, Value* front, size_t* k, double* x,
                            Piece piece) {
  const double inv = 1.0 / (s1 - s0);
  const size_t n = tf.s_.size();
  if (s0 < s1) {
    while (*k < n && tf.s_[*k] < s1) {
      size_t k2 = *k;
      while (k2 + 1 < n && tf.s_[k2 + 1] == tf.s_[*k]) ++k2;  // a step: points k..k2 share s
      const double xk = (tf.s_[*k] - s0) * inv;
      if (!piece(*front, pointValue(tf, *k), len * (xk - *x))) return false;
      *front = pointValue(tf, k2);
      *x = xk;
      *k = k2 + 1;
    }
    // k: first point with s >= s1; the back takes the left limit at s1.
  } else {
    while (*k > 0 && tf.s_[*k - 1] > s1) {
      const size_t k2 = *k - 1;
      size_t k1 = k2;
      while (k1 > 0 && tf.s_[k1 - 1] == tf.s_[k2]) --k1;  // a step: points k1..k2 share s
      const double xk = (tf.s_[k2] - s0) * inv;
      if (!piece(*front, pointValue(tf, k2), len * (xk - *x))) return false;
      *front = pointValue(tf, k1);
      *x = xk;
      *k = k1;
    }
    // k: first point with s > s1; the back takes the right limit at s1.
  }
  return true;
}

// The contract's segment split at every breakpoint strictly inside, each piece
// composed front to back with its one-sided end values.
template <class W>
void integrateSplit(const TFTable& tf, double s0, double s1, double len, RayAccum& acc, W weights) {
  if (!(len > 0) || acc.T == 0 || tf.s_.empty()) return;
  if (s0 == s1) {
    size_t ub;
    const Value v = rightLimit(tf, s0, &ub);
    composePiece(v, v, len, acc, weights);
    return;
  }
  if (!(s0 == s0 && s1 == s1)) return;  // NaN scalar: nothing to integrate
  size_t k;
  Value front = s0 < s1 ? rightLimit(tf, s0, &k) : leftLimit(tf, s0, &k);
  double x = 0;
  if (!walkBreakpoints(tf, s0, s1, len, &front, &k, &x, [&](const Value& f, const Value& b, double l) {
        composePiece(f, b, l, acc, weights);
        return acc.T != 0;
      }))
    return;
  const Value back = valueIn(tf, k, s1);
  composePiece(front, back, len * (1.0 - x), acc, weights);
}

// Where a scalar falls in the transfer function: u = number of points with
// s_[i] <= s, whether s is exactly at a point, and the value there.
struct Cursor {
  size_t u;
  bool at_point;
  Value v;
};

inline Cursor cursorAt(const TFTable& tf, double s) {
  Cursor c;
  c.u = upperBound(tf.s_, s);
  c.at_point = c.u > 0 && tf.s_[c.u - 1] == s;
  c.v = valueIn(tf, c.u, s);
  return c;
}

// integrateSplit for a segment whose end cursors are known. When both ends lie
// strictly inside one interval there is no breakpoint to split at and the
// values are the ones integrateSplit would compute, so this gives the same
// result bit for bit with one lookup less per segment along a ray.
template <class W>
inline void integrateBetween(const TFTable& tf, const Cursor& c0, const Cursor& c1, double s0, double s1, double len,
                             RayAccum& acc, W weights) {
  if (c0.u == c1.u && !c0.at_point && !c1.at_point) {
    if (!(len > 0) || acc.T == 0) return;
    composePiece(c0.v, c1.v, len, acc, weights);
    return;
  }
  integrateSplit(tf, s0, s1, len, acc, weights);
}

}  // namespace detail
}  // namespace zsweep
