// Records the renderer's calls of linearSegmentWeights (linked with
// -Wl,--wrap=<its mangled name>, see CMakeLists.txt) into a file of (a, b)
// double pairs, for zsweep_bench_weights --trace.
//   ZSWEEP_TRACE_OUT=f.bin [ZSWEEP_TRACE_SKIP=n] [ZSWEEP_TRACE_MAX=n] zsweep_trace_weights MESH PARAMS OUT.json
// Run the job with "threads 1" so that the order is a real ray-by-ray order.
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

struct Trace {
  std::vector<double> ab;
  unsigned long long skip = 0, seen = 0, max = 8u << 20;
  const char* out = nullptr;
  Trace() {
    out = std::getenv("ZSWEEP_TRACE_OUT");
    if (const char* s = std::getenv("ZSWEEP_TRACE_SKIP")) skip = std::strtoull(s, nullptr, 10);
    if (const char* s = std::getenv("ZSWEEP_TRACE_MAX")) max = std::strtoull(s, nullptr, 10);
    if (out) ab.reserve(2 * max);
  }
  ~Trace() {
    if (!out) return;
    if (FILE* f = std::fopen(out, "wb")) {
      std::fwrite(ab.data(), sizeof(double), ab.size(), f);
      std::fclose(f);
      std::fprintf(stderr, "trace: %zu of %llu calls written to %s\n", ab.size() / 2, seen, out);
    }
  }
};
Trace g_trace;

}  // namespace

extern "C" void __real__ZN6zsweep20linearSegmentWeightsEddPdS0_S0_(double, double, double*, double*, double*);
extern "C" void __wrap__ZN6zsweep20linearSegmentWeightsEddPdS0_S0_(double a, double b, double* wf, double* wb,
                                                                     double* z) {
  Trace& t = g_trace;
  if (t.out && t.seen++ >= t.skip && t.ab.size() < 2 * t.max) {
    t.ab.push_back(a);
    t.ab.push_back(b);
  }
  __real__ZN6zsweep20linearSegmentWeightsEddPdS0_S0_(a, b, wf, wb, z);
}
