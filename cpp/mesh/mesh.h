// The preprocessed mesh: validated arrays, boundary classification of every
// cell triangle, the sparsified cell set (paper section 3.5.1) and the vertex
// use sets of the kept cells. Independent of view and transfer function.
#pragma once

#include <cstdint>
#include <vector>

#include <string>

#include "mesh/cell_faces.h"
#include "zsweep/limits.h"
#include "zsweep/zsweep.h"

namespace zsweep {

constexpr uint32_t kNoCell = 0xffffffffu;
// Largest |coordinate| accepted (mesh points, camera positions): far beyond
// any real mesh, small enough that view transforms cannot overflow.
constexpr double kMaxCoordinate = limits::maxCoordinate;

// A number for a message: %g with 6 digits, so 1e-300 stays 1e-300.
std::string fmtG(double v);

struct Mesh {
  size_t num_points = 0;
  std::vector<double> points;  // xyz
  std::vector<float> scalars;
  // All cells (validated, inverted ones reordered). Kept so a camera inside a
  // cell that sparsification dropped can still be located.
  std::vector<uint8_t> cell_types;
  std::vector<uint32_t> cell_offsets;  // num_cells + 1 entries into connectivity
  std::vector<uint32_t> connectivity;
  // The kept cells (a subset whose faces are every face of the mesh) and, per
  // kept cell, a bit per triangle slot (cellTriangles order): 1 = boundary.
  std::vector<uint32_t> kept;
  std::vector<uint16_t> kept_boundary_mask;
  // Per kept cell, a bit per triangle slot this cell projects (every unique
  // face is owned by exactly one kept cell).
  std::vector<uint16_t> kept_owned_mask;
  // Per kept cell and triangle slot, the cell on the other side (kNoCell on
  // the boundary): kept_neighbors[kept_slot_offset[k] + slot].
  std::vector<uint32_t> kept_slot_offset, kept_neighbors;
  // Per cell (all cells): bit 0 set if the cell has a boundary triangle.
  std::vector<uint8_t> cell_flags;
  // Vertex use sets over kept cells: use_cells[use_offsets[v] .. use_offsets[v+1]) index `kept`.
  std::vector<uint32_t> use_offsets;
  std::vector<uint32_t> use_cells;
  double bounds[6] = {0, 0, 0, 0, 0, 0};
  double scalar_min = 0, scalar_max = 0;
  // Per kept cell: scalar range over its vertices, for skipping invisible cells.
  std::vector<float> kept_smin, kept_smax;

  size_t numCells() const { return cell_types.size(); }
  const uint32_t* cellVertices(size_t c) const { return connectivity.data() + cell_offsets[c]; }
  size_t memoryBytes() const;
};

// Validates and preprocesses. On error `out` is untouched.
Status buildMesh(const MeshInput& in, Mesh* out, LoadReport* report);

// Signed volume with the sign convention of VTK's reference cells (positive for
// a correctly ordered cell).
double cellSignedVolume(uint8_t type, const uint32_t* v, const double* points);

// +1 or -1: the factor that makes (b - a) x (c - a) of a cellTriangles()
// triangle point out of a positively oriented cell of this type.
double outwardSign(uint8_t type);

}  // namespace zsweep
