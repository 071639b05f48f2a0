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
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <new>
#include <stdexcept>
#include <string>

#include "integrate/integrate.h"
#include "zsweep/limits.h"
#include "zsweep/zsweep.h"

namespace {

using zsweep::Status;
using zsweep::StatusCode;

// Bump when a function's parameters change. The f64 arrays (stats, load
// report, camera) are checked by name instead: zs_layout_json lists their
// fields in order, and web/core/abi.ts must list the same (renderer.ts refuses
// a module whose layout differs). 4: layouts by name, zs_layout_json.
constexpr uint32_t kAbiVersion = 4;

// The one table of each f64 array: X(name as JS reads it, value). zs_get_stats
// writes these from `s` (RenderStats) in this order.
#define ZS_STATS_FIELDS(X)                                    \
  X(preprocessMs, s.preprocess_ms)                            \
  X(renderMs, s.render_ms)                                    \
  X(sortMs, s.sort_ms)                                        \
  X(orderReused, s.order_reused ? 1.0 : 0.0)                  \
  X(facesProjected, double(s.faces_projected))                \
  X(intersections, double(s.intersections))                   \
  X(maxListLength, double(s.max_list_length))                 \
  X(thresholdDoublings, double(s.threshold_doublings))        \
  X(finalK, double(s.final_k))                                \
  X(compositingPasses, double(s.compositing_passes))          \
  X(cellsKept, double(s.cells_kept))                          \
  X(cellsTotal, double(s.cells_total))                        \
  X(insertionDepth0, double(s.insertion_depth_histogram[0]))  \
  X(insertionDepth1, double(s.insertion_depth_histogram[1]))  \
  X(insertionDepth2, double(s.insertion_depth_histogram[2]))  \
  X(insertionDepth3, double(s.insertion_depth_histogram[3]))  \
  X(peakMemoryBytes, double(s.peak_memory_bytes))             \
  X(cellsSkippedInvisible, double(s.cells_skipped_invisible)) \
  X(cellsSkippedOffscreen, double(s.cells_skipped_offscreen)) \
  X(facesSkippedInvisible, double(s.faces_skipped_invisible)) \
  X(threadsUsed, double(s.threads_used))                      \
  X(collectMs, s.collect_ms)                                  \
  X(binMs, s.bin_ms)                                          \
  X(tilesMs, s.tiles_ms)

// zs_get_load_report (and zs_set_mesh's report_out) write these from `r` (LoadReport).
#define ZS_LOAD_REPORT_FIELDS(X)                                      \
  X(points, double(r.points))                                         \
  X(cells, double(r.cells))                                           \
  X(tetra, double(r.tetra))                                           \
  X(pyramids, double(r.pyramids))                                     \
  X(wedges, double(r.wedges))                                         \
  X(hexahedra, double(r.hexahedra))                                   \
  X(invertedCellsReordered, double(r.inverted_cells_reordered))       \
  X(zeroVolumeCells, double(r.zero_volume_cells))                     \
  X(collapsedTrianglesDropped, double(r.collapsed_triangles_dropped)) \
  X(triangles, double(r.triangles))                                   \
  X(boundaryTriangles, double(r.boundary_triangles))                  \
  X(boundaryVertices, double(r.boundary_vertices))                    \
  X(cellsKept, double(r.cells_kept))                                  \
  X(preprocessMs, r.preprocess_ms)                                    \
  X(cellsVolume, r.cells_volume)                                      \
  X(enclosedVolume, r.enclosed_volume)

// zs_set_camera reads these into `c` (Camera); projection: 0 orthographic, 1 perspective.
#define ZS_CAMERA_FIELDS(X) \
  X(eyeX, c.eye[0])         \
  X(eyeY, c.eye[1])         \
  X(eyeZ, c.eye[2])         \
  X(targetX, c.target[0])   \
  X(targetY, c.target[1])   \
  X(targetZ, c.target[2])   \
  X(upX, c.up[0])           \
  X(upY, c.up[1])           \
  X(upZ, c.up[2])           \
  X(projection, proj)       \
  X(height, c.height)       \
  X(fovy, c.fovy)

// The RenderOptions defaults the JS side starts from, from `o` (RenderOptions{}).
#define ZS_OPTION_DEFAULTS(X)        \
  X(width, o.width)                  \
  X(height, o.height)                \
  X(integrator, int(o.integrator))   \
  X(backgroundR, o.background[0])    \
  X(backgroundG, o.background[1])    \
  X(backgroundB, o.background[2])    \
  X(initialK, o.initial_k)           \
  X(reuseOrder, o.reuse_order)       \
  X(threads, o.threads)              \
  X(skipInvisible, o.skip_invisible) \
  X(memoryBudgetBytes, o.memory_budget_bytes)

#define ZS_COUNT(name, value) +1
constexpr uint32_t kStatsFields = 0 ZS_STATS_FIELDS(ZS_COUNT);
constexpr uint32_t kLoadReportFields = 0 ZS_LOAD_REPORT_FIELDS(ZS_COUNT);
constexpr uint32_t kCameraFields = 0 ZS_CAMERA_FIELDS(ZS_COUNT);
#undef ZS_COUNT

// {"abiVersion":N,"stats":[names],"loadReport":[names],"camera":[names],
//  "limits":{name:value},"defaults":{name:value}}: what JS checks itself against.
std::string layoutJson() {
  std::string j = "{\"abiVersion\":" + std::to_string(kAbiVersion);
  const auto list = [&j](const char* key, std::initializer_list<const char*> names) {
    j += std::string(",\"") + key + "\":[";
    bool first = true;
    for (const char* n : names) {
      j += std::string(first ? "\"" : ",\"") + n + "\"";
      first = false;
    }
    j += "]";
  };
#define ZS_NAME(name, value) #name,
  list("stats", {ZS_STATS_FIELDS(ZS_NAME)});
  list("loadReport", {ZS_LOAD_REPORT_FIELDS(ZS_NAME)});
  list("camera", {ZS_CAMERA_FIELDS(ZS_NAME)});
#undef ZS_NAME
  const auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::string sep = "";
  j += ",\"limits\":{";
#define ZS_LIMIT(name, value, what) j += sep + "\"" #name "\":" + number(value), sep = ",";
  ZSWEEP_LIMITS(ZS_LIMIT)
#undef ZS_LIMIT
  const zsweep::RenderOptions o;
  sep = "";
  j += "},\"defaults\":{";
#define ZS_DEFAULT(name, value) j += sep + "\"" #name "\":" + number(double(value)), sep = ",";
  ZS_OPTION_DEFAULTS(ZS_DEFAULT)
#undef ZS_DEFAULT
  j += "}}";
  return j;
}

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

int32_t fail(Handle* h, StatusCode code, const char* message) { return record(h, Status::error(code, message)); }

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
    } catch (...) { h->last_message.clear(); }
    return static_cast<int32_t>(StatusCode::OutOfMemory);
  } catch (const std::length_error&) {
    // A std::vector asked for more than a 32-bit address space holds.
    h->last_code = StatusCode::OutOfMemory;
    try {
      h->last_message = "out of memory (a buffer this large does not fit in 32-bit WebAssembly memory)";
    } catch (...) { h->last_message.clear(); }
    return static_cast<int32_t>(StatusCode::OutOfMemory);
  } catch (const std::exception& e) {
    h->last_code = StatusCode::Internal;
    try {
      h->last_message = std::string("internal error: ") + e.what();
    } catch (...) { h->last_message.clear(); }
    return static_cast<int32_t>(StatusCode::Internal);
  } catch (...) {
    h->last_code = StatusCode::Internal;
    h->last_message.clear();
    return static_cast<int32_t>(StatusCode::Internal);
  }
}

void writeReport(const zsweep::LoadReport& r, double* out) {
  uint32_t i = 0;
#define ZS_WRITE(name, value) out[i++] = value;
  ZS_LOAD_REPORT_FIELDS(ZS_WRITE)
#undef ZS_WRITE
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE uint32_t zs_abi_version() { return kAbiVersion; }
EMSCRIPTEN_KEEPALIVE uint32_t zs_stats_fields() { return kStatsFields; }
EMSCRIPTEN_KEEPALIVE uint32_t zs_load_report_fields() { return kLoadReportFields; }
EMSCRIPTEN_KEEPALIVE uint32_t zs_camera_fields() { return kCameraFields; }

// The layouts, limits and option defaults as JSON (layoutJson), NUL-terminated,
// valid for the module's life.
EMSCRIPTEN_KEEPALIVE const char* zs_layout_json() {
  static const std::string j = layoutJson();
  return j.c_str();
}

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
  } catch (...) { return nullptr; }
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
// kLoadReportFields values (ZS_LOAD_REPORT_FIELDS) on success.
EMSCRIPTEN_KEEPALIVE int32_t zs_set_mesh(Handle* h, const double* points, const float* scalars, uint32_t num_points,
                                         const uint8_t* cell_types, uint32_t num_cells, const uint32_t* connectivity,
                                         uint32_t connectivity_size, double* report_out) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if ((num_points && (!points || !scalars)) || (num_cells && !cell_types) || (connectivity_size && !connectivity))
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
EMSCRIPTEN_KEEPALIVE int32_t zs_set_transfer_function(Handle* h, const double* points, uint32_t n, double scale) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if (n && !points) return fail(h, StatusCode::InvalidArgument, "transfer function pointer is null");
  if (n > zsweep::limits::maxTransferFunctionPoints)  // before allocating n points
    return fail(h, StatusCode::InvalidTransferFunction, zsweep::tooManyTFPoints(n).c_str());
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

// values: kCameraFields f64 values, ZS_CAMERA_FIELDS above.
EMSCRIPTEN_KEEPALIVE int32_t zs_set_camera(Handle* h, const double* values) {
  if (!h) return static_cast<int32_t>(StatusCode::InvalidArgument);
  if (!values) return fail(h, StatusCode::InvalidArgument, "camera pointer is null");
  zsweep::Camera c;
  double proj = 0;
  uint32_t i = 0;
#define ZS_READ(name, value) value = values[i++];
  ZS_CAMERA_FIELDS(ZS_READ)
#undef ZS_READ
  if (proj != 0.0 && proj != 1.0) return fail(h, StatusCode::InvalidCamera, "camera projection must be 0 or 1");
  c.projection = proj == 0.0 ? zsweep::Projection::Orthographic : zsweep::Projection::Perspective;
  return guarded(h, [&] { return h->renderer.setCamera(c); });
}

EMSCRIPTEN_KEEPALIVE int32_t zs_set_options(Handle* h, int32_t width, int32_t height, int32_t integrator, double bg_r,
                                            double bg_g, double bg_b, int32_t initial_k, int32_t reuse_order,
                                            int32_t threads, int32_t skip_invisible, double memory_budget_bytes) {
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
EMSCRIPTEN_KEEPALIVE const float* zs_rgba_float(const Handle* h) { return h ? h->renderer.rgbaFloat() : nullptr; }
EMSCRIPTEN_KEEPALIVE int32_t zs_width(const Handle* h) { return h ? h->renderer.width() : 0; }
EMSCRIPTEN_KEEPALIVE int32_t zs_height(const Handle* h) { return h ? h->renderer.height() : 0; }

// out: kStatsFields f64 values, ZS_STATS_FIELDS above.
EMSCRIPTEN_KEEPALIVE void zs_get_stats(const Handle* h, double* out) {
  if (!h || !out) return;
  const zsweep::RenderStats& s = h->renderer.stats();
  uint32_t i = 0;
#define ZS_WRITE(name, value) out[i++] = value;
  ZS_STATS_FIELDS(ZS_WRITE)
#undef ZS_WRITE
}

}  // extern "C"
