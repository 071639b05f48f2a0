#include "support/sweep_render.h"

#include <algorithm>
#include <cmath>

namespace zstest {

Rendered renderSweep(const Mesh& mesh, const zsweep::TransferFunction& tf, const zsweep::Camera& cam,
                     const zsweep::RenderOptions& opt) {
  Rendered out;
  zsweep::Renderer r;
  zsweep::Status st = r.setMesh(mesh.input());
  if (st.ok()) st = r.setTransferFunction(tf);
  if (st.ok()) st = r.setCamera(cam);
  if (st.ok()) st = r.setOptions(opt);
  if (st.ok()) st = r.render();
  if (!st.ok()) {
    out.error = "status " + std::to_string(static_cast<int>(st.code)) + ": " + st.message;
    return out;
  }
  if (r.width() != opt.width || r.height() != opt.height || !r.rgba8() || !r.rgbaFloat()) {
    out.error = "image size differs from the options";
    return out;
  }
  size_t n = static_cast<size_t>(opt.width) * opt.height * 4;
  out.rgba8.assign(r.rgba8(), r.rgba8() + n);
  out.rgba.assign(r.rgbaFloat(), r.rgbaFloat() + n);
  for (size_t i = 3; i < n; i += 4) {
    float a = std::min(1.0f, std::max(0.0f, out.rgba[i]));
    out.rgba8[i] = static_cast<uint8_t>(std::floor(255.0 * a + 0.5));
  }
  return out;
}

}  // namespace zstest
