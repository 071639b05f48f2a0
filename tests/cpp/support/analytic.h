// Closed forms and exact geometry used as oracles by the tests.
#pragma once

namespace zstest {

// Part of the line o + t d (t >= tmin) inside the box [lo, hi]; false if none.
bool clipBox(const double o[3], const double d[3], const double lo[3], const double hi[3], double tmin, double* t0,
             double* t1);

// Part of the line inside the convex tet p[0..3] (t >= tmin); false if none.
bool clipTet(const double o[3], const double d[3], const double p[4][3], double tmin, double* t0, double* t1);

// int_0^L exp(-(a t + b t^2 / 2)) dt for a >= 0 and a + b L >= 0, by composite
// Simpson in long double with many panels (the integrand is smooth).
long double expQuadIntegral(long double a, long double b, long double L);

// The same for b > 0 in closed form with erf.
long double expQuadIntegralErf(long double a, long double b, long double L);

// Emission-absorption along one stretch of length L with extinction a + b t and
// colour p + q t (one channel):
//   C = int_0^L (p + q t)(a + b t) exp(-(a t + b t^2/2)) dt
//     = p (1 - e^-Phi) + q (-L e^-Phi + int_0^L exp(-(a t + b t^2/2)) dt),
// using d/dt[-exp(-phi)] = (a + b t) exp(-phi) and integration by parts.
// Returns C; *T = e^-Phi, Phi = a L + b L^2 / 2.
long double linearStretch(long double a, long double b, long double p, long double q, long double L, long double* T);
// All three channels at once (the exponential integral is shared).
void linearStretchRGB(long double a, long double b, const long double p[3], const long double q[3], long double L,
                      long double C[3], long double* T);

}  // namespace zstest
