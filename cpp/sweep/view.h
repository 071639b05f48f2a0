// The camera of the contract turned into a view frame and a projection to
// pixel coordinates (x right, y down, pixel centres at i + 0.5).
#pragma once

#include <glm/glm.hpp>

#include "zsweep/zsweep.h"

namespace zsweep {

struct View {
  glm::dvec3 eye, right, up, forward;
  glm::dvec3 target;  // the camera's, on the view axis
  bool perspective = false;
  int width = 0, height = 0;
  double half_w = 0, half_h = 0;
  // Orthographic: px = half_w + X * scale, py = half_h - Y * scale.
  // Perspective:  px = half_w + focal * X / Z, py = half_h - focal * Y / Z.
  double scale = 0, focal = 0;

  glm::dvec3 toView(const double* p) const {
    glm::dvec3 d(p[0] - eye.x, p[1] - eye.y, p[2] - eye.z);
    return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, forward)};
  }
  // Screen position of a view-space point (perspective: Z > 0 required).
  void toScreen(const glm::dvec3& q, double* px, double* py) const {
    if (perspective) {
      double iz = focal / q.z;
      *px = half_w + q.x * iz;
      *py = half_h - q.y * iz;
    } else {
      *px = half_w + q.x * scale;
      *py = half_h - q.y * scale;
    }
  }
  // Path length per unit of view depth along the ray of pixel (ix, iy).
  double depthToPath(int ix, int iy) const {
    if (!perspective) return 1.0;
    double xs = (ix + 0.5 - half_w) / focal, ys = (iy + 0.5 - half_h) / focal;
    return std::sqrt(1.0 + xs * xs + ys * ys);
  }
};

Status makeView(const Camera& cam, int width, int height, View* out);

// Orthographic rays depend on the eye only through t > 0: an eye behind the
// whole mesh (bounds: xmin xmax ymin ymax zmin zmax) is moved along the view
// axis to just outside the mesh's bounding sphere, so an eye 1e16 away gives
// the near eye's image (view-space depths of the mesh keep their precision).
// Eyes that may see only part of the mesh, and perspective views, stay.
void nearOrthographicEye(const double bounds[6], View* v);

}  // namespace zsweep
