// One frame of ZSweep: vertices in depth order, faces projected at their
// nearest vertex into per-pixel sorted lists, delayed compositing up to the
// sweep plane (z-target and list-length threshold K), then the framebuffer.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "integrate/integrate.h"
#include "mesh/mesh.h"
#include "sweep/pixel_lists.h"
#include "sweep/raster.h"
#include "sweep/view.h"

namespace zsweep {

class Sweep {
 public:
  void meshChanged() { prev_order_.clear(); }
  void render(const Mesh& mesh, const TFTable& tf, const View& view, const RenderOptions& opt, RenderStats* stats);
  void releaseFrame();
  const uint8_t* rgba8() const { return rgba8_.empty() ? nullptr : rgba8_.data(); }
  const float* rgbaFloat() const { return rgbaf_.empty() ? nullptr : rgbaf_.data(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct ClipVertex {
    glm::dvec3 q;  // view space
    double s;
  };
  void transformVertices(const Mesh& mesh, const View& view);
  void sortVertices(bool reuse, RenderStats* stats);
  void setupPerspective(const Mesh& mesh, const View& view);
  void projectTriangle(const uint32_t t[3], uint32_t boundary);
  void projectClipped(const uint32_t t[3], uint32_t boundary);
  void rasterize(const RasterVertex rv[3], uint32_t boundary, double smin, double smax);
  uint32_t composite(double zlimit, bool final);
  void seedEyeCell(const Mesh& mesh, const View& view);
  void writeFramebuffer(const RenderOptions& opt);

  // Per frame.
  const Mesh* mesh_ = nullptr;
  const TFTable* tf_ = nullptr;
  const View* view_ = nullptr;
  Integrator integrator_ = Integrator::Exact;
  int width_ = 0, height_ = 0;
  double zn_ = 0;  // perspective near plane (view depth), chosen so no face is lost
  std::vector<glm::dvec3> vq_;  // view-space vertices
  std::vector<double> sx_, sy_;
  std::vector<uint8_t> simple_;  // vertex projects directly (in front, inside guard band)
  std::vector<uint32_t> order_, rank_, prev_order_;
  std::vector<double> keys_;
  PixelLists lists_;
  RenderStats* stats_ = nullptr;
  uint32_t k_ = 16;
  bool k_trigger_ = false;
  std::vector<uint8_t> rgba8_;
  std::vector<float> rgbaf_;
};

}  // namespace zsweep
