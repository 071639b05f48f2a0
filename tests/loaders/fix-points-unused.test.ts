/** Points no rendered cell uses keep their ids but set neither the bounds nor the scalar range. */
import { describe, expect, it } from 'vitest';
import { finalizeMesh } from '../../web/loaders/mesh';
import type { ParsedMesh, ScalarArrayInfo } from '../../web/loaders/mesh';
import { TET_POINTS as TET, tetMesh } from './fix-points-mesh';

/** The tetra and a stray point at (1000, 1000, 1000). */
const mesh = (extra: Partial<ParsedMesh>): ParsedMesh =>
  tetMesh({ points: Float64Array.from([...TET, 1000, 1000, 1000]), ...extra });

const pointValues = (v: number[]): ScalarArrayInfo => ({ name: 'p', association: 'point', read: () => Float64Array.from(v) });

describe('points no cell uses', () => {
  it('a stray point at (1000,1000,1000) with value 99: bounds and range of the tetra only, ids kept', () => {
    const m = finalizeMesh(mesh({ arrays: [pointValues([1, 2, 3, 4, 99])] }), {});
    expect(m.bounds).toEqual([0, 1, 0, 1, 0, 1]);
    expect(m.scalarRange).toEqual([1, 4]);
    expect(m.points.length).toBe(15);
    expect(Array.from(m.connectivity)).toEqual([0, 1, 2, 3]);
  });

  it("a hidden (ghost) cell's own point at (50,50,50) is not in the bounds", () => {
    const pts = [...TET, 50, 50, 50];
    const m = finalizeMesh(
      mesh({
        points: Float64Array.from(pts),
        cellTypes: Uint8Array.from([10, 10]),
        offsets: Uint32Array.from([0, 4, 8]),
        connectivity: Uint32Array.from([0, 1, 2, 3, 1, 2, 3, 4]),
        hiddenCells: Uint8Array.from([0, 1]),
      }),
      {},
    );
    expect(m.bounds).toEqual([0, 1, 0, 1, 0, 1]);
  });

  it('cell data: the 0 an uncovered point is left with is not in the range', () => {
    const m = finalizeMesh(mesh({ arrays: [{ name: 'c', association: 'cell', read: () => Float64Array.from([5]) }] }), {});
    expect(m.scalarRange).toEqual([5, 5]);
  });
});
