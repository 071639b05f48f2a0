#include "sweep/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

namespace zsweep {

namespace detail {
FrameDigest* frame_digest_for_testing = nullptr;
}  // namespace detail

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Closest distance from point p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double pointTriangleDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(ap);
  glm::dvec3 bp = p - b;
  double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(bp);
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  glm::dvec3 cp = p - c;
  double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(cp);
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  double denom = 1.0 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

// Depth along the line X = Z*(xs, ys, 1) where it meets the plane of abc,
// with barycentric weights; false if the line misses the triangle.
bool lineTriangle(double xs, double ys, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, double* z,
                  double w[3], const glm::dvec3& origin = glm::dvec3(0.0), double tol = 0) {
  glm::dvec3 d(xs, ys, 1.0);
  glm::dvec3 e1 = b - a, e2 = c - a;
  glm::dvec3 pv = glm::cross(d, e2);
  double det = glm::dot(e1, pv);
  if (det == 0) return false;
  double inv = 1.0 / det;
  glm::dvec3 tv = origin - a;
  double u = glm::dot(tv, pv) * inv;
  if (u < -tol || u > 1 + tol) return false;
  glm::dvec3 qv = glm::cross(tv, e1);
  double v = glm::dot(d, qv) * inv;
  if (v < -tol || u + v > 1 + tol) return false;
  *z = origin.z + glm::dot(e2, qv) * inv;
  w[0] = 1 - u - v;
  w[1] = u;
  w[2] = v;
  return true;
}

// Lexicographic order of view-space points: clipping an edge always from its
// smaller endpoint gives bit-identical points for both faces sharing it.
bool lexLess(const glm::dvec3& a, const glm::dvec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

}  // namespace

double Sweep::estimateFrameBytes(const Mesh& mesh, const RenderOptions& opt) {
  const double n = double(mesh.num_points), px = double(opt.width) * double(opt.height);
  double faces = 0;
  for (uint16_t m : mesh.kept_owned_mask) faces += __builtin_popcount(m);
  const double per_vertex =
      sizeof(glm::dvec3) + sizeof(ScreenVertex) + sizeof(PixelBounds) + 4 * sizeof(uint32_t) + 1 + sizeof(uint16_t);
  // Unsorted and sorted face records, their events, tile ranges, and ~2 tile
  // entries (copies of the record) per face.
  const double per_face = 2 * sizeof(FaceRec) + sizeof(uint32_t) + 4 * sizeof(int16_t) + 2 * sizeof(FaceRec);
  // Per worker: one tile's pixel states and list blocks for up to ~64 pending entries a pixel (x2: a grown block leaves
  // its old one behind).
  const double tile_px = double(kTileSize) * kTileSize;
  const double per_worker = tile_px * (sizeof(PixelState) + sizeof(double) + 2 * 64 * sizeof(ListEntry) + 16);
  return n * per_vertex + faces * per_face + double(std::max(1, opt.threads)) * per_worker +
         px * (4 + 4 * sizeof(float)) + double(mesh.numCells()) + double(mesh.kept.size());
}

void Sweep::releaseFrame() {
  vq_ = {};
  sv_ = {};
  pb_ = {};
  side_ = {};
  faces_ = {};
  tile_offsets_ = {};
  tile_faces_ = {};
  seed_z_ = {};
  seed_s_ = {};
}

size_t Sweep::chunksFor(size_t items, size_t min_chunk, size_t per_thread) const {
  const size_t threads = size_t(pool_.size());
  if (threads <= 1) return 1;
  if (detail::min_chunk_for_testing) min_chunk = detail::min_chunk_for_testing;
  return std::max<size_t>(1, std::min(items / std::max<size_t>(min_chunk, 1), per_thread * threads));
}

namespace {
// Smallest chunks worth handing to another thread.
constexpr size_t kMinVertexChunk = 16384, kMinCellChunk = 8192, kMinFaceChunk = 8192;
// Face records a chunk of the collection stages before storing them.
constexpr uint32_t kStage = 2048;
}  // namespace

void Sweep::viewVertices(const Mesh& mesh, const View& view) {
  // View space first: the near plane and the eye's cell are found from it.
  const size_t n = mesh.num_points;
  vq_.resize(n);
  const size_t nchunks = chunksFor(n, kMinVertexChunk, 1);
  pool_.parallelFor(nchunks, [&](size_t ch) {
    const size_t i1 = WorkerPool::chunkBegin(n, nchunks, ch + 1);
    for (size_t i = WorkerPool::chunkBegin(n, nchunks, ch); i < i1; ++i) vq_[i] = view.toView(&mesh.points[3 * i]);
  });
}

void Sweep::transformVertices(const Mesh& mesh, const View& view) {
  const size_t n = mesh.num_points;
  sv_.resize(n);
  pb_.resize(n);
  const double lo_x = -kGuardBand, hi_x = width_ + kGuardBand;
  const double lo_y = -kGuardBand, hi_y = height_ + kGuardBand;
  const size_t nchunks = chunksFor(n, kMinVertexChunk, 1);
  pool_.parallelFor(nchunks, [&](size_t ch) {
    const size_t i1 = WorkerPool::chunkBegin(n, nchunks, ch + 1);
    for (size_t i = WorkerPool::chunkBegin(n, nchunks, ch); i < i1; ++i) {
      const glm::dvec3 q = vq_[i];
      bool ok = !view.perspective || q.z >= zn_;
      double px = 0, py = 0;
      if (ok) {
        view.toScreen(q, &px, &py);
        ok = px >= lo_x && px <= hi_x && py >= lo_y && py <= hi_y;
      }
      const double s = mesh.scalars[i];
      ScreenVertex& u = sv_[i];
      u.rv = {px, py, view.perspective ? 1.0 / q.z : q.z, view.perspective ? s / q.z : s};
      u.simple = ok;
      u.s = float(s);
      u.tfu = vertex_tfu_[i];
      PixelBounds& b = pb_[i];
      if (!ok) {
        b = {kNotSimple, 0, 0, 0, 0};
        continue;
      }
      // A margin of a pixel covers the snapping of vertices to 1/1024 pixel.
      b.outside = uint8_t((px < -1) | (py < -1) << 1 | (px > width_ + 1) << 2 | (py > height_ + 1) << 3);
      using namespace raster_detail;
      const double qx = snapToSubpixel(px), qy = snapToSubpixel(py);
      b.x0 = int16_t(std::min(std::max(firstPixel(qx), 0), width_));
      b.x1 = int16_t(std::max(std::min(lastPixel(qx), width_ - 1), -1));
      b.y0 = int16_t(std::min(std::max(firstPixel(qy), 0), height_));
      b.y1 = int16_t(std::max(std::min(lastPixel(qy), height_ - 1), -1));
    }
  });
}

namespace {

// FNV-1a over the bytes of an array.
uint64_t hashBytes(const void* p, size_t n, uint64_t h = 1469598103934665603ull) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

// Order-preserving map of a double to an unsigned integer.
inline uint64_t sortableBits(double d) {
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return (u >> 63) ? ~u : (u | 0x8000000000000000ull);
}

// Stable LSD radix sort of `idx` by key(idx): linear time whatever the input
// order; digits on which all keys agree cost one histogram pass only.
void radixSortByKey(std::vector<uint32_t>& idx, const std::vector<glm::dvec3>& vq) {
  const size_t n = idx.size();
  if (n == 0) return;  // no vertex in the sweep (every cell collapsed): key[0] below needs one
  std::vector<uint64_t> key(n), key2(n);
  std::vector<uint32_t> idx2(n);
  for (size_t i = 0; i < n; ++i) key[i] = sortableBits(vq[idx[i]].z);
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  std::vector<uint32_t> count(kBuckets);
  for (int shift = 0; shift < 64; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (size_t i = 0; i < n; ++i) ++count[(key[i] >> shift) & (kBuckets - 1)];
    if (count[(key[0] >> shift) & (kBuckets - 1)] == n) continue;
    uint32_t sum = 0;
    for (int b = 0; b < kBuckets; ++b) {
      uint32_t c = count[b];
      count[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; ++i) {
      uint32_t d = count[(key[i] >> shift) & (kBuckets - 1)]++;
      key2[d] = key[i];
      idx2[d] = idx[i];
    }
    key.swap(key2);
    idx.swap(idx2);
  }
}

}  // namespace

void Sweep::sortVertices(bool reuse, RenderStats* stats) {
  auto t0 = Clock::now();
  const Mesh& m = *mesh_;
  const size_t n = m.num_points;
  // Only vertices of kept cells take part in the sweep.
  size_t used = 0;
  for (size_t v = 0; v < n; ++v) used += m.use_offsets[v + 1] > m.use_offsets[v];
  const bool have_prev = reuse && prev_order_.size() == used;
  bool done = false;
  if (have_prev) {
    // Start from the last frame's order (paper 3.5.2). A pan or zoom keeps it
    // sorted (one linear check); a small turn leaves few inversions, which an
    // insertion sort with a linear budget of moves fixes.
    order_.swap(prev_order_);
    size_t budget = 2 * used + 1024, moves = 0;
    bool ok = true;
    for (size_t i = 1; i < used && ok; ++i) {
      const uint32_t x = order_[i];
      const double zx = vq_[x].z;
      size_t j = i;
      while (j > 0 && vq_[order_[j - 1]].z > zx) {
        order_[j] = order_[j - 1];
        --j;
        if (++moves > budget) {
          ok = false;
          break;
        }
      }
      order_[j] = x;
    }
    done = ok;
    stats->order_reused = ok;
  }
  sort_tmp_bytes_ = 0;
  if (!done) {
    // The radix sort's keys, their copy and the index copy.
    sort_tmp_bytes_ = used * (2 * sizeof(uint64_t) + sizeof(uint32_t));
    if (!have_prev) {
      order_.clear();
      order_.reserve(used);
      for (size_t v = 0; v < n; ++v)
        if (m.use_offsets[v + 1] > m.use_offsets[v]) order_.push_back(uint32_t(v));
    }
    radixSortByKey(order_, vq_);
  }
  rank_.resize(n);
  for (size_t i = 0; i < order_.size(); ++i) rank_[order_[i]] = uint32_t(i);
  prev_order_ = order_;
  stats->sort_ms = msSince(t0);
}

void Sweep::setupPerspective(const Mesh& mesh, const View& view) {
  // Near plane: below the closest approach of any face to the eye, scaled by
  // the most oblique ray, so no ray in the image meets a face in front of it.
  const size_t n = mesh.num_points;
  const glm::dvec3 eye(0.0);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) best = std::min(best, glm::length(vq_[i]));
  sideBits(glm::dvec3(-best), glm::dvec3(best));
  uint32_t tri[kMaxCellTriangles][3];
  for (size_t k = 0; k < mesh.kept.size(); ++k) {
    size_t c = mesh.kept[k];
    const CellFaces& cf = *cellFaces(mesh.cell_types[c]);
    const uint32_t* v = mesh.cellVertices(c);
    if (cellSides(v, cf.num_vertices)) continue;  // beyond best along an axis: the test below fails
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int i = 0; i < cf.num_vertices; ++i) {
      glm::dvec3 q = vq_[v[i]];
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    glm::dvec3 d = glm::max(glm::max(lo - eye, eye - hi), glm::dvec3(0.0));
    if (glm::length(d) >= best) continue;
    int nt = cellTriangles(cf, v, tri);
    for (int t = 0; t < nt; ++t) {
      if (triangleCollapsed(tri[t])) continue;
      best = std::min(best, pointTriangleDistance(eye, vq_[tri[t][0]], vq_[tri[t][1]], vq_[tri[t][2]]));
    }
  }
  const double diag = std::sqrt((mesh.bounds[1] - mesh.bounds[0]) * (mesh.bounds[1] - mesh.bounds[0]) +
                                (mesh.bounds[3] - mesh.bounds[2]) * (mesh.bounds[3] - mesh.bounds[2]) +
                                (mesh.bounds[5] - mesh.bounds[4]) * (mesh.bounds[5] - mesh.bounds[4]));
  const double xs = view.half_w / view.focal, ys = view.half_h / view.focal;
  const double cosmin = 1.0 / std::sqrt(1.0 + xs * xs + ys * ys);
  zn_ = 0.5 * best * cosmin;
  // An eye exactly on a face: a tiny plane still keeps depths finite.
  if (!(zn_ > 1e-12 * diag)) zn_ = 1e-12 * std::max(diag, 1e-300);
}

void Sweep::sideBits(const glm::dvec3& lo, const glm::dvec3& hi) {
  const size_t n = vq_.size();
  side_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3& q = vq_[i];
    side_[i] = uint8_t((q.x > hi.x) | (q.y > hi.y) << 1 | (q.z > hi.z) << 2 | (q.x < lo.x) << 3 | (q.y < lo.y) << 4 |
                       (q.z < lo.z) << 5);
  }
}

uint8_t Sweep::cellSides(const uint32_t* v, int n) const {
  uint8_t b = side_[v[0]];
  for (int i = 1; i < n; ++i) b &= side_[v[i]];
  return b;
}

ZSWEEP_INLINE inline void Sweep::scalarRange(const ScreenVertex& u0, const ScreenVertex& u1, const ScreenVertex& u2,
                                             double* smin, double* smax) {
  // (min, -max) by pmin: no branch on which vertex holds them (see clampMin).
  using raster_detail::D2;
  const D2 r = raster_detail::clampMin(raster_detail::clampMin(D2{u0.s, -u0.s}, D2{u1.s, -u1.s}), D2{u2.s, -u2.s});
  *smin = r[0];
  *smax = -r[1];
}

int Sweep::projectFace(const uint32_t t[3], RasterVertex out[][3], double* smin, double* smax) const {
  const bool persp = view_->perspective;
  const ScreenVertex& u0 = sv_[t[0]];
  const ScreenVertex& u1 = sv_[t[1]];
  const ScreenVertex& u2 = sv_[t[2]];
  scalarRange(u0, u1, u2, smin, smax);
  if (u0.simple & u1.simple & u2.simple) {
    out[0][0] = u0.rv;
    out[0][1] = u1.rv;
    out[0][2] = u2.rv;
    return 1;
  }
  // Clip planes c + n.q >= 0 in view space: the perspective near plane and a
  // guard band that keeps snapped coordinates exact. The new edges lie
  // outside the image, so no sample sees them.
  const View& v = *view_;
  struct Plane {
    double c, x, y, z;
  };
  Plane planes[5];
  int np = 0;
  const double G = kGuardBand;
  if (persp) {
    planes[np++] = {-zn_, 0, 0, 1};
    planes[np++] = {0, v.focal, 0, v.half_w + G};            // px >= -G
    planes[np++] = {0, -v.focal, 0, width_ + G - v.half_w};  // px <= W + G
    planes[np++] = {0, 0, -v.focal, v.half_h + G};           // py >= -G
    planes[np++] = {0, 0, v.focal, height_ + G - v.half_h};  // py <= H + G
  } else {
    planes[np++] = {v.half_w + G, v.scale, 0, 0};
    planes[np++] = {width_ + G - v.half_w, -v.scale, 0, 0};
    planes[np++] = {v.half_h + G, 0, -v.scale, 0};
    planes[np++] = {height_ + G - v.half_h, 0, v.scale, 0};
  }
  ClipVertex poly[12], tmp[12];
  int n = 3;
  for (int i = 0; i < 3; ++i) poly[i] = {vq_[t[i]], double(mesh_->scalars[t[i]])};
  for (int p = 0; p < np && n > 0; ++p) {
    const Plane& P = planes[p];
    auto dist = [&](const glm::dvec3& q) { return P.c + P.x * q.x + P.y * q.y + P.z * q.z; };
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const ClipVertex& a = poly[i];
      const ClipVertex& b = poly[(i + 1) % n];
      const double da = dist(a.q), db = dist(b.q);
      if (da >= 0) tmp[m++] = a;
      if ((da >= 0) != (db >= 0)) {
        // From the lexicographically smaller endpoint, so the face on the
        // other side of this edge computes the very same point.
        const bool ab = lexLess(a.q, b.q);
        const ClipVertex& u = ab ? a : b;
        const ClipVertex& w = ab ? b : a;
        const double du = dist(u.q), dw = dist(w.q);
        const double f = du / (du - dw);
        tmp[m++] = {u.q + (w.q - u.q) * f, u.s + (w.s - u.s) * f};
      }
    }
    n = m;
    std::copy(tmp, tmp + m, poly);
  }
  if (n < 3) return 0;
  RasterVertex rv[12];
  for (int i = 0; i < n; ++i) {
    v.toScreen(poly[i].q, &rv[i].x, &rv[i].y);
    rv[i].a1 = persp ? 1.0 / poly[i].q.z : poly[i].q.z;
    rv[i].a2 = persp ? poly[i].s / poly[i].q.z : poly[i].s;
  }
  int k = 0;
  for (int i = 1; i + 1 < n; ++i, ++k) {
    out[k][0] = rv[0];
    out[k][1] = rv[i];
    out[k][2] = rv[i + 1];
  }
  return k;
}

void Sweep::updateTFIntervals() {
  // The mesh and the transfer function alone decide them: a camera move
  // reuses them.
  if (tf_intervals_valid_) return;
  const Mesh& m = *mesh_;
  vertex_tfu_.resize(m.num_points);
  for (size_t i = 0; i < m.num_points; ++i) vertex_tfu_[i] = uint16_t(tf_lookup_.interval(m.scalars[i]));
  tf_intervals_valid_ = true;
}

void Sweep::updateVisibility() {
  // Depends on the mesh and the transfer function only, so a camera move
  // reuses it.
  if (visibility_valid_) return;
  const Mesh& m = *mesh_;
  visible_.resize(m.numCells());
  all_visible_ = true;
  for (size_t c = 0; c < m.numCells(); ++c) {
    const uint32_t* v = m.cellVertices(c);
    const int n = cellVertexCount(m.cell_types[c]);
    float lo = m.scalars[v[0]], hi = lo;
    for (int i = 1; i < n; ++i) {
      lo = std::min(lo, m.scalars[v[i]]);
      hi = std::max(hi, m.scalars[v[i]]);
    }
    visible_[c] = (m.cell_flags[c] & 1) || tf_->maxTau(lo, hi) > 0;
    all_visible_ &= visible_[c] != 0;
  }
  visibility_valid_ = true;
}

void Sweep::markSkippedCells(size_t k0, size_t k1, bool skip_invisible, SkipCounts* counts) {
  // A kept cell is left out when it cannot touch the image: wholly beyond one
  // side of it, or invisible with only invisible, non-boundary neighbours (all
  // its faces then lie between invisible cells). Boundary cells keep every
  // face so the inside/outside parity and every integrated segment stay as
  // they would be without skipping.
  const Mesh& m = *mesh_;
  for (size_t k = k0; k < k1; ++k) {
    cell_skip_[k] = 0;
    const size_t c = m.kept[k];
    const uint32_t* v = m.cellVertices(c);
    const int n = cellFaces(m.cell_types[c])->num_vertices;
    uint8_t outside = pb_[v[0]].outside;
    for (int i = 1; i < n; ++i) outside &= pb_[v[i]].outside;
    if (outside) {
      cell_skip_[k] = 1;
      ++counts->offscreen;
      continue;
    }
    if (!skip_invisible || visible_[c]) continue;
    bool needed = false;
    for (uint32_t s = m.kept_slot_offset[k]; s < m.kept_slot_offset[k + 1] && !needed; ++s) {
      const uint32_t nb = m.kept_neighbors[s];
      needed = nb != kNoCell && visible_[nb];
    }
    if (!needed) {
      cell_skip_[k] = 2;
      ++counts->invisible;
    }
  }
}

template <bool kFlags, class Emit>
void Sweep::visitCellFaces(size_t kc, bool skip_invisible, uint64_t* skipped, Emit&& emit) const {
  const Mesh& mesh = *mesh_;
  const size_t c = mesh.kept[kc];
  const uint16_t mask = mesh.kept_boundary_mask[kc], owned = mesh.kept_owned_mask[kc];
  const uint8_t type = mesh.cell_types[c];
  uint32_t tri[kMaxCellTriangles][3];
  const uint32_t* v = mesh.cellVertices(c);
  if (type == kVtkTetra)  // the common case, with its table known here
    cellTriangles(kTetraFaces, v, tri);
  else
    cellTriangles(*cellFaces(type), v, tri);
  const bool vis_c = skip_invisible && visible_[c];
  for (uint32_t bits = owned; bits; bits &= bits - 1) {
    const int j = __builtin_ctz(bits);
    const uint32_t* t = tri[j];
    uint32_t flags = (mask >> j) & 1u;
    // An interior face of a visible cell is kept and gets flags only from an
    // invisible neighbour: counting it needs nothing of the neighbour.
    if (skip_invisible && !flags && (kFlags || !vis_c)) {
      // Interior face: which of its two cells lies behind it along the
      // rays, and which in front?
      const uint32_t nb = mesh.kept_neighbors[mesh.kept_slot_offset[kc] + j];
      const bool vis_nb = nb != kNoCell && (all_visible_ || visible_[nb]);
      if (!vis_c && !vis_nb) {
        ++*skipped;
        continue;
      }
      if (kFlags && !(vis_c && vis_nb)) {
        // Facing from the winding of the snapped screen triangle, the very
        // coordinates the rasterizer tests samples with, so near edge-on
        // faces agree with the coverage; y points down on screen, which
        // makes positive area mean the rays leave c. Faces that get clipped
        // use their view-space normal (the view frame is left-handed, hence
        // the minus).
        const double outward = outwardSign(type);
        double facing;
        if (sv_[t[0]].simple & sv_[t[1]].simple & sv_[t[2]].simple) {
          const double x0 = snapToSubpixel(sv_[t[0]].rv.x), y0 = snapToSubpixel(sv_[t[0]].rv.y);
          const double x1 = snapToSubpixel(sv_[t[1]].rv.x), y1 = snapToSubpixel(sv_[t[1]].rv.y);
          const double x2 = snapToSubpixel(sv_[t[2]].rv.x), y2 = snapToSubpixel(sv_[t[2]].rv.y);
          facing = ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)) * outward;
        } else {
          const glm::dvec3& p0 = vq_[t[0]];
          const glm::dvec3 nrm = glm::cross(vq_[t[1]] - p0, vq_[t[2]] - p0) * -outward;
          facing = view_->perspective ? glm::dot(nrm, p0) : nrm.z;
        }
        if (facing != 0) {
          const bool behind_visible = facing > 0 ? vis_nb : vis_c;  // > 0: the rays leave c here
          const bool front_visible = facing > 0 ? vis_c : vis_nb;
          if (!behind_visible) flags |= kSkipAfter;
          if (!front_visible) flags |= kSkipBefore;
        }
      }
    }
    emit(t, flags);
  }
}

void Sweep::computeEpochs(uint32_t* epoch) const {
  // z-targets: when the sweep reaches one, compositing up to it is safe and
  // the next target is the farthest vertex adjacent to it. A recurrence along
  // the order, but cheap: only the targets themselves scan their use sets.
  const Mesh& mesh = *mesh_;
  const size_t nv = order_.size();
  double ztarget = -std::numeric_limits<double>::infinity();
  uint32_t e = 0;
  for (size_t i = 0; i < nv; ++i) {
    const uint32_t v = order_[i];
    const double zv = vq_[v].z;
    if (zv >= ztarget) {
      ++e;
      ztarget = zv;
      for (uint32_t u = mesh.use_offsets[v]; u < mesh.use_offsets[v + 1]; ++u) {
        const size_t c = mesh.kept[mesh.use_cells[u]];
        const uint32_t* cv = mesh.cellVertices(c);
        const int n = cellVertexCount(mesh.cell_types[c]);
        for (int k = 0; k < n; ++k) ztarget = std::max(ztarget, vq_[cv[k]].z);
      }
    }
    epoch[i] = e;
  }
}

void Sweep::collectFaces(bool skip_invisible, RenderStats* stats) {
  // The sweep proper (paper section 2). Events are the vertices in depth
  // order; a face is projected at the event of its first vertex in that
  // order. Listing faces cell by cell (each unique face from its owning
  // cell) and bucketing them by event, stably, gives the same order as
  // visiting each vertex's use set, with one pass over the cells instead of
  // one per cell vertex and no per-event hash of seen faces.
  //
  // In parallel and with the very order of one thread: the kept cells are
  // cut into contiguous chunks; each chunk counts its faces per event, the
  // counts are summed event by event and, within an event, chunk by chunk,
  // into where each chunk's next face of each event goes; then every chunk
  // lists its faces again, straight into their places. No unsorted face list
  // is stored: the second listing recomputes it.
  const Mesh& mesh = *mesh_;
  const size_t nk = mesh.kept.size(), nv = order_.size();
  cell_skip_.resize(nk);
  // Per-chunk event counts (nv each) cost no more than the unsorted list and
  // its events (20 bytes for each of at least 2 faces a kept cell) did.
  const size_t nchunks = std::min(chunksFor(nk, kMinCellChunk, 2), 1 + 10 * nk / std::max<size_t>(nv, 1));
  std::unique_ptr<uint32_t[]> epoch(new uint32_t[nv]);
  std::unique_ptr<uint32_t[]> place(new uint32_t[nchunks * nv]);
  std::vector<SkipCounts> counts(nchunks);
  collect_tmp_bytes_ = (nchunks + 1) * nv * sizeof(uint32_t) + nchunks * kStage * (sizeof(FaceRec) + sizeof(uint32_t));

  // Pass 1: skipped cells and faces per event, chunk by chunk; the epochs
  // (a recurrence along the order) on one thread meanwhile.
  pool_.parallelFor(nchunks + 1, [&](size_t task) {
    if (task == 0) {
      computeEpochs(epoch.get());
      return;
    }
    const size_t ch = task - 1;
    const size_t k0 = WorkerPool::chunkBegin(nk, nchunks, ch), k1 = WorkerPool::chunkBegin(nk, nchunks, ch + 1);
    SkipCounts sc;  // here, not in counts: chunks on other threads write next to it
    uint32_t* count = place.get() + ch * nv;
    std::fill(count, count + nv, 0u);
    // In blocks, so the second look at a cell finds it in cache.
    constexpr size_t kBlock = 1024;
    for (size_t b0 = k0; b0 < k1; b0 += kBlock) {
      const size_t b1 = std::min(k1, b0 + kBlock);
      markSkippedCells(b0, b1, skip_invisible, &sc);
      for (size_t kc = b0; kc < b1; ++kc) {
        if (cell_skip_[kc]) continue;
        visitCellFaces<false>(kc, skip_invisible, &sc.faces_invisible, [&](const uint32_t* t, uint32_t) {
          ++count[std::min({rank_[t[0]], rank_[t[1]], rank_[t[2]]})];
        });
      }
    }
    counts[ch] = sc;
  });
  for (const SkipCounts& sc : counts) {
    stats->cells_skipped_offscreen += sc.offscreen;
    stats->cells_skipped_invisible += sc.invisible;
    stats->faces_skipped_invisible += sc.faces_invisible;
  }

  // Counts to places: event-major, chunk-minor (a stable counting sort).
  uint32_t total = 0;
  for (size_t r = 0; r < nv; ++r)
    for (size_t ch = 0; ch < nchunks; ++ch) {
      uint32_t& x = place[ch * nv + r];
      const uint32_t cnt = x;
      x = total;
      total += cnt;
    }
  faces_.resize(total);

  // Pass 2: every chunk lists its faces again, into their places.
  pool_.parallelFor(nchunks, [&](size_t ch) {
    const size_t k0 = WorkerPool::chunkBegin(nk, nchunks, ch), k1 = WorkerPool::chunkBegin(nk, nchunks, ch + 1);
    uint32_t* next = place.get() + ch * nv;
    FaceRec* out = faces_.data();
    // Places and epochs are scattered over arrays of the size of the mesh:
    // records are staged in order with their events and stored in bursts,
    // where the lookups and stores of many faces overlap.
    std::unique_ptr<FaceRec[]> stage(new FaceRec[kStage]);
    std::unique_ptr<uint32_t[]> stage_event(new uint32_t[kStage]);
    uint32_t n = 0;
    auto flush = [&] {
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t r = stage_event[i];
        FaceRec rec = stage[i];
        rec.epoch_flags |= epoch[r] << 3;
        out[next[r]++] = rec;
      }
      n = 0;
    };
    uint64_t skipped = 0;
    for (size_t kc = k0; kc < k1; ++kc) {
      if (cell_skip_[kc]) continue;
      visitCellFaces<true>(kc, skip_invisible, &skipped, [&](const uint32_t* t, uint32_t flags) {
        stage_event[n] = std::min({rank_[t[0]], rank_[t[1]], rank_[t[2]]});
        stage[n++] = FaceRec{{t[0], t[1], t[2]}, flags};
      });
      if (n + kMaxCellTriangles > kStage) flush();
    }
    flush();
  });
}

bool Sweep::simpleBounds(const uint32_t t[3], int b[4]) const {
  const PixelBounds &u = pb_[t[0]], &v = pb_[t[1]], &w = pb_[t[2]];
  b[0] = std::min({u.x0, v.x0, w.x0});
  if (b[0] < 0) return false;  // a vertex is not simple (kNotSimple)
  b[1] = std::min({u.y0, v.y0, w.y0});
  b[2] = std::max({u.x1, v.x1, w.x1});
  b[3] = std::max({u.y1, v.y1, w.y1});
  return true;
}

void Sweep::faceTiles(const uint32_t t[3], int16_t r[4]) const {
  int b[4];
  int x0, y0, x1, y1;
  if (simpleBounds(t, b)) {
    x0 = b[0];
    y0 = b[1];
    x1 = b[2];
    y1 = b[3];
  } else {
    RasterVertex tris[10][3];
    double smin, smax;
    const int nt = projectFace(t, tris, &smin, &smax);
    x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    for (int k = 0; k < nt; ++k) {
      int a0, b0, a1, b1;
      rasterBounds(tris[k], &a0, &b0, &a1, &b1);
      x0 = std::min(x0, a0);
      y0 = std::min(y0, b0);
      x1 = std::max(x1, a1);
      y1 = std::max(y1, b1);
    }
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, width_ - 1);
    y1 = std::min(y1, height_ - 1);
  }
  if (x0 > x1 || y0 > y1) {
    r[0] = 1;
    r[1] = 1;
    r[2] = 0;
    r[3] = 0;
    return;
  }
  r[0] = int16_t(x0 / kTileSize);
  r[2] = int16_t(x1 / kTileSize);
  r[1] = int16_t(y0 / kTileSize);
  r[3] = int16_t(y1 / kTileSize);
}

void Sweep::binFaces() {
  // Bucket the faces by image tile, keeping sweep order within each tile, so
  // every tile runs its own sweep over a working set that fits in cache. In
  // contiguous chunks of faces, each with its own tile counts, summed tile by
  // tile and chunk by chunk: the order of one thread.
  const size_t ntiles = size_t(tiles_x_) * size_t(tiles_y_), nf = faces_.size();
  tile_offsets_.assign(ntiles + 1, 0);
  // Per-chunk tile counts no larger than the faces' tile ranges.
  const size_t nchunks = std::min(chunksFor(nf, kMinFaceChunk, 4), 1 + nf / ntiles);
  std::unique_ptr<int16_t[]> range(new int16_t[nf * 4]);
  std::unique_ptr<uint32_t[]> place(new uint32_t[nchunks * ntiles]);
  bin_tmp_bytes_ = nf * 4 * sizeof(int16_t) + nchunks * ntiles * sizeof(uint32_t);
  pool_.parallelFor(nchunks, [&](size_t ch) {
    uint32_t* count = place.get() + ch * ntiles;
    std::fill(count, count + ntiles, 0u);
    const size_t f1 = WorkerPool::chunkBegin(nf, nchunks, ch + 1);
    for (size_t f = WorkerPool::chunkBegin(nf, nchunks, ch); f < f1; ++f) {
      int16_t* r = &range[4 * f];
      faceTiles(faces_[f].v, r);
      for (int ty = r[1]; ty <= r[3]; ++ty)
        for (int tx = r[0]; tx <= r[2]; ++tx) ++count[size_t(ty) * tiles_x_ + tx];
    }
  });
  uint32_t total = 0;
  for (size_t t = 0; t < ntiles; ++t) {
    tile_offsets_[t] = total;
    for (size_t ch = 0; ch < nchunks; ++ch) {
      uint32_t& x = place[ch * ntiles + t];
      const uint32_t cnt = x;
      x = total;
      total += cnt;
    }
  }
  tile_offsets_[ntiles] = total;
  tile_faces_.resize(total);
  pool_.parallelFor(nchunks, [&](size_t ch) {
    uint32_t* next = place.get() + ch * ntiles;
    const size_t f1 = WorkerPool::chunkBegin(nf, nchunks, ch + 1);
    for (size_t f = WorkerPool::chunkBegin(nf, nchunks, ch); f < f1; ++f) {
      const int16_t* r = &range[4 * f];
      for (int ty = r[1]; ty <= r[3]; ++ty)
        for (int tx = r[0]; tx <= r[2]; ++tx) tile_faces_[next[size_t(ty) * tiles_x_ + tx]++] = faces_[f];
    }
  });
}

template <bool kPersp>
void Sweep::rasterize(TileWorker& w, const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                      const int bounds[4], uint32_t flags, double smin, double smax) {
  const int ox = w.ox, oy = w.oy;
  const int box[4] = {std::max(bounds[0], ox), std::max(bounds[1], oy), std::min(bounds[2], ox + w.w - 1),
                      std::min(bounds[3], oy + w.h - 1)};
  if (box[0] > box[2] || box[1] > box[3]) return;
  // The sink holds its inputs and counters by value: a lambda capturing them
  // by reference left them behind pointers in memory (clang, WASM), loaded
  // and stored at every pixel. The counters are added once per face: the
  // insertion depths 0, 1, 2 and 3+ in 16-bit fields of one word (a
  // tile-sized face fits; clang made SIMD shuffles of separate counters).
  static_assert(kTileSize * kTileSize < 65536, "depth counts overflow their fields");
  // Each sample is inserted when the next one has been computed: its
  // insertion's compares no longer wait on the division for its depth.
  struct Sink {
    PixelLists& L;
    double smin, smax;
    int ox, oy;
    uint32_t tw, flags;
    uint64_t hist;
    uint32_t longest;
    bool held;
    double hz;
    float hs;
    uint32_t hp;
    ZSWEEP_INLINE void operator()(int ix, int iy, double a1, double a2) {
      const double z = kPersp ? 1.0 / a1 : a1;
      double s = kPersp ? a2 * z : a2;
      s = std::min(smax, std::max(smin, s));
      const uint32_t p = uint32_t(iy - oy) * tw + uint32_t(ix - ox);
      if (held) insert();
      hz = z;
      hs = float(s);
      hp = p;
      held = true;
    }
    ZSWEEP_INLINE void insert() {
      uint32_t count;
      const uint32_t depth = L.insert(hp, hz, hs, flags, &count);
      hist += uint64_t(1) << (16 * std::min(depth, 3u));
      longest = std::max(longest, count);
    }
  } sink{w.lists, smin, smax, ox, oy, uint32_t(w.w), flags, 0, 0, false, 0, 0, 0};
  if (!rasterTriangleInBox(v0, v1, v2, box[0], box[1], box[2], box[3], sink)) return;
  if (sink.held) sink.insert();
  w.lists.expandBox(box[0] - ox, box[1] - oy, box[2] - ox, box[3] - oy);
  RenderStats& st = w.stats;
  uint64_t n = 0;
  for (int d = 0; d < 4; ++d) {
    const uint64_t c = (sink.hist >> (16 * d)) & 0xffff;
    st.insertion_depth_histogram[d] += c;
    n += c;
  }
  st.intersections += n;
  st.max_list_length = std::max(st.max_list_length, sink.longest);
  if (sink.longest > w.k) w.k_trigger = true;
  w.pending = std::max(w.pending, sink.longest);
}

namespace {

// The ray state of one pixel in locals while its list is walked (the compiler
// cannot keep it in registers through stores to the pixel array).
struct Ray {
  RayAccum acc;
  double last_z, last_s;
  detail::Cursor last_tf;
  bool has_last, inside;
  uint32_t last_flags;
  explicit Ray(const PixelState& px)
      : last_z(px.last_z),
        last_s(px.last_s),
        last_tf(px.last_tf),
        has_last(px.has_last),
        inside(px.inside),
        last_flags(px.last_flags) {
    acc.r = px.r;
    acc.g = px.g;
    acc.b = px.b;
    acc.T = px.T;
  }
  void store(PixelState& px) const {
    px.r = acc.r;
    px.g = acc.g;
    px.b = acc.b;
    px.T = acc.T;
    px.last_z = last_z;
    px.last_s = float(last_s);
    px.last_tf = last_tf;
    px.has_last = has_last;
    px.inside = inside;
    px.last_flags = uint8_t(last_flags);
  }
  // Whether the segment from the last intersection to nd is integrated, and
  // its path-length ends t0 < t1 (only t1 > 0 counts: in front of the eye).
  bool segment(const ListEntry& nd, double tscale, double* t0, double* t1) const {
    if (!has_last || !inside || ((last_flags & kSkipAfter) && (nd.flags & kSkipBefore))) return false;
    *t0 = last_z * tscale;
    *t1 = nd.z * tscale;
    return *t1 > 0 && *t1 > *t0;
  }
  void advance(const ListEntry& nd, const detail::Cursor& cur) {
    inside ^= (nd.flags & kFlipsInside) != 0;
    last_flags = nd.flags;
    last_z = nd.z;
    last_s = nd.s;
    last_tf = cur;
    has_last = true;
  }
};

// Walks the n entries of a list up to depth zl with integrate(tf, c0, c1, s0,
// s1, len, acc) per segment; returns how many it consumed.
template <class Integrate>
uint32_t walkSegments(const TFTable& tf, const TFLookup& lookup, Ray& ray, const ListEntry* e, uint32_t n,
                      double tscale, double zl, Integrate integrate) {
  uint32_t i = 0;
  for (; i < n && e[i].z <= zl; ++i) {
    const ListEntry nd = e[i];
    const detail::Cursor cur = lookup.at(nd.s);
    double t0, t1;
    if (ray.segment(nd, tscale, &t0, &t1)) {
      if (t0 < 0) {
        // Only the part in front of the eye counts.
        const double s0 = ray.last_s + (double(nd.s) - ray.last_s) * (-t0 / (t1 - t0));
        integrate(tf, lookup.at(s0), cur, s0, nd.s, t1, ray.acc);
      } else {
        integrate(tf, ray.last_tf, cur, ray.last_s, nd.s, t1 - t0, ray.acc);
      }
    }
    ray.advance(nd, cur);
  }
  return i;
}

// walkSegments for integrateBetween with weights W, the same result bit for
// bit, in batches of segments: first every segment's kind, ends and colours,
// then the weights of the pieces (independent of each other and of the ray,
// so their long polynomial chains overlap instead of waiting on one another),
// then the front-to-back accumulation in order.
// pair(a, b, wf, wb, zeta): the weights of two pieces at once where it can,
// else false (then weights for each).
template <class W, class Pair>
uint32_t walkPieces(const TFTable& tf, const TFLookup& lookup, Ray& ray, const ListEntry* e, uint32_t n, double tscale,
                    double zl, W weights, Pair pair) {
  constexpr uint32_t kBatch = 32;
  // A segment crossing up to kMaxCross breakpoints is cut into its pieces in
  // the batch; one crossing more, or one that starts or ends exactly at a
  // transfer-function point, takes integrateBetween's general path.
  constexpr uint32_t kMaxCross = 7;
  // A linear piece with no breakpoint inside: colour weights at optical
  // depths a, b (at least one non-zero) and the end colours. The weights'
  // inputs and outputs in arrays of their own, two pieces a vector.
  struct Piece {
    double fr, fg, fb, kr, kg, kb;
    uint32_t split;  // 0, or 1 + index into `splits`
  };
  // A segment for integrateBetween's general path.
  struct Split {
    detail::Cursor c0, c1;
    double s0, s1, len;
  };
  constexpr uint32_t kCap = kBatch + kMaxCross;
  Piece pc[kCap];
  alignas(16) double pa[kCap], pb[kCap], pwf[kCap], pwb[kCap], pzeta[kCap];
  Split sp[kBatch];
  uint32_t np = 0;
  // composePiece's piece, its weights and accumulation left for later.
  auto addPiece = [&](const detail::Value& f, const detail::Value& k, double len) ZSWEEP_INLINE {
    const double a = f.t * len, b = k.t * len;
    if (a == 0 && b == 0) return;  // invisible: zeta = 1, no colour
    pa[np] = a;
    pb[np] = b;
    Piece& q = pc[np++];
    q.fr = f.r;
    q.fg = f.g;
    q.fb = f.b;
    q.kr = k.r;
    q.kg = k.g;
    q.kb = k.b;
    q.split = 0;
  };
  uint32_t i = 0;
  while (i < n && e[i].z <= zl) {
    np = 0;
    uint32_t ns = 0;
    for (; i < n && e[i].z <= zl && np < kBatch; ++i) {
      const ListEntry nd = e[i];
      const uint32_t tu = nd.flags >> kTFIntervalShift;
      const detail::Cursor cur = tu ? lookup.inInterval(tu, nd.s) : lookup.at(nd.s);
      const detail::Cursor& c0 = ray.last_tf;
      double t0, t1;
      if (ray.segment(nd, tscale, &t0, &t1)) {
        // len > 0: t1 > t0, with gradual underflow.
        const double len = t1 - t0;
        const double s0 = ray.last_s, s1 = nd.s;
        // Both ends in front of the eye and strictly inside TF intervals.
        const bool inner = t0 >= 0 && !c0.at_point && !cur.at_point;
        if (inner && c0.u == cur.u) {
          addPiece(c0.v, cur.v, len);  // integrateBetween's direct case
        } else if (inner && (c0.u > cur.u ? c0.u - cur.u : cur.u - c0.u) <= kMaxCross && s0 == s0 && s1 == s1) {
          // integrateSplit's walk over the breakpoints strictly inside, the
          // very same pieces: with neither end at a point, the cursors hold
          // its end values (right and left limits agree there).
          detail::Value front = c0.v;
          size_t k = c0.u;
          double x = 0;
          detail::walkBreakpoints(tf, s0, s1, len, &front, &k, &x,
                                  [&](const detail::Value& f, const detail::Value& b, double l) {
                                    addPiece(f, b, l);
                                    return true;
                                  });
          addPiece(front, cur.v, len * (1.0 - x));
        } else {
          Split& x = sp[ns];
          if (t0 < 0) {
            // Only the part in front of the eye counts.
            x.s0 = ray.last_s + (double(nd.s) - ray.last_s) * (-t0 / (t1 - t0));
            x.c0 = lookup.at(x.s0);
            x.len = t1;
          } else {
            x.s0 = ray.last_s;
            x.c0 = ray.last_tf;
            x.len = t1 - t0;
          }
          x.c1 = cur;
          x.s1 = nd.s;
          pc[np++].split = ++ns;
        }
      }
      ray.advance(nd, cur);
    }
    for (uint32_t k = 0; k < np; k += 2) {
      if (k + 1 < np && !(pc[k].split | pc[k + 1].split) && pair(pa + k, pb + k, pwf + k, pwb + k, pzeta + k)) continue;
      for (uint32_t j = k; j < std::min(k + 2, np); ++j)
        if (!pc[j].split) weights(pa[j], pb[j], &pwf[j], &pwb[j], &pzeta[j]);
    }
    RayAccum& acc = ray.acc;
    for (uint32_t k = 0; k < np; ++k) {
      const Piece& q = pc[k];
      if (q.split) {
        const Split& x = sp[q.split - 1];
        detail::integrateBetween(tf, x.c0, x.c1, x.s0, x.s1, x.len, acc, weights);
      } else if (acc.T != 0) {
        const double wf = pwf[k], wb = pwb[k];
        acc.r += acc.T * (q.fr * wf + q.kr * wb);
        acc.g += acc.T * (q.fg * wf + q.kg * wb);
        acc.b += acc.T * (q.fb * wf + q.kb * wb);
        acc.T *= pzeta[k];
      }
    }
  }
  return i;
}

}  // namespace

uint32_t Sweep::composite(TileWorker& w, double zlimit, bool final) {
  const TFTable& tf = *tf_;
  const TFLookup& lookup = tf_lookup_;
  switch (integrator_) {
    case Integrator::Paper:
      return compositeWith(w, zlimit, final, [&](Ray& ray, const ListEntry* e, uint32_t n, double tscale, double zl) {
        return walkSegments(tf, lookup, ray, e, n, tscale, zl,
                            [](const TFTable& t, const detail::Cursor&, const detail::Cursor&, double s0, double s1,
                               double len, RayAccum& acc) { integratePaper(t, s0, s1, len, acc); });
      });
    case Integrator::PreintegratedTable:
      return compositeWith(w, zlimit, final, [&](Ray& ray, const ListEntry* e, uint32_t n, double tscale, double zl) {
        return walkPieces(tf, lookup, ray, e, n, tscale, zl, tableSegmentWeights,
                          [](const double*, const double*, double*, double*, double*) { return false; });
      });
    default:
      return compositeWith(w, zlimit, final, [&](Ray& ray, const ListEntry* e, uint32_t n, double tscale, double zl) {
        return walkPieces(
            tf, lookup, ray, e, n, tscale, zl,
            [](double a, double b, double* wf, double* wb, double* zeta)
                ZSWEEP_INLINE { linearSegmentWeights(a, b, wf, wb, zeta); },
            [](const double* a, const double* b, double* wf, double* wb, double* zeta)
                ZSWEEP_INLINE { return special::seriesTier0Pair(a, b, wf, wb, zeta); });
      });
  }
}

template <class Walk>
uint32_t Sweep::compositeWith(TileWorker& w, double zlimit, bool final, Walk walk) {
  ++w.stats.compositing_passes;
  PixelLists& L = w.lists;
  const double zl = final ? std::numeric_limits<double>::max() : zlimit;
  uint32_t max_left = 0;
  const int bx0 = L.x0, bx1 = L.x1, by0 = L.y0, by1 = L.y1;
  L.clearBox();
  for (int iy = by0; iy <= by1; ++iy) {
    for (int ix = bx0; ix <= bx1; ++ix) {
      const uint32_t p = uint32_t(iy) * uint32_t(w.w) + uint32_t(ix);
      const double hz = L.headZ(p);
      if (hz == std::numeric_limits<double>::infinity()) continue;
      if (hz <= zl) {
        PixelState& px = L.pixel(p);
        Ray ray(px);
        L.consume(p, walk(ray, L.entries(p), L.count(p), w.tscale[p], zl));
        ray.store(px);
      }
      const uint32_t left = L.count(p);
      if (left > 0) {
        max_left = std::max(max_left, left);
        L.expandBox(ix, iy, ix, iy);
      }
    }
  }
  return max_left;
}

void Sweep::writeTile(const TileWorker& w, const RenderOptions& opt) {
  for (int iy = 0; iy < w.h; ++iy)
    for (int ix = 0; ix < w.w; ++ix) {
      const PixelState& px = w.lists.pixel(size_t(iy) * w.w + ix);
      const size_t p = size_t(iy + w.oy) * size_t(width_) + size_t(ix + w.ox);
      const double T = std::min(1.0, std::max(0.0, px.T));
      const double c[3] = {px.r + T * opt.background[0], px.g + T * opt.background[1], px.b + T * opt.background[2]};
      for (int k = 0; k < 3; ++k) {
        const double v = std::isfinite(c[k]) ? std::min(1.0, std::max(0.0, c[k])) : 0.0;
        rgbaf_[4 * p + k] = float(v);
        rgba8_[4 * p + k] = uint8_t(std::floor(255.0 * v + 0.5));
      }
      rgbaf_[4 * p + 3] = float(1.0 - T);
      rgba8_[4 * p + 3] = 255;
    }
}

template <bool kPersp>
void Sweep::sweepTileFaces(TileWorker& w, int tile) {
  RasterVertex tris[10][3];
  uint32_t epoch = 0;
  for (uint32_t i = tile_offsets_[tile]; i < tile_offsets_[tile + 1]; ++i) {
    const FaceRec& f = tile_faces_[i];
    const uint32_t e = f.epoch_flags >> 3;
    // At a z-target only when some list holds 3K/4 entries: a pass costs a
    // scan of the box and each flushed ray's state, so fuller passes pay.
    if (w.k_trigger || (e != epoch && w.pending >= w.k - w.k / 4)) {
      // Every face of this tile before f is projected and every later one
      // lies at depth >= f's first vertex: entries up to there are final.
      const double ze = std::min({vq_[f.v[0]].z, vq_[f.v[1]].z, vq_[f.v[2]].z});
      const uint32_t left = composite(w, ze, false);
      if (w.k_trigger) {
        // A list could not be flushed below K: let K grow (paper: 2K, 4K, ...).
        while (left > w.k) {
          w.k *= 2;
          ++w.stats.threshold_doublings;
        }
        w.k_trigger = false;
      }
      w.pending = left;
    }
    epoch = e;
    int bounds[4];
    if (simpleBounds(f.v, bounds)) {
      const ScreenVertex &u0 = sv_[f.v[0]], &u1 = sv_[f.v[1]], &u2 = sv_[f.v[2]];
      // Vertices in one interval: every intersection is (s is clamped to
      // their range), and its entry says which (kTFIntervalShift).
      const uint32_t tfu = u0.tfu == u1.tfu && u0.tfu == u2.tfu ? u0.tfu : 0u;
      double smin, smax;
      scalarRange(u0, u1, u2, &smin, &smax);
      rasterize<kPersp>(w, u0.rv, u1.rv, u2.rv, bounds, (f.epoch_flags & 7u) | tfu << kTFIntervalShift, smin, smax);
    } else {
      double smin, smax;
      const int nt = projectFace(f.v, tris, &smin, &smax);
      for (int k = 0; k < nt; ++k) {
        rasterBounds(tris[k], &bounds[0], &bounds[1], &bounds[2], &bounds[3]);
        rasterize<kPersp>(w, tris[k][0], tris[k][1], tris[k][2], bounds, f.epoch_flags & 7u, smin, smax);
      }
    }
  }
}

void Sweep::renderTile(TileWorker& w, int tile, const RenderOptions& opt) {
  w.ox = (tile % tiles_x_) * kTileSize;
  w.oy = (tile / tiles_x_) * kTileSize;
  w.w = std::min(kTileSize, width_ - w.ox);
  w.h = std::min(kTileSize, height_ - w.oy);
  w.k = uint32_t(opt.initial_k);
  w.k_trigger = false;
  w.pending = 0;
  w.lists.reset(w.w, w.h);
  w.tscale.resize(size_t(w.w) * w.h);
  for (int iy = 0; iy < w.h; ++iy)
    for (int ix = 0; ix < w.w; ++ix) w.tscale[size_t(iy) * w.w + ix] = view_->depthToPath(ix + w.ox, iy + w.oy);
  if (!seed_z_.empty())
    for (int iy = 0; iy < w.h; ++iy)
      for (int ix = 0; ix < w.w; ++ix) {
        const size_t g = size_t(iy + w.oy) * width_ + ix + w.ox;
        uint32_t count;
        if (!std::isnan(seed_z_[g]))
          w.lists.insert(uint32_t(iy * w.w + ix), seed_z_[g], seed_s_[g], kFlipsInside, &count);
      }
  if (view_->perspective)
    sweepTileFaces<true>(w, tile);
  else
    sweepTileFaces<false>(w, tile);
  composite(w, 0, true);
  w.stats.final_k = std::max(w.stats.final_k, w.k);
  writeTile(w, opt);
}

void Sweep::render(const Mesh& mesh, const TFTable& tf, const View& view, const RenderOptions& opt,
                   RenderStats* stats) {
  mesh_ = &mesh;
  tf_ = &tf;
  tf_lookup_.build(tf);
  view_ = &view;
  integrator_ = opt.integrator;
  width_ = view.width;
  height_ = view.height;
  tiles_x_ = (width_ + kTileSize - 1) / kTileSize;
  tiles_y_ = (height_ + kTileSize - 1) / kTileSize;
  // Every parallel phase below writes each chunk's results to places fixed
  // by the chunk alone, so the frame is the same with any number of threads.
  pool_.setSize(opt.threads);
#if defined(__EMSCRIPTEN__)
  // A pthread module has a fixed pool of Workers for every renderer in it:
  // give them back at the end of the frame (also when it throws).
  struct GiveBack {
    WorkerPool& p;
    ~GiveBack() { p.stop(); }
  } give_back{pool_};
#endif
  sort_tmp_bytes_ = collect_tmp_bytes_ = bin_tmp_bytes_ = 0;

  zn_ = 0;
  viewVertices(mesh, view);
  if (view.perspective) setupPerspective(mesh, view);
  updateTFIntervals();
  transformVertices(mesh, view);
  sortVertices(opt.reuse_order, stats);
  seed_z_.clear();
  seed_s_.clear();
  if (view.perspective) seedEyeCell(mesh, view);
  if (opt.skip_invisible) updateVisibility();
  auto tc = Clock::now();
  collectFaces(opt.skip_invisible, stats);
  stats->collect_ms = msSince(tc);
  tc = Clock::now();
  binFaces();
  stats->bin_ms = msSince(tc);
  stats->faces_projected = faces_.size();
  if (detail::frame_digest_for_testing) {
    detail::frame_digest_for_testing->faces = hashBytes(faces_.data(), faces_.size() * sizeof(FaceRec));
    detail::frame_digest_for_testing->tiles =
        hashBytes(tile_faces_.data(), tile_faces_.size() * sizeof(FaceRec),
                  hashBytes(tile_offsets_.data(), tile_offsets_.size() * sizeof(uint32_t)));
  }

  const size_t np = size_t(width_) * size_t(height_);
  rgba8_.resize(np * 4);
  rgbaf_.resize(np * 4);
  // Tiles are independent once the faces are binned: workers take them from
  // a shared counter, each with its own lists, and write disjoint pixels.
  const int ntiles = tiles_x_ * tiles_y_;
  const int nthreads = ntiles > 1 ? std::max(1, std::min(pool_.threads(), ntiles)) : 1;
  // Each worker's state on cache lines of its own: its lists and counters
  // are written at every sample, and a neighbour's on the same line would
  // bounce it between the cores.
  struct alignas(128) Slot {
    TileWorker w;
    size_t peak = 0;  // largest list memory of a tile
  };
  std::vector<Slot> workers(static_cast<size_t>(nthreads));
  // With several threads, the busiest tiles (most faces) first, so that no
  // thread is left with a long tile at the end; tiles are independent and
  // their statistics sums and maxima, so the order changes nothing else.
  std::vector<int> tile_order(static_cast<size_t>(ntiles));
  for (int t = 0; t < ntiles; ++t) tile_order[size_t(t)] = t;
  if (nthreads > 1)
    std::stable_sort(tile_order.begin(), tile_order.end(), [&](int a, int b) {
      return tile_offsets_[size_t(a) + 1] - tile_offsets_[size_t(a)] >
             tile_offsets_[size_t(b) + 1] - tile_offsets_[size_t(b)];
    });
  std::atomic<int> next{0};
  auto work = [&](int id) {
    if (id >= nthreads) return;
    TileWorker& w = workers[size_t(id)].w;
    for (int i; (i = next.fetch_add(1)) < ntiles;) {
      renderTile(w, tile_order[size_t(i)], opt);
      workers[size_t(id)].peak = std::max(workers[size_t(id)].peak, w.lists.bytes());
    }
  };
  tc = Clock::now();
  if (nthreads > 1)
    pool_.run(work);
  else
    work(0);
  stats->tiles_ms = msSince(tc);
  stats->threads_used = uint32_t(nthreads);
  size_t lists_peak = 0;
  for (int i = 0; i < nthreads; ++i) {
    const RenderStats& ws = workers[size_t(i)].w.stats;
    stats->intersections += ws.intersections;
    stats->max_list_length = std::max(stats->max_list_length, ws.max_list_length);
    stats->threshold_doublings += ws.threshold_doublings;
    stats->final_k = std::max(stats->final_k, ws.final_k);
    stats->compositing_passes += ws.compositing_passes;
    for (int k = 0; k < 4; ++k) stats->insertion_depth_histogram[k] += ws.insertion_depth_histogram[k];
    lists_peak += workers[size_t(i)].peak;
  }
  // What the frame keeps, plus the largest of the temporaries of its phases
  // (sort, face collection, binning, tile lists: never alive at once).
  const size_t kept_bytes = vq_.capacity() * sizeof(glm::dvec3) + sv_.capacity() * sizeof(ScreenVertex) +
                            pb_.capacity() * sizeof(PixelBounds) +
                            (order_.capacity() + rank_.capacity() + prev_order_.capacity()) * sizeof(uint32_t) +
                            faces_.capacity() * sizeof(FaceRec) + tile_offsets_.capacity() * sizeof(uint32_t) +
                            tile_faces_.capacity() * sizeof(FaceRec) + rgba8_.capacity() +
                            rgbaf_.capacity() * sizeof(float) + seed_z_.capacity() * sizeof(double) +
                            seed_s_.capacity() * sizeof(float) + visible_.capacity() + cell_skip_.capacity() +
                            side_.capacity() + vertex_tfu_.capacity() * sizeof(uint16_t);
  stats->peak_memory_bytes = kept_bytes + std::max({lists_peak, sort_tmp_bytes_, collect_tmp_bytes_, bin_tmp_bytes_});
}

void Sweep::seedEyeCell(const Mesh& mesh, const View& view) {
  // An eye inside the mesh: every ray starts inside the cell E holding the
  // eye. Seed each pixel with the line's last crossing of E's boundary at or
  // behind the near plane, marked as a boundary crossing, so the parity is
  // "inside" and the scalar at the eye is interpolated as the contract says.
  // E is located from a point a near-plane depth in front of the eye, so an eye
  // exactly on a face, edge or vertex finds the cell the view looks into; rays
  // that leave through another cell at the eye then start from the eye's
  // scalar, and their crossings at the eye fall before the near plane.
  const glm::dvec3 probe(0.0, 0.0, zn_);
  // A probe clearly outside the mesh's bounding box is in no cell (the
  // margin dwarfs the rounding of the view transform): no search.
  {
    const glm::dvec3 w = view.eye + view.forward * zn_;
    const double* b = mesh.bounds;
    const double margin = 1e-6 * (std::fabs(b[1] - b[0]) + std::fabs(b[3] - b[2]) + std::fabs(b[5] - b[4]) +
                                  std::fabs(w.x) + std::fabs(w.y) + std::fabs(w.z));
    if (w.x < b[0] - margin || w.x > b[1] + margin || w.y < b[2] - margin || w.y > b[3] + margin ||
        w.z < b[4] - margin || w.z > b[5] + margin)
      return;
  }
  sideBits(probe, probe);
  uint32_t tri[kMaxCellTriangles][3];
  for (size_t c = 0; c < mesh.numCells(); ++c) {
    const CellFaces& cf = *cellFaces(mesh.cell_types[c]);
    const uint32_t* v = mesh.cellVertices(c);
    if (cellSides(v, cf.num_vertices)) continue;  // the box test below would fail
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int i = 0; i < cf.num_vertices; ++i) {
      glm::dvec3 q = vq_[v[i]];
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    if (lo.x > probe.x || lo.y > probe.y || lo.z > probe.z || hi.x < probe.x || hi.y < probe.y || hi.z < probe.z)
      continue;
    const int nt = cellTriangles(cf, v, tri);
    glm::dvec3 q[kMaxCellTriangles][3];
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) q[t][k] = vq_[tri[t][k]];
    // Inside test: parity of crossings along one (slightly tilted) half-line.
    int crossings = 0;
    for (int t = 0; t < nt; ++t) {
      if (triangleCollapsed(tri[t])) continue;
      double z, w[3];
      if (lineTriangle(1e-7, 3e-7, q[t][0], q[t][1], q[t][2], &z, w, probe) && z > probe.z) ++crossings;
    }
    if (crossings % 2 == 0) continue;
    seed_z_.assign(size_t(width_) * height_, std::numeric_limits<double>::quiet_NaN());
    seed_s_.assign(size_t(width_) * height_, 0.f);
    for (int iy = 0; iy < height_; ++iy)
      for (int ix = 0; ix < width_; ++ix) {
        const double xs = (ix + 0.5 - view.half_w) / view.focal, ys = -(iy + 0.5 - view.half_h) / view.focal;
        double bz = -std::numeric_limits<double>::infinity(), bs = 0;
        bool found = false;
        for (int t = 0; t < nt; ++t) {
          if (triangleCollapsed(tri[t])) continue;
          double z, w[3];
          // A little slack in the edge tests: a line through the eye on an
          // edge of E must not slip between its triangles.
          if (!lineTriangle(xs, ys, q[t][0], q[t][1], q[t][2], &z, w, glm::dvec3(0.0), 1e-9) || z > zn_) continue;
          if (z > bz) {
            bz = z;
            bs = w[0] * mesh.scalars[tri[t][0]] + w[1] * mesh.scalars[tri[t][1]] + w[2] * mesh.scalars[tri[t][2]];
            found = true;
          }
        }
        if (found) {
          seed_z_[size_t(iy) * width_ + ix] = std::min(bz, 0.0);
          seed_s_[size_t(iy) * width_ + ix] = float(bs);
        }
      }
    return;
  }
}

}  // namespace zsweep
