/** Camera moves shared by the command line, the viewer and the benchmarks. */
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
  const r = rotateAbout(v, k, (deg * Math.PI) / 180);
  return { ...c, eye: [c.target[0] + r[0], c.target[1] + r[1], c.target[2] + r[2]] };
}
