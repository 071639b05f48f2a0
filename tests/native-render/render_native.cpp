// Renders one scene with the native build of the core, for the test that the
// WASM build gives the same images (tests/wasm/native-parity.test.ts).
//
//   zsweep_render_native SCENE.bin OUT.rgba [OUT.f32]
//
// SCENE.bin, little-endian, written by tests/wasm/scene-dump.ts:
//   char[8] "ZSSCENE1"
//   u32 num_points, num_cells, connectivity_size, num_tf_points
//   f64 points[3 num_points]; f32 scalars[num_points]; u8 cell_types[num_cells];
//   u32 connectivity[connectivity_size]; f64 tf[5 num_tf_points]; f64 tf_scale;
//   f64 camera[12] (eye, target, up, projection 0/1, height, fovy: the ABI's layout);
//   i32 width, height, integrator (0 exact, 1 paper); f64 background[3];
//   i32 initial_k, reuse_order, threads, skip_invisible
// OUT.rgba receives width*height*4 bytes (row 0 at the top), OUT.f32 the float
// RGBA. Errors: one line on stderr and exit status 1.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "zsweep/zsweep.h"

namespace {

struct Reader {
  std::vector<unsigned char> data;
  size_t pos = 0;
  bool ok = true;
  template <typename T>
  void read(T* out, size_t n) {
    const size_t bytes = sizeof(T) * n;
    if (!ok || pos + bytes > data.size()) {
      ok = false;
      return;
    }
    std::memcpy(out, data.data() + pos, bytes);
    pos += bytes;
  }
  template <typename T>
  T one() {
    T v{};
    read(&v, 1);
    return v;
  }
};

int fail(const std::string& msg) {
  std::fprintf(stderr, "zsweep_render_native: %s\n", msg.c_str());
  return 1;
}

bool writeFile(const char* path, const void* data, size_t bytes) {
  FILE* f = std::fopen(path, "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, bytes, f) == bytes;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) return fail("usage: zsweep_render_native SCENE.bin OUT.rgba [OUT.f32]");
  Reader in;
  {
    FILE* f = std::fopen(argv[1], "rb");
    if (!f) return fail(std::string("cannot open ") + argv[1]);
    unsigned char buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) in.data.insert(in.data.end(), buf, buf + n);
    std::fclose(f);
  }
  char magic[8];
  in.read(magic, 8);
  if (!in.ok || std::memcmp(magic, "ZSSCENE1", 8) != 0) return fail("not a ZSSCENE1 file");
  const uint32_t np = in.one<uint32_t>(), nc = in.one<uint32_t>(), ns = in.one<uint32_t>(),
                 nt = in.one<uint32_t>();
  std::vector<double> points(size_t(np) * 3);
  std::vector<float> scalars(np);
  std::vector<uint8_t> types(nc);
  std::vector<uint32_t> conn(ns);
  std::vector<double> tf(size_t(nt) * 5);
  in.read(points.data(), points.size());
  in.read(scalars.data(), scalars.size());
  in.read(types.data(), types.size());
  in.read(conn.data(), conn.size());
  in.read(tf.data(), tf.size());
  const double tf_scale = in.one<double>();
  double cam[12];
  in.read(cam, 12);
  const int32_t width = in.one<int32_t>(), height = in.one<int32_t>(), integrator = in.one<int32_t>();
  double bg[3];
  in.read(bg, 3);
  const int32_t initial_k = in.one<int32_t>(), reuse_order = in.one<int32_t>();
  const int32_t threads = in.one<int32_t>(), skip_invisible = in.one<int32_t>();
  if (!in.ok || in.pos != in.data.size()) return fail("scene file is truncated or has trailing bytes");

  zsweep::Renderer r;
  zsweep::MeshInput mesh;
  mesh.points = points.data();
  mesh.scalars = scalars.data();
  mesh.num_points = np;
  mesh.cell_types = types.data();
  mesh.num_cells = nc;
  mesh.connectivity = conn.data();
  mesh.connectivity_size = ns;
  zsweep::Status s = r.setMesh(mesh);
  if (!s.ok()) return fail("setMesh: " + s.message);

  zsweep::TransferFunction t;
  for (uint32_t i = 0; i < nt; ++i) {
    const double* p = &tf[size_t(i) * 5];
    t.points.push_back({p[0], p[1], p[2], p[3], p[4]});
  }
  t.scale = tf_scale;
  s = r.setTransferFunction(t);
  if (!s.ok()) return fail("setTransferFunction: " + s.message);

  zsweep::Camera c;
  for (int i = 0; i < 3; ++i) {
    c.eye[i] = cam[i];
    c.target[i] = cam[3 + i];
    c.up[i] = cam[6 + i];
  }
  c.projection = cam[9] == 0 ? zsweep::Projection::Orthographic : zsweep::Projection::Perspective;
  c.height = cam[10];
  c.fovy = cam[11];
  s = r.setCamera(c);
  if (!s.ok()) return fail("setCamera: " + s.message);

  zsweep::RenderOptions o;
  o.width = width;
  o.height = height;
  o.integrator = integrator == 0 ? zsweep::Integrator::Exact : zsweep::Integrator::Paper;
  for (int i = 0; i < 3; ++i) o.background[i] = bg[i];
  o.initial_k = initial_k;
  o.reuse_order = reuse_order != 0;
  o.threads = threads;
  o.skip_invisible = skip_invisible != 0;
  s = r.setOptions(o);
  if (!s.ok()) return fail("setOptions: " + s.message);
  s = r.render();
  if (!s.ok()) return fail("render: " + s.message);

  const size_t px = size_t(r.width()) * size_t(r.height());
  if (!writeFile(argv[2], r.rgba8(), px * 4)) return fail(std::string("cannot write ") + argv[2]);
  if (argc == 4 && !writeFile(argv[3], r.rgbaFloat(), px * 4 * sizeof(float)))
    return fail(std::string("cannot write ") + argv[3]);
  return 0;
}
