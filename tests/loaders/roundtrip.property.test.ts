/**
 * Property: random small valid meshes, written by the test serialisers as TOFF, legacy ASCII
 * and binary VTK (4.2 and 5.1) and VTU (ascii, base64, zlib, appended), read back to the
 * same arrays. Plus the ASCII number scanner against Number() on random doubles.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { loadMesh } from '../../web/loaders/index';
import { TextScanner } from '../../web/loaders/text';
import { expectSameArray } from './helpers';
import type { VtuOptions } from './serialize';
import { writeLegacyVtk, writeToff, writeVtu } from './serialize';

const COUNT: Record<number, number> = { 10: 4, 12: 8, 13: 6, 14: 5 };

interface RandomMesh {
  points: number[];
  scalars: number[];
  types: number[];
  cells: number[][];
  cellScalar: number[];
}

const coord = fc.double({ noNaN: true, noDefaultInfinity: true, min: -1e300, max: 1e300 });
const f32 = fc.float({ noNaN: true, noDefaultInfinity: true }).map(Math.fround);

const meshArb: fc.Arbitrary<RandomMesh> = fc
  .integer({ min: 1, max: 24 })
  .chain((np) =>
    fc.record({
      points: fc.array(coord, { minLength: 3 * np, maxLength: 3 * np }),
      scalars: fc.array(f32, { minLength: np, maxLength: np }),
      cellList: fc.array(
        fc
          .constantFrom(10, 12, 13, 14)
          .chain((t) =>
            fc
              .array(fc.integer({ min: 0, max: np - 1 }), { minLength: COUNT[t], maxLength: COUNT[t] })
              .map((ids) => ({ t, ids })),
          ),
        { minLength: 1, maxLength: 12 },
      ),
    }),
  )
  .chain((r) =>
    fc.array(f32, { minLength: r.cellList.length, maxLength: r.cellList.length }).map((cellScalar) => ({
      points: r.points,
      scalars: r.scalars,
      types: r.cellList.map((c) => c.t),
      cells: r.cellList.map((c) => c.ids),
      cellScalar,
    })),
  );

function check(m: RandomMesh, bytes: Uint8Array, what: string, pointsAsFloat32 = false): void {
  const d = loadMesh(bytes);
  expectSameArray(d.points, pointsAsFloat32 ? m.points.map(Math.fround) : m.points, `${what} points`);
  expectSameArray(d.scalars, m.scalars, `${what} scalars`);
  expectSameArray(d.cellTypes, m.types, `${what} cellTypes`);
  expectSameArray(d.connectivity, m.cells.flat(), `${what} connectivity`);
  // Over the points the cells use (others are ignored); === so that the sign of a zero bound does not matter
  const used = [...new Set(m.cells.flat())].map((i) => m.scalars[i]);
  expect(d.scalarRange[0] === Math.min(...used) && d.scalarRange[1] === Math.max(...used), `${what} range`).toBe(true);
  expect(d.report.cells).toBe(m.cells.length);
}

const VTU: VtuOptions[] = [
  { format: 'ascii', pointType: 'float64' },
  { format: 'binary', pointType: 'float64' },
  { format: 'binary', compressed: true, pointType: 'float64', blockSize: 40 },
  { format: 'binary', compressed: true, headerType: 'UInt64', byteOrder: 'BigEndian', pointType: 'float64', idType: 'int32' },
  { format: 'appended', encoding: 'raw', pointType: 'float64' },
  { format: 'appended', encoding: 'base64', compressed: true, pointType: 'float64' },
];

describe('round trip of random meshes through every writer and loader', () => {
  it('gives back the same arrays', () => {
    fc.assert(
      fc.property(meshArb, (m) => {
        check(m, writeToff(m.points, m.scalars, m.cells), 'TOFF');
        check(m, writeToff(m.points, m.scalars, m.cells, true), 'TOFF two-line header');
        const legacy = {
          points: m.points,
          cellTypes: m.types,
          cells: m.cells,
          pointData: [{ kind: 'SCALARS' as const, array: { name: 's', type: 'float32' as const, ncomp: 1, values: m.scalars } }],
          cellData: [
            { kind: 'SCALARS' as const, array: { name: 'c', type: 'float32' as const, ncomp: 1, values: m.cellScalar } },
          ],
        };
        for (const version of ['4.2', '5.1'] as const) {
          for (const binary of [false, true]) {
            check(
              m,
              writeLegacyVtk(legacy, { binary, version, pointType: 'float64' }),
              `VTK ${version} ${binary ? 'binary' : 'ascii'}`,
            );
          }
        }
        if (m.points.every((v) => Number.isFinite(Math.fround(v)))) {
          check(m, writeLegacyVtk(legacy, { binary: true, version: '4.2', pointType: 'float32' }), 'VTK float points', true);
        }
        const vtu = {
          points: m.points,
          cellTypes: m.types,
          cells: m.cells,
          pointData: [{ name: 's', type: 'float32' as const, ncomp: 1, values: m.scalars }],
          cellData: [{ name: 'c', type: 'float32' as const, ncomp: 1, values: m.cellScalar }],
        };
        for (const o of VTU) check(m, writeVtu(vtu, o), `VTU ${JSON.stringify(o)}`);
      }),
      { numRuns: 60 },
    );
  });
});

describe('the ASCII number scanner', () => {
  const scan = (s: string) => new TextScanner(new TextEncoder().encode(s), 'test').number('a number');
  it('reads every double exactly as Number() does, in several notations', () => {
    fc.assert(
      fc.property(fc.double({ noNaN: true }), fc.integer({ min: 1, max: 21 }), (v, digits) => {
        for (const t of [
          String(v),
          v.toExponential(),
          v.toPrecision(digits),
          Number.isFinite(v) ? v.toExponential(digits - 1).toUpperCase() : String(v),
        ]) {
          const text = t === 'Infinity' ? 'inf' : t === '-Infinity' ? '-inf' : t;
          expect(Object.is(scan(` ${text}\n`), Number(t)), `${text}`).toBe(true);
        }
      }),
      { numRuns: 2000 },
    );
  });
  it('handles the forms C++ streams and Fortran-ish writers produce', () => {
    const cases: [string, number][] = [
      ['1.', 1],
      ['.5', 0.5],
      ['-.5e-3', -0.0005],
      ['+7', 7],
      ['1e+308', 1e308],
      ['2.5E-324', 5e-324],
      ['0.000', 0],
      ['-0', -0],
      ['nan', NaN],
      ['-inf', -Infinity],
      ['Infinity', Infinity],
      ['123456789012345678901234567890', 1.2345678901234568e29],
      ['0.1000000000000000055511151231257827', 0.1],
    ];
    for (const [s, v] of cases) expect(Object.is(scan(s), v), s).toBe(true);
    for (const bad of ['1.2.3', '--1', '1e', 'e5', '0x10', '1,5', '.', '-'])
      expect(() => scan(bad), bad).toThrow(/expected a number/);
  });
});
