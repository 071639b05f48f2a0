/** Camera moves shared by the command line, the viewer and the benchmarks, and the default
 *  camera framing a mesh's bounds (the viewer's resetCamera, the CLI without --camera). */
import { LIMITS } from './abi';
import { ZSweepError } from './errors';
import type { CameraJSON } from './types';

/** Rotates v about the unit axis k by angle radians (Rodrigues). */
export function rotateAbout(v: readonly number[], k: readonly number[], angle: number): [number, number, number] {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
  const kxv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
  return [0, 1, 2].map((i) => v[i] * c + kxv[i] * s + k[i] * kv * (1 - c)) as [number, number, number];
}

/** The camera turned by deg degrees about its target, around its (normalized) up vector. */
export function rotateCamera(c: CameraJSON, deg: number): CameraJSON {
  const ul = Math.hypot(c.up[0], c.up[1], c.up[2]);
  const k = c.up.map((v) => v / ul);
  const v = [c.eye[0] - c.target[0], c.eye[1] - c.target[1], c.eye[2] - c.target[2]];
  if (!Number.isFinite(deg)) {
    throw new ZSweepError('INVALID_ARGUMENT', `a rotation must be a finite number of degrees, got ${deg}`);
  }
  // Whole turns off first: 1e308 degrees in radians overflows to Infinity (and NaN eyes).
  const r = rotateAbout(v, k, ((deg % 360) * Math.PI) / 180);
  return { ...c, eye: [c.target[0] + r[0], c.target[1] + r[1], c.target[2] + r[2]] };
}

export type Vec3 = [number, number, number];
export type Bounds = [number, number, number, number, number, number];

export const sub = (a: readonly number[], b: readonly number[]): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const add = (a: readonly number[], b: readonly number[]): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const mul = (a: readonly number[], k: number): Vec3 => [a[0] * k, a[1] * k, a[2] * k];
export const dot = (a: readonly number[], b: readonly number[]): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a: readonly number[], b: readonly number[]): Vec3 => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
export const norm = (a: readonly number[]): number => Math.hypot(a[0], a[1], a[2]);
export const normalize = (a: readonly number[]): Vec3 => mul(a, 1 / norm(a));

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

/** The farthest an eye at center + t dir (t >= 0) may go and stay within the core's coordinate
 *  limit, a little short of it so that rounding cannot cross it. */
function reach(center: Vec3, dir: Vec3): number {
  let t = Infinity;
  for (let i = 0; i < 3; i++) if (dir[i] !== 0) t = Math.min(t, (Math.sign(dir[i]) * LIMITS.maxCoordinate - center[i]) / dir[i]);
  return t * (1 - 1e-9);
}

/** A camera that looks at the centre of the bounds and fits the eight box corners into the
 *  image (tighter than the bounding sphere for long or flat meshes). Its eye stays within the
 *  core's +-LIMITS.maxCoordinate: a mesh so large that the perspective eye would pass it is
 *  framed orthographically, whose eye needs only be outside the bounding sphere (the core
 *  moves a far orthographic eye to there itself). */
export function frameBounds(bounds: Bounds, opts: FrameOptions = {}): CameraJSON {
  const center: Vec3 = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2];
  // A box of no size (all points in one place) is framed as if it were a unit cube.
  const radius = 0.5 * Math.hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]) || 0.5;
  if (!(bounds[1] > bounds[0] || bounds[3] > bounds[2] || bounds[5] > bounds[4])) {
    bounds = [
      center0(bounds, 0) - 0.5,
      center0(bounds, 0) + 0.5,
      center0(bounds, 2) - 0.5,
      center0(bounds, 2) + 0.5,
      center0(bounds, 4) - 0.5,
      center0(bounds, 4) + 0.5,
    ];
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
  const limit = reach(center, dir);
  const orthographic = (): CameraJSON => {
    let half = 1e-12;
    for (const [x, y] of corners) half = Math.max(half, Math.abs(y), Math.abs(x) / aspect);
    const height = 2 * half * margin;
    // Nearer than 1.01 radius only when the limit leaves no room: then the eye cuts the mesh.
    return {
      eye: add(center, mul(dir, Math.min(2 * radius, limit))),
      target: center,
      up: [...up],
      projection: 'orthographic',
      height,
    };
  };
  if (opts.projection === 'orthographic') return orthographic();
  const projection = 'perspective';
  const fovy = opts.fovy ?? 30;
  const tanY = Math.tan((fovy * Math.PI) / 360) / margin;
  const tanX = tanY * aspect;
  // Each corner must lie inside the frustum: |x| <= (d - z) tanX and |y| <= (d - z) tanY.
  let distance = 0;
  for (const [x, y, z] of corners) distance = Math.max(distance, z + Math.abs(x) / tanX, z + Math.abs(y) / tanY);
  // Keep the eye outside the box so nothing of the mesh is behind it.
  distance = Math.max(distance, 1.01 * Math.max(...corners.map((c) => c[2])));
  if (!(distance <= limit)) return orthographic();
  return { eye: add(center, mul(dir, distance)), target: center, up: [...up], projection, fovy };
}
