// Every phase of a frame that runs on several threads (vertex transform, cell
// skipping, face collection and its counting sort by event, tile binning,
// tiles) gives the very frame of one thread: the same bytes in both
// framebuffers, the same face list in sweep order and the same tile bins, and
// the same statistics, for 1 to 4 threads, with the phases cut into few
// chunks (the default sizes) or into as many as they allow.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/meshes.h"
#include "sweep/sweep.h"
#include "sweep/worker_pool.h"
#include "zsweep/zsweep.h"

using namespace zsweep;

namespace {

struct Frame {
  std::vector<uint8_t> rgba8;
  std::vector<float> rgba;
  RenderStats stats;
  detail::FrameDigest digest;
};

// Hashes of the frame's face list and tile bins while alive.
struct Digest {
  explicit Digest(detail::FrameDigest* d) { detail::frame_digest_for_testing = d; }
  ~Digest() { detail::frame_digest_for_testing = nullptr; }
};

// Chunks of at least n items in every parallel phase while alive (0: the
// default sizes).
struct MinChunk {
  explicit MinChunk(size_t n) { detail::min_chunk_for_testing = n; }
  ~MinChunk() { detail::min_chunk_for_testing = 0; }
};

Frame grab(const Renderer& r, const detail::FrameDigest& d) {
  Frame f;
  f.digest = d;
  const size_t n = size_t(r.width()) * size_t(r.height()) * 4;
  f.rgba8.assign(r.rgba8(), r.rgba8() + n);
  f.rgba.assign(r.rgbaFloat(), r.rgbaFloat() + n);
  f.stats = r.stats();
  return f;
}

Frame renderOnce(const zstest::Mesh& mesh, const TransferFunction& tf, const Camera& cam, RenderOptions o) {
  Renderer r;
  EXPECT_TRUE(r.setMesh(mesh.input()).ok());
  EXPECT_TRUE(r.setTransferFunction(tf).ok());
  EXPECT_TRUE(r.setOptions(o).ok());
  EXPECT_TRUE(r.setCamera(cam).ok());
  detail::FrameDigest d;
  Digest on(&d);
  const Status st = r.render();
  EXPECT_TRUE(st.ok()) << st.message;
  return grab(r, d);
}

// Bit-identical framebuffers and the same counts (times, the threads used and
// the peak memory, which holds per-thread buffers, may differ).
void expectSameFrame(const Frame& a, const Frame& b, const std::string& what) {
  ASSERT_EQ(a.rgba8.size(), b.rgba8.size()) << what;
  ASSERT_EQ(a.rgba.size(), b.rgba.size()) << what;
  EXPECT_EQ(std::memcmp(a.rgba8.data(), b.rgba8.data(), a.rgba8.size()), 0) << what << ": rgba8 differs";
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
      << what << ": float framebuffer differs";
  EXPECT_EQ(a.digest.faces, b.digest.faces) << what << ": face list differs";
  EXPECT_EQ(a.digest.tiles, b.digest.tiles) << what << ": tile bins differ";
  const RenderStats &s = a.stats, &t = b.stats;
  EXPECT_EQ(s.faces_projected, t.faces_projected) << what;
  EXPECT_EQ(s.intersections, t.intersections) << what;
  EXPECT_EQ(s.max_list_length, t.max_list_length) << what;
  EXPECT_EQ(s.threshold_doublings, t.threshold_doublings) << what;
  EXPECT_EQ(s.final_k, t.final_k) << what;
  EXPECT_EQ(s.compositing_passes, t.compositing_passes) << what;
  EXPECT_EQ(s.cells_kept, t.cells_kept) << what;
  EXPECT_EQ(s.cells_total, t.cells_total) << what;
  for (int k = 0; k < 4; ++k) EXPECT_EQ(s.insertion_depth_histogram[k], t.insertion_depth_histogram[k]) << what;
  EXPECT_EQ(s.cells_skipped_invisible, t.cells_skipped_invisible) << what;
  EXPECT_EQ(s.cells_skipped_offscreen, t.cells_skipped_offscreen) << what;
  EXPECT_EQ(s.faces_skipped_invisible, t.faces_skipped_invisible) << what;
  EXPECT_EQ(s.order_reused, t.order_reused) << what;
}

void bounds(const zstest::Mesh& m, double b[6]) {
  for (int k = 0; k < 3; ++k) {
    b[2 * k] = 1e300;
    b[2 * k + 1] = -1e300;
  }
  for (size_t i = 0; i < m.numPoints(); ++i)
    for (int k = 0; k < 3; ++k) {
      b[2 * k] = std::min(b[2 * k], m.points[3 * i + k]);
      b[2 * k + 1] = std::max(b[2 * k + 1], m.points[3 * i + k]);
    }
}

enum class Shot { Orthographic, Perspective, Inside };

Camera camera(const zstest::Mesh& m, Shot v) {
  double b[6];
  bounds(m, b);
  const double c[3] = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
  const double ext = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
  Camera cam;
  for (int k = 0; k < 3; ++k) cam.target[k] = c[k];
  if (v == Shot::Inside) {
    // The eye in the mesh, a little off its centre, looking across it.
    cam.eye[0] = c[0] + 0.071 * ext;
    cam.eye[1] = c[1] - 0.043 * ext;
    cam.eye[2] = c[2] + 0.029 * ext;
    cam.target[0] = c[0] + 0.5 * ext;
    cam.target[1] = c[1] + 0.2 * ext;
    cam.target[2] = c[2] - 0.3 * ext;
    cam.projection = Projection::Perspective;
    cam.fovy = 70;
    return cam;
  }
  cam.eye[0] = c[0] + 1.8 * ext;
  cam.eye[1] = c[1] + 1.5 * ext;
  cam.eye[2] = c[2] + 1.86 * ext;
  cam.height = 1.7 * ext;
  if (v == Shot::Perspective) {
    cam.projection = Projection::Perspective;
    cam.fovy = 38;
  }
  return cam;
}

// Opaque only over a band of the scalar range: many cells invisible, so
// skipping leaves work out.
TransferFunction band(const zstest::Mesh& m) {
  const auto mm = std::minmax_element(m.scalars.begin(), m.scalars.end());
  const double lo = *mm.first, hi = *mm.second;
  const double a = lo + 0.5 * (hi - lo), b = lo + 0.7 * (hi - lo);
  TransferFunction tf;
  tf.points = {{lo, 0, 0, 0, 0},
               {a, 0.2, 0.4, 0.9, 0},
               {0.5 * (a + b), 0.9, 0.8, 0.2, 3},
               {b, 0.9, 0.1, 0.1, 0},
               {hi, 1, 1, 1, 0}};
  return tf;
}

const char* viewName(Shot v) {
  return v == Shot::Orthographic ? "orthographic" : v == Shot::Perspective ? "perspective" : "inside";
}

// Renders with 1..4 threads and compares each with 1 thread.
void checkThreads(const std::string& name, const zstest::Mesh& mesh, int size_w, int size_h) {
  const TransferFunction tf = band(mesh);
  for (Shot v : {Shot::Orthographic, Shot::Perspective, Shot::Inside})
    for (bool skip : {true, false}) {
      RenderOptions o;
      o.width = size_w;
      o.height = size_h;
      o.skip_invisible = skip;
      o.threads = 1;
      const Camera cam = camera(mesh, v);
      const Frame ref = renderOnce(mesh, tf, cam, o);
      for (int threads = 2; threads <= 4; ++threads) {
        o.threads = threads;
        const Frame f = renderOnce(mesh, tf, cam, o);
        expectSameFrame(ref, f,
                        name + ", " + viewName(v) + (skip ? ", skipping" : ", no skipping") + ", " +
                            std::to_string(threads) + " threads");
#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
        const int tiles = ((size_w + 31) / 32) * ((size_h + 31) / 32);
        EXPECT_EQ(f.stats.threads_used, uint32_t(std::min(threads, tiles))) << name;
#endif
      }
    }
}

std::vector<std::pair<std::string, zstest::Mesh>> smallMeshes() {
  std::vector<std::pair<std::string, zstest::Mesh>> v;
  v.push_back({"delaunay", zstest::delaunayMesh(700, 21)});
  v.push_back({"warped hexes", zstest::hexGrid(7, 0.12, 4)});
  v.push_back({"tunnel", zstest::tunnelMesh(6)});
  v.push_back({"mixed", zstest::mixedMesh(0.05, 8)});
  v.push_back({"tet cube", zstest::tetCube(5)});
  return v;
}

}  // namespace

TEST(ParallelPhases, ManySmallChunksGiveTheFrameOfOneThread) {
  // Chunks of 1..3 items: every chunk boundary of every phase is exercised,
  // and phases with fewer items than chunks.
  for (size_t min_chunk : {size_t(1), size_t(3)}) {
    MinChunk mc(min_chunk);
    for (auto& [name, mesh] : smallMeshes())
      checkThreads(name + " (chunks of " + std::to_string(min_chunk) + ")", mesh, 88, 70);
  }
}

TEST(ParallelPhases, DefaultChunksGiveTheFrameOfOneThread) {
  for (auto& [name, mesh] : smallMeshes()) checkThreads(name, mesh, 88, 70);
}

TEST(ParallelPhases, LargeMeshWithDefaultChunks) {
  // Large enough that the default chunk sizes cut cells, faces and vertices.
  zstest::Mesh mesh = zstest::tetCube(26);  // 105456 tets, 19683 points
  mesh.setScalars(zstest::smoothField);
  checkThreads("tet cube 26", mesh, 64, 48);
}

TEST(ParallelPhases, FewerCellsThanThreads) {
  const double p0[3] = {0, 0, 0}, p1[3] = {1, 0, 0}, p2[3] = {0, 1, 0}, p3[3] = {0.2, 0.3, 1};
  zstest::Mesh one = zstest::singleTet(p0, p1, p2, p3);
  one.scalars = {0.1f, 0.9f, 0.5f, 0.3f};
  for (size_t min_chunk : {size_t(0), size_t(1)}) {
    MinChunk mc(min_chunk);
    checkThreads("one tet", one, 40, 40);
    checkThreads("one tet, one tile", one, 20, 20);
    // One pixel: one tile, 4 faces, 4 vertices, 8 threads.
    TransferFunction tf;
    tf.points = {{0, 0.2, 0.5, 0.9, 1}, {1, 0.9, 0.5, 0.2, 3}};
    RenderOptions o;
    o.width = o.height = 1;
    const Camera cam = camera(one, Shot::Orthographic);
    const Frame ref = renderOnce(one, tf, cam, o);
    o.threads = 8;
    expectSameFrame(ref, renderOnce(one, tf, cam, o), "one tet, one pixel, 8 threads");
  }
}

TEST(ParallelPhases, OneRendererAcrossThreadCountsAndCameras) {
  // The pool is kept between frames and rebuilt when the thread count changes;
  // order reuse starts each frame from the last one's order.
  zstest::Mesh mesh = zstest::delaunayMesh(900, 5);
  const TransferFunction tf = band(mesh);
  MinChunk mc(2);
  Renderer a, b;  // a changes its thread count every frame, b keeps 1 thread
  for (Renderer* r : {&a, &b}) {
    ASSERT_TRUE(r->setMesh(mesh.input()).ok());
    ASSERT_TRUE(r->setTransferFunction(tf).ok());
  }
  const int threads[] = {3, 1, 4, 4, 2, 1, 2, 3};
  Camera cam = camera(mesh, Shot::Perspective);
  for (int i = 0; i < 8; ++i) {
    cam.eye[0] += 0.05 * i;  // a small turn: the order is reused or repaired
    cam.eye[2] -= 0.03 * i;
    RenderOptions o;
    o.width = 72;
    o.height = 64;
    o.threads = threads[i];
    ASSERT_TRUE(a.setOptions(o).ok());
    o.threads = 1;
    ASSERT_TRUE(b.setOptions(o).ok());
    detail::FrameDigest da, db;
    for (Renderer* r : {&a, &b}) {
      ASSERT_TRUE(r->setCamera(cam).ok());
      Digest on(r == &a ? &da : &db);
      ASSERT_TRUE(r->render().ok());
    }
    EXPECT_NE(da.faces, 0u);
    expectSameFrame(grab(b, db), grab(a, da),
                    "frame " + std::to_string(i) + ", " + std::to_string(threads[i]) + " threads");
  }
}

TEST(ParallelPhases, SkippingLeavesWorkOutAndTheFrameUnchanged) {
  // The test meshes do skip work in the chunked collection: cells and faces
  // left out add up over chunks to what one thread leaves out.
  MinChunk mc(1);
  zstest::Mesh mesh = zstest::delaunayMesh(700, 21);
  const TransferFunction tf = band(mesh);
  RenderOptions o;
  o.width = 64;
  o.height = 64;
  const Camera cam = camera(mesh, Shot::Orthographic);
  const Frame one = renderOnce(mesh, tf, cam, o);
  o.threads = 4;
  const Frame four = renderOnce(mesh, tf, cam, o);
  o.skip_invisible = false;
  const Frame full = renderOnce(mesh, tf, cam, o);
  EXPECT_GT(one.stats.faces_skipped_invisible, 0u);
  EXPECT_GT(one.stats.cells_skipped_invisible, 0u);
  expectSameFrame(one, four, "skipping, 4 threads");
  EXPECT_EQ(std::memcmp(one.rgba.data(), full.rgba.data(), one.rgba.size() * sizeof(float)), 0);
  EXPECT_GT(full.stats.faces_projected, four.stats.faces_projected);
}

TEST(WorkerPool, EveryChunkRunsOnceWhateverTheSizes) {
  for (int size : {1, 2, 3, 5}) {
    WorkerPool pool;
    pool.setSize(size);
    for (size_t n : {size_t(0), size_t(1), size_t(2), size_t(3), size_t(7), size_t(100)}) {
      std::vector<std::atomic<int>> hits(n);
      for (auto& h : hits) h = 0;
      pool.parallelFor(n, [&](size_t i) { hits[i].fetch_add(1); });
      for (size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << "size " << size << ", n " << n << ", chunk " << i;
    }
    std::atomic<int> calls{0};
    pool.run([&](int id) {
      EXPECT_GE(id, 0);
      EXPECT_LT(id, pool.size());
      calls.fetch_add(1);
    });
#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
    EXPECT_EQ(calls.load(), size);
    EXPECT_EQ(pool.threads(), size);
#else
    EXPECT_EQ(calls.load(), 1);
#endif
  }
}

TEST(WorkerPool, ResizesStopsAndRestarts) {
  WorkerPool pool;
  std::atomic<long> sum{0};
  for (int size : {4, 4, 2, 1, 3}) {
    pool.setSize(size);
    pool.parallelFor(50, [&](size_t i) { sum += long(i); });
    pool.stop();  // and started again by the next run
    pool.parallelFor(50, [&](size_t i) { sum += long(i); });
  }
  EXPECT_EQ(sum.load(), 10L * 1225);
}

#if defined(__cpp_exceptions)
TEST(WorkerPool, AnExceptionInAChunkReachesTheCaller) {
  for (int size : {1, 2, 4}) {
    WorkerPool pool;
    pool.setSize(size);
    for (size_t bad : {size_t(0), size_t(5), size_t(19)}) {
      bool caught = false;
      try {
        pool.parallelFor(20, [&](size_t i) {
          if (i == bad) throw std::runtime_error("chunk " + std::to_string(i));
        });
      } catch (const std::runtime_error& e) { caught = std::string(e.what()) == "chunk " + std::to_string(bad); }
      EXPECT_TRUE(caught) << "size " << size << ", failing chunk " << bad;
      // The pool still works.
      std::atomic<int> n{0};
      pool.parallelFor(20, [&](size_t) { ++n; });
      EXPECT_EQ(n.load(), 20);
    }
  }
}
#endif
