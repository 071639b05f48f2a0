// Leaving out what the scene does not need changes nothing in the image:
// invisible cells, off-screen cells, and tiles split across threads.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "support/meshes.h"
#include "zsweep/zsweep.h"

using namespace zsweep;

namespace {

struct Result {
  std::vector<float> rgba;
  RenderStats stats;
};

Result renderWith(const zstest::Mesh& mesh, const TransferFunction& tf, const Camera& cam, bool skip, int threads,
                  int size = 96) {
  Renderer r;
  EXPECT_TRUE(r.setMesh(mesh.input()).ok());
  EXPECT_TRUE(r.setTransferFunction(tf).ok());
  RenderOptions o;
  o.width = o.height = size;
  o.skip_invisible = skip;
  o.threads = threads;
  EXPECT_TRUE(r.setOptions(o).ok());
  EXPECT_TRUE(r.setCamera(cam).ok());
  EXPECT_TRUE(r.render().ok());
  Result res;
  res.rgba.assign(r.rgbaFloat(), r.rgbaFloat() + size * size * 4);
  res.stats = r.stats();
  return res;
}

Camera oblique(double cx, double cy, double cz, double dist, double height, bool persp) {
  Camera c;
  c.target[0] = cx;
  c.target[1] = cy;
  c.target[2] = cz;
  c.eye[0] = cx + 0.6 * dist;
  c.eye[1] = cy + 0.5 * dist;
  c.eye[2] = cz + 0.62 * dist;
  c.height = height;
  if (persp) {
    c.projection = Projection::Perspective;
    c.fovy = 35;
  }
  return c;
}

// Opaque only over a narrow band of the scalar range: most cells invisible.
TransferFunction narrowBand(double lo, double hi) {
  TransferFunction tf;
  const double a = lo + 0.55 * (hi - lo), b = lo + 0.65 * (hi - lo);
  tf.points = {{lo, 0, 0, 0, 0},
               {a, 0.2, 0.4, 0.9, 0},
               {0.5 * (a + b), 0.9, 0.8, 0.2, 6},
               {b, 0.9, 0.1, 0.1, 0},
               {hi, 1, 1, 1, 0}};
  return tf;
}

void expectIdentical(const Result& a, const Result& b, const char* what) {
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  size_t diff = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) diff += std::memcmp(&a.rgba[i], &b.rgba[i], sizeof(float)) != 0;
  EXPECT_EQ(diff, 0u) << what;
}

double range(const zstest::Mesh& m, bool hi) {
  float v = m.scalars[0];
  for (float s : m.scalars) v = hi ? std::max(v, s) : std::min(v, s);
  return v;
}

}  // namespace

TEST(Skipping, InvisibleCellsLeaveTheImageUnchanged) {
  std::vector<std::pair<const char*, zstest::Mesh>> meshes;
  meshes.push_back({"delaunay", zstest::delaunayMesh(400, 11)});
  meshes.push_back({"hex grid", zstest::hexGrid(12, 0.05, 2)});
  meshes.push_back({"warped hexes", zstest::hexGrid(6, 0.15, 5)});
  meshes.push_back({"tunnel", zstest::tunnelMesh(6)});
  meshes.push_back({"mixed", zstest::mixedMesh(0.05, 3)});
  for (auto& [name, mesh] : meshes) {
    const double lo = range(mesh, false), hi = range(mesh, true);
    TransferFunction tf = narrowBand(lo, hi);
    double b[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
    for (size_t i = 0; i < mesh.numPoints(); ++i)
      for (int k = 0; k < 3; ++k) {
        b[2 * k] = std::min(b[2 * k], mesh.points[3 * i + k]);
        b[2 * k + 1] = std::max(b[2 * k + 1], mesh.points[3 * i + k]);
      }
    const double ext = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
    for (bool persp : {false, true}) {
      Camera cam = oblique(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]), 3 * ext, 1.8 * ext, persp);
      Result full = renderWith(mesh, tf, cam, false, 1);
      Result skip = renderWith(mesh, tf, cam, true, 1);
      expectIdentical(full, skip, name);
      EXPECT_EQ(full.stats.faces_skipped_invisible, 0u);
      // The four-type mesh is too small to hold two adjacent invisible cells.
      if (std::string(name) != "mixed") EXPECT_GT(skip.stats.faces_skipped_invisible, 0u) << name;
      std::printf("%s%s: %llu of %llu kept cells and %llu faces left out as invisible\n", name,
                  persp ? " (perspective)" : "", (unsigned long long)skip.stats.cells_skipped_invisible,
                  (unsigned long long)skip.stats.cells_kept, (unsigned long long)skip.stats.faces_skipped_invisible);
      double lit = 0;
      for (size_t i = 3; i < skip.rgba.size(); i += 4) lit += skip.rgba[i];
      EXPECT_GT(lit, 0.5) << name << ": the visible band must show";
    }
  }
}

TEST(Skipping, OffscreenCellsLeaveTheImageUnchanged) {
  zstest::Mesh mesh = zstest::delaunayMesh(500, 4);
  TransferFunction tf;
  tf.points = {{0, 0.1, 0.3, 0.9, 0.5}, {1, 0.9, 0.3, 0.1, 2}};
  // Zoomed on one corner: most of the mesh lies outside the image.
  Camera cam = oblique(0.3, 0.3, 0.3, 6, 0.5, false);
  Result full = renderWith(mesh, tf, cam, false, 1);
  Result skip = renderWith(mesh, tf, cam, true, 1);
  expectIdentical(full, skip, "zoomed");
  EXPECT_GT(skip.stats.cells_skipped_offscreen, skip.stats.cells_kept / 4);
}

TEST(Skipping, ThreadsGiveTheSameImage) {
  zstest::Mesh mesh = zstest::mixedMesh(0.05, 9);
  TransferFunction tf;
  tf.points = {{0, 0.1, 0.3, 0.9, 0.8}, {0.5, 0.9, 0.9, 0.9, 2}, {1, 0.9, 0.3, 0.1, 4}};
  Camera cam = oblique(1, 1, 1, 6, 3, true);
  Result one = renderWith(mesh, tf, cam, true, 1, 200);
  Result two = renderWith(mesh, tf, cam, true, 2, 200);
  Result four = renderWith(mesh, tf, cam, true, 4, 200);
  expectIdentical(one, two, "2 threads");
  expectIdentical(one, four, "4 threads");
  EXPECT_EQ(one.stats.intersections, four.stats.intersections);
#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
  EXPECT_EQ(two.stats.threads_used, 2u);
#else
  EXPECT_EQ(two.stats.threads_used, 1u);  // a WASM build without pthreads renders on the calling thread
#endif
}
