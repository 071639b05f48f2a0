// linearSegmentWeights (the exact integrator's colour weights of one linear piece)
// tier by tier: the series tiers of special_tables.h at and between their bounds,
// and the closed forms beyond. References: mpmath values at fixed points
// (weights_reference_data.h, from gen_weights_reference.py) and, densely, a
// long-double Gauss-Legendre quadrature over the piece (refWeightsGL, 5e-19).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "integrate/integrate.h"
#include "integrate/special.h"
#include "integrate_reference.h"
#include "weights_reference_data.h"

using namespace zsweep;
using namespace zsweep_test;

namespace {

// Beyond the series (max(a, b) > kSeriesMax): the erfcx / Dawson closed forms, whose
// measured worst relative error is ~4e-15 (IntegrateWeights' bound there is 1e-9).
constexpr double kClosedFormBound = 1e-14;

// The tier max(a, b) falls in (kSeriesTiers: beyond the series).
int tierOf(double a, double b) {
  const double hi = std::max(a, b);
  for (int k = 0; k < special::kSeriesTiers; ++k)
    if (hi <= special::kSeriesTierMax[k]) return k;
  return special::kSeriesTiers;
}

double boundOf(int tier) { return tier < special::kSeriesTiers ? special::kSeriesTierBound[tier] : kClosedFormBound; }

// zeta beyond the series is exp(-(a + b) / 2) with a + b rounded: relative error up
// to (a + b) / 2 * 2^-53 from that alone, plus exp's.
double zetaBound(int tier, double a, double b) {
  return tier < special::kSeriesTiers ? special::kSeriesTierBound[tier] : 2.5e-16 * (1 + (a + b) / 2);
}

double relErr(double v, LD ref) {
  if (ref == 0) return v == 0 ? 0 : INFINITY;
  const double e = static_cast<double>(std::fabs(v - ref) / ref);
  return std::isnan(e) ? INFINITY : e;
}

// Worst errors per tier, printed at the end of a test.
struct TierWorst {
  double wf[special::kSeriesTiers + 1] = {}, wb[special::kSeriesTiers + 1] = {}, z[special::kSeriesTiers + 1] = {};
  int n[special::kSeriesTiers + 1] = {};
  void print(const char* what) const {
    for (int k = 0; k <= special::kSeriesTiers; ++k) {
      const double lo = k == 0 ? 0.0 : special::kSeriesTierMax[k - 1];
      char range[64];
      if (k < special::kSeriesTiers)
        std::snprintf(range, sizeof range, "%.6g < max(a, b) <= %.6g", lo, special::kSeriesTierMax[k]);
      else
        std::snprintf(range, sizeof range, "max(a, b) > %.6g", lo);
      std::printf("[series] %s tier %d (%s): %5d points, worst relative error wf %.2e wb %.2e zeta %.2e\n", what, k,
                  range, n[k], wf[k], wb[k], z[k]);
    }
  }
};

}  // namespace

TEST(IntegrateSeries, TierTablesAreConsistent) {
  ASSERT_GE(special::kSeriesTiers, 1);
  for (int k = 0; k < special::kSeriesTiers; ++k) {
    EXPECT_GT(special::kSeriesTierMax[k], k ? special::kSeriesTierMax[k - 1] : 0.0);
    EXPECT_LE(special::kSeriesTierError[k], special::kSeriesTierBound[k]);
    EXPECT_LE(special::kSeriesTierBound[k], 6e-16);  // a few 1e-16: the accuracy class
  }
  EXPECT_EQ(special::kSeriesMax, special::kSeriesTierMax[special::kSeriesTiers - 1]);
  // The reference data were generated for these tiers (else: rerun gen_weights_reference.py).
  ASSERT_EQ(sizeof kReferenceTierBounds / sizeof kReferenceTierBounds[0], size_t(special::kSeriesTiers));
  for (int k = 0; k < special::kSeriesTiers; ++k) EXPECT_EQ(kReferenceTierBounds[k], special::kSeriesTierMax[k]);
}

TEST(IntegrateSeries, MatchesMpmathAtTierBoundsAndInside) {
  TierWorst worst;
  for (const WeightsReference& r : kWeightsReference) {
    double wf, wb, z;
    linearSegmentWeights(r.a, r.b, &wf, &wb, &z);
    const int k = tierOf(r.a, r.b);
    const double bound = boundOf(k);
    EXPECT_GE(wf, 0.0) << r.a << " " << r.b;
    EXPECT_GE(wb, 0.0) << r.a << " " << r.b;
    // Relative where the weight is a normal double; within a few units of the denormal
    // range below (denormal depths, or wb of a thick piece with a transparent back).
    const auto check = [&](double v, LD ref, const char* what, double tol) {
      if (ref > 1e-306L) {
        const double e = relErr(v, ref);
        EXPECT_LE(e, tol) << what << " tier " << k << " a=" << r.a << " b=" << r.b << " value " << v;
        return e;
      }
      EXPECT_LE(std::fabs(v - ref), 4 * std::numeric_limits<double>::denorm_min())
          << what << " a=" << r.a << " b=" << r.b;
      return 0.0;
    };
    const double ef = check(wf, r.wf, "wf", bound), eb = check(wb, r.wb, "wb", bound);
    const double ez = check(z, r.zeta, "zeta", zetaBound(k, r.a, r.b));
    // 1 - zeta = wf + wb, relative (the opacity of a thin piece, not rounded through zeta).
    check(wf + wb, r.wf + r.wb, "wf + wb", bound);
    worst.wf[k] = std::max(worst.wf[k], ef);
    worst.wb[k] = std::max(worst.wb[k], eb);
    worst.z[k] = std::max(worst.z[k], ez);
    ++worst.n[k];
  }
  worst.print("mpmath");
  // Every tier (and the closed forms) was exercised.
  for (int k = 0; k <= special::kSeriesTiers; ++k) EXPECT_GT(worst.n[k], 50) << k;
}

TEST(IntegrateSeries, DenseAgainstLongDoubleQuadrature) {
  // Per tier: max(a, b) uniform in the tier (and a little below its lower bound, where
  // rounding of the dispatch key can still pick it), the other end a random fraction,
  // 0, equal, nearly equal or tiny; both orientations.
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u01(0, 1);
  TierWorst worst;
  for (int k = 0; k <= special::kSeriesTiers; ++k) {
    const double lo = k == 0 ? 0.0 : special::kSeriesTierMax[k - 1];
    const double hi = k < special::kSeriesTiers ? special::kSeriesTierMax[k] : 40.0;
    for (int i = 0; i < 6000; ++i) {
      double h = lo + (hi - lo) * u01(rng);
      if (k == 0 && i % 3 == 0) h = hi * std::pow(2.0, -40 * u01(rng));  // log-uniform too in the first tier
      if (i % 50 == 0) h = i % 100 ? std::nextafter(hi, 0.0) : hi;
      double f;
      switch (i % 6) {
        case 0: f = 0; break;
        case 1: f = 1; break;
        case 2: f = 1 - std::pow(2.0, -1 - 44 * u01(rng)); break;
        case 3: f = std::pow(2.0, -1 - 60 * u01(rng)); break;
        default: f = u01(rng);
      }
      const double a = i & 1 ? h : h * f, b = i & 1 ? h * f : h;
      if (a + b == 0) continue;
      double wf, wb, z;
      linearSegmentWeights(a, b, &wf, &wb, &z);
      LD rf, rb;
      refWeightsGL(a, b, &rf, &rb);
      const LD rz = std::exp(-((LD)a + (LD)b) / 2);
      const int t = tierOf(a, b);
      const double bound = boundOf(t);
      const double ef = relErr(wf, rf), eb = relErr(wb, rb), ez = relErr(z, rz);
      ASSERT_LE(ef, bound) << "tier " << t << " a=" << a << " b=" << b;
      ASSERT_LE(eb, bound) << "tier " << t << " a=" << a << " b=" << b;
      ASSERT_LE(ez, zetaBound(t, a, b)) << "tier " << t << " a=" << a << " b=" << b;
      worst.wf[t] = std::max(worst.wf[t], ef);
      worst.wb[t] = std::max(worst.wb[t], eb);
      worst.z[t] = std::max(worst.z[t], ez);
      ++worst.n[t];
    }
  }
  worst.print("long double");
}

TEST(IntegrateSeries, ContinuousAcrossTierBounds) {
  // On both sides of each bound (the last: series to closed forms) the weights agree
  // to the two sides' error bounds.
  for (int k = 0; k < special::kSeriesTiers; ++k) {
    const double r = special::kSeriesTierMax[k];
    const double tol = boundOf(k) + boundOf(k + 1);
    for (double f : {0.0, 1e-12, 0.01, 0.3, 0.7, 0.999999, 1.0}) {
      for (int dir = 0; dir < 2; ++dir) {
        double x[2][3];
        int i = 0;
        for (double h : {r, std::nextafter(r, 2 * r)}) {
          const double a = dir ? h : h * f, b = dir ? h * f : h;
          linearSegmentWeights(a, b, &x[i][0], &x[i][1], &x[i][2]);
          ++i;
        }
        for (int c = 0; c < 3; ++c)
          EXPECT_LE(std::fabs(x[1][c] - x[0][c]), tol * std::fabs(x[0][c]) + 2e-16 * r)
              << "bound " << r << " f=" << f << " dir=" << dir << " component " << c;
      }
    }
  }
}

TEST(IntegrateSeries, SeriesRangeAndSpecialValues) {
  double wf, wb, z;
  // The series covers max(a, b) <= kSeriesMax, including 0 and -0.
  EXPECT_TRUE(special::seriesWeights(0, 0, &wf, &wb, &z));
  EXPECT_EQ(wf, 0.0);
  EXPECT_EQ(wb, 0.0);
  EXPECT_EQ(z, 1.0);
  EXPECT_TRUE(special::seriesWeights(-0.0, -0.0, &wf, &wb, &z));
  EXPECT_EQ(wf, 0.0);
  EXPECT_EQ(wb, 0.0);
  EXPECT_EQ(z, 1.0);
  double wf2, wb2, z2;
  linearSegmentWeights(-0.0, 0.01, &wf, &wb, &z);
  linearSegmentWeights(0.0, 0.01, &wf2, &wb2, &z2);
  EXPECT_EQ(wf, wf2);
  EXPECT_EQ(wb, wb2);
  EXPECT_EQ(z, z2);
  EXPECT_TRUE(special::seriesWeights(special::kSeriesMax, 0, &wf, &wb, &z));
  EXPECT_FALSE(special::seriesWeights(std::nextafter(special::kSeriesMax, 2.0), 0, &wf, &wb, &z));
  // NaN anywhere and infinite depths: opaque at the front, no NaN out.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const double cases[][2] = {{nan, 0.01}, {0.01, nan}, {nan, nan}, {nan, 5},   {5, nan},
                             {nan, 0},    {0, nan},    {inf, 0},   {0, inf},   {inf, inf},
                             {inf, 0.01}, {1e300, 0},  {0, 1e300}, {nan, inf}, {1e-300, nan}};
  for (const auto& c : cases) {
    EXPECT_FALSE(special::seriesWeights(c[0], c[1], &wf, &wb, &z)) << c[0] << " " << c[1];
    linearSegmentWeights(c[0], c[1], &wf, &wb, &z);
    EXPECT_EQ(wf, 1.0) << c[0] << " " << c[1];
    EXPECT_EQ(wb, 0.0) << c[0] << " " << c[1];
    EXPECT_EQ(z, 0.0) << c[0] << " " << c[1];
  }
  // Denormal depths: finite, non-negative, the weights within a few denormal units of exact.
  const double dm = std::numeric_limits<double>::denorm_min();
  for (double a : {0.0, dm, 3 * dm, 1e-320, 1e-310, 2.2250738585072014e-308}) {
    for (double b : {0.0, dm, 7 * dm, 1e-315, 2.2250738585072014e-308}) {
      linearSegmentWeights(a, b, &wf, &wb, &z);
      EXPECT_TRUE(wf >= 0 && wb >= 0 && z == 1.0) << a << " " << b;
      EXPECT_LE(std::fabs(wf - (a / 3 + b / 6)), 4 * dm) << a << " " << b;
      EXPECT_LE(std::fabs(wb - (a / 6 + b / 3)), 4 * dm) << a << " " << b;
    }
  }
}

TEST(IntegrateSeries, PairOfTier0PiecesIsBitIdenticalToOneAtATime) {
  // seriesTier0Pair must give each lane exactly what seriesWeights gives that
  // piece, and decline (writing nothing) unless both pieces are in tier 0.
  std::mt19937_64 rng(7);
  const double t0 = special::kSeriesTierMax[0];
  std::uniform_real_distribution<double> u01(0, 1);
  auto depth = [&] {
    // Log-spread in tier 0, with exact zeros, the tier's edge and just past it.
    const double r = u01(rng);
    if (r < 0.05) return 0.0;
    if (r < 0.08) return t0;
    if (r < 0.10) return std::nextafter(t0, 1.0);
    if (r < 0.15) return t0 * (1 + u01(rng));
    return t0 * std::pow(2.0, -40 * u01(rng));
  };
  int pairs = 0, declined = 0;
  for (int i = 0; i < 200000; ++i) {
    const double a[2] = {depth(), depth()}, b[2] = {depth(), depth()};
    double wf[2] = {-1, -1}, wb[2] = {-1, -1}, z[2] = {-1, -1};
    const bool ok = special::seriesTier0Pair(a, b, wf, wb, z);
    // Tier 0 is decided on s + |t| = 2 max(a, b) to rounding, as seriesWeights does.
    bool tier0[2];
    for (int l = 0; l < 2; ++l) tier0[l] = (a[l] + b[l]) + std::fabs(b[l] - a[l]) <= 2 * t0;
    ASSERT_EQ(ok, tier0[0] && tier0[1]) << a[0] << " " << b[0] << " " << a[1] << " " << b[1];
    if (!ok) {
      ++declined;
      ASSERT_TRUE(wf[0] == -1 && wf[1] == -1 && wb[0] == -1 && z[1] == -1);
      continue;
    }
    ++pairs;
    for (int l = 0; l < 2; ++l) {
      double ef, eb, ez;
      ASSERT_TRUE(special::seriesWeights(a[l], b[l], &ef, &eb, &ez));
      ASSERT_EQ(std::memcmp(&wf[l], &ef, sizeof ef), 0) << a[l] << " " << b[l];
      ASSERT_EQ(std::memcmp(&wb[l], &eb, sizeof eb), 0) << a[l] << " " << b[l];
      ASSERT_EQ(std::memcmp(&z[l], &ez, sizeof ez), 0) << a[l] << " " << b[l];
    }
  }
  EXPECT_GT(pairs, 50000);
  EXPECT_GT(declined, 10000);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double a[2] = {0.001, nan}, b[2] = {0.001, 0.002};
  double wf[2], wb[2], z[2];
  EXPECT_FALSE(special::seriesTier0Pair(a, b, wf, wb, z));
}
