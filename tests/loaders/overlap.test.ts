/** Cells that coincide through points of their own (overlap.ts): they cancel in the image, so the report warns. */
import { describe, expect, it } from 'vitest';
import { loadMesh } from '../../web/loaders/index';
import { coincidentCells } from '../../web/loaders/overlap';
import { enc, readPublic } from './helpers';

function legacyTets(points: number[][], cells: number[][]): Uint8Array {
  const pts = points.map((p) => p.join(' ')).join('\n');
  return enc(
    `# vtk DataFile Version 4.2\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ${points.length} double\n${pts}\n` +
      `CELLS ${cells.length} ${cells.length * 5}\n${cells.map((c) => `4 ${c.join(' ')}`).join('\n')}\n` +
      `CELL_TYPES ${cells.length}\n${cells.map(() => 10).join('\n')}\n`,
  );
}

const T = [
  [0, 0, 0],
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];
const warned = (w: string[]) => w.filter((x) => x.includes('coincide with another cell'));

describe('coincident cells', () => {
  it('two copies of a tetra with points of their own are counted and warned (they render as nothing)', () => {
    const m = loadMesh(
      legacyTets(
        [...T, ...T],
        [
          [0, 1, 2, 3],
          [4, 6, 5, 7],
        ],
      ),
    );
    expect(warned(m.report.warnings)).toEqual([expect.stringMatching(/^1 of 2 cells coincide with another cell/)]);
  });
  it('two tetras sharing a face through duplicated points (pieces not welded) are not', () => {
    const m = loadMesh(
      legacyTets(
        [...T, [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]],
        [
          [0, 1, 2, 3],
          [4, 5, 6, 7],
        ],
      ),
    );
    expect(warned(m.report.warnings)).toEqual([]);
  });
  it('a real mesh has none (spx.off), and the count is exact for a mesh written three times', () => {
    const spx = loadMesh(readPublic('spx.off'));
    expect(warned(spx.report.warnings)).toEqual([]);
    const n = spx.cellTypes.length;
    const np = spx.points.length;
    const points = new Float64Array(3 * np);
    for (let r = 0; r < 3; r++) points.set(spx.points, r * np);
    const conn = new Uint32Array(3 * spx.connectivity.length);
    for (let r = 0; r < 3; r++)
      for (let i = 0; i < spx.connectivity.length; i++)
        conn[r * spx.connectivity.length + i] = spx.connectivity[i] + (r * np) / 3;
    const types = new Uint8Array(3 * n);
    for (let r = 0; r < 3; r++) types.set(spx.cellTypes, r * n);
    expect(coincidentCells(points, types, conn)).toBe(2 * n);
  });
});
