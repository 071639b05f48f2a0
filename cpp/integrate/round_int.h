// Rounding a double to an integer without a conversion instruction: in WASM a
// double-to-int conversion costs V8 a range check as well, in the hot loops of
// the transfer-function lookup and the rasterizer's integer lanes.
#pragma once

#include <cstdint>
#include <cstring>

namespace zsweep {

// x rounded to the nearest integer (ties to even) as int32, for |x| < 2^31:
// the low 32 bits of x + 1.5 * 2^52, two's complement.
inline int32_t nearestInt32(double x) {
  const double y = x + 6755399441055744.0;
  uint64_t bits;
  std::memcpy(&bits, &y, sizeof bits);
  return int32_t(uint32_t(bits));
}

}  // namespace zsweep
