#include "mesh/cell_faces.h"

#include "zsweep/zsweep.h"

namespace zsweep {

int cellVertexCount(uint8_t vtk_type) {
  const CellFaces* cf = cellFaces(vtk_type);
  return cf ? cf->num_vertices : 0;
}

}  // namespace zsweep
