#include "reference/reference_tiled.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <vector>

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#include <thread>
#define ZSREF_HAVE_THREADS 1
#else
#define ZSREF_HAVE_THREADS 0
#endif

namespace zsref {

namespace {

int cellVertices(uint8_t type) {
  switch (type) {
    case 10: return 4;
    case 14: return 5;
    case 13: return 6;
    case 12: return 8;
    default: return 0;
  }
}

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The camera frame and vertex projection of Reference::render (the same formulas;
// identical values, so a cell's box contains the box of each of its triangles).
struct Projector {
  double f[3], r[3], u[3];
  bool persp;
  double a, th, W, H, height;
  explicit Projector(const zsweep::Camera& cam, int width, int hgt) {
    for (int k = 0; k < 3; ++k) f[k] = cam.target[k] - cam.eye[k];
    double l = std::sqrt(dot3(f, f));
    for (double& x : f) x /= l;
    r[0] = f[1] * cam.up[2] - f[2] * cam.up[1];
    r[1] = f[2] * cam.up[0] - f[0] * cam.up[2];
    r[2] = f[0] * cam.up[1] - f[1] * cam.up[0];
    l = std::sqrt(dot3(r, r));
    for (double& x : r) x /= l;
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    persp = cam.projection == zsweep::Projection::Perspective;
    W = width;
    H = hgt;
    a = W / H;
    th = std::tan(cam.fovy * 3.14159265358979323846 / 360.0);
    height = cam.height;
  }
  // Continuous pixel coordinates; side = sign of the depth (perspective), 1 (ortho).
  void project(const double* p, const double* eye, double* pi, double* pj, int* side) const {
    double q[3] = {p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
    double xr = dot3(q, r), yr = dot3(q, u), un, vn;
    if (persp) {
      double zc = dot3(q, f);
      *side = zc > 0 ? 1 : (zc < 0 ? -1 : 0);
      if (*side == 0) return;
      un = xr / (zc * th * a);
      vn = yr / (zc * th);
    } else {
      *side = 1;
      un = xr / (height * a / 2);
      vn = yr / (height / 2);
    }
    *pi = (un + 1) * W / 2 - 0.5;
    *pj = (1 - vn) * H / 2 - 0.5;
  }
};

}  // namespace

bool renderTiled(const zsweep::MeshInput& mesh, const zsweep::TransferFunction& tf, const zsweep::Camera& cam,
                 const zsweep::RenderOptions& opt, const TiledOptions& topt, Image* out, TiledStats* stats,
                 std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (mesh.num_points == 0 || !mesh.points || !mesh.scalars) return fail("no points");
  if (mesh.num_cells == 0 || !mesh.cell_types || !mesh.connectivity) return fail("no cells");
  if (topt.tile < 1 || topt.threads < 1 || topt.margin < 0) return fail("bad tiled options");
  std::vector<size_t> first(mesh.num_cells + 1, 0);
  for (size_t c = 0; c < mesh.num_cells; ++c) {
    int nv = cellVertices(mesh.cell_types[c]);
    if (nv == 0) return fail("unknown cell type");
    first[c + 1] = first[c] + nv;
  }
  if (first.back() != mesh.connectivity_size) return fail("connectivity size mismatch");
  for (size_t i = 0; i < mesh.connectivity_size; ++i)
    if (mesh.connectivity[i] >= mesh.num_points) return fail("vertex id out of range");
  for (size_t i = 0; i < 3 * mesh.num_points; ++i)
    if (!std::isfinite(mesh.points[i])) return fail("non-finite point");

  const int W = opt.width, H = opt.height;
  Image& img = *out;
  img.width = W;
  img.height = H;
  img.rgba.assign(static_cast<size_t>(W) * H * 4, 0.f);
  img.rgba8.assign(static_cast<size_t>(W) * H * 4, 0);
  if (W <= 0 || H <= 0) return true;

  const Projector proj(cam, W, H);
  const size_t np = mesh.num_points;
  std::vector<double> pi(np), pj(np);
  std::vector<int> side(np);
  for (size_t v = 0; v < np; ++v) proj.project(mesh.points + 3 * v, cam.eye, &pi[v], &pj[v], &side[v]);

  // Screen box of every cell in pixels, from the same vertex coordinates as
  // Reference::render's triangle boxes, so it contains the box of each of the
  // cell's triangles. {0, W-1, 0, H-1} when a perspective cell touches or
  // straddles the eye plane; empty when off screen (then every triangle of the
  // cell is off screen for Reference::render too).
  const double m = 1.0 + topt.margin;
  std::vector<std::array<int, 4>> pbox(mesh.num_cells);
  for (size_t c = 0; c < mesh.num_cells; ++c) {
    const uint32_t* cv = mesh.connectivity + first[c];
    const int nv = static_cast<int>(first[c + 1] - first[c]);
    bool full = false;
    double i0 = INFINITY, i1 = -INFINITY, j0 = INFINITY, j1 = -INFINITY;
    for (int k = 0; k < nv; ++k) {
      uint32_t v = cv[k];
      if (side[v] == 0 || side[v] != side[cv[0]]) full = true;
      i0 = std::min(i0, pi[v]);
      i1 = std::max(i1, pi[v]);
      j0 = std::min(j0, pj[v]);
      j1 = std::max(j1, pj[v]);
    }
    if (full) {
      pbox[c] = {0, W - 1, 0, H - 1};
    } else if (!(i1 >= -2) || !(i0 <= W + 1) || !(j1 >= -2) || !(j0 <= H + 1)) {
      pbox[c] = {1, 0, 1, 0};
    } else {
      pbox[c] = {
          static_cast<int>(std::max(0.0, std::floor(i0) - m)), static_cast<int>(std::min(W - 1.0, std::ceil(i1) + m)),
          static_cast<int>(std::max(0.0, std::floor(j0) - m)), static_cast<int>(std::min(H - 1.0, std::ceil(j1) + m))};
    }
  }

  // Tile grid. Each tile renders the cells whose box touches it over the whole
  // image and keeps its own pixels, so pixels near a cut that some cell's box
  // crosses are shaded twice: cuts go where the fewest boxes cross, within a
  // window around the even split.
  int nx = std::max(1, (W + topt.tile - 1) / topt.tile), ny = std::max(1, (H + topt.tile - 1) / topt.tile);
  if (nx * ny < topt.threads) (W >= H ? nx : ny) = std::min(W >= H ? W : H, topt.threads);
  auto cuts = [&](int n, int size, bool columns) {
    // crossing[x]: box extent across the cut between pixel x - 1 and x.
    std::vector<double> crossing(static_cast<size_t>(size) + 1, 0.0);
    for (const std::array<int, 4>& b : pbox) {
      if (b[0] > b[1]) continue;
      const int lo = columns ? b[0] : b[2], hi = columns ? b[1] : b[3];
      const double w = columns ? b[3] - b[2] + 1 : b[1] - b[0] + 1;
      crossing[static_cast<size_t>(lo) + 1] += w;
      crossing[static_cast<size_t>(hi) + 1] -= w;
    }
    for (int x = 1; x <= size; ++x) crossing[x] += crossing[x - 1];
    std::vector<int> at = {0};
    for (int k = 1; k < n; ++k) {
      const int even = static_cast<int>(static_cast<long long>(size) * k / n);
      const int win = std::max(0, size / (4 * n));
      int best = even;
      for (int x = std::max(at.back() + 1, even - win); x <= std::min(size - 1, even + win); ++x)
        if (crossing[x] < crossing[best]) best = x;
      if (best > at.back()) at.push_back(best);
    }
    at.push_back(size);
    return at;
  };
  const std::vector<int> cx = cuts(nx, W, true), cy = cuts(ny, H, false);
  nx = static_cast<int>(cx.size()) - 1;
  ny = static_cast<int>(cy.size()) - 1;
  const size_t ntiles = static_cast<size_t>(nx) * ny;

  std::atomic<size_t> next{0}, cell_pairs{0}, max_cells{0};
  auto work = [&]() {
    std::vector<uint32_t> local(np, UINT32_MAX);  // old id -> new id, reset after each tile
    std::vector<uint32_t> lc, used, conn;
    std::vector<double> pts;
    std::vector<float> sc;
    std::vector<uint8_t> types;
    for (size_t t; (t = next.fetch_add(1)) < ntiles;) {
      const int i0 = cx[t % nx], i1 = cx[t % nx + 1] - 1, j0 = cy[t / nx], j1 = cy[t / nx + 1] - 1;
      lc.clear();
      for (size_t c = 0; c < mesh.num_cells; ++c) {
        const std::array<int, 4>& b = pbox[c];
        if (b[0] <= b[1] && b[1] >= i0 && b[0] <= i1 && b[3] >= j0 && b[2] <= j1)
          lc.push_back(static_cast<uint32_t>(c));
      }
      cell_pairs.fetch_add(lc.size());
      size_t seen = max_cells.load();
      while (lc.size() > seen && !max_cells.compare_exchange_weak(seen, lc.size())) {}
      Image part;
      if (!lc.empty()) {
        used.clear();
        for (uint32_t c : lc)
          for (size_t q = first[c]; q < first[c + 1]; ++q) used.push_back(mesh.connectivity[q]);
        std::sort(used.begin(), used.end());
        used.erase(std::unique(used.begin(), used.end()), used.end());
        pts.resize(3 * used.size());
        sc.resize(used.size());
        for (size_t n = 0; n < used.size(); ++n) {
          local[used[n]] = static_cast<uint32_t>(n);  // increasing: triangle order is kept
          for (int k = 0; k < 3; ++k) pts[3 * n + k] = mesh.points[3 * size_t(used[n]) + k];
          sc[n] = mesh.scalars[used[n]];
        }
        types.clear();
        conn.clear();
        for (uint32_t c : lc) {
          types.push_back(mesh.cell_types[c]);
          for (size_t q = first[c]; q < first[c + 1]; ++q) conn.push_back(local[mesh.connectivity[q]]);
        }
        for (uint32_t v : used) local[v] = UINT32_MAX;
        zsweep::MeshInput sub;
        sub.points = pts.data();
        sub.scalars = sc.data();
        sub.num_points = used.size();
        sub.cell_types = types.data();
        sub.num_cells = types.size();
        sub.connectivity = conn.data();
        sub.connectivity_size = conn.size();
        Reference ref;
        if (ref.setMesh(sub)) part = ref.render(tf, cam, opt);  // cannot fail: the mesh was validated
      }
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          const size_t px = static_cast<size_t>(j) * W + i;
          for (int k = 0; k < 4; ++k) {
            if (!part.rgba.empty()) {
              img.rgba[4 * px + k] = part.rgba[4 * px + k];
              img.rgba8[4 * px + k] = part.rgba8[4 * px + k];
              continue;
            }
            // No cell near the tile: no hit here for render() either (rgba 0 over the background).
            double v = k < 3 ? opt.background[k] : 0.0;
            v = std::min(1.0, std::max(0.0, v));
            img.rgba[4 * px + k] = static_cast<float>(v);
            img.rgba8[4 * px + k] = static_cast<uint8_t>(std::floor(255.0 * v + 0.5));
          }
        }
      }
    }
  };

  int nthreads = static_cast<int>(std::min<size_t>(static_cast<size_t>(topt.threads), ntiles));
#if ZSREF_HAVE_THREADS
  std::vector<std::thread> pool;
  for (int k = 1; k < nthreads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
#else
  nthreads = 1;
  work();
#endif
  if (stats) {
    stats->tiles = ntiles;
    stats->cell_tile_pairs = cell_pairs.load();
    stats->max_tile_cells = max_cells.load();
    stats->threads_used = nthreads;
  }
  return true;
}

}  // namespace zsref
