// Scaled special functions for the closed forms of the linear-segment
// integral, in double, without overflow at any argument.
#pragma once

#include <cmath>

#include "integrate/special_tables.h"

namespace zsweep {
namespace special {

// Interval index and local variable t in [-1/2, 1/2] of y = 4 / (4 + x), x in [0, 50).
inline int tableIndex(double x, double* t) {
  const double u = (4.0 * kTableN) / (4.0 + x);
  int k = static_cast<int>(u);
  if (k > kTableN - 1) k = kTableN - 1;  // x == 0 gives u == kTableN
  *t = u - k - 0.5;
  return k;
}

// erfcx(x) = exp(x^2) erfc(x) for x >= 0; relative error ~3e-16.
inline double erfcx(double x) {
  if (x < 50.0) {
    double t;
    const int k = tableIndex(x, &t);
    const double* c = kErfcx[k - kTableK0];
    return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * (c[5] + t * c[6])))));
  }
  // Asymptotic series: the first omitted term is below 1e-19 relative at x = 50.
  const double z = 1.0 / (x * x);
  const double sum = 1 + z * (-0.5 + z * (0.75 + z * (-1.875 + z * (6.5625 + z * -29.53125))));
  return sum / (1.7724538509055160273 * x);
}

// Dawson's integral F(x) = exp(-x^2) int_0^x exp(t^2) dt for x >= 0; relative error ~3e-16.
inline double dawson(double x) {
  if (x < 50.0) {
    double t;
    const int k = tableIndex(x, &t);
    const double* c = kDawson[k - kTableK0];
    const double p =
        c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * (c[5] + t * (c[6] + t * (c[7] + t * c[8])))))));
    return k >= kDawsonDivXFrom ? p * x : p;  // near 0 the table holds F(x)/x (relative accuracy)
  }
  const double z = 1.0 / (x * x);
  const double sum = 1 + z * (0.5 + z * (0.75 + z * (1.875 + z * (6.5625 + z * 29.53125))));
  return sum / (2.0 * x);
}

// seriesTier0's coefficients a lane at a time: [2 i + l] holds lane l of
// seriesTier0Coef[i] in both lanes (special_tables.cpp, set from that table).
extern V2 seriesTier0Lanes[40];

// seriesWeights for two pieces at once, one piece a lane, when both are in
// tier 0 (else false, nothing written): lane j of each vector operation is
// the operation seriesTier0 performs in its lane for the E, O or z part, so
// the weights are the same bit for bit. It saves seriesTier0's splats and
// lane extractions and does its scalar tail two at a time.
inline bool seriesTier0Pair(const double a[2], const double b[2], double wf[2], double wb[2], double zeta[2]) {
  typedef V2 V;
  V va, vb;
  __builtin_memcpy(&va, a, sizeof va);
  __builtin_memcpy(&vb, b, sizeof vb);
  const V s = va + vb, t = vb - va;
  typedef long long I2 __attribute__((vector_size(16)));
  const V h2 = s + V(I2(t) & I2{0x7fffffffffffffffLL, 0x7fffffffffffffffLL});  // s + |t|
  constexpr double kTier0H2 = 2 * kSeriesTierMax[0];
  static_assert(kTier0H2 == 0.04419417382415922, "seriesWeights' tier-0 bound");
  const I2 in0 = h2 <= V{kTier0H2, kTier0H2};  // false for NaN
  if (!(in0[0] & in0[1])) return false;
  const V* c = seriesTier0Lanes;  // c[2 i]: lane 0 (E, z0, wf), c[2 i + 1]: lane 1 (O, z1, wb)
  const V u = s * s, w = t * t;
  const V e0 = (u * (c[4] + u * (c[2] + u * (c[0])))) + s * (c[10] + u * (c[8] + u * (c[6])));
  const V o0 = (u * (c[5] + u * (c[3] + u * (c[1])))) + s * (c[11] + u * (c[9] + u * (c[7])));
  const V e1 = (c[16] + u * (c[14] + u * (c[12]))) + s * (c[20] + u * (c[18]));
  const V o1 = (c[17] + u * (c[15] + u * (c[13]))) + s * (c[21] + u * (c[19]));
  const V e2 = (c[24] + u * (c[22])) + s * (c[26]);
  const V o2 = (c[25] + u * (c[23])) + s * (c[27]);
  const V e = e0 + w * (e1 + w * (e2 + w * (c[28])));
  const V o = o0 + w * (o1 + w * (o2 + w * (c[29])));
  const V z0 = u * (c[34] + u * (c[32] + u * (c[30])));
  const V z1 = u * (c[35] + u * (c[33] + u * (c[31])));
  const V cz = z0 + s * z1, dh = e + t * o;
  const V vf = (va * c[36] + vb * c[38]) + (cz + dh);
  const V vw = (va * c[37] + vb * c[39]) + (cz - dh);  // cz + (-dh) in seriesTier0: the same
  const V vz = V{1.0, 1.0} - (vf + vw);
  __builtin_memcpy(wf, &vf, sizeof vf);
  __builtin_memcpy(wb, &vw, sizeof vw);
  __builtin_memcpy(zeta, &vz, sizeof vz);
  return true;
}

}  // namespace special
}  // namespace zsweep
