#include "sweep/view.h"

#include <cmath>

namespace zsweep {

Status makeView(const Camera& cam, int width, int height, View* out) {
  auto bad = [](const char* m) { return Status::error(StatusCode::InvalidCamera, m); };
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(cam.eye[k]) || !std::isfinite(cam.target[k]) || !std::isfinite(cam.up[k]))
      return bad("camera eye, target and up must be finite");
    if (std::fabs(cam.eye[k]) > 1e100 || std::fabs(cam.target[k]) > 1e100 || std::fabs(cam.up[k]) > 1e100)
      return bad("camera eye, target and up must lie within +-1e100");
  }
  glm::dvec3 eye(cam.eye[0], cam.eye[1], cam.eye[2]);
  glm::dvec3 target(cam.target[0], cam.target[1], cam.target[2]);
  glm::dvec3 up(cam.up[0], cam.up[1], cam.up[2]);
  glm::dvec3 f = target - eye;
  double fl = glm::length(f);
  if (!(fl > 0) || !std::isfinite(fl)) return bad("camera eye and target coincide");
  f /= fl;
  double ul = glm::length(up);
  if (!(ul > 0)) return bad("camera up vector is zero");
  glm::dvec3 r = glm::cross(f, up / ul);
  double rl = glm::length(r);
  if (!(rl > 1e-12)) return bad("camera up vector is parallel to the view direction");
  r /= rl;
  View v;
  v.eye = eye;
  v.forward = f;
  v.right = r;
  v.up = glm::cross(r, f);
  v.width = width;
  v.height = height;
  v.half_w = width * 0.5;
  v.half_h = height * 0.5;
  const double aspect = double(width) / double(height);
  if (cam.projection == Projection::Orthographic) {
    if (!(cam.height > 0) || !std::isfinite(cam.height)) return bad("orthographic camera height must be positive");
    v.perspective = false;
    v.scale = height / cam.height;  // = width / (height_world * aspect)
    (void)aspect;
  } else if (cam.projection == Projection::Perspective) {
    if (!(cam.fovy >= 1e-6 && cam.fovy < 180)) return bad("perspective fovy must be in [1e-6, 180) degrees");
    v.perspective = true;
    double t = std::tan(cam.fovy * M_PI / 360.0);
    v.focal = height / (2.0 * t);
  } else {
    return bad("camera projection must be orthographic or perspective");
  }
  *out = v;
  return Status::success();
}

}  // namespace zsweep
