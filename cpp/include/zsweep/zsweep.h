// zsweep: exact unstructured volume rendering with the ZSweep algorithm
// (Farias, Mitchell, Silva 2000). The image is defined by docs/rendering-contract.md.
//
// The core knows nothing of the browser: it takes plain arrays in, renders into
// a framebuffer it owns, and reports errors as Status values (no exceptions
// cross this header).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace zsweep {

enum class StatusCode : int32_t {
  Ok = 0,
  InvalidArgument = 1,
  InvalidMesh = 2,
  InvalidTransferFunction = 3,
  InvalidCamera = 4,
  OutOfMemory = 5,
  NoMesh = 6,
  Internal = 7,
};

struct Status {
  StatusCode code = StatusCode::Ok;
  std::string message;
  bool ok() const { return code == StatusCode::Ok; }
  static Status success() { return {}; }
  static Status error(StatusCode c, std::string m) { return {c, std::move(m)}; }
};

// VTK cell type ids; the vertex order of each cell is VTK's.
enum class CellType : uint8_t { Tetra = 10, Hexahedron = 12, Wedge = 13, Pyramid = 14 };

// Number of vertices of a cell type (0 for an unknown type).
int cellVertexCount(uint8_t vtk_type);

// A mesh as plain arrays. Nothing is retained: setMesh copies what it keeps.
struct MeshInput {
  const double* points = nullptr;  // num_points * 3, xyz interleaved
  const float* scalars = nullptr;  // num_points
  size_t num_points = 0;
  const uint8_t* cell_types = nullptr;     // num_cells VTK type ids (10, 12, 13, 14)
  const uint32_t* connectivity = nullptr;  // vertex ids of all cells, concatenated
  size_t connectivity_size = 0;
  size_t num_cells = 0;
};

struct LoadReport {
  size_t points = 0;
  size_t cells = 0;
  size_t tetra = 0, pyramids = 0, wedges = 0, hexahedra = 0;
  size_t inverted_cells_reordered = 0;
  size_t zero_volume_cells = 0;
  size_t collapsed_triangles_dropped = 0;
  size_t triangles = 0;  // unique face triangles after the quad split
  size_t boundary_triangles = 0;
  size_t boundary_vertices = 0;
  size_t cells_kept = 0;  // after sparsification (paper section 3.5.1)
  double preprocess_ms = 0;
  // Sum of |cell volume|, and the volume the boundary triangles enclose (the
  // region rays see as inside): far below cells_volume when cells overlap and
  // cancel; both near 0 when every cell has zero volume.
  double cells_volume = 0;
  double enclosed_volume = 0;
};

struct TFPoint {
  double s, r, g, b, tau;
};

// Piecewise linear in s, constant beyond the ends; equal s makes a step where
// the later point holds. tau is extinction per world unit (times scale).
struct TransferFunction {
  std::vector<TFPoint> points;
  double scale = 1.0;
};

enum class Projection : int32_t { Orthographic = 0, Perspective = 1 };

struct Camera {
  double eye[3] = {0, 0, 1};
  double target[3] = {0, 0, 0};
  double up[3] = {0, 1, 0};
  Projection projection = Projection::Orthographic;
  double height = 2.0;  // orthographic: world height of the image
  double fovy = 30.0;   // perspective: vertical field of view in degrees
};

enum class Integrator : int32_t { Exact = 0, Paper = 1, PreintegratedTable = 2 };

struct RenderOptions {
  int width = 512;
  int height = 512;
  Integrator integrator = Integrator::Exact;
  double background[3] = {0, 0, 0};
  int initial_k =
      32;  // list-length threshold K of the delayed compositing (32 measured best: fewer passes, lists still in cache)
  bool reuse_order = true;  // start the vertex sort from the previous frame's order
  int threads = 1;          // threads of a frame (tiles, faces, binning; 1 = the calling thread only)
  // Leave out cells the transfer function makes invisible (tau = 0 over their
  // scalar range) and cells off screen; the image is bit-identical either way.
  bool skip_invisible = true;
  // Refuse (with OutOfMemory and the estimate) a render whose working memory
  // would exceed this many bytes; 0 means no limit. Pixel lists are always
  // kept per 32x32 tile, so the image size only adds the framebuffers.
  double memory_budget_bytes = 0;
};

struct RenderStats {
  double preprocess_ms = 0;
  double render_ms = 0;
  double sort_ms = 0;
  bool order_reused = false;
  uint64_t faces_projected = 0;
  uint64_t intersections = 0;
  uint32_t max_list_length = 0;
  uint32_t threshold_doublings = 0;
  uint32_t final_k = 0;
  uint64_t compositing_passes = 0;
  uint64_t cells_kept = 0;
  uint64_t cells_total = 0;
  // Insertions that landed 0, 1, 2, 3+ places before the tail of the list.
  uint64_t insertion_depth_histogram[4] = {0, 0, 0, 0};
  uint64_t peak_memory_bytes = 0;
  // Work left out because the scene does not need it.
  uint64_t cells_skipped_invisible = 0;  // tau = 0 over the cell's scalar range (and not on the boundary)
  uint64_t cells_skipped_offscreen = 0;  // wholly outside the image
  uint64_t faces_skipped_invisible = 0;  // interior faces between two invisible cells
  uint32_t threads_used = 1;
  double collect_ms = 0;  // the sweep over vertices that lists faces in order
  double bin_ms = 0;      // sorting faces into image tiles
  double tiles_ms = 0;    // projecting and compositing the tiles
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Each setter validates fully before changing anything: on error the
  // renderer keeps its previous state.
  Status setMesh(const MeshInput& mesh, LoadReport* report = nullptr);
  Status setTransferFunction(const TransferFunction& tf);
  Status setCamera(const Camera& camera);
  Status setOptions(const RenderOptions& options);
  Status render();
  // Working memory a render with the current mesh and options would need
  // (an upper estimate, in bytes), or 0 without a mesh.
  double estimateRenderMemory() const;

  // RGBA8, row 0 at the top, width*height*4 bytes; valid until the next render.
  const uint8_t* rgba8() const;
  // Linear float RGBA before quantisation (alpha = 1 - transmittance).
  const float* rgbaFloat() const;
  int width() const;
  int height() const;
  const RenderStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsweep
