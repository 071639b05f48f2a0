// zsref::renderTiled gives Reference::render's image bit for bit (float and
// 8-bit), on small meshes where Reference::render is cheap: tetrahedra, mixed
// cells, perspective with the eye inside the mesh (cells straddling the eye
// plane), a background, and tiles small enough that many cuts cross cells.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "reference/reference.h"
#include "reference/reference_tiled.h"
#include "support/meshes.h"

namespace {

zsweep::Camera camera(const double eye[3], const double target[3], bool perspective, double size) {
  zsweep::Camera c;
  for (int k = 0; k < 3; ++k) {
    c.eye[k] = eye[k];
    c.target[k] = target[k];
    c.up[k] = k == 2 ? 1 : 0;
  }
  c.projection = perspective ? zsweep::Projection::Perspective : zsweep::Projection::Orthographic;
  if (perspective)
    c.fovy = size;
  else
    c.height = size;
  return c;
}

zsweep::TransferFunction tf() {
  zsweep::TransferFunction t;
  t.points = {
      {0.1, 0.2, 0.4, 0.9, 0.3}, {0.4, 0.9, 0.6, 0.1, 2.5}, {0.4, 0.3, 0.9, 0.4, 0.8}, {0.9, 1.0, 0.2, 0.2, 1.6}};
  return t;
}

void expectSame(const std::string& name, const zstest::Mesh& mesh, const zsweep::Camera& cam, int W, int H, int tile,
                int threads, const double bg[3] = nullptr) {
  zsweep::RenderOptions opt;
  opt.width = W;
  opt.height = H;
  if (bg)
    for (int k = 0; k < 3; ++k) opt.background[k] = bg[k];
  zsref::Reference ref;
  std::string err;
  ASSERT_TRUE(ref.setMesh(mesh.input(), &err)) << err;
  const zsref::Image want = ref.render(tf(), cam, opt);
  zsref::TiledOptions topt;
  topt.tile = tile;
  topt.threads = threads;
  zsref::Image got;
  zsref::TiledStats st;
  ASSERT_TRUE(zsref::renderTiled(mesh.input(), tf(), cam, opt, topt, &got, &st, &err)) << err;
  ASSERT_EQ(got.rgba.size(), want.rgba.size());
  size_t differ = 0, lit = 0, first = 0;
  for (size_t i = 0; i < want.rgba.size(); ++i) {
    if (std::memcmp(&got.rgba[i], &want.rgba[i], sizeof(float)) != 0 || got.rgba8[i] != want.rgba8[i]) {
      if (differ++ == 0) first = i;
    }
    lit += i % 4 == 3 && want.rgba[i] > 0.05f;
  }
  std::printf("[ tiled    ] %-26s %dx%d tile %d: %zu tiles, %zu cell-tile pairs, %zu values differ\n", name.c_str(), W,
              H, tile, st.tiles, st.cell_tile_pairs, differ);
  EXPECT_GT(st.tiles, 1u) << name << ": the test needs several tiles";
  EXPECT_GT(lit, static_cast<size_t>(W) * H / 10) << name << ": too little of the mesh in view";
  EXPECT_EQ(differ, 0u) << name << ": first difference at pixel " << first / 4 << " channel " << first % 4 << ": tiled "
                        << got.rgba[first] << ", render " << want.rgba[first];
}

TEST(ReferenceTiled, DelaunayOrthographicAndPerspective) {
  zstest::Mesh m = zstest::delaunayMesh(220, 41);
  m.setScalars(zstest::smoothField);
  const double eye[3] = {5.1, -3.3, 3.9}, tgt[3] = {1, 1, 1};
  expectSame("delaunay_ortho", m, camera(eye, tgt, false, 3.3), 61, 47, 9, 1);
  expectSame("delaunay_persp", m, camera(eye, tgt, true, 42), 56, 56, 15, 2);
}

TEST(ReferenceTiled, MixedCellsWithBackground) {
  zstest::Mesh m = zstest::mixedMesh(0.07, 43);
  m.setScalars([](double x, double y, double z) { return 0.1 + 0.18 * x + 0.12 * y + 0.2 * z; });
  const double eye[3] = {5.5, -4, 4}, tgt[3] = {2, 1, 0.5}, bg[3] = {0.2, 0.5, 0.9};
  expectSame("mixed_ortho_bg", m, camera(eye, tgt, false, 3.4), 72, 48, 11, 2, bg);
}

TEST(ReferenceTiled, EyeInsideTheMesh) {
  // Cells around the eye straddle the eye plane: their boxes are the whole image.
  zstest::Mesh m = zstest::tetCube(4);
  m.setScalars([](double x, double y, double z) { return 0.05 + 0.2 * x + 0.1 * y * 0.5 + 0.05 * z; });
  const double eye[3] = {1.7, 2.2, 1.9}, tgt[3] = {3.5, 2.9, 2.6};
  expectSame("inside_persp", m, camera(eye, tgt, true, 75), 48, 48, 17, 2);
}

}  // namespace
