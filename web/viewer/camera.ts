/** Camera math for the viewer: framing the mesh bounds and the orbit / pan / zoom
 *  moves of the interaction. Pure functions over the contract's camera JSON. */
import { add, cross, mul, norm, normalize, rotateAbout, sub } from '../core/camera';
import type { Vec3 } from '../core/camera';
// frameBounds lives in core/ so that the command line frames a mesh as the viewer does.
export { DEFAULT_VIEW, frameBounds } from '../core/camera';
export type { Bounds, FrameOptions, Vec3 } from '../core/camera';
import type { CameraJSON } from '../core/types';

/** The contract's camera frame: forward, right, and the orthogonalised up'. */
export function cameraFrame(c: CameraJSON): { forward: Vec3; right: Vec3; up: Vec3; distance: number } {
  const toTarget = sub(c.target, c.eye);
  const forward = normalize(toTarget);
  const right = normalize(cross(forward, c.up));
  return { forward, right, up: cross(right, forward), distance: norm(toTarget) };
}

const rotate = rotateAbout;

/** Orbits the eye about the target: dx turns about up', dy about right (radians). */
export function orbit(c: CameraJSON, dx: number, dy: number): CameraJSON {
  const f = cameraFrame(c);
  let offset = sub(c.eye, c.target);
  let up: Vec3 = f.up;
  offset = rotate(offset, f.up, -dx);
  const right = rotate(f.right, f.up, -dx);
  offset = rotate(offset, right, -dy);
  up = rotate(up, right, -dy);
  return { ...c, eye: add(c.target, offset), up };
}

/** World units per pixel at the target depth, for an image of H rows. */
export function worldPerPixel(c: CameraJSON, imageHeight: number): number {
  if (c.projection === 'orthographic') return c.height / imageHeight;
  const d = cameraFrame(c).distance;
  return (2 * d * Math.tan((c.fovy * Math.PI) / 360)) / imageHeight;
}

/** Moves eye and target together so the scene follows the pointer by (dx, dy) pixels (y down). */
export function pan(c: CameraJSON, dxPixels: number, dyPixels: number, imageHeight: number): CameraJSON {
  const f = cameraFrame(c);
  const k = worldPerPixel(c, imageHeight);
  const shift = add(mul(f.right, -dxPixels * k), mul(f.up, dyPixels * k));
  return { ...c, eye: add(c.eye, shift), target: add(c.target, shift), up: f.up };
}

/** Zooms by factor (> 1 closer): perspective moves the eye, orthographic shrinks the height. */
export function zoom(c: CameraJSON, factor: number): CameraJSON {
  if (!(factor > 0) || !Number.isFinite(factor)) return c;
  if (c.projection === 'orthographic') return { ...c, height: c.height / factor };
  const offset = mul(sub(c.eye, c.target), 1 / factor);
  return { ...c, eye: add(c.target, offset) };
}
