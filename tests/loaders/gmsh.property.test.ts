/**
 * Properties of the Gmsh reader: random small meshes (sparse tags in any order, every linear
 * volume type and triangles, node and element data), written by the writer below as MSH 2.2
 * and 4.1, ASCII and binary (either byte order), read back to the same arrays; and the
 * fixtures cut short or with bytes changed give a mesh or a ZSweepError, never another
 * exception, and quickly.
 */
import { readdirSync } from 'node:fs';
import { resolve } from 'node:path';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { parseGmsh } from '../../web/loaders/gmsh';
import { FIXTURES, readFixture } from './helpers';

/** Gmsh type -> [node count, dimension, VTK type] for the types the random meshes use. */
const TYPES: Record<number, [number, number, number]> = {
  4: [4, 3, 10],
  5: [8, 3, 12],
  6: [6, 3, 13],
  7: [5, 3, 14],
  2: [3, 2, 5],
};

interface Mesh {
  tags: number[];
  points: number[];
  cells: { type: number; tag: number; nodes: number[] }[];
  nodeData: number[];
  cellData: number[];
}

interface Encoding {
  version: '2.2' | '4.1';
  binary: boolean;
  little: boolean;
  /** Bytes of a size_t in 4.1 binary (the header's data size); 8 unless given. */
  sizeT?: 4 | 8;
}

/** Bytes of a .msh file, assembled from text and binary pieces. */
class Out {
  private parts: Uint8Array[] = [];
  constructor(
    private readonly little: boolean,
    private readonly sizeT: 4 | 8 = 8,
  ) {}
  text(s: string): void {
    this.parts.push(new TextEncoder().encode(s));
  }
  private num(n: number, size: 4 | 8, kind: 'i' | 'u' | 'd'): void {
    const b = new Uint8Array(size);
    const dv = new DataView(b.buffer);
    if (kind === 'd') dv.setFloat64(0, n, this.little);
    else if (size === 4) dv.setInt32(0, n, this.little);
    else dv.setBigUint64(0, BigInt(n), this.little);
    this.parts.push(b);
  }
  i32(...v: number[]): void {
    for (const n of v) this.num(n, 4, 'i');
  }
  size(...v: number[]): void {
    for (const n of v) this.num(n, this.sizeT, 'u');
  }
  f64(...v: number[]): void {
    for (const n of v) this.num(n, 8, 'd');
  }
  bytes(): Uint8Array {
    const all = new Uint8Array(this.parts.reduce((n, p) => n + p.length, 0));
    let o = 0;
    for (const p of this.parts) {
      all.set(p, o);
      o += p.length;
    }
    return all;
  }
}

/** Runs of consecutive cells of one type: the element blocks. */
function runs(m: Mesh): { type: number; cells: Mesh['cells'] }[] {
  const out: { type: number; cells: Mesh['cells'] }[] = [];
  for (const c of m.cells) {
    const last = out[out.length - 1];
    if (last && last.type === c.type) last.cells.push(c);
    else out.push({ type: c.type, cells: [c] });
  }
  return out;
}

const g = (x: number): string => String(x);

function writeGmsh(m: Mesh, e: Encoding): Uint8Array {
  const o = new Out(e.little, e.sizeT);
  const b = e.binary;
  o.text(`$MeshFormat\n${e.version} ${b ? 1 : 0} ${e.sizeT ?? 8}\n`);
  if (b) {
    o.i32(1);
    o.text('\n');
  }
  o.text('$EndMeshFormat\n$Nodes\n');
  const n = m.tags.length;
  const xyz = (i: number): number[] => m.points.slice(3 * i, 3 * i + 3);
  if (e.version === '2.2') {
    o.text(`${n}\n`);
    for (let i = 0; i < n; i++) {
      if (b) {
        o.i32(m.tags[i]);
        o.f64(...xyz(i));
      } else o.text(`${m.tags[i]} ${xyz(i).map(g).join(' ')}\n`);
    }
  } else {
    const lo = Math.min(...m.tags);
    const hi = Math.max(...m.tags);
    if (b) {
      o.size(1, n, lo, hi);
      o.i32(3, 1, 0);
      o.size(n);
      o.size(...m.tags);
      for (let i = 0; i < n; i++) o.f64(...xyz(i));
    } else {
      o.text(`1 ${n} ${lo} ${hi}\n3 1 0 ${n}\n${m.tags.join('\n')}\n`);
      for (let i = 0; i < n; i++) o.text(`${xyz(i).map(g).join(' ')}\n`);
    }
  }
  o.text(`${b ? '\n' : ''}$EndNodes\n$Elements\n`);
  const ne = m.cells.length;
  const nodeTags = (c: Mesh['cells'][0]): number[] => c.nodes.map((i) => m.tags[i]);
  if (e.version === '2.2') {
    o.text(`${ne}\n`);
    for (const r of runs(m)) {
      if (b) o.i32(r.type, r.cells.length, 2);
      for (const c of r.cells) {
        const entity = TYPES[c.type][1];
        if (b) o.i32(c.tag, 0, entity, ...nodeTags(c));
        else o.text(`${c.tag} ${c.type} 2 0 ${entity} ${nodeTags(c).join(' ')}\n`);
      }
    }
  } else {
    const rs = runs(m);
    const tags = m.cells.map((c) => c.tag);
    if (b) o.size(rs.length, ne, Math.min(...tags), Math.max(...tags));
    else o.text(`${rs.length} ${ne} ${Math.min(...tags)} ${Math.max(...tags)}\n`);
    for (const r of rs) {
      const dim = TYPES[r.type][1];
      if (b) {
        o.i32(dim, dim, r.type);
        o.size(r.cells.length);
        for (const c of r.cells) o.size(c.tag, ...nodeTags(c));
      } else {
        o.text(`${dim} ${dim} ${r.type} ${r.cells.length}\n`);
        for (const c of r.cells) o.text(`${c.tag} ${nodeTags(c).join(' ')}\n`);
      }
    }
  }
  o.text(`${b ? '\n' : ''}$EndElements\n`);
  const view = (kind: string, name: string, tags: number[], values: number[]): void => {
    o.text(`$${kind}\n1\n"${name}"\n1\n0\n3\n0\n1\n${tags.length}\n`);
    for (let i = 0; i < tags.length; i++) {
      if (b) {
        o.i32(tags[i]);
        o.f64(values[i]);
      } else o.text(`${tags[i]} ${g(values[i])}\n`);
    }
    o.text(`${b ? '\n' : ''}$End${kind}\n`);
  };
  view('NodeData', 'p', m.tags, m.nodeData);
  view(
    'ElementData',
    'c',
    m.cells.map((c) => c.tag),
    m.cellData,
  );
  return o.bytes();
}

// + 0: ASCII writes -0 as 0
const value = fc.double({ noNaN: true, noDefaultInfinity: true, min: -1e300, max: 1e300 }).map((v) => v + 0);

/** Distinct tags in random order; binary data sections hold int32 tags. */
const tagsArb = (n: number, max: number): fc.Arbitrary<number[]> =>
  fc.uniqueArray(fc.integer({ min: 1, max }), { minLength: n, maxLength: n });

const meshArb = (maxTag: number): fc.Arbitrary<Mesh> =>
  fc
    .integer({ min: 1, max: 20 })
    .chain((np) =>
      fc.record({
        tags: tagsArb(np, maxTag),
        points: fc.array(value, { minLength: 3 * np, maxLength: 3 * np }),
        nodeData: fc.array(value, { minLength: np, maxLength: np }),
        cellList: fc.array(
          fc
            .constantFrom(4, 5, 6, 7, 2)
            .chain((type) =>
              fc
                .array(fc.integer({ min: 0, max: np - 1 }), { minLength: TYPES[type][0], maxLength: TYPES[type][0] })
                .map((nodes) => ({ type, nodes })),
            ),
          { minLength: 1, maxLength: 12 },
        ),
      }),
    )
    .chain((r) =>
      fc
        .record({
          cellTags: tagsArb(r.cellList.length, 2 ** 31 - 1),
          cellData: fc.array(value, { minLength: r.cellList.length, maxLength: r.cellList.length }),
        })
        .map(({ cellTags, cellData }) => ({
          tags: r.tags,
          points: r.points,
          nodeData: r.nodeData,
          cells: r.cellList.map((c, i) => ({ ...c, tag: cellTags[i] })),
          cellData,
        })),
    );

const ENCODINGS: Encoding[] = [
  { version: '2.2', binary: false, little: true },
  { version: '2.2', binary: true, little: true },
  { version: '2.2', binary: true, little: false },
  { version: '4.1', binary: false, little: true },
  { version: '4.1', binary: true, little: true },
  { version: '4.1', binary: true, little: false },
  { version: '4.1', binary: true, little: true, sizeT: 4 },
];

describe('Gmsh round trip', () => {
  for (const e of ENCODINGS) {
    const name = `MSH ${e.version} ${e.binary ? `binary ${e.little ? 'little' : 'big'}-endian` : 'ASCII'}${e.sizeT ? `, size_t of ${e.sizeT} bytes` : ''}`;
    it(`${name}: random meshes read back to their arrays`, () => {
      fc.assert(
        fc.property(meshArb(2 ** 31 - 1), (m) => {
          const p = parseGmsh(writeGmsh(m, e), {});
          expect(Array.from(p.points)).toEqual(m.points);
          expect(Array.from(p.cellTypes)).toEqual(m.cells.map((c) => TYPES[c.type][2]));
          expect(Array.from(p.connectivity)).toEqual(m.cells.flatMap((c) => c.nodes));
          expect(Array.from(p.arrays.find((a) => a.name === 'p')!.read())).toEqual(m.nodeData);
          expect(Array.from(p.arrays.find((a) => a.name === 'c')!.read())).toEqual(m.cellData);
          expect(Array.from(p.arrays.find((a) => a.name === 'gmsh:geometrical')!.read())).toEqual(
            m.cells.map((c) => TYPES[c.type][1]),
          );
          expect(p.warnings).toEqual([]);
        }),
        { numRuns: 150 },
      );
    });
  }

  it('MSH 4.1 ASCII: node tags up to 2^53 - 1', () => {
    fc.assert(
      fc.property(meshArb(2 ** 53 - 1), (m) => {
        const p = parseGmsh(writeGmsh(m, ENCODINGS[3]), {});
        expect(Array.from(p.connectivity)).toEqual(m.cells.flatMap((c) => c.nodes));
        expect(Array.from(p.arrays[0].read())).toEqual(m.nodeData);
      }),
      { numRuns: 100 },
    );
  });
});

/** Only ZSweepErrors, in bounded time. */
function tryLoad(bytes: Uint8Array, what: string): void {
  const t0 = performance.now();
  try {
    const p = parseGmsh(bytes, {});
    for (const a of p.arrays) a.read();
  } catch (e) {
    if (!(e instanceof ZSweepError)) throw new Error(`${what}: ${String(e)}`, { cause: e });
  }
  expect(performance.now() - t0, what).toBeLessThan(2000);
}

describe('Gmsh damaged files', () => {
  const files = readdirSync(resolve(FIXTURES, 'gmsh')).filter((f) => /_o1_.*\.msh$|tet_o2_4\.1_bin/.test(f));

  it('every cut of the fixtures gives a mesh or a ZSweepError', () => {
    expect(files.length).toBe(21);
    for (const f of files) {
      const b = readFixture(`gmsh/${f}`);
      const step = Math.max(1, Math.floor(b.length / 250));
      for (let n = 0; n < b.length; n += step) tryLoad(b.subarray(0, n), `${f} cut at ${n}`);
    }
  });

  it('changed bytes of the fixtures give a mesh or a ZSweepError', () => {
    fc.assert(
      fc.property(
        fc.constantFrom(...files),
        fc.array(fc.tuple(fc.double({ min: 0, max: 1, maxExcluded: true, noNaN: true }), fc.integer({ min: 0, max: 255 })), {
          minLength: 1,
          maxLength: 8,
        }),
        (f, flips) => {
          const b = readFixture(`gmsh/${f}`).slice();
          for (const [where, v] of flips) b[Math.floor(where * b.length)] = v;
          tryLoad(b, `${f} with ${JSON.stringify(flips)}`);
        },
      ),
      { numRuns: 400 },
    );
  });
});
