// The brute-force reference image of a benchmark job (frame 0 only):
//
//   zsweep_reference_native JOB [--threads N] [--tile N] [--also-untiled]
//
// Renders with zsref::renderTiled (tests/cpp/reference/reference_tiled.h: the
// same image as zsref::Reference::render, bit for bit), writes the float RGBA to
// the job's image path and prints one JSON object on stdout. --also-untiled
// renders with Reference::render as well and reports whether the two images are
// bit-identical (small meshes only: render() bins the whole image at once).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "job.h"
#include "reference/reference.h"
#include "reference/reference_tiled.h"

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "zsweep_reference_native: %s\n", msg.c_str());
  return 1;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return fail("usage: zsweep_reference_native JOB [--threads N] [--tile N] [--also-untiled]");
  zsref::TiledOptions topt;
  bool untiled = false;
  for (int a = 2; a < argc; ++a) {
    std::string s = argv[a];
    if (s == "--threads" && a + 1 < argc) topt.threads = std::atoi(argv[++a]);
    else if (s == "--tile" && a + 1 < argc) topt.tile = std::atoi(argv[++a]);
    else if (s == "--also-untiled") untiled = true;
    else return fail("unknown argument " + s);
  }
  zsbench::Job job;
  zsbench::MeshDump mesh;
  std::string err;
  if (!zsbench::readJob(argv[1], &job, &err)) return fail(err);
  if (!zsbench::readMesh(job.mesh, &mesh, &err)) return fail(err);
  zsweep::RenderOptions opt;
  opt.width = job.width;
  opt.height = job.height;

  auto t0 = std::chrono::steady_clock::now();
  zsref::Image img;
  zsref::TiledStats ts;
  if (!zsref::renderTiled(mesh.input(), job.tf, job.cameras[0], opt, topt, &img, &ts, &err))
    return fail("reference: " + err);
  const double ms = msSince(t0);
  if (!job.image.empty() && !zsbench::writeFile(job.image, img.rgba.data(), img.rgba.size() * sizeof(float)))
    return fail("cannot write " + job.image);

  std::string extra;
  if (untiled) {
    zsref::Reference ref;
    if (!ref.setMesh(mesh.input(), &err)) return fail("reference: " + err);
    t0 = std::chrono::steady_clock::now();
    zsref::Image brute = ref.render(job.tf, job.cameras[0], opt);
    const double bms = msSince(t0);
    size_t differ = 0;
    for (size_t i = 0; i < img.rgba.size(); ++i)
      differ += std::memcmp(&img.rgba[i], &brute.rgba[i], sizeof(float)) != 0;
    char buf[128];
    std::snprintf(buf, sizeof buf, ",\"untiledMs\":%.3f,\"valuesDiffering\":%zu", bms, differ);
    extra = buf;
  }
  std::printf("{\"ms\":%.3f,\"tiles\":%zu,\"cellTilePairs\":%zu,\"maxTileCells\":%zu,\"threads\":%d%s}\n", ms,
              ts.tiles, ts.cell_tile_pairs, ts.max_tile_cells, ts.threads_used, extra.c_str());
  return 0;
}
