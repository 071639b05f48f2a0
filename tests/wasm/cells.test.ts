// The cells the loaders make from higher-order cells, prisms and polyhedra (web/loaders/cells.ts),
// as the C++ core sees them: none inverted, none of zero volume, and a boundary that encloses
// exactly the cells' volume (no crack, no overlap). Fixtures: tests/loaders/gen/cells_fixtures.py.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { ZSweepRenderer } from '../../web/core/renderer';
import { loadMesh } from '../../web/loaders';
import { REPO } from './scenes';

const load = (name: string) =>
  loadMesh(new Uint8Array(readFileSync(`${REPO}tests/loaders/fixtures/cells/${name}`)), { fileName: name });

let r: ZSweepRenderer;
beforeAll(async () => {
  r = await ZSweepRenderer.create();
});
afterAll(() => r.dispose());

describe('the core takes the subdivided cells as they are', () => {
  const files = [
    ...[
      '24',
      '25',
      '26',
      '27',
      '29',
      '31',
      '32',
      '33',
      '37',
      '71_o2',
      '71_o3',
      '71_o4',
      '72_o2',
      '72_o3',
      '73_o2',
      '73_o3',
      '73_o4',
    ].map((n) => `ho_${n}.vtu`),
    'prisms_15.vtu',
    'prisms_16.vtu',
    'polyhedra_42.vtu',
  ];
  test.each(files)('%s', (name) => {
    const m = load(name);
    const rep = r.setMesh(m);
    expect(rep.cells).toBe(m.report.cells);
    expect(rep.invertedCellsReordered).toBe(0);
    expect(rep.zeroVolumeCells).toBe(0);
    expect(rep.warnings ?? []).toEqual([]);
    expect(Math.abs(rep.enclosedVolume! - rep.cellsVolume!)).toBeLessThan(1e-9 * rep.cellsVolume!);
  });
});
