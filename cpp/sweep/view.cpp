#include "sweep/view.h"

#include <algorithm>
#include <cmath>

#include "mesh/mesh.h"

namespace zsweep {

namespace {

// |v| without underflow: an up vector of length 1e-300 is not zero.
double scaledLength(const glm::dvec3& v) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  return m > 0 ? m * glm::length(v / m) : 0.0;
}

}  // namespace

Status makeView(const Camera& cam, int width, int height, View* out) {
  auto bad = [](const std::string& m) { return Status::error(StatusCode::InvalidCamera, m); };
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(cam.eye[k]) || !std::isfinite(cam.target[k]) || !std::isfinite(cam.up[k]))
      return bad("camera eye, target and up must be finite");
    if (std::fabs(cam.eye[k]) > limits::maxCoordinate || std::fabs(cam.target[k]) > limits::maxCoordinate ||
        std::fabs(cam.up[k]) > limits::maxCoordinate)
      return bad("camera eye, target and up must lie within +-" + fmtG(limits::maxCoordinate));
  }
  glm::dvec3 eye(cam.eye[0], cam.eye[1], cam.eye[2]);
  glm::dvec3 target(cam.target[0], cam.target[1], cam.target[2]);
  glm::dvec3 up(cam.up[0], cam.up[1], cam.up[2]);
  glm::dvec3 f = target - eye;
  double fl = scaledLength(f);
  if (!(fl > 0) || !std::isfinite(fl)) return bad("camera eye and target coincide");
  f /= fl;
  double ul = scaledLength(up);
  if (!(ul > 0)) return bad("camera up vector is zero");
  glm::dvec3 r = glm::cross(f, up / ul);
  double rl = glm::length(r);
  if (!(rl > limits::minUpSine))
    return bad("camera up vector is parallel to the view direction (sine of their angle " + fmtG(rl) + ", at most " +
               fmtG(limits::minUpSine) + ")");
  r /= rl;
  View v;
  v.eye = eye;
  v.target = target;
  v.forward = f;
  v.right = r;
  v.up = glm::cross(r, f);
  v.width = width;
  v.height = height;
  v.half_w = width * 0.5;
  v.half_h = height * 0.5;
  if (cam.projection == Projection::Orthographic) {
    if (!(cam.height > 0) || !std::isfinite(cam.height))
      return bad("orthographic camera height must be positive and finite (got " + fmtG(cam.height) + ")");
    v.perspective = false;
    v.scale = height / cam.height;  // = width / (height_world * aspect)
  } else if (cam.projection == Projection::Perspective) {
    if (!(cam.fovy >= limits::minFovyDegrees && cam.fovy < limits::maxFovyDegrees))
      return bad("perspective fovy must be in [" + fmtG(limits::minFovyDegrees) + ", " + fmtG(limits::maxFovyDegrees) +
                 ") degrees (got " + fmtG(cam.fovy) + ")");
    v.perspective = true;
    double t = std::tan(cam.fovy * M_PI / 360.0);
    v.focal = height / (2.0 * t);
  } else {
    return bad("camera projection must be orthographic or perspective");
  }
  *out = v;
  return Status::success();
}

void nearOrthographicEye(const double bounds[6], View* v) {
  if (v->perspective) return;
  const glm::dvec3 lo(bounds[0], bounds[2], bounds[4]), hi(bounds[1], bounds[3], bounds[5]);
  const glm::dvec3 c = (lo + hi) * 0.5;
  const double radius = 0.5 * glm::length(hi - lo);
  if (!(radius > 0)) return;
  // The near eye: on the view axis, which passes through the target exactly
  // (the eye, far away, is where the rounded direction misses it most), a
  // hundredth of the radius outside the bounding sphere of the mesh's box.
  const double back = 1.01 * radius - glm::dot(c - v->target, v->forward);
  // Only an eye at or behind it: a nearer eye may cut the mesh with t > 0.
  if (!(glm::dot(v->target - v->eye, v->forward) >= back)) return;
  v->eye = v->target - v->forward * back;
}

}  // namespace zsweep
