#include "support/meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace zstest {

// ---------------------------------------------------------------- Mesh
zsweep::MeshInput Mesh::input() const {
  zsweep::MeshInput in;
  in.points = points.data();
  in.scalars = scalars.data();
  in.num_points = scalars.size();
  in.cell_types = types.data();
  in.connectivity = conn.data();
  in.connectivity_size = conn.size();
  in.num_cells = types.size();
  return in;
}

uint32_t Mesh::addPoint(double x, double y, double z) {
  points.insert(points.end(), {x, y, z});
  scalars.push_back(0.f);
  return static_cast<uint32_t>(scalars.size() - 1);
}

void Mesh::addCell(uint8_t type, std::initializer_list<uint32_t> ids) {
  types.push_back(type);
  conn.insert(conn.end(), ids);
}

void Mesh::translate(double dx, double dy, double dz) {
  for (size_t i = 0; i < scalars.size(); ++i) {
    points[3 * i] += dx;
    points[3 * i + 1] += dy;
    points[3 * i + 2] += dz;
  }
}

void Mesh::setScalars(const std::function<double(double, double, double)>& f) {
  for (size_t i = 0; i < scalars.size(); ++i)
    scalars[i] = static_cast<float>(f(points[3 * i], points[3 * i + 1], points[3 * i + 2]));
}

uint64_t Rng::next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

double smoothField(double x, double y, double z) {
  return 0.5 + 0.25 * std::sin(1.3 * x + 0.4) * std::cos(1.1 * y - 0.3) + 0.2 * std::sin(0.9 * z + 0.7 * x - 0.2 * y);
}

// ---------------------------------------------------------------- geometry
namespace {

using V3 = std::array<double, 3>;

V3 pointOf(const std::vector<double>& pts, uint32_t i) { return {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]}; }
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double orient(const V3& a, const V3& b, const V3& c, const V3& d) {
  return dot(sub(b, a), cross(sub(c, a), sub(d, a)));
}

// Outward faces in VTK order (vtkTetra, vtkPyramid, vtkWedge, vtkHexahedron).
const std::vector<std::vector<int>>& facesOf(uint8_t type) {
  static const std::vector<std::vector<int>> tet = {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 2, 1}};
  static const std::vector<std::vector<int>> pyr = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  static const std::vector<std::vector<int>> wed = {{0, 1, 2}, {3, 5, 4}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}};
  static const std::vector<std::vector<int>> hex = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                                    {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  static const std::vector<std::vector<int>> none;
  switch (type) {
    case 10: return tet;
    case 14: return pyr;
    case 13: return wed;
    case 12: return hex;
    default: return none;
  }
}

int countOf(uint8_t type) {
  switch (type) {
    case 10: return 4;
    case 14: return 5;
    case 13: return 6;
    case 12: return 8;
    default: return 0;
  }
}

// Oriented face triangles of one cell (global ids), quads split along the
// diagonal through their smallest global id; collapsed triangles dropped.
std::vector<std::array<uint32_t, 3>> cellTriangles(uint8_t type, const uint32_t* ids) {
  std::vector<std::array<uint32_t, 3>> out;
  auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a != b && b != c && a != c) out.push_back({a, b, c});
  };
  for (const auto& f : facesOf(type)) {
    if (f.size() == 3) {
      add(ids[f[0]], ids[f[1]], ids[f[2]]);
    } else {
      uint32_t q[4] = {ids[f[0]], ids[f[1]], ids[f[2]], ids[f[3]]};
      int m = 0;
      for (int k = 1; k < 4; ++k)
        if (q[k] < q[m]) m = k;
      add(q[m], q[(m + 1) % 4], q[(m + 2) % 4]);
      add(q[m], q[(m + 2) % 4], q[(m + 3) % 4]);
    }
  }
  return out;
}

double cellVolume(const Mesh& m, uint8_t type, const uint32_t* ids) {
  V3 ref = pointOf(m.points, ids[0]);
  double v = 0;
  for (const auto& t : cellTriangles(type, ids))
    v += dot(sub(pointOf(m.points, t[0]), ref),
             cross(sub(pointOf(m.points, t[1]), ref), sub(pointOf(m.points, t[2]), ref)));
  return v / 6;
}

// Adds a cell, reordering it (if needed) to positive volume.
void addOriented(Mesh& m, uint8_t type, std::vector<uint32_t> ids) {
  if (cellVolume(m, type, ids.data()) < 0) {
    switch (type) {
      case 10: std::swap(ids[2], ids[3]); break;
      case 14: std::swap(ids[1], ids[3]); break;
      case 13:
        std::swap(ids[1], ids[2]);
        std::swap(ids[4], ids[5]);
        break;
      case 12:
        for (int k = 0; k < 4; ++k) std::swap(ids[k], ids[k + 4]);
        break;
    }
  }
  m.types.push_back(type);
  m.conn.insert(m.conn.end(), ids.begin(), ids.end());
}

// Drops points no cell uses and renumbers.
void compactPoints(Mesh& m) {
  std::vector<int64_t> map(m.numPoints(), -1);
  for (uint32_t v : m.conn) map[v] = 0;
  Mesh out;
  for (size_t i = 0; i < map.size(); ++i) {
    if (map[i] < 0) continue;
    map[i] = out.addPoint(m.points[3 * i], m.points[3 * i + 1], m.points[3 * i + 2]);
    out.scalars.back() = m.scalars[i];
  }
  for (uint32_t& v : m.conn) v = static_cast<uint32_t>(map[v]);
  m.points = std::move(out.points);
  m.scalars = std::move(out.scalars);
}

}  // namespace

// ---------------------------------------------------------------- Delaunay
Mesh delaunayMesh(int n, uint64_t seed, double lo, double hi) {
  Rng rng(seed);
  Mesh m;
  for (int i = 0; i < n; ++i) m.addPoint(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));

  // Vertex -1 is the point at infinity: a ghost tet stands for a hull face seen
  // from outside, and conflicts with p when p is strictly beyond that face
  // (orientation with -1 replaced by p is positive).
  struct Tet {
    int v[4];
    V3 cc;
    double r2;
  };
  std::vector<Tet> tets;
  auto P = [&](int i) { return pointOf(m.points, static_cast<uint32_t>(i)); };
  auto makeTet = [&](const int v[4]) {
    Tet t;
    for (int k = 0; k < 4; ++k) t.v[k] = v[k];
    t.r2 = 0;
    if (v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[3] >= 0) {
      V3 a = P(v[0]), u = sub(P(v[1]), a), w = sub(P(v[2]), a), x = sub(P(v[3]), a);
      V3 wx = cross(w, x), xu = cross(x, u), uw = cross(u, w);
      double den = 2 * dot(u, wx);
      V3 c;
      for (int k = 0; k < 3; ++k) c[k] = (dot(u, u) * wx[k] + dot(w, w) * xu[k] + dot(x, x) * uw[k]) / den;
      t.r2 = dot(c, c);
      for (int k = 0; k < 3; ++k) t.cc[k] = a[k] + c[k];
    }
    return t;
  };
  auto conflicts = [&](const Tet& t, int p) {
    V3 q = P(p);
    int ghost = -1;
    for (int k = 0; k < 4; ++k)
      if (t.v[k] < 0) ghost = k;
    if (ghost < 0) {
      V3 d = sub(q, t.cc);
      return dot(d, d) < t.r2;
    }
    V3 c[4];
    for (int k = 0; k < 4; ++k) c[k] = k == ghost ? q : P(t.v[k]);
    return orient(c[0], c[1], c[2], c[3]) > 0;
  };

  int first[4] = {0, 1, 2, 3};
  if (orient(P(0), P(1), P(2), P(3)) < 0) std::swap(first[2], first[3]);
  tets.push_back(makeTet(first));
  for (int i = 0; i < 4; ++i) {
    int g[4];
    for (int k = 0; k < 4; ++k) g[k] = first[k];
    g[i] = -1;
    int a = (i + 1) % 4, b = (i + 2) % 4;  // swap two others: the ghost faces outward
    std::swap(g[a], g[b]);
    tets.push_back(makeTet(g));
  }

  for (int p = 4; p < n; ++p) {
    std::vector<Tet> keep, bad;
    for (const Tet& t : tets) (conflicts(t, p) ? bad : keep).push_back(t);
    // Cavity boundary: faces of bad tets not shared by two bad tets.
    std::map<std::array<int, 3>, int> faceCount;
    auto faceKey = [](const Tet& t, int i) {
      std::array<int, 3> f;
      int j = 0;
      for (int k = 0; k < 4; ++k)
        if (k != i) f[j++] = t.v[k];
      std::sort(f.begin(), f.end());
      return f;
    };
    for (const Tet& t : bad)
      for (int i = 0; i < 4; ++i) ++faceCount[faceKey(t, i)];
    // Each boundary face gets the tet (face, p): the face's opposite vertex is
    // replaced by p, which keeps the orientation convention (p lies on that
    // vertex's side of the face). Replacing -1 turns a ghost into a real tet.
    for (const Tet& t : bad) {
      for (int i = 0; i < 4; ++i) {
        if (faceCount[faceKey(t, i)] != 1) continue;
        int v[4];
        for (int k = 0; k < 4; ++k) v[k] = t.v[k];
        v[i] = p;
        keep.push_back(makeTet(v));
      }
    }
    tets.swap(keep);
  }
  for (const Tet& t : tets) {
    if (t.v[0] < 0 || t.v[1] < 0 || t.v[2] < 0 || t.v[3] < 0) continue;
    m.addCell(10, {static_cast<uint32_t>(t.v[0]), static_cast<uint32_t>(t.v[1]), static_cast<uint32_t>(t.v[2]),
                   static_cast<uint32_t>(t.v[3])});
  }
  m.setScalars(smoothField);
  return m;
}

// ---------------------------------------------------------------- structured meshes
namespace {

// Adds the 6 Kuhn tets of the unit cube with corner ids c[dx + 2 dy + 4 dz].
void addKuhnCube(Mesh& m, const uint32_t c[8]) {
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& pm : perms) {
    int bits = 0;
    std::vector<uint32_t> ids = {c[0]};
    for (int k = 0; k < 3; ++k) {
      bits |= 1 << pm[k];
      ids.push_back(c[bits]);
    }
    addOriented(m, 10, ids);
  }
}

struct Grid {
  int n;
  uint32_t id(int i, int j, int k) const { return static_cast<uint32_t>(i + (n + 1) * (j + (n + 1) * k)); }
};

}  // namespace

Mesh tetCube(int n) {
  Mesh m;
  Grid g{n};
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.addPoint(i, j, k);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        uint32_t c[8];
        for (int b = 0; b < 8; ++b) c[b] = g.id(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
        addKuhnCube(m, c);
      }
  m.setScalars(smoothField);
  return m;
}

Mesh hexGrid(int n, double warp, uint64_t seed) {
  Rng rng(seed);
  Mesh m;
  Grid g{n};
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.addPoint(i + rng.uniform(-warp, warp), j + rng.uniform(-warp, warp), k + rng.uniform(-warp, warp));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        addOriented(m, 12,
                    {g.id(i, j, k), g.id(i + 1, j, k), g.id(i + 1, j + 1, k), g.id(i, j + 1, k), g.id(i, j, k + 1),
                     g.id(i + 1, j, k + 1), g.id(i + 1, j + 1, k + 1), g.id(i, j + 1, k + 1)});
  m.setScalars(smoothField);
  return m;
}

Mesh tunnelMesh(int n) {
  Mesh m;
  Grid g{n};
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.addPoint(i, j, k);
  int h = n / 2;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if ((i == h - 1 || i == h) && (j == h - 1 || j == h)) continue;  // the tunnel
        uint32_t c[8];
        for (int b = 0; b < 8; ++b) c[b] = g.id(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
        addKuhnCube(m, c);
      }
  m.setScalars(smoothField);
  compactPoints(m);
  return m;
}

Mesh mixedMesh(double jitter, uint64_t seed) {
  Rng rng(seed);
  Mesh m;
  // Grid x 0..4, y 0..2, z 0..1, then the centre of the cube [1,2]x[0,1]x[0,1].
  auto id = [](int x, int y, int z) { return static_cast<uint32_t>(x + 5 * (y + 3 * z)); };
  for (int z = 0; z <= 1; ++z)
    for (int y = 0; y <= 2; ++y)
      for (int x = 0; x <= 4; ++x)
        m.addPoint(x + rng.uniform(-jitter, jitter), y + rng.uniform(-jitter, jitter),
                   z + rng.uniform(-jitter, jitter));
  uint32_t c = m.addPoint(1.5 + rng.uniform(-jitter, jitter), 0.5 + rng.uniform(-jitter, jitter),
                          0.5 + rng.uniform(-jitter, jitter));
  auto hex = [&](int x, int y) {
    addOriented(m, 12,
                {id(x, y, 0), id(x + 1, y, 0), id(x + 1, y + 1, 0), id(x, y + 1, 0), id(x, y, 1), id(x + 1, y, 1),
                 id(x + 1, y + 1, 1), id(x, y + 1, 1)});
  };
  hex(0, 0);  // A
  hex(0, 1);  // A', shares a quad with A
  // B: the cube [1,2]x[0,1]x[0,1] around its centre: pyramids on the x and z
  // faces, two tets on each y face.
  addOriented(m, 14, {id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1), c});  // shares with A
  addOriented(m, 14, {id(2, 0, 0), id(2, 1, 0), id(2, 1, 1), id(2, 0, 1), c});  // shares with wedge
  addOriented(m, 14, {id(1, 0, 0), id(2, 0, 0), id(2, 1, 0), id(1, 1, 0), c});
  addOriented(m, 14, {id(1, 0, 1), id(2, 0, 1), id(2, 1, 1), id(1, 1, 1), c});
  for (int y = 0; y <= 1; ++y) {
    addOriented(m, 10, {id(1, y, 0), id(2, y, 0), id(2, y, 1), c});
    addOriented(m, 10, {id(1, y, 0), id(2, y, 1), id(1, y, 1), c});
  }
  // C: the cube [2,3]x[0,1]x[0,1] as two wedges extruded along y, split by the
  // plane through the edges (3,*,0)-(2,*,1).
  addOriented(m, 13, {id(2, 0, 0), id(3, 0, 0), id(2, 0, 1), id(2, 1, 0), id(3, 1, 0), id(2, 1, 1)});
  addOriented(m, 13, {id(3, 0, 0), id(3, 0, 1), id(2, 0, 1), id(3, 1, 0), id(3, 1, 1), id(2, 1, 1)});
  // C': the cube [2,3]x[1,2]x[0,1] as tets on the wedges' top triangles: each
  // prism (p, q, r) -> (p, q, r, p'), (q, r, p', q'), (r, p', q', r'), ordered so
  // both prisms split their shared quad along the same diagonal.
  auto prism = [&](uint32_t p, uint32_t q, uint32_t r, uint32_t p2, uint32_t q2, uint32_t r2) {
    addOriented(m, 10, {p, q, r, p2});
    addOriented(m, 10, {q, r, p2, q2});
    addOriented(m, 10, {r, p2, q2, r2});
  };
  prism(id(2, 1, 0), id(3, 1, 0), id(2, 1, 1), id(2, 2, 0), id(3, 2, 0), id(2, 2, 1));
  prism(id(3, 1, 1), id(3, 1, 0), id(2, 1, 1), id(3, 2, 1), id(3, 2, 0), id(2, 2, 1));
  hex(3, 0);  // D, shares a quad with the second wedge
  m.setScalars(smoothField);
  compactPoints(m);
  return m;
}

Mesh singleTet(const double p0[3], const double p1[3], const double p2[3], const double p3[3]) {
  Mesh m;
  m.addPoint(p0[0], p0[1], p0[2]);
  m.addPoint(p1[0], p1[1], p1[2]);
  m.addPoint(p2[0], p2[1], p2[2]);
  m.addPoint(p3[0], p3[1], p3[2]);
  addOriented(m, 10, {0, 1, 2, 3});
  return m;
}

// ---------------------------------------------------------------- checks
MeshCheck checkMesh(const Mesh& m) {
  MeshCheck r;
  auto fail = [&](const std::string& msg) {
    if (r.ok) r.message = msg;
    r.ok = false;
  };
  struct Use {
    std::array<uint32_t, 3> key;
    int parity;  // orientation relative to the sorted key
    size_t cell;
  };
  std::vector<Use> uses;
  std::vector<std::array<uint32_t, 3>> oriented;
  size_t off = 0;
  r.min_cell_volume = 1e300;
  for (size_t c = 0; c < m.numCells(); ++c) {
    int nv = countOf(m.types[c]);
    if (nv == 0 || off + nv > m.conn.size()) {
      fail("bad cell " + std::to_string(c));
      return r;
    }
    const uint32_t* ids = &m.conn[off];
    off += nv;
    double v = cellVolume(m, m.types[c], ids);
    r.volume += v;
    r.min_cell_volume = std::min(r.min_cell_volume, v);
    if (!(v > 0)) fail("cell " + std::to_string(c) + " has volume " + std::to_string(v));
    for (const auto& t : cellTriangles(m.types[c], ids)) {
      Use u;
      u.key = t;
      std::sort(u.key.begin(), u.key.end());
      // Parity of the permutation taking the sorted key to t.
      int inv = (t[0] > t[1]) + (t[0] > t[2]) + (t[1] > t[2]);
      u.parity = inv & 1;
      u.cell = c;
      uses.push_back(u);
      oriented.push_back(t);
    }
  }
  if (off != m.conn.size()) fail("connectivity longer than the cells");
  std::vector<size_t> order(uses.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return uses[a].key < uses[b].key; });
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  V3 ref = m.numPoints() ? pointOf(m.points, 0) : V3{0, 0, 0};
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j < order.size() && uses[order[j]].key == uses[order[i]].key) ++j;
    size_t cnt = j - i;
    if (cnt == 1) {
      ++r.boundary_triangles;
      const auto& t = oriented[order[i]];
      for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
      r.enclosed_volume += dot(sub(pointOf(m.points, t[0]), ref),
                               cross(sub(pointOf(m.points, t[1]), ref), sub(pointOf(m.points, t[2]), ref))) /
                           6;
    } else if (cnt == 2) {
      ++r.interior_triangles;
      const Use& a = uses[order[i]];
      const Use& b = uses[order[i + 1]];
      if (a.cell == b.cell) fail("a cell uses a triangle twice");
      if (a.parity == b.parity) fail("interior triangle with equal orientation in both cells");
    } else {
      fail("triangle used by " + std::to_string(cnt) + " cells");
    }
    i = j;
  }
  for (const auto& e : directed) {
    auto rev = directed.find({e.first.second, e.first.first});
    if (rev == directed.end() || rev->second != e.second) {
      fail("boundary surface not closed");
      break;
    }
  }
  if (std::fabs(r.volume - r.enclosed_volume) > 1e-9 * std::max(1.0, std::fabs(r.volume)))
    fail("cell volumes " + std::to_string(r.volume) + " != enclosed volume " + std::to_string(r.enclosed_volume));
  return r;
}

bool boundaryIsConvex(const Mesh& m, std::string* why) {
  // Boundary triangles, oriented outward, by multiplicity of the sorted key.
  std::map<std::array<uint32_t, 3>, std::pair<int, std::array<uint32_t, 3>>> tri;
  size_t off = 0;
  for (size_t c = 0; c < m.numCells(); ++c) {
    for (const auto& t : cellTriangles(m.types[c], &m.conn[off])) {
      auto key = t;
      std::sort(key.begin(), key.end());
      auto& e = tri[key];
      ++e.first;
      e.second = t;
    }
    off += countOf(m.types[c]);
  }
  V3 lo = {1e300, 1e300, 1e300}, hi = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < m.numPoints(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], m.points[3 * i + k]);
      hi[k] = std::max(hi[k], m.points[3 * i + k]);
    }
  double diag = std::sqrt(dot(sub(hi, lo), sub(hi, lo)));
  for (const auto& e : tri) {
    if (e.second.first != 1) continue;
    const auto& t = e.second.second;
    V3 a = pointOf(m.points, t[0]);
    V3 nrm = cross(sub(pointOf(m.points, t[1]), a), sub(pointOf(m.points, t[2]), a));
    double len = std::sqrt(dot(nrm, nrm));
    for (size_t i = 0; i < m.numPoints(); ++i) {
      double h = dot(nrm, sub(pointOf(m.points, static_cast<uint32_t>(i)), a)) / len;
      if (h > 1e-9 * diag) {
        if (why) *why = "point " + std::to_string(i) + " is " + std::to_string(h) + " outside a boundary face";
        return false;
      }
    }
  }
  return true;
}

bool isDelaunay(const Mesh& m, std::string* why) {
  for (size_t c = 0; c < m.numCells(); ++c) {
    if (m.types[c] != 10) continue;
    const uint32_t* ids = &m.conn[4 * c];
    V3 a = pointOf(m.points, ids[0]), u = sub(pointOf(m.points, ids[1]), a), w = sub(pointOf(m.points, ids[2]), a),
       x = sub(pointOf(m.points, ids[3]), a);
    V3 wx = cross(w, x), xu = cross(x, u), uw = cross(u, w);
    double den = 2 * dot(u, wx);
    V3 cc;
    for (int k = 0; k < 3; ++k) cc[k] = (dot(u, u) * wx[k] + dot(w, w) * xu[k] + dot(x, x) * uw[k]) / den;
    double r2 = dot(cc, cc);
    for (int k = 0; k < 3; ++k) cc[k] += a[k];
    for (size_t i = 0; i < m.numPoints(); ++i) {
      if (i == ids[0] || i == ids[1] || i == ids[2] || i == ids[3]) continue;
      V3 d = sub(pointOf(m.points, static_cast<uint32_t>(i)), cc);
      if (dot(d, d) < r2 * (1 - 1e-9)) {
        if (why) *why = "point " + std::to_string(i) + " inside the circumsphere of tet " + std::to_string(c);
        return false;
      }
    }
  }
  return true;
}

}  // namespace zstest
