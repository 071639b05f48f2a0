// Table integrator: the exact integrator's breakpoint splitting with the
// colour weights of each piece interpolated from a table instead of the
// erfcx / Dawson closed forms.
//
// The table holds q = wf / (1 - zeta), the front colour's share of the piece's
// opacity, as a function of m = (a + b) / 2 in [2^-7, 40) and sigma =
// a / (a + b). Coordinates: a smooth log2 of m (so relative resolution is the
// same from thin to thick pieces; VTK's table, linear in tau D / (1 + tau D),
// loses both ends) and a log2-odds of sigma (fine where either end's tau
// nearly vanishes, where q changes fastest at large depth). 8 nodes per unit
// of each: 107 x 323 floats (138 kB, with a ghost node on each side), bilinear.
// zeta = exp(-m) is computed, not tabulated, so transmittance stays exact
// along long chains.
// Below max(a, b) = 2^-6 a fourth-order series is used (relative 1e-9); for
// constant tau and from m = 40 on, the exact closed forms.
//
// Error: |wf - exact|, |wb - exact| <= kTableWeightError * (1 - zeta); the
// measured worst is 1.4e-4 at m ~ 1..10 (IntegrateTable.WeightErrorBound
// prints it per decade), ~1e-6 from float storage and the sigma clamp.
// Speed (min of repeated runs, this machine): ~21 ns vs 26 ns for the closed
// forms at depths 0.1..10, the same elsewhere. Measured alternatives: bicubic
// Catmull-Rom on this table, 8e-6 but 1.4x slower than the closed forms;
// bilinear with 16 nodes per unit, 3.6e-5 from a 4x larger table.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "integrate/integrate.h"
#include "integrate/special.h"
#include "integrate/split.h"

namespace zsweep {

// The stated bound: 2 times the worst measured over 1e-12..1e7 (380k samples).
const double kTableWeightError = 3e-4;

namespace {

constexpr int kSubM = 8;       // nodes per octave of m
constexpr int kSubS = 8;       // nodes per unit of the sigma coordinate
constexpr int kMExpMin = -7;   // m from 2^-7 ...
constexpr int kMExpMax = 6;    // ... to 2^6 (the table is used up to m = 40)
constexpr int kSExpMin = -20;  // sigma in [2^-20, 1 - 2^-20] (outside: clamped, error ~2^-20)
constexpr int kNM = (kMExpMax - kMExpMin) * kSubM + 1;
constexpr int kNS = (0 - 2 * kSExpMin) * kSubS + 1;
constexpr int kRow = kNS + 2;  // one ghost node on each side

// A smooth (C2) monotone log2-like coordinate: exponent + p(mantissa - 1), p a
// cubic with p(0) = 0, p(1) = 1 and derivatives matched across octaves (p'(0) =
// 2 p'(1), p''(0) = 4 p''(1)). Exact log2 would cost a call; this costs 3 flops.
inline double smoothLog2(double x) {
  uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  const int e = static_cast<int>(u >> 52) - 1023;
  u = (u & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull;
  double f;
  std::memcpy(&f, &u, sizeof f);
  const double t = f - 1.0;
  return e + t * (10.0 / 7 + t * (-4.0 / 7 + t * (1.0 / 7)));
}

// Inverse of smoothLog2 (for the nodes).
double smoothExp2(double X) {
  const double e = std::floor(X), frac = X - e;
  double t = frac;
  for (int it = 0; it < 60; ++it) {
    const double p = t * (10.0 / 7 + t * (-4.0 / 7 + t * (1.0 / 7))) - frac;
    const double dp = 10.0 / 7 + t * (-8.0 / 7 + t * (3.0 / 7));
    t -= p / dp;
  }
  return std::ldexp(1.0 + t, static_cast<int>(e));
}

// sigma coordinate: a log2-odds, fine at both ends (front or back tau near 0).
inline double sigmaCoord(double sigma) { return smoothLog2(sigma) - smoothLog2(1.0 - sigma); }

double sigmaAt(double Y) {  // inverse of sigmaCoord, by bisection
  double lo = 0x1p-30, hi = 1 - 0x1p-30;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sigmaCoord(mid) < Y ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct WeightTable {
  // (kNM + 2) rows of kRow: node (i, j) at [(i + 1) * kRow + j + 1].
  std::vector<float> q;
  WeightTable() : q(size_t(kNM + 2) * kRow) {
    for (int i = -1; i <= kNM; ++i) {
      const double m = smoothExp2(kMExpMin + double(i) / kSubM);
      float* row = &q[size_t(i + 1) * kRow];
      for (int j = -1; j <= kNS; ++j) {
        const double sigma = sigmaAt(kSExpMin + double(j) / kSubS);
        double wf, wb, z;
        linearSegmentWeights(2 * m * sigma, 2 * m * (1 - sigma), &wf, &wb, &z);
        row[j + 1] = static_cast<float>(wf / (wf + wb));
      }
    }
  }
};

const WeightTable& weightTable() {
  static const WeightTable t;  // ~35k exact evaluations, once
  return t;
}

}  // namespace

void tableSegmentWeights(double a, double b, double* wf, double* wb, double* zeta) {
  const double hi = a > b ? a : b;
  if (hi <= special::kThinLowMax) {
    if (hi == 0) {
      *wf = 0, *wb = 0, *zeta = 1;
      return;
    }
    special::thinWeightsLow(a, b, wf, wb);
    *zeta = 1.0 - (*wf + *wb);
    return;
  }
  const double m = 0.5 * (a + b);
  if (a == b || !(m < 40)) {
    // Constant tau: the closed form is one exp, no cheaper from the table. Past
    // m = 40 the closed form needs one erfcx / Dawson only, no slower. NaN too.
    linearSegmentWeights(a, b, wf, wb, zeta);
    return;
  }
  const WeightTable& t = weightTable();
  const double z = std::exp(-m);
  const double alpha = 1.0 - z;  // m >= 2^-7 here: no harmful cancellation
  const double sigma = a / (a + b);
  const double x = (smoothLog2(m) - kMExpMin) * kSubM;
  const double sc = sigma < 0x1p-20 ? 0x1p-20 : sigma > 1 - 0x1p-20 ? 1 - 0x1p-20 : sigma;
  const double y = (sigmaCoord(sc) - kSExpMin) * kSubS;
  int i = static_cast<int>(x), j = static_cast<int>(y);
  if (i > kNM - 2) i = kNM - 2;
  if (j > kNS - 2) j = kNS - 2;
  const float* p = &t.q[size_t(i + 1) * kRow + j + 1];  // node (i, j)
  const double ty = y - j, tx = x - i;
  const double q0 = p[0] + ty * (double(p[1]) - p[0]);
  const double q1 = p[kRow] + ty * (double(p[kRow + 1]) - p[kRow]);
  const double q = q0 + tx * (q1 - q0);
  *wf = q * alpha;
  *wb = alpha - *wf;
  *zeta = z;
}

void integrateTable(const TFTable& tf, double s0, double s1, double len, RayAccum& acc) {
  detail::integrateSplit(tf, s0, s1, len, acc, [](double a, double b, double* wf, double* wb, double* z) {
    tableSegmentWeights(a, b, wf, wb, z);
  });
}

}  // namespace zsweep
