// Hostile cameras and transfer functions (issue 17): far orthographic eyes give
// the near eye's image, the stated limits refuse with messages that show the
// values, and the load report tells zero-volume and cancelling meshes apart.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "support/meshes.h"
#include "zsweep/limits.h"
#include "zsweep/zsweep.h"

using namespace zsweep;

namespace {

constexpr int kSize = 64;

TransferFunction rampTF(size_t n = 3) {
  TransferFunction tf;
  for (size_t i = 0; i < n; ++i) {
    const double s = double(i) / double(n - 1);
    tf.points.push_back({s, s, 0.5, 1 - s, 0.2 + 1.5 * s});
  }
  return tf;
}

// Renders mesh m (a 4x4x4 tet cube at the origin, scalars in [0, 1]) seen from
// the eye target - dir * dist; returns the 8-bit and the float image.
struct Image {
  std::vector<uint8_t> rgba8;
  std::vector<float> rgba;
};

Status renderFrom(Renderer& r, const double dir[3], double dist, double height, Image* out) {
  Camera c;
  const double target[3] = {2.1, 1.9, 2.05};
  for (int k = 0; k < 3; ++k) {
    c.target[k] = target[k];
    c.eye[k] = target[k] - dir[k] * dist;
  }
  c.up[0] = 0, c.up[1] = 0, c.up[2] = 1;
  if (std::fabs(dir[2]) > 0.9) c.up[1] = 1, c.up[2] = 0;
  c.projection = Projection::Orthographic;
  c.height = height;
  Status s = r.setCamera(c);
  if (!s.ok()) return s;
  s = r.render();
  if (!s.ok()) return s;
  const size_t n = size_t(kSize) * kSize * 4;
  out->rgba8.assign(r.rgba8(), r.rgba8() + n);
  out->rgba.assign(r.rgbaFloat(), r.rgbaFloat() + n);
  return s;
}

void setupScene(Renderer& r, const zstest::Mesh& m) {
  RenderOptions o;
  o.width = o.height = kSize;
  ASSERT_TRUE(r.setOptions(o).ok());
  ASSERT_TRUE(r.setMesh(m.input()).ok());
  ASSERT_TRUE(r.setTransferFunction(rampTF()).ok());
}

zstest::Mesh scene() {
  zstest::Mesh m = zstest::tetCube(4);
  m.setScalars([](double x, double y, double z) { return zstest::smoothField(x, y, z); });
  return m;
}

size_t litPixels(const Image& im) {
  size_t n = 0;
  for (size_t i = 3; i < im.rgba8.size(); i += 4) n += im.rgba8[i] > 0;
  return n;
}

}  // namespace

// The near eye: 1.5 bounding-sphere radii (3.46) from the target; the far
// ones up to 1e20 (the core refused only past ~2e25, and rendered wrong
// images from ~1e13 with the eye used as given).
TEST(FarOrthographicEye, GivesTheNearEyesImageBitForBit) {
  const double dirs[][3] = {{0, 0, 1}, {0.48, -0.6, 0.64}, {-0.267261241912424, 0.534522483824849, 0.801783725737273}};
  for (const auto& dir : dirs) {
    Renderer r;
    setupScene(r, scene());
    Image near;
    ASSERT_TRUE(renderFrom(r, dir, 5.2, 6.0, &near).ok());
    ASSERT_GT(litPixels(near), size_t(kSize * kSize / 4)) << "the mesh must fill much of the image";
    for (double dist : {1e3, 1e13, 1e16, 1e20, 1e99}) {
      Image far;
      Status s = renderFrom(r, dir, dist, 6.0, &far);
      ASSERT_TRUE(s.ok()) << dist << ": " << s.message;
      EXPECT_EQ(far.rgba8, near.rgba8) << "8-bit image differs at eye distance " << dist;
      EXPECT_EQ(0, std::memcmp(far.rgba.data(), near.rgba.data(), far.rgba.size() * sizeof(float)))
          << "float image differs at eye distance " << dist;
    }
  }
}

// An orthographic eye inside the mesh keeps its own t > 0 cut: half the cube.
TEST(FarOrthographicEye, AnEyeInsideTheMeshStillCutsIt) {
  Renderer r;
  setupScene(r, scene());
  const double dir[3] = {0, 0, 1};
  Image outside, inside;
  ASSERT_TRUE(renderFrom(r, dir, 50, 6.0, &outside).ok());
  ASSERT_TRUE(renderFrom(r, dir, 0.05, 6.0, &inside).ok());  // eye at z = 2.0, mid-cube
  EXPECT_NE(outside.rgba8, inside.rgba8);
  EXPECT_EQ(litPixels(outside), litPixels(inside));
}

TEST(CameraLimits, TinyUpVectorIsADirectionNotZero) {
  Camera c;
  c.eye[2] = 5;
  c.up[0] = 0, c.up[1] = 1e-300, c.up[2] = 0;
  Renderer r;
  Status s = r.setCamera(c);
  EXPECT_TRUE(s.ok()) << s.message;
  c.up[1] = 0;
  s = r.setCamera(c);
  EXPECT_EQ(s.code, StatusCode::InvalidCamera);
  EXPECT_NE(s.message.find("zero"), std::string::npos) << s.message;
}

TEST(CameraLimits, MessagesShowTheValues) {
  Renderer r;
  Camera c;
  c.eye[2] = 5;
  c.height = -1e-300;
  Status s = r.setCamera(c);
  EXPECT_EQ(s.code, StatusCode::InvalidCamera);
  EXPECT_NE(s.message.find("-1e-300"), std::string::npos) << s.message;
  c.projection = Projection::Perspective;
  c.fovy = 0.9e-6;
  s = r.setCamera(c);
  EXPECT_EQ(s.code, StatusCode::InvalidCamera);
  EXPECT_NE(s.message.find("9e-07"), std::string::npos) << s.message;
  c.fovy = limits::minFovyDegrees;
  EXPECT_TRUE(r.setCamera(c).ok());
}

// A height of 1e-300 is refused at render time naming the height, not "0.000000".
TEST(CameraLimits, TinyOrthographicHeightNamesItself) {
  Renderer r;
  setupScene(r, scene());
  const double dir[3] = {0, 0, 1};
  Image im;
  Status s = renderFrom(r, dir, 10, 1e-300, &im);
  EXPECT_EQ(s.code, StatusCode::InvalidCamera);
  EXPECT_NE(s.message.find("1e-300"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("0.000000"), std::string::npos) << s.message;
}

// The limit itself renders (its cost is printed); one more point is refused.
TEST(TransferFunctionLimit, AtTheLimitRendersPastItIsRefused) {
  const size_t n = size_t(limits::maxTransferFunctionPoints);
  Renderer r;
  setupScene(r, scene());
  TransferFunction tf = rampTF(n);
  ASSERT_TRUE(r.setTransferFunction(tf).ok());
  const double dir[3] = {0.48, -0.6, 0.64};
  Image im;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(renderFrom(r, dir, 20, 6.0, &im).ok());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ cost     ] %zu TF points, %dx%d: %.0f ms\n", n, kSize, kSize, ms);
  EXPECT_GT(litPixels(im), size_t(0));
  tf.points.push_back({2, 1, 1, 1, 1});
  Status s = r.setTransferFunction(tf);
  EXPECT_EQ(s.code, StatusCode::InvalidTransferFunction);
  EXPECT_NE(s.message.find(std::to_string(n + 1) + " points"), std::string::npos) << s.message;
}

// The core's load report of m (which must be accepted).
static LoadReport reportOf(const zstest::Mesh& m) {
  Renderer r;
  LoadReport rep;
  const Status s = r.setMesh(m.input(), &rep);
  EXPECT_TRUE(s.ok()) << s.message;
  return rep;
}

TEST(LoadReportVolumes, ConformingMeshEnclosesItsCells) {
  const LoadReport rep = reportOf(scene());
  EXPECT_NEAR(rep.cells_volume, 64.0, 1e-9);
  EXPECT_NEAR(rep.enclosed_volume, 64.0, 1e-9);
}

// Two copies of one cube: every face is shared, nothing is inside.
TEST(LoadReportVolumes, CellsThatOverlapAndCancelEncloseNothing) {
  zstest::Mesh m = zstest::tetCube(2);
  const size_t nc = m.numCells();
  for (size_t c = 0; c < nc; ++c) {
    m.types.push_back(m.types[c]);
    m.conn.insert(m.conn.end(), m.conn.begin() + long(4 * c), m.conn.begin() + long(4 * c + 4));
  }
  const LoadReport rep = reportOf(m);
  EXPECT_NEAR(rep.cells_volume, 16.0, 1e-9);
  EXPECT_NEAR(rep.enclosed_volume, 0.0, 1e-9);
}

TEST(LoadReportVolumes, FlatCellsHaveNoVolume) {
  zstest::Mesh m;
  for (int i = 0; i < 4; ++i) m.addPoint(i & 1, i >> 1, 0);
  m.addCell(10, {0, 1, 2, 3});
  const LoadReport rep = reportOf(m);
  EXPECT_EQ(rep.zero_volume_cells, 1u);
  EXPECT_EQ(rep.cells_volume, 0.0);
}
