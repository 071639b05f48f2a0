// Renders a test mesh with the product renderer, zsweep::Renderer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "support/meshes.h"
#include "zsweep/zsweep.h"

namespace zstest {

struct Rendered {
  std::vector<uint8_t> rgba8;  // RGB from rgba8(); alpha = quantised rgbaFloat() alpha
  std::vector<float> rgba;     // rgbaFloat()
  std::string error;           // empty on success
  bool ok() const { return error.empty(); }
};

// rgba8() is the opaque composite over the background (its alpha byte is not
// the coverage), so alpha = 1 - T is taken from rgbaFloat() and quantised as
// the contract quantises every channel: floor(255 v + 0.5).
Rendered renderSweep(const Mesh& mesh, const zsweep::TransferFunction& tf, const zsweep::Camera& cam,
                     const zsweep::RenderOptions& opt);

}  // namespace zstest
