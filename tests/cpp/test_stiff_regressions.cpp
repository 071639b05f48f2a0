// Renderer failures found by the stiff and extreme suite (test_stiff.cpp),
// kept as regression tests now that cpp/sweep passes them (an eye exactly on
// an inner vertex or face found no cell; a ray near a crease of the boundary
// was counted inside with 1/256-pixel snapping). Uniform tau and colour in a box of
// Kuhn tets: every pixel must be alpha = 1 - exp(-tau L), colour = c alpha,
// within the contract's 1e-4, L the ray's path through the box (t > 0). The
// brute-force reference meets it on every pixel of these scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "reference/reference.h"
#include "stiff/stiff_meshes.h"
#include "support/analytic.h"
#include "support/sweep_render.h"

namespace {

const double kColour[3] = {0.9, 0.55, 0.2};

zsweep::TransferFunction uniformTF(double tau) {
  zsweep::TransferFunction tf;
  tf.points = {{0.5, kColour[0], kColour[1], kColour[2], tau}};
  return tf;
}

// Checks every pixel of the sweep (and, as a control, of the reference) against
// the closed form; reports the first failing pixel of the sweep.
void checkBox(const std::string& name, int n, const zsweep::Camera& cam, double tau, int W, int H) {
  zstest::Mesh m = zsstiff::gridTets({zsstiff::range(0, n, n), zsstiff::range(0, n, n), zsstiff::range(0, n, n)});
  m.setScalars([](double x, double y, double z) { return 0.1 * x + 0.05 * y + 0.02 * z; });
  zsweep::RenderOptions opt;
  opt.width = W;
  opt.height = H;
  zstest::Rendered got = zstest::renderSweep(m, uniformTF(tau), cam, opt);
  ASSERT_TRUE(got.ok()) << got.error;
  zsref::Reference ref;
  ASSERT_TRUE(ref.setMesh(m.input()));
  zsref::Image want_ref = ref.render(uniformTF(tau), cam, opt);
  const double lo[3] = {0, 0, 0}, hi[3] = {double(n), double(n), double(n)};
  int bad = 0, bad_ref = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      double o[3], d[3], t0, t1;
      zsref::pixelRay(cam, W, H, i, j, o, d);
      const double L = zstest::clipBox(o, d, lo, hi, 0, &t0, &t1) ? t1 - t0 : 0.0;
      const double a = -std::expm1(-tau * L);
      const size_t p = 4 * (static_cast<size_t>(j) * W + i);
      double err = 0, err_ref = 0;
      for (int c = 0; c < 4; ++c) {
        const double w = c < 3 ? kColour[c] * a : a;
        err = std::max(err, std::fabs(got.rgba[p + c] - w));
        err_ref = std::max(err_ref, std::fabs(want_ref.rgba[p + c] - w));
      }
      bad_ref += err_ref > 1e-4;
      if (err > 1e-4 && bad++ == 0)
        ADD_FAILURE() << name << ": pixel " << i << "," << j << ": L " << L << ", alpha want " << a << ", sweep "
                      << got.rgba[p + 3] << " (reference " << want_ref.rgba[p + 3] << ")";
    }
  std::printf("%s: %d of %d pixels beyond 1e-4 (reference: %d)\n", name.c_str(), bad, W * H, bad_ref);
  EXPECT_EQ(bad, 0) << name;
  EXPECT_EQ(bad_ref, 0) << name << ": the closed form or the reference is wrong here";
}

zsweep::Camera cam(const double eye[3], const double tgt[3], bool persp, double size) {
  zsweep::Camera c;
  for (int k = 0; k < 3; ++k) {
    c.eye[k] = eye[k];
    c.target[k] = tgt[k];
    c.up[k] = k == 2 ? 1 : 0;
  }
  c.projection = persp ? zsweep::Projection::Perspective : zsweep::Projection::Orthographic;
  if (persp)
    c.fovy = size;
  else
    c.height = size;
  return c;
}

// The eye exactly on a mesh vertex inside the volume: most pixels come out
// empty (alpha 0) instead of ~0.86. Seen: 1017 of 1600 pixels, e.g. (2,0).
TEST(StiffRegressions, EyeExactlyOnAnInnerVertex) {
  const double eye[3] = {2, 2, 2}, tgt[3] = {3.9, 3.1, 2.4};
  checkBox("eye on the inner vertex (2,2,2) of a 4^3 grid", 4, cam(eye, tgt, true, 80), 0.7, 40, 40);
}

// The eye exactly on an interior face (the plane y = 2 of the grid): every
// pixel comes out empty. Seen: 1600 of 1600, e.g. (0,0) alpha 0 instead of 0.885.
TEST(StiffRegressions, EyeExactlyOnAnInnerFace) {
  const double eye[3] = {1.5, 2, 1.25}, tgt[3] = {3.9, 3.1, 2.4};
  checkBox("eye on an inner face (y = 2) of a 4^3 grid", 4, cam(eye, tgt, true, 80), 0.7, 40, 40);
}

// Two pixels whose rays enter the box through the face x = 3 within ~6e-4 of
// its edge with the face z = 3 (both front-facing): alpha 0.3427954 instead of
// 0.3426868 (L = 0.839189), 1.09e-4 over; the same with hexahedra, with a
// transfer function of one point or several, and with height 5.6001.
TEST(StiffRegressions, RayNearTheCreaseOfTwoBoundaryFaces) {
  const double eye[3] = {7.3, -5.1, 6.2}, tgt[3] = {1.5, 1.5, 1.5};
  checkBox("3^3 grid, ortho, pixels (32,11) and (7,28)", 3, cam(eye, tgt, false, 5.6), 0.5, 40, 40);
}

}  // namespace
