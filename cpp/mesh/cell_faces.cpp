#include "mesh/cell_faces.h"

#include "zsweep/zsweep.h"

namespace zsweep {

namespace {
// VTK's face tables (vtkTetra, vtkHexahedron, vtkWedge, vtkPyramid).
const CellFaces kTetra = {4, 4, {3, 3, 3, 3}, {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 2, 1}}};
const CellFaces kHexahedron = {8, 6, {4, 4, 4, 4, 4, 4},
                               {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}};
const CellFaces kWedge = {6, 5, {3, 3, 4, 4, 4}, {{0, 1, 2}, {3, 5, 4}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}}};
const CellFaces kPyramid = {5, 5, {4, 3, 3, 3, 3}, {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
}  // namespace

const CellFaces* cellFaces(uint8_t vtk_type) {
  switch (vtk_type) {
    case 10: return &kTetra;
    case 12: return &kHexahedron;
    case 13: return &kWedge;
    case 14: return &kPyramid;
    default: return nullptr;
  }
}

int cellVertexCount(uint8_t vtk_type) {
  const CellFaces* cf = cellFaces(vtk_type);
  return cf ? cf->num_vertices : 0;
}

}  // namespace zsweep
