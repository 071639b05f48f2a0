// Face tables of the four cell types (VTK vertex order) and the contract's
// split of quadrilaterals into triangles.
#pragma once

#include <cstdint>

namespace zsweep {

constexpr int kMaxCellVertices = 8;
constexpr int kMaxCellTriangles = 12;

struct CellFaces {
  int num_vertices;
  int num_faces;
  int face_size[6];
  int face[6][4];  // local vertex ids; VTK's tables, consistently oriented per type
};

// VTK's face tables (vtkTetra, vtkHexahedron, vtkWedge, vtkPyramid), in the
// header so that loops over cells of a known type unroll.
constexpr uint8_t kVtkTetra = 10;
inline constexpr CellFaces kTetraFaces = {4, 4, {3, 3, 3, 3}, {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 2, 1}}};
inline constexpr CellFaces kHexahedronFaces = {
    8, 6, {4, 4, 4, 4, 4, 4}, {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}};
inline constexpr CellFaces kWedgeFaces = {
    6, 5, {3, 3, 4, 4, 4}, {{0, 1, 2}, {3, 5, 4}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}}};
inline constexpr CellFaces kPyramidFaces = {
    5, 5, {4, 3, 3, 3, 3}, {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};

// Returns nullptr for an unknown VTK type id.
inline const CellFaces* cellFaces(uint8_t vtk_type) {
  switch (vtk_type) {
    case kVtkTetra: return &kTetraFaces;
    case 12: return &kHexahedronFaces;
    case 13: return &kWedgeFaces;
    case 14: return &kPyramidFaces;
    default: return nullptr;
  }
}

// Triangles of a cell with global vertex ids `v` (size num_vertices). A quad
// is split along the diagonal holding its vertex of smallest global id, so the
// two cells sharing a quad split it alike. Slot k of the output is stable for a
// given cell (two slots per quad, one per triangle face) so per-slot bit masks
// can refer to it. Returns the slot count; slots of a quad are 2q and 2q+1 in
// face order after the triangles it follows.
inline int cellTriangles(const CellFaces& cf, const uint32_t* v, uint32_t out[kMaxCellTriangles][3]) {
  int n = 0;
  for (int f = 0; f < cf.num_faces; ++f) {
    const int* lf = cf.face[f];
    if (cf.face_size[f] == 3) {
      out[n][0] = v[lf[0]];
      out[n][1] = v[lf[1]];
      out[n][2] = v[lf[2]];
      ++n;
      continue;
    }
    uint32_t a = v[lf[0]], b = v[lf[1]], c = v[lf[2]], d = v[lf[3]];
    uint32_t m = a < b ? a : b;
    m = m < c ? m : c;
    m = m < d ? m : d;
    if (m == a || m == c) {  // diagonal a-c
      out[n][0] = a;
      out[n][1] = b;
      out[n][2] = c;
      out[n + 1][0] = a;
      out[n + 1][1] = c;
      out[n + 1][2] = d;
    } else {  // diagonal b-d
      out[n][0] = a;
      out[n][1] = b;
      out[n][2] = d;
      out[n + 1][0] = b;
      out[n + 1][1] = c;
      out[n + 1][2] = d;
    }
    n += 2;
  }
  return n;
}

inline bool triangleCollapsed(const uint32_t t[3]) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

}  // namespace zsweep
