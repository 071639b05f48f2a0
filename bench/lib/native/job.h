// The job file and mesh dump of the benchmark runners (bench/lib/scene-io.mjs
// writes both). Header-only, shared by the two native programs.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "zsweep/zsweep.h"

namespace zsbench {

struct MeshDump {
  std::vector<double> points;
  std::vector<float> scalars;
  std::vector<uint8_t> types;
  std::vector<uint32_t> conn;
  zsweep::MeshInput input() const {
    zsweep::MeshInput m;
    m.points = points.data();
    m.scalars = scalars.data();
    m.num_points = scalars.size();
    m.cell_types = types.data();
    m.num_cells = types.size();
    m.connectivity = conn.data();
    m.connectivity_size = conn.size();
    return m;
  }
};

struct Job {
  std::string mesh, image;
  int width = 0, height = 0;
  zsweep::Integrator integrator = zsweep::Integrator::Exact;
  int threads = 1;
  bool skip = true, reuse = true;
  zsweep::TransferFunction tf;
  std::vector<zsweep::Camera> cameras;
};

inline bool readFile(const std::string& path, std::vector<unsigned char>* out) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  unsigned char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out->insert(out->end(), buf, buf + n);
  std::fclose(f);
  return true;
}

inline bool readMesh(const std::string& path, MeshDump* m, std::string* err) {
  std::vector<unsigned char> d;
  if (!readFile(path, &d)) return *err = "cannot read " + path, false;
  if (d.size() < 24 || std::memcmp(d.data(), "ZSBMESH1", 8) != 0) return *err = path + " is not a ZSBMESH1 dump", false;
  uint32_t h[4];
  std::memcpy(h, d.data() + 8, 16);
  const size_t np = h[0], nc = h[1], ns = h[2], pad = (nc + 3) & ~size_t(3);
  if (d.size() != 24 + 28 * np + pad + 4 * ns) return *err = path + " has the wrong size", false;
  size_t off = 24;
  m->points.resize(3 * np);
  std::memcpy(m->points.data(), d.data() + off, 24 * np);
  off += 24 * np;
  m->scalars.resize(np);
  std::memcpy(m->scalars.data(), d.data() + off, 4 * np);
  off += 4 * np;
  m->types.assign(d.begin() + off, d.begin() + off + nc);
  off += pad;
  m->conn.resize(ns);
  std::memcpy(m->conn.data(), d.data() + off, 4 * ns);
  return true;
}

inline zsweep::Camera cameraFrom(const double v[12]) {
  zsweep::Camera c;
  for (int k = 0; k < 3; ++k) {
    c.eye[k] = v[k];
    c.target[k] = v[3 + k];
    c.up[k] = v[6 + k];
  }
  c.projection = v[9] == 0 ? zsweep::Projection::Orthographic : zsweep::Projection::Perspective;
  c.height = v[10];
  c.fovy = v[11];
  return c;
}

// "key values..." lines (bench/lib/scene-io.mjs nativeJobText).
inline bool readJob(const std::string& path, Job* job, std::string* err) {
  std::ifstream in(path);
  if (!in) return *err = "cannot read " + path, false;
  std::string line;
  auto numbers = [&](std::istringstream& s, double* v, int n) {
    for (int k = 0; k < n; ++k)
      if (!(s >> v[k])) return false;
    return true;
  };
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    if (!(s >> key)) continue;
    if (key == "mesh" || key == "image") {
      std::string rest;
      std::getline(s >> std::ws, rest);
      (key == "mesh" ? job->mesh : job->image) = rest;
    } else if (key == "size") {
      s >> job->width >> job->height;
    } else if (key == "integrator") {
      std::string v;
      s >> v;
      if (v == "exact") job->integrator = zsweep::Integrator::Exact;
      else if (v == "paper") job->integrator = zsweep::Integrator::Paper;
      else if (v == "table") job->integrator = zsweep::Integrator::PreintegratedTable;
      else return *err = "unknown integrator " + v, false;
    } else if (key == "threads") {
      s >> job->threads;
    } else if (key == "skip") {
      int v = 1;
      s >> v;
      job->skip = v != 0;
    } else if (key == "reuse") {
      int v = 1;
      s >> v;
      job->reuse = v != 0;
    } else if (key == "tf_scale") {
      s >> job->tf.scale;
    } else if (key == "tf") {
      int n = 0;
      s >> n;
      for (int i = 0; i < n && std::getline(in, line); ++i) {
        std::istringstream p(line);
        double v[5];
        if (!numbers(p, v, 5)) return *err = "bad transfer-function point", false;
        job->tf.points.push_back({v[0], v[1], v[2], v[3], v[4]});
      }
    } else if (key == "frames") {
      int n = 0;
      s >> n;
      for (int i = 0; i < n && std::getline(in, line); ++i) {
        std::istringstream p(line);
        double v[12];
        if (!numbers(p, v, 12)) return *err = "bad camera line", false;
        job->cameras.push_back(cameraFrom(v));
      }
    } else {
      return *err = "unknown job key " + key, false;
    }
    if (s.fail() && key != "mesh" && key != "image") return *err = "bad value for " + key, false;
  }
  if (job->mesh.empty() || job->width <= 0 || job->height <= 0 || job->cameras.empty())
    return *err = "job needs mesh, size and at least one camera", false;
  return true;
}

inline bool writeFile(const std::string& path, const void* data, size_t bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, bytes, f) == bytes;
  return std::fclose(f) == 0 && ok;
}

}  // namespace zsbench
