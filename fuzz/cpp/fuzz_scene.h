// Fuzz inputs decoded into zsweep::Renderer calls, and the invariants checked
// after every call. Shared by the libFuzzer targets (fuzz/cpp/fuzz_*.cpp) and
// the regression replay (tests/cpp/test_fuzz_regressions.cpp), so a saved input
// replays without libFuzzer. The byte layout is in fuzz/README.md; the seed
// writer fuzz/seeds/make-seeds.mjs must follow it.
//
// Numbers are read through a tag byte (value()), so a mutation moves a number
// between "nice" values (a small grid, which also makes coincident points and
// degenerate cells likely), wide-range ones, raw bit patterns and a table of
// hostile constants (NaN, +-Inf, 1e300, denormals, ...).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "zsweep/zsweep.h"

namespace zsfuzz {

enum class Target { Mesh = 0, TransferFunction = 1, Camera = 2 };

inline const char* targetName(Target t) {
  return t == Target::Mesh ? "mesh" : t == Target::TransferFunction ? "tf" : "camera";
}

// Bytes in order; past the end every read gives 0 and empty() turns true.
class Input {
 public:
  Input(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  uint8_t u8() { return i_ < n_ ? d_[i_++] : 0; }
  uint16_t u16() { return uint16_t(u8() | (u8() << 8)); }
  uint32_t u32() { return uint32_t(u16()) | (uint32_t(u16()) << 16); }
  double raw64() {
    uint64_t u = uint64_t(u32()) | (uint64_t(u32()) << 32);
    double v;
    std::memcpy(&v, &u, 8);
    return v;
  }
  float raw32() {
    uint32_t u = u32();
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  double last = 0;  // the previous value(), for tag 7

 private:
  const uint8_t* d_;
  size_t n_;
  size_t i_ = 0;
};

// What a number means, which sets its "nice" range.
enum class Kind { Coord, Scalar, Unit01, Tau, Angle, Size };

inline const double kSpecials[] = {
    0.0, -0.0, 1.0, -1.0,
    std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), 1e300, -1e300,
    std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
    std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
    -std::numeric_limits<double>::denorm_min(), 1e-300, 1e-9, 1e9, 1e15,
    9007199254740993.0, 0.5, 180.0, 1e-12, 1.0 + 2.220446049250313e-16, 1.0 - 1.1102230246251565e-16,
    179.99999999999997, 1e-308, 3.4028234663852886e38, 1e-45, 4294967296.0, 0.1, 90.0, 1e6};
constexpr int kNumSpecials = int(sizeof(kSpecials) / sizeof(kSpecials[0]));

// Tag byte % 8: 0-2 nice value of the kind; 3 wide (mantissa, exponent -1024..1016);
// 4 raw double; 5 raw float; 6 kSpecials[u8]; 7 the previous value.
inline double value(Input& in, Kind kind) {
  const uint8_t tag = in.u8() & 7;
  double v = 0;
  switch (tag) {
    case 0: case 1: case 2: {
      const uint8_t b = in.u8();
      switch (kind) {
        case Kind::Coord: v = int8_t(b) / 8.0; break;
        case Kind::Scalar: v = int8_t(b) / 64.0; break;
        case Kind::Unit01: v = b / 255.0; break;
        case Kind::Tau: v = b / 16.0; break;
        case Kind::Angle: v = b * (180.0 / 255.0); break;
        case Kind::Size: v = b / 64.0; break;
      }
      break;
    }
    case 3: {
      const uint8_t m = in.u8();
      const int8_t e = int8_t(in.u8());
      v = std::ldexp(1.0 + m / 256.0, e * 8) * ((m & 1) ? -1.0 : 1.0);
      break;
    }
    case 4: v = in.raw64(); break;
    case 5: v = double(in.raw32()); break;
    case 6: v = kSpecials[in.u8() % kNumSpecials]; break;
    case 7: v = in.last; break;
  }
  in.last = v;
  return v;
}

// A mesh as owned arrays; any of the four pointers may be passed as null.
struct MeshBuf {
  std::vector<double> points;
  std::vector<float> scalars;
  std::vector<uint8_t> types;
  std::vector<uint32_t> conn;
  uint8_t null_mask = 0;  // bit 0 points, 1 scalars, 2 types, 3 connectivity
  size_t numPoints() const { return scalars.size(); }
  zsweep::MeshInput input() const {
    zsweep::MeshInput m;
    m.points = (null_mask & 1) ? nullptr : points.data();
    m.scalars = (null_mask & 2) ? nullptr : scalars.data();
    m.num_points = scalars.size();
    m.cell_types = (null_mask & 4) ? nullptr : types.data();
    m.connectivity = (null_mask & 8) ? nullptr : conn.data();
    m.connectivity_size = conn.size();
    m.num_cells = types.size();
    // vector::data() of an empty vector may be null; give empty arrays a real address.
    static const double kZeroD[1] = {0};
    static const float kZeroF[1] = {0};
    static const uint8_t kZeroU8[1] = {0};
    static const uint32_t kZeroU32[1] = {0};
    if (!(null_mask & 1) && !m.points) m.points = kZeroD;
    if (!(null_mask & 2) && !m.scalars) m.scalars = kZeroF;
    if (!(null_mask & 4) && !m.cell_types) m.cell_types = kZeroU8;
    if (!(null_mask & 8) && !m.connectivity) m.connectivity = kZeroU32;
    return m;
  }
};

constexpr size_t kMaxPoints = 4096;
constexpr size_t kMaxCells = 2048;
constexpr int kMaxImage = 48;

inline int vertexCount(uint8_t t) { return zsweep::cellVertexCount(t); }

// Mesh layout: u8 null byte (0xA? makes the low nibble a null mask); u16 point
// count (% 4097); per point a u8 (== 0xFF and not the first: copy point u16 %
// i) else x y z s values; u16 cell count (% 2049); per cell a u8 type (% 8:
// 0-3 tet/hex/wedge/pyramid, 4-6 tet/hex/wedge, 7 raw next byte); u8 size
// adjust (int8, added to the connectivity size the types need); per id a u8
// tag (% 4: 0-1 u16 % points, 2 raw u32, 3 the previous id). Loops stop where
// the input ends, so arrays always hold what their counts say.
inline MeshBuf decodeMesh(Input& in) {
  MeshBuf m;
  const uint8_t nb = in.u8();
  if ((nb & 0xF0) == 0xA0) m.null_mask = nb & 0x0F;
  const size_t np = in.u16() % (kMaxPoints + 1);
  for (size_t i = 0; i < np && !in.empty(); ++i) {
    const uint8_t pt = in.u8();
    if (pt == 0xFF && i > 0) {
      const size_t j = in.u16() % i;
      for (int k = 0; k < 3; ++k) m.points.push_back(m.points[3 * j + k]);
      m.scalars.push_back(m.scalars[j]);
      continue;
    }
    for (int k = 0; k < 3; ++k) m.points.push_back(value(in, Kind::Coord));
    m.scalars.push_back(float(value(in, Kind::Scalar)));
  }
  const size_t nc = in.u16() % (kMaxCells + 1);
  static const uint8_t kTypes[8] = {10, 12, 13, 14, 10, 12, 13, 0};
  size_t need = 0;
  for (size_t c = 0; c < nc && !in.empty(); ++c) {
    const uint8_t b = in.u8() % 8;
    const uint8_t t = b == 7 ? in.u8() : kTypes[b];
    m.types.push_back(t);
    need += size_t(vertexCount(t));
  }
  const int adjust = int8_t(in.u8());
  const size_t nconn = adjust < 0 && size_t(-adjust) > need ? 0 : size_t(int64_t(need) + adjust);
  const uint32_t npts = uint32_t(m.numPoints());
  uint32_t prev = 0;
  for (size_t i = 0; i < nconn && !in.empty(); ++i) {
    const uint8_t tag = in.u8() % 4;
    uint32_t id = prev;
    if (tag <= 1) id = npts ? in.u16() % npts : in.u16();
    else if (tag == 2) id = in.u32();
    m.conn.push_back(id);
    prev = id;
  }
  return m;
}

// TF layout: u8 point count (% 41); u8 flags (bit 0: s accumulates |value|,
// i.e. sorted; bit 1: a scale follows); per point s r g b tau; [scale].
inline zsweep::TransferFunction decodeTF(Input& in) {
  zsweep::TransferFunction tf;
  const int n = in.u8() % 41;
  const uint8_t flags = in.u8();
  double s = 0;
  for (int i = 0; i < n && !in.empty(); ++i) {
    const double v = value(in, Kind::Scalar);
    s = (flags & 1) ? (i == 0 ? v : s + std::fabs(v)) : v;
    zsweep::TFPoint p;
    p.s = s;
    p.r = value(in, Kind::Unit01);
    p.g = value(in, Kind::Unit01);
    p.b = value(in, Kind::Unit01);
    p.tau = value(in, Kind::Tau);
    tf.points.push_back(p);
  }
  if (flags & 2) tf.scale = value(in, Kind::Tau);
  return tf;
}

struct Box {
  double c[3] = {0, 0, 0};
  double d = 1;  // diagonal (1 if zero or not finite)
  bool finite = true;
};

inline Box meshBox(const MeshBuf& m) {
  Box b;
  const size_t n = m.numPoints();
  if (n == 0) return b;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = m.points[k];
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::fmin(lo[k], m.points[3 * i + k]);
      hi[k] = std::fmax(hi[k], m.points[3 * i + k]);
    }
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    b.c[k] = 0.5 * lo[k] + 0.5 * hi[k];
    d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    b.finite = b.finite && std::isfinite(b.c[k]);
  }
  b.d = std::sqrt(d2);
  b.finite = b.finite && std::isfinite(b.d);
  if (!(b.d > 0) || !std::isfinite(b.d)) b.d = 1;
  return b;
}

// A camera that looks at the box from azimuth/elevation bytes (4 bytes).
inline zsweep::Camera framedCamera(Input& in, const Box& b) {
  const double az = in.u8() * (2 * M_PI / 256);
  const double el = (int(in.u8()) - 128) / 128.0 * 0.45 * M_PI;
  const double dist = b.d * (1.0 + in.u8() / 64.0);
  const uint8_t p = in.u8();
  zsweep::Camera cam;
  const double dir[3] = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  for (int k = 0; k < 3; ++k) {
    cam.target[k] = b.c[k];
    cam.eye[k] = b.c[k] + dist * dir[k];
  }
  cam.up[0] = 0, cam.up[1] = 1, cam.up[2] = 0;
  if (p & 1) {
    cam.projection = zsweep::Projection::Perspective;
    cam.fovy = 20 + (p >> 1) % 60;
  } else {
    cam.projection = zsweep::Projection::Orthographic;
    cam.height = b.d * (0.6 + (p >> 1) / 128.0);
  }
  return cam;
}

inline void vec3(Input& in, const Box& b, bool relative, double out[3]) {
  for (int k = 0; k < 3; ++k) {
    const double v = value(in, Kind::Coord);
    out[k] = relative ? b.c[k] + b.d * v : v;
  }
}

// Camera layout: u8 projection (bit 0 perspective; 0xEE: raw i32 projection
// follows); u8 target mode (% 4: box centre, centre + d*vec, a mesh vertex,
// absolute vec); u8 eye mode (% 8: centre + d*vec (0, 1), a vertex (2), a cell
// centroid (3), an edge midpoint (4), the target (5), target + tiny offset (6),
// absolute vec (7)); u8 up mode (% 6: +y, vec, parallel to the view direction
// times a value, zero, nearly parallel, +z); height (d * Size value); fovy.
inline zsweep::Camera decodeCamera(Input& in, const MeshBuf& m, const Box& b) {
  zsweep::Camera cam;
  const uint8_t p = in.u8();
  if (p == 0xEE) cam.projection = zsweep::Projection(int32_t(in.u32()));
  else cam.projection = (p & 1) ? zsweep::Projection::Perspective : zsweep::Projection::Orthographic;
  const size_t np = m.numPoints(), nc = m.types.size();
  auto vertex = [&](double out[3]) {
    const size_t i = np ? in.u16() % np : 0;
    for (int k = 0; k < 3; ++k) out[k] = np ? m.points[3 * i + k] : 0;
  };
  switch (in.u8() % 4) {
    case 0: for (int k = 0; k < 3; ++k) cam.target[k] = b.c[k]; break;
    case 1: vec3(in, b, true, cam.target); break;
    case 2: vertex(cam.target); break;
    case 3: vec3(in, b, false, cam.target); break;
  }
  switch (in.u8() % 8) {
    case 0: case 1: vec3(in, b, true, cam.eye); break;
    case 2: vertex(cam.eye); break;
    case 3: case 4: {
      // Inside a cell (centroid) or on one of its edges (midpoint): only a
      // valid cell's vertices are used.
      const bool centroid = (in.u8() & 1) == 0;
      const size_t c = nc ? in.u16() % nc : 0;
      size_t off = 0;
      for (size_t i = 0; i < c; ++i) off += size_t(vertexCount(m.types[i]));
      const int nv = nc ? vertexCount(m.types[c]) : 0;
      if (nv == 0 || off + size_t(nv) > m.conn.size()) {
        vec3(in, b, true, cam.eye);
        break;
      }
      const uint8_t e = in.u8();
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        if (centroid) {
          for (int j = 0; j < nv; ++j) s += m.points[3 * (m.conn[off + j] % np) + k];
          s /= nv;
        } else {
          s = 0.5 * (m.points[3 * (m.conn[off + e % nv] % np) + k] + m.points[3 * (m.conn[off + (e >> 4) % nv] % np) + k]);
        }
        cam.eye[k] = s;
      }
      break;
    }
    case 5: for (int k = 0; k < 3; ++k) cam.eye[k] = cam.target[k]; break;
    case 6: {
      const double tiny = value(in, Kind::Size) * 1e-300;
      for (int k = 0; k < 3; ++k) cam.eye[k] = cam.target[k] + (k == 2 ? tiny : 0.0);
      break;
    }
    case 7: vec3(in, b, false, cam.eye); break;
  }
  const double f[3] = {cam.target[0] - cam.eye[0], cam.target[1] - cam.eye[1], cam.target[2] - cam.eye[2]};
  switch (in.u8() % 6) {
    case 0: cam.up[0] = 0, cam.up[1] = 1, cam.up[2] = 0; break;
    case 1: vec3(in, b, false, cam.up); break;
    case 2: {
      const double t = value(in, Kind::Coord);
      for (int k = 0; k < 3; ++k) cam.up[k] = f[k] * t;
      break;
    }
    case 3: cam.up[0] = cam.up[1] = cam.up[2] = 0; break;
    case 4: {
      const double e = value(in, Kind::Size) * 1e-12;
      cam.up[0] = f[0] + e * f[1], cam.up[1] = f[1] - e * f[0], cam.up[2] = f[2] + e;
      break;
    }
    case 5: cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = 1; break;
  }
  cam.height = b.d * value(in, Kind::Size);
  cam.fovy = value(in, Kind::Angle);
  return cam;
}

// Options layout: u8 width, u8 height (1 + % 48 each; 0xFF then a raw i32);
// u8 integrator (% 3; 0xFF then raw i32); u8 flags (bit 0 reuse_order, bit 1
// skip_invisible, bit 2 two threads); u8 initial K (1 + % 64; 0 then raw i32);
// background r g b.
inline zsweep::RenderOptions decodeOptions(Input& in) {
  zsweep::RenderOptions o;
  auto side = [&]() {
    const uint8_t b = in.u8();
    return b == 0xFF ? int(int32_t(in.u32())) : 1 + b % kMaxImage;
  };
  o.width = side();
  o.height = side();
  const uint8_t ig = in.u8();
  o.integrator = ig == 0xFF ? zsweep::Integrator(int32_t(in.u32())) : zsweep::Integrator(ig % 3);
  const uint8_t fl = in.u8();
  o.reuse_order = fl & 1;
  o.skip_invisible = (fl & 2) != 0;
  o.threads = (fl & 4) ? 2 : 1;
  const uint8_t k = in.u8();
  o.initial_k = k == 0 ? int(int32_t(in.u32())) : 1 + k % 64;
  for (double& c : o.background) c = value(in, Kind::Unit01);
  return o;
}

// Small valid meshes, scalars in [0, 1].
inline MeshBuf builtinMesh(int which) {
  MeshBuf m;
  auto pt = [&](double x, double y, double z, float s) {
    m.points.insert(m.points.end(), {x, y, z});
    m.scalars.push_back(s);
  };
  auto cell = [&](uint8_t t, std::initializer_list<uint32_t> ids) {
    m.types.push_back(t);
    m.conn.insert(m.conn.end(), ids);
  };
  switch (which % 6) {
    case 0:  // one tetrahedron
      pt(0, 0, 0, 0), pt(1, 0, 0, 0.3f), pt(0, 1, 0, 0.6f), pt(0, 0, 1, 1);
      cell(10, {0, 1, 2, 3});
      break;
    case 1:  // one hexahedron
      pt(0, 0, 0, 0), pt(1, 0, 0, 0.2f), pt(1, 1, 0, 0.4f), pt(0, 1, 0, 0.6f);
      pt(0, 0, 1, 0.8f), pt(1, 0, 1, 1), pt(1, 1, 1, 0.5f), pt(0, 1, 1, 0.1f);
      cell(12, {0, 1, 2, 3, 4, 5, 6, 7});
      break;
    case 2: {  // a 3x3x3 grid of hexahedra, scalar = x * y * z
      const int n = 4;
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) pt(x, y, z, float(x * y * z) / 27.0f);
      auto id = [&](int x, int y, int z) { return uint32_t((z * n + y) * n + x); };
      for (int z = 0; z + 1 < n; ++z)
        for (int y = 0; y + 1 < n; ++y)
          for (int x = 0; x + 1 < n; ++x)
            cell(12, {id(x, y, z), id(x + 1, y, z), id(x + 1, y + 1, z), id(x, y + 1, z), id(x, y, z + 1),
                      id(x + 1, y, z + 1), id(x + 1, y + 1, z + 1), id(x, y + 1, z + 1)});
      break;
    }
    case 3:  // a cube as 5 tetrahedra
      pt(0, 0, 0, 0), pt(1, 0, 0, 0.25f), pt(1, 1, 0, 0.5f), pt(0, 1, 0, 0.75f);
      pt(0, 0, 1, 1), pt(1, 0, 1, 0.75f), pt(1, 1, 1, 0.5f), pt(0, 1, 1, 0.25f);
      cell(10, {0, 1, 3, 4}), cell(10, {1, 2, 3, 6}), cell(10, {1, 4, 5, 6}), cell(10, {3, 6, 7, 4});
      cell(10, {1, 3, 4, 6});
      break;
    case 4:  // mixed: a hexahedron with a pyramid on top, a wedge and a tet beside it
      pt(0, 0, 0, 0), pt(1, 0, 0, 0.1f), pt(1, 1, 0, 0.2f), pt(0, 1, 0, 0.3f);
      pt(0, 0, 1, 0.4f), pt(1, 0, 1, 0.5f), pt(1, 1, 1, 0.6f), pt(0, 1, 1, 0.7f);
      pt(0.5, 0.5, 1.7, 1.0f), pt(2, 0, 0, 0.9f), pt(2, 0, 1, 0.8f), pt(2, 1, 0.5, 0.35f);
      cell(12, {0, 1, 2, 3, 4, 5, 6, 7});
      cell(14, {4, 5, 6, 7, 8});
      cell(13, {1, 9, 2, 5, 10, 6});
      cell(10, {9, 11, 2, 10});
      break;
    case 5:  // two tetrahedra far from the origin (1e6 offset), sharing a face
      pt(1e6, 1e6, 1e6, 0), pt(1e6 + 1, 1e6, 1e6, 0.5f), pt(1e6, 1e6 + 1, 1e6, 1), pt(1e6, 1e6, 1e6 + 1, 0.2f);
      pt(1e6 + 1, 1e6 + 1, 1e6 + 1, 0.7f);
      cell(10, {0, 1, 2, 3}), cell(10, {1, 2, 3, 4});
      break;
  }
  return m;
}

// Valid transfer functions over the scalar range [lo, hi], opacity scaled to a box of diagonal d.
inline zsweep::TransferFunction presetTF(int which, double lo, double hi, double d) {
  zsweep::TransferFunction tf;
  const double mid = 0.5 * lo + 0.5 * hi, t = 2.0 / d;
  switch (which % 6) {
    case 0: tf.points = {{lo, 1, 0, 0, 0}, {hi, 0, 0, 1, t}}; break;
    case 1: tf.points = {{lo, 0.5, 0.5, 0.5, t}}; break;
    case 2: tf.points = {{mid, 1, 1, 0, 0}, {mid, 0, 1, 1, 3 * t}}; break;
    case 3: tf.points = {{lo, 1, 1, 1, 0}}; break;
    case 4: tf.points = {{lo, 1, 1, 1, 1e6 * t}}; break;
    case 5:
      for (int i = 0; i <= 8; ++i)
        tf.points.push_back({lo + (hi - lo) * i / 8.0, (i % 3) / 2.0, (i % 2) * 1.0, 0.25, (i % 2) ? 4 * t : 0});
      break;
  }
  return tf;
}

// ---- Oracles, independent of the core ----

inline bool validMesh(const MeshBuf& m) {
  if (m.null_mask) return false;
  const size_t np = m.numPoints();
  if (np == 0 || m.types.empty()) return false;
  // The core's documented range: |coordinate| <= 1e100 (kMaxCoordinate).
  for (double v : m.points) if (!std::isfinite(v) || std::fabs(v) > 1e100) return false;
  for (float v : m.scalars) if (!std::isfinite(v)) return false;
  size_t need = 0;
  for (uint8_t t : m.types) {
    if (t != 10 && t != 12 && t != 13 && t != 14) return false;
    need += t == 10 ? 4 : t == 12 ? 8 : t == 13 ? 6 : 5;
  }
  if (need != m.conn.size()) return false;
  for (uint32_t id : m.conn) if (id >= np) return false;
  return true;
}

// 1 valid, 0 invalid, -1 either (tau * scale overflows: the core may reject it).
inline int validTF(const zsweep::TransferFunction& tf) {
  if (tf.points.empty() || !std::isfinite(tf.scale) || tf.scale < 0) return 0;
  bool overflow = false;
  for (size_t i = 0; i < tf.points.size(); ++i) {
    const zsweep::TFPoint& p = tf.points[i];
    if (!std::isfinite(p.s) || (i > 0 && p.s < tf.points[i - 1].s)) return 0;
    for (double c : {p.r, p.g, p.b}) if (!(c >= 0 && c <= 1)) return 0;
    if (!std::isfinite(p.tau) || p.tau < 0) return 0;
    if (!std::isfinite(p.tau * tf.scale)) overflow = true;
  }
  return overflow ? -1 : 1;
}

// 1 valid, 0 invalid, -1 either: up within rounding of parallel, or magnitudes
// where double lengths over- or underflow.
inline int validCamera(const zsweep::Camera& c) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(c.eye[k]) || !std::isfinite(c.target[k]) || !std::isfinite(c.up[k])) return 0;
    // The documented range of camera positions.
    if (std::fabs(c.eye[k]) > 1e100 || std::fabs(c.target[k]) > 1e100 || std::fabs(c.up[k]) > 1e100) return 0;
  }
  if (c.projection == zsweep::Projection::Orthographic) {
    if (!(c.height > 0) || !std::isfinite(c.height)) return 0;
  } else if (c.projection == zsweep::Projection::Perspective) {
    if (!(c.fovy >= 1e-6 && c.fovy < 180)) return 0;  // the documented minimum field of view
  } else {
    return 0;
  }
  long double f[3], u[3], fl = 0, ul = 0;
  bool extreme = false;
  for (int k = 0; k < 3; ++k) {
    f[k] = (long double)c.target[k] - c.eye[k];
    u[k] = c.up[k];
    fl += f[k] * f[k];
    ul += u[k] * u[k];
    for (long double x : {f[k], u[k]})
      if (x != 0 && (fabsl(x) > 1e150L || fabsl(x) < 1e-150L)) extreme = true;
  }
  if (fl == 0 || ul == 0) return 0;
  const long double cr[3] = {f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0]};
  const long double r = sqrtl(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]) / (sqrtl(fl) * sqrtl(ul));
  if (r < 1e-14L) return extreme ? -1 : 0;
  if (r < 1e-10L || extreme) return -1;
  return 1;
}

// ---- Descriptions, for a human reading a saved input (ZSWEEP_FUZZ_VERBOSE) ----

inline std::string describeCamera(const zsweep::Camera& c) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "eye (%.17g %.17g %.17g) target (%.17g %.17g %.17g) up (%.17g %.17g %.17g) projection %d height %.17g "
                "fovy %.17g",
                c.eye[0], c.eye[1], c.eye[2], c.target[0], c.target[1], c.target[2], c.up[0], c.up[1], c.up[2],
                int(c.projection), c.height, c.fovy);
  return buf;
}

inline std::string describeMesh(const MeshBuf& m) {
  std::string out;
  char buf[160];
  for (size_t i = 0; i < m.numPoints() && i < 64; ++i) {
    std::snprintf(buf, sizeof buf, "  point %zu: %.17g %.17g %.17g s %.9g\n", i, m.points[3 * i], m.points[3 * i + 1],
                  m.points[3 * i + 2], double(m.scalars[i]));
    out += buf;
  }
  size_t off = 0;
  for (size_t c = 0; c < m.types.size() && c < 64; ++c) {
    out += "  cell " + std::to_string(c) + ": type " + std::to_string(int(m.types[c])) + " ids";
    const int nv = vertexCount(m.types[c]);
    for (int j = 0; j < nv && off + j < m.conn.size(); ++j) out += " " + std::to_string(m.conn[off + j]);
    off += size_t(nv);
    out += "\n";
  }
  return out;
}

inline std::string describeTF(const zsweep::TransferFunction& tf) {
  std::string out;
  char buf[200];
  for (const zsweep::TFPoint& p : tf.points) {
    std::snprintf(buf, sizeof buf, "  [%.17g, %.17g, %.17g, %.17g, %.17g]\n", p.s, p.r, p.g, p.b, p.tau);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "  scale %.17g", tf.scale);
  return out + buf;
}

inline std::string describeOptions(const zsweep::RenderOptions& o) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%dx%d integrator %d initial_k %d reuse_order %d skip_invisible %d threads %d background %g %g %g",
                o.width, o.height, int(o.integrator), o.initial_k, int(o.reuse_order), int(o.skip_invisible), o.threads,
                o.background[0], o.background[1], o.background[2]);
  return buf;
}

// ---- The run ----

struct Run {
  std::string failure;  // first invariant violated; empty if none
  std::string log;      // what happened, for a human reading a saved input
  bool verbose = false;
  void note(const std::string& s) {
    if (verbose) std::fprintf(stderr, "zsfuzz: %s\n", s.c_str());
    log += s;
    log += '\n';
  }
  bool fail(const std::string& s) {
    if (failure.empty()) failure = s;
    note("FAIL " + s);
    return false;
  }
};

inline std::string statusStr(const zsweep::Status& s) {
  return s.ok() ? std::string("ok") : "error " + std::to_string(int(s.code)) + " '" + s.message + "'";
}

// A Status must be Ok or a known code with a message.
inline bool checkStatus(Run& run, const char* what, const zsweep::Status& s) {
  run.note(std::string(what) + ": " + statusStr(s));
  if (s.ok()) return true;
  const int c = int(s.code);
  if (c < 1 || c > 7) return run.fail(std::string(what) + " returned an unknown status code " + std::to_string(c));
  if (s.message.empty()) return run.fail(std::string(what) + " returned an error without a message");
  return true;
}

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgba8;
  std::vector<float> rgbaf;
  bool operator==(const Image& o) const {
    return w == o.w && h == o.h && rgba8 == o.rgba8 &&
           std::memcmp(rgbaf.data(), o.rgbaf.data(), rgbaf.size() * sizeof(float)) == 0;
  }
};

// Framebuffer invariants after a successful render; copies the image out.
inline bool checkFrame(Run& run, const zsweep::Renderer& r, const zsweep::RenderOptions& o, Image* img) {
  if (r.width() != o.width || r.height() != o.height)
    return run.fail("framebuffer is " + std::to_string(r.width()) + "x" + std::to_string(r.height()) + ", options say " +
                    std::to_string(o.width) + "x" + std::to_string(o.height));
  const uint8_t* b = r.rgba8();
  const float* f = r.rgbaFloat();
  if (!b || !f) return run.fail("render succeeded but the framebuffer is null");
  const size_t n = size_t(o.width) * size_t(o.height) * 4;
  for (size_t i = 0; i < n; ++i) {
    const double v = f[i];
    const std::string at = "pixel " + std::to_string(i / 4) + " channel " + std::to_string(i % 4);
    if (!std::isfinite(v) || v < 0 || v > 1) return run.fail("rgbaFloat " + at + " = " + std::to_string(v) + " not in [0, 1]");
    if (i % 4 == 3) {
      if (b[i] != 255) return run.fail("rgba8 alpha at " + at + " is " + std::to_string(b[i]) + ", not 255");
      continue;
    }
    // The contract's quantisation, floor(255 v + 0.5); the float is v rounded,
    // so only a value within float rounding of a half step may land one off.
    const double x = 255.0 * v + 0.5, q = std::floor(x);
    if (b[i] != q && !(std::fabs(b[i] - q) == 1 && std::fabs(x - std::round(x)) < 1e-4))
      return run.fail("rgba8 " + at + " = " + std::to_string(b[i]) + " but rgbaFloat " + std::to_string(v) +
                      " quantises to " + std::to_string(q));
  }
  if (img) {
    img->w = o.width;
    img->h = o.height;
    img->rgba8.assign(b, b + n);
    img->rgbaf.assign(f, f + n);
  }
  return true;
}

// render() with everything set: Ok (then the frame invariants) or OutOfMemory.
inline bool renderChecked(Run& run, zsweep::Renderer& r, const zsweep::RenderOptions& o, const char* what, Image* img,
                          bool* rendered) {
  *rendered = false;
  const zsweep::Status s = r.render();
  if (!checkStatus(run, what, s)) return false;
  if (!s.ok()) {
    // Also allowed: an orthographic pixel finer than 1e-12 of the mesh size,
    // which only render() can judge (it needs camera and mesh together).
    const bool tiny_pixel =
        s.code == zsweep::StatusCode::InvalidCamera && s.message.find("smaller than 1e-12 of the mesh size") != std::string::npos;
    if (s.code != zsweep::StatusCode::OutOfMemory && !tiny_pixel)
      return run.fail(std::string(what) + " failed with everything set: " + statusStr(s));
    return true;
  }
  *rendered = true;
  return checkFrame(run, r, o, img);
}

inline bool sameImage(Run& run, const Image& a, const Image& b, const std::string& why) {
  if (a == b) return true;
  size_t first = 0, count = 0;
  for (size_t i = 0; i < a.rgbaf.size() && i < b.rgbaf.size(); ++i)
    if (a.rgbaf[i] != b.rgbaf[i] || a.rgba8[i] != b.rgba8[i]) {
      if (!count) first = i;
      ++count;
    }
  char buf[200];
  std::snprintf(buf, sizeof buf, ": %zu values differ, first at pixel %zu channel %zu (%.9g vs %.9g)", count, first / 4,
                first % 4, first < a.rgbaf.size() ? a.rgbaf[first] : 0.0, first < b.rgbaf.size() ? b.rgbaf[first] : 0.0);
  return run.fail(why + buf);
}

// After a successful hostile render: one more render with a setting that must
// not change the image (u8 % 4: the same again, i.e. the reused vertex order;
// skip_invisible toggled; 1 <-> 2 threads; another initial K).
inline bool checkVariant(Run& run, zsweep::Renderer& r, zsweep::RenderOptions o, Input& in, const Image& first) {
  const uint8_t v = in.u8() % 4;
  const char* names[4] = {"the same render again", "skip_invisible toggled", "threads 1 <-> 2", "another initial K"};
  if (v == 1) o.skip_invisible = !o.skip_invisible;
  if (v == 2) o.threads = o.threads == 1 ? 2 : 1;
  if (v == 3) o.initial_k = o.initial_k == 1 ? 1000 : 1;
  if (!checkStatus(run, "setOptions (variant)", r.setOptions(o))) return false;
  Image second;
  bool rendered;
  if (!renderChecked(run, r, o, "render (variant)", &second, &rendered)) return false;
  if (!rendered) return true;
  return sameImage(run, first, second, std::string("image changed with ") + names[v]);
}

inline Run runInput(Target target, const uint8_t* data, size_t size, bool verbose = false) {
  using namespace zsweep;
  Run run;
  run.verbose = verbose;
  Input in(data, size);
  Renderer r;

  RenderOptions opt = decodeOptions(in);
  if (verbose) run.note("options: " + describeOptions(opt));
  {
    const Status s = r.setOptions(opt);
    if (!checkStatus(run, "setOptions", s)) return run;
    const bool expect = opt.width >= 1 && opt.width <= kMaxImage && opt.height >= 1 && opt.height <= kMaxImage &&
                        int(opt.integrator) >= 0 && int(opt.integrator) <= 2 && opt.initial_k >= 1 &&
                        opt.initial_k <= 64 && opt.background[0] >= 0 && opt.background[0] <= 1 &&
                        opt.background[1] >= 0 && opt.background[1] <= 1 && opt.background[2] >= 0 &&
                        opt.background[2] <= 1;
    if (expect && !s.ok()) return (run.fail("setOptions rejected valid options: " + s.message), run);
    if (!s.ok() || opt.width > kMaxImage || opt.height > kMaxImage) {
      // Keep renders small: out-of-range sizes only test the check.
      opt = RenderOptions();
      opt.width = opt.height = 16;
      if (!checkStatus(run, "setOptions (fallback)", r.setOptions(opt))) return run;
    }
  }

  // The base scene: a built-in mesh, a preset TF and a framing camera; all valid.
  const int builtin = in.u8();
  const MeshBuf base = builtinMesh(builtin);
  const Box bb = meshBox(base);
  const int preset = in.u8();
  const Camera base_cam = framedCamera(in, bb);
  if (verbose) run.note("base: built-in mesh " + std::to_string(builtin % 6) + ", TF preset " + std::to_string(preset % 6) + ", camera " + describeCamera(base_cam));
  {
    const Status sm = r.setMesh(base.input());
    const Status st = r.setTransferFunction(presetTF(preset, 0, 1, bb.d));
    const Status sc = r.setCamera(base_cam);
    if (!checkStatus(run, "setMesh (base)", sm) || !checkStatus(run, "setTransferFunction (base)", st) ||
        !checkStatus(run, "setCamera (base)", sc))
      return run;
    if (!sm.ok() || !st.ok() || !sc.ok()) return (run.fail("the base scene was rejected"), run);
  }
  Image before;
  bool have_before;
  if (!renderChecked(run, r, opt, "render (base)", &before, &have_before)) return run;

  // After a rejected call the renderer must render what it rendered before.
  auto unchanged = [&](const char* what) {
    if (!have_before) return true;
    Image again;
    bool rendered;
    if (!renderChecked(run, r, opt, "render (after the rejected call)", &again, &rendered)) return false;
    return !rendered || sameImage(run, before, again, std::string("image changed after a rejected ") + what);
  };

  bool ok = false;
  if (target == Target::Mesh) {
    const MeshBuf m = decodeMesh(in);
    const bool valid = validMesh(m);
    run.note("mesh: " + std::to_string(m.numPoints()) + " points, " + std::to_string(m.types.size()) + " cells, " +
             std::to_string(m.conn.size()) + " ids, null mask " + std::to_string(m.null_mask) +
             (valid ? ", valid" : ", invalid"));
    if (verbose) run.note(describeMesh(m));
    LoadReport rep;
    const Status s = r.setMesh(m.input(), &rep);
    if (!checkStatus(run, "setMesh", s)) return run;
    if (valid && !s.ok() && s.code != StatusCode::OutOfMemory) return (run.fail("setMesh rejected a valid mesh: " + s.message), run);
    if (!valid && s.ok()) return (run.fail("setMesh accepted an invalid mesh"), run);
    if (!valid && s.code != StatusCode::InvalidMesh && s.code != StatusCode::InvalidArgument)
      return (run.fail("setMesh rejected an invalid mesh with code " + std::to_string(int(s.code))), run);
    if (!s.ok()) {
      unchanged("setMesh");
      return run;
    }
    if (rep.points != m.numPoints() || rep.cells != m.types.size())
      return (run.fail("load report counts " + std::to_string(rep.points) + " points, " + std::to_string(rep.cells) + " cells"), run);
    // Frame the new mesh from the base camera's direction (kept if the box overflows).
    const Box mb = meshBox(m);
    Camera cam = base_cam;
    if (mb.finite) {
      for (int k = 0; k < 3; ++k) {
        const double dir = base_cam.eye[k] - base_cam.target[k];
        cam.target[k] = mb.c[k];
        cam.eye[k] = mb.c[k] + dir / bb.d * mb.d;
      }
      cam.height = base_cam.height / bb.d * mb.d;
    }
    // Camera byte: 1 = a camera decoded against the new mesh instead (eye on one of its
    // vertices, inside or on an edge of one of its cells, ...), whatever else = the framing.
    if (in.u8() == 1) cam = decodeCamera(in, m, mb);
    const Status sc = r.setCamera(cam);
    if (verbose) run.note("framing camera: " + describeCamera(cam));
    if (!checkStatus(run, "setCamera (framing)", sc)) return run;
    float smin = m.scalars[0], smax = m.scalars[0];
    for (float v : m.scalars) smin = std::fmin(smin, v), smax = std::fmax(smax, v);
    const Status st = r.setTransferFunction(presetTF(preset, smin, smax, mb.d));
    if (!checkStatus(run, "setTransferFunction (framing)", st)) return run;
    ok = true;
  } else if (target == Target::TransferFunction) {
    const TransferFunction tf = decodeTF(in);
    const int valid = validTF(tf);
    run.note("tf: " + std::to_string(tf.points.size()) + " points, scale " + std::to_string(tf.scale) +
             (valid == 1 ? ", valid" : valid == 0 ? ", invalid" : ", tau * scale overflows"));
    if (verbose) run.note(describeTF(tf));
    const Status s = r.setTransferFunction(tf);
    if (!checkStatus(run, "setTransferFunction", s)) return run;
    if (valid == 1 && !s.ok()) return (run.fail("setTransferFunction rejected a valid TF: " + s.message), run);
    if (valid == 0 && s.ok()) return (run.fail("setTransferFunction accepted an invalid TF"), run);
    if (!s.ok() && s.code != StatusCode::InvalidTransferFunction)
      return (run.fail("setTransferFunction failed with code " + std::to_string(int(s.code))), run);
    if (!s.ok()) {
      unchanged("setTransferFunction");
      return run;
    }
    ok = true;
    // No extinction anywhere: the contract's image is the background, alpha 0.
    bool zero = true;
    for (const TFPoint& p : tf.points) zero = zero && p.tau * tf.scale == 0;
    if (zero) {
      Image img;
      bool rendered;
      if (!renderChecked(run, r, opt, "render (tau = 0)", &img, &rendered)) return run;
      if (rendered)
        for (size_t i = 0; i < img.rgbaf.size(); ++i)
          if (img.rgbaf[i] != (i % 4 == 3 ? 0.0f : float(opt.background[i % 4])))
            return (run.fail("tau = 0 everywhere but pixel " + std::to_string(i / 4) + " channel " +
                             std::to_string(i % 4) + " is " + std::to_string(img.rgbaf[i]) + ", not the background"),
                    run);
    }
  } else {
    const Camera cam = decodeCamera(in, base, bb);
    const int valid = validCamera(cam);
    run.note("camera: " + describeCamera(cam) + (valid == 1 ? ": valid" : valid == 0 ? ": invalid" : ": borderline"));
    const Status s = r.setCamera(cam);
    if (!checkStatus(run, "setCamera", s)) return run;
    if (valid == 1 && !s.ok()) return (run.fail("setCamera rejected a valid camera: " + s.message), run);
    if (valid == 0 && s.ok()) return (run.fail("setCamera accepted an invalid camera"), run);
    if (!s.ok() && s.code != StatusCode::InvalidCamera)
      return (run.fail("setCamera failed with code " + std::to_string(int(s.code))), run);
    if (!s.ok()) {
      unchanged("setCamera");
      return run;
    }
    ok = true;
  }
  if (!ok) return run;
  Image img;
  bool rendered;
  if (!renderChecked(run, r, opt, "render", &img, &rendered)) return run;
  if (rendered) checkVariant(run, r, opt, in, img);
  return run;
}

}  // namespace zsfuzz
