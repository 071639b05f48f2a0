// Meshes of the stiff and extreme suite (tests/cpp/test_stiff.cpp): rectilinear
// grids with arbitrary coordinates along each axis (so a layer can be 1e-9
// thick, or of zero thickness), split into Kuhn tets or kept as hexahedra, and a
// grid whose points on one plane are duplicated (a seam of coincident boundary
// faces inside the volume, as in the LOx post). Header-only: tests/cpp/CMakeLists
// compiles tests/cpp/*.cpp, reference/ and support/ only.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "support/meshes.h"

namespace zsstiff {

inline std::vector<double> range(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i <= n; ++i) v.push_back(lo + (hi - lo) * i / n);
  return v;
}

struct Grid {
  std::vector<double> xs, ys, zs;
  // Point of the seam copy: points with x index == seam get a second id used
  // by the cells on the +x side (-1: no seam).
  int seam = -1;
};

namespace detail {

inline double det3(const double* a, const double* b, const double* c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// Ids of the grid points (and, for a seam, of their copies).
struct Ids {
  int nx, ny, nz;
  std::vector<uint32_t> base, copy;
  uint32_t at(int i, int j, int k, bool plus_side) const {
    size_t q = static_cast<size_t>(i) + (nx + 1) * (j + static_cast<size_t>(ny + 1) * k);
    return plus_side && copy[q] != UINT32_MAX ? copy[q] : base[q];
  }
};

inline Ids addPoints(const Grid& g, zstest::Mesh& m) {
  Ids ids;
  ids.nx = static_cast<int>(g.xs.size()) - 1;
  ids.ny = static_cast<int>(g.ys.size()) - 1;
  ids.nz = static_cast<int>(g.zs.size()) - 1;
  for (int k = 0; k <= ids.nz; ++k)
    for (int j = 0; j <= ids.ny; ++j)
      for (int i = 0; i <= ids.nx; ++i) ids.base.push_back(m.addPoint(g.xs[i], g.ys[j], g.zs[k]));
  ids.copy.assign(ids.base.size(), UINT32_MAX);
  if (g.seam > 0 && g.seam < ids.nx)
    for (int k = 0; k <= ids.nz; ++k)
      for (int j = 0; j <= ids.ny; ++j) {
        size_t q = static_cast<size_t>(g.seam) + (ids.nx + 1) * (j + static_cast<size_t>(ids.ny + 1) * k);
        ids.copy[q] = m.addPoint(g.xs[g.seam], g.ys[j], g.zs[k]);
      }
  return ids;
}

}  // namespace detail

// Each grid cell as 6 Kuhn tets around its v000-v111 diagonal (conforming
// across cells, positively oriented where the cell has volume).
inline zstest::Mesh gridTets(const Grid& g) {
  zstest::Mesh m;
  detail::Ids ids = detail::addPoints(g, m);
  const int paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
  for (int k = 0; k < ids.nz; ++k)
    for (int j = 0; j < ids.ny; ++j)
      for (int i = 0; i < ids.nx; ++i) {
        const bool plus = g.seam >= 0 && i >= g.seam;
        uint32_t v[8];
        for (int q = 0; q < 8; ++q) v[q] = ids.at(i + (q & 1), j + ((q >> 1) & 1), k + ((q >> 2) & 1), plus);
        for (const auto& p : paths) {
          uint32_t a = v[0], b = v[p[0]], c = v[p[1]], d = v[7];
          double e[3][3];
          for (int r = 0; r < 3; ++r) {
            const uint32_t w = r == 0 ? b : r == 1 ? c : d;
            for (int x = 0; x < 3; ++x) e[r][x] = m.points[3 * w + x] - m.points[3 * a + x];
          }
          if (detail::det3(e[0], e[1], e[2]) < 0) std::swap(b, c);
          m.addCell(10, {a, b, c, d});
        }
      }
  return m;
}

// Each grid cell as one hexahedron (VTK order).
inline zstest::Mesh gridHexes(const Grid& g) {
  zstest::Mesh m;
  detail::Ids ids = detail::addPoints(g, m);
  for (int k = 0; k < ids.nz; ++k)
    for (int j = 0; j < ids.ny; ++j)
      for (int i = 0; i < ids.nx; ++i) {
        const bool plus = g.seam >= 0 && i >= g.seam;
        auto id = [&](int a, int b, int c) { return ids.at(i + a, j + b, k + c, plus); };
        m.addCell(12, {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0), id(0, 0, 1), id(1, 0, 1), id(1, 1, 1),
                       id(0, 1, 1)});
      }
  return m;
}

// The paper's pathological case for K (as in test_sweep.cpp): n needles whose
// apex lies far to the side near the front and whose small base sits on the
// view axis far behind, one per depth, so the centre pixel's list cannot be
// flushed early.
inline zstest::Mesh needles(int n) {
  zstest::Mesh m;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    double a = 2 * pi * i / n;
    uint32_t apex = m.addPoint(8 * std::cos(a), 8 * std::sin(a), 0.01 * i);
    uint32_t b[3];
    for (int k = 0; k < 3; ++k) {
      double t = a + 2 * pi * k / 3;
      b[k] = m.addPoint(0.3 * std::cos(t), 0.3 * std::sin(t), 50 + 1.0 * i);
    }
    double e[3][3];
    const uint32_t w[3] = {b[0], b[1], b[2]};
    for (int r = 0; r < 3; ++r)
      for (int x = 0; x < 3; ++x) e[r][x] = m.points[3 * w[r] + x] - m.points[3 * apex + x];
    if (detail::det3(e[0], e[1], e[2]) < 0)
      m.addCell(10, {apex, b[1], b[0], b[2]});
    else
      m.addCell(10, {apex, b[0], b[1], b[2]});
  }
  return m;
}

}  // namespace zsstiff
