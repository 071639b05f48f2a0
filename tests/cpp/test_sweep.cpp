// Behaviour of the sweep itself: the K threshold, order reuse, statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/meshes.h"
#include "zsweep/zsweep.h"

using namespace zsweep;

namespace {

// Plain mesh arrays, as the other tests build them.
using Scene = zstest::Mesh;

// The paper's pathological case: needles whose apex is met early in the sweep
// but whose faces cross the centre pixel only far behind, so the centre list
// cannot be flushed and K must double.
Scene needles(int n) {
  Scene sc;
  for (int i = 0; i < n; ++i) {
    uint32_t base = uint32_t(sc.scalars.size());
    double a = 2 * M_PI * i / n;
    // Apex far to the side, near the front.
    sc.points.insert(sc.points.end(), {8 * std::cos(a), 8 * std::sin(a), 0.01 * i});
    // Small base triangle around the view axis, far behind, one per depth.
    double z = 50 + 1.0 * i, r = 0.3;
    for (int k = 0; k < 3; ++k) {
      double b = a + 2 * M_PI * k / 3;
      sc.points.insert(sc.points.end(), {r * std::cos(b), r * std::sin(b), z});
    }
    for (int k = 0; k < 4; ++k) sc.scalars.push_back(float(k) / 3);
    sc.types.push_back(10);
    sc.conn.insert(sc.conn.end(), {base, base + 1, base + 2, base + 3});
  }
  return sc;
}

void setup(Renderer& r, const Scene& sc, int k, int size) {
  ASSERT_TRUE(r.setMesh(sc.input()).ok());
  TransferFunction tf;
  tf.points = {{0, 1, 0.5, 0, 0.05}, {1, 0, 0.5, 1, 0.2}};
  ASSERT_TRUE(r.setTransferFunction(tf).ok());
  RenderOptions o;
  o.width = o.height = size;
  o.initial_k = k;
  ASSERT_TRUE(r.setOptions(o).ok());
  Camera cam;
  cam.eye[0] = 0;
  cam.eye[1] = 0;
  cam.eye[2] = -10;
  cam.target[0] = 0;
  cam.target[1] = 0;
  cam.target[2] = 0;
  cam.height = 1.0;
  ASSERT_TRUE(r.setCamera(cam).ok());
}

}  // namespace

TEST(Sweep, ThresholdDoublesOnNeedlesAndImageIsUnchanged) {
  Scene sc = needles(64);
  Renderer a, b;
  setup(a, sc, 4, 16);
  setup(b, sc, 1 << 20, 16);
  ASSERT_TRUE(a.render().ok());
  ASSERT_TRUE(b.render().ok());
  EXPECT_GT(a.stats().threshold_doublings, 0u);
  EXPECT_GT(a.stats().final_k, 4u);
  EXPECT_EQ(b.stats().threshold_doublings, 0u);
  EXPECT_GT(a.stats().max_list_length, 32u);
  size_t n = 16 * 16 * 4, differing = 0, lit = 0;
  for (size_t i = 0; i < n; ++i) {
    differing += a.rgbaFloat()[i] != b.rgbaFloat()[i];
    lit += i % 4 == 3 && a.rgbaFloat()[i] > 0.01f;
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(lit, 0u);
  std::printf("needles: K 4 -> %u after %u doublings, max list %u\n", a.stats().final_k, a.stats().threshold_doublings,
              a.stats().max_list_length);
}

TEST(Sweep, OrderReuseGivesTheSameImage) {
  Scene sc = needles(20);
  Renderer a, b;
  setup(a, sc, 16, 32);
  setup(b, sc, 16, 32);
  RenderOptions o;
  o.width = o.height = 32;
  o.reuse_order = false;
  ASSERT_TRUE(b.setOptions(o).ok());
  ASSERT_TRUE(a.render().ok());
  Camera cam;
  cam.eye[0] = 0.1;
  cam.eye[1] = 0;
  cam.eye[2] = -10;
  cam.height = 1.0;
  ASSERT_TRUE(a.setCamera(cam).ok());
  ASSERT_TRUE(b.setCamera(cam).ok());
  ASSERT_TRUE(a.render().ok());
  ASSERT_TRUE(b.render().ok());
  EXPECT_TRUE(a.stats().order_reused);
  EXPECT_FALSE(b.stats().order_reused);
  for (size_t i = 0; i < 32 * 32 * 4; ++i) ASSERT_EQ(a.rgba8()[i], b.rgba8()[i]);
}

TEST(Sweep, ErrorsKeepThePreviousState) {
  Scene sc = needles(8);
  Renderer r;
  setup(r, sc, 16, 16);
  ASSERT_TRUE(r.render().ok());
  std::vector<uint8_t> before(r.rgba8(), r.rgba8() + 16 * 16 * 4);
  Scene bad = sc;
  bad.conn[5] = 12345;
  EXPECT_EQ(r.setMesh(bad.input()).code, StatusCode::InvalidMesh);
  TransferFunction tf;
  tf.points = {{1, 0, 0, 0, 1}, {0, 0, 0, 0, 1}};
  EXPECT_EQ(r.setTransferFunction(tf).code, StatusCode::InvalidTransferFunction);
  Camera cam;
  cam.eye[0] = cam.target[0];
  cam.eye[1] = cam.target[1];
  cam.eye[2] = cam.target[2];
  EXPECT_EQ(r.setCamera(cam).code, StatusCode::InvalidCamera);
  ASSERT_TRUE(r.render().ok());
  for (size_t i = 0; i < before.size(); ++i) ASSERT_EQ(before[i], r.rgba8()[i]);
}

TEST(Sweep, RenderWithoutMeshIsAnError) {
  Renderer r;
  EXPECT_EQ(r.render().code, StatusCode::NoMesh);
}

TEST(Sweep, MemoryBudgetRefusesWithTheEstimateAndKeepsTheImage) {
  Scene sc = needles(8);
  Renderer r;
  setup(r, sc, 16, 64);
  ASSERT_TRUE(r.render().ok());
  std::vector<uint8_t> before(r.rgba8(), r.rgba8() + 64 * 64 * 4);
  const double need = r.estimateRenderMemory();
  EXPECT_GT(need, double(r.stats().peak_memory_bytes)) << "the estimate must be an upper bound";
  RenderOptions o;
  o.width = o.height = 64;
  o.memory_budget_bytes = need / 2;
  ASSERT_TRUE(r.setOptions(o).ok());
  Status st = r.render();
  EXPECT_EQ(st.code, StatusCode::OutOfMemory);
  EXPECT_NE(st.message.find("memory budget"), std::string::npos) << st.message;
  for (size_t i = 0; i < before.size(); ++i) ASSERT_EQ(before[i], r.rgba8()[i]);
  o.memory_budget_bytes = need * 1.01;
  ASSERT_TRUE(r.setOptions(o).ok());
  EXPECT_TRUE(r.render().ok());
}

// What the renderer keeps between frames for the mesh and the TF (visibility,
// the vertices' TF intervals) follows a new TF and a new mesh: the frame after
// each change is the one a fresh renderer gives.
TEST(Sweep, ChangingTheTFOrTheMeshGivesAFreshRenderersImage) {
  const zstest::Mesh m1 = zstest::tetCube(6), m2 = zstest::delaunayMesh(300, 5);
  TransferFunction t1, t2;
  t1.points = {{0.2, 1, 0, 0, 0.5}, {0.9, 0, 1, 0, 2.0}};
  t2.points = {{0.1, 0, 0, 1, 1.0}, {0.5, 1, 1, 0, 0.0}, {0.5, 1, 0, 1, 3.0}, {1.5, 0, 1, 1, 1.0}};
  RenderOptions o;
  o.width = o.height = 48;
  Camera cam;
  cam.eye[0] = 9;
  cam.eye[1] = 7;
  cam.eye[2] = -8;
  cam.target[0] = 2;
  cam.target[1] = 2;
  cam.target[2] = 2;
  cam.projection = Projection::Perspective;
  cam.fovy = 40;
  auto prepare = [&](Renderer& f, const zstest::Mesh& m, const TransferFunction& tf) {
    EXPECT_TRUE(f.setMesh(m.input()).ok());
    EXPECT_TRUE(f.setTransferFunction(tf).ok());
    EXPECT_TRUE(f.setOptions(o).ok());
    EXPECT_TRUE(f.setCamera(cam).ok());
    EXPECT_TRUE(f.render().ok());
  };
  auto fresh = [&](const zstest::Mesh& m, const TransferFunction& tf) {
    Renderer f;
    prepare(f, m, tf);
    return std::vector<float>(f.rgbaFloat(), f.rgbaFloat() + 48 * 48 * 4);
  };
  Renderer r;
  prepare(r, m1, t1);
  const std::vector<float> first(r.rgbaFloat(), r.rgbaFloat() + 48 * 48 * 4);
  ASSERT_TRUE(r.setTransferFunction(t2).ok());
  ASSERT_TRUE(r.render().ok());
  const std::vector<float> want2 = fresh(m1, t2);
  int lit = 0, changed = 0;
  for (size_t i = 0; i < want2.size(); ++i) {
    ASSERT_EQ(r.rgbaFloat()[i], want2[i]) << "after the TF change, value " << i;
    lit += i % 4 == 3 && want2[i] > 0.01f;
    changed += first[i] != want2[i];
  }
  EXPECT_GT(lit, 100);      // the view shows the mesh
  EXPECT_GT(changed, 100);  // and the new TF changes it
  ASSERT_TRUE(r.setMesh(m2.input()).ok());
  ASSERT_TRUE(r.render().ok());
  const std::vector<float> want3 = fresh(m2, t2);
  for (size_t i = 0; i < want3.size(); ++i)
    ASSERT_EQ(r.rgbaFloat()[i], want3[i]) << "after the mesh change, value " << i;
}
