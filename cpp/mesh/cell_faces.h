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

// Returns nullptr for an unknown VTK type id.
const CellFaces* cellFaces(uint8_t vtk_type);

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
      out[n][0] = v[lf[0]]; out[n][1] = v[lf[1]]; out[n][2] = v[lf[2]];
      ++n;
      continue;
    }
    uint32_t a = v[lf[0]], b = v[lf[1]], c = v[lf[2]], d = v[lf[3]];
    uint32_t m = a < b ? a : b;
    m = m < c ? m : c;
    m = m < d ? m : d;
    if (m == a || m == c) {  // diagonal a-c
      out[n][0] = a; out[n][1] = b; out[n][2] = c;
      out[n + 1][0] = a; out[n + 1][1] = c; out[n + 1][2] = d;
    } else {  // diagonal b-d
      out[n][0] = a; out[n][1] = b; out[n][2] = d;
      out[n + 1][0] = b; out[n + 1][1] = c; out[n + 1][2] = d;
    }
    n += 2;
  }
  return n;
}

inline bool triangleCollapsed(const uint32_t t[3]) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

}  // namespace zsweep
