// What the core accepts, stated once. The core checks these; the WASM module
// exports them by name (zs_layout_json), web/core/validate.ts checks the same
// values before anything crosses (web/core/abi.ts holds its copy, which
// renderer.ts compares with the module's when it loads and
// tests/wasm/abi-layout.test.ts compares in CI), and the README lists them.
#pragma once

// X(name, value, what it bounds)
#define ZSWEEP_LIMITS(X)                                                                            \
  X(maxCoordinate, 1e100, "largest |coordinate| of a mesh point and of the camera eye, target, up") \
  X(maxTransferFunctionPoints, 4096, "most points of a transfer function")                          \
  X(minFovyDegrees, 1e-6, "smallest perspective fovy in degrees (inclusive)")                       \
  X(maxFovyDegrees, 180, "perspective fovy in degrees must be below this")                          \
  X(minUpSine, 1e-12, "sine of the angle between up and the view direction must exceed this")       \
  X(minOrthoPixel, 1e-12, "an orthographic pixel must exceed this fraction of the mesh size")       \
  X(maxImageSize, 16384, "most pixels per image side")                                              \
  X(maxInitialK, 1048576, "largest initial list-length threshold K")                                \
  X(maxThreads, 64, "most threads of a render")

namespace zsweep {
namespace limits {
#define ZSWEEP_LIMIT_CONSTANT(name, value, what) constexpr double name = value;
ZSWEEP_LIMITS(ZSWEEP_LIMIT_CONSTANT)
#undef ZSWEEP_LIMIT_CONSTANT
}  // namespace limits
}  // namespace zsweep
