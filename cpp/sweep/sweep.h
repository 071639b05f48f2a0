// One frame of ZSweep: vertices in depth order, faces projected at their
// nearest vertex into per-pixel sorted lists, delayed compositing up to the
// sweep plane (z-target and list-length threshold K), then the framebuffer.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "integrate/integrate.h"
#include "integrate/tf_lookup.h"
#include "mesh/mesh.h"
#include "sweep/pixel_lists.h"
#include "sweep/raster.h"
#include "sweep/view.h"
#include "sweep/worker_pool.h"

namespace zsweep {

namespace detail {
// Tests only: when set, every frame stores here hashes of its face list (sweep
// order, epochs, flags) and of its tile bins, set from the rendering thread.
struct FrameDigest {
  uint64_t faces = 0, tiles = 0;
};
extern FrameDigest* frame_digest_for_testing;
}  // namespace detail

class Sweep {
 public:
  static constexpr int kTileSize = 32;

  void meshChanged() {
    prev_order_.clear();
    visibility_valid_ = tf_intervals_valid_ = false;
  }
  void transferFunctionChanged() { visibility_valid_ = tf_intervals_valid_ = false; }
  void render(const Mesh& mesh, const TFTable& tf, const View& view, const RenderOptions& opt, RenderStats* stats);
  void releaseFrame();
  // Upper estimate of the bytes one frame allocates (mesh excluded).
  static double estimateFrameBytes(const Mesh& mesh, const RenderOptions& opt);
  const uint8_t* rgba8() const { return rgba8_.empty() ? nullptr : rgba8_.data(); }
  const float* rgbaFloat() const { return rgbaf_.empty() ? nullptr : rgbaf_.data(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct ClipVertex {
    glm::dvec3 q;  // view space
    double s;
  };
  // A face to project, in sweep order. epoch counts the z-targets reached
  // before its event (paper section 2); a tile composites when it changes.
  struct FaceRec {
    uint32_t v[3];
    uint32_t epoch_flags;  // epoch << 3 | kSkipBefore | kSkipAfter | kFlipsInside
  };
  // The state of one worker rendering one tile at a time.
  struct TileWorker {
    PixelLists lists;
    std::vector<double> tscale;  // path length per unit depth, per pixel of the tile
    RenderStats stats;
    uint32_t k = 0;  // the threshold K, from initial_k at each tile's start
    bool k_trigger = false;
    uint32_t pending = 0;              // longest list since the last compositing pass
    int ox = 0, oy = 0, w = 0, h = 0;  // the tile's rectangle
  };

  void viewVertices(const Mesh& mesh, const View& view);
  void transformVertices(const Mesh& mesh, const View& view);
  void sortVertices(bool reuse, RenderStats* stats);
  void setupPerspective(const Mesh& mesh, const View& view);
  void seedEyeCell(const Mesh& mesh, const View& view);
  // side_[i]: bit a if vertex i's view-space q[a] > hi[a], bit 3 + a if
  // q[a] < lo[a]. cellSides: the bits all of a cell's vertices share, nonzero
  // if the cell lies wholly beyond one of those planes (a box test from n
  // bytes instead of the cell's view-space vertices).
  void sideBits(const glm::dvec3& lo, const glm::dvec3& hi);
  uint8_t cellSides(const uint32_t* v, int n) const;
  void updateVisibility();
  // vertex_tfu_: each vertex's TFLookup::interval, kept until the mesh or the TF changes.
  void updateTFIntervals();
  // Work left out by one chunk of kept cells.
  struct SkipCounts {
    uint64_t offscreen = 0, invisible = 0, faces_invisible = 0;
  };
  void markSkippedCells(size_t k0, size_t k1, bool skip_invisible, SkipCounts* counts);
  void collectFaces(bool skip_invisible, RenderStats* stats);
  // Calls emit(t, flags) for each face kept cell kc projects; kFlags: with the
  // skip flags of interior faces (else only the boundary bit).
  template <bool kFlags, class Emit>
  void visitCellFaces(size_t kc, bool skip_invisible, uint64_t* skipped, Emit&& emit) const;
  // epoch[r]: the z-targets reached up to event r (paper section 2).
  void computeEpochs(uint32_t* epoch) const;
  void binFaces();
  // A simple face's rasterBounds clamped to the image, from its vertices'
  // pb_ (b = {x0, y0, x1, y1}); false if a vertex is not simple.
  bool simpleBounds(const uint32_t t[3], int b[4]) const;
  // The tiles a face's clamped rasterBounds touch: r = {tx0, ty0, tx1, ty1}, empty if tx0 > tx1.
  void faceTiles(const uint32_t t[3], int16_t r[4]) const;
  // Chunks for a phase over `items`: 1 with one thread, else up to
  // per_thread per thread and at least min_chunk items each.
  size_t chunksFor(size_t items, size_t min_chunk, size_t per_thread) const;
  // Screen triangles of a face after near-plane and guard-band clipping.
  int projectFace(const uint32_t t[3], RasterVertex out[][3], double* smin, double* smax) const;
  void renderTile(TileWorker& w, int tile, const RenderOptions& opt);
  // The tile's faces in sweep order, and one face's pixels: on the projection
  // as a template argument, so the per-pixel code has no select on it (V8
  // turned the select of 1/a1 into a branch and a second division).
  template <bool kPersp>
  void sweepTileFaces(TileWorker& w, int tile);
  // bounds: the triangle's rasterBounds, maybe clamped to the image.
  template <bool kPersp>
  void rasterize(TileWorker& w, const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                 const int bounds[4], uint32_t flags, double smin, double smax);
  uint32_t composite(TileWorker& w, double zlimit, bool final);
  // Composites every list of the tile up to zlimit (all if final) with
  // walk(ray, entries, count, tscale, zlimit) -> entries consumed.
  template <class Walk>
  uint32_t compositeWith(TileWorker& w, double zlimit, bool final, Walk walk);
  void writeTile(const TileWorker& w, const RenderOptions& opt);

  // Per frame.
  const Mesh* mesh_ = nullptr;
  const TFTable* tf_ = nullptr;
  TFLookup tf_lookup_;
  const View* view_ = nullptr;
  Integrator integrator_ = Integrator::Exact;
  int width_ = 0, height_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  double zn_ = 0;               // perspective near plane (view depth), chosen so no face is lost
  std::vector<glm::dvec3> vq_;  // view-space vertices
  // What projecting a face needs of a vertex, in one record (faces visit
  // vertices in no useful memory order).
  struct ScreenVertex {
    RasterVertex rv;  // screen position, depth-like and scalar-like attributes
    uint16_t simple;  // projects directly: in front of the near plane, inside the guard band
    uint16_t tfu;     // the transfer-function interval strictly holding s, 0 if none (TFLookup::interval)
    float s;          // the scalar (in what was padding: one record less to fetch per vertex)
  };
  std::vector<ScreenVertex> sv_;
  // The smallest and largest scalar of a face's vertices.
  static void scalarRange(const ScreenVertex& u0, const ScreenVertex& u1, const ScreenVertex& u2, double* smin,
                          double* smax);
  // Per simple vertex, firstPixel and lastPixel of its snapped position,
  // clamped to the image (x0, y0 to [0, size], x1, y1 to [-1, size - 1]);
  // x0 = kNotSimple otherwise. Both are monotonic, so the min and max over a
  // simple face's vertices are its clamped rasterBounds. outside: bits for
  // x < -1, y < -1, x > width + 1, y > height + 1 (0 if not simple).
  struct PixelBounds {
    int16_t x0, x1, y0, y1;
    uint8_t outside;
  };
  static constexpr int16_t kNotSimple = INT16_MIN;
  std::vector<PixelBounds> pb_;
  std::vector<uint32_t> order_, rank_, prev_order_;
  std::vector<FaceRec> faces_;
  // Per tile, its faces in sweep order: copies of the records, so a tile
  // reads them in a stream (indices into faces_ cost a cache miss a face).
  std::vector<uint32_t> tile_offsets_;
  std::vector<FaceRec> tile_faces_;
  std::vector<double> seed_z_;  // eye inside a cell: per pixel, the crossing behind the eye
  std::vector<float> seed_s_;
  // Per cell: tau > 0 somewhere on its scalar range, or a boundary cell (never skipped).
  std::vector<uint8_t> visible_;
  bool all_visible_ = false;
  bool visibility_valid_ = false;
  std::vector<uint16_t> vertex_tfu_;
  bool tf_intervals_valid_ = false;
  std::vector<uint8_t> side_;       // see sideBits
  std::vector<uint8_t> cell_skip_;  // per kept cell: 1 off screen, 2 invisible with invisible neighbours
  std::vector<uint8_t> rgba8_;
  std::vector<float> rgbaf_;
  // Bytes of the frame's temporaries, by phase (they never coexist).
  size_t sort_tmp_bytes_ = 0, collect_tmp_bytes_ = 0, bin_tmp_bytes_ = 0;
  // The frame's threads: started on first use, kept between frames natively
  // (a WASM build gives its Workers back at the end of each frame).
  WorkerPool pool_;
};

}  // namespace zsweep
