// ZSMESH01, the benchmark's mesh cache (written by scene.mjs's writeMeshBin,
// read by bench_native.cpp): one parser for Node (readMeshBin) and the
// benchmark page (which fetches the file). "ZSMESH01", then u32 points,
// cells and connectivity length, then the points (f64 xyz), scalars (f32),
// cell types (u8) and connectivity (u32).

/** The mesh in an ArrayBuffer holding a ZSMESH01 file, as the library's setMesh takes it. */
export function parseMeshBin(buf, name = 'mesh') {
  const magic = new TextDecoder().decode(new Uint8Array(buf, 0, 8));
  if (magic !== 'ZSMESH01') throw new Error(`${name}: not a ZSMESH01 file`);
  const [np, nc, ns] = new Uint32Array(buf, 8, 3);
  let off = 20;
  // Copies: the arrays must be aligned for their type, and own their memory.
  const take = (Type, n) => {
    const a = new Type(buf.slice(off, off + n * Type.BYTES_PER_ELEMENT));
    off += n * Type.BYTES_PER_ELEMENT;
    return a;
  };
  const points = take(Float64Array, np * 3);
  const scalars = take(Float32Array, np);
  const cellTypes = take(Uint8Array, nc);
  const connectivity = take(Uint32Array, ns);
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of scalars) {
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  return {
    points,
    scalars,
    cellTypes,
    connectivity,
    scalarRange: [lo, hi],
    bounds: [0, 0, 0, 0, 0, 0],
    report: {
      format: 'vtk-binary',
      points: np,
      cells: nc,
      cellCounts: { tetra: nc, pyramid: 0, wedge: 0, hexahedron: 0 },
      scalarName: '',
      availableScalars: [],
      conversions: [],
      warnings: [],
    },
  };
}
