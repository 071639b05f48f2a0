#include "sweep/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace zsweep {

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
                  double w[3]) {
  glm::dvec3 d(xs, ys, 1.0);
  glm::dvec3 e1 = b - a, e2 = c - a;
  glm::dvec3 pv = glm::cross(d, e2);
  double det = glm::dot(e1, pv);
  if (det == 0) return false;
  double inv = 1.0 / det;
  glm::dvec3 tv = -a;  // line origin is the eye (0,0,0)
  double u = glm::dot(tv, pv) * inv;
  if (u < 0 || u > 1) return false;
  glm::dvec3 qv = glm::cross(tv, e1);
  double v = glm::dot(d, qv) * inv;
  if (v < 0 || u + v > 1) return false;
  *z = glm::dot(e2, qv) * inv;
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

void Sweep::releaseFrame() {
  lists_ = PixelLists();
  vq_ = {};
  sx_ = {};
  sy_ = {};
  simple_ = {};
  keys_ = {};
}

void Sweep::transformVertices(const Mesh& mesh, const View& view) {
  const size_t n = mesh.num_points;
  vq_.resize(n);
  sx_.resize(n);
  sy_.resize(n);
  simple_.resize(n);
  const double lo_x = -kGuardBand, hi_x = width_ + kGuardBand;
  const double lo_y = -kGuardBand, hi_y = height_ + kGuardBand;
  for (size_t i = 0; i < n; ++i) {
    glm::dvec3 q = view.toView(&mesh.points[3 * i]);
    vq_[i] = q;
    bool ok = !view.perspective || q.z >= zn_;
    double px = 0, py = 0;
    if (ok) {
      view.toScreen(q, &px, &py);
      ok = px >= lo_x && px <= hi_x && py >= lo_y && py <= hi_y;
    }
    sx_[i] = px;
    sy_[i] = py;
    simple_[i] = ok;
  }
}

void Sweep::sortVertices(bool reuse, RenderStats* stats) {
  auto t0 = Clock::now();
  const Mesh& m = *mesh_;
  const size_t n = m.num_points;
  // Only vertices of kept cells take part in the sweep.
  size_t used = 0;
  for (size_t v = 0; v < n; ++v) used += m.use_offsets[v + 1] > m.use_offsets[v];
  auto less = [&](uint32_t a, uint32_t b) { return vq_[a].z < vq_[b].z || (vq_[a].z == vq_[b].z && a < b); };
  bool done = false;
  if (reuse && prev_order_.size() == used) {
    // Start from the last frame's order (paper 3.5.2): insertion sort, which is
    // linear when the order barely changed; give up past a budget of moves.
    order_ = prev_order_;
    size_t budget = 8 * used + 1024, moves = 0;
    bool ok = true;
    for (size_t i = 1; i < used && ok; ++i) {
      uint32_t x = order_[i];
      size_t j = i;
      while (j > 0 && less(x, order_[j - 1])) {
        order_[j] = order_[j - 1];
        --j;
        if (++moves > budget) { ok = false; break; }
      }
      order_[j] = x;
    }
    if (ok) {
      done = true;
      stats->order_reused = true;
    }
  }
  if (!done) {
    if (reuse && prev_order_.size() == used) {
      // Mostly sorted already: std::sort does well on it.
      order_ = prev_order_;
    } else {
      order_.clear();
      order_.reserve(used);
      for (size_t v = 0; v < n; ++v)
        if (m.use_offsets[v + 1] > m.use_offsets[v]) order_.push_back(uint32_t(v));
    }
    std::sort(order_.begin(), order_.end(), less);
  }
  rank_.assign(n, 0xffffffffu);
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
  for (size_t i = 0; i < n; ++i) best = std::min(best, glm::length(view.toView(&mesh.points[3 * i])));
  uint32_t tri[kMaxCellTriangles][3];
  for (size_t k = 0; k < mesh.kept.size(); ++k) {
    size_t c = mesh.kept[k];
    const CellFaces& cf = *cellFaces(mesh.cell_types[c]);
    const uint32_t* v = mesh.cellVertices(c);
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int i = 0; i < cf.num_vertices; ++i) {
      glm::dvec3 q = view.toView(&mesh.points[3 * size_t(v[i])]);
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    glm::dvec3 d = glm::max(glm::max(lo - eye, eye - hi), glm::dvec3(0.0));
    if (glm::length(d) >= best) continue;
    int nt = cellTriangles(cf, v, tri);
    for (int t = 0; t < nt; ++t) {
      if (triangleCollapsed(tri[t])) continue;
      best = std::min(best, pointTriangleDistance(eye, view.toView(&mesh.points[3 * size_t(tri[t][0])]),
                                                  view.toView(&mesh.points[3 * size_t(tri[t][1])]),
                                                  view.toView(&mesh.points[3 * size_t(tri[t][2])])));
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

void Sweep::rasterize(const RasterVertex rv[3], uint32_t boundary, double smin, double smax) {
  const bool persp = view_->perspective;
  RenderStats& st = *stats_;
  PixelLists& L = lists_;
  const uint32_t w = uint32_t(width_);
  const uint32_t K = k_;
  rasterTriangle(rv, width_, height_, [&](int ix, int iy, double a1, double a2) {
    double z = persp ? 1.0 / a1 : a1;
    double s = persp ? a2 / a1 : a2;
    s = std::min(smax, std::max(smin, s));
    uint32_t p = uint32_t(iy) * w + uint32_t(ix);
    uint32_t depth = L.insert(p, z, float(s), boundary);
    ++st.insertion_depth_histogram[depth < 3 ? depth : 3];
    ++st.intersections;
    uint32_t cnt = L.pixel(p).count;
    if (cnt > st.max_list_length) st.max_list_length = cnt;
    if (cnt > K) k_trigger_ = true;
  });
}

void Sweep::projectTriangle(const uint32_t t[3], uint32_t boundary) {
  ++stats_->faces_projected;
  if (!(simple_[t[0]] && simple_[t[1]] && simple_[t[2]])) {
    projectClipped(t, boundary);
    return;
  }
  const bool persp = view_->perspective;
  RasterVertex rv[3];
  double smin = 1e300, smax = -1e300;
  for (int i = 0; i < 3; ++i) {
    const double z = vq_[t[i]].z, s = mesh_->scalars[t[i]];
    rv[i].x = sx_[t[i]];
    rv[i].y = sy_[t[i]];
    rv[i].a1 = persp ? 1.0 / z : z;
    rv[i].a2 = persp ? s / z : s;
    smin = std::min(smin, s);
    smax = std::max(smax, s);
  }
  rasterize(rv, boundary, smin, smax);
}

void Sweep::projectClipped(const uint32_t t[3], uint32_t boundary) {
  const View& v = *view_;
  // Clip planes as a + b.q >= 0 in view space.
  struct Plane { double c, x, y, z; };
  Plane planes[5];
  int np = 0;
  const double G = kGuardBand;
  if (v.perspective) {
    planes[np++] = {-zn_, 0, 0, 1};
    planes[np++] = {0, v.focal, 0, v.half_w + G};                  // px >= -G
    planes[np++] = {0, -v.focal, 0, width_ + G - v.half_w};        // px <= W + G
    planes[np++] = {0, 0, -v.focal, v.half_h + G};                 // py >= -G
    planes[np++] = {0, 0, v.focal, height_ + G - v.half_h};        // py <= H + G
  } else {
    planes[np++] = {v.half_w + G, v.scale, 0, 0};
    planes[np++] = {width_ + G - v.half_w, -v.scale, 0, 0};
    planes[np++] = {v.half_h + G, 0, -v.scale, 0};
    planes[np++] = {height_ + G - v.half_h, 0, v.scale, 0};
  }
  ClipVertex poly[12], tmp[12];
  int n = 3;
  double smin = 1e300, smax = -1e300;
  for (int i = 0; i < 3; ++i) {
    poly[i] = {vq_[t[i]], double(mesh_->scalars[t[i]])};
    smin = std::min(smin, poly[i].s);
    smax = std::max(smax, poly[i].s);
  }
  for (int p = 0; p < np && n > 0; ++p) {
    const Plane& P = planes[p];
    auto dist = [&](const glm::dvec3& q) { return P.c + P.x * q.x + P.y * q.y + P.z * q.z; };
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const ClipVertex& a = poly[i];
      const ClipVertex& b = poly[(i + 1) % n];
      double da = dist(a.q), db = dist(b.q);
      if (da >= 0) tmp[m++] = a;
      if ((da >= 0) != (db >= 0)) {
        // Canonical endpoint order so the neighbour computes the same point.
        const ClipVertex& u = lexLess(a.q, b.q) ? a : b;
        const ClipVertex& w = lexLess(a.q, b.q) ? b : a;
        double du = dist(u.q), dw = dist(w.q);
        double f = du / (du - dw);
        tmp[m++] = {u.q + (w.q - u.q) * f, u.s + (w.s - u.s) * f};
      }
    }
    n = m;
    std::copy(tmp, tmp + m, poly);
  }
  if (n < 3) return;
  RasterVertex rv[12];
  for (int i = 0; i < n; ++i) {
    v.toScreen(poly[i].q, &rv[i].x, &rv[i].y);
    rv[i].a1 = v.perspective ? 1.0 / poly[i].q.z : poly[i].q.z;
    rv[i].a2 = v.perspective ? poly[i].s / poly[i].q.z : poly[i].s;
  }
  for (int i = 1; i + 1 < n; ++i) {
    RasterVertex tri[3] = {rv[0], rv[i], rv[i + 1]};
    rasterize(tri, boundary, smin, smax);
  }
}

uint32_t Sweep::composite(double zlimit, bool final) {
  ++stats_->compositing_passes;
  PixelLists& L = lists_;
  std::vector<uint32_t>& dirty = L.dirty();
  const bool paper = integrator_ == Integrator::Paper;
  const TFTable& tf = *tf_;
  uint32_t max_left = 0;
  size_t keep = 0;
  for (size_t di = 0; di < dirty.size(); ++di) {
    const uint32_t p = dirty[di];
    PixelState& px = L.pixel(p);
    if (px.head != kNil && (final || L.node(px.head).z <= zlimit)) {
      const double tscale = view_->depthToPath(int(p % uint32_t(width_)), int(p / uint32_t(width_)));
      RayAccum acc;
      acc.r = px.r; acc.g = px.g; acc.b = px.b; acc.T = px.T;
      while (px.head != kNil) {
        const ListNode& nd = L.node(px.head);
        if (!final && nd.z > zlimit) break;
        if (px.has_last && px.inside) {
          double t0 = px.last_z * tscale, t1 = nd.z * tscale;
          double s0 = px.last_s, s1 = nd.s;
          if (t1 > 0 && t1 > t0) {
            if (t0 < 0) {  // only the part in front of the eye counts
              s0 = s0 + (s1 - s0) * (-t0 / (t1 - t0));
              t0 = 0;
            }
            if (paper) integratePaper(tf, s0, s1, t1 - t0, acc);
            else integrateExact(tf, s0, s1, t1 - t0, acc);
          }
        }
        px.inside ^= uint8_t(nd.boundary);
        px.last_z = nd.z;
        px.last_s = nd.s;
        px.has_last = 1;
        L.popHead(p);
      }
      px.r = float(acc.r); px.g = float(acc.g); px.b = float(acc.b); px.T = float(acc.T);
    }
    if (px.count == 0) {
      px.dirty = 0;
    } else {
      max_left = std::max(max_left, px.count);
      dirty[keep++] = p;
    }
  }
  dirty.resize(keep);
  return max_left;
}

void Sweep::writeFramebuffer(const RenderOptions& opt) {
  const size_t np = size_t(width_) * size_t(height_);
  rgba8_.resize(np * 4);
  rgbaf_.resize(np * 4);
  for (size_t p = 0; p < np; ++p) {
    const PixelState& px = lists_.pixel(p);
    double T = std::min(1.0, std::max(0.0, double(px.T)));
    double c[3] = {px.r + T * opt.background[0], px.g + T * opt.background[1], px.b + T * opt.background[2]};
    for (int k = 0; k < 3; ++k) {
      double v = std::isfinite(c[k]) ? std::min(1.0, std::max(0.0, c[k])) : 0.0;
      rgbaf_[4 * p + k] = float(v);
      rgba8_[4 * p + k] = uint8_t(std::floor(255.0 * v + 0.5));
    }
    rgbaf_[4 * p + 3] = float(1.0 - T);
    rgba8_[4 * p + 3] = 255;
  }
}

void Sweep::render(const Mesh& mesh, const TFTable& tf, const View& view, const RenderOptions& opt,
                   RenderStats* stats) {
  mesh_ = &mesh;
  tf_ = &tf;
  view_ = &view;
  stats_ = stats;
  integrator_ = opt.integrator;
  width_ = view.width;
  height_ = view.height;
  k_ = uint32_t(opt.initial_k);
  k_trigger_ = false;

  zn_ = 0;
  if (view.perspective) setupPerspective(mesh, view);
  transformVertices(mesh, view);
  sortVertices(opt.reuse_order, stats);
  lists_.reset(size_t(width_) * size_t(height_));
  if (view.perspective) seedEyeCell(mesh, view);

  // The sweep (paper section 2).
  uint32_t tri[kMaxCellTriangles][3];
  struct Seen { uint32_t a, b, c; };
  std::vector<Seen> seen;
  double ztarget = -std::numeric_limits<double>::infinity();
  const size_t nv = order_.size();
  for (size_t i = 0; i < nv; ++i) {
    const uint32_t v = order_[i];
    const double zv = vq_[v].z;
    // Every face with a vertex before v in the order is projected, and an
    // unprojected face lies wholly at depth >= zv: entries up to zv are final.
    if (zv >= ztarget || k_trigger_) {
      uint32_t left = composite(zv, false);
      if (k_trigger_) {
        // The lists could not be flushed below K: let them grow (paper: 2K, 4K, ...).
        while (left > k_) {
          k_ *= 2;
          ++stats->threshold_doublings;
        }
        k_trigger_ = false;
      }
      if (zv >= ztarget) {
        ztarget = zv;
        for (uint32_t u = mesh.use_offsets[v]; u < mesh.use_offsets[v + 1]; ++u) {
          size_t c = mesh.kept[mesh.use_cells[u]];
          const uint32_t* cv = mesh.cellVertices(c);
          int n = cellVertexCount(mesh.cell_types[c]);
          for (int k = 0; k < n; ++k) ztarget = std::max(ztarget, vq_[cv[k]].z);
        }
      }
    }
    // Project the faces for which v is the first vertex in the order; a face
    // shared by two kept cells is met twice at this event and drawn once.
    seen.clear();
    const uint32_t rv = rank_[v];
    for (uint32_t u = mesh.use_offsets[v]; u < mesh.use_offsets[v + 1]; ++u) {
      const uint32_t kc = mesh.use_cells[u];
      const size_t c = mesh.kept[kc];
      const uint16_t mask = mesh.kept_boundary_mask[kc];
      int n = cellTriangles(*cellFaces(mesh.cell_types[c]), mesh.cellVertices(c), tri);
      for (int j = 0; j < n; ++j) {
        const uint32_t* t = tri[j];
        if (t[0] != v && t[1] != v && t[2] != v) continue;
        if (triangleCollapsed(t)) continue;
        if (rank_[t[0]] < rv || rank_[t[1]] < rv || rank_[t[2]] < rv) continue;
        uint32_t a = t[0], b = t[1], cc = t[2];
        if (a > b) std::swap(a, b);
        if (b > cc) std::swap(b, cc);
        if (a > b) std::swap(a, b);
        bool dup = false;
        for (const Seen& s : seen)
          if (s.a == a && s.b == b && s.c == cc) { dup = true; break; }
        if (dup) continue;
        seen.push_back({a, b, cc});
        projectTriangle(t, (mask >> j) & 1u);
      }
    }
  }
  composite(0, true);
  stats->final_k = k_;
  writeFramebuffer(opt);
  stats->peak_memory_bytes = lists_.bytes() + vq_.capacity() * sizeof(glm::dvec3) +
                             (sx_.capacity() + sy_.capacity()) * sizeof(double) + simple_.capacity() +
                             (order_.capacity() + rank_.capacity() + prev_order_.capacity()) * sizeof(uint32_t) +
                             rgba8_.capacity() + rgbaf_.capacity() * sizeof(float);
}

void Sweep::seedEyeCell(const Mesh& mesh, const View& view) {
  // An eye inside the mesh: every ray starts inside the cell E holding the
  // eye. Seed each pixel with the line's last crossing of E's boundary behind
  // the eye, marked as a boundary crossing, so the parity is "inside" and the
  // scalar at the eye is interpolated as the contract says.
  const glm::dvec3 eye(0.0);
  uint32_t tri[kMaxCellTriangles][3];
  for (size_t c = 0; c < mesh.numCells(); ++c) {
    const CellFaces& cf = *cellFaces(mesh.cell_types[c]);
    const uint32_t* v = mesh.cellVertices(c);
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (int i = 0; i < cf.num_vertices; ++i) {
      glm::dvec3 q = view.toView(&mesh.points[3 * size_t(v[i])]);
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    if (lo.x > 0 || lo.y > 0 || lo.z > 0 || hi.x < 0 || hi.y < 0 || hi.z < 0) continue;
    int nt = cellTriangles(cf, v, tri);
    glm::dvec3 q[kMaxCellTriangles][3];
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) q[t][k] = view.toView(&mesh.points[3 * size_t(tri[t][k])]);
    // Inside test: parity of crossings along the forward half-line.
    int crossings = 0;
    for (int t = 0; t < nt; ++t) {
      if (triangleCollapsed(tri[t])) continue;
      double z, w[3];
      if (lineTriangle(1e-7, 3e-7, q[t][0], q[t][1], q[t][2], &z, w) && z > 0) ++crossings;
    }
    if (crossings % 2 == 0) continue;
    for (int iy = 0; iy < height_; ++iy)
      for (int ix = 0; ix < width_; ++ix) {
        double xs = (ix + 0.5 - view.half_w) / view.focal, ys = -(iy + 0.5 - view.half_h) / view.focal;
        double bz = -std::numeric_limits<double>::infinity(), bs = 0;
        bool found = false;
        for (int t = 0; t < nt; ++t) {
          if (triangleCollapsed(tri[t])) continue;
          double z, w[3];
          if (!lineTriangle(xs, ys, q[t][0], q[t][1], q[t][2], &z, w) || z > 0) continue;
          if (z > bz) {
            bz = z;
            bs = w[0] * mesh.scalars[tri[t][0]] + w[1] * mesh.scalars[tri[t][1]] + w[2] * mesh.scalars[tri[t][2]];
            found = true;
          }
        }
        if (found) lists_.insert(uint32_t(iy) * uint32_t(width_) + uint32_t(ix), bz, float(bs), 1);
      }
    return;
  }
}

}  // namespace zsweep
