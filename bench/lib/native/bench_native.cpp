// Times the native core on one benchmark job (bench/lib/runners.mjs, kind
// "native"):
//
//   zsweep_bench_native JOB
//
// setMesh once (preprocessing), then one render per camera of the job (frame 0
// is the first frame, later frames reuse the previous vertex order). Writes the
// float RGBA of frame 0 to the job's image path if it has one, and prints one
// JSON object on stdout. Errors: one line on stderr, exit status 1.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "job.h"
#include "zsweep/zsweep.h"

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "zsweep_bench_native: %s\n", msg.c_str());
  return 1;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return fail("usage: zsweep_bench_native JOB");
  zsbench::Job job;
  zsbench::MeshDump mesh;
  std::string err;
  if (!zsbench::readJob(argv[1], &job, &err)) return fail(err);
  if (!zsbench::readMesh(job.mesh, &mesh, &err)) return fail(err);

  zsweep::Renderer r;
  zsweep::LoadReport report;
  auto t0 = std::chrono::steady_clock::now();
  zsweep::Status s = r.setMesh(mesh.input(), &report);
  const double set_mesh_ms = msSince(t0);
  if (!s.ok()) return fail("setMesh: " + s.message);
  mesh = zsbench::MeshDump();  // the core keeps its own copy; RSS below is the core's

  s = r.setTransferFunction(job.tf);
  if (!s.ok()) return fail("setTransferFunction: " + s.message);
  zsweep::RenderOptions o;
  o.width = job.width;
  o.height = job.height;
  o.integrator = job.integrator;
  o.threads = job.threads;
  o.skip_invisible = job.skip;
  o.reuse_order = job.reuse;
  s = r.setOptions(o);
  if (!s.ok()) return fail("setOptions: " + s.message);

  std::string frames;
  for (size_t f = 0; f < job.cameras.size(); ++f) {
    s = r.setCamera(job.cameras[f]);
    if (!s.ok()) return fail("setCamera: " + s.message);
    t0 = std::chrono::steady_clock::now();
    s = r.render();
    const double wall = msSince(t0);
    if (!s.ok()) return fail("render: " + s.message);
    const zsweep::RenderStats& st = r.stats();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s{\"wallMs\":%.4f,\"renderMs\":%.4f,\"sortMs\":%.4f,\"orderReused\":%s,"
                  "\"peakMemoryBytes\":%llu,\"threadsUsed\":%u,\"cellsSkippedInvisible\":%llu,"
                  "\"cellsSkippedOffscreen\":%llu,\"intersections\":%llu,\"finalK\":%u}",
                  f ? "," : "", wall, st.render_ms, st.sort_ms, st.order_reused ? "true" : "false",
                  static_cast<unsigned long long>(st.peak_memory_bytes), st.threads_used,
                  static_cast<unsigned long long>(st.cells_skipped_invisible),
                  static_cast<unsigned long long>(st.cells_skipped_offscreen),
                  static_cast<unsigned long long>(st.intersections), st.final_k);
    frames += buf;
    if (f == 0 && !job.image.empty()) {
      const size_t n = size_t(r.width()) * size_t(r.height()) * 4;
      if (!zsbench::writeFile(job.image, r.rgbaFloat(), n * sizeof(float)))
        return fail("cannot write " + job.image);
    }
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  std::printf(
      "{\"setMeshMs\":%.4f,\"preprocessMs\":%.4f,\"cellsKept\":%zu,\"triangles\":%zu,"
      "\"maxRssBytes\":%lld,\"frames\":[%s]}\n",
      set_mesh_ms, report.preprocess_ms, report.cells_kept, report.triangles,
      static_cast<long long>(ru.ru_maxrss) * 1024, frames.c_str());
  return 0;
}
