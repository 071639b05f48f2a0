// TFTable: validation, evaluation at steps and beyond the ends, maxTau.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "integrate/integrate.h"

using namespace zsweep;

namespace {

Status buildPoints(std::vector<TFPoint> pts, double scale = 1.0) {
  TransferFunction tf;
  tf.points = std::move(pts);
  tf.scale = scale;
  TFTable t;
  return TFTable::build(tf, &t);
}

void expectRejected(const Status& st, const char* needle) {
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.code, StatusCode::InvalidTransferFunction);
  EXPECT_NE(st.message.find(needle), std::string::npos) << "message: " << st.message;
}

}  // namespace

TEST(TransferFunctionTable, RejectsInvalid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectRejected(buildPoints({}), "no points");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}, {1, 0, 0, 0, 1}, {0.5, 0, 0, 0, 1}}), "point 2: s is less");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}, {nan, 0, 0, 0, 1}}), "point 1: s is not finite");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}, {1, 0, 0, 0, nan}}), "point 1: tau is not finite");
  expectRejected(buildPoints({{0, nan, 0, 0, 1}}), "point 0: r is not in [0, 1]");
  expectRejected(buildPoints({{0, 0, 0, 0, inf}}), "point 0: tau is not finite");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}, {1, 0, 0, 0, -1e-300}}), "point 1: tau is negative");
  expectRejected(buildPoints({{0, 1.0000001, 0, 0, 1}}), "point 0: r is not in [0, 1]");
  expectRejected(buildPoints({{0, 0, -0.1, 0, 1}}), "point 0: g is not in [0, 1]");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}, {2, 0, 0, 2, 1}}), "point 1: b is not in [0, 1]");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}}, -1), "scale");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}}, nan), "scale");
  expectRejected(buildPoints({{0, 0, 0, 0, 1}}, inf), "scale");
  expectRejected(buildPoints({{0, 0, 0, 0, 1e300}}, 1e300), "point 0: tau * scale overflows");
  EXPECT_TRUE(buildPoints({{0, 0, 0, 0, 0}, {0, 1, 1, 1, 0}, {1, 1, 1, 1, 1e300}}, 0).ok());
}

TEST(TransferFunctionTable, EvalLinearStepsAndEnds) {
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 1}, {0.5, 1, 0, 0, 3}, {0.5, 0, 1, 0, 10}, {1, 0, 0, 1, 20}};
  tf.scale = 2;
  TFTable t;
  ASSERT_TRUE(TFTable::build(tf, &t).ok());
  double v[4];
  t.eval(-5, v);  // constant before the first point
  EXPECT_EQ(v[3], 2.0);
  t.eval(0.25, v);  // halfway along the first piece
  EXPECT_DOUBLE_EQ(v[0], 0.5);
  EXPECT_DOUBLE_EQ(v[3], 4.0);
  t.eval(0.5, v);  // at the step the later point holds
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], 1.0);
  EXPECT_EQ(v[3], 20.0);
  t.eval(std::nextafter(0.5, 0.0), v);  // just below: the piece ending at the first point
  EXPECT_NEAR(v[0], 1.0, 1e-15);
  EXPECT_NEAR(v[3], 6.0, 1e-14);
  t.eval(0.75, v);
  EXPECT_DOUBLE_EQ(v[1], 0.5);
  EXPECT_DOUBLE_EQ(v[2], 0.5);
  EXPECT_DOUBLE_EQ(v[3], 30.0);
  t.eval(7, v);  // constant beyond the last point
  EXPECT_EQ(v[2], 1.0);
  EXPECT_EQ(v[3], 40.0);
  // A step at the first s: below it the first point, at it the later one.
  TransferFunction first;
  first.points = {{0, 1, 0, 0, 1}, {0, 0, 1, 0, 2}, {1, 0, 0, 1, 3}};
  ASSERT_TRUE(TFTable::build(first, &t).ok());
  t.eval(-1, v);
  EXPECT_EQ(v[0], 1.0);
  t.eval(0, v);
  EXPECT_EQ(v[1], 1.0);
  EXPECT_EQ(v[3], 2.0);
}

TEST(TransferFunctionTable, MaxTauNeverUnderestimates) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u01(0, 1);
  TransferFunction tf;
  double s = 0;
  for (int i = 0; i < 60; ++i) {
    if (i % 9 != 4) s += u01(rng);
    tf.points.push_back({s, 0, 0, 0, u01(rng) < 0.3 ? 0.0 : u01(rng)});
  }
  TFTable t;
  ASSERT_TRUE(TFTable::build(tf, &t).ok());
  for (int k = 0; k < 2000; ++k) {
    const double lo = u01(rng) * (s + 2) - 1, hi = lo + u01(rng) * u01(rng) * 5;
    double brute = 0, v[4];
    for (int j = 0; j <= 400; ++j) {
      t.eval(lo + (hi - lo) * j / 400, v);
      brute = std::max(brute, v[3]);
    }
    const double m = t.maxTau(lo, hi);
    EXPECT_GE(m, brute) << lo << " " << hi;
    EXPECT_EQ(m, t.maxTau(hi, lo));
  }
  // Exact values: zero region is invisible, a peak inside is found.
  TransferFunction z;
  z.points = {{0, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, {2, 0, 0, 0, 5}, {3, 0, 0, 0, 0}};
  ASSERT_TRUE(TFTable::build(z, &t).ok());
  EXPECT_EQ(t.maxTau(-3, 1), 0.0);
  EXPECT_EQ(t.maxTau(0.2, 0.7), 0.0);
  EXPECT_GE(t.maxTau(1.5, 2.5), 5.0);
  EXPECT_NEAR(t.maxTau(1.5, 2.5), 5.0, 1e-13);
  EXPECT_NEAR(t.maxTau(1.2, 1.6), 3.0, 1e-13);
  EXPECT_EQ(t.maxTau(4, 9), 0.0);
}
