/**
 * Checks of everything that crosses into the WASM core, done in TS first so a
 * mistake is reported as a ZSweepError that names the field (and index) at
 * fault. The core validates again, by the same rules and the same LIMITS
 * (abi.ts, checked against the module's); these checks only make errors
 * clearer and keep malformed data (wrong array types, NaN) from reaching it.
 */
import { LIMITS } from './abi';
import { ZSweepError, type ZSweepErrorCode } from './errors';
import type { CameraJSON, MeshData, RenderOptions, TransferFunctionJSON } from './types';

function describe(v: unknown): string {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of length ${v.length}`;
  if (typeof v === 'number') return String(v);
  if (typeof v === 'string') return JSON.stringify(v.length > 40 ? v.slice(0, 40) + '...' : v);
  if (ArrayBuffer.isView(v)) return `a ${Object.prototype.toString.call(v).slice(8, -1)}`;
  return typeof v;
}

function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function finiteNumber(code: ZSweepErrorCode, name: string, v: unknown): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) {
    throw new ZSweepError(code, `${name} must be a finite number, got ${describe(v)}`);
  }
  return v;
}

function vec3(code: ZSweepErrorCode, name: string, v: unknown): [number, number, number] {
  if (!Array.isArray(v) || v.length !== 3) {
    throw new ZSweepError(code, `${name} must be an array of 3 numbers, got ${describe(v)}`);
  }
  return [finiteNumber(code, `${name}[0]`, v[0]), finiteNumber(code, `${name}[1]`, v[1]), finiteNumber(code, `${name}[2]`, v[2])];
}

/**
 * Validates the contract's transfer-function JSON ({ points: [[s, r, g, b, tau], ...],
 * scale? }) and returns a clean copy. Throws INVALID_TRANSFER_FUNCTION naming the
 * field and index at fault. Unknown keys are ignored (room for metadata).
 */
export function parseTransferFunction(json: unknown): TransferFunctionJSON {
  const code = 'INVALID_TRANSFER_FUNCTION';
  if (!isRecord(json)) {
    throw new ZSweepError(code, `transfer function must be an object, got ${describe(json)}`);
  }
  const pts = json.points;
  if (!Array.isArray(pts) || pts.length === 0) {
    throw new ZSweepError(code, `transfer function "points" must be a non-empty array, got ${describe(pts)}`);
  }
  if (pts.length > LIMITS.maxTransferFunctionPoints) {
    // Exact integration walks every point a ray segment crosses: the cost grows with the count.
    throw new ZSweepError(
      code,
      `transfer function has ${pts.length} points, more than the limit of ${LIMITS.maxTransferFunctionPoints}`,
    );
  }
  const names = ['s', 'r', 'g', 'b', 'tau'];
  const points: [number, number, number, number, number][] = [];
  for (let i = 0; i < pts.length; i++) {
    const p = pts[i];
    if (!Array.isArray(p) || p.length !== 5) {
      throw new ZSweepError(code, `transfer function points[${i}] must be [s, r, g, b, tau], got ${describe(p)}`);
    }
    const q = p.map((v, k) => finiteNumber(code, `transfer function points[${i}][${k}] (${names[k]})`, v)) as [
      number,
      number,
      number,
      number,
      number,
    ];
    for (let k = 1; k <= 3; k++) {
      if (q[k] < 0 || q[k] > 1) {
        throw new ZSweepError(code, `transfer function points[${i}][${k}] (${names[k]}) must be in [0, 1], got ${q[k]}`);
      }
    }
    if (q[4] < 0) {
      throw new ZSweepError(code, `transfer function points[${i}][4] (tau) must be >= 0, got ${q[4]}`);
    }
    if (i > 0 && q[0] < points[i - 1][0]) {
      throw new ZSweepError(
        code,
        `transfer function points must be sorted by s: points[${i}] has s = ${q[0]} < points[${i - 1}] s = ${points[i - 1][0]}`,
      );
    }
    points.push(q);
  }
  const out: TransferFunctionJSON = { points };
  if (json.scale !== undefined) {
    const scale = finiteNumber(code, 'transfer function "scale"', json.scale);
    if (scale < 0) throw new ZSweepError(code, `transfer function "scale" must be >= 0, got ${scale}`);
    out.scale = scale;
  }
  return out;
}

/** A camera position within the core's +-LIMITS.maxCoordinate. */
function position(code: ZSweepErrorCode, name: string, v: unknown): [number, number, number] {
  const p = vec3(code, name, v);
  p.forEach((x, i) => {
    if (Math.abs(x) > LIMITS.maxCoordinate) {
      throw new ZSweepError(code, `${name}[${i}] = ${x} is beyond the supported +-${LIMITS.maxCoordinate}`);
    }
  });
  return p;
}

/**
 * Validates the contract's camera JSON and returns a clean copy. Throws
 * INVALID_CAMERA naming the field at fault (also for eye == target or up
 * parallel to the view direction, which leave the image undefined). The rules
 * are the core's (cpp/sweep/view.cpp makeView); only render() judges a camera
 * against the mesh (an orthographic pixel below LIMITS.minOrthoPixel of its size).
 */
export function parseCamera(json: unknown): CameraJSON {
  const code = 'INVALID_CAMERA';
  if (!isRecord(json)) throw new ZSweepError(code, `camera must be an object, got ${describe(json)}`);
  const eye = position(code, 'camera "eye"', json.eye);
  const target = position(code, 'camera "target"', json.target);
  const up = position(code, 'camera "up"', json.up);
  const f = [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]];
  const fl = Math.hypot(f[0], f[1], f[2]);
  if (!(fl > 0) || !Number.isFinite(fl)) throw new ZSweepError(code, 'camera "eye" and "target" must differ');
  const ul = Math.hypot(up[0], up[1], up[2]); // hypot: no underflow, an up of length 1e-300 is a direction
  if (!(ul > 0)) throw new ZSweepError(code, 'camera "up" must be non-zero');
  const fn = f.map((v) => v / fl);
  const un = up.map((v) => v / ul);
  const c = [fn[1] * un[2] - fn[2] * un[1], fn[2] * un[0] - fn[0] * un[2], fn[0] * un[1] - fn[1] * un[0]];
  const sine = Math.hypot(c[0], c[1], c[2]);
  if (!(sine > LIMITS.minUpSine)) {
    throw new ZSweepError(
      code,
      `camera "up" must not be parallel to target - eye (sine of their angle ${sine}, at most ${LIMITS.minUpSine})`,
    );
  }
  if (json.projection === 'orthographic') {
    const height = finiteNumber(code, 'camera "height"', json.height);
    if (!(height > 0)) throw new ZSweepError(code, `camera "height" must be > 0, got ${height}`);
    return { eye, target, up, projection: 'orthographic', height };
  }
  if (json.projection === 'perspective') {
    const fovy = finiteNumber(code, 'camera "fovy"', json.fovy);
    if (!(fovy >= LIMITS.minFovyDegrees && fovy < LIMITS.maxFovyDegrees)) {
      throw new ZSweepError(
        code,
        `camera "fovy" must be in [${LIMITS.minFovyDegrees}, ${LIMITS.maxFovyDegrees}) degrees, got ${fovy}`,
      );
    }
    return { eye, target, up, projection: 'perspective', fovy };
  }
  throw new ZSweepError(code, `camera "projection" must be "orthographic" or "perspective", got ${describe(json.projection)}`);
}

/** Vertex count per VTK cell type id the core renders. */
export const CELL_VERTEX_COUNT: Readonly<Record<number, number>> = { 10: 4, 12: 8, 13: 6, 14: 5 };

function typedArrayOf(v: unknown, tag: string): boolean {
  // toString tag, not instanceof: arrays that came from another realm (a worker) count too.
  return Object.prototype.toString.call(v) === `[object ${tag}]`;
}

/** Checks a MeshData before it crosses: types, lengths, finite values, ids in range. */
export function checkMesh(mesh: unknown): asserts mesh is MeshData {
  const code = 'INVALID_MESH';
  if (!isRecord(mesh)) throw new ZSweepError('INVALID_ARGUMENT', `mesh must be an object, got ${describe(mesh)}`);
  const fields: [string, string][] = [
    ['points', 'Float64Array'],
    ['scalars', 'Float32Array'],
    ['cellTypes', 'Uint8Array'],
    ['connectivity', 'Uint32Array'],
  ];
  for (const [name, tag] of fields) {
    if (!typedArrayOf(mesh[name], tag)) {
      throw new ZSweepError('INVALID_ARGUMENT', `mesh.${name} must be a ${tag}, got ${describe(mesh[name])}`);
    }
  }
  const points = mesh.points as Float64Array;
  const scalars = mesh.scalars as Float32Array;
  const cellTypes = mesh.cellTypes as Uint8Array;
  const conn = mesh.connectivity as Uint32Array;
  if (points.length % 3 !== 0) {
    throw new ZSweepError(code, `mesh.points length ${points.length} is not a multiple of 3`);
  }
  const n = points.length / 3;
  if (scalars.length !== n) {
    throw new ZSweepError(code, `mesh.scalars has ${scalars.length} values for ${n} points`);
  }
  if (n === 0 || cellTypes.length === 0) throw new ZSweepError(code, 'mesh has no points or no cells');
  if (n > 0xffffffff || cellTypes.length > 0xffffffff) throw new ZSweepError(code, 'mesh is too large');
  for (let i = 0; i < points.length; i++) {
    if (!Number.isFinite(points[i])) {
      throw new ZSweepError(code, `mesh.points[${i}] (point ${Math.floor(i / 3)}) is not finite: ${points[i]}`);
    }
  }
  for (let i = 0; i < n; i++) {
    if (!Number.isFinite(scalars[i])) throw new ZSweepError(code, `mesh.scalars[${i}] is not finite: ${scalars[i]}`);
  }
  let need = 0;
  for (let c = 0; c < cellTypes.length; c++) {
    const k = CELL_VERTEX_COUNT[cellTypes[c]];
    if (k === undefined) {
      throw new ZSweepError(code, `mesh.cellTypes[${c}] = ${cellTypes[c]} is not 10, 12, 13 or 14`);
    }
    need += k;
  }
  if (need !== conn.length) {
    throw new ZSweepError(code, `mesh.connectivity has ${conn.length} ids but the cell types need ${need}`);
  }
  for (let i = 0; i < conn.length; i++) {
    if (conn[i] >= n) {
      throw new ZSweepError(code, `mesh.connectivity[${i}] = ${conn[i]} is out of range (${n} points)`);
    }
  }
}

/** Merges a partial options object into the current one, validating each given field. */
export function mergeOptions(current: RenderOptions, partial: unknown): RenderOptions {
  const code = 'INVALID_ARGUMENT';
  if (!isRecord(partial)) throw new ZSweepError(code, `options must be an object, got ${describe(partial)}`);
  const out: RenderOptions = { ...current, background: [...current.background] };
  const known = new Set([
    'width',
    'height',
    'integrator',
    'background',
    'initialK',
    'reuseOrder',
    'threads',
    'skipInvisible',
    'memoryBudgetBytes',
  ]);
  for (const key of Object.keys(partial)) {
    if (!known.has(key)) throw new ZSweepError(code, `unknown render option "${key}"`);
  }
  // threads beyond what the module has are capped by it, not refused.
  const most = { width: LIMITS.maxImageSize, height: LIMITS.maxImageSize, initialK: LIMITS.maxInitialK, threads: 0x7fffffff };
  for (const key of ['width', 'height', 'initialK', 'threads'] as const) {
    const v = partial[key];
    if (v === undefined) continue;
    if (typeof v !== 'number' || !Number.isInteger(v) || v < 1 || v > most[key]) {
      throw new ZSweepError(code, `option "${key}" must be an integer from 1 to ${most[key]}, got ${describe(v)}`);
    }
    out[key] = v;
  }
  if (partial.integrator !== undefined) {
    if (partial.integrator !== 'exact' && partial.integrator !== 'paper' && partial.integrator !== 'table') {
      throw new ZSweepError(code, `option "integrator" must be "exact", "paper" or "table", got ${describe(partial.integrator)}`);
    }
    out.integrator = partial.integrator;
  }
  if (partial.background !== undefined) {
    const bg = vec3(code, 'option "background"', partial.background);
    bg.forEach((v, i) => {
      if (v < 0 || v > 1) throw new ZSweepError(code, `option "background"[${i}] must be in [0, 1], got ${v}`);
    });
    out.background = bg;
  }
  if (partial.reuseOrder !== undefined) {
    if (typeof partial.reuseOrder !== 'boolean') {
      throw new ZSweepError(code, `option "reuseOrder" must be a boolean, got ${describe(partial.reuseOrder)}`);
    }
    out.reuseOrder = partial.reuseOrder;
  }
  if (partial.skipInvisible !== undefined) {
    if (typeof partial.skipInvisible !== 'boolean') {
      throw new ZSweepError(code, `option "skipInvisible" must be a boolean, got ${describe(partial.skipInvisible)}`);
    }
    out.skipInvisible = partial.skipInvisible;
  }
  if (partial.memoryBudgetBytes !== undefined) {
    const v = partial.memoryBudgetBytes;
    if (typeof v !== 'number' || !Number.isFinite(v) || v < 0) {
      throw new ZSweepError(code, `option "memoryBudgetBytes" must be a finite number >= 0, got ${describe(v)}`);
    }
    out.memoryBudgetBytes = v;
  }
  return out;
}
