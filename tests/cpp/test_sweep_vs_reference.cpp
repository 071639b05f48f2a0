// zsweep::Renderer (integrator Exact) against the brute-force reference renderer:
// per channel, at most 2/255 and on average at most 0.1/255 over all pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "reference/reference.h"
#include "support/image_compare.h"
#include "support/meshes.h"
#include "support/sweep_render.h"

namespace {

using zsweep::Camera;
using zsweep::Projection;
using zsweep::RenderOptions;
using zsweep::TransferFunction;

constexpr int kMaxDiff = 2;        // 1/255 steps, any pixel and channel
constexpr double kMeanDiff = 0.1;  // 1/255 steps, mean over all pixels, per channel

// Three transfer functions with colour and opacity variation.
TransferFunction tfWarm(double scale) {
  TransferFunction tf;
  tf.points = {{0.0, 0.1, 0.1, 0.6, 0.2}, {0.45, 0.9, 0.5, 0.1, 2.0}, {1.0, 1.0, 1.0, 0.8, 0.6}};
  tf.scale = scale;
  return tf;
}

// Several breakpoints, one of them a step.
TransferFunction tfMany(double scale) {
  TransferFunction tf;
  tf.points = {{0.00, 0.0, 0.0, 0.0, 0.0}, {0.20, 0.2, 0.8, 0.3, 1.5}, {0.35, 0.9, 0.9, 0.2, 0.3},
               {0.50, 0.6, 0.1, 0.7, 3.0}, {0.50, 0.1, 0.5, 0.9, 0.6}, {0.65, 0.8, 0.3, 0.3, 2.0},
               {0.80, 1.0, 1.0, 1.0, 0.2}, {1.00, 0.3, 0.9, 0.9, 1.2}};
  tf.scale = scale;
  return tf;
}

TransferFunction tfBand(double scale) {
  TransferFunction tf;
  tf.points = {{0.3, 1.0, 0.2, 0.0, 0.1}, {0.55, 0.2, 1.0, 0.4, 2.5}, {0.7, 0.0, 0.3, 1.0, 0.4}};
  tf.scale = scale;
  return tf;
}

Camera makeCamera(const double eye[3], const double target[3], const double up[3], bool perspective, double size) {
  Camera c;
  for (int k = 0; k < 3; ++k) {
    c.eye[k] = eye[k];
    c.target[k] = target[k];
    c.up[k] = up[k];
  }
  c.projection = perspective ? Projection::Perspective : Projection::Orthographic;
  if (perspective)
    c.fovy = size;
  else
    c.height = size;
  return c;
}

using zstest::Rendered;

// Renders with both and checks the tolerances; returns the reference image.
zsref::Image compareWithReference(const std::string& name, const zstest::Mesh& mesh, const TransferFunction& tf,
                                  const Camera& cam, int W, int H, Rendered* sweep_out = nullptr) {
  RenderOptions opt;
  opt.width = W;
  opt.height = H;
  opt.integrator = zsweep::Integrator::Exact;
  zsref::Reference ref;
  std::string err;
  EXPECT_TRUE(ref.setMesh(mesh.input(), &err)) << err;
  zsref::Image want = ref.render(tf, cam, opt);
  Rendered got = zstest::renderSweep(mesh, tf, cam, opt);
  if (sweep_out) *sweep_out = got;
  if (!got.ok()) {
    ADD_FAILURE() << name << ": " << got.error;
    return want;
  }
  // The scene must show something for the comparison to mean anything.
  int visible = 0;
  for (int p = 0; p < W * H; ++p) visible += want.rgba8[4 * p + 3] > 12;
  EXPECT_GT(visible, W * H / 10) << name << ": too little of the mesh in view";

  zstest::ChannelStats s = zstest::compareRGBA8(got.rgba8.data(), want.rgba8.data(), W, H);
  double fmax = zstest::maxAbsDiff(got.rgba.data(), want.rgba.data(), W, H);
  std::printf("[ SvR      ] %-34s %dx%d, %d%% covered | %s | float max %.2e\n", name.c_str(), W, H,
              100 * visible / (W * H), s.str().c_str(), fmax);
  for (int c = 0; c < 4; ++c) {
    EXPECT_LE(s.max_diff[c], kMaxDiff) << name << " channel " << c << " worst pixel " << s.worst_pixel[c] % W << ","
                                       << s.worst_pixel[c] / W;
    EXPECT_LE(s.mean_diff[c], kMeanDiff) << name << " channel " << c;
  }
  if (s.maxAll() > kMaxDiff || s.meanMax() > kMeanDiff) {
    zstest::dumpPNG(name + "_sweep", got.rgba8.data(), W, H);
    zstest::dumpPNG(name + "_reference", want.rgba8.data(), W, H);
  }
  return want;
}

const double kUpZ[3] = {0, 0, 1};
const double kUpY[3] = {0, 1, 0};

// ---------------------------------------------------------------- Delaunay
TEST(SweepVsReference, DelaunaySeed11Oblique) {
  zstest::Mesh m = zstest::delaunayMesh(250, 11);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  const double eye[3] = {5.2, -3.1, 3.7}, tgt[3] = {1, 1, 1};
  compareWithReference("delaunay11_ortho_warm", m, tfWarm(0.8), makeCamera(eye, tgt, kUpZ, false, 3.4), 80, 80);
}

TEST(SweepVsReference, DelaunaySeed12ManyBreakpoints) {
  zstest::Mesh m = zstest::delaunayMesh(300, 12);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  const double eye[3] = {-2.5, 4.4, -1.9}, tgt[3] = {1.05, 0.95, 1.1}, up[3] = {0.3, 0.2, 1};
  compareWithReference("delaunay12_ortho_many", m, tfMany(0.9), makeCamera(eye, tgt, up, false, 3.2), 96, 72);
}

TEST(SweepVsReference, DelaunaySeed13BandPerspective) {
  zstest::Mesh m = zstest::delaunayMesh(250, 13);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  const double eye[3] = {4.1, 3.3, -2.6}, tgt[3] = {1, 1, 1};
  compareWithReference("delaunay13_persp_band", m, tfBand(1.4), makeCamera(eye, tgt, kUpY, true, 45), 72, 96);
}

TEST(SweepVsReference, DelaunayCameraInside) {
  zstest::Mesh m = zstest::delaunayMesh(250, 14);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  const double eye[3] = {1.05, 0.92, 1.13}, tgt[3] = {2.0, 1.6, 0.4};
  compareWithReference("delaunay14_inside_ortho", m, tfMany(1.5), makeCamera(eye, tgt, kUpZ, false, 1.1), 72, 72);
  compareWithReference("delaunay14_inside_persp", m, tfWarm(1.2), makeCamera(eye, tgt, kUpZ, true, 80), 72, 72);
}

// ---------------------------------------------------------------- structured
TEST(SweepVsReference, TunnelViewThroughTheTunnel) {
  zstest::Mesh m = zstest::tunnelMesh(6);  // block [0,6]^3, tunnel x, y in [2,4]
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  // Nearly along the tunnel: the centre looks through it, its walls show in
  // perspective around the opening.
  const double eye[3] = {3.3, 2.8, 13}, tgt[3] = {3, 3, 3};
  compareWithReference("tunnel_ortho", m, tfWarm(0.35), makeCamera(eye, tgt, kUpY, false, 8), 80, 80);
  compareWithReference("tunnel_persp", m, tfMany(0.35), makeCamera(eye, tgt, kUpY, true, 40), 80, 80);
  // Across the tunnel: rays leave the mesh and enter it again.
  const double eye2[3] = {12, 4.5, 5.2}, tgt2[3] = {3, 3, 3};
  compareWithReference("tunnel_across", m, tfBand(0.5), makeCamera(eye2, tgt2, kUpZ, false, 9), 80, 64);
}

TEST(SweepVsReference, WarpedHexGrid) {
  zstest::Mesh m = zstest::hexGrid(4, 0.2, 17);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  const double eye[3] = {9, 6.5, 7.5}, tgt[3] = {2, 2, 2};
  compareWithReference("hex_warped_ortho", m, tfMany(0.5), makeCamera(eye, tgt, kUpZ, false, 7.5), 80, 80);
  compareWithReference("hex_warped_persp", m, tfWarm(0.5), makeCamera(eye, tgt, kUpZ, true, 42), 80, 80);
}

TEST(SweepVsReference, MixedCellTypes) {
  zstest::Mesh m = zstest::mixedMesh(0.08, 23);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  for (uint8_t t : {10, 12, 13, 14}) ASSERT_NE(std::count(m.types.begin(), m.types.end(), t), 0);
  m.setScalars([](double x, double y, double z) { return 0.15 + 0.17 * x + 0.1 * y * y + 0.2 * z; });
  const double eye[3] = {5.5, -4, 4}, tgt[3] = {2, 1, 0.5};
  compareWithReference("mixed_ortho", m, tfMany(2.0), makeCamera(eye, tgt, kUpZ, false, 3.4), 96, 64);
  const double eye2[3] = {-2.5, 4.5, 3}, tgt2[3] = {2, 0.8, 0.5};
  compareWithReference("mixed_persp", m, tfWarm(2.0), makeCamera(eye2, tgt2, kUpZ, true, 34), 96, 64);
}

TEST(SweepVsReference, MixedCellTypesCameraInside) {
  zstest::Mesh m = zstest::mixedMesh(0.05, 29);
  m.setScalars([](double x, double y, double z) { return 0.1 + 0.2 * x + 0.15 * y + 0.1 * z; });
  // Inside the cube of pyramids and tets, looking along the row of cells.
  const double eye[3] = {1.3, 0.45, 0.55}, tgt[3] = {4, 0.6, 0.4};
  compareWithReference("mixed_inside_persp", m, tfMany(2.5), makeCamera(eye, tgt, kUpZ, true, 70), 64, 64);
  compareWithReference("mixed_inside_ortho", m, tfBand(2.5), makeCamera(eye, tgt, kUpZ, false, 0.8), 64, 64);
}

// ---------------------------------------------------------------- far from the origin
TEST(SweepVsReference, FarFromOrigin) {
  zstest::Mesh m = zstest::delaunayMesh(250, 31);
  ASSERT_TRUE(zstest::checkMesh(m).ok);
  const double off = 1e6;
  zstest::Mesh far = m;
  far.translate(off, off, off);
  const double eye[3] = {4.6, -2.9, 3.3}, tgt[3] = {1, 1, 1};
  const double eyeF[3] = {eye[0] + off, eye[1] + off, eye[2] + off};
  const double tgtF[3] = {tgt[0] + off, tgt[1] + off, tgt[2] + off};
  const TransferFunction tf = tfMany(1.0);
  for (bool persp : {false, true}) {
    double size = persp ? 40 : 3.2;
    std::string tag = persp ? "persp" : "ortho";
    Rendered near_img, far_img;
    zsref::Image refNear =
        compareWithReference("origin_" + tag, m, tf, makeCamera(eye, tgt, kUpZ, persp, size), 72, 72, &near_img);
    zsref::Image refFar =
        compareWithReference("offset1e6_" + tag, far, tf, makeCamera(eyeF, tgtF, kUpZ, persp, size), 72, 72, &far_img);
    ASSERT_EQ(near_img.rgba8.size(), far_img.rgba8.size());
    zstest::ChannelStats s = zstest::compareRGBA8(near_img.rgba8.data(), far_img.rgba8.data(), 72, 72);
    std::printf("[ SvR      ] sweep origin vs offset 1e6 (%s)     | %s\n", tag.c_str(), s.str().c_str());
    EXPECT_LE(s.maxAll(), kMaxDiff) << tag;
    zstest::ChannelStats r = zstest::compareRGBA8(refNear.rgba8.data(), refFar.rgba8.data(), 72, 72);
    EXPECT_LE(r.maxAll(), 1) << "reference itself moved with the offset (" << tag << ")";
  }
}

}  // namespace
