// Scene data every runner reads, browser-safe (no Node built-ins): the binary
// mesh dump that the native tools, the WASM-under-Node worker and the Chromium
// page all take, MeshData for the WASM wrapper, and the camera path of a
// multi-frame run.
//
// Mesh dump (little-endian), "ZSBMESH1":
//   char[8] magic; u32 num_points, num_cells, connectivity_size, 0 (reserved)
//   f64 points[3 num_points]; f32 scalars[num_points]; u8 cell_types[num_cells];
//   zero padding to a multiple of 4; u32 connectivity[connectivity_size]

const MAGIC = 'ZSBMESH1';

/**
 * @typedef {{ points: Float64Array, scalars: Float32Array, cellTypes: Uint8Array,
 *             connectivity: Uint32Array }} MeshArrays
 * @typedef {{ points: [number, number, number, number, number][], scale?: number }} TransferFunction
 * @typedef {{ eye: number[], target: number[], up: number[], projection: 'orthographic', height: number }
 *         | { eye: number[], target: number[], up: number[], projection: 'perspective', fovy: number }} Camera
 */

/** @param {MeshArrays} m @returns {Uint8Array} */
export function encodeMesh(m) {
  const np = m.scalars.length;
  const nc = m.cellTypes.length;
  const ns = m.connectivity.length;
  const typesPadded = (nc + 3) & ~3;
  const size = 24 + 24 * np + 4 * np + typesPadded + 4 * ns;
  const buf = new ArrayBuffer(size);
  const u8 = new Uint8Array(buf);
  for (let i = 0; i < 8; i++) u8[i] = MAGIC.charCodeAt(i);
  const dv = new DataView(buf);
  dv.setUint32(8, np, true);
  dv.setUint32(12, nc, true);
  dv.setUint32(16, ns, true);
  dv.setUint32(20, 0, true);
  let off = 24;
  new Float64Array(buf, off, 3 * np).set(m.points);
  off += 24 * np;
  new Float32Array(buf, off, np).set(m.scalars);
  off += 4 * np;
  u8.set(m.cellTypes, off);
  off += typesPadded;
  new Uint32Array(buf, off, ns).set(m.connectivity);
  return u8;
}

/** @param {Uint8Array} bytes @returns {MeshArrays} (views into a copy aligned for the typed arrays) */
export function decodeMesh(bytes) {
  const buf = bytes.byteOffset % 8 === 0 ? bytes : bytes.slice();
  const dv = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  for (let i = 0; i < 8; i++) {
    if (dv.getUint8(i) !== MAGIC.charCodeAt(i)) throw new Error('not a ZSBMESH1 mesh dump');
  }
  const np = dv.getUint32(8, true);
  const nc = dv.getUint32(12, true);
  const ns = dv.getUint32(16, true);
  const typesPadded = (nc + 3) & ~3;
  if (buf.byteLength !== 24 + 28 * np + typesPadded + 4 * ns) throw new Error('mesh dump has the wrong size');
  let off = buf.byteOffset + 24;
  const points = new Float64Array(buf.buffer, off, 3 * np);
  off += 24 * np;
  const scalars = new Float32Array(buf.buffer, off, np);
  off += 4 * np;
  const cellTypes = new Uint8Array(buf.buffer, off, nc);
  off += typesPadded;
  const connectivity = new Uint32Array(buf.buffer, off, ns);
  return { points, scalars, cellTypes, connectivity };
}

/** MeshData for ZSweepRenderer.setMesh (bounds and range computed here). @param {MeshArrays} m */
export function toMeshData(m) {
  const b = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < m.points.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const v = m.points[i + k];
      if (v < b[2 * k]) b[2 * k] = v;
      if (v > b[2 * k + 1]) b[2 * k + 1] = v;
    }
  }
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of m.scalars) {
    if (s < lo) lo = s;
    if (s > hi) hi = s;
  }
  const counts = { tetra: 0, pyramid: 0, wedge: 0, hexahedron: 0 };
  for (const t of m.cellTypes) {
    if (t === 10) counts.tetra++;
    else if (t === 14) counts.pyramid++;
    else if (t === 13) counts.wedge++;
    else if (t === 12) counts.hexahedron++;
  }
  return {
    points: m.points,
    scalars: m.scalars,
    cellTypes: m.cellTypes,
    connectivity: m.connectivity,
    scalarRange: [lo, hi],
    bounds: b,
    report: {
      format: 'vtk-binary',
      points: m.scalars.length,
      cells: m.cellTypes.length,
      cellCounts: counts,
      scalarName: 'scalar',
      availableScalars: ['scalar'],
      conversions: [],
      warnings: [],
    },
  };
}

/**
 * Cameras of frames 0..n-1: frame f turned by f * deg with the library's
 * rotateCamera (the CLI's --rotate), passed in from the built package.
 * @param {Camera} c @param {number} n @param {number} deg @param {(c: Camera, deg: number) => Camera} rotateCamera
 */
export function cameraPath(c, n, deg, rotateCamera) {
  const out = [];
  for (let f = 0; f < n; f++) out.push(f === 0 ? c : rotateCamera(c, f * deg));
  return out;
}

/** The camera as the 12 numbers of the ABI layout. @param {Camera} c */
export function cameraNumbers(c) {
  const persp = c.projection === 'perspective';
  return [...c.eye, ...c.target, ...c.up, persp ? 1 : 0, persp ? 2 : c.height, persp ? c.fovy : 30];
}
