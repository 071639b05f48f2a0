// The stiff and extreme suite: optical depths from 1e-12 to 1e6 per segment,
// jumps of tau, degenerate transfer functions, tiny segments, slivers, needles,
// zero-volume cells, coincident faces, far and tiny and huge coordinates, and
// awkward cameras.
//
// For every case the exact integrator is held to the contract: 1e-4 per
// channel on the float image where the case has a closed form (uniform tau and
// colour: alpha = 1 - exp(-tau L), colour = c alpha), else at most 2/255 and on
// average at most 0.1/255 per channel against the brute-force reference. For
// all three integrators no NaN, Inf or negative value may reach rgbaFloat();
// the table integrator must stay within its stated bound of the exact one
// (2 kTableWeightError per channel, cpp/integrate/integrate.h); the paper
// integrator is only measured, and its error printed ("[ stiff    ]" lines,
// which bench/accuracy collects into docs/reports/error-vs-runtime.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "integrate/integrate.h"
#include "reference/reference.h"
#include "stiff/stiff_meshes.h"
#include "support/analytic.h"
#include "support/image_compare.h"
#include "support/meshes.h"
#include "support/sweep_render.h"

namespace {

using zsstiff::Grid;
using zsweep::Camera;
using zsweep::Integrator;
using zsweep::Projection;
using zsweep::RenderOptions;
using zsweep::TransferFunction;

constexpr double kExactBound = 1e-4;  // contract: exact integrator, per channel, float
constexpr int kMaxDiff = 2;           // contract tests: 8-bit, any pixel and channel
constexpr double kMeanDiff = 0.1;     // contract tests: 8-bit mean per channel
// The table integrator's stated bound against the exact one (a ray's colour
// within 2 kTableWeightError), plus float rounding of the two images.
const double kTableBound = 2 * zsweep::kTableWeightError + 2e-6;

// What one pixel must show: rgba, or for rays lying in a boundary face (the
// contract lets it count as inside or outside) anything from 0 to rgba.
struct Want {
  double rgba[4] = {0, 0, 0, 0};
  bool either = false;
};
using Oracle = std::function<Want(int, int)>;

Camera camera(const double eye[3], const double target[3], const double up[3], bool persp, double size) {
  Camera c;
  for (int k = 0; k < 3; ++k) {
    c.eye[k] = eye[k];
    c.target[k] = target[k];
    c.up[k] = up[k];
  }
  c.projection = persp ? Projection::Perspective : Projection::Orthographic;
  if (persp)
    c.fovy = size;
  else
    c.height = size;
  return c;
}

TransferFunction uniformTF(double tau, const double c[3]) {
  TransferFunction tf;
  // Breakpoints the rays cross: splitting must change nothing.
  for (double s : {-1.0, 0.2, 0.5, 0.5, 0.8, 2.0}) tf.points.push_back({s, c[0], c[1], c[2], tau});
  return tf;
}

// Colour and tau varying, with a step.
TransferFunction varyingTF(double scale) {
  TransferFunction tf;
  tf.points = {{0.0, 0.1, 0.2, 0.9, 0.3}, {0.3, 0.2, 0.9, 0.5, 1.2},  {0.5, 0.95, 0.9, 0.2, 0.6},
               {0.5, 0.9, 0.4, 0.1, 2.0}, {0.75, 0.8, 0.1, 0.3, 0.9}, {1.0, 1.0, 1.0, 1.0, 1.6}};
  tf.scale = scale;
  return tf;
}

// Uniform tau and colour in a box: closed form along each pixel's ray
// (zsref::pixelRay is the contract's ray). Rays lying in a boundary plane of
// the box may count the face either way.
Oracle boxOracle(const Camera& cam, int W, int H, const double lo[3], const double hi[3], double tau,
                 const double c[3]) {
  return [=](int i, int j) {
    double o[3], d[3], t0, t1;
    zsref::pixelRay(cam, W, H, i, j, o, d);
    Want w;
    double L = zstest::clipBox(o, d, lo, hi, 0, &t0, &t1) ? t1 - t0 : 0.0;
    for (int k = 0; k < 3; ++k)
      if (d[k] == 0 && (o[k] == lo[k] || o[k] == hi[k])) w.either = true;
    double a = -std::expm1(-tau * L);
    for (int k = 0; k < 3; ++k) w.rgba[k] = c[k] * a;
    w.rgba[3] = a;
    return w;
  };
}

struct Err {
  double max = 0, mean = 0;  // float, worst channel (mean per channel, worst)
  double off = 0;            // share of pixels with an 8-bit channel more than 1 level off
  int worst_i = -1, worst_j = -1;
};

Err floatError(const std::vector<float>& img, int W, int H, const Oracle& want) {
  Err e;
  double sum[4] = {0, 0, 0, 0};
  int off = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const Want w = want(i, j);
      const float* p = &img[4 * (static_cast<size_t>(j) * W + i)];
      bool pixel_off = false;
      for (int c = 0; c < 4; ++c) {
        const double v = std::min(1.0, std::max(0.0, static_cast<double>(p[c])));
        double d = w.either ? std::max({0.0, v - w.rgba[c], -v}) : std::fabs(v - w.rgba[c]);
        if (std::isnan(p[c])) d = 1;
        sum[c] += d;
        if (d > e.max) {
          e.max = d;
          e.worst_i = i;
          e.worst_j = j;
        }
        if (!w.either && std::abs(std::floor(255 * v + 0.5) - std::floor(255 * w.rgba[c] + 0.5)) > 1) pixel_off = true;
      }
      off += pixel_off;
    }
  for (double s : sum) e.mean = std::max(e.mean, s / (W * H));
  e.off = static_cast<double>(off) / (W * H);
  return e;
}

// No NaN, Inf or negative value in the float framebuffer.
void expectClean(const std::string& name, const char* integrator, const std::vector<float>& img) {
  size_t bad = 0, first = 0;
  for (size_t i = 0; i < img.size(); ++i)
    if (!std::isfinite(img[i]) || img[i] < 0) {
      if (bad++ == 0) first = i;
    }
  EXPECT_EQ(bad, 0u) << name << " (" << integrator << "): " << bad << " NaN/Inf/negative values, first at pixel "
                     << first / 4 << " channel " << first % 4 << " = " << img[first];
}

struct Case {
  std::string name;
  const zstest::Mesh* mesh;
  TransferFunction tf;
  Camera cam;
  int W = 40, H = 40;
  int initial_k = 16;
  double background[3] = {0, 0, 0};
  int min_lit = 0;  // pixels with alpha > 0.01 in the oracle: the case must show something
};

zstest::Rendered render(const Case& c, Integrator integrator) {
  RenderOptions opt;
  opt.width = c.W;
  opt.height = c.H;
  opt.integrator = integrator;
  opt.initial_k = c.initial_k;
  for (int k = 0; k < 3; ++k) opt.background[k] = c.background[k];
  return zstest::renderSweep(*c.mesh, c.tf, c.cam, opt);
}

// Renders with the three integrators and checks them against `want`: the
// exact one within float_bound (analytic) or the 8-bit contract bounds against
// `ref8` when given.
void runCase(const Case& c, const Oracle& want, double float_bound, const std::vector<uint8_t>* ref8 = nullptr,
             const char* why = nullptr) {
  zstest::Rendered ex = render(c, Integrator::Exact);
  zstest::Rendered pa = render(c, Integrator::Paper);
  zstest::Rendered ta = render(c, Integrator::PreintegratedTable);
  ASSERT_TRUE(ex.ok()) << c.name << ": " << ex.error;
  ASSERT_TRUE(pa.ok()) << c.name << ": " << pa.error;
  ASSERT_TRUE(ta.ok()) << c.name << ": " << ta.error;
  expectClean(c.name, "exact", ex.rgba);
  expectClean(c.name, "paper", pa.rgba);
  expectClean(c.name, "table", ta.rgba);

  int lit = 0;
  for (int j = 0; j < c.H; ++j)
    for (int i = 0; i < c.W; ++i) lit += want(i, j).rgba[3] > 0.01;
  EXPECT_GE(lit, c.min_lit) << c.name << ": too little in view for the case to mean anything";

  const Err e = floatError(ex.rgba, c.W, c.H, want);
  const Err p = floatError(pa.rgba, c.W, c.H, want);
  const double table_vs_exact = zstest::maxAbsDiff(ta.rgba.data(), ex.rgba.data(), c.W, c.H);
  std::string exact_note;
  char buf[160];
  if (ref8) {
    zstest::ChannelStats s = zstest::compareRGBA8(ex.rgba8.data(), ref8->data(), c.W, c.H);
    std::snprintf(buf, sizeof buf, "8-bit max %d/255 mean %.3f/255 (bound %d, %.1f), float max %.2e", s.maxAll(),
                  s.meanMax(), kMaxDiff, kMeanDiff, e.max);
    exact_note = buf;
    for (int ch = 0; ch < 4; ++ch) {
      EXPECT_LE(s.max_diff[ch], kMaxDiff) << c.name << " channel " << ch << " worst pixel " << s.worst_pixel[ch] % c.W
                                          << "," << s.worst_pixel[ch] / c.W;
      EXPECT_LE(s.mean_diff[ch], kMeanDiff) << c.name << " channel " << ch;
    }
  } else {
    std::snprintf(buf, sizeof buf, "float max %.2e (bound %.0e)", e.max, float_bound);
    exact_note = buf;
    EXPECT_LE(e.max, float_bound) << c.name << ": exact integrator, worst pixel " << e.worst_i << "," << e.worst_j
                                  << (why ? std::string(" (") + why + ")" : std::string());
  }
  EXPECT_LE(table_vs_exact, kTableBound) << c.name << ": table integrator beyond its stated bound";
  std::printf(
      "[ stiff    ] %-38s %3dx%-3d | exact: %s | table-exact %.2e (bound %.1e) | paper: max %.2f/255, "
      "mean %.3f/255, %.2f%% >1 level\n",
      c.name.c_str(), c.W, c.H, exact_note.c_str(), table_vs_exact, kTableBound, 255 * p.max, 255 * p.mean,
      100 * p.off);
}

// Against the brute-force reference (8-bit contract bounds).
void runVsReference(const Case& c) {
  zsref::Reference ref;
  std::string err;
  ASSERT_TRUE(ref.setMesh(c.mesh->input(), &err)) << c.name << ": " << err;
  RenderOptions opt;
  opt.width = c.W;
  opt.height = c.H;
  for (int k = 0; k < 3; ++k) opt.background[k] = c.background[k];
  const zsref::Image img = ref.render(c.tf, c.cam, opt);
  const std::vector<float>& rf = img.rgba;
  const int W = c.W;
  Oracle want = [&rf, W](int i, int j) {
    Want w;
    for (int k = 0; k < 4; ++k) w.rgba[k] = rf[4 * (static_cast<size_t>(j) * W + i) + k];
    return w;
  };
  runCase(c, want, 0, &img.rgba8);
}

const double kUpY[3] = {0, 1, 0};
const double kUpZ[3] = {0, 0, 1};
const double kWarm[3] = {0.9, 0.55, 0.2};

Grid cube(int n, double size = -1) {
  if (size < 0) size = n;
  return {zsstiff::range(0, size, n), zsstiff::range(0, size, n), zsstiff::range(0, size, n)};
}

void setField(zstest::Mesh& m, double lo, double hi, double size) {
  m.setScalars([=](double x, double y, double z) {
    double u = (x + 0.6 * y + 0.3 * z) / (1.9 * size);
    return lo + (hi - lo) * u;
  });
}

// ---------------------------------------------------------------- optical depth
TEST(Stiff, OpticalDepthPerSegmentFrom1e12To1e6) {
  // Unit cells, segments up to ~1.7 long: tau from 1e-12 to 1e6 per unit.
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  setField(m, 0, 1, 4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  const double eye[3] = {10, -6.3, 7.1}, tgt[3] = {2, 2, 2};
  for (double tau : {1e-12, 1e-9, 1e-6, 1e-4, 1e-2, 1.0, 10.0, 1e2, 1e3, 1e4, 1e6}) {
    char b[16];
    std::snprintf(b, sizeof b, "%.0e", tau);
    Case c{std::string("optical depth: uniform tau ") + b, &m, uniformTF(tau, kWarm),
           camera(eye, tgt, kUpZ, false, 7.5)};
    c.min_lit = tau >= 1e-2 ? 400 : 0;
    runCase(c, boxOracle(c.cam, c.W, c.H, lo, hi, tau, kWarm), kExactBound);
  }
  // Varying colour and tau (and a step), scaled from 1e-12 to 1e6: against the reference.
  for (double scale : {1e-12, 1e-6, 1e-2, 1.0, 1e2, 1e4, 1e6}) {
    char b[16];
    std::snprintf(b, sizeof b, "%.0e", scale);
    Case c{std::string("optical depth: varying TF, scale ") + b, &m, varyingTF(scale),
           camera(eye, tgt, kUpZ, false, 7.5)};
    c.min_lit = scale >= 1e-2 ? 400 : 0;
    runVsReference(c);
  }
}

TEST(Stiff, TauJumpsBy1e8AcrossOneTransferFunctionPoint) {
  // Scalar linear in x; rays nearly along x cross s = 0.5 inside a cell, where
  // tau jumps from 1e-3 to 1e5 (a step, and a ramp 1e-7 wide). Colour constant
  // on each side: closed form A (1 - e^-t1 L1) + e^-t1 L1 B (1 - e^-t2 L2).
  const Grid g{zsstiff::range(0, 6, 6), zsstiff::range(0, 2, 2), zsstiff::range(0, 2, 2)};
  zstest::Mesh m = zsstiff::gridTets(g);
  const double x_jump = 3.37;  // s = 0.5 here: inside cell 3
  m.setScalars([=](double x, double, double) { return 0.5 + (x - x_jump) / 6; });
  const double A[3] = {0.2, 0.4, 0.9}, B[3] = {0.95, 0.6, 0.1};
  const double t1 = 1e-3, t2 = 1e5;
  const double eye[3] = {-5, 0.93, 1.21}, tgt[3] = {3, 1.07, 0.88};
  const Camera cam = camera(eye, tgt, kUpZ, false, 2.6);
  const double lo[3] = {0, 0, 0}, hi[3] = {6, 2, 2}, hi1[3] = {x_jump, 2, 2};
  for (double width : {0.0, 1e-7}) {
    TransferFunction tf;
    tf.points = {{-1, A[0], A[1], A[2], t1},
                 {0.5, A[0], A[1], A[2], t1},
                 {0.5 + width, B[0], B[1], B[2], t2},
                 {2, B[0], B[1], B[2], t2}};
    Case c{width == 0 ? "tau x1e8 step at one TF point" : "tau x1e8 over a 1e-7 ramp", &m, tf, cam};
    c.min_lit = 400;
    Oracle want = [&](int i, int j) {
      double o[3], d[3], a0, a1, b0, b1;
      zsref::pixelRay(cam, c.W, c.H, i, j, o, d);
      Want w;
      const double L = zstest::clipBox(o, d, lo, hi, 0, &a0, &a1) ? a1 - a0 : 0;
      const double L1 = zstest::clipBox(o, d, lo, hi1, 0, &b0, &b1) ? b1 - b0 : 0;
      const double T1 = std::exp(-t1 * L1);
      for (int k = 0; k < 3; ++k) w.rgba[k] = A[k] * -std::expm1(-t1 * L1) + T1 * B[k] * -std::expm1(-t2 * (L - L1));
      w.rgba[3] = -std::expm1(-(t1 * L1 + t2 * (L - L1)));
      return w;
    };
    if (width == 0)
      runCase(c, want, kExactBound);
    else
      runVsReference(c);  // the ramp has no simple closed form; the reference integrates it
  }
}

TEST(Stiff, TauZeroEverywhere) {
  zstest::Mesh m = zsstiff::gridTets(cube(3));
  setField(m, 0, 1, 3);
  TransferFunction tf;
  tf.points = {{0, 1, 0, 0, 0}, {0.5, 0, 1, 0, 0}, {0.5, 1, 1, 1, 0}, {1, 0, 0, 1, 0}};
  const double eye[3] = {7, -4, 5}, tgt[3] = {1.5, 1.5, 1.5};
  for (bool bg : {false, true}) {
    Case c{bg ? "tau 0 everywhere, background" : "tau 0 everywhere", &m, tf, camera(eye, tgt, kUpZ, true, 50)};
    if (bg) {
      c.background[0] = 0.25;
      c.background[1] = 0.5;
      c.background[2] = 0.75;
    }
    const double b0 = c.background[0], b1 = c.background[1], b2 = c.background[2];
    // Nothing absorbs or emits: exactly the background, alpha 0 (float rounding only).
    runCase(
        c,
        [=](int, int) {
          Want w;
          w.rgba[0] = b0;
          w.rgba[1] = b1;
          w.rgba[2] = b2;
          return w;
        },
        1e-7);
  }
}

TEST(Stiff, ScalarConstantAcrossCells) {
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  const double eye[3] = {-5, 9, 6.5}, tgt[3] = {2, 2, 2};
  const Camera cam = camera(eye, tgt, kUpZ, true, 44);
  // On a step point (the later point holds), between points, and beyond both ends.
  TransferFunction tf;
  tf.points = {
      {0.2, 0.1, 0.2, 0.9, 0.1}, {0.5, 0.9, 0.8, 0.1, 0.4}, {0.5, 0.3, 0.9, 0.3, 0.8}, {0.9, 1, 0.2, 0.2, 1.5}};
  struct Q {
    double s;
    const char* what;
  };
  for (Q q : {Q{0.5, "on a step point"}, Q{0.35, "between points"}, Q{-3, "below the first point"},
              Q{7, "above the last point"}}) {
    m.setScalars([=](double, double, double) { return q.s; });
    double v[4];
    zsref::evalTransferFunction(tf, q.s, v);
    Case c{std::string("scalar constant, ") + q.what, &m, tf, cam};
    c.min_lit = 400;
    runCase(c, boxOracle(cam, c.W, c.H, lo, hi, v[3], v), kExactBound);
  }
}

TEST(Stiff, TransferFunctionWithASinglePoint) {
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  setField(m, -2, 5, 4);  // the one point holds everywhere, below and above it
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  TransferFunction tf;
  tf.points = {{0.5, 0.3, 0.8, 0.6, 0.45}};
  const double c3[3] = {0.3, 0.8, 0.6};
  const double eye[3] = {8, 7, -5}, tgt[3] = {2, 2, 2};
  Case c{"TF with a single point", &m, tf, camera(eye, tgt, kUpY, false, 7)};
  c.min_lit = 400;
  runCase(c, boxOracle(c.cam, c.W, c.H, lo, hi, 0.45, c3), kExactBound);
}

// ---------------------------------------------------------------- geometry
TEST(Stiff, SegmentsDownTo1e9OfTheMeshSize) {
  // Layers 4e-6, 4e-9 and 4e-12 thick in z and 4e-9 in x, in a mesh 4 across.
  Grid g{{0, 1, 1 + 4e-9, 2, 3, 4}, zsstiff::range(0, 4, 4), {0, 1, 1 + 4e-6, 2, 2 + 4e-9, 3, 3 + 4e-12, 4}};
  zstest::Mesh m = zsstiff::gridTets(g);
  setField(m, 0, 1, 4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  const double eye[3] = {9.1, -6.2, 5.3}, tgt[3] = {2, 2, 2};
  Case u{"thin layers (1e-9 of the size), uniform", &m, uniformTF(0.6, kWarm), camera(eye, tgt, kUpZ, false, 7.5)};
  u.min_lit = 400;
  runCase(u, boxOracle(u.cam, u.W, u.H, lo, hi, 0.6, kWarm), kExactBound);
  Case v{"thin layers (1e-9 of the size), varying", &m, varyingTF(0.8), camera(eye, tgt, kUpZ, true, 50)};
  v.min_lit = 300;
  runVsReference(v);
  // Seen exactly edge-on-ish: rays nearly parallel to the thin layers.
  const double eye2[3] = {14, 1.3, 2.0000001}, tgt2[3] = {2, 2.1, 2};
  Case w{"thin layers seen nearly edge-on", &m, uniformTF(0.6, kWarm), camera(eye2, tgt2, kUpZ, false, 6)};
  w.min_lit = 400;
  runCase(w, boxOracle(w.cam, w.W, w.H, lo, hi, 0.6, kWarm), kExactBound);
}

TEST(Stiff, SliversAndNeedles) {
  // Slivers: one layer of cells 1e-6 thick (flat tets), seen at an angle.
  {
    Grid g{zsstiff::range(0, 4, 4), zsstiff::range(0, 4, 4), {0, 1e-6}};
    zstest::Mesh m = zsstiff::gridTets(g);
    setField(m, 0, 1, 4);
    const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 1e-6};
    const double eye[3] = {6, -5, 4}, tgt[3] = {2, 2, 0};
    // tau 1e5 per unit: optical depth ~0.2 through a 1e-6 sliver.
    Case c{"slivers 1e-6 thick", &m, uniformTF(1.5e5, kWarm), camera(eye, tgt, kUpZ, false, 6.5)};
    c.min_lit = 200;
    runCase(c, boxOracle(c.cam, c.W, c.H, lo, hi, 1.5e5, kWarm), kExactBound);
  }
  // Needles: cells 4 long and 1e-3 wide, seen along and across their axis.
  {
    Grid g{zsstiff::range(0, 4, 2), {0, 1e-3, 2e-3}, {0, 1e-3, 2e-3}};
    zstest::Mesh m = zsstiff::gridTets(g);
    const double lo[3] = {0, 0, 0}, hi[3] = {4, 2e-3, 2e-3};
    const double eye[3] = {-3, 1.1e-3, 0.9e-3}, tgt[3] = {2, 1.0e-3, 1.0e-3};
    Case c{"needles seen along their axis", &m, uniformTF(0.5, kWarm), camera(eye, tgt, kUpZ, false, 2.5e-3)};
    c.min_lit = 400;
    runCase(c, boxOracle(c.cam, c.W, c.H, lo, hi, 0.5, kWarm), kExactBound);
    // H odd: the middle row's rays (v = 0) pass through the target, on the needles' axis.
    const double eye2[3] = {2, -3, 1e-3}, tgt2[3] = {2, 1e-3, 1e-3};
    Case d{"needles seen across", &m, uniformTF(500, kWarm), camera(eye2, tgt2, kUpZ, false, 1.0)};
    d.H = 9;
    d.min_lit = 20;
    runCase(d, boxOracle(d.cam, d.W, d.H, lo, hi, 500, kWarm), kExactBound);
  }
  // The paper's pathological case for K: with K = 4 the threshold must double.
  {
    zstest::Mesh m = zsstiff::needles(48);
    for (size_t v = 0; v < m.numPoints(); ++v) m.scalars[v] = static_cast<float>(v % 4) / 3;
    const double eye[3] = {0, 0, -10}, tgt[3] = {0, 0, 0};
    TransferFunction tf = varyingTF(0.15);
    Case c{"needles forcing K to double (K0 = 4)", &m, tf, camera(eye, tgt, kUpY, false, 1.2)};
    c.W = c.H = 24;
    c.initial_k = 4;
    c.min_lit = 100;
    runVsReference(c);
    zsweep::Renderer r;
    ASSERT_TRUE(r.setMesh(m.input()).ok());
    ASSERT_TRUE(r.setTransferFunction(tf).ok());
    ASSERT_TRUE(r.setCamera(c.cam).ok());
    RenderOptions o;
    o.width = o.height = 24;
    o.initial_k = 4;
    ASSERT_TRUE(r.setOptions(o).ok());
    ASSERT_TRUE(r.render().ok());
    EXPECT_GT(r.stats().threshold_doublings, 0u) << "the needles no longer force K to grow: the case tests nothing";
  }
}

TEST(Stiff, ZeroVolumeCells) {
  // The plane z = 2 twice (distinct ids, same coordinates): a layer of cells of
  // zero volume inside the mesh, and at the mesh's boundary x = 0 a collapsed
  // layer like the Blunt Fin's plate edge.
  Grid g{{0, 0, 1, 2, 3}, zsstiff::range(0, 3, 3), {0, 1, 2, 2, 3}};
  zstest::Mesh m = zsstiff::gridTets(g);
  setField(m, 0, 1, 3);
  zsweep::Renderer r;
  zsweep::LoadReport rep;
  ASSERT_TRUE(r.setMesh(m.input(), &rep).ok());
  EXPECT_GT(rep.zero_volume_cells, 0u);
  const double lo[3] = {0, 0, 0}, hi[3] = {3, 3, 3};
  const double eye[3] = {7.3, -5.1, 6.2}, tgt[3] = {1.5, 1.5, 1.5};
  Case u{"zero-volume cells, uniform", &m, uniformTF(0.5, kWarm), camera(eye, tgt, kUpZ, false, 5.6)};
  u.min_lit = 400;
  runCase(u, boxOracle(u.cam, u.W, u.H, lo, hi, 0.5, kWarm), kExactBound);
  Case v{"zero-volume cells, varying", &m, varyingTF(0.9), camera(eye, tgt, kUpZ, true, 40)};
  v.min_lit = 400;
  runVsReference(v);
}

TEST(Stiff, CoincidentBoundaryFacesInsideTheVolume) {
  // A seam as in the LOx post: the points of the plane x = 2 duplicated, cells
  // on either side using their own copy, so boundary triangles coincide in
  // pairs inside the volume. It must not show.
  for (bool hexes : {false, true}) {
    Grid g = cube(4);
    g.seam = 2;
    zstest::Mesh m = hexes ? zsstiff::gridHexes(g) : zsstiff::gridTets(g);
    setField(m, 0, 1, 4);
    zsweep::Renderer r;
    zsweep::LoadReport rep;
    ASSERT_TRUE(r.setMesh(m.input(), &rep).ok());
    const size_t outer = 6 * 16 * 2;  // the box's boundary triangles
    EXPECT_EQ(rep.boundary_triangles, outer + 2 * 16 * 2) << "the seam's coincident pairs";
    const std::string kind = hexes ? " (hexes)" : " (tets)";
    const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
    const double eye[3] = {9.3, -5.7, 6.1}, tgt[3] = {2, 2, 2};
    Case u{"seam of coincident faces, uniform" + kind, &m, uniformTF(0.45, kWarm), camera(eye, tgt, kUpZ, false, 7.4)};
    u.min_lit = 400;
    runCase(u, boxOracle(u.cam, u.W, u.H, lo, hi, 0.45, kWarm), kExactBound);
    // Straight through the seam, and grazing it (1e-3 rad from its plane).
    const double eye2[3] = {-6, 2.13, 1.91}, tgt2[3] = {2, 2.13, 1.91};
    Case s{"seam crossed head-on" + kind, &m, uniformTF(0.45, kWarm), camera(eye2, tgt2, kUpZ, true, 40)};
    s.min_lit = 400;
    runCase(s, boxOracle(s.cam, s.W, s.H, lo, hi, 0.45, kWarm), kExactBound);
    const double eye3[3] = {2.0031, -6, 2.2}, tgt3[3] = {1.9951, 2, 1.9};
    Case gz{"seam grazed at 1e-3 rad" + kind, &m, varyingTF(0.5), camera(eye3, tgt3, kUpZ, false, 4.6)};
    gz.min_lit = 400;
    runVsReference(gz);
  }
}

// ---------------------------------------------------------------- coordinates
TEST(Stiff, FarFromTheOrigin) {
  for (double off : {1e6, 1e7}) {
    zstest::Mesh m = zsstiff::gridTets(cube(4));
    setField(m, 0, 1, 4);
    m.translate(off, off, off);
    const double lo[3] = {off, off, off}, hi[3] = {off + 4, off + 4, off + 4};
    const double eye[3] = {off + 10, off - 6.3, off + 7.1}, tgt[3] = {off + 2, off + 2, off + 2};
    char b[16];
    std::snprintf(b, sizeof b, "%.0e", off);
    for (bool persp : {false, true}) {
      const Camera cam = camera(eye, tgt, kUpZ, persp, persp ? 40 : 7.5);
      Case u{std::string("offset ") + b + (persp ? " persp" : " ortho") + ", uniform", &m, uniformTF(0.5, kWarm), cam};
      u.min_lit = 400;
      runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.5, kWarm), kExactBound);
      Case v{std::string("offset ") + b + (persp ? " persp" : " ortho") + ", varying", &m, varyingTF(0.8), cam};
      v.min_lit = 400;
      runVsReference(v);
    }
  }
}

TEST(Stiff, MeshesTinyAndHuge) {
  for (double size : {4e-6, 4e6}) {
    zstest::Mesh m = zsstiff::gridTets(cube(4, size));
    setField(m, 0, 1, size);
    const double lo[3] = {0, 0, 0}, hi[3] = {size, size, size};
    const double k = size / 4;
    const double eye[3] = {10 * k, -6.3 * k, 7.1 * k}, tgt[3] = {2 * k, 2 * k, 2 * k};
    char b[16];
    std::snprintf(b, sizeof b, "%.0e", size);
    const double tau = 0.5 / k;  // optical depth of a unit-cube cell stays 0.5
    for (bool persp : {false, true}) {
      const Camera cam = camera(eye, tgt, kUpZ, persp, persp ? 40 : 7.5 * k);
      Case u{std::string("mesh ") + b + " across" + (persp ? " persp" : " ortho") + ", uniform", &m,
             uniformTF(tau, kWarm), cam};
      u.min_lit = 400;
      runCase(u, boxOracle(cam, u.W, u.H, lo, hi, tau, kWarm), kExactBound);
      Case v{std::string("mesh ") + b + " across" + (persp ? " persp" : " ortho") + ", varying", &m, varyingTF(0.8 / k),
             cam};
      v.min_lit = 400;
      runVsReference(v);
    }
  }
}

// ---------------------------------------------------------------- cameras
TEST(Stiff, CameraInsideTheMesh) {
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  setField(m, 0, 1, 4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  const double eye[3] = {1.37, 2.21, 1.63}, tgt[3] = {3.9, 3.1, 2.4};
  for (bool persp : {false, true}) {
    const Camera cam = camera(eye, tgt, kUpZ, persp, persp ? 90 : 2.5);
    Case u{std::string("eye inside, ") + (persp ? "persp 90" : "ortho") + ", uniform", &m, uniformTF(0.7, kWarm), cam};
    u.min_lit = 400;
    runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.7, kWarm), kExactBound);
    Case v{std::string("eye inside, ") + (persp ? "persp 90" : "ortho") + ", varying", &m, varyingTF(1.0), cam};
    v.min_lit = 400;
    runVsReference(v);
  }
  // The eye exactly on a grid vertex and on an interior face inside the mesh.
  const double on_vertex[3] = {2, 2, 2}, on_face[3] = {1.5, 2, 1.25};
  for (const double* e : {on_vertex, on_face}) {
    const Camera cam = camera(e, tgt, kUpZ, true, 80);
    const std::string where = e == on_vertex ? "eye on an inner vertex" : "eye on an inner face";
    Case u{where + ", uniform", &m, uniformTF(0.7, kWarm), cam};
    u.min_lit = 400;
    runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.7, kWarm), kExactBound);
    Case v{where + ", varying", &m, varyingTF(1.0), cam};
    v.min_lit = 400;
    runVsReference(v);
  }
}

TEST(Stiff, CameraJustOutsideAFace) {
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  setField(m, 0, 1, 4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  // 1e-9 of the mesh size above the top face, looking in (and down at an angle).
  for (double gap : {4e-9, 4e-6}) {
    const double eye[3] = {1.7, 2.3, 4 + gap}, tgt[3] = {2.1, 1.8, 0};
    const Camera cam = camera(eye, tgt, kUpY, true, 100);
    char b[16];
    std::snprintf(b, sizeof b, "%.0e", gap);
    Case u{std::string("eye ") + b + " outside a face, uniform", &m, uniformTF(0.7, kWarm), cam};
    u.min_lit = 400;
    runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.7, kWarm), kExactBound);
    Case v{std::string("eye ") + b + " outside a face, varying", &m, varyingTF(1.0), cam};
    v.min_lit = 400;
    runVsReference(v);
  }
}

TEST(Stiff, FacesSeenEdgeOn) {
  // Orthographic, the view direction in the planes y = const: the image row
  // through the eye (H odd, v = 0 exactly) lies in the interior faces of the
  // plane y = 2, which must count once; the others cross the grid obliquely.
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  setField(m, 0, 1, 4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  const double eye[3] = {8.5, 2, 7.25}, tgt[3] = {2, 2, 2};
  const Camera cam = camera(eye, tgt, kUpY, false, 6.5);
  Case u{"faces edge-on (rays in interior faces)", &m, uniformTF(0.6, kWarm), cam};
  u.W = 41;
  u.H = 41;
  u.min_lit = 400;
  double o[3], d[3];
  zsref::pixelRay(cam, u.W, u.H, 20, 20, o, d);
  ASSERT_EQ(o[1], 2.0);
  ASSERT_EQ(d[1], 0.0);
  runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.6, kWarm), kExactBound);
  Case v{"faces edge-on, varying", &m, varyingTF(0.9), cam};
  v.W = 41;
  v.H = 41;
  v.min_lit = 400;
  runVsReference(v);
}

TEST(Stiff, VerticesExactlyOnPixelCentres) {
  // Looking down z with 1/4-unit pixels whose centres sit on the 1/4 grid: every
  // grid vertex is a pixel centre and rays run along the grid's edges and faces,
  // at the origin and 1e6 away (the dyadic coordinates stay exact there).
  for (double off : {0.0, 1e6}) {
    zstest::Mesh m = zsstiff::gridTets(cube(4));
    setField(m, 0, 1, 4);
    m.translate(off, off, off);
    const double lo[3] = {off, off, off}, hi[3] = {off + 4, off + 4, off + 4};
    const double eye[3] = {off + 1.875, off + 2.125, off + 12}, tgt[3] = {off + 1.875, off + 2.125, off};
    const Camera cam = camera(eye, tgt, kUpY, false, 8);
    Case u{std::string("vertices on pixel centres") + (off ? ", offset 1e6" : ""), &m, uniformTF(0.3, kWarm), cam};
    u.W = u.H = 32;
    u.min_lit = 200;
    double o[3], d[3];
    zsref::pixelRay(cam, u.W, u.H, 8, 8, o, d);
    ASSERT_EQ(o[0], off + 0.0);
    ASSERT_EQ(o[1], off + 4.0);
    runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.3, kWarm), kExactBound);
  }
}

TEST(Stiff, PerspectiveWideAndNarrow) {
  zstest::Mesh m = zsstiff::gridTets(cube(4));
  setField(m, 0, 1, 4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  // 150 degrees from close by; 0.01 degrees from ~26,000 units away.
  struct V {
    double fov, dist;
    const char* name;
  };
  for (V v : {V{150, 3.2, "perspective 150 deg"}, V{0.01, 26000, "perspective 0.01 deg"}}) {
    const double dir[3] = {0.62, -0.47, 0.63};
    const double eye[3] = {2 + v.dist * dir[0], 2 + v.dist * dir[1], 2 + v.dist * dir[2]}, tgt[3] = {2, 2, 2};
    const Camera cam = camera(eye, tgt, kUpZ, true, v.fov);
    Case u{std::string(v.name) + ", uniform", &m, uniformTF(0.6, kWarm), cam};
    u.min_lit = v.fov > 100 ? 100 : 400;
    runCase(u, boxOracle(cam, u.W, u.H, lo, hi, 0.6, kWarm), kExactBound);
    Case w{std::string(v.name) + ", varying", &m, varyingTF(0.9), cam};
    w.min_lit = u.min_lit;
    runVsReference(w);
  }
}

}  // namespace
