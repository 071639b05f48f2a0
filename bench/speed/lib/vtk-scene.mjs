// A vtk-anchor scene (its render.py options) as the rendering contract's
// camera and transfer function, so zsweep renders exactly what VTK's mappers do.
//
// Camera: render.py calls ResetCamera() on the mesh bounds, then Azimuth,
// Elevation, OrthogonalizeViewUp, Roll and Zoom (or takes position/focal point/
// view up as given), and turns the camera by Azimuth(rotate) before every frame
// after the first. The functions below follow vtkRenderer::ResetCamera and
// vtkCamera (VTK 9.7) step by step; run.mjs checks the result against the final
// camera VTK records in result.json.
//
// Transfer function: render.py maps a normalised s to min + s (max - min) over
// the scalar's data range (unless "absolute"), and VTK's mappers use the
// opacity as an attenuation per ScalarOpacityUnitDistance:
// tau(s) = opacity(s) / unit_distance per world unit, alpha = 1 - exp(-int tau).
// Colour and opacity are piecewise linear in s and clamped beyond the ends, as
// in the contract. So a point [s, r, g, b, a] becomes [x(s), r, g, b, a / D].

const rad = (d) => (d * Math.PI) / 180;
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => scale(a, 1 / Math.hypot(a[0], a[1], a[2]));

/** Rotation of v by angle degrees about axis (right-handed), as vtkTransform::RotateWXYZ. */
function rotate(v, angleDeg, axis) {
  const k = norm(axis);
  const c = Math.cos(rad(angleDeg));
  const s = Math.sin(rad(angleDeg));
  return add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
}

class VtkCamera {
  constructor() {
    this.position = [0, 0, 1];
    this.focal = [0, 0, 0];
    this.up = [0, 1, 0];
    this.viewAngle = 30;
    this.parallel = false;
    this.parallelScale = 1;
  }
  /** Direction of projection. */
  dop() {
    return norm(sub(this.focal, this.position));
  }
  /** Rows of the view matrix: sideways (right) and the orthogonalised up. */
  basis() {
    const d = this.dop();
    const right = norm(cross(d, this.up));
    return { right, up: norm(cross(right, d)), dop: d };
  }
  azimuth(angle) {
    this.position = add(this.focal, rotate(sub(this.position, this.focal), angle, this.up));
  }
  elevation(angle) {
    // About -(first row of the view matrix), centred at the focal point; view up kept.
    const axis = scale(this.basis().right, -1);
    this.position = add(this.focal, rotate(sub(this.position, this.focal), angle, axis));
  }
  orthogonalizeViewUp() {
    this.up = this.basis().up;
  }
  zoom(amount) {
    if (this.parallel) this.parallelScale /= amount;
    else this.viewAngle /= amount;
  }
}

/** vtkRenderer::ResetCamera(bounds) for a camera at its defaults (view plane normal +z). */
function resetCamera(cam, bounds, aspect) {
  const vn = norm(sub(cam.position, cam.focal));
  const center = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2];
  const w1 = bounds[1] - bounds[0];
  const w2 = bounds[3] - bounds[2];
  const w3 = bounds[5] - bounds[4];
  let radius = w1 * w1 + w2 * w2 + w3 * w3;
  radius = radius === 0 ? 1 : radius;
  radius = Math.sqrt(radius) * 0.5;
  let angle = rad(cam.viewAngle);
  if (aspect < 1) angle = 2 * Math.atan(Math.tan(angle * 0.5) * aspect);
  const distance = radius / Math.sin(angle * 0.5);
  if (Math.abs(dot(cam.up, vn)) > 0.999) cam.up = [-cam.up[2], cam.up[0], cam.up[1]];
  cam.focal = center;
  cam.position = add(center, scale(vn, distance));
  cam.parallelScale = radius;
}

/**
 * The camera of every frame, as render.py sets it up: spec is its camera JSON,
 * bounds the mesh's [xmin xmax ymin ymax zmin zmax], frames and rotate as its
 * --frames and --rotate.
 */
export function vtkCameraFrames(spec, bounds, size, frames, rotateDeg) {
  const cam = new VtkCamera();
  if (spec.parallel) cam.parallel = true;
  if (spec.view_angle !== undefined) cam.viewAngle = Number(spec.view_angle);
  resetCamera(cam, bounds, size[0] / size[1]);
  if (spec.position) {
    cam.position = [...spec.position];
    cam.focal = [...(spec.focal_point ?? spec.focal ?? [0, 0, 0])];
    cam.up = [...(spec.view_up ?? spec.up ?? [0, 1, 0])];
    if (spec.parallel_scale !== undefined) cam.parallelScale = Number(spec.parallel_scale);
  } else {
    cam.azimuth(Number(spec.azimuth ?? 0));
    cam.elevation(Number(spec.elevation ?? 0));
    cam.orthogonalizeViewUp();
    // Roll is not reproduced (no scene here uses it): refuse rather than guess its sign.
    if (spec.roll !== undefined) throw new Error('vtkCameraFrames: "roll" is not supported');
  }
  if (spec.zoom !== undefined) cam.zoom(Number(spec.zoom));
  const out = [];
  for (let i = 0; i < frames; i++) {
    if (i > 0 && rotateDeg) cam.azimuth(rotateDeg);
    out.push({
      vtk: { position: [...cam.position], focal_point: [...cam.focal], view_up: [...cam.up], view_angle: cam.viewAngle },
      camera: toContractCamera(cam, size),
    });
  }
  return out;
}

/** The contract's camera for a VTK camera: VTK's view angle is vertical, as fovy. */
function toContractCamera(cam, size) {
  const base = { eye: [...cam.position], target: [...cam.focal], up: [...cam.up] };
  if (cam.parallel) return { ...base, projection: 'orthographic', height: 2 * cam.parallelScale };
  // Aspect >= 1 here (VTK's view angle is then the vertical one, as fovy).
  if (size[0] < size[1]) throw new Error('vtkCameraFrames: portrait images are not supported');
  return { ...base, projection: 'perspective', fovy: cam.viewAngle };
}

/** render.py's TF (normalised over range, or absolute) as the contract's TF, tau = opacity / unitDistance. */
export function vtkTransferFunction(tfJson, dataRange, unitDistance) {
  const range = tfJson.range ?? dataRange;
  const absolute = Boolean(tfJson.absolute);
  const pts = tfJson.points.map(([s, r, g, b, a]) => [absolute ? s : range[0] + s * (range[1] - range[0]), r, g, b, a]);
  pts.sort((p, q) => p[0] - q[0]);
  return {
    range,
    pointsScalarSpace: pts,
    contract: { points: pts.map(([x, r, g, b, a]) => [x, r, g, b, a / unitDistance]), scale: 1 },
  };
}

/** Largest difference between our final-frame camera and the one VTK recorded (position, focal point, view up, angle). */
export function cameraDeviation(ours, vtkRecorded) {
  const d = (a, b) => Math.max(...a.map((v, i) => Math.abs(v - b[i])));
  return Math.max(
    d(ours.position, vtkRecorded.position),
    d(ours.focal_point, vtkRecorded.focal_point),
    d(ours.view_up, vtkRecorded.view_up),
    Math.abs(ours.view_angle - vtkRecorded.view_angle),
  );
}
