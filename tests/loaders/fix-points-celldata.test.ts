/**
 * Cell data averaged to points counts each file cell once per point, as ParaView's Cell Data
 * to Point Data does, however many linear pieces the cell became.
 */
import { describe, expect, it } from 'vitest';
import { finalizeMesh } from '../../web/loaders/mesh';
import type { ParsedMesh } from '../../web/loaders/mesh';

const cellValues = (v: number[]): ParsedMesh['arrays'] => [{ name: 'c', association: 'cell', read: () => Float64Array.from(v) }];

/** Unit cube [0,1]^3 as a polyhedron (cell 0) beside the hexahedron [1,2]x[0,1]^2 (cell 1). */
function polyhedronAndHex(): ParsedMesh {
  const pts: number[] = [];
  for (const x of [0, 1, 2])
    for (const [y, z] of [
      [0, 0],
      [1, 0],
      [1, 1],
      [0, 1],
    ])
      pts.push(x, y, z);
  // x = 0: ids 0-3, x = 1: 4-7, x = 2: 8-11.
  const cube = [0, 1, 2, 3, 4, 5, 6, 7];
  const faces = [
    [0, 1, 2, 3],
    [4, 7, 6, 5],
    [0, 4, 5, 1],
    [1, 5, 6, 2],
    [2, 6, 7, 3],
    [3, 7, 4, 0],
  ];
  const hex = [4, 8, 9, 5, 7, 11, 10, 6];
  return {
    format: 'vtu',
    points: Float64Array.from(pts),
    cellTypes: Uint8Array.from([42, 12]),
    offsets: Uint32Array.from([0, 8, 16]),
    connectivity: Uint32Array.from([...cube, ...hex]),
    polyhedra: new Map([[0, faces]]),
    arrays: cellValues([1, 0]),
    warnings: [],
    conversions: [],
  };
}

describe('cell data to point data', () => {
  it('a point shared by a polyhedron (1) and a hexahedron (0) gets 0.5, not the pieces-weighted 0.75', () => {
    const m = finalizeMesh(polyhedronAndHex(), {});
    // Output ids keep the file's; points 4-7 are shared.
    for (const i of [4, 5, 6, 7]) expect(m.scalars[i]).toBe(0.5);
    for (const i of [0, 1, 2, 3]) expect(m.scalars[i]).toBe(1);
    for (const i of [8, 9, 10, 11]) expect(m.scalars[i]).toBe(0);
    // Derived points: the polyhedron's centroid and face centres are its own, value 1.
    for (let i = 12; i < m.scalars.length; i++) expect(m.scalars[i]).toBe(1);
  });

  it('two quadratic tetras (1 and 0) sharing a face: the shared corner and mid-edge nodes get 0.5', () => {
    // Corners 0-3 and 4 (the apex across face 1-2-3); mid-edge nodes of each tetra.
    const P = [
      [0, 0, 0],
      [1, 0, 0],
      [0, 1, 0],
      [0, 0, 1],
      [1, 1, 1],
    ];
    const pts: number[] = P.flat();
    const mids = new Map<string, number>();
    const mid = (a: number, b: number): number => {
      const key = [a, b].sort().join();
      let id = mids.get(key);
      if (id === undefined) {
        id = pts.length / 3;
        mids.set(key, id);
        for (let k = 0; k < 3; k++) pts.push((P[a][k] + P[b][k]) / 2);
      }
      return id;
    };
    // VTK's quadratic tetra: corners, then edges 01 12 20 03 13 23.
    const qt = (c: number[]) => [
      ...c,
      mid(c[0], c[1]),
      mid(c[1], c[2]),
      mid(c[2], c[0]),
      mid(c[0], c[3]),
      mid(c[1], c[3]),
      mid(c[2], c[3]),
    ];
    const a = qt([0, 1, 2, 3]);
    // This node order (positive volume) splits the octahedra so that the shared mid-edge
    // nodes touch 3 and 2 pieces: a per-piece mean gave 0.6 and 0.4.
    const b = qt([3, 1, 2, 4]);
    const m = finalizeMesh(
      {
        format: 'vtu',
        points: Float64Array.from(pts),
        cellTypes: Uint8Array.from([24, 24]),
        offsets: Uint32Array.from([0, 10, 20]),
        connectivity: Uint32Array.from([...a, ...b]),
        arrays: cellValues([1, 0]),
        warnings: [],
        conversions: [],
      },
      {},
    );
    const shared = [1, 2, 3, mid(1, 2), mid(2, 3), mid(1, 3)];
    for (const i of shared) expect(m.scalars[i], `point ${i}`).toBe(0.5);
    for (const i of [0, mid(0, 1), mid(0, 2), mid(0, 3)]) expect(m.scalars[i]).toBe(1);
    for (const i of [4, mid(4, 1), mid(4, 2), mid(4, 3)]) expect(m.scalars[i]).toBe(0);
  });
});
