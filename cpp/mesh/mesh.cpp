#include "mesh/mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <new>
#include <string>

namespace zsweep {

namespace {

// Divergence-theorem volume over the face table (faces fanned locally),
// relative to vertex 0 to limit cancellation far from the origin.
double rawVolume(const CellFaces& cf, const uint32_t* v, const double* p) {
  const double* o = p + 3 * size_t(v[0]);
  double vol = 0;
  for (int f = 0; f < cf.num_faces; ++f) {
    const int* lf = cf.face[f];
    for (int k = 1; k + 1 < cf.face_size[f]; ++k) {
      const double* a = p + 3 * size_t(v[lf[0]]);
      const double* b = p + 3 * size_t(v[lf[k]]);
      const double* c = p + 3 * size_t(v[lf[k + 1]]);
      double ax = a[0] - o[0], ay = a[1] - o[1], az = a[2] - o[2];
      double bx = b[0] - o[0], by = b[1] - o[1], bz = b[2] - o[2];
      double cx = c[0] - o[0], cy = c[1] - o[1], cz = c[2] - o[2];
      vol += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    }
  }
  return vol / 6.0;
}

// Sign of rawVolume on VTK's parametric reference cell of each type: the
// face tables are outward for some types and inward for others.
double referenceSign(uint8_t type) {
  static const double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  static const double hex[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  static const double wedge[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1};
  static const double pyr[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1};
  static const uint32_t ids[] = {0, 1, 2, 3, 4, 5, 6, 7};
  const double* p = type == 10 ? tet : type == 12 ? hex : type == 13 ? wedge : pyr;
  return rawVolume(*cellFaces(type), ids, p) > 0 ? 1.0 : -1.0;
}

void reorderInverted(uint8_t type, uint32_t* v) {
  switch (type) {
    case 10: std::swap(v[1], v[2]); break;
    case 12:
      for (int i = 0; i < 4; ++i) std::swap(v[i], v[i + 4]);
      break;
    case 13:
      for (int i = 0; i < 3; ++i) std::swap(v[i], v[i + 3]);
      break;
    case 14: std::swap(v[1], v[3]); break;
  }
}

const char* typeName(uint8_t t) {
  switch (t) {
    case 10: return "tetrahedron";
    case 12: return "hexahedron";
    case 13: return "wedge";
    case 14: return "pyramid";
  }
  return "unknown";
}

Status invalid(std::string m) { return Status::error(StatusCode::InvalidMesh, std::move(m)); }

// Volume inside the boundary triangles (outward by their cells, relative to
// the box centre): the cells' volume unless cells overlap and cancel, since
// the inside of a ray is decided by its boundary crossings.
double enclosedVolume(const Mesh& m) {
  const double o[3] = {(m.bounds[0] + m.bounds[1]) * 0.5, (m.bounds[2] + m.bounds[3]) * 0.5,
                       (m.bounds[4] + m.bounds[5]) * 0.5};
  double vol = 0;
  uint32_t tri[kMaxCellTriangles][3];
  for (size_t k = 0; k < m.kept.size(); ++k) {
    const uint16_t mask = m.kept_boundary_mask[k];
    if (!mask) continue;
    const uint32_t c = m.kept[k];
    const int n = cellTriangles(*cellFaces(m.cell_types[c]), m.cellVertices(c), tri);
    double cell = 0;
    for (int t = 0; t < n; ++t) {
      if (!(mask >> t & 1)) continue;
      double q[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) q[i][j] = m.points[3 * size_t(tri[t][i]) + j] - o[j];
      cell += q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) - q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
              q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
    }
    vol += cell * outwardSign(m.cell_types[c]) / 6.0;
  }
  return vol;
}

Status buildMeshImpl(const MeshInput& in, Mesh* out, LoadReport* report) {
  auto t0 = std::chrono::steady_clock::now();
  if (in.num_points == 0) return invalid("mesh has no points");
  if (in.num_cells == 0) return invalid("mesh has no cells");
  if (!in.points || !in.scalars || !in.cell_types || !in.connectivity)
    return Status::error(StatusCode::InvalidArgument, "mesh arrays must not be null");
  if (in.num_points >= 0xffffffffu || in.num_cells >= 0xffffffffu || in.connectivity_size >= 0xffffffffu)
    return invalid("mesh too large: at most 2^32-1 points, cells and connectivity entries");

  for (size_t i = 0; i < in.num_points; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = in.points[3 * i + k];
      if (!std::isfinite(x))
        return invalid("point " + std::to_string(i) + " has a non-finite coordinate (" + std::to_string(x) + ")");
      // Differences and products of coordinates must not overflow a double.
      if (std::fabs(x) > kMaxCoordinate)
        return invalid("point " + std::to_string(i) + " has coordinate " + fmtG(x) + ", beyond the supported +-" +
                       fmtG(kMaxCoordinate));
    }
    if (!std::isfinite(in.scalars[i])) return invalid("point " + std::to_string(i) + " has a non-finite scalar");
  }
  size_t pos = 0;
  LoadReport rep;
  for (size_t c = 0; c < in.num_cells; ++c) {
    int nv = cellVertexCount(in.cell_types[c]);
    if (nv == 0)
      return invalid("cell " + std::to_string(c) + " has unknown VTK type " + std::to_string(int(in.cell_types[c])) +
                     " (supported: 10 tetra, 12 hexahedron, 13 wedge, 14 pyramid)");
    if (pos + nv > in.connectivity_size)
      return invalid("cell " + std::to_string(c) + " runs past the end of the connectivity array");
    for (int k = 0; k < nv; ++k)
      if (in.connectivity[pos + k] >= in.num_points)
        return invalid("cell " + std::to_string(c) + " (" + typeName(in.cell_types[c]) + ") refers to point " +
                       std::to_string(in.connectivity[pos + k]) + ", but the mesh has " +
                       std::to_string(in.num_points) + " points");
    switch (in.cell_types[c]) {
      case 10: ++rep.tetra; break;
      case 12: ++rep.hexahedra; break;
      case 13: ++rep.wedges; break;
      case 14: ++rep.pyramids; break;
    }
    pos += nv;
  }
  if (pos != in.connectivity_size)
    return invalid("connectivity has " + std::to_string(in.connectivity_size) + " entries but the cells use " +
                   std::to_string(pos));

  Mesh m;
  const size_t np = in.num_points, nc = in.num_cells;
  m.num_points = np;
  m.points.assign(in.points, in.points + 3 * np);
  m.scalars.assign(in.scalars, in.scalars + np);
  m.cell_types.assign(in.cell_types, in.cell_types + nc);
  m.connectivity.assign(in.connectivity, in.connectivity + in.connectivity_size);
  m.cell_offsets.resize(nc + 1);
  for (size_t c = 0, o = 0; c < nc; ++c) {
    m.cell_offsets[c] = uint32_t(o);
    o += cellVertexCount(m.cell_types[c]);
  }
  m.cell_offsets[nc] = uint32_t(in.connectivity_size);

  for (int k = 0; k < 3; ++k) m.bounds[2 * k] = m.bounds[2 * k + 1] = m.points[k];
  m.scalar_min = m.scalar_max = m.scalars[0];
  for (size_t i = 0; i < np; ++i) {
    for (int k = 0; k < 3; ++k) {
      m.bounds[2 * k] = std::min(m.bounds[2 * k], m.points[3 * i + k]);
      m.bounds[2 * k + 1] = std::max(m.bounds[2 * k + 1], m.points[3 * i + k]);
    }
    m.scalar_min = std::min<double>(m.scalar_min, m.scalars[i]);
    m.scalar_max = std::max<double>(m.scalar_max, m.scalars[i]);
  }

  // Orientation: reorder inverted cells; count (but keep) zero-volume ones.
  const double sign[4] = {referenceSign(10), referenceSign(12), referenceSign(13), referenceSign(14)};
  auto signIndex = [](uint8_t t) { return t == 10 ? 0 : t == 12 ? 1 : t == 13 ? 2 : 3; };
  for (size_t c = 0; c < nc; ++c) {
    uint8_t t = m.cell_types[c];
    uint32_t* v = m.connectivity.data() + m.cell_offsets[c];
    const CellFaces& cf = *cellFaces(t);
    double vol = rawVolume(cf, v, m.points.data()) * sign[signIndex(t)];
    // Zero relative to the cell's size: |V| <= 1e-12 * (longest bbox side)^3.
    double ext = 0;
    for (int k = 0; k < 3; ++k) {
      double lo = m.points[3 * size_t(v[0]) + k], hi = lo;
      for (int i = 1; i < cf.num_vertices; ++i) {
        double x = m.points[3 * size_t(v[i]) + k];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      ext = std::max(ext, hi - lo);
    }
    rep.cells_volume += std::fabs(vol);
    if (std::fabs(vol) <= 1e-12 * ext * ext * ext) {
      ++rep.zero_volume_cells;
    } else if (vol < 0) {
      reorderInverted(t, v);
      ++rep.inverted_cells_reordered;
    }
  }

  // Triangle slots per cell, grouped by their smallest vertex id to find the
  // pairs (interior) and singles (boundary) without a global hash table.
  std::vector<uint32_t> slot_offset(nc + 1);
  for (size_t c = 0; c < nc; ++c) {
    const CellFaces& cf = *cellFaces(m.cell_types[c]);
    int n = 0;
    for (int f = 0; f < cf.num_faces; ++f) n += cf.face_size[f] == 3 ? 1 : 2;
    slot_offset[c + 1] = slot_offset[c] + n;
  }
  const size_t nslots = slot_offset[nc];
  std::vector<uint32_t> group_offset(np + 1, 0);
  uint32_t tri[kMaxCellTriangles][3];
  auto sorted3 = [](const uint32_t t[3], uint32_t s[3]) {
    s[0] = t[0];
    s[1] = t[1];
    s[2] = t[2];
    if (s[0] > s[1]) std::swap(s[0], s[1]);
    if (s[1] > s[2]) std::swap(s[1], s[2]);
    if (s[0] > s[1]) std::swap(s[0], s[1]);
  };
  for (size_t c = 0; c < nc; ++c) {
    int n = cellTriangles(*cellFaces(m.cell_types[c]), m.cellVertices(c), tri);
    for (int k = 0; k < n; ++k) {
      if (triangleCollapsed(tri[k])) {
        ++rep.collapsed_triangles_dropped;
        continue;
      }
      uint32_t s[3];
      sorted3(tri[k], s);
      ++group_offset[s[0] + 1];
    }
  }
  for (size_t i = 0; i < np; ++i) group_offset[i + 1] += group_offset[i];
  struct Entry {
    uint32_t b, c, slot, cell;
  };
  std::vector<Entry> entries(group_offset[np]);
  {
    std::vector<uint32_t> fill(group_offset.begin(), group_offset.end() - 1);
    for (size_t c = 0; c < nc; ++c) {
      int n = cellTriangles(*cellFaces(m.cell_types[c]), m.cellVertices(c), tri);
      for (int k = 0; k < n; ++k) {
        if (triangleCollapsed(tri[k])) continue;
        uint32_t s[3];
        sorted3(tri[k], s);
        entries[fill[s[0]]++] = {s[1], s[2], slot_offset[c] + k, uint32_t(c)};
      }
    }
  }
  constexpr uint32_t kNone = kNoCell;
  std::vector<uint32_t> neighbor(nslots, kNone);  // kNone: boundary or collapsed
  std::vector<uint8_t> is_boundary_vertex(np, 0);
  std::vector<uint8_t> slot_valid(nslots, 0);
  size_t unique_tris = 0, boundary_tris = 0;
  for (size_t v = 0; v < np; ++v) {
    Entry* b = entries.data() + group_offset[v];
    Entry* e = entries.data() + group_offset[v + 1];
    std::sort(b, e, [](const Entry& x, const Entry& y) { return x.b != y.b ? x.b < y.b : x.c < y.c; });
    for (Entry* i = b; i < e;) {
      Entry* j = i + 1;
      while (j < e && j->b == i->b && j->c == i->c) ++j;
      ++unique_tris;
      for (Entry* k = i; k < j; ++k) slot_valid[k->slot] = 1;
      // Pairs are interior; a lone (or odd, non-conforming) use is boundary.
      size_t cnt = size_t(j - i);
      for (size_t k = 0; k + 1 < cnt; k += 2) {
        neighbor[i[k].slot] = i[k + 1].cell;
        neighbor[i[k + 1].slot] = i[k].cell;
      }
      if (cnt % 2 == 1) {
        ++boundary_tris;
        is_boundary_vertex[v] = is_boundary_vertex[i->b] = is_boundary_vertex[i->c] = 1;
      }
      i = j;
    }
  }
  entries = std::vector<Entry>();
  group_offset = std::vector<uint32_t>();

  // Sparsification (3.5.1): keep cells with a boundary triangle; then greedily
  // drop a cell and mark its face neighbours essential, until every cell is
  // dropped or essential. Every face keeps at least one of its cells.
  enum : uint8_t { kUndecided = 0, kEssential = 1, kDropped = 2 };
  std::vector<uint8_t> state(nc, kUndecided);
  for (size_t c = 0; c < nc; ++c)
    for (uint32_t s = slot_offset[c]; s < slot_offset[c + 1]; ++s)
      if (slot_valid[s] && neighbor[s] == kNone) {
        state[c] = kEssential;
        break;
      }
  for (size_t c = 0; c < nc; ++c) {
    if (state[c] != kUndecided) continue;
    state[c] = kDropped;
    for (uint32_t s = slot_offset[c]; s < slot_offset[c + 1]; ++s)
      if (neighbor[s] != kNone) state[neighbor[s]] = kEssential;
  }
  m.cell_flags.assign(nc, 0);
  m.kept_slot_offset.push_back(0);
  for (size_t c = 0; c < nc; ++c) {
    if (state[c] == kDropped) continue;
    uint16_t mask = 0, owned = 0;
    for (uint32_t s = slot_offset[c]; s < slot_offset[c + 1]; ++s) {
      const uint16_t bit = uint16_t(1u << (s - slot_offset[c]));
      const uint32_t nb = neighbor[s];
      if (slot_valid[s] && nb == kNone) mask |= bit;
      // Each face is projected once: by its only kept cell, or by the lower
      // of two kept ones. A triangle a collapsed cell shares with itself
      // bounds nothing and is left out.
      if (slot_valid[s] && (nb == kNone || state[nb] == kDropped || nb > c)) owned |= bit;
      m.kept_neighbors.push_back(nb);
    }
    if (mask) m.cell_flags[c] |= 1;
    m.kept.push_back(uint32_t(c));
    m.kept_boundary_mask.push_back(mask);
    m.kept_owned_mask.push_back(owned);
    m.kept_slot_offset.push_back(uint32_t(m.kept_neighbors.size()));
  }
  m.kept_neighbors.shrink_to_fit();
  m.kept_owned_mask.shrink_to_fit();
  m.kept_slot_offset.shrink_to_fit();
  neighbor = std::vector<uint32_t>();
  slot_valid = std::vector<uint8_t>();
  slot_offset = std::vector<uint32_t>();
  m.kept.shrink_to_fit();
  m.kept_boundary_mask.shrink_to_fit();

  // Use sets of the kept cells, and their scalar ranges.
  const size_t nk = m.kept.size();
  m.use_offsets.assign(np + 1, 0);
  m.kept_smin.resize(nk);
  m.kept_smax.resize(nk);
  for (size_t k = 0; k < nk; ++k) {
    size_t c = m.kept[k];
    int nv = cellVertexCount(m.cell_types[c]);
    const uint32_t* v = m.cellVertices(c);
    float lo = m.scalars[v[0]], hi = lo;
    for (int i = 0; i < nv; ++i) {
      ++m.use_offsets[v[i] + 1];
      lo = std::min(lo, m.scalars[v[i]]);
      hi = std::max(hi, m.scalars[v[i]]);
    }
    m.kept_smin[k] = lo;
    m.kept_smax[k] = hi;
  }
  for (size_t i = 0; i < np; ++i) m.use_offsets[i + 1] += m.use_offsets[i];
  m.use_cells.resize(m.use_offsets[np]);
  {
    std::vector<uint32_t> fill(m.use_offsets.begin(), m.use_offsets.end() - 1);
    for (size_t k = 0; k < nk; ++k) {
      size_t c = m.kept[k];
      int nv = cellVertexCount(m.cell_types[c]);
      const uint32_t* v = m.cellVertices(c);
      for (int i = 0; i < nv; ++i) m.use_cells[fill[v[i]]++] = uint32_t(k);
    }
  }

  rep.enclosed_volume = enclosedVolume(m);
  rep.points = np;
  rep.cells = nc;
  rep.triangles = unique_tris;
  rep.boundary_triangles = boundary_tris;
  for (size_t i = 0; i < np; ++i) rep.boundary_vertices += is_boundary_vertex[i];
  rep.cells_kept = nk;
  rep.preprocess_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  *out = std::move(m);
  if (report) *report = rep;
  return Status::success();
}

}  // namespace

std::string fmtG(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double cellSignedVolume(uint8_t type, const uint32_t* v, const double* points) {
  const CellFaces* cf = cellFaces(type);
  if (!cf) return 0;
  return rawVolume(*cf, v, points) * referenceSign(type);
}

double outwardSign(uint8_t type) {
  static const double sign[4] = {referenceSign(10), referenceSign(12), referenceSign(13), referenceSign(14)};
  return sign[type == 10 ? 0 : type == 12 ? 1 : type == 13 ? 2 : 3];
}

size_t Mesh::memoryBytes() const {
  return points.capacity() * sizeof(double) + scalars.capacity() * sizeof(float) + cell_types.capacity() +
         (cell_offsets.capacity() + connectivity.capacity() + kept.capacity() + use_offsets.capacity() +
          use_cells.capacity()) *
             sizeof(uint32_t) +
         (kept_boundary_mask.capacity() + kept_owned_mask.capacity()) * sizeof(uint16_t) +
         (kept_slot_offset.capacity() + kept_neighbors.capacity()) * sizeof(uint32_t) + cell_flags.capacity() +
         (kept_smin.capacity() + kept_smax.capacity()) * sizeof(float);
}

Status buildMesh(const MeshInput& in, Mesh* out, LoadReport* report) {
#if defined(__cpp_exceptions)
  try {
    return buildMeshImpl(in, out, report);
  } catch (const std::bad_alloc&) {
    return Status::error(StatusCode::OutOfMemory,
                         "not enough memory to preprocess a mesh of " + std::to_string(in.num_cells) + " cells");
  }
#else
  return buildMeshImpl(in, out, report);
#endif
}

}  // namespace zsweep
