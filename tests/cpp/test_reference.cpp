// The reference renderer alone, against closed forms and exact geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "reference/reference.h"
#include "support/analytic.h"
#include "support/meshes.h"

namespace {

using zsweep::Camera;
using zsweep::Projection;
using zsweep::RenderOptions;
using zsweep::TransferFunction;

TransferFunction constantTF(double r, double g, double b, double tau) {
  TransferFunction tf;
  tf.points = {{0.5, r, g, b, tau}};
  return tf;
}

void expectRGBA(const zsref::Image& img, int px, const double want[4], double tol, const char* what) {
  for (int c = 0; c < 4; ++c)
    ASSERT_NEAR(img.rgba[4 * px + c], want[c], tol)
        << what << ": pixel " << px % img.width << "," << px / img.width << " channel " << c;
}

// ---------------------------------------------------------------- building blocks
TEST(Reference, TransferFunctionEvaluation) {
  TransferFunction tf;
  tf.points = {{0.0, 0, 0, 0, 1}, {0.5, 1, 0.5, 0, 3}, {0.5, 0, 1, 0, 5}, {1.0, 0, 0, 1, 2}};
  tf.scale = 2;
  double v[4];
  zsref::evalTransferFunction(tf, -1, v);  // constant before the first point
  EXPECT_DOUBLE_EQ(v[0], 0);
  EXPECT_DOUBLE_EQ(v[3], 2);
  zsref::evalTransferFunction(tf, 0.25, v);
  EXPECT_DOUBLE_EQ(v[0], 0.5);
  EXPECT_DOUBLE_EQ(v[1], 0.25);
  EXPECT_DOUBLE_EQ(v[3], 4);
  zsref::evalTransferFunction(tf, 0.5, v);  // at the step the later point holds
  EXPECT_DOUBLE_EQ(v[0], 0);
  EXPECT_DOUBLE_EQ(v[1], 1);
  EXPECT_DOUBLE_EQ(v[3], 10);
  zsref::evalTransferFunction(tf, 0.75, v);
  EXPECT_DOUBLE_EQ(v[1], 0.5);
  EXPECT_DOUBLE_EQ(v[2], 0.5);
  EXPECT_DOUBLE_EQ(v[3], 7);
  zsref::evalTransferFunction(tf, 3, v);  // constant after the last
  EXPECT_DOUBLE_EQ(v[2], 1);
  EXPECT_DOUBLE_EQ(v[3], 4);

  TransferFunction st;  // a step at the first point
  st.points = {{0.0, 1, 0, 0, 1}, {0.0, 0, 1, 0, 2}};
  zsref::evalTransferFunction(st, 0, v);
  EXPECT_DOUBLE_EQ(v[1], 1);
  zsref::evalTransferFunction(st, -0.1, v);
  EXPECT_DOUBLE_EQ(v[0], 1);
}

TEST(Reference, PixelRays) {
  Camera cam;
  cam.eye[0] = 1, cam.eye[1] = 2, cam.eye[2] = 3;
  cam.target[0] = 1, cam.target[1] = 2, cam.target[2] = 0;
  cam.up[0] = 0, cam.up[1] = 1, cam.up[2] = 0;
  cam.projection = Projection::Orthographic;
  cam.height = 2;
  double o[3], d[3];
  // W = 4, H = 2: aspect 2; pixel (0,0): u = -0.75, v = 0.5.
  zsref::pixelRay(cam, 4, 2, 0, 0, o, d);
  EXPECT_DOUBLE_EQ(o[0], 1 - 0.75 * 2);
  EXPECT_DOUBLE_EQ(o[1], 2 + 0.5);
  EXPECT_DOUBLE_EQ(o[2], 3);
  EXPECT_DOUBLE_EQ(d[2], -1);
  cam.projection = Projection::Perspective;
  cam.fovy = 90;                           // tan(45 deg) = 1
  zsref::pixelRay(cam, 4, 2, 3, 1, o, d);  // u = 0.75, v = -0.5
  double n = std::sqrt(1.5 * 1.5 + 0.5 * 0.5 + 1);
  EXPECT_DOUBLE_EQ(o[0], 1);
  EXPECT_NEAR(d[0], 1.5 / n, 1e-15);
  EXPECT_NEAR(d[1], -0.5 / n, 1e-15);
  EXPECT_NEAR(d[2], -1 / n, 1e-15);
}

TEST(Reference, SegmentIntegralClosedForms) {
  long double c[3], T;
  // Constant tau and colour.
  TransferFunction k = constantTF(0.3, 0.6, 0.9, 0.7);
  zsref::integrateSegment(k, 0.1, 0.9, 2.0, c, &T);
  EXPECT_NEAR(static_cast<double>(T), std::exp(-1.4), 1e-15);
  EXPECT_NEAR(static_cast<double>(c[1]), 0.6 * (1 - std::exp(-1.4)), 1e-14);

  // Linear tau, constant colour: alpha = 1 - exp(-(tau0 + tau1) L / 2).
  TransferFunction lt;
  lt.points = {{0, 0.5, 0.5, 0.5, 0.2}, {1, 0.5, 0.5, 0.5, 3.0}};
  zsref::integrateSegment(lt, 0, 1, 1.5, c, &T);
  EXPECT_NEAR(static_cast<double>(T), std::exp(-1.6 * 1.5), 1e-15);
  EXPECT_NEAR(static_cast<double>(c[0]), 0.5 * (1 - std::exp(-2.4)), 1e-13);

  // Linear tau and colour, both directions, against the by-parts form with
  // the erf closed form (increasing tau) and Simpson (decreasing tau).
  TransferFunction ll;
  ll.points = {{0, 0.0, 1.0, 0.2, 0.5}, {1, 1.0, 0.0, 0.9, 3.5}};
  const double L = 1.3;
  for (int dir = 0; dir < 2; ++dir) {
    double s0 = dir ? 1 : 0, s1 = dir ? 0 : 1;
    double tau0 = dir ? 3.5 : 0.5, tau1 = dir ? 0.5 : 3.5;
    long double a = tau0, b = (tau1 - tau0) / L;
    zsref::integrateSegment(ll, s0, s1, L, c, &T);
    double r0 = dir ? 1.0 : 0.0, r1 = dir ? 0.0 : 1.0;
    long double Tw;
    long double want = zstest::linearStretch(a, b, r0, (r1 - r0) / L, L, &Tw);
    EXPECT_NEAR(static_cast<double>(T), static_cast<double>(Tw), 1e-15);
    EXPECT_NEAR(static_cast<double>(c[0]), static_cast<double>(want), 1e-10) << "direction " << dir;
    if (b > 0) {
      long double J1 = zstest::expQuadIntegral(a, b, L), J2 = zstest::expQuadIntegralErf(a, b, L);
      EXPECT_NEAR(static_cast<double>(J1), static_cast<double>(J2), 1e-13);
    }
  }

  // tau 0 at one end: square-root behaviour of the depth inverse.
  TransferFunction z;
  z.points = {{0, 0.0, 0, 0, 0.0}, {1, 1.0, 0, 0, 4.0}};
  for (int dir = 0; dir < 2; ++dir) {
    double s0 = dir, s1 = 1 - dir;
    long double a = dir ? 4.0 : 0.0, b = (dir ? -4.0 : 4.0) / 0.8;
    zsref::integrateSegment(z, s0, s1, 0.8, c, &T);
    long double Tw;
    long double want = zstest::linearStretch(a, b, s0, (s1 - s0) / 0.8, 0.8, &Tw);
    EXPECT_NEAR(static_cast<double>(c[0]), static_cast<double>(want), 1e-10) << "direction " << dir;
  }

  // Huge optical depth: everything is emitted at the front.
  TransferFunction hc;
  hc.points = {{0, 0.2, 0, 0, 1e6}, {1, 0.9, 0, 0, 1e6}};
  zsref::integrateSegment(hc, 0, 1, 1.0, c, &T);
  EXPECT_EQ(static_cast<double>(T), 0.0);
  EXPECT_NEAR(static_cast<double>(c[0]), 0.2 + 0.7 / 1e6, 1e-12);
  // Huge depth with tau rising from 0.
  TransferFunction hr;
  hr.points = {{0, 0.2, 0, 0, 0}, {1, 0.9, 0, 0, 2e6}};
  zsref::integrateSegment(hr, 0, 1, 1.0, c, &T);
  // Emission concentrates where phi = 1e6 x^2 is O(1): colour 0.2 + 0.7 x with
  // E[x] = int x e^-phi dphi = sqrt(pi) / 2 / 1000.
  EXPECT_NEAR(static_cast<double>(c[0]), 0.2 + 0.7 * std::sqrt(3.14159265358979323846) / 2000, 1e-10);
  // Tiny optical depth.
  zsref::integrateSegment(constantTF(1, 1, 1, 1e-9), 0, 1, 1.0, c, &T);
  EXPECT_NEAR(static_cast<double>(c[0]), 1e-9, 1e-18);

  // A step inside the segment: tau 1 below s = 0.5, 3 from there.
  TransferFunction step;
  step.points = {{0.5, 1, 0, 0, 1}, {0.5, 0, 1, 0, 3}};
  zsref::integrateSegment(step, 0, 1, 2.0, c, &T);
  EXPECT_NEAR(static_cast<double>(T), std::exp(-4.0), 1e-15);
  EXPECT_NEAR(static_cast<double>(c[0]), 1 - std::exp(-1.0), 1e-14);
  EXPECT_NEAR(static_cast<double>(c[1]), std::exp(-1.0) * (1 - std::exp(-3.0)), 1e-14);
  zsref::integrateSegment(step, 1, 0, 2.0, c, &T);
  EXPECT_NEAR(static_cast<double>(c[1]), 1 - std::exp(-3.0), 1e-14);
  EXPECT_NEAR(static_cast<double>(c[0]), std::exp(-3.0) * (1 - std::exp(-1.0)), 1e-14);
}

TEST(Reference, RejectsInvalidMeshes) {
  zstest::Mesh m = zstest::tetCube(1);
  zsref::Reference ref;
  std::string err;
  EXPECT_TRUE(ref.setMesh(m.input(), &err)) << err;
  zstest::Mesh bad = m;
  bad.conn[3] = 99;
  EXPECT_FALSE(ref.setMesh(bad.input(), &err));
  bad = m;
  bad.types[0] = 11;
  EXPECT_FALSE(ref.setMesh(bad.input(), &err));
}

TEST(Reference, FaceClassification) {
  // One cube as 6 tets: 12 boundary triangles (2 per face), 6 interior.
  zstest::Mesh m = zstest::tetCube(1);
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  EXPECT_EQ(ref.boundaryTriangles(), 12u);
  EXPECT_EQ(ref.triangles().size(), 18u);
  // A collapsed hex (top face squashed to an edge) drops its degenerate triangles.
  zstest::Mesh h = zstest::hexGrid(1, 0, 1);
  h.conn[6] = h.conn[5];
  h.conn[7] = h.conn[4];
  ASSERT_TRUE(ref.setMesh(h.input()));
  EXPECT_GT(ref.droppedTriangles(), 0u);
  // The mixed mesh: every triangle used by at most two cells.
  zstest::Mesh x = zstest::mixedMesh(0.05, 3);
  ASSERT_TRUE(ref.setMesh(x.input()));
  EXPECT_EQ(ref.overusedTriangles(), 0u);
  zstest::MeshCheck chk = zstest::checkMesh(x);
  EXPECT_EQ(ref.boundaryTriangles(), chk.boundary_triangles);
  EXPECT_EQ(ref.triangles().size(), chk.boundary_triangles + chk.interior_triangles);
}

// ---------------------------------------------------------------- uniform media
// A uniform medium gives 1 - exp(-tau L) with L the chord through the box.
void checkUniformBox(const zstest::Mesh& mesh, const double lo[3], const double hi[3], const Camera& cam, int W, int H,
                     const char* what) {
  const double tau = 0.45, col[3] = {0.9, 0.6, 0.3};
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(mesh.input()));
  RenderOptions opt;
  opt.width = W;
  opt.height = H;
  zsref::Image img = ref.render(constantTF(col[0], col[1], col[2], tau), cam, opt);
  int covered = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      double o[3], d[3], t0, t1;
      zsref::pixelRay(cam, W, H, i, j, o, d);
      double L = zstest::clipBox(o, d, lo, hi, 0.0, &t0, &t1) ? t1 - t0 : 0.0;
      covered += L > 0;
      double a = -std::expm1(-tau * L);
      double want[4] = {col[0] * a, col[1] * a, col[2] * a, a};
      expectRGBA(img, j * W + i, want, 2e-6, what);
    }
  EXPECT_GT(covered, W * H / 8) << what;
}

TEST(Reference, UniformHexGridOrthographicAndPerspective) {
  zstest::Mesh m = zstest::hexGrid(3, 0.0, 1);
  const double lo[3] = {0, 0, 0}, hi[3] = {3, 3, 3};
  Camera cam;
  cam.eye[0] = 8, cam.eye[1] = 6, cam.eye[2] = 7;
  cam.target[0] = cam.target[1] = cam.target[2] = 1.5;
  cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = 1;
  cam.projection = Projection::Orthographic;
  cam.height = 6;
  checkUniformBox(m, lo, hi, cam, 48, 40, "hex orthographic");
  cam.projection = Projection::Perspective;
  cam.fovy = 40;
  checkUniformBox(m, lo, hi, cam, 40, 48, "hex perspective");
}

TEST(Reference, UniformTetCubeCameraInside) {
  zstest::Mesh m = zstest::tetCube(2);
  const double lo[3] = {0, 0, 0}, hi[3] = {2, 2, 2};
  Camera cam;
  cam.eye[0] = 0.7, cam.eye[1] = 1.1, cam.eye[2] = 0.9;
  cam.target[0] = 2, cam.target[1] = 1.5, cam.target[2] = 1.8;
  cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = 1;
  cam.projection = Projection::Perspective;
  cam.fovy = 100;  // wide: some rays leave through every face
  checkUniformBox(m, lo, hi, cam, 40, 40, "inside, perspective");
  cam.projection = Projection::Orthographic;
  cam.height = 1.2;
  checkUniformBox(m, lo, hi, cam, 40, 40, "inside, orthographic");
}

// ---------------------------------------------------------------- linear fields
// A linear scalar on tets is exact: along a ray s, tau and colour are linear in
// t, and the by-parts closed form applies per pixel.
void checkLinearField(const zstest::Mesh& mesh, const double g[3], double g0, const TransferFunction& tf,
                      const Camera& cam, int W, int H,
                      const std::function<bool(const double*, const double*, double*, double*)>& clip,
                      const char* what) {
  zstest::Mesh m = mesh;
  m.setScalars([&](double x, double y, double z) { return g0 + g[0] * x + g[1] * y + g[2] * z; });
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  RenderOptions opt;
  opt.width = W;
  opt.height = H;
  zsref::Image img = ref.render(tf, cam, opt);
  // The TF here has two points at s = 0 and 1 and the field stays inside.
  const auto& p0 = tf.points.front();
  const auto& p1 = tf.points.back();
  int covered = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      double o[3], d[3], t0, t1;
      zsref::pixelRay(cam, W, H, i, j, o, d);
      double want[4] = {0, 0, 0, 0};
      if (clip(o, d, &t0, &t1)) {
        ++covered;
        double L = t1 - t0;
        double sa = g0, sb = g0;
        for (int k = 0; k < 3; ++k) {
          sa += g[k] * (o[k] + t0 * d[k]);
          sb += g[k] * (o[k] + t1 * d[k]);
        }
        auto lerp = [&](double x, double y, double s) { return x + (y - x) * s; };
        long double a = lerp(p0.tau, p1.tau, sa), b = (lerp(p0.tau, p1.tau, sb) - a) / L;
        long double ca[3] = {lerp(p0.r, p1.r, sa), lerp(p0.g, p1.g, sa), lerp(p0.b, p1.b, sa)};
        long double cb[3] = {lerp(p0.r, p1.r, sb), lerp(p0.g, p1.g, sb), lerp(p0.b, p1.b, sb)};
        long double q[3], C[3], T;
        for (int k = 0; k < 3; ++k) q[k] = (cb[k] - ca[k]) / L;
        zstest::linearStretchRGB(a, b, ca, q, L, C, &T);
        for (int k = 0; k < 3; ++k) want[k] = static_cast<double>(C[k]);
        want[3] = static_cast<double>(1 - T);
      }
      expectRGBA(img, j * W + i, want, 2e-6, what);
    }
  EXPECT_GT(covered, W * H / 10) << what;
}

TEST(Reference, SingleTetLinearScalarClosedForm) {
  const double P[4][3] = {{0.1, 0.2, 0.0}, {2.1, 0.3, 0.1}, {0.4, 1.9, 0.2}, {0.6, 0.5, 1.8}};
  zstest::Mesh tet = zstest::singleTet(P[0], P[1], P[2], P[3]);
  const double g[3] = {0.2, 0.15, 0.25};
  Camera cam;
  cam.eye[0] = -2, cam.eye[1] = -3, cam.eye[2] = -1.5;  // looking along +g roughly
  cam.target[0] = 0.8, cam.target[1] = 0.7, cam.target[2] = 0.5;
  cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = 1;
  cam.projection = Projection::Orthographic;
  cam.height = 3;
  auto clip = [&](const double* o, const double* d, double* t0, double* t1) {
    return zstest::clipTet(o, d, P, 0.0, t0, t1);
  };
  TransferFunction colourRamp;  // tau constant, colour linear in s
  colourRamp.points = {{0, 0.1, 0.9, 0.2, 1.2}, {1, 0.9, 0.1, 0.7, 1.2}};
  checkLinearField(tet, g, 0.1, colourRamp, cam, 48, 48, clip, "tet, colour ramp");
  TransferFunction both;  // tau and colour linear in s
  both.points = {{0, 0.0, 1.0, 0.3, 0.3}, {1, 1.0, 0.2, 0.8, 6.0}};
  checkLinearField(tet, g, 0.1, both, cam, 48, 48, clip, "tet, both linear, tau rising");
  // From the other side tau falls along the rays.
  for (int k = 0; k < 3; ++k) cam.eye[k] = 2 * cam.target[k] - cam.eye[k];
  checkLinearField(tet, g, 0.1, both, cam, 48, 48, clip, "tet, both linear, tau falling");
  cam.projection = Projection::Perspective;
  cam.fovy = 35;
  checkLinearField(tet, g, 0.1, both, cam, 40, 32, clip, "tet, perspective");
}

TEST(Reference, CameraInsideLinearField) {
  // The scalar at the eye comes from interpolating between the hit behind and
  // the hit in front; on tets with a linear field that is the field itself.
  zstest::Mesh cube = zstest::tetCube(2);
  const double g[3] = {0.2, 0.1, 0.15}, lo[3] = {0, 0, 0}, hi[3] = {2, 2, 2};
  Camera cam;
  cam.eye[0] = 0.7, cam.eye[1] = 1.1, cam.eye[2] = 0.9;
  cam.target[0] = 2, cam.target[1] = 0.5, cam.target[2] = 1.8;
  cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = 1;
  auto clip = [&](const double* o, const double* d, double* t0, double* t1) {
    return zstest::clipBox(o, d, lo, hi, 0.0, t0, t1);
  };
  TransferFunction both;
  both.points = {{0, 0.0, 1.0, 0.3, 0.5}, {1, 1.0, 0.2, 0.8, 2.5}};
  cam.projection = Projection::Perspective;
  cam.fovy = 90;
  checkLinearField(cube, g, 0.05, both, cam, 40, 40, clip, "inside, perspective");
  cam.projection = Projection::Orthographic;
  cam.height = 1.0;
  checkLinearField(cube, g, 0.05, both, cam, 40, 40, clip, "inside, orthographic");
}

TEST(Reference, Background) {
  zstest::Mesh m = zstest::tetCube(1);
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  Camera cam;
  cam.eye[0] = 0.5, cam.eye[1] = 0.5, cam.eye[2] = 5;
  cam.target[0] = 0.5, cam.target[1] = 0.5, cam.target[2] = 0;
  cam.height = 4;  // the cube covers the middle quarter
  RenderOptions opt;
  opt.width = opt.height = 8;
  opt.background[0] = 0.2, opt.background[1] = 0.4, opt.background[2] = 1.0;
  zsref::Image img = ref.render(constantTF(1, 0, 0, 1.0), cam, opt);
  const double a = -std::expm1(-1.0);
  double inside[4] = {a + 0.2 * (1 - a), 0.4 * (1 - a), 1 - a, a};
  double outside[4] = {0.2, 0.4, 1.0, 0};
  expectRGBA(img, 3 * 8 + 3, inside, 1e-6, "inside");
  expectRGBA(img, 0, outside, 1e-6, "outside");
  EXPECT_EQ(img.rgba8[0], static_cast<uint8_t>(std::floor(255 * 0.2 + 0.5)));
  EXPECT_EQ(img.rgba8[1], static_cast<uint8_t>(std::floor(255 * 0.4 + 0.5)));
}

// ---------------------------------------------------------------- degenerate rays
struct LineStats {
  int boundary = 0, hits = 0;
  double length = 0;
};

LineStats lineStats(const zsref::Reference& ref, const double o[3], const double d[3]) {
  LineStats s;
  for (const zsref::Hit& h : ref.traceLine(o, d)) {
    ++s.hits;
    s.boundary += h.boundary;
  }
  for (const zsref::Segment& g : ref.insideSegments(o, d)) s.length += g.t1 - g.t0;
  return s;
}

TEST(Reference, AxisRaysThroughSharedEdgesAndVertices) {
  // 2x2x2 cubes of Kuhn tets. Rays along each axis through a 1/8 grid of exact
  // points: vertices, edges, face diagonals and interior faces containing the
  // ray. Inside the square the ray crosses the boundary exactly twice and the
  // inside length is 2; on the square's border it lies in a boundary face and
  // may count as inside or outside.
  zstest::Mesh m = zstest::tetCube(2);
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  int checked = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int sgn = -1; sgn <= 1; sgn += 2)
      for (int a = 0; a <= 16; ++a)
        for (int b = 0; b <= 16; ++b) {
          double o[3], d[3] = {0, 0, 0};
          o[axis] = sgn > 0 ? -3 : 5;
          o[(axis + 1) % 3] = a / 8.0;
          o[(axis + 2) % 3] = b / 8.0;
          d[axis] = sgn;
          LineStats s = lineStats(ref, o, d);
          bool border = a == 0 || a == 16 || b == 0 || b == 16;
          if (border) {
            EXPECT_TRUE((s.boundary == 0 && s.length == 0) || (s.boundary == 2 && std::fabs(s.length - 2) < 1e-12))
                << "axis " << axis << " at " << a << "," << b;
          } else {
            ASSERT_EQ(s.boundary, 2) << "axis " << axis << " at " << a << "," << b;
            ASSERT_NEAR(s.length, 2.0, 1e-12) << "axis " << axis << " at " << a << "," << b;
            ++checked;
          }
        }
  EXPECT_EQ(checked, 6 * 15 * 15);
}

TEST(Reference, DiagonalRaysAlongEdges) {
  // Every Kuhn tet of a cube has the cube's main diagonal as an edge: a line
  // along (1,1,1) through a lattice point runs along edges shared by six tets
  // and lies in the interior faces around them. With the origin on the lattice
  // point the shear frame keeps the line exactly on those edges.
  zstest::Mesh m = zstest::tetCube(3);
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  const double lo[3] = {0, 0, 0}, hi[3] = {3, 3, 3};
  double d[3] = {1, 1, 1};
  for (double& x : d) x /= std::sqrt(3.0);
  int lines = 0;
  for (int face = 0; face < 3; ++face)
    for (int a = 0; a <= 3; ++a)
      for (int b = 0; b <= 3; ++b) {
        double o[3];
        o[face] = 0;  // entry point on the face x_face = 0
        o[(face + 1) % 3] = a;
        o[(face + 2) % 3] = b;
        double t0, t1;
        double L = zstest::clipBox(o, d, lo, hi, 0, &t0, &t1) ? t1 - t0 : 0;
        if (L < 1e-9) continue;  // touches the box at an edge only
        LineStats s = lineStats(ref, o, d);
        ASSERT_EQ(s.boundary, 2) << face << ": " << a << "," << b;
        ASSERT_NEAR(s.length, L, 1e-12) << face << ": " << a << "," << b;
        ++lines;
      }
  EXPECT_GT(lines, 20);
}

TEST(Reference, MixedMeshAxisRays) {
  // Planar mixed mesh (jitter 0) on [0,4]x[0,1]x[0,1] + [0,1]x[1,2]x[0,1] +
  // [2,3]x[1,2]x[0,1]. Rays through a 1/4 grid hit shared quads, pyramid
  // apexes and wedge diagonals exactly.
  zstest::Mesh m = zstest::mixedMesh(0.0, 1);
  ASSERT_TRUE(zstest::checkMesh(m).ok) << zstest::checkMesh(m).message;
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  auto foot = [](double x, double y) {
    int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    return x > 0 && y > 0 && ((j == 0 && i >= 0 && i < 4) || (j == 1 && (i == 0 || i == 2)));
  };
  auto inFoot = [&](double x, double y) {  // strictly inside the xy footprint
    return foot(x - 0.01, y - 0.01) && foot(x + 0.01, y - 0.01) && foot(x - 0.01, y + 0.01) && foot(x + 0.01, y + 0.01);
  };
  int n = 0;
  for (int a = 1; a < 16; ++a)
    for (int b = 1; b < 8; ++b) {
      double x = a / 4.0, y = b / 4.0;
      if (!inFoot(x, y)) continue;
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        double o[3] = {x, y, sgn > 0 ? -2.0 : 3.0}, d[3] = {0, 0, double(sgn)};
        LineStats s = lineStats(ref, o, d);
        ASSERT_EQ(s.boundary, 2) << x << "," << y;
        ASSERT_NEAR(s.length, 1.0, 1e-12) << x << "," << y;
      }
      ++n;
    }
  EXPECT_GT(n, 40);
  // Along x: 4 inside for y in (0,1); two pieces of 1 for y in (1,2).
  for (int b = 1; b < 8; ++b)
    for (int c = 1; c < 4; ++c) {
      double y = b / 4.0, z = c / 4.0;
      if (y == 1) continue;  // lies in the boundary face y = 1 over [1,2] and [3,4]
      double o[3] = {-1, y, z}, d[3] = {1, 0, 0};
      LineStats s = lineStats(ref, o, d);
      ASSERT_EQ(s.boundary, y < 1 ? 2 : 4) << y << "," << z;
      ASSERT_NEAR(s.length, y < 1 ? 4.0 : 2.0, 1e-12) << y << "," << z;
    }
}

TEST(Reference, TunnelRays) {
  zstest::Mesh m = zstest::tunnelMesh(6);  // tunnel x, y in [2, 4]
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  double o[3] = {3, 3, -1}, d[3] = {0, 0, 1};
  LineStats s = lineStats(ref, o, d);  // straight through the tunnel
  EXPECT_EQ(s.hits, 0);
  EXPECT_EQ(s.length, 0);
  for (double z : {3.0, 3.5, 0.25}) {
    double o2[3] = {-1, 3, z}, d2[3] = {1, 0, 0};  // across it: in, out, in, out
    s = lineStats(ref, o2, d2);
    EXPECT_EQ(s.boundary, 4) << z;
    EXPECT_NEAR(s.length, 4.0, 1e-12) << z;
  }
}

TEST(Reference, DelaunayRaysThroughEveryVertex) {
  // Axis rays exactly through each vertex of a Delaunay mesh (the shear frame
  // maps the vertex to the ray exactly). A closed surface is crossed an even
  // number of times; through an interior vertex, exactly twice, and the inside
  // length is the chord between the two boundary hits.
  zstest::Mesh m = zstest::delaunayMesh(150, 7);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  // Hull vertices: those on a boundary triangle.
  std::vector<bool> hull(m.numPoints(), false);
  for (const auto& t : ref.triangles())
    if (t.cells == 1)
      for (uint32_t v : t.v) hull[v] = true;
  int interior = 0;
  for (size_t v = 0; v < m.numPoints(); ++v)
    for (int axis = 0; axis < 3; ++axis) {
      double o[3] = {m.points[3 * v], m.points[3 * v + 1], m.points[3 * v + 2]}, d[3] = {0, 0, 0};
      o[axis] = -5;
      d[axis] = 1;
      std::vector<zsref::Hit> hits = ref.traceLine(o, d);
      int nb = 0;
      double first = 0, last = 0;
      for (const auto& h : hits)
        if (h.boundary) {
          if (nb == 0) first = h.t;
          last = h.t;
          ++nb;
        }
      ASSERT_EQ(nb % 2, 0) << "vertex " << v << " axis " << axis;
      if (!hull[v]) {
        ASSERT_EQ(nb, 2) << "vertex " << v << " axis " << axis;
        double len = 0;
        for (const auto& g : ref.insideSegments(o, d)) len += g.t1 - g.t0;
        ASSERT_NEAR(len, last - first, 1e-12);
        ++interior;
      }
    }
  EXPECT_GT(interior, 100);
}

// ---------------------------------------------------------------- mesh generators
TEST(Reference, GeneratedMeshesAreConforming) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    zstest::Mesh m = zstest::delaunayMesh(200, seed);
    zstest::MeshCheck c = zstest::checkMesh(m);
    ASSERT_TRUE(c.ok) << "seed " << seed << ": " << c.message;
    std::string why;
    EXPECT_TRUE(zstest::boundaryIsConvex(m, &why)) << "seed " << seed << ": " << why;
    EXPECT_TRUE(zstest::isDelaunay(m, &why)) << "seed " << seed << ": " << why;
    EXPECT_GT(m.numCells(), 600u);
    // Every point is a vertex: with a closed, convex boundary and matching
    // volumes the tets then fill exactly the convex hull of the points.
    std::vector<bool> used(m.numPoints(), false);
    for (uint32_t v : m.conn) used[v] = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "seed " << seed;
  }
  struct Case {
    const char* name;
    zstest::Mesh m;
    double volume;
  } cases[] = {{"tetCube", zstest::tetCube(4), 64},
               {"hexGrid", zstest::hexGrid(3, 0.0, 1), 27},
               {"tunnel", zstest::tunnelMesh(6), 216 - 24},
               {"mixed", zstest::mixedMesh(0.0, 1), 6}};
  for (const Case& c : cases) {
    zstest::MeshCheck r = zstest::checkMesh(c.m);
    EXPECT_TRUE(r.ok) << c.name << ": " << r.message;
    EXPECT_NEAR(r.volume, c.volume, 1e-9) << c.name;
  }
  // Warped and jittered versions stay valid (their volume changes slightly).
  EXPECT_TRUE(zstest::checkMesh(zstest::hexGrid(4, 0.2, 5)).ok);
  EXPECT_TRUE(zstest::checkMesh(zstest::mixedMesh(0.1, 5)).ok);
  // The mixed mesh really has all four types.
  zstest::Mesh x = zstest::mixedMesh(0.0, 1);
  for (uint8_t t : {10, 12, 13, 14}) EXPECT_NE(std::count(x.types.begin(), x.types.end(), t), 0) << int(t);
}

}  // namespace
