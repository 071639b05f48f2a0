/** Small scenes for the WASM tests, and the scene dump read by tests/native-render. */
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { CameraJSON, MeshData, RenderOptions, TransferFunctionJSON } from '../../web/core/types';

export const REPO = fileURLToPath(new URL('../../', import.meta.url));

function meshOf(points: number[], scalars: number[], cellTypes: number[], connectivity: number[]): MeshData {
  const p = new Float64Array(points);
  const b: [number, number, number, number, number, number] = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      b[2 * k] = Math.min(b[2 * k], p[i + k]);
      b[2 * k + 1] = Math.max(b[2 * k + 1], p[i + k]);
    }
  }
  const s = new Float32Array(scalars);
  const counts = { tetra: 0, pyramid: 0, wedge: 0, hexahedron: 0 };
  for (const t of cellTypes) {
    if (t === 10) counts.tetra++;
    if (t === 14) counts.pyramid++;
    if (t === 13) counts.wedge++;
    if (t === 12) counts.hexahedron++;
  }
  return {
    points: p,
    scalars: s,
    cellTypes: new Uint8Array(cellTypes),
    connectivity: new Uint32Array(connectivity),
    scalarRange: [Math.min(...scalars), Math.max(...scalars)],
    bounds: b,
    report: {
      format: 'toff',
      points: s.length,
      cells: cellTypes.length,
      cellCounts: counts,
      scalarName: 'scalar',
      availableScalars: ['scalar'],
      conversions: [],
      warnings: [],
    },
  };
}

/** The unit cube [0,1]^3 as one hexahedron (VTK order), scalar = x + y + z over 3. */
export function unitCube(): MeshData {
  const pts = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1];
  const sc: number[] = [];
  for (let i = 0; i < 8; i++) sc.push((pts[3 * i] + pts[3 * i + 1] + pts[3 * i + 2]) / 3);
  return meshOf(pts, sc, [12], [0, 1, 2, 3, 4, 5, 6, 7]);
}

/** One cell of each type (tet, pyramid, wedge, hex), side by side along x, plus a
 *  hexahedron split into 5 tetrahedra; scalars vary per point. */
export function mixedCells(): MeshData {
  const pts: number[] = [];
  const sc: number[] = [];
  const add = (x: number, y: number, z: number): number => {
    pts.push(x, y, z);
    sc.push(0.5 + 0.5 * Math.sin(1.3 * x + 2.1 * y + 0.7 * z));
    return sc.length - 1;
  };
  const types: number[] = [];
  const conn: number[] = [];
  // tetra at x in [0, 1]
  conn.push(add(0, 0, 0), add(1, 0, 0), add(0, 1, 0), add(0, 0, 1));
  types.push(10);
  // pyramid at x in [1.5, 2.5]: base quad then apex
  conn.push(add(1.5, 0, 0), add(2.5, 0, 0), add(2.5, 1, 0), add(1.5, 1, 0), add(2, 0.5, 1));
  types.push(14);
  // wedge at x in [3, 4]: triangle (0,1,2) at z = 0, (3,4,5) above it
  conn.push(add(3, 0, 0), add(4, 0, 0), add(3, 1, 0), add(3, 0, 1), add(4, 0, 1), add(3, 1, 1));
  types.push(13);
  // a slightly warped hexahedron at x in [4.5, 5.5]
  conn.push(add(4.5, 0, 0), add(5.5, 0, 0), add(5.5, 1, 0.1), add(4.5, 1, 0));
  conn.push(add(4.5, 0, 1), add(5.5, 0, 1.1), add(5.5, 1, 1), add(4.5, 1, 1));
  types.push(12);
  // a cube at x in [0, 1], y in [1.5, 2.5] split into 5 tetrahedra sharing faces
  const c = [
    add(0, 1.5, 0),
    add(1, 1.5, 0),
    add(1, 2.5, 0),
    add(0, 2.5, 0),
    add(0, 1.5, 1),
    add(1, 1.5, 1),
    add(1, 2.5, 1),
    add(0, 2.5, 1),
  ];
  for (const t of [
    [0, 1, 3, 4],
    [1, 2, 3, 6],
    [1, 4, 5, 6],
    [3, 4, 6, 7],
    [1, 3, 4, 6],
  ]) {
    conn.push(...t.map((k) => c[k]));
    types.push(10);
  }
  return meshOf(pts, sc, types, conn);
}

export const GRAY_TF: TransferFunctionJSON = {
  points: [
    [0, 0.2, 0.4, 1, 0.5],
    [0.5, 1, 1, 0.2, 2],
    [1, 1, 0.1, 0.1, 4],
  ],
};

/** A camera that frames bounds from direction dir (perspective or orthographic). */
export function frame(
  bounds: MeshData['bounds'],
  dir: [number, number, number],
  projection: 'orthographic' | 'perspective',
): CameraJSON {
  const c = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2];
  const r = Math.hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]) / 2;
  const l = Math.hypot(...dir);
  const d = projection === 'perspective' ? r / Math.sin((35 * Math.PI) / 360) : 3 * r;
  const eye = c.map((v, i) => v + (dir[i] / l) * d);
  const up: [number, number, number] = Math.abs(dir[1]) > 0.9 * l ? [0, 0, 1] : [0, 1, 0];
  return projection === 'perspective'
    ? { eye, target: c, up, projection, fovy: 35 }
    : { eye, target: c, up, projection, height: 2.1 * r };
}

/** The scene dump of tests/native-render/render_native.cpp (little-endian). */
export function dumpScene(mesh: MeshData, tf: TransferFunctionJSON, cam: CameraJSON, o: RenderOptions): Uint8Array {
  const np = mesh.scalars.length;
  const nc = mesh.cellTypes.length;
  const ns = mesh.connectivity.length;
  const nt = tf.points.length;
  const size = 8 + 16 + np * 24 + np * 4 + nc + ns * 4 + nt * 40 + 8 + 96 + 12 + 24 + 16;
  const buf = new ArrayBuffer(size);
  const dv = new DataView(buf);
  const u8 = new Uint8Array(buf);
  let p = 0;
  for (const ch of 'ZSSCENE1') u8[p++] = ch.charCodeAt(0);
  for (const v of [np, nc, ns, nt]) {
    dv.setUint32(p, v, true);
    p += 4;
  }
  const f64 = (v: number): void => {
    dv.setFloat64(p, v, true);
    p += 8;
  };
  const i32 = (v: number): void => {
    dv.setInt32(p, v, true);
    p += 4;
  };
  mesh.points.forEach(f64);
  mesh.scalars.forEach((v) => {
    dv.setFloat32(p, v, true);
    p += 4;
  });
  u8.set(mesh.cellTypes, p);
  p += nc;
  mesh.connectivity.forEach((v) => {
    dv.setUint32(p, v, true);
    p += 4;
  });
  tf.points.forEach((q) => q.forEach(f64));
  f64(tf.scale ?? 1);
  [...cam.eye, ...cam.target, ...cam.up].forEach(f64);
  f64(cam.projection === 'orthographic' ? 0 : 1);
  f64(cam.projection === 'orthographic' ? cam.height : 2);
  f64(cam.projection === 'perspective' ? cam.fovy : 30);
  i32(o.width);
  i32(o.height);
  i32(o.integrator === 'exact' ? 0 : 1);
  o.background.forEach(f64);
  i32(o.initialK);
  i32(o.reuseOrder ? 1 : 0);
  i32(o.threads ?? 1);
  i32(o.skipInvisible === false ? 0 : 1);
  if (p !== size) throw new Error(`scene dump size ${p} != ${size}`);
  return u8;
}

/** The native renderer built by `npm run build:native`. */
export function nativeRenderer(): string {
  const path = process.env.ZSWEEP_RENDER_NATIVE ?? `${REPO}build/native/tests/cpp/zsweep_render_native`;
  if (!existsSync(path)) throw new Error(`${path} not found: run "npm run build:native" (or set ZSWEEP_RENDER_NATIVE)`);
  return path;
}

/** The shared real meshes (../shared/data beside the repository, or ZSWEEP_DATA). */
export function sharedData(rel: string): string {
  const path = `${process.env.ZSWEEP_DATA ?? `${REPO}../shared/data`}/${rel}`;
  if (!existsSync(path)) throw new Error(`${path} not found (set ZSWEEP_DATA to the shared data folder)`);
  return path;
}
