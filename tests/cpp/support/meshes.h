// Test meshes as plain arrays, convertible to zsweep::MeshInput, and a
// conformity check that is independent of both renderers.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "zsweep/zsweep.h"

namespace zstest {

struct Mesh {
  std::vector<double> points;  // xyz interleaved
  std::vector<float> scalars;  // one per point
  std::vector<uint8_t> types;  // VTK cell types (10, 12, 13, 14)
  std::vector<uint32_t> conn;  // concatenated vertex ids, VTK order

  size_t numPoints() const { return scalars.size(); }
  size_t numCells() const { return types.size(); }
  // Views the arrays; valid while this Mesh is alive and unchanged.
  zsweep::MeshInput input() const;

  uint32_t addPoint(double x, double y, double z);
  void addCell(uint8_t type, std::initializer_list<uint32_t> ids);
  void translate(double dx, double dy, double dz);
  // Sets every point's scalar to f(x, y, z).
  void setScalars(const std::function<double(double, double, double)>& f);
};

// Deterministic generator (splitmix64), the same on every platform.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next();
  double uniform();  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  uint64_t state_;
};

// A smooth scalar field with some variation, roughly in [0, 1] on [0, 4]^3.
double smoothField(double x, double y, double z);

// Delaunay tetrahedralisation (Bowyer-Watson with ghost cells for the hull) of
// n random points in the box [lo, hi]^3. Tets positively oriented.
Mesh delaunayMesh(int n, uint64_t seed, double lo = 0.0, double hi = 2.0);

// n^3 unit cubes on [0, n]^3, each split into 6 tets around its main diagonal
// (Kuhn/Freudenthal: conforming across cube faces).
Mesh tetCube(int n);

// n^3 unit hexahedra on [0, n]^3; grid points moved by up to `warp` in each
// coordinate (0 keeps the faces planar).
Mesh hexGrid(int n, double warp, uint64_t seed);

// An n x n x n block of unit cubes split into tets, with the 2 x 2 column of
// cubes at the centre removed: a square tunnel through the block along z.
// n even, n >= 4.
Mesh tunnelMesh(int n);

// Hexahedra, pyramids, wedges and tets glued conformingly on [0,4]x[0,2]x[0,1]
// (minus two unit cubes): quads shared hex-hex, hex-pyramid, pyramid-wedge,
// wedge-wedge and wedge-hex; triangles shared tet-pyramid, tet-tet and
// tet-wedge. Points jittered by up to `jitter` (keeps volumes positive for
// jitter <= 0.1). Volume 6.
Mesh mixedMesh(double jitter, uint64_t seed);

// One tetrahedron.
Mesh singleTet(const double p0[3], const double p1[3], const double p2[3], const double p3[3]);

struct MeshCheck {
  bool ok = true;
  std::string message;
  double volume = 0;           // sum of cell volumes (faces split as the contract says)
  double enclosed_volume = 0;  // enclosed by the boundary triangles (divergence theorem)
  size_t boundary_triangles = 0, interior_triangles = 0;
  double min_cell_volume = 0;
};

// Conformity: every face triangle (contract's quad split) used by at most two
// cells, and by two cells with opposite orientations; every cell of positive
// volume; boundary surface closed (each boundary edge used an even number of
// times); enclosed volume equal to the total volume.
MeshCheck checkMesh(const Mesh& m);

// The boundary is convex: every point lies on the inner side of every boundary
// triangle's plane (to a relative tolerance). For Delaunay meshes this with
// checkMesh means the mesh fills the convex hull.
bool boundaryIsConvex(const Mesh& m, std::string* why = nullptr);

// Empty-sphere property: no point strictly inside any tet's circumsphere (to
// a relative tolerance).
bool isDelaunay(const Mesh& m, std::string* why = nullptr);

}  // namespace zstest
