// libFuzzer target: see fuzz/cpp/fuzz_scene.h (Target::Mesh) and fuzz/README.md.
#include <cstdio>
#include <cstdlib>

#include "fuzz_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool verbose = std::getenv("ZSWEEP_FUZZ_VERBOSE") != nullptr;
  const zsfuzz::Run run = zsfuzz::runInput(zsfuzz::Target::Mesh, data, size, verbose);
  if (!run.failure.empty()) {
    // abort() so libFuzzer saves the input as a crash.
    std::fprintf(stderr, "zsweep fuzz (mesh): invariant violated: %s\n%s", run.failure.c_str(), run.log.c_str());
    std::abort();
  }
  return 0;
}
