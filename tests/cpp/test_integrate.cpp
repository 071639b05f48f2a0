// Integrators against an independent long-double quadrature (integrate_reference.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "integrate/integrate.h"
#include "integrate/special.h"
#include "integrate_reference.h"

using namespace zsweep;
using namespace zsweep_test;

namespace {

TFTable mustBuild(const TransferFunction& tf) {
  TFTable t;
  const Status st = TFTable::build(tf, &t);
  EXPECT_TRUE(st.ok()) << st.message;
  return t;
}

// Worst absolute error seen, with where it happened.
struct Worst {
  double err = 0;
  char where[200] = "";
  void see(double e, const char* what) {
    if (e > err || std::isnan(e)) {
      err = std::isnan(e) ? INFINITY : e;
      std::snprintf(where, sizeof where, "%s", what);
    }
  }
};

// Runs one segment through integrateExact and the reference from a common
// (partly opaque, coloured) start state; returns the largest absolute error.
double exactError(const TransferFunction& tf, double s0, double s1, double len, double T0 = 1) {
  const TFTable t = mustBuild(tf);
  RayAccum acc;
  acc.r = 0.1, acc.g = 0.2, acc.b = 0.05, acc.T = T0;
  RefResult ref;
  ref.r = 0.1, ref.g = 0.2, ref.b = 0.05, ref.T = T0;
  integrateExact(t, s0, s1, len, acc);
  refSegment(refPoints(tf), s0, s1, len, ref);
  const double e = std::max({std::fabs(acc.r - (double)ref.r), std::fabs(acc.g - (double)ref.g),
                             std::fabs(acc.b - (double)ref.b), std::fabs(acc.T - (double)ref.T)});
  EXPECT_GE(acc.T, 0.0);
  EXPECT_LE(acc.T, 1.0);
  return std::isnan(e) ? INFINITY : e;
}

const double kDepths[] = {0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-2, 0.1, 1, 5, 8, 10, 20, 40, 100, 1e3, 1e4, 1e6};
// tau_f : tau_b shapes (scaled so that the mean optical depth is the target).
const double kShapes[][2] = {{1, 1},        {1, 0},        {0, 1},    {1, 3},    {3, 1},     {1, 1e-3}, {1e-3, 1},
                             {1, 1 + 1e-9}, {1 + 1e-9, 1}, {1, 1.01}, {1.01, 1}, {1, 1e-12}, {1e-12, 1}};

}  // namespace

TEST(IntegrateWeights, MatchLongDoubleQuadratureRelative) {
  // The colour weights themselves, relative: the target is 1e-9.
  double worst = 0, worstA = 0, worstB = 0;
  for (double D : kDepths) {
    if (D == 0) continue;
    for (const auto& sh : kShapes) {
      const double k = 2 * D / (sh[0] + sh[1]);
      const double a = sh[0] * k, b = sh[1] * k;
      double wf, wb, zeta;
      linearSegmentWeights(a, b, &wf, &wb, &zeta);
      LD rf, rb;
      refWeights(a, b, &rf, &rb);
      const LD rz = std::exp(-((LD)a + (LD)b) / 2);
      const double ef = std::fabs(wf - (double)rf) / (double)rf;
      const double eb = std::fabs(wb - (double)rb) / (double)rb;
      // zeta: relative where it is representable, absolute below.
      const double ez = std::fabs(zeta - (double)rz) / std::max((double)rz, 1e-300);
      EXPECT_LE(ef, 1e-9) << "a=" << a << " b=" << b << " wf=" << wf << " ref=" << (double)rf;
      EXPECT_LE(eb, 1e-9) << "a=" << a << " b=" << b << " wb=" << wb << " ref=" << (double)rb;
      if (rz > 1e-290L) { EXPECT_LE(ez, 1e-12) << "a=" << a << " b=" << b; }
      const double e = std::max(ef, eb);
      if (e > worst) worst = e, worstA = a, worstB = b;
      EXPECT_GE(wf, 0.0);
      EXPECT_GE(wb, 0.0);
    }
  }
  std::printf("[weights] worst relative error %.3g at a=%.6g b=%.6g\n", worst, worstA, worstB);
}

TEST(IntegrateWeights, DenseSweepAcrossRegimes) {
  // Random (a, b) log-uniform over 1e-13..1e7, including the regime borders.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> lg(-13, 7);
  double worst = 0, wa = 0, wbv = 0;
  for (int i = 0; i < 3000; ++i) {
    double a = std::pow(10.0, lg(rng)), b = std::pow(10.0, lg(rng));
    if (i % 7 == 0) b = a * (1 + std::pow(10.0, lg(rng) - 3));  // nearly equal
    if (i % 11 == 0) a = 0;
    double wf, wb, zeta;
    linearSegmentWeights(a, b, &wf, &wb, &zeta);
    LD rf, rb;
    refWeights(a, b, &rf, &rb);
    const double e = std::max(std::fabs(wf - (double)rf) / (double)rf, std::fabs(wb - (double)rb) / (double)rb);
    ASSERT_LE(e, 1e-9) << "a=" << a << " b=" << b;
    if (e > worst) worst = e, wa = a, wbv = b;
  }
  std::printf("[weights] dense sweep worst relative error %.3g at a=%.6g b=%.6g\n", worst, wa, wbv);
}

TEST(IntegrateWeights, ZeroAndHuge) {
  double wf, wb, z;
  linearSegmentWeights(0, 0, &wf, &wb, &z);
  EXPECT_EQ(wf, 0.0);
  EXPECT_EQ(wb, 0.0);
  EXPECT_EQ(z, 1.0);
  for (double big : {1e6, 1e12, 1e100, 1e250, 1e308}) {
    linearSegmentWeights(big, big, &wf, &wb, &z);
    EXPECT_NEAR(wf, 1.0, 1e-5) << big;
    EXPECT_TRUE(std::isfinite(wb) && wb >= 0 && wb < 1e-5) << big;
    EXPECT_EQ(z, 0.0);
    linearSegmentWeights(0, big, &wf, &wb, &z);
    EXPECT_TRUE(std::isfinite(wf) && std::isfinite(wb) && wf + wb <= 1 + 1e-15) << big;
    linearSegmentWeights(big, 0, &wf, &wb, &z);
    EXPECT_TRUE(std::isfinite(wf) && std::isfinite(wb) && wf + wb <= 1 + 1e-15) << big;
  }
}

TEST(IntegrateSpecial, ErfcxAndDawsonKnownValues) {
  // Values from the series definitions (long double Taylor / asymptotic).
  for (double x : {0.0, 1e-8, 0.1, 0.5, 0.92413887, 1.0, 2.0, 3.7, 10.0, 49.9, 50.0, 51.0, 1e3, 1e8}) {
    // Dawson by its ODE-free integral: F(x) = exp(-x^2) int_0^x exp(t^2) dt via Gauss-Legendre in LD.
    LD f = 0, e = 0;
    if (x < 10) {
      auto g = [&](LD t, LD v[3]) { v[0] = std::exp(t * t - (LD)x * x), v[1] = 0, v[2] = 0; };
      LD acc[3] = {0, 0, 0};
      const int n = 200;
      for (int i = 0; i < n; ++i) {
        LD p[3];
        glPanel(g, (LD)x * i / n, (LD)x * (i + 1) / n, p);
        acc[0] += p[0];
      }
      f = acc[0];
      // erfcx(x) = 2/sqrt(pi) int_0^inf exp(-t^2 - 2 x t) dt.
      auto h = [&](LD t, LD v[3]) { v[0] = std::exp(-t * t - 2 * (LD)x * t), v[1] = 0, v[2] = 0; };
      LD acc2[3] = {0, 0, 0};
      for (int i = 0; i < 400; ++i) {
        LD p[3];
        glPanel(h, 10.0L * i / 400, 10.0L * (i + 1) / 400, p);
        acc2[0] += p[0];
      }
      e = acc2[0] * 2 / std::sqrt(3.141592653589793238462643383279502884L);
    } else {
      const LD z = 1 / ((LD)x * x);
      LD se = 1, sd = 1, term = 1;
      for (int n = 1; n < 12; ++n) term *= (2 * n - 1) * z / 2, se += (n % 2 ? -term : term), sd += term;
      e = se / (std::sqrt(3.141592653589793238462643383279502884L) * x);
      f = sd / (2 * (LD)x);
    }
    if (x > 0) { EXPECT_NEAR(special::dawson(x) / (double)f, 1.0, 1e-14) << x; }
    EXPECT_NEAR(special::erfcx(x) / (double)e, 1.0, 1e-14) << x;
  }
  EXPECT_EQ(special::dawson(0.0), 0.0);
}

TEST(IntegrateExact, TwoPointTFAllDepthsShapesLengths) {
  Worst worst;
  for (double D : kDepths)
    for (const auto& sh : kShapes)
      for (double len : {1.0, 1e-12, 1e3}) {
        const double k = (D / len) * 2 / (sh[0] + sh[1]);
        TransferFunction tf;
        tf.points = {{0, 1, 0.2, 0, sh[0] * k}, {1, 0, 0.7, 1, sh[1] * k}};
        for (int dir = 0; dir < 2; ++dir) {
          const double s0 = dir ? 1 : 0, s1 = dir ? 0 : 1;
          const double e = exactError(tf, s0, s1, len, 0.8);
          char what[200];
          std::snprintf(what, sizeof what, "depth %g shape %g:%g len %g dir %d", D, sh[0], sh[1], len, dir);
          EXPECT_LE(e, 1e-4) << what;
          worst.see(e, what);
        }
      }
  std::printf("[exact] two-point TF worst abs error %.3g (%s)\n", worst.err, worst.where);
}

TEST(IntegrateExact, BreakpointsInsideAndStep) {
  // Several breakpoints, one a step of tau by 1e8 (0.01 -> 1e6) with a colour jump.
  TransferFunction tf;
  tf.points = {{0.0, 0.1, 0.9, 0.2, 0.5},  {0.2, 0.8, 0.1, 0.3, 2.0}, {0.35, 0.3, 0.3, 0.9, 0.0},
               {0.5, 0.6, 0.5, 0.1, 0.01}, {0.5, 1.0, 0.0, 0.5, 1e6}, {0.7, 0.2, 0.8, 0.4, 3.0},
               {1.0, 0.5, 0.5, 0.5, 1.0}};
  Worst worst;
  const double ranges[][2] = {{-0.1, 1.2},  {1.2, -0.1},  {0.2, 0.5},   {0.5, 0.2},  {0.5, 0.9},  {0.9, 0.5},
                              {0.36, 0.49}, {0.49, 0.51}, {0.51, 0.49}, {0.0, 0.35}, {0.35, 0.0}, {0.1, 0.6}};
  for (const auto& rg : ranges)
    for (double len : {1e-12, 1e-9, 1e-6, 1e-3, 0.01, 1.0, 100.0}) {
      for (double scale : {1e-6, 1.0}) {
        tf.scale = scale;
        const double e = exactError(tf, rg[0], rg[1], len, 1.0);
        char what[200];
        std::snprintf(what, sizeof what, "s %g->%g len %g scale %g", rg[0], rg[1], len, scale);
        EXPECT_LE(e, 1e-4) << what;
        worst.see(e, what);
      }
    }
  std::printf("[exact] breakpoints/step worst abs error %.3g (%s)\n", worst.err, worst.where);
}

TEST(IntegrateExact, ManyPointTFRandomSegments) {
  // 300 points (with some steps) exercise the binary searches.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  TransferFunction tf;
  double s = 0;
  for (int i = 0; i < 300; ++i) {
    if (i % 17 != 5) s += u01(rng) * 0.01;  // repeated s: a step
    tf.points.push_back({s, u01(rng), u01(rng), u01(rng), std::pow(10.0, 4 * u01(rng) - 2)});
  }
  Worst worst;
  for (int i = 0; i < 400; ++i) {
    double s0 = u01(rng) * 3.4 - 0.2, s1 = u01(rng) * 3.4 - 0.2;
    if (i % 5 == 0) s1 = s0 + (u01(rng) - 0.5) * 0.02;
    if (i % 9 == 0) s0 = tf.points[i % 300].s;  // start exactly on a breakpoint
    const double len = std::pow(10.0, 6 * u01(rng) - 5);
    const double e = exactError(tf, s0, s1, len, 0.9);
    char what[200];
    std::snprintf(what, sizeof what, "s %.9g->%.9g len %g", s0, s1, len);
    ASSERT_LE(e, 1e-4) << what;
    worst.see(e, what);
  }
  std::printf("[exact] 300-point TF worst abs error %.3g (%s)\n", worst.err, worst.where);
}

TEST(IntegrateExact, SinglePointAndConstantScalar) {
  TransferFunction one;
  one.points = {{0.3, 0.25, 0.5, 0.75, 2.0}};
  for (double s0 : {-1.0, 0.3, 2.0})
    for (double s1 : {-1.0, 0.3, 2.0}) {
      EXPECT_LE(exactError(one, s0, s1, 0.7), 1e-12);
      // A single point is constant: T = exp(-2 * 0.7) exactly as for a slab.
      const TFTable t = mustBuild(one);
      RayAccum acc;
      integrateExact(t, s0, s1, 0.7, acc);
      EXPECT_NEAR(acc.T, std::exp(-1.4), 1e-15);
      EXPECT_NEAR(acc.r, 0.25 * (1 - std::exp(-1.4)), 1e-15);
    }
  // Constant scalar exactly at a step: the later point holds.
  TransferFunction step;
  step.points = {{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}, {1, 0, 1, 0, 5}, {2, 0, 0, 1, 1}};
  const TFTable t = mustBuild(step);
  RayAccum acc;
  integrateExact(t, 1, 1, 0.5, acc);
  EXPECT_NEAR(acc.T, std::exp(-2.5), 1e-15);
  EXPECT_NEAR(acc.g, 1 - std::exp(-2.5), 1e-15);
  EXPECT_EQ(acc.r, 0.0);
  for (double s : {0.5, 1.0, 1.5})
    for (double len : {1e-12, 1.0, 1e4}) EXPECT_LE(exactError(step, s, s, len, 0.5), 1e-4);
}

TEST(IntegrateExact, ZeroTauAndZeroLength) {
  TransferFunction tf;
  tf.points = {{0, 1, 1, 1, 0}, {0.5, 0.5, 0.2, 0.1, 0}, {1, 1, 0, 1, 0}};
  const TFTable t = mustBuild(tf);
  for (double len : {0.0, 1e-12, 1.0, 1e6}) {
    RayAccum acc;
    integrateExact(t, -0.3, 1.7, len, acc);
    integrateExact(t, 0.9, 0.1, len, acc);
    EXPECT_EQ(acc.r, 0.0);
    EXPECT_EQ(acc.g, 0.0);
    EXPECT_EQ(acc.b, 0.0);
    EXPECT_EQ(acc.T, 1.0);
  }
  TransferFunction dense;
  dense.points = {{0, 1, 1, 1, 10}, {1, 1, 0, 1, 20}};
  const TFTable d = mustBuild(dense);
  RayAccum acc;
  acc.r = 0.3, acc.T = 0.5;
  integrateExact(d, 0, 1, 0.0, acc);
  EXPECT_EQ(acc.r, 0.3);
  EXPECT_EQ(acc.T, 0.5);
}

TEST(IntegrateExact, ChainOfThinSegmentsEqualsOneThick) {
  TransferFunction tf;
  tf.points = {{0, 0.9, 0.4, 0.1, 3.0}};
  const TFTable t = mustBuild(tf);
  for (int n : {10, 1000, 100000}) {
    const double L = 2.0;  // optical depth 6
    RayAccum one, chain;
    integrateExact(t, 0, 0, L, one);
    for (int i = 0; i < n; ++i) integrateExact(t, 0, 0, L / n, chain);
    EXPECT_NEAR(chain.r, one.r, 1e-6) << n;
    EXPECT_NEAR(chain.g, one.g, 1e-6) << n;
    EXPECT_NEAR(chain.T, one.T, 1e-6) << n;
    std::printf("[exact] chain of %d: |dr| %.3g |dT| %.3g\n", n, std::fabs(chain.r - one.r),
                std::fabs(chain.T - one.T));
  }
  // Linear scalar with breakpoints, split into many sub-segments.
  TransferFunction lin;
  lin.points = {{0, 1, 0, 0, 0.1}, {0.3, 0, 1, 0, 8}, {0.6, 0, 0, 1, 0.5}, {1, 1, 1, 1, 4}};
  const TFTable tl = mustBuild(lin);
  RayAccum one, chain;
  integrateExact(tl, 1, 0, 1.5, one);
  const int n = 5000;
  for (int i = 0; i < n; ++i) integrateExact(tl, 1 - double(i) / n, 1 - double(i + 1) / n, 1.5 / n, chain);
  EXPECT_NEAR(chain.r, one.r, 1e-6);
  EXPECT_NEAR(chain.g, one.g, 1e-6);
  EXPECT_NEAR(chain.b, one.b, 1e-6);
  EXPECT_NEAR(chain.T, one.T, 1e-6);
}

TEST(IntegratePaper, SmallDepthMatchesExact) {
  // The paper interpolates c = colour * tau linearly; the contract has colour and
  // tau linear, so c is quadratic. With either constant the models agree and the
  // paper's error is second order in the depth.
  struct Case {
    const char* name;
    TransferFunction tf;
  };
  TransferFunction constColour, constTau, both;
  constColour.points = {{0, 0.6, 0.2, 0.9, 1.0}, {1, 0.6, 0.2, 0.9, 3.0}};
  constTau.points = {{0, 1, 0.2, 0, 2.0}, {1, 0, 0.7, 1, 2.0}};
  both.points = {{0, 1, 0.2, 0, 1.0}, {1, 0, 0.7, 1, 3.0}};
  for (const Case& c :
       {Case{"constant colour", constColour}, Case{"constant tau", constTau}, Case{"both vary", both}}) {
    const TFTable t = mustBuild(c.tf);
    const TFPoint &p0 = c.tf.points[0], &p1 = c.tf.points[1];
    for (double depth : {1e-6, 1e-4, 1e-3}) {
      const double len = depth / 2.0;  // mean tau is 2
      for (int dir = 0; dir < 2; ++dir) {
        RayAccum p, e;
        integratePaper(t, dir, 1 - dir, len, p);
        integrateExact(t, dir, 1 - dir, len, e);
        // First-order model difference: trapezoid of c minus the integral of the
        // product of two linear functions = d(colour) d(tau) / 6 per unit length.
        const double dtau = p1.tau - p0.tau;
        const double pr[3] = {(p1.r - p0.r) * dtau * len / 6, (p1.g - p0.g) * dtau * len / 6,
                              (p1.b - p0.b) * dtau * len / 6};
        const double d[3] = {p.r - e.r, p.g - e.g, p.b - e.b};
        double raw = std::fabs(p.T - e.T), resid = raw;
        for (int k = 0; k < 3; ++k)
          raw = std::max(raw, std::fabs(d[k])), resid = std::max(resid, std::fabs(d[k] - pr[k]));
        EXPECT_LE(resid, 1e-5) << c.name << " depth " << depth;
        if (dtau == 0 || (p0.r == p1.r && p0.g == p1.g && p0.b == p1.b)) {
          EXPECT_LE(raw, 1e-5) << c.name << " " << depth;
        }
        std::printf(
            "[paper] %-15s depth %g dir %d: max abs error vs exact %.3g, after the first-order model term %.3g\n",
            c.name, depth, dir, raw, resid);
      }
    }
  }
}

TEST(IntegratePaper, MeasuredErrorAtLargeDepth) {
  TransferFunction tf;
  tf.points = {{0, 1, 0.2, 0, 1.0}, {1, 0, 0.7, 1, 3.0}};
  const TFTable t = mustBuild(tf);
  for (double depth : {0.1, 1.0, 10.0, 100.0}) {
    const double len = depth / 2.0;
    // One segment, and the same depth in 10 segments (the paper's accumulation).
    for (int n : {1, 10}) {
      RayAccum p, e;
      for (int i = 0; i < n; ++i) {
        const double a = double(i) / n, b = double(i + 1) / n;
        integratePaper(t, a, b, len / n, p);
        integrateExact(t, a, b, len / n, e);
      }
      for (double v : {p.r, p.g, p.b, p.T}) EXPECT_TRUE(std::isfinite(v));
      EXPECT_GE(p.T, 0.0);
      EXPECT_LE(p.T, 1.0);
      EXPECT_GE(std::min({p.r, p.g, p.b}), 0.0);
      std::printf("[paper] depth %g in %d segment(s): paper rgb %.4f %.4f %.4f T %.4f | exact %.4f %.4f %.4f T %.4f\n",
                  depth, n, p.r, p.g, p.b, p.T, e.r, e.g, e.b, e.T);
    }
  }
}

TEST(IntegrateTable, WeightErrorBound) {
  // Table weights against the exact ones (themselves checked to ~1e-13 above),
  // relative to the piece's opacity, per decade of the mean depth m.
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0, 1);
  double worstAll = 0;
  for (int dec = -12; dec <= 6; ++dec) {
    double worst = 0, wa = 0, wbv = 0;
    for (int i = 0; i < 20000; ++i) {
      const double m = std::pow(10.0, dec + u01(rng));
      // sigma = a / (a + b): uniform, log-uniform towards 0 and towards 1, and the ends.
      double sigma;
      switch (i % 5) {
        case 0: sigma = u01(rng); break;
        case 1: sigma = std::pow(10.0, -12 * u01(rng)); break;
        case 2: sigma = 1 - std::pow(10.0, -12 * u01(rng)); break;
        case 3: sigma = i % 2 ? 0.0 : 1.0; break;
        default: sigma = 0.5 * (1 + 1e-6 * (u01(rng) - 0.5)); break;
      }
      const double a = 2 * m * sigma, b = 2 * m * (1 - sigma);
      double ef, eb, ez, tf, tb, tz;
      linearSegmentWeights(a, b, &ef, &eb, &ez);
      tableSegmentWeights(a, b, &tf, &tb, &tz);
      const double alpha = ef + eb;
      const double e = std::max(std::fabs(tf - ef), std::fabs(tb - eb)) / alpha;
      EXPECT_LE(e, kTableWeightError) << "a=" << a << " b=" << b;
      EXPECT_LE(std::fabs(tz - ez), 1e-9 * alpha) << "a=" << a << " b=" << b;
      if (e > worst) worst = e, wa = a, wbv = b;
    }
    worstAll = std::max(worstAll, worst);
    std::printf("[table] m in [1e%d, 1e%d): worst weight error / opacity %.3g (a=%.4g b=%.4g)\n", dec, dec + 1, worst,
                wa, wbv);
  }
  std::printf("[table] worst weight error / opacity over all depths %.3g (stated bound %.3g)\n", worstAll,
              kTableWeightError);
}

TEST(IntegrateTable, SegmentsAgainstReference) {
  // The same grid as the exact test; colour within the stated bound of the table.
  Worst worst;
  for (double D : kDepths)
    for (const auto& sh : kShapes)
      for (double len : {1.0, 1e-12}) {
        const double k = (D / len) * 2 / (sh[0] + sh[1]);
        TransferFunction tf;
        tf.points = {{0, 1, 0.2, 0, sh[0] * k}, {0.5, 0.3, 0.3, 0.9, 0.7 * sh[1] * k}, {1, 0, 0.7, 1, sh[1] * k}};
        const TFTable t = mustBuild(tf);
        for (int dir = 0; dir < 2; ++dir) {
          RayAccum acc;
          RefResult ref;
          integrateTable(t, dir, 1 - dir, len, acc);
          refSegment(refPoints(tf), dir, 1 - dir, len, ref);
          const double ec = std::max(
              {std::fabs(acc.r - (double)ref.r), std::fabs(acc.g - (double)ref.g), std::fabs(acc.b - (double)ref.b)});
          const double eT = std::fabs(acc.T - (double)ref.T);
          // Two pieces, each off by at most 2 kTableWeightError times its opacity.
          EXPECT_LE(ec, 2 * kTableWeightError * (1 - (double)ref.T) + 1e-12) << D << " " << len << " " << dir;
          EXPECT_LE(eT, 1e-9) << D << " " << len << " " << dir;
          char what[160];
          std::snprintf(what, sizeof what, "depth %g shape %g:%g len %g dir %d", D, sh[0], sh[1], len, dir);
          worst.see(std::max(ec, eT), what);
        }
      }
  std::printf("[table] segment worst abs error %.3g (%s)\n", worst.err, worst.where);
}

TEST(IntegrateBenchmark, NanosecondsPerSegment) {
  // Printed, not asserted: timing on a shared machine is noisy.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u01(0, 1);
  const int n = 1 << 20;
  std::vector<double> A(n), B(n);
  double wf0, wb0, z0;
  tableSegmentWeights(1, 2, &wf0, &wb0, &z0);  // build the table outside the timing
  auto timeWeights = [&](const char* name) {
    for (int which = 0; which < 2; ++which) {
      double sink = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < n; ++i) {
        double wf, wb, z;
        if (which == 0)
          linearSegmentWeights(A[i], B[i], &wf, &wb, &z);
        else
          tableSegmentWeights(A[i], B[i], &wf, &wb, &z);
        sink += wf + wb + z;
      }
      const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
      std::printf("[bench] %s %-28s %6.1f ns  (sink %g)\n", which ? "tableSegmentWeights " : "linearSegmentWeights",
                  name, ns, sink);
    }
  };
  for (int i = 0; i < n; ++i) A[i] = B[i] = std::pow(10.0, -4 + 3 * u01(rng));
  timeWeights("equal, thin 1e-4..0.1");
  for (int i = 0; i < n; ++i) A[i] = std::pow(10.0, -4 + 3 * u01(rng)), B[i] = std::pow(10.0, -4 + 3 * u01(rng));
  timeWeights("unequal, thin 1e-4..0.1");
  for (int i = 0; i < n; ++i) A[i] = std::pow(10.0, -1 + 2 * u01(rng)), B[i] = std::pow(10.0, -1 + 2 * u01(rng));
  timeWeights("unequal, moderate 0.1..10");
  for (int i = 0; i < n; ++i) A[i] = std::pow(10.0, 1 + 5 * u01(rng)), B[i] = std::pow(10.0, 1 + 5 * u01(rng));
  timeWeights("unequal, thick 10..1e6");

  TransferFunction tf;
  for (int i = 0; i <= 16; ++i) tf.points.push_back({i / 16.0, u01(rng), u01(rng), u01(rng), 4 * u01(rng)});
  const TFTable t = mustBuild(tf);
  std::vector<double> S0(n), S1(n), L(n);
  for (int i = 0; i < n; ++i) {
    S0[i] = u01(rng);
    S1[i] = std::clamp(S0[i] + (u01(rng) - 0.5) * 0.1, 0.0, 1.0);
    L[i] = 0.05 * u01(rng);
  }
  auto timeIntegrator = [&](const char* name, void (*f)(const TFTable&, double, double, double, RayAccum&)) {
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      RayAccum acc;
      f(t, S0[i], S1[i], L[i], acc);
      sink += acc.r + acc.T;
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
    std::printf("[bench] %-16s 17-point TF, |ds| <= 0.05, depth <= 0.2: %6.1f ns/segment (sink %g)\n", name, ns, sink);
  };
  timeIntegrator("integrateExact", integrateExact);
  timeIntegrator("integratePaper", integratePaper);
  timeIntegrator("integrateTable", integrateTable);
}
