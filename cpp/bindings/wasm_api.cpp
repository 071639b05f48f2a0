// The C ABI of the WebAssembly module (cpp/bindings/ holds all Emscripten code).
//
// Plain extern "C" exports (no embind), so the module runs under a
// Content-Security-Policy without 'unsafe-eval'. The boundary is coarse: the
// JS side (web/core/renderer.ts) malloc's whole arrays, fills them, calls one
// function, and frees them; nothing crosses per cell or per pixel.
//
// Every call that may fail returns a StatusCode (0 = Ok) and records the code
// and message on the handle (zs_last_error_code / zs_last_error_message).
// The core and this file are compiled with -fwasm-exceptions so that a failed
// memory growth (operator new throwing std::bad_alloc inside the core's
// std::vectors) comes back here as OutOfMemory instead of aborting the module.
// No exception crosses into JS.

#include <emscripten/emscripten.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "zsweep/zsweep.h"

namespace {

using zsweep::Status;
using zsweep::StatusCode;

// Bump when the layout of an exported array (stats, load report, camera) or a
// function's parameters change. 3: zs_set_options takes a memory budget.
constexpr uint32_t kAbiVersion = 3;

// zs_get_stats writes these f64 values, in this order:
//  0 preprocess_ms   1 render_ms        2 sort_ms        3 order_reused (0/1)
//  4 faces_projected 5 intersections    6 max_list_length
//  7 threshold_doublings                8 final_k        9 compositing_passes
// 10 cells_kept     11 cells_total  12..15 insertion_depth_histogram[0..3]
// 16 peak_memory_bytes
// 17 cells_skipped_invisible  18 cells_skipped_offscreen  19 faces_skipped_invisible
// 20 threads_used  21 collect_ms  22 bin_ms  23 tiles_ms
constexpr uint32_t kStatsFields = 24;

// zs_get_load_report (and zs_set_mesh's report_out) write, in this order:
//  0 points  1 cells  2 tetra  3 pyramids  4 wedges  5 hexahedra
//  6 inverted_cells_reordered  7 zero_volume_cells  8 collapsed_triangles_dropped
//  9 triangles  10 boundary_triangles  11 boundary_vertices  12 cells_kept
// 13 preprocess_ms
constexpr uint32_t kLoadReportFields = 14;

// zs_set_camera reads these f64 values, in this order:
//  0..2 eye  3..5 target  6..8 up  9 projection (0 orthographic, 1 perspective)
// 10 height (orthographic)  11 fovy in degrees (perspective)
constexpr uint32_t kCameraFields = 12;

struct Handle {
  zsweep::Renderer renderer;
  zsweep::LoadReport report;
  StatusCode last_code = StatusCode::Ok;
  std::string last_message;
};

int32_t record(Handle* h, const Status& s) {
  h->last_code = s.code;
  h->last_message = s.message;
  return static_cast<int32_t>(s.code);
}

int32_t fail(Handle* h, StatusCode code, const char* message) {
  return record(h, Status::error(code, message));
}

// Runs a core call, turning any escaping exception into a Status: bad_alloc
// (failed memory growth) and length_error (a vector larger than the 32-bit
// address space) into OutOfMemory, anything else into Internal.
template <typename F>
int32_t guarded(Handle* h, F&& f) {
  try {
    return record(h, f());
  } catch (const std::bad_alloc&) {
    // Recording the message may itself allocate; the code alone must survive.
    h->last_code = StatusCode::OutOfMemory;
    try {
      h->last_message = "out of memory (WebAssembly memory could not grow)";
    } catch (...) {
      h->last_message.clear();
    }
    return static_cast<int32_t>(StatusCode::OutOfMemory);
  } catch (const std::length_error&) {
    // A std::vector asked for more than a 32-bit address space holds.
    h->last_code = StatusCode::OutOfMemory;
    try {
      h->last_message = "out of memory (a buffer this large does not fit in 32-bit WebAssembly memory)";
    } catch (...) {
      h->last_message.clear();
    }
    return static_cast<int32_t>(StatusCode::OutOfMemory);
  } catch (const std::exception& e) {
    h->last_code = StatusCode::Internal;
    try {
      h->last_message = std::string("internal error: ") + e.what();
    } catch (...) {
      h->last_message.clear();
    }
    return static_cast<int32_t>(StatusCode::Internal);
  } catch (...) {
    h->last_code = StatusCode::Internal;
    h->last_message.clear();
    return static_cast<int32_t>(StatusCode::Internal);
  }
}

void writeReport(const zsweep::LoadReport& r, double* out) {
  const double v[kLoadReportFields] = {
      double(r.points),
      double(r.cells),
      double(r.tetra),
      double(r.pyramids),
      double(r.wedges),
      double(r.hexahedra),
      double(r.inverted_cells_reordered),
      double(r.zero_volume_cells),
      double(r.collapsed_triangles_dropped),
      double(r.triangles),
      double(r.boundary_triangles),
      double(r.boundary_vertices),
      double(r.cells_kept),
      r.preprocess_ms,
  };
  for (uint32_t i = 0; i < kLoadReportFields; ++i) out[i] = v[i];
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE uint32_t zs_abi_version() { return kAbiVersion; }
EMSCRIPTEN_KEEPALIVE uint32_t zs_stats_fields() { return kStatsFields; }
EMSCRIPTEN_KEEPALIVE uint32_t zs_load_report_fields() { return kLoadReportFields; }
EMSCRIPTEN_KEEPALIVE uint32_t zs_camera_fields() { return kCameraFields; }

// Most threads a render uses: 1 in the single-thread module; in the pthread
// module the calling thread plus the Workers started with it (a Worker started
// later would need the event loop that render() blocks).
EMSCRIPTEN_KEEPALIVE int32_t zs_max_threads() {
#if defined(__EMSCRIPTEN_PTHREADS__) && defined(ZSWEEP_WASM_POOL_SIZE)
  return ZSWEEP_WASM_POOL_SIZE + 1;
#else
  return 1;
#endif
}

// A new renderer, or null when memory is exhausted.
EMSCRIPTEN_KEEPALIVE Handle* zs_create() {
  try {
    return new Handle();
  } catch (...) {
    return nullptr;
  }
}

EMSCRIPTEN_KEEPALIVE void zs_destroy(Handle* h) { delete h; }

EMSCRIPTEN_KEEPALIVE int32_t zs_last_error_code(const Handle* h) {
  return h ? static_cast<int32_t>(h->last_code) : static_cast<int32_t>(StatusCode::InvalidArgument);
}

// NUL-terminated UTF-8, valid until the next call on this handle.
EMSCRIPTEN_KEEPALIVE const char* zs_last_error_message(const Handle* h) {
  return h ? h->last_message.c_str() : "null renderer handle";
}

// The arrays belong to the caller and may be freed as soon as this returns
// (the core copies what it keeps). report_out, if not null, receives
// kLoadReportFields values on success.
EMSCRIPTEN_KEEPALIVE int32_t zs_set_mesh(Handle* h, const double* points, const float* scalars,
                                         uint32_t num_points, const uint8_t* cell_types,
                                         uint32_t num_cells, const uint32_t* connectivity,
                                         uint32_t connectivity_size, double* report_out) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if ((num_points && (!points || !scalars)) || (num_cells && !cell_types) ||
      (connectivity_size && !connectivity))
    return fail(h, StatusCode::InvalidArgument, "mesh array pointer is null");
  return guarded(h, [&] {
    zsweep::MeshInput in;
    in.points = points;
    in.scalars = scalars;
    in.num_points = num_points;
    in.cell_types = cell_types;
    in.num_cells = num_cells;
    in.connectivity = connectivity;
    in.connectivity_size = connectivity_size;
    zsweep::LoadReport report;
    Status s = h->renderer.setMesh(in, &report);
    if (s.ok()) {
      h->report = report;
      if (report_out) writeReport(report, report_out);
    }
    return s;
  });
}

EMSCRIPTEN_KEEPALIVE void zs_get_load_report(const Handle* h, double* out) {
  if (h && out) writeReport(h->report, out);
}

// points: n * 5 values (s, r, g, b, tau), sorted by s.
EMSCRIPTEN_KEEPALIVE int32_t zs_set_transfer_function(Handle* h, const double* points, uint32_t n,
                                                      double scale) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if (n && !points) return fail(h, StatusCode::InvalidArgument, "transfer function pointer is null");
  return guarded(h, [&] {
    zsweep::TransferFunction tf;
    tf.points.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      const double* p = points + size_t(i) * 5;
      tf.points[i] = {p[0], p[1], p[2], p[3], p[4]};
    }
    tf.scale = scale;
    return h->renderer.setTransferFunction(tf);
  });
}

// values: kCameraFields f64 values, layout above.
EMSCRIPTEN_KEEPALIVE int32_t zs_set_camera(Handle* h, const double* values) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if (!values) return fail(h, StatusCode::InvalidArgument, "camera pointer is null");
  const double proj = values[9];
  if (proj != 0.0 && proj != 1.0)
    return fail(h, StatusCode::InvalidCamera, "camera projection must be 0 or 1");
  return guarded(h, [&] {
    zsweep::Camera c;
    for (int i = 0; i < 3; ++i) {
      c.eye[i] = values[i];
      c.target[i] = values[3 + i];
      c.up[i] = values[6 + i];
    }
    c.projection = proj == 0.0 ? zsweep::Projection::Orthographic : zsweep::Projection::Perspective;
    c.height = values[10];
    c.fovy = values[11];
    return h->renderer.setCamera(c);
  });
}

EMSCRIPTEN_KEEPALIVE int32_t zs_set_options(Handle* h, int32_t width, int32_t height,
                                            int32_t integrator, double bg_r, double bg_g,
                                            double bg_b, int32_t initial_k, int32_t reuse_order,
                                            int32_t threads, int32_t skip_invisible,
                                            double memory_budget_bytes) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if (integrator != 0 && integrator != 1 && integrator != 2)
    return fail(h, StatusCode::InvalidArgument, "integrator must be 0 (exact), 1 (paper) or 2 (table)");
  return guarded(h, [&] {
    zsweep::RenderOptions o;
    o.width = width;
    o.height = height;
    o.integrator = static_cast<zsweep::Integrator>(integrator);
    o.background[0] = bg_r;
    o.background[1] = bg_g;
    o.background[2] = bg_b;
    o.initial_k = initial_k;
    o.reuse_order = reuse_order != 0;
    // Without pthreads the core renders on the calling thread whatever this says.
    o.threads = threads < 1 ? threads : std::min(threads, zs_max_threads());
    o.skip_invisible = skip_invisible != 0;
    o.memory_budget_bytes = memory_budget_bytes;
    return h->renderer.setOptions(o);
  });
}

EMSCRIPTEN_KEEPALIVE int32_t zs_render(Handle* h) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  return guarded(h, [&] { return h->renderer.render(); });
}

// Framebuffers of the last render (row 0 at the top); valid until the next
// render or setOptions on this handle. Null before the first render.
EMSCRIPTEN_KEEPALIVE const uint8_t* zs_rgba8(const Handle* h) { return h ? h->renderer.rgba8() : nullptr; }
EMSCRIPTEN_KEEPALIVE const float* zs_rgba_float(const Handle* h) {
  return h ? h->renderer.rgbaFloat() : nullptr;
}
EMSCRIPTEN_KEEPALIVE int32_t zs_width(const Handle* h) { return h ? h->renderer.width() : 0; }
EMSCRIPTEN_KEEPALIVE int32_t zs_height(const Handle* h) { return h ? h->renderer.height() : 0; }

// out: kStatsFields f64 values, layout above.
EMSCRIPTEN_KEEPALIVE void zs_get_stats(const Handle* h, double* out) {
  if (!h || !out) return;
  const zsweep::RenderStats& s = h->renderer.stats();
  const double v[kStatsFields] = {
      s.preprocess_ms,
      s.render_ms,
      s.sort_ms,
      s.order_reused ? 1.0 : 0.0,
      double(s.faces_projected),
      double(s.intersections),
      double(s.max_list_length),
      double(s.threshold_doublings),
      double(s.final_k),
      double(s.compositing_passes),
      double(s.cells_kept),
      double(s.cells_total),
      double(s.insertion_depth_histogram[0]),
      double(s.insertion_depth_histogram[1]),
      double(s.insertion_depth_histogram[2]),
      double(s.insertion_depth_histogram[3]),
      double(s.peak_memory_bytes),
      double(s.cells_skipped_invisible),
      double(s.cells_skipped_offscreen),
      double(s.faces_skipped_invisible),
      double(s.threads_used),
      s.collect_ms,
      s.bin_ms,
      s.tiles_ms,
  };
  for (uint32_t i = 0; i < kStatsFields; ++i) out[i] = v[i];
}

}  // extern "C"
