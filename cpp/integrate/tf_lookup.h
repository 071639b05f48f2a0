// Constant-time detail::cursorAt for the compositing loop: one bin lookup
// instead of a binary search over the transfer-function points, with the very
// same result.
//
// bin(s) = int((s - lo) * scale) is monotone in s. If no point falls in the
// bin of s, every point with a lower bin is < s and every point with a higher
// bin is > s, so the number of points <= s is the count of points in lower
// bins, and s is at no point. Bins holding a point, and scalars outside
// [lo, hi] (or NaN), take the binary search.
#pragma once

#include <cstdint>
#include <vector>

#include "integrate/split.h"

namespace zsweep {

class TFLookup {
 public:
  void build(const TFTable& tf) {
    tf_ = &tf;
    const size_t n = tf.s_.size();
    // Without usable bins: one dirty bin that every finite s maps to.
    bins_.assign(1, kDirty);
    lo_ = scale_ = 0;
    if (n < 2 || !(tf.s_[n - 1] > tf.s_[0])) return;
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

  detail::Cursor at(double s) const {
    const double x = (s - lo_) * scale_;
    if (x >= 0 && x < double(bins_.size())) {  // false for NaN
      const uint32_t e = bins_[int(x)];
      if (e != kDirty) {
        detail::Cursor c;
        c.u = e;
        c.at_point = false;
        c.v = detail::valueIn(*tf_, e, s);
        return c;
      }
    }
    return detail::cursorAt(*tf_, s);
  }

 private:
  static constexpr int kBins = 1024;
  static constexpr uint32_t kDirty = 0xffffffffu;
  int binOf(double s) const {
    const double x = (s - lo_) * scale_;
    return x < 0 ? 0 : x >= kBins ? kBins : int(x);
  }
  const TFTable* tf_ = nullptr;
  double lo_ = 0, scale_ = 0;
  std::vector<uint32_t> bins_;
};

}  // namespace zsweep
