// Uniform extinction seen with pixel centres exactly on shared edges, vertices
// and faces: every pixel must be exactly 1 - exp(-tau L) for the path length L
// through the mesh, with no cracks (missing stretches) and no double counting.
// Checked for the product renderer and for the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "reference/reference.h"
#include "support/analytic.h"
#include "support/meshes.h"
#include "support/sweep_render.h"

namespace {

using zsweep::Camera;
using zsweep::Projection;
using zsweep::RenderOptions;
using zsweep::TransferFunction;

const double kTau = 0.2;
const double kColour[3] = {0.8, 0.5, 0.2};

// Uniform tau and colour, with breakpoints the rays cross (splitting must not
// change anything).
TransferFunction uniformTF() {
  TransferFunction tf;
  for (double s : {0.0, 0.3, 0.5, 0.5, 0.7, 1.0}) tf.points.push_back({s, kColour[0], kColour[1], kColour[2], kTau});
  return tf;
}

// What a pixel must show: path length L, or where the ray lies in a boundary
// face (the contract lets the face count as inside or outside) any of the
// lengths of the rays just beside it.
struct Expect {
  double L = 0;
  std::vector<double> alts;
  bool either() const { return !alts.empty(); }
};

// Orthographic ray of pixel (i, j) from the contract, computed here.
void orthoRay(const Camera& c, int W, int H, int i, int j, double o[3], double d[3]) {
  double f[3], r[3], u[3];
  for (int k = 0; k < 3; ++k) f[k] = c.target[k] - c.eye[k];
  double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& x : f) x /= n;
  r[0] = f[1] * c.up[2] - f[2] * c.up[1];
  r[1] = f[2] * c.up[0] - f[0] * c.up[2];
  r[2] = f[0] * c.up[1] - f[1] * c.up[0];
  n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  for (double& x : r) x /= n;
  u[0] = r[1] * f[2] - r[2] * f[1];
  u[1] = r[2] * f[0] - r[0] * f[2];
  u[2] = r[0] * f[1] - r[1] * f[0];
  double a = double(W) / H, uu = 2.0 * (i + 0.5) / W - 1, vv = 1 - 2.0 * (j + 0.5) / H;
  for (int k = 0; k < 3; ++k) {
    o[k] = c.eye[k] + uu * (c.height * a / 2) * r[k] + vv * (c.height / 2) * u[k];
    d[k] = f[k];
  }
}

struct PixelCheck {
  int covered = 0, either = 0, empty = 0;
  double max_float_err = 0;
  int max_8bit_err = 0;
};

// Checks one image (float RGBA and 8-bit RGBA) against the expectation.
void checkImage(const std::string& name, const float* rgba, const uint8_t* rgba8, int W, int H,
                const std::function<Expect(int, int)>& expect, double float_tol, PixelCheck* out) {
  PixelCheck pc;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      Expect e = expect(i, j);
      const size_t p = 4 * (static_cast<size_t>(j) * W + i);
      auto want = [&](double L, int c) {
        double a = -std::expm1(-kTau * L);
        return c < 3 ? kColour[c] * a : a;
      };
      auto errFor = [&](double L) {
        double m = 0;
        for (int c = 0; c < 4; ++c) m = std::max(m, std::fabs(rgba[p + c] - want(L, c)));
        return m;
      };
      double L = e.L;
      for (double a : e.alts)
        if (errFor(a) < errFor(L)) L = a;
      double err = errFor(L);
      pc.max_float_err = std::max(pc.max_float_err, err);
      int err8 = 0;
      for (int c = 0; c < 4; ++c) {
        int w8 = static_cast<int>(std::floor(255 * want(L, c) + 0.5));
        err8 = std::max(err8, std::abs(int(rgba8[p + c]) - w8));
      }
      pc.max_8bit_err = std::max(pc.max_8bit_err, err8);
      if (e.either())
        ++pc.either;
      else if (L > 0)
        ++pc.covered;
      else
        ++pc.empty;
      ASSERT_LE(err, float_tol) << name << ": pixel " << i << "," << j << " L " << L << " alpha " << rgba[p + 3]
                                << " want " << want(L, 3)
                                << (rgba[p + 3] < want(L, 3) ? " (crack)" : " (double counted)");
      ASSERT_LE(err8, 1) << name << ": 8-bit, pixel " << i << "," << j;
    }
  std::printf("[ Analytic ] %-40s covered %d, boundary-plane %d, empty %d | max float err %.2e, 8-bit %d\n",
              name.c_str(), pc.covered, pc.either, pc.empty, pc.max_float_err, pc.max_8bit_err);
  if (out) *out = pc;
}

// Renders with the product and the reference and checks both.
void checkBoth(const std::string& name, const zstest::Mesh& mesh, const Camera& cam, int W, int H,
               const std::function<Expect(int, int)>& expect, int min_covered) {
  RenderOptions opt;
  opt.width = W;
  opt.height = H;
  opt.integrator = zsweep::Integrator::Exact;
  TransferFunction tf = uniformTF();

  zstest::Rendered got = zstest::renderSweep(mesh, tf, cam, opt);
  ASSERT_TRUE(got.ok()) << name << ": " << got.error;
  PixelCheck pc;
  // The contract's bound for the exact integrator, per channel.
  checkImage("sweep " + name, got.rgba.data(), got.rgba8.data(), W, H, expect, 1e-4, &pc);
  EXPECT_GE(pc.covered, min_covered) << name;

  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(mesh.input()));
  zsref::Image img = ref.render(tf, cam, opt);
  checkImage("reference " + name, img.rgba.data(), img.rgba8.data(), W, H, expect, 1e-6, &pc);
  EXPECT_GE(pc.covered, min_covered) << name;
}

// An orthographic camera looking along -axis*sign with world-axis image
// directions, 32 x 32 pixels of 1/4 unit whose centres sit on the 1/4 grid:
// image coordinates (a, b) = (i/4 - 2, 6 - j/4) along right and up'.
Camera axisCamera(int axis, int sign, double* right_axis, double* up_axis) {
  Camera c;
  int ax1 = (axis + 1) % 3, ax2 = (axis + 2) % 3;
  // up = +ax2; right = forward x up.
  double e[3] = {0, 0, 0};
  e[axis] = sign * 10.0;
  c.up[0] = c.up[1] = c.up[2] = 0;
  c.up[ax2] = 1;
  for (int k = 0; k < 3; ++k) c.target[k] = c.eye[k] = 0;
  // forward = -sign e_axis; right = forward x e_ax2 = -sign (e_axis x e_ax2) = sign e_ax1.
  *right_axis = ax1;
  *up_axis = ax2;
  // Image coordinate along right: i/4 - 2 for sign > 0, 6 - i/4 for sign < 0; along up': 6 - j/4.
  double ra = sign > 0 ? 1.875 : 2.125, ub = 2.125;
  c.eye[ax1] = c.target[ax1] = ra;
  c.eye[ax2] = c.target[ax2] = ub;
  c.eye[axis] = 2 + e[axis];
  c.target[axis] = 2;
  c.projection = Projection::Orthographic;
  c.height = 8;
  return c;
}

// Path length through the box [lo, hi] for pixel (i, j); where the ray lies in
// a boundary plane also the lengths of the rays 0.04 pixel to either side
// (along right, and for axis views also along up').
Expect besideRays(const Camera& cam, int W, int H, int i, int j, const double lo[3], const double hi[3],
                  bool both_axes) {
  double o[3], d[3], t0, t1;
  orthoRay(cam, W, H, i, j, o, d);
  auto len = [&](const double* p) { return zstest::clipBox(p, d, lo, hi, 0, &t0, &t1) ? t1 - t0 : 0.0; };
  Expect e;
  e.L = len(o);
  bool in_plane = false;
  for (int k = 0; k < 3; ++k)
    if (std::fabs(d[k]) < 1e-12 && (std::fabs(o[k] - lo[k]) < 1e-9 || std::fabs(o[k] - hi[k]) < 1e-9)) in_plane = true;
  if (!in_plane) return e;
  // One pixel to the right and one up, in world units.
  double o00[3], o10[3], o01[3], r[3], u[3], dd[3];
  orthoRay(cam, W, H, 0, 0, o00, dd);
  orthoRay(cam, W, H, 1, 0, o10, dd);
  orthoRay(cam, W, H, 0, 1, o01, dd);
  for (int k = 0; k < 3; ++k) {
    r[k] = o10[k] - o00[k];
    u[k] = o00[k] - o01[k];
  }
  for (double a : {-0.04, 0.04})
    for (double b : both_axes ? std::vector<double>{-0.04, 0.04} : std::vector<double>{0.0}) {
      double p[3];
      for (int k = 0; k < 3; ++k) p[k] = o[k] + a * r[k] + b * u[k];
      double L = len(p);
      if (std::fabs(L - e.L) > 1e-9) e.alts.push_back(L);
    }
  if (e.alts.empty()) e.alts.push_back(0);  // a boundary face seen edge-on at the silhouette
  return e;
}

// ---------------------------------------------------------------- axis views
TEST(Analytic, TetCubeAxisViewsPixelCentresOnEdgesAndVertices) {
  // 4 x 4 x 4 unit cubes, 6 Kuhn tets each. Along each axis the pixel centres
  // fall on vertices, on edges, on the cube faces (interior faces containing
  // the ray) and on the tets' diagonal faces x = y etc.
  zstest::Mesh m = zstest::tetCube(4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      double ra, ua;
      Camera cam = axisCamera(axis, sign, &ra, &ua);
      auto expect = [&](int i, int j) { return besideRays(cam, 32, 32, i, j, lo, hi, true); };
      checkBoth("tet cube, axis " + std::to_string(axis) + (sign > 0 ? "+" : "-"), m, cam, 32, 32, expect, 15 * 15);
    }
}

TEST(Analytic, TetCubeDiagonalViewEdgesProjectOntoPixelCentres) {
  // Looking along -(0, 3, 4)/5 with right = x and up' = (0, 0.8, -0.6): lattice
  // points project onto multiples of 0.2 in the image, so with 41 x 41 pixels
  // of 0.2 every row holds projected vertices and x-edges, and the columns at
  // integer x hold the projections of all edges in x = const planes.
  zstest::Mesh m = zstest::tetCube(4);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  Camera cam;
  cam.target[0] = 2, cam.target[1] = 2, cam.target[2] = 2;
  cam.eye[0] = 2, cam.eye[1] = 8, cam.eye[2] = 10;
  cam.up[0] = 0, cam.up[1] = 1, cam.up[2] = 0;
  cam.projection = Projection::Orthographic;
  cam.height = 8.2;
  auto expect = [&](int i, int j) { return besideRays(cam, 41, 41, i, j, lo, hi, false); };
  checkBoth("tet cube, direction -(0,3,4)/5", m, cam, 41, 41, expect, 19 * 19);
}

TEST(Analytic, HexGridAxisViews) {
  // Planar hexes: every quad is split along a diagonal, and the rays run along
  // the hexes' shared edges and faces.
  zstest::Mesh m = zstest::hexGrid(4, 0.0, 1);
  const double lo[3] = {0, 0, 0}, hi[3] = {4, 4, 4};
  for (int axis = 0; axis < 3; ++axis) {
    double ra, ua;
    Camera cam = axisCamera(axis, 1, &ra, &ua);
    auto expect = [&](int i, int j) { return besideRays(cam, 32, 32, i, j, lo, hi, true); };
    checkBoth("hex grid, axis " + std::to_string(axis), m, cam, 32, 32, expect, 15 * 15);
  }
}

TEST(Analytic, MixedMeshAxisViews) {
  // All four cell types, planar: [0,4]x[0,1]x[0,1] + [0,1]x[1,2]x[0,1] +
  // [2,3]x[1,2]x[0,1]. Pixel centres hit the pyramids' apex, the wedges'
  // diagonal quads and every shared quad and triangle edge-on.
  zstest::Mesh m = zstest::mixedMesh(0.0, 1);
  auto in = [](double x, double y, double z) {  // open unit boxes of the mesh
    int i = int(std::floor(x)), j = int(std::floor(y));
    return z > 0 && z < 1 && x > 0 && y > 0 && ((j == 0 && i < 4) || (j == 1 && (i == 0 || i == 2)));
  };
  // Along -z: L = 1 inside the footprint; on its boundary lines, either.
  {
    double ra, ua;
    Camera cam = axisCamera(2, 1, &ra, &ua);
    auto expect = [&](int i, int j) {
      double o[3], d[3];
      orthoRay(cam, 32, 32, i, j, o, d);
      Expect e;
      e.L = in(o[0], o[1], 0.5) ? 1 : 0;
      for (double dx : {-0.01, 0.01})
        for (double dy : {-0.01, 0.01}) {
          double L = in(o[0] + dx, o[1] + dy, 0.5) ? 1 : 0;
          if (L != e.L) e.alts.push_back(L);
        }
      return e;
    };
    checkBoth("mixed, axis z", m, cam, 32, 32, expect, 60);
  }
  // Along -x: 4 through the row of five cells, 2 through the two upper blocks.
  {
    double ra, ua;
    Camera cam = axisCamera(0, 1, &ra, &ua);
    auto expect = [&](int i, int j) {
      double o[3], d[3];
      orthoRay(cam, 32, 32, i, j, o, d);
      Expect e;
      double y = o[1], z = o[2];
      auto len = [&](double yy, double zz) {
        double L = 0;
        for (int c = 0; c < 4; ++c) L += in(c + 0.5, yy, zz) ? 1 : 0;
        return L;
      };
      e.L = len(y, z);
      for (double dy : {-0.01, 0.01})
        for (double dz : {-0.01, 0.01})
          if (len(y + dy, z + dz) != e.L) e.alts.push_back(len(y + dy, z + dz));
      return e;
    };
    checkBoth("mixed, axis x", m, cam, 32, 32, expect, 18);
  }
}

}  // namespace
