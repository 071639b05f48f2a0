/** The wrapper's warnings for meshes that render as less than their cells (meshWarnings). */
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { ZSweepRenderer } from '../../web/core/renderer';
import { loadMesh } from '../../web/loaders';

function legacy(points: number[][], cells: number[][]): Uint8Array {
  const pts = points.map((p) => p.join(' ')).join('\n');
  const conn = cells.map((c) => `4 ${c.join(' ')}`).join('\n');
  return new TextEncoder().encode(
    `# vtk DataFile Version 4.2\nw\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ${points.length} double\n${pts}\n` +
      `CELLS ${cells.length} ${cells.length * 5}\n${conn}\nCELL_TYPES ${cells.length}\n${cells.map(() => 10).join('\n')}\n`,
  );
}

const P = [
  [0, 0, 0],
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
  [0.3, 0.3, 0],
];

describe('mesh warnings', () => {
  let r: ZSweepRenderer;
  beforeAll(async () => {
    r = await ZSweepRenderer.create({ build: 'single' });
  });
  afterAll(() => r.dispose());

  test('a good tetra alone: no warning', () => {
    expect(r.setMesh(loadMesh(legacy(P, [[0, 1, 2, 3]]))).warnings ?? []).toEqual([]);
  });
  test('a flat tetra on a good one\'s face: the zero-volume warning only, not "cells overlap and cancel"', () => {
    const w =
      r.setMesh(
        loadMesh(
          legacy(P, [
            [0, 1, 2, 3],
            [0, 1, 2, 4],
          ]),
        ),
      ).warnings ?? [];
    expect(w).toEqual(['1 of 2 cells have zero volume and add nothing to the image']);
  });
  test('two copies of one tetra overlap and cancel: warned', () => {
    const w =
      r.setMesh(
        loadMesh(
          legacy(P, [
            [0, 1, 2, 3],
            [0, 1, 2, 3],
          ]),
        ),
      ).warnings ?? [];
    expect(w.length).toBe(1);
    expect(w[0]).toContain('cells overlap and cancel');
  });
});
