// Renders one benchmark scene natively and reports timings and memory as JSON.
//
//   zsweep_bench_native MESH.bin PARAMS.txt OUT.json [LAST.rgba]   (also writes LAST.rgba.f32)
//
// MESH.bin (little-endian, written by bench/speed/lib/scene.mjs):
//   char[8] "ZSMESH01"; u32 num_points, num_cells, connectivity_size;
//   f64 points[3 num_points]; f32 scalars[num_points]; u8 cell_types[num_cells];
//   u32 connectivity[connectivity_size]
// PARAMS.txt: whitespace-separated keywords and numbers:
//   size W H | threads N | integrator exact|paper | background R G B |
//   tf N (then N x: s r g b tau) | tfscale X | fullsort 0|1 |
//   frames N (then N x: ex ey ez tx ty tz ux uy uz P V; P 1 = perspective
//   with fovy V degrees, 0 = orthographic with height V)
// Frame 1 includes setMesh, setTransferFunction and setCamera (the one-off
// work), as VTK's first frame includes its mappers' one-off work. With
// "fullsort 1" one more render of the last view with reuse_order off times a
// sort from scratch against the re-sort after the last turn.
// Memory: VmHWM after resetting it (/proc/self/clear_refs) once the mesh file
// is read, i.e. the render-phase peak of the process including its mesh
// arrays, as vtk-anchor's peak_rss_render_mb.
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "zsweep/zsweep.h"

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

int fail(const std::string& msg) {
  std::fprintf(stderr, "zsweep_bench_native: %s\n", msg.c_str());
  return 1;
}

long procStatusKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::stol(line.substr(n + 1));
  return -1;
}

bool resetHwm() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return bool(f);
}

struct Frame {
  zsweep::Camera camera;
};

std::string statsJson(const zsweep::RenderStats& s, double wall_ms) {
  std::ostringstream o;
  o.precision(10);
  o << "{\"wallMs\":" << wall_ms << ",\"renderMs\":" << s.render_ms << ",\"sortMs\":" << s.sort_ms
    << ",\"orderReused\":" << (s.order_reused ? "true" : "false") << ",\"collectMs\":" << s.collect_ms
    << ",\"binMs\":" << s.bin_ms << ",\"tilesMs\":" << s.tiles_ms << ",\"facesProjected\":" << s.faces_projected
    << ",\"intersections\":" << s.intersections << ",\"maxListLength\":" << s.max_list_length
    << ",\"compositingPasses\":" << s.compositing_passes << ",\"cellsKept\":" << s.cells_kept
    << ",\"cellsTotal\":" << s.cells_total << ",\"cellsSkippedInvisible\":" << s.cells_skipped_invisible
    << ",\"cellsSkippedOffscreen\":" << s.cells_skipped_offscreen
    << ",\"facesSkippedInvisible\":" << s.faces_skipped_invisible << ",\"threadsUsed\":" << s.threads_used
    << ",\"peakMemoryBytes\":" << s.peak_memory_bytes << "}";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) return fail("usage: zsweep_bench_native MESH.bin PARAMS.txt OUT.json [LAST.rgba]");
  // Mesh
  std::ifstream mf(argv[1], std::ios::binary);
  if (!mf) return fail(std::string("cannot open ") + argv[1]);
  char magic[8];
  uint32_t hdr[3];
  mf.read(magic, 8);
  mf.read(reinterpret_cast<char*>(hdr), sizeof hdr);
  if (!mf || std::memcmp(magic, "ZSMESH01", 8) != 0) return fail("not a ZSMESH01 file");
  std::vector<double> points(size_t(hdr[0]) * 3);
  std::vector<float> scalars(hdr[0]);
  std::vector<uint8_t> types(hdr[1]);
  std::vector<uint32_t> conn(hdr[2]);
  mf.read(reinterpret_cast<char*>(points.data()), std::streamsize(points.size() * sizeof(double)));
  mf.read(reinterpret_cast<char*>(scalars.data()), std::streamsize(scalars.size() * sizeof(float)));
  mf.read(reinterpret_cast<char*>(types.data()), std::streamsize(types.size()));
  mf.read(reinterpret_cast<char*>(conn.data()), std::streamsize(conn.size() * sizeof(uint32_t)));
  if (!mf) return fail("mesh file is truncated");

  // Parameters
  std::ifstream pf(argv[2]);
  if (!pf) return fail(std::string("cannot open ") + argv[2]);
  zsweep::RenderOptions opt;
  zsweep::TransferFunction tf;
  std::vector<Frame> frames;
  bool fullsort = false;
  for (std::string key; pf >> key;) {
    if (key == "size") {
      pf >> opt.width >> opt.height;
    } else if (key == "threads") {
      pf >> opt.threads;
    } else if (key == "integrator") {
      std::string v;
      pf >> v;
      if (v == "exact") opt.integrator = zsweep::Integrator::Exact;
      else if (v == "paper") opt.integrator = zsweep::Integrator::Paper;
      else return fail("unknown integrator " + v);
    } else if (key == "background") {
      pf >> opt.background[0] >> opt.background[1] >> opt.background[2];
    } else if (key == "tf") {
      size_t n = 0;
      pf >> n;
      tf.points.resize(n);
      for (auto& p : tf.points) pf >> p.s >> p.r >> p.g >> p.b >> p.tau;
    } else if (key == "tfscale") {
      pf >> tf.scale;
    } else if (key == "fullsort") {
      pf >> fullsort;
    } else if (key == "frames") {
      size_t n = 0;
      pf >> n;
      frames.resize(n);
      for (Frame& f : frames) {
        zsweep::Camera& c = f.camera;
        int persp = 1;
        double v = 0;
        pf >> c.eye[0] >> c.eye[1] >> c.eye[2] >> c.target[0] >> c.target[1] >> c.target[2] >> c.up[0] >> c.up[1] >>
            c.up[2] >> persp >> v;
        c.projection = persp ? zsweep::Projection::Perspective : zsweep::Projection::Orthographic;
        (persp ? c.fovy : c.height) = v;
      }
    } else {
      return fail("unknown parameter " + key);
    }
    if (!pf) return fail("bad value after " + key);
  }
  if (frames.empty()) return fail("no frames");

  const long rss_before = procStatusKb("VmRSS:");
  const bool hwm_reset = resetHwm();
  zsweep::Renderer r;
  zsweep::MeshInput in;
  in.points = points.data();
  in.scalars = scalars.data();
  in.num_points = hdr[0];
  in.cell_types = types.data();
  in.num_cells = hdr[1];
  in.connectivity = conn.data();
  in.connectivity_size = hdr[2];

  std::vector<std::string> frame_json;
  zsweep::LoadReport report;
  double set_mesh_ms = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto t0 = Clock::now();
    zsweep::Status s;
    if (i == 0) {
      s = r.setMesh(in, &report);
      set_mesh_ms = msSince(t0);
      if (!s.ok()) return fail("setMesh: " + s.message);
      if (!(s = r.setTransferFunction(tf)).ok()) return fail("setTransferFunction: " + s.message);
      if (!(s = r.setOptions(opt)).ok()) return fail("setOptions: " + s.message);
    }
    if (!(s = r.setCamera(frames[i].camera)).ok()) return fail("setCamera: " + s.message);
    if (!(s = r.render()).ok()) return fail("render: " + s.message);
    frame_json.push_back(statsJson(r.stats(), msSince(t0)));
  }
  if (argc == 5) {
    std::ofstream of(argv[4], std::ios::binary);
    of.write(reinterpret_cast<const char*>(r.rgba8()), std::streamsize(size_t(r.width()) * r.height() * 4));
    if (!of) return fail(std::string("cannot write ") + argv[4]);
    // The float image beside it: a stricter check that a change to the core is exact.
    std::ofstream ff(std::string(argv[4]) + ".f32", std::ios::binary);
    ff.write(reinterpret_cast<const char*>(r.rgbaFloat()), std::streamsize(size_t(r.width()) * r.height() * 4 * sizeof(float)));
    if (!ff) return fail(std::string("cannot write ") + argv[4] + ".f32");
  }
  std::string full_json = "null";
  if (fullsort) {
    zsweep::RenderOptions o2 = opt;
    o2.reuse_order = false;
    zsweep::Status s = r.setOptions(o2);
    if (!s.ok()) return fail("setOptions: " + s.message);
    const auto t0 = Clock::now();
    if (!(s = r.render()).ok()) return fail("render: " + s.message);
    full_json = statsJson(r.stats(), msSince(t0));
  }
  const long hwm = procStatusKb("VmHWM:");
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);

  std::ofstream out(argv[3]);
  out.precision(10);
  out << "{\"setMeshMs\":" << set_mesh_ms << ",\"preprocessMs\":" << report.preprocess_ms
      << ",\"cells\":" << report.cells << ",\"points\":" << report.points << ",\"triangles\":" << report.triangles
      << ",\"rssBeforeKb\":" << rss_before << ",\"renderPhasePeakKb\":" << (hwm_reset ? hwm : -1)
      << ",\"maxRssKb\":" << ru.ru_maxrss << ",\"frames\":[";
  for (size_t i = 0; i < frame_json.size(); ++i) out << (i ? "," : "") << frame_json[i];
  out << "],\"fullSort\":" << full_json << "}\n";
  if (!out) return fail(std::string("cannot write ") + argv[3]);
  return 0;
}
