// The threads of a frame: the calling thread plus up to size() - 1 workers,
// started on first use and kept until stop() (or destruction), so every
// parallel phase of a frame (and, natively, of later frames) runs without
// creating a thread. Work is handed out in numbered chunks from a shared
// counter: which thread runs a chunk never matters, so callers that write
// each chunk's results to a place fixed by the chunk number get the same
// output with any number of threads.
#pragma once

// Native builds and the Emscripten pthread build run work on several threads.
#if !defined(ZSWEEP_HAVE_THREADS)
#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#define ZSWEEP_HAVE_THREADS 1
#else
#define ZSWEEP_HAVE_THREADS 0
#endif
#endif

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <type_traits>
#include <vector>
#if ZSWEEP_HAVE_THREADS
#include <condition_variable>
#include <mutex>
#include <thread>
#endif

namespace zsweep {

namespace detail {
// Tests only: when nonzero, the smallest chunk of every parallel phase of a
// frame, so that small meshes are cut into many chunks too. Set it between
// frames, from the thread that renders.
extern size_t min_chunk_for_testing;
}  // namespace detail

class WorkerPool {
 public:
  WorkerPool() = default;
  ~WorkerPool() { stop(); }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Threads wanted in all, the calling thread included (at least 1). A change
  // stops the running workers; new ones start on the next run().
  void setSize(int n);
  // Threads wanted (1 in a build without threads).
  int size() const { return want_; }
  // Threads a run() gets: starts the workers if they are not running. Fewer
  // than asked when the platform refuses a thread (a WASM pthread pool that
  // another renderer holds): the work is then shared by fewer threads.
  int threads();
  // Ends and joins the workers (they restart on the next run()).
  void stop();

  // Calls fn(id) once on each of threads() threads (id 0: the calling thread)
  // and returns when every call has returned. An exception thrown by a call
  // is rethrown here, after all calls have returned.
  template <class F>
  void run(F&& fn) {
    using Fn = std::remove_reference_t<F>;
    run(&invoke<Fn>, const_cast<void*>(static_cast<const void*>(&fn)));
  }

  // Calls fn(chunk) for every chunk in [0, n), spread over the threads; one
  // chunk, or one thread, runs on the calling thread without waking anyone.
  template <class F>
  void parallelFor(size_t n, F&& fn) {
    if (n == 0) return;
    if (n == 1 || want_ <= 1) {
      for (size_t i = 0; i < n; ++i) fn(i);
      return;
    }
    std::atomic<size_t> next{0};
    run([&](int) {
      for (size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) {
#if defined(__cpp_exceptions)
        try {
          fn(i);
        } catch (...) {
          next.store(n, std::memory_order_relaxed);  // the others stop at their next chunk
          throw;
        }
#else
        fn(i);
#endif
      }
    });
  }

  // Contiguous chunk c of n over [0, items): [begin, end).
  static size_t chunkBegin(size_t items, size_t n, size_t c) { return size_t(uint64_t(items) * c / n); }

 private:
  using Job = void (*)(void* ctx, int id);
  template <class Fn>
  static void invoke(void* ctx, int id) {
    (*static_cast<Fn*>(ctx))(id);
  }
  void run(Job job, void* ctx);
  void start();

  int want_ = 1;
#if ZSWEEP_HAVE_THREADS
  void loop(int id, uint64_t seen);
  std::vector<std::thread> workers_;
  bool started_ = false;
  std::mutex m_;
  std::condition_variable wake_, done_;
  uint64_t generation_ = 0;
  size_t pending_ = 0;
  bool quit_ = false;
  Job job_ = nullptr;
  void* ctx_ = nullptr;
  std::exception_ptr error_;
#endif
};

}  // namespace zsweep
