#include "sweep/worker_pool.h"

#include <algorithm>
#include <system_error>

namespace zsweep {

namespace detail {
size_t min_chunk_for_testing = 0;
}  // namespace detail

void WorkerPool::setSize(int n) {
  n = ZSWEEP_HAVE_THREADS ? std::max(1, n) : 1;
  if (n == want_) return;
  stop();
  want_ = n;
}

#if ZSWEEP_HAVE_THREADS

void WorkerPool::start() {
  if (started_) return;
  started_ = true;
  quit_ = false;
  workers_.reserve(size_t(want_ - 1));
  for (int i = 1; i < want_; ++i) {
#if defined(__cpp_exceptions)
    try {
      workers_.emplace_back(&WorkerPool::loop, this, i, generation_);
    } catch (const std::system_error&) {
      break;  // no more threads to be had: run with those there are
    }
#else
    workers_.emplace_back(&WorkerPool::loop, this, i, generation_);
#endif
  }
}

int WorkerPool::threads() {
  start();
  return int(workers_.size()) + 1;
}

void WorkerPool::stop() {
  if (!started_) return;
  {
    std::lock_guard<std::mutex> lk(m_);
    quit_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  started_ = false;
}

void WorkerPool::loop(int id, uint64_t seen) {
  // seen: the last job generation before this worker started.
  for (;;) {
    Job job;
    void* ctx;
    {
      std::unique_lock<std::mutex> lk(m_);
      wake_.wait(lk, [&] { return quit_ || generation_ != seen; });
      if (quit_) return;
      seen = generation_;
      job = job_;
      ctx = ctx_;
    }
    std::exception_ptr err;
#if defined(__cpp_exceptions)
    try {
      job(ctx, id);
    } catch (...) { err = std::current_exception(); }
#else
    job(ctx, id);
#endif
    std::lock_guard<std::mutex> lk(m_);
    if (err && !error_) error_ = err;
    if (--pending_ == 0) done_.notify_one();
  }
}

void WorkerPool::run(Job job, void* ctx) {
  start();
  if (workers_.empty()) {
    job(ctx, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lk(m_);
    job_ = job;
    ctx_ = ctx;
    pending_ = workers_.size();
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  std::exception_ptr err;
#if defined(__cpp_exceptions)
  try {
    job(ctx, 0);
  } catch (...) { err = std::current_exception(); }
#else
  job(ctx, 0);
#endif
  std::unique_lock<std::mutex> lk(m_);
  done_.wait(lk, [&] { return pending_ == 0; });
  if (!err) err = error_;
  error_ = nullptr;
  job_ = nullptr;
  ctx_ = nullptr;
  lk.unlock();
  if (err) std::rethrow_exception(err);
}

#else  // no threads: everything runs on the calling thread

void WorkerPool::start() {}
int WorkerPool::threads() { return 1; }
void WorkerPool::stop() {}
void WorkerPool::run(Job job, void* ctx) { job(ctx, 0); }

#endif

}  // namespace zsweep
