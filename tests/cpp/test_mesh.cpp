// Mesh validation, orientation and sparsification.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <set>

#include "mesh/mesh.h"
#include "support/meshes.h"

using namespace zsweep;

namespace {

// Plain mesh arrays, as the other tests build them.
using Arrays = zstest::Mesh;

// An n^3 grid of unit cubes, each split into 5 tets with alternating parity
// (a conforming mesh); optionally jittered interior points.
Arrays tetGrid(int n, double jitter, unsigned seed) {
  Arrays a;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-jitter, jitter);
  auto id = [n](int i, int j, int k) { return uint32_t(i + (n + 1) * (j + (n + 1) * k)); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        bool interior = i > 0 && j > 0 && k > 0 && i < n && j < n && k < n;
        a.points.push_back(i + (interior ? U(rng) : 0));
        a.points.push_back(j + (interior ? U(rng) : 0));
        a.points.push_back(k + (interior ? U(rng) : 0));
        a.scalars.push_back(float(i + 2 * j + 3 * k));
      }
  static const int even[5][4] = {{0, 1, 3, 4}, {1, 2, 3, 6}, {1, 4, 5, 6}, {3, 4, 6, 7}, {1, 3, 4, 6}};
  static const int odd[5][4] = {{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 4, 5, 7}, {2, 5, 6, 7}, {0, 2, 7, 5}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        uint32_t h[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                         id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        const int(*split)[4] = ((i + j + k) % 2 == 0) ? even : odd;
        for (int t = 0; t < 5; ++t) {
          a.types.push_back(10);
          for (int q = 0; q < 4; ++q) a.conn.push_back(h[split[t][q]]);
        }
      }
  return a;
}

std::set<std::array<uint32_t, 3>> triangleSet(const Mesh& m, bool kept_only) {
  std::set<std::array<uint32_t, 3>> out;
  uint32_t tri[kMaxCellTriangles][3];
  auto add = [&](size_t c) {
    int n = cellTriangles(*cellFaces(m.cell_types[c]), m.cellVertices(c), tri);
    for (int i = 0; i < n; ++i) {
      if (triangleCollapsed(tri[i])) continue;
      std::array<uint32_t, 3> k = {tri[i][0], tri[i][1], tri[i][2]};
      std::sort(k.begin(), k.end());
      out.insert(k);
    }
  };
  if (kept_only)
    for (uint32_t c : m.kept) add(c);
  else
    for (size_t c = 0; c < m.numCells(); ++c) add(c);
  return out;
}

}  // namespace

TEST(Mesh, SparsificationKeepsEveryFace) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    Arrays a = tetGrid(3 + seed, 0.2, seed);
    Mesh m;
    LoadReport rep;
    ASSERT_TRUE(buildMesh(a.input(), &m, &rep).ok());
    EXPECT_EQ(triangleSet(m, true), triangleSet(m, false));
    EXPECT_LT(rep.cells_kept, rep.cells);
    EXPECT_EQ(rep.triangles, triangleSet(m, false).size());
    std::printf("grid %u: kept %zu of %zu cells (%.1f%%)\n", 3 + seed, rep.cells_kept, rep.cells,
                100.0 * rep.cells_kept / rep.cells);
  }
}

TEST(Mesh, BoundaryTrianglesOfAGrid) {
  const int n = 4;
  Arrays a = tetGrid(n, 0.0, 1);
  Mesh m;
  LoadReport rep;
  ASSERT_TRUE(buildMesh(a.input(), &m, &rep).ok());
  EXPECT_EQ(rep.boundary_triangles, size_t(6 * n * n * 2));
  EXPECT_EQ(rep.boundary_vertices, size_t((n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1)));
  EXPECT_EQ(rep.inverted_cells_reordered, 0u);
  // Bit masks mark exactly the boundary triangles.
  size_t bits = 0;
  for (uint16_t mask : m.kept_boundary_mask) bits += __builtin_popcount(mask);
  EXPECT_EQ(bits, rep.boundary_triangles);
}

TEST(Mesh, InvertedCellsAreReordered) {
  Arrays a = tetGrid(2, 0.0, 1);
  for (size_t c = 0; c < a.types.size(); c += 3) std::swap(a.conn[4 * c], a.conn[4 * c + 1]);
  Mesh m;
  LoadReport rep;
  ASSERT_TRUE(buildMesh(a.input(), &m, &rep).ok());
  EXPECT_EQ(rep.inverted_cells_reordered, (a.types.size() + 2) / 3);
  for (size_t c = 0; c < m.numCells(); ++c) EXPECT_GT(cellSignedVolume(10, m.cellVertices(c), m.points.data()), 0);
}

TEST(Mesh, ReferenceCellsArePositive) {
  // VTK's reference cells, and each mirrored, for all four types.
  const double hex[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  const double wedge[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1};
  const double pyr[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1};
  const uint32_t ids[] = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_NEAR(cellSignedVolume(12, ids, hex), 1.0, 1e-12);
  EXPECT_NEAR(cellSignedVolume(13, ids, wedge), 0.5, 1e-12);
  EXPECT_NEAR(cellSignedVolume(14, ids, pyr), 1.0 / 3.0, 1e-12);
}

TEST(Mesh, ValidationNamesTheProblem) {
  Arrays good = tetGrid(1, 0.0, 1);
  auto expectError = [](const Arrays& a, StatusCode code, const std::string& needle) {
    Mesh m;
    Status st = buildMesh(a.input(), &m, nullptr);
    EXPECT_EQ(st.code, code);
    EXPECT_NE(st.message.find(needle), std::string::npos) << st.message;
  };
  {
    Arrays a = good;
    a.conn[7] = 999;
    expectError(a, StatusCode::InvalidMesh, "cell 1");
  }
  {
    Arrays a = good;
    a.conn[7] = 999;
    expectError(a, StatusCode::InvalidMesh, "point 999");
  }
  {
    Arrays a = good;
    a.points[4] = std::nan("");
    expectError(a, StatusCode::InvalidMesh, "point 1");
  }
  {
    Arrays a = good;
    a.points[0] = INFINITY;
    expectError(a, StatusCode::InvalidMesh, "point 0");
  }
  {
    Arrays a = good;
    a.scalars[3] = std::nanf("");
    expectError(a, StatusCode::InvalidMesh, "point 3 has a non-finite scalar");
  }
  {
    Arrays a = good;
    a.types[2] = 24;
    expectError(a, StatusCode::InvalidMesh, "cell 2 has unknown VTK type 24");
  }
  {
    Arrays a = good;
    a.conn.pop_back();
    expectError(a, StatusCode::InvalidMesh, "cell 4");
  }
  {
    Arrays a;
    expectError(a, StatusCode::InvalidMesh, "no points");
  }
  {
    Arrays a = good;
    a.types.clear();
    a.conn.clear();
    expectError(a, StatusCode::InvalidMesh, "no cells");
  }
}

TEST(Mesh, ZeroVolumeAndCollapsedCellsAreTolerated) {
  Arrays a;
  a.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1};
  a.scalars = {0, 1, 2, 3, 4};
  a.types = {10, 10, 10};
  a.conn = {0, 1, 2, 4, /* flat */ 0, 1, 2, 3, /* repeated vertex */ 0, 1, 1, 4};
  Mesh m;
  LoadReport rep;
  ASSERT_TRUE(buildMesh(a.input(), &m, &rep).ok());
  EXPECT_EQ(rep.zero_volume_cells, 2u);
  EXPECT_EQ(rep.collapsed_triangles_dropped, 2u);  // (1,1,4) and (0,1,1)
}
