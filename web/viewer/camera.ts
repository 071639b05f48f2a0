/** Camera math for the viewer: framing the mesh bounds and the orbit / pan / zoom
 *  moves of the interaction. Pure functions over the contract's camera JSON. */
import { rotateAbout } from '../core/camera';
import type { CameraJSON } from '../core/types';

export type Vec3 = [number, number, number];
export type Bounds = [number, number, number, number, number, number];

const sub = (a: readonly number[], b: readonly number[]): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a: readonly number[], b: readonly number[]): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (a: readonly number[], k: number): Vec3 => [a[0] * k, a[1] * k, a[2] * k];
const dot = (a: readonly number[], b: readonly number[]): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: readonly number[], b: readonly number[]): Vec3 => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
const norm = (a: readonly number[]): number => Math.hypot(a[0], a[1], a[2]);
const normalize = (a: readonly number[]): Vec3 => mul(a, 1 / norm(a));

/** The contract's camera frame: forward, right, and the orthogonalised up'. */
export function cameraFrame(c: CameraJSON): { forward: Vec3; right: Vec3; up: Vec3; distance: number } {
  const toTarget = sub(c.target, c.eye);
  const forward = normalize(toTarget);
  const right = normalize(cross(forward, c.up));
  return { forward, right, up: cross(right, forward), distance: norm(toTarget) };
}

const rotate = rotateAbout;

/** Default view direction (from the target towards the eye) and up of resetCamera. */
export const DEFAULT_VIEW = { direction: [1, -1.4, 0.9] as Vec3, up: [0, 0, 1] as Vec3 };

export interface FrameOptions {
  /** From the target towards the eye. */
  direction?: readonly number[];
  up?: readonly number[];
  projection?: 'perspective' | 'orthographic';
  fovy?: number;
  /** Image aspect W / H, so the mesh fits horizontally too. */
  aspect?: number;
  /** Extra room around the bounding sphere (1 = tight). */
  margin?: number;
}

const center0 = (b: Bounds, i: number) => (b[i] + b[i + 1]) / 2;

/** A camera that looks at the centre of the bounds and fits the eight box corners into the
 *  image (tighter than the bounding sphere for long or flat meshes). */
export function frameBounds(bounds: Bounds, opts: FrameOptions = {}): CameraJSON {
  const center: Vec3 = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2];
  // A box of no size (all points in one place) is framed as if it were a unit cube.
  const radius = 0.5 * Math.hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]) || 0.5;
  if (!(bounds[1] > bounds[0] || bounds[3] > bounds[2] || bounds[5] > bounds[4])) {
    bounds = [center0(bounds, 0) - 0.5, center0(bounds, 0) + 0.5, center0(bounds, 2) - 0.5, center0(bounds, 2) + 0.5, center0(bounds, 4) - 0.5, center0(bounds, 4) + 0.5];
  }
  const aspect = opts.aspect ?? 1;
  const margin = opts.margin ?? 1.05;
  let dir = normalize(opts.direction ?? DEFAULT_VIEW.direction);
  if (!Number.isFinite(dir[0])) dir = normalize(DEFAULT_VIEW.direction);
  let up: readonly number[] = opts.up ?? DEFAULT_VIEW.up;
  // An up parallel to the view direction has no frame; pick another axis.
  if (norm(cross(dir, up)) < 1e-6 * norm(up)) up = Math.abs(dir[1]) < 0.9 ? [0, 1, 0] : [1, 0, 0];
  const right = normalize(cross(mul(dir, -1), up));
  const upOrtho = cross(right, mul(dir, -1));
  // Box corners in the view frame: x right, y up, z towards the eye.
  const corners: Vec3[] = [];
  for (const x of [bounds[0], bounds[1]])
    for (const y of [bounds[2], bounds[3]])
      for (const z of [bounds[4], bounds[5]]) {
        const p = sub([x, y, z], center);
        corners.push([dot(p, right), dot(p, upOrtho), dot(p, dir)]);
      }
  const projection = opts.projection ?? 'perspective';
  if (projection === 'orthographic') {
    let half = 1e-12;
    for (const [x, y] of corners) half = Math.max(half, Math.abs(y), Math.abs(x) / aspect);
    const height = 2 * half * margin;
    return { eye: add(center, mul(dir, 2 * radius)), target: center, up: [...up], projection, height };
  }
  const fovy = opts.fovy ?? 30;
  const tanY = Math.tan((fovy * Math.PI) / 360) / margin;
  const tanX = tanY * aspect;
  // Each corner must lie inside the frustum: |x| <= (d - z) tanX and |y| <= (d - z) tanY.
  let distance = 0;
  for (const [x, y, z] of corners) distance = Math.max(distance, z + Math.abs(x) / tanX, z + Math.abs(y) / tanY);
  // Keep the eye outside the box so nothing of the mesh is behind it.
  distance = Math.max(distance, 1.01 * Math.max(...corners.map((c) => c[2])));
  return { eye: add(center, mul(dir, distance)), target: center, up: [...up], projection, fovy };
}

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
