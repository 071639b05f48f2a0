// The brute-force reference (reference.h) on large meshes and images: the same
// image as Reference::render, bit for bit, in less memory and on several
// threads.
//
// Reference::render bins every triangle into every pixel of its conservative
// screen box at once. Here the image is cut into a grid of tiles; each tile
// gets its own Reference over only the cells whose screen box (the box of
// their vertices, from the same coordinates Reference::render computes a
// triangle's box from) touches the tile, renders it with Reference::render, and
// keeps the tile's pixels.
//
// Why the result is identical: a pixel's candidates in Reference::render are
// the triangles whose box covers it. Each such triangle, and every cell that
// uses it, has a box touching the pixel's tile, so it is in the sub-mesh with
// the same number of cells (boundary or interior), and the sub-mesh has no
// other triangle covering the pixel. Vertices are renumbered in increasing
// order, so the sub-mesh's triangles (sorted by vertex ids) keep their
// relative order: each pixel sees the same candidates in the same order, with
// the same coordinates and scalars. ReferenceTiled.* checks it bit for bit.
//
// Measured (LOx post, 513K tets, 512x512): the time goes to the long-double
// quadrature of the segments (~90%), not to finding the hits, so no spatial
// structure can make it much faster; tiles bound the memory, and threads share
// the work. A pixel next to a cut that a cell's box crosses is shaded by both
// tiles (wasted, not wrong); cuts are placed where few boxes cross. Triangles
// that straddle the eye plane get the whole image as their box, here as in
// Reference::render.
#pragma once

#include <string>

#include "reference/reference.h"

namespace zsref {

struct TiledOptions {
  int tile = 256;   // largest tile edge in pixels (cuts then move to sparse columns/rows)
  int threads = 1;  // worker threads (1 = the calling thread only; WASM without pthreads: 1)
  int margin = 0;   // extra pixels around each cell's box (exactness needs none)
};

struct TiledStats {
  size_t tiles = 0;
  size_t cell_tile_pairs = 0;  // sum over tiles of the cells in the tile's sub-mesh
  size_t max_tile_cells = 0;   // most cells in one tile
  int threads_used = 1;
};

// Renders mesh as Reference::render(tf, cam, opt) would. False (and *error)
// on invalid input.
bool renderTiled(const zsweep::MeshInput& mesh, const zsweep::TransferFunction& tf, const zsweep::Camera& cam,
                 const zsweep::RenderOptions& opt, const TiledOptions& topt, Image* out, TiledStats* stats = nullptr,
                 std::string* error = nullptr);

}  // namespace zsref
