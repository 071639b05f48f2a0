// Microbenchmark of linearSegmentWeights(a, b, ...), the exact integrator's
// colour weights of one linear piece (a = tau_front * len, b = tau_back * len).
//
// For each (a, b) distribution it prints ns per call, the minimum and the
// median of repeated passes over 64k pre-generated pairs (too many for the
// branch predictor to learn the order), in two modes:
//   throughput  independent calls (their results summed), as many pieces of
//               different rays overlap in the renderer;
//   latency     each call's a depends on the previous call's result (a chain).
// Options: --reps N (default 31), --n N (pairs, default 65536), --filter TEXT,
// --trace FILE (a, b) pairs recorded by zsweep_trace_weights, timed in their
// recorded order (realistic for the branch predictor) after the distributions
// (--n caps the pairs read; --filter trace times the trace alone).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "integrate/integrate.h"

namespace {

struct Dist {
  const char* name;
  // Fills a, b from the generator.
  void (*gen)(std::mt19937_64& rng, double* a, double* b);
};

double logUniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

// max(a, b) = hi, the other end hi * r with r log-uniform in [rlo, 1], ends in random order.
void pairWithRatio(std::mt19937_64& rng, double hi, double rlo, double* a, double* b) {
  const double lo = hi * logUniform(rng, rlo, 1.0);
  if (rng() & 1)
    *a = hi, *b = lo;
  else
    *a = lo, *b = hi;
}

const Dist kDists[] = {
    {"thin   max 1e-4..0.125, b/a in [1/1.1, 1.1]",
     [](std::mt19937_64& r, double* a, double* b) { pairWithRatio(r, logUniform(r, 1e-4, 0.125), 1 / 1.1, a, b); }},
    {"thin   max 1e-4..0.125, b/a in [1/2, 2]",
     [](std::mt19937_64& r, double* a, double* b) { pairWithRatio(r, logUniform(r, 1e-4, 0.125), 0.5, a, b); }},
    {"thin   a, b independent in 1e-4..0.125",
     [](std::mt19937_64& r, double* a, double* b) { *a = logUniform(r, 1e-4, 0.125), *b = logUniform(r, 1e-4, 0.125); }},
    {"thin   a == b in 1e-4..0.125",
     [](std::mt19937_64& r, double* a, double* b) { *a = *b = logUniform(r, 1e-4, 0.125); }},
    {"mixed  max 1e-4..10, b/a in [1/2, 2]",
     [](std::mt19937_64& r, double* a, double* b) { pairWithRatio(r, logUniform(r, 1e-4, 10), 0.5, a, b); }},
    {"moder. max 0.125..2, b/a in [1/2, 2]",
     [](std::mt19937_64& r, double* a, double* b) { pairWithRatio(r, logUniform(r, 0.125, 2), 0.5, a, b); }},
    {"thick  a, b independent in 10..1e6",
     [](std::mt19937_64& r, double* a, double* b) { *a = logUniform(r, 10, 1e6), *b = logUniform(r, 10, 1e6); }},
};

double nowNs() {
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 31;
  size_t n = 65536;
  std::string filter;
  std::vector<std::string> traces;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--reps")) reps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--n")) n = std::strtoul(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--filter")) filter = argv[i + 1];
    else if (!std::strcmp(argv[i], "--trace")) traces.push_back(argv[i + 1]);
  }
  std::vector<double> A(n), B(n);
  double sink = 0;
  std::printf("%-46s %22s %22s\n", "linearSegmentWeights, ns/call", "throughput min / med", "latency min / med");
  auto timeAll = [&](const char* name) {
    double res[2][2];
    for (int mode = 0; mode < 2; ++mode) {
      std::vector<double> t;
      for (int r = -3; r < reps; ++r) {  // 3 passes of warm-up (a JIT's tier-up under Node)
        const double t0 = nowNs();
        double s = 0, carry = 0;
        if (mode == 0) {
          for (size_t i = 0; i < A.size(); ++i) {
            double wf, wb, z;
            zsweep::linearSegmentWeights(A[i], B[i], &wf, &wb, &z);
            s += wf + wb + z;
          }
        } else {
          for (size_t i = 0; i < A.size(); ++i) {
            double wf, wb, z;
            // carry is 0 but the compiler cannot know it: a true dependency chain.
            zsweep::linearSegmentWeights(A[i] + carry, B[i], &wf, &wb, &z);
            carry = (wf + wb + z) * 0.0;
            s += z;
          }
        }
        if (r >= 0) t.push_back((nowNs() - t0) / A.size());
        sink += s;
      }
      std::sort(t.begin(), t.end());
      res[mode][0] = t.front(), res[mode][1] = t[t.size() / 2];
    }
    if (name) std::printf("%-46s %10.2f / %-10.2f %10.2f / %-10.2f\n", name, res[0][0], res[0][1], res[1][0], res[1][1]);
  };
  {
    // Warm-up through the timing code itself (under Node the optimizing tier replaces
    // the first-run code of a function only on its later calls), results not printed.
    std::mt19937_64 rng(1);
    for (size_t i = 0; i < n; ++i) kDists[4].gen(rng, &A[i], &B[i]);
    for (int w = 0; w < 3; ++w) timeAll(nullptr);
  }
  for (const Dist& d : kDists) {
    if (!filter.empty() && !std::strstr(d.name, filter.c_str())) continue;
    A.resize(n), B.resize(n);
    std::mt19937_64 rng(2024);
    for (size_t i = 0; i < n; ++i) d.gen(rng, &A[i], &B[i]);
    timeAll(d.name);
  }
  for (const std::string& path : traces) {
    if (!filter.empty() && filter != "trace") continue;
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
      std::fprintf(stderr, "cannot open %s\n", path.c_str());
      return 1;
    }
    A.clear(), B.clear();
    double ab[2];
    while (A.size() < n && std::fread(ab, sizeof(double), 2, f) == 2) A.push_back(ab[0]), B.push_back(ab[1]);
    std::fclose(f);
    const size_t slash = path.find_last_of('/');
    const std::string name = "trace " + path.substr(slash == std::string::npos ? 0 : slash + 1) + " (" +
                             std::to_string(A.size()) + ")";
    timeAll(name.c_str());
  }
  std::printf("(sink %g)\n", sink);
  return 0;
}
