#include "support/analytic.h"

#include <algorithm>
#include <cmath>

namespace zstest {

bool clipBox(const double o[3], const double d[3], const double lo[3], const double hi[3], double tmin, double* t0,
             double* t1) {
  double a = tmin, b = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    a = std::max(a, ta);
    b = std::min(b, tb);
  }
  if (!(b > a)) return false;
  *t0 = a;
  *t1 = b;
  return true;
}

bool clipTet(const double o[3], const double d[3], const double p[4][3], double tmin, double* t0, double* t1) {
  double a = tmin, b = 1e300;
  for (int f = 0; f < 4; ++f) {
    // Plane through the three vertices other than f, normal towards vertex f.
    const double* q0 = p[(f + 1) % 4];
    const double* q1 = p[(f + 2) % 4];
    const double* q2 = p[(f + 3) % 4];
    double u[3], v[3], n[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = q1[k] - q0[k];
      v[k] = q2[k] - q0[k];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double side = 0, no = 0, nd = 0;
    for (int k = 0; k < 3; ++k) {
      side += n[k] * (p[f][k] - q0[k]);
      no += n[k] * (o[k] - q0[k]);
      nd += n[k] * d[k];
    }
    if (side < 0) {
      no = -no;
      nd = -nd;
    }
    // Inside: no + t nd >= 0.
    if (nd == 0) {
      if (no < 0) return false;
      continue;
    }
    double t = -no / nd;
    if (nd > 0)
      a = std::max(a, t);
    else
      b = std::min(b, t);
  }
  if (!(b > a)) return false;
  *t0 = a;
  *t1 = b;
  return true;
}

long double expQuadIntegral(long double a, long double b, long double L) {
  if (b == 0) return a > 0 ? -std::expm1(-a * L) / a : L;
  const int n = 2000;  // even
  long double h = L / n, sum = 0;
  for (int i = 0; i <= n; ++i) {
    long double t = h * i;
    long double f = std::exp(-(a * t + b * t * t / 2));
    sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * h / 3;
}

long double expQuadIntegralErf(long double a, long double b, long double L) {
  // a t + b t^2/2 = (b/2)(t + a/b)^2 - a^2/(2b).
  long double r = std::sqrt(2 * b);
  return std::sqrt(3.141592653589793238462643383279502884L / (2 * b)) * std::exp(a * a / (2 * b)) *
         (std::erf((a + b * L) / r) - std::erf(a / r));
}

long double linearStretch(long double a, long double b, long double p, long double q, long double L, long double* T) {
  long double phi = a * L + b * L * L / 2;
  *T = std::exp(-phi);
  long double J = q != 0 ? expQuadIntegral(a, b, L) : 0;
  return p * -std::expm1(-phi) + q * (-L * *T + J);
}

void linearStretchRGB(long double a, long double b, const long double p[3], const long double q[3], long double L,
                      long double C[3], long double* T) {
  long double phi = a * L + b * L * L / 2;
  *T = std::exp(-phi);
  long double J = expQuadIntegral(a, b, L);
  for (int k = 0; k < 3; ++k) C[k] = p[k] * -std::expm1(-phi) + q[k] * (-L * *T + J);
}

}  // namespace zstest
