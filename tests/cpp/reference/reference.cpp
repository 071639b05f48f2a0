#include "reference/reference.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>

namespace zsref {

namespace {

// ---------------------------------------------------------------- VTK faces
// Face vertex lists in VTK order (vtkTetra, vtkPyramid, vtkWedge, vtkHexahedron).
struct FaceTable {
  int count;
  int size[6];
  int v[6][4];
};

const FaceTable kTetFaces = {4, {3, 3, 3, 3}, {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 2, 1}}};
const FaceTable kPyramidFaces = {5, {4, 3, 3, 3, 3}, {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
const FaceTable kWedgeFaces = {5, {3, 3, 4, 4, 4}, {{0, 1, 2}, {3, 5, 4}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}}};
const FaceTable kHexFaces = {
    6, {4, 4, 4, 4, 4, 4}, {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}};

int vertexCount(uint8_t type) {
  switch (type) {
    case 10: return 4;
    case 14: return 5;
    case 13: return 6;
    case 12: return 8;
    default: return 0;
  }
}

const FaceTable* faceTable(uint8_t type) {
  switch (type) {
    case 10: return &kTetFaces;
    case 14: return &kPyramidFaces;
    case 13: return &kWedgeFaces;
    case 12: return &kHexFaces;
    default: return nullptr;
  }
}

// ---------------------------------------------------------------- exact 2D sign
inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// Sign of the exact sum of n doubles (Shewchuk's Grow-Expansion, zero eliminated).
int exactSumSign(const double* terms, int n) {
  double e[8];
  int m = 0;
  for (int k = 0; k < n; ++k) {
    double q = terms[k];
    int mm = 0;
    for (int i = 0; i < m; ++i) {
      double s, h;
      twoSum(q, e[i], s, h);
      if (h != 0) e[mm++] = h;
      q = s;
    }
    if (q != 0) e[mm++] = q;
    m = mm;
  }
  return m == 0 ? 0 : (e[m - 1] > 0 ? 1 : -1);
}

// Exact sign of px*qy - py*qx, and an approximation of its value.
int crossSign(double px, double py, double qx, double qy, double* value) {
  double p1 = px * qy, p2 = py * qx;
  double e = p1 - p2;
  double bound = 4.0 * DBL_EPSILON * (std::fabs(p1) + std::fabs(p2));
  if (std::fabs(e) > bound && std::fabs(p1) + std::fabs(p2) > 1e-280) {
    *value = e;
    return e > 0 ? 1 : -1;
  }
  double e1 = std::fma(px, qy, -p1), e2 = std::fma(py, qx, -p2);
  double terms[4] = {e1, -e2, p1, -p2};
  int sg = exactSumSign(terms, 4);
  *value = sg == 0 ? 0.0 : (p1 - p2) + (e1 - e2);
  if (sg != 0 && (*value == 0 || (*value > 0) != (sg > 0))) *value = sg * DBL_MIN;
  return sg;
}

// Sign of the edge function of p -> q at the ray, the ray perturbed to
// (eps, eps^2) when it lies exactly on the edge's line.
int edgeSign(double px, double py, double qx, double qy, double* value) {
  int sg = crossSign(px, py, qx, qy, value);
  if (sg != 0) return sg;
  // cross(p - d, q - d) = cross(p, q) + cross(q - p, d) with d = (eps, eps^2):
  // leading term -(qy - py) eps, then (qx - px) eps^2.
  double dy = qy - py, dx = qx - px;
  if (dy != 0) return dy > 0 ? -1 : 1;
  if (dx != 0) return dx > 0 ? 1 : -1;
  return 0;  // p and q coincide in projection: the triangle has no area
}

// ---------------------------------------------------------------- quadrature
// Gauss-Legendre nodes on [-1, 1] by Newton iteration on P_n, in long double.
constexpr int kGL = 10;
struct GaussLegendre {
  long double x[kGL], w[kGL];
  GaussLegendre() {
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < kGL; ++i) {
      long double z = std::cos(pi * (i + 0.75L) / (kGL + 0.5L));
      long double dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= kGL; ++k) {
          long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kGL * (z * p1 - p0) / (z * z - 1);
        long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};
const GaussLegendre kGauss;

template <class F>
long double glPanel(const F& f, long double a, long double b) {
  long double h = (b - a) / 2, m = (a + b) / 2, sum = 0;
  for (int i = 0; i < kGL; ++i) sum += kGauss.w[i] * f(m + h * kGauss.x[i]);
  return sum * h;
}

template <class F>
long double glAdaptive(const F& f, long double a, long double b, long double whole, long double tol, int depth) {
  long double m = (a + b) / 2;
  long double left = glPanel(f, a, m), right = glPanel(f, m, b);
  if (depth >= 30 || std::fabs(left + right - whole) <= tol) return left + right;
  long double t2 = std::max(tol / 2, 1e-17L);
  return glAdaptive(f, a, m, left, t2, depth + 1) + glAdaptive(f, m, b, right, t2, depth + 1);
}

template <class F>
long double integrate(const F& f, long double a, long double b) {
  if (!(b > a)) return 0;
  return glAdaptive(f, a, b, glPanel(f, a, b), 1e-14L, 0);
}

// One piece with tau and colour linear in the path: tau ta -> tb, colour
// ca -> cb, length D. Substituting the optical depth p = phi(x),
//   C = int_0^P c(x(p)) e^-p dp = ca (1 - e^-P) + (cb - ca) int_0^P x(p) e^-p dp,
// x(p) the inverse of phi(x) = D (ta x + (tb - ta) x^2 / 2). x(p) has square-root
// behaviour where tau is 0 (start or end of the piece), so each half of [0, P]
// is integrated in w with p = w^2 (resp. p = P - w^2). Beyond p = 80 the
// integrand is below e^-80 and dropped.
void integratePiece(const double va[4], const double vb[4], long double D, long double c[3], long double* T) {
  long double ta = va[3], tb = vb[3];
  long double alpha = D * ta, beta = D * (tb - ta);
  long double P = D * (ta + tb) / 2;
  *T = std::exp(-P);
  long double one_minus_T = -std::expm1(-P);
  bool linear_colour = va[0] != vb[0] || va[1] != vb[1] || va[2] != vb[2];
  long double I = 0;
  if (linear_colour && P > 0) {
    auto x_of_p = [&](long double p) -> long double {
      if (p <= 0) return 0;
      long double disc = alpha * alpha + 2 * beta * p;
      long double den = alpha + std::sqrt(std::max(disc, 0.0L));
      if (!(den > 0)) return 0;
      return std::min(1.0L, 2 * p / den);
    };
    if (P <= 160) {
      long double wmax = std::sqrt(P / 2);
      auto front = [&](long double w) {
        long double p = w * w;
        return x_of_p(p) * std::exp(-p) * 2 * w;
      };
      auto back = [&](long double w) {
        long double p = P - w * w;
        return x_of_p(p) * std::exp(-p) * 2 * w;
      };
      I = integrate(front, 0, wmax) + integrate(back, 0, wmax);
    } else {
      auto front = [&](long double w) {
        long double p = w * w;
        return x_of_p(p) * std::exp(-p) * 2 * w;
      };
      I = integrate(front, 0, std::sqrt(80.0L));
    }
  }
  for (int k = 0; k < 3; ++k) c[k] = va[k] * one_minus_T + (static_cast<long double>(vb[k]) - va[k]) * I;
}

// Values of the transfer function's linear piece k (between points k and k+1;
// k = -1 and k = n-1 are the constant ends), extended to s.
void pieceValue(const zsweep::TransferFunction& tf, int k, double s, double out[4]) {
  const auto& p = tf.points;
  int n = static_cast<int>(p.size());
  const zsweep::TFPoint* a;
  const zsweep::TFPoint* b;
  double f = 0;
  if (k < 0) {
    a = b = &p[0];
  } else if (k >= n - 1) {
    a = b = &p[n - 1];
  } else {
    a = &p[k];
    b = &p[k + 1];
    f = (s - a->s) / (b->s - a->s);
  }
  out[0] = a->r + (b->r - a->r) * f;
  out[1] = a->g + (b->g - a->g) * f;
  out[2] = a->b + (b->b - a->b) * f;
  out[3] = (a->tau + (b->tau - a->tau) * f) * tf.scale;
}

// Index of the last point with point.s <= s (-1 if none).
int lastAtOrBelow(const zsweep::TransferFunction& tf, double s) {
  int k = -1;
  for (size_t i = 0; i < tf.points.size(); ++i)
    if (tf.points[i].s <= s) k = static_cast<int>(i);
  return k;
}

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross3(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
inline void normalize3(double* a) {
  double l = std::sqrt(dot3(a, a));
  a[0] /= l;
  a[1] /= l;
  a[2] /= l;
}

struct CameraBasis {
  double f[3], r[3], u[3];
  explicit CameraBasis(const zsweep::Camera& cam) {
    for (int k = 0; k < 3; ++k) f[k] = cam.target[k] - cam.eye[k];
    normalize3(f);
    cross3(f, cam.up, r);
    normalize3(r);
    cross3(r, f, u);
  }
};

}  // namespace

// ---------------------------------------------------------------- public helpers
void evalTransferFunction(const zsweep::TransferFunction& tf, double s, double rgbt[4]) {
  pieceValue(tf, lastAtOrBelow(tf, s), s, rgbt);
}

void pixelRay(const zsweep::Camera& cam, int width, int height, int i, int j, double origin[3], double dir[3]) {
  CameraBasis b(cam);
  double a = static_cast<double>(width) / height;
  double u = 2.0 * (i + 0.5) / width - 1.0;
  double v = 1.0 - 2.0 * (j + 0.5) / height;
  if (cam.projection == zsweep::Projection::Orthographic) {
    for (int k = 0; k < 3; ++k) {
      origin[k] = cam.eye[k] + u * (cam.height * a / 2) * b.r[k] + v * (cam.height / 2) * b.u[k];
      dir[k] = b.f[k];
    }
  } else {
    double th = std::tan(cam.fovy * 3.14159265358979323846 / 360.0);
    for (int k = 0; k < 3; ++k) {
      origin[k] = cam.eye[k];
      dir[k] = b.f[k] + u * th * a * b.r[k] + v * th * b.u[k];
    }
    normalize3(dir);
  }
}

void integrateSegment(const zsweep::TransferFunction& tf, double s0, double s1, double len, long double c[3],
                      long double* T) {
  c[0] = c[1] = c[2] = 0;
  *T = 1;
  if (!(len > 0)) return;
  if (s0 == s1) {
    double v[4];
    evalTransferFunction(tf, s0, v);
    integratePiece(v, v, len, c, T);
    return;
  }
  // Fractions of the segment where s crosses a transfer-function point.
  std::vector<double> fr = {0.0, 1.0};
  double lo = std::min(s0, s1), hi = std::max(s0, s1);
  for (const auto& p : tf.points)
    if (p.s > lo && p.s < hi) fr.push_back((p.s - s0) / (s1 - s0));
  std::sort(fr.begin(), fr.end());
  fr.erase(std::unique(fr.begin(), fr.end()), fr.end());
  for (size_t i = 0; i + 1 < fr.size(); ++i) {
    double fa = fr[i], fb = fr[i + 1];
    if (!(fb > fa)) continue;
    double sa = s0 + (s1 - s0) * fa, sb = s0 + (s1 - s0) * fb;
    double smid = s0 + (s1 - s0) * (0.5 * (fa + fb));
    int k = lastAtOrBelow(tf, smid);
    double va[4], vb[4];
    pieceValue(tf, k, sa, va);
    pieceValue(tf, k, sb, vb);
    long double cp[3], Tp;
    integratePiece(va, vb, static_cast<long double>(len) * (fb - fa), cp, &Tp);
    for (int q = 0; q < 3; ++q) c[q] += *T * cp[q];
    *T *= Tp;
  }
}

// ---------------------------------------------------------------- Reference
struct Reference::RayFrame {
  double o[3], d[3];
  int kx, ky, kz;
  double sx, sy;
  // Each vertex is transformed once per ray so that all triangles sharing it
  // see bit-identical coordinates.
  mutable std::vector<double> x, y, z;
  mutable std::vector<uint32_t> stamp;
  mutable uint32_t current = 0;

  void reset(const double* origin, const double* dir, size_t npts) {
    for (int k = 0; k < 3; ++k) {
      o[k] = origin[k];
      d[k] = dir[k];
    }
    kz = 0;
    if (std::fabs(d[1]) > std::fabs(d[kz])) kz = 1;
    if (std::fabs(d[2]) > std::fabs(d[kz])) kz = 2;
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    if (stamp.size() != npts) {
      x.assign(npts, 0);
      y.assign(npts, 0);
      z.assign(npts, 0);
      stamp.assign(npts, 0);
      current = 0;
    }
    if (++current == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      current = 1;
    }
  }
  void vertex(const std::vector<double>& pts, uint32_t v) const {
    if (stamp[v] == current) return;
    stamp[v] = current;
    const double* p = &pts[3 * static_cast<size_t>(v)];
    double a[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
    x[v] = a[kx] - sx * a[kz];
    y[v] = a[ky] - sy * a[kz];
    z[v] = a[kz] / d[kz];
  }
};

bool Reference::setMesh(const zsweep::MeshInput& mesh, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (mesh.num_points == 0 || !mesh.points || !mesh.scalars) return fail("no points");
  if (mesh.num_cells == 0 || !mesh.cell_types || !mesh.connectivity) return fail("no cells");
  size_t need = 0;
  for (size_t c = 0; c < mesh.num_cells; ++c) {
    int nv = vertexCount(mesh.cell_types[c]);
    if (nv == 0) return fail("unknown cell type");
    need += nv;
  }
  if (need != mesh.connectivity_size) return fail("connectivity size mismatch");
  for (size_t i = 0; i < need; ++i)
    if (mesh.connectivity[i] >= mesh.num_points) return fail("vertex id out of range");
  for (size_t i = 0; i < 3 * mesh.num_points; ++i)
    if (!std::isfinite(mesh.points[i])) return fail("non-finite point");

  pts_.assign(mesh.points, mesh.points + 3 * mesh.num_points);
  scalars_.assign(mesh.scalars, mesh.scalars + mesh.num_points);

  // Every face triangle of every cell, quads split along the diagonal through
  // their vertex of smallest global id; then counted by sorted vertex triple.
  std::vector<std::array<uint32_t, 3>> all;
  num_dropped_ = 0;
  const uint32_t* conn = mesh.connectivity;
  for (size_t c = 0; c < mesh.num_cells; ++c) {
    const FaceTable* ft = faceTable(mesh.cell_types[c]);
    int nv = vertexCount(mesh.cell_types[c]);
    auto add = [&](uint32_t a, uint32_t b, uint32_t d) {
      if (a == b || b == d || a == d) {
        ++num_dropped_;
        return;
      }
      std::array<uint32_t, 3> t = {a, b, d};
      std::sort(t.begin(), t.end());
      all.push_back(t);
    };
    for (int f = 0; f < ft->count; ++f) {
      const int* lv = ft->v[f];
      if (ft->size[f] == 3) {
        add(conn[lv[0]], conn[lv[1]], conn[lv[2]]);
      } else {
        uint32_t q[4] = {conn[lv[0]], conn[lv[1]], conn[lv[2]], conn[lv[3]]};
        int m = 0;
        for (int k = 1; k < 4; ++k)
          if (q[k] < q[m]) m = k;
        add(q[m], q[(m + 1) % 4], q[(m + 2) % 4]);
        add(q[m], q[(m + 2) % 4], q[(m + 3) % 4]);
      }
    }
    conn += nv;
  }
  std::sort(all.begin(), all.end());
  tris_.clear();
  num_boundary_ = num_overused_ = 0;
  for (size_t i = 0; i < all.size();) {
    size_t j = i;
    while (j < all.size() && all[j] == all[i]) ++j;
    FaceTriangle t;
    for (int k = 0; k < 3; ++k) t.v[k] = all[i][k];
    t.cells = static_cast<uint32_t>(j - i);
    if (t.cells == 1) ++num_boundary_;
    if (t.cells > 2) ++num_overused_;
    tris_.push_back(t);
    i = j;
  }
  return true;
}

std::vector<Hit> Reference::traceCandidates(const RayFrame& fr, const uint32_t* cand, size_t n) const {
  std::vector<Hit> hits;
  for (size_t ci = 0; ci < n; ++ci) {
    uint32_t ti = cand ? cand[ci] : static_cast<uint32_t>(ci);
    const FaceTriangle& tr = tris_[ti];
    uint32_t a = tr.v[0], b = tr.v[1], c = tr.v[2];
    fr.vertex(pts_, a);
    fr.vertex(pts_, b);
    fr.vertex(pts_, c);
    double U, V, W;
    int su = edgeSign(fr.x[b], fr.y[b], fr.x[c], fr.y[c], &U);  // opposite a
    if (su == 0) continue;
    int sv = edgeSign(fr.x[c], fr.y[c], fr.x[a], fr.y[a], &V);  // opposite b
    if (sv != su) continue;
    int sw = edgeSign(fr.x[a], fr.y[a], fr.x[b], fr.y[b], &W);  // opposite c
    if (sw != su) continue;
    double wa = std::fabs(U), wb = std::fabs(V), wc = std::fabs(W);
    double det = wa + wb + wc;
    if (!(det > 0)) {
      wa = wb = wc = 1;
      det = 3;
    }
    Hit h;
    h.t = (wa * fr.z[a] + wb * fr.z[b] + wc * fr.z[c]) / det;
    h.s = (wa * scalars_[a] + wb * scalars_[b] + wc * scalars_[c]) / det;
    h.boundary = tr.cells == 1;
    h.tri = ti;
    hits.push_back(h);
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& p, const Hit& q) { return p.t < q.t; });
  return hits;
}

std::vector<Hit> Reference::traceLine(const double origin[3], const double dir[3]) const {
  RayFrame fr;
  fr.reset(origin, dir, scalars_.size());
  return traceCandidates(fr, nullptr, tris_.size());
}

std::vector<Segment> Reference::segmentsFromHits(const std::vector<Hit>& hits) const {
  std::vector<Segment> segs;
  bool inside = false;  // parity of boundary hits from t = -inf
  for (size_t k = 0; k < hits.size(); ++k) {
    if (hits[k].boundary) inside = !inside;
    if (!inside || k + 1 >= hits.size()) continue;
    double ta = hits[k].t, tb = hits[k + 1].t, sa = hits[k].s, sb = hits[k + 1].s;
    if (!(tb > 0) || !(tb > ta)) continue;
    Segment s;
    s.t0 = std::max(ta, 0.0);
    s.s0 = ta < 0 ? sa + (sb - sa) * ((0 - ta) / (tb - ta)) : sa;
    s.t1 = tb;
    s.s1 = sb;
    if (s.t1 > s.t0) segs.push_back(s);
  }
  return segs;
}

std::vector<Segment> Reference::insideSegments(const double origin[3], const double dir[3]) const {
  return segmentsFromHits(traceLine(origin, dir));
}

namespace {
void shadeSegments(const zsweep::TransferFunction& tf, const std::vector<Segment>& segs, double rgba[4]) {
  long double C[3] = {0, 0, 0}, T = 1;
  for (const Segment& s : segs) {
    long double c[3], Ts;
    integrateSegment(tf, s.s0, s.s1, s.t1 - s.t0, c, &Ts);
    for (int k = 0; k < 3; ++k) C[k] += T * c[k];
    T *= Ts;
  }
  for (int k = 0; k < 3; ++k) rgba[k] = static_cast<double>(C[k]);
  rgba[3] = static_cast<double>(1 - T);
}
}  // namespace

void Reference::shadeRay(const zsweep::TransferFunction& tf, const double origin[3], const double dir[3],
                         double rgba[4]) const {
  shadeSegments(tf, insideSegments(origin, dir), rgba);
}

Image Reference::render(const zsweep::TransferFunction& tf, const zsweep::Camera& cam,
                        const zsweep::RenderOptions& opt) const {
  Image img;
  const int W = opt.width, H = opt.height;
  img.width = W;
  img.height = H;
  img.rgba.assign(static_cast<size_t>(W) * H * 4, 0.f);
  img.rgba8.assign(static_cast<size_t>(W) * H * 4, 0);
  if (W <= 0 || H <= 0) return img;

  // Conservative screen-space binning: continuous pixel coordinates of every
  // vertex (for perspective, of the line through the eye and the vertex).
  CameraBasis b(cam);
  const bool persp = cam.projection == zsweep::Projection::Perspective;
  const double a = static_cast<double>(W) / H;
  const double th = std::tan(cam.fovy * 3.14159265358979323846 / 360.0);
  const size_t np = scalars_.size();
  std::vector<double> pi(np), pj(np);
  std::vector<int> side(np);  // perspective: sign of the depth
  for (size_t v = 0; v < np; ++v) {
    double q[3] = {pts_[3 * v] - cam.eye[0], pts_[3 * v + 1] - cam.eye[1], pts_[3 * v + 2] - cam.eye[2]};
    double xr = dot3(q, b.r), yr = dot3(q, b.u), un, vn;
    if (persp) {
      double zc = dot3(q, b.f);
      side[v] = zc > 0 ? 1 : (zc < 0 ? -1 : 0);
      if (side[v] == 0) continue;
      un = xr / (zc * th * a);
      vn = yr / (zc * th);
    } else {
      side[v] = 1;
      un = xr / (cam.height * a / 2);
      vn = yr / (cam.height / 2);
    }
    pi[v] = (un + 1) * W / 2 - 0.5;
    pj[v] = (1 - vn) * H / 2 - 0.5;
  }
  std::vector<uint32_t> count(static_cast<size_t>(W) * H + 1, 0);
  std::vector<std::array<int, 4>> box(tris_.size());
  for (size_t t = 0; t < tris_.size(); ++t) {
    const uint32_t* v = tris_[t].v;
    bool full = side[v[0]] == 0 || side[v[0]] != side[v[1]] || side[v[0]] != side[v[2]];
    std::array<int, 4>& bx = box[t];
    if (full) {
      bx = {0, W - 1, 0, H - 1};
    } else {
      double i0 = std::min({pi[v[0]], pi[v[1]], pi[v[2]]}), i1 = std::max({pi[v[0]], pi[v[1]], pi[v[2]]});
      double j0 = std::min({pj[v[0]], pj[v[1]], pj[v[2]]}), j1 = std::max({pj[v[0]], pj[v[1]], pj[v[2]]});
      if (!(i1 >= -2) || !(i0 <= W + 1) || !(j1 >= -2) || !(j0 <= H + 1)) {
        bx = {1, 0, 1, 0};  // off screen
        continue;
      }
      bx = {static_cast<int>(std::max(0.0, std::floor(i0) - 1)), static_cast<int>(std::min(W - 1.0, std::ceil(i1) + 1)),
            static_cast<int>(std::max(0.0, std::floor(j0) - 1)),
            static_cast<int>(std::min(H - 1.0, std::ceil(j1) + 1))};
    }
    for (int j = bx[2]; j <= bx[3]; ++j)
      for (int i = bx[0]; i <= bx[1]; ++i) ++count[static_cast<size_t>(j) * W + i + 1];
  }
  for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  std::vector<uint32_t> cand(count.back());
  std::vector<uint32_t> fill(count.begin(), count.end() - 1);
  for (size_t t = 0; t < tris_.size(); ++t) {
    const std::array<int, 4>& bx = box[t];
    for (int j = bx[2]; j <= bx[3]; ++j)
      for (int i = bx[0]; i <= bx[1]; ++i) cand[fill[static_cast<size_t>(j) * W + i]++] = static_cast<uint32_t>(t);
  }

  RayFrame fr;
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      size_t px = static_cast<size_t>(j) * W + i;
      double o[3], d[3];
      pixelRay(cam, W, H, i, j, o, d);
      fr.reset(o, d, np);
      std::vector<Hit> hits = traceCandidates(fr, cand.data() + count[px], count[px + 1] - count[px]);
      double rgba[4];
      shadeSegments(tf, segmentsFromHits(hits), rgba);
      double T = 1 - rgba[3];
      for (int k = 0; k < 4; ++k) {
        double v = k < 3 ? rgba[k] + T * opt.background[k] : rgba[3];
        v = std::min(1.0, std::max(0.0, v));
        img.rgba[4 * px + k] = static_cast<float>(v);
        img.rgba8[4 * px + k] = static_cast<uint8_t>(std::floor(255.0 * v + 0.5));
      }
    }
  }
  return img;
}

}  // namespace zsref
