// Ray-segment integrators: transfer-function table, exact linear-piece
// integration with breakpoint splitting, and the seed paper's closed form.
#include "integrate/integrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "integrate/special.h"
#include "integrate/split.h"
#include "zsweep/limits.h"

namespace zsweep {

using detail::leftLimit;
using detail::rightLimit;
using detail::Value;

namespace {

std::string pointError(size_t i, const char* what, double v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "transfer function point %zu: %s (%.17g)", i, what, v);
  return buf;
}

}  // namespace

std::string tooManyTFPoints(double n) {
  char buf[160];
  // Exact integration walks every point a segment crosses: the cost grows with the count.
  std::snprintf(buf, sizeof buf, "transfer function has %.0f points, more than the limit of %.0f", n,
                limits::maxTransferFunctionPoints);
  return buf;
}

Status TFTable::build(const TransferFunction& tf, TFTable* out) {
  const auto bad = [](std::string m) { return Status::error(StatusCode::InvalidTransferFunction, std::move(m)); };
  if (tf.points.empty()) return bad("transfer function has no points");
  if (double(tf.points.size()) > limits::maxTransferFunctionPoints)
    return bad(tooManyTFPoints(double(tf.points.size())));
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

void thickSegmentWeights(double a, double b, double* wf, double* wb, double* zeta) {
  const double hi = a > b ? a : b;
  if (!(hi <= 1e200) || a != a) {
    // Opaque at the front (also for NaN): Psi < 1e-99, so wf = 1 and wb = 0 to that accuracy.
    *wf = 1, *wb = 0, *zeta = 0;
    return;
  }
  const double m = 0.5 * (a + b);
  const double z = std::exp(-m);
  double psi;
  if (a == b) {
    psi = (1.0 - z) / a;  // a > kSeriesMax: no harmful cancellation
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
  detail::integrateSplit(tf, s0, s1, len, acc, [](double a, double b, double* wf, double* wb, double* z) {
    linearSegmentWeights(a, b, wf, wb, z);
  });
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
    const double inc =
        0.5 * (cf[c] + cn[c]) * (1.0 - Oc) * dz - dz2 * (3 * cf[c] * oc + 5 * cn[c] * oc + cf[c] * on + 3 * cn[c] * on);
    // Clamp: the paper's opacity is linear in z, so past O = 1 its (1 - O) goes
    // negative and so can this increment; a pixel never loses colour.
    if (inc > 0) *out[c] += inc;
  }
  // O_n = O_c + 1/2 (o_c + o_n) dz, clamped to 1 (T = 1 - O in [0, 1]).
  const double On = Oc + 0.5 * (oc + on) * dz;
  acc.T = On >= 1.0 ? 0.0 : 1.0 - On;
}

}  // namespace zsweep
