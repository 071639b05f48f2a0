// Constant-time detail::cursorAt for the compositing loop: one bin lookup
// instead of a binary search over the transfer-function points, with the very
// same result.
//
// bin(s) = round((s - lo) * scale) is monotone in s. If no point falls in the
// bin of s, every point with a lower bin is < s and every point with a higher
// bin is > s, so the number of points <= s is the count of points in lower
// bins, and s is at no point. Bins holding a point, and scalars outside
// [lo, hi] (or NaN), take the binary search. The value comes from one record
// per interval (the ends and slopes detail::lerpValue reads from five arrays).
#pragma once

#include <cstdint>
#include <vector>

#include "integrate/round_int.h"
#include "integrate/split.h"

namespace zsweep {

class TFLookup {
 public:
  void build(const TFTable& tf) {
    tf_ = &tf;
    const size_t n = tf.s_.size();
    // Without usable bins: one dirty bin that every finite s maps to.
    bins_.assign(1, kDirty);
    iv_.clear();  // no intervals for interval() without usable bins
    lo_ = scale_ = 0;
    if (n < 2 || !(tf.s_[n - 1] > tf.s_[0])) return;
    // Interval u (between points u - 1 and u), as lerpValue evaluates it.
    iv_.assign(n, Interval());
    for (size_t u = 1; u < n; ++u) {
      Interval& v = iv_[u];
      const size_t j = u - 1;
      v.s0 = tf.s_[j];
      v.inv = tf.inv_ds_[u];
      v.base = {tf.r_[j], tf.g_[j], tf.b_[j], tf.tau_[j]};
      v.d = {tf.r_[u] - tf.r_[j], tf.g_[u] - tf.g_[j], tf.b_[u] - tf.b_[j], tf.tau_[u] - tf.tau_[j]};
    }
    const double scale = kBins / (tf.s_[n - 1] - tf.s_[0]);
    if (!(scale > 0 && scale < 1e300)) return;
    lo_ = tf.s_[0];
    scale_ = scale;
    bins_.assign(kBins + 1, 0);
    // Points per bin, then the running count of points in lower bins.
    std::vector<uint32_t> in(kBins + 1, 0);
    for (size_t i = 0; i < n; ++i) ++in[binOf(tf.s_[i])];
    uint32_t below = 0;
    for (int b = 0; b <= kBins; ++b) {
      bins_[b] = in[b] ? kDirty : below;
      below += in[b];
    }
  }

  // The interval u strictly holding s (0 < u < n, s at no point), or 0: a
  // face whose vertices share one such interval has every intersection in it.
  uint32_t interval(double s) const {
    const detail::Cursor c = at(s);
    return !c.at_point && c.u > 0 && c.u < iv_.size() && c.u < 65536 ? uint32_t(c.u) : 0;
  }
  // at(s) for s strictly inside interval u (from interval()): the same cursor.
  detail::Cursor inInterval(uint32_t u, double s) const {
    const Interval& v = iv_[u];
    const double w = (s - v.s0) * v.inv;
    detail::Cursor c;
    c.u = u;
    c.at_point = false;
    c.v = {v.base.r + w * v.d.r, v.base.g + w * v.d.g, v.base.b + w * v.d.b, v.base.t + w * v.d.t};
    return c;
  }

  detail::Cursor at(double s) const {
    const double x = (s - lo_) * scale_;
    if (x >= 0 && x <= kBins) {  // false for NaN
      const uint32_t e = bins_[nearestInt32(x)];
      if (e != kDirty) return inInterval(e, s);  // a clean bin lies strictly between two points: 0 < e < n
    }
    return detail::cursorAt(*tf_, s);
  }

 private:
  static constexpr int kBins = 1024;
  static constexpr uint32_t kDirty = 0xffffffffu;
  struct Interval {
    double s0 = 0, inv = 0;
    detail::Value base{}, d{};
  };
  uint32_t binOf(double s) const {
    const double x = (s - lo_) * scale_;
    return x < 0 ? 0 : x > kBins ? kBins : uint32_t(nearestInt32(x));
  }
  const TFTable* tf_ = nullptr;
  double lo_ = 0, scale_ = 0;
  std::vector<uint32_t> bins_;
  std::vector<Interval> iv_;
};

}  // namespace zsweep
