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

}  // namespace special
}  // namespace zsweep
