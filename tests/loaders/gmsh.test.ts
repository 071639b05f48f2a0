/**
 * The Gmsh reader on the fixtures of tests/loaders/gen/gmsh_fixtures.py (made by gmsh itself)
 * and on small hand-written files for what gmsh does not write (sparse and huge tags, other
 * versions, bad input).
 */
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { gmshElementKind, parseGmsh } from '../../web/loaders/gmsh';
import { loadMesh } from '../../web/loaders/index';
import type { ParsedMesh } from '../../web/loaders/mesh';
import { enc, expectZError, FIXTURES, readFixture, readPublic } from './helpers';

const KINDS = ['tet', 'hex', 'prism', 'pyr'] as const;
const ORDERS = ['o1', 'o2', 'o2i'] as const;
/** Complete third and fourth orders: VTK's Lagrange cells. */
const HIGHER = ['tet_o3', 'tet_o4', 'hex_o3'];
const ENCODINGS = ['2.2_ascii', '2.2_bin', '4.1_ascii', '4.1_bin'] as const;
const VARIANTS = KINDS.flatMap((k) => ORDERS.filter((o) => !(k === 'tet' && o === 'o2i')).map((o) => `${k}_${o}`));

const f = (x: number, y: number, z: number): number => 1 + 2 * x - 3 * y + 0.5 * z;

function parse(name: string, timeStep?: number): ParsedMesh {
  return parseGmsh(readFixture(`gmsh/${name}.msh`), { timeStep });
}

function array(p: ParsedMesh, name: string): ArrayLike<number> {
  const a = p.arrays.find((x) => x.name === name);
  if (!a) throw new Error(`no array ${name}: ${p.arrays.map((x) => x.name).join(', ')}`);
  return a.read();
}

interface Order {
  vtk: number;
  perm: number[];
  parametric: number[];
}
const ORDERS_JSON: Record<string, Order> = JSON.parse(readFileSync(resolve(FIXTURES, 'gmsh/node_orders.json'), 'utf8'));

/** Weights on the corners of a point of VTK's parametric cell (pyramids are collapsed hexahedra). */
function vtkWeights(corners: number, r: number, s: number, t: number): number[] {
  switch (corners) {
    case 4:
      return [1 - r - s - t, r, s, t];
    case 5:
      return [(1 - t) * (1 - r) * (1 - s), (1 - t) * r * (1 - s), (1 - t) * r * s, (1 - t) * (1 - r) * s, t];
    case 6:
      return [(1 - r - s) * (1 - t), r * (1 - t), s * (1 - t), (1 - r - s) * t, r * t, s * t];
    default:
      return [
        (1 - r) * (1 - s) * (1 - t),
        r * (1 - s) * (1 - t),
        r * s * (1 - t),
        (1 - r) * s * (1 - t),
        (1 - r) * (1 - s) * t,
        r * (1 - s) * t,
        r * s * t,
        (1 - r) * s * t,
      ];
  }
}

function expectClose(a: ArrayLike<number>, b: ArrayLike<number>, what: string): void {
  expect(a.length, what).toBe(b.length);
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  expect(worst, what).toBeLessThan(1e-14);
}

const CORNERS: Record<number, number> = { 10: 4, 24: 4, 71: 4, 12: 8, 25: 8, 29: 8, 72: 8, 13: 6, 26: 6, 32: 6, 14: 5, 27: 5 };

describe('Gmsh node orders', () => {
  it('equal the permutations derived from gmsh and VTK reference elements', () => {
    expect(Object.keys(ORDERS_JSON).length).toBe(14);
    for (const [type, o] of Object.entries(ORDERS_JSON)) {
      const k = gmshElementKind(Number(type));
      expect(k.vtk, `VTK type of Gmsh ${type}`).toBe(o.vtk);
      expect(k.perm ?? o.perm.map((_, i) => i), `permutation of Gmsh ${type}`).toEqual(o.perm);
    }
  });

  // The boxes have flat faces and straight edges, so every node of a second-order cell lies at
  // the trilinear (collapsed, for pyramids) interpolation of its corners at VTK's parametric point.
  for (const v of [...VARIANTS.filter((x) => !x.endsWith('o1')), ...HIGHER]) {
    it(`${v}: every node of every volume cell is where VTK places it`, () => {
      const p = parse(`${v}_4.1_bin`);
      // by VTK type and node count (the Lagrange tetrahedra of orders 3 and 4 share a type)
      const byVtk = new Map(Object.values(ORDERS_JSON).map((o) => [`${o.vtk}:${o.perm.length}`, o]));
      let checked = 0;
      for (let c = 0; c < p.cellTypes.length; c++) {
        const o = byVtk.get(`${p.cellTypes[c]}:${p.offsets[c + 1] - p.offsets[c]}`);
        if (!o || o.perm.length === CORNERS[o.vtk]) continue;
        const ids = p.connectivity.subarray(p.offsets[c], p.offsets[c + 1]);
        expect(ids.length).toBe(o.perm.length);
        const nc = CORNERS[o.vtk];
        for (let k = nc; k < ids.length; k++) {
          const w = vtkWeights(nc, o.parametric[3 * k], o.parametric[3 * k + 1], o.parametric[3 * k + 2]);
          for (let a = 0; a < 3; a++) {
            let x = 0;
            for (let j = 0; j < nc; j++) x += w[j] * p.points[3 * ids[j] + a];
            expect(Math.abs(p.points[3 * ids[k] + a] - x)).toBeLessThan(1e-9);
          }
          checked++;
        }
      }
      expect(checked).toBeGreaterThan(0);
    });
  }
});

describe('Gmsh fixtures', () => {
  for (const v of [...VARIANTS, ...HIGHER, 'pyr_o1_part2']) {
    it(`${v}: the four encodings read to the same mesh and arrays`, () => {
      const ps = ENCODINGS.map((e) => parse(`${v}_${e}`));
      const ref = ps[0];
      expect(ref.cellTypes.length).toBeGreaterThan(0);
      for (let i = 1; i < ps.length; i++) {
        const p = ps[i];
        const what = `${v}_${ENCODINGS[i]}`;
        // ASCII holds 16 significant digits of gmsh's doubles, binary all of them
        expectClose(p.points, ref.points, `${what} points`);
        // 4.1 lists elements by entity, 2.2 by tag: compare cells as sets of (type, nodes)
        const cells = (q: ParsedMesh): string[] =>
          Array.from(
            q.cellTypes,
            (t, c) => `${t}:${Array.from(q.connectivity.subarray(q.offsets[c], q.offsets[c + 1])).join(',')}`,
          ).sort();
        expect(cells(p), `${what} cells`).toEqual(cells(ref));
        expect(p.arrays.map((a) => [a.name, a.association, a.components ?? 1])).toEqual(
          ref.arrays.map((a) => [a.name, a.association, a.components ?? 1]),
        );
        for (const a of ref.arrays.filter((x) => x.association === 'point')) {
          expectClose(array(p, a.name), a.read(), `${what} ${a.name}`);
        }
        expect(p.timeSteps).toEqual([
          { index: 0, time: 0 },
          { index: 1, time: 0.5 },
        ]);
        expect(p.timeStep).toBe(1);
        expect(p.blocks).toEqual(ref.blocks);
      }
    });
  }

  for (const v of [...VARIANTS, ...HIGHER, 'pyr_o1_part2']) {
    for (const e of ['2.2_ascii', '4.1_bin']) {
      it(`${v}_${e}: node data is f at the nodes in both steps, the vector "v" is the position`, () => {
        for (const step of [0, 1]) {
          const p = parse(`${v}_${e}`, step);
          const fv = array(p, 'f');
          // the higher-order files hold "f" only (see the generator)
          const vv = HIGHER.includes(v) ? p.points : array(p, 'v');
          const n = p.points.length / 3;
          expect(fv.length).toBe(n);
          for (let i = 0; i < n; i++) {
            const [x, y, z] = [p.points[3 * i], p.points[3 * i + 1], p.points[3 * i + 2]];
            expect(fv[i]).toBeCloseTo((step + 1) * f(x, y, z), 12);
            for (let a = 0; a < 3; a++) expect(vv[3 * i + a]).toBe(p.points[3 * i + a]);
          }
        }
      });
    }
  }

  it('element data and physical groups are per cell; 2D cells carry their own groups (also in 2 partitions)', () => {
    for (const e of [...ENCODINGS, ...ENCODINGS.map((x) => `part2_${x}`)]) {
      const p = parse(`pyr_o1_${e}`);
      const half = array(p, 'tag/2');
      const phys = array(p, 'gmsh:physical');
      const geo = array(p, 'gmsh:geometrical');
      const seen = new Set<number>();
      const count: Record<number, number> = {};
      for (let c = 0; c < p.cellTypes.length; c++) {
        const t = p.cellTypes[c];
        count[t] = (count[t] ?? 0) + 1;
        if (t === 9) {
          expect(phys[c]).toBe(3);
          expect(half[c]).toBe(0);
        } else {
          // the hex layer is volume 1 (group 7), the free volume above it volume 2 (group 8)
          expect(phys[c]).toBe(t === 12 ? 7 : 8);
          expect(geo[c]).toBe(t === 12 ? 1 : 2);
          expect(Number.isInteger(2 * half[c]) && half[c] > 0).toBe(true);
          seen.add(half[c]);
        }
      }
      expect(count).toEqual({ 9: 4, 10: 72, 12: 8, 14: 4 });
      expect(seen.size).toBe(84);
      expect(p.blocks).toEqual(['physical 3 (2D) "a face"', 'physical 7 (3D) "first volume"', 'physical 8 (3D) "second volume"']);
      expect(p.warnings).toEqual([]);
    }
  });

  it('ElementNodeData (9 components) is averaged at the nodes', () => {
    for (const e of ENCODINGS) {
      const p = parse(`tet_o2_${e}`);
      const a = p.arrays.find((x) => x.name === 'T')!;
      expect(a.association).toBe('point');
      expect(a.components).toBe(9);
      const t = a.read();
      for (let i = 0; i < p.points.length / 3; i++) {
        const x = p.points[3 * i];
        if (t[9 * i + 3] === 0) continue; // a node of no tetrahedron (none in this box)
        expect(t[9 * i]).toBeCloseTo(x, 12);
        expect(t[9 * i + 2]).toBeCloseTo(p.points[3 * i + 2], 12);
        expect(t[9 * i + 5]).toBeCloseTo(3, 12);
        expect(t[9 * i + 8]).toBeCloseTo(6 + x, 12);
      }
      expect(p.conversions).toContain("ElementNodeData 'T' averaged at each node over the elements around it");
    }
  });

  it('ASCII files with CRLF line ends read the same', () => {
    for (const v of ['pyr_o1_2.2_ascii', 'tet_o2_4.1_ascii']) {
      const text = new TextDecoder().decode(readFixture(`gmsh/${v}.msh`));
      const crlf = parseGmsh(enc(text.replace(/\n/g, '\r\n')), {});
      const lf = parse(v);
      expect(Array.from(crlf.points)).toEqual(Array.from(lf.points));
      expect(Array.from(crlf.connectivity)).toEqual(Array.from(lf.connectivity));
      expect(crlf.arrays.map((a) => Array.from(a.read()))).toEqual(lf.arrays.map((a) => Array.from(a.read())));
      expect(crlf.blocks).toEqual(lf.blocks);
    }
  });

  it('pyramid14 is read as a 13-node pyramid, and says so', () => {
    const p = parse('pyr_o2_4.1_ascii');
    expect(p.cellTypes.filter((t) => t === 27).length).toBe(4);
    expect(p.conversions.join('\n')).toMatch(/4 14-node pyramids read as 13-node ones/);
  });

  // End to end through finalizeMesh: needs cells.ts to render each cell type (quadratic cells
  // are subdivided there); a type it does not render yet skips its variant.
  for (const v of [...VARIANTS, ...HIGHER]) {
    it(`${v}: loadMesh renders f at every output point`, (ctx) => {
      let d;
      try {
        d = loadMesh(readFixture(`gmsh/${v}_4.1_ascii.msh`), { fileName: `${v}.msh`, scalar: 'f' });
      } catch (e) {
        if (e instanceof ZSweepError && /which zsweep does not render/.test(e.message)) ctx.skip();
        throw e;
      }
      expect(d.report.format).toBe('msh');
      expect(d.report.timeStep).toBe(1);
      for (let i = 0; i < d.points.length / 3; i++) {
        const want = Math.fround(2 * f(d.points[3 * i], d.points[3 * i + 1], d.points[3 * i + 2]));
        expect(Math.abs(d.scalars[i] - want)).toBeLessThan(1e-5);
      }
    });
  }
});

describe('Gmsh demo file', () => {
  it('public/data/torus.msh (gmsh 4.1 ASCII with an appended view) loads as its README says', () => {
    const d = loadMesh(readPublic('torus.msh'), { fileName: 'torus.msh' });
    expect(d.report.cellCounts.tetra).toBe(1603);
    expect(d.report.points).toBe(499);
    expect(d.report.scalarName).toBe('swirl');
    expect(d.report.blocks).toEqual(['physical 1 (3D) "ring"']);
    expect(d.report.timeSteps).toBeUndefined();
  });
});

const HEAD41 = '$MeshFormat\n4.1 0 8\n$EndMeshFormat\n';
const HEAD22 = '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n';

/** One tetrahedron with node tags a..d in MSH 4.1 ASCII, plus extra text at the end. */
function tet41(tags: number[], elemNodes = tags, extra = ''): string {
  return (
    HEAD41 +
    `$Nodes\n1 4 ${Math.min(...tags)} ${Math.max(...tags)}\n3 1 0 4\n${tags.join('\n')}\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n` +
    `$Elements\n1 1 1 1\n3 1 4 1\n1 ${elemNodes.join(' ')}\n$EndElements\n` +
    extra
  );
}

describe('Gmsh hand-written files', () => {
  it('sparse node tags up to 2^53 - 1 map to file order', () => {
    const tags = [9007199254740991, 5, 4503599627370496, 77];
    const p = parseGmsh(enc(tet41(tags, [77, 5, 9007199254740991, 4503599627370496])), {});
    expect(Array.from(p.connectivity)).toEqual([3, 1, 0, 2]);
    expect(Array.from(p.cellTypes)).toEqual([10]);
  });

  it('a mesh written twice (gmsh.view.write appends it again) is read once; a different one replaces it', () => {
    const one = tet41([1, 2, 3, 4]);
    const mesh = one.slice(one.indexOf('$Nodes'));
    const twice = parseGmsh(enc(one + mesh), {});
    expect(Array.from(twice.connectivity)).toEqual([0, 1, 2, 3]);
    expect(twice.warnings).toEqual([]);
    const other = parseGmsh(enc(one + mesh.replace('1 1 2 3 4', '1 4 3 2 1')), {});
    expect(Array.from(other.connectivity)).toEqual([3, 2, 1, 0]);
    expect(other.warnings).toEqual(['the file holds more than one set of elements ($Elements sections); the last one is read']);
  });

  it('a byte order mark is skipped; missing or misplaced sections are named', () => {
    expect(parseGmsh(enc('\ufeff' + tet41([1, 2, 3, 4])), {}).cellTypes.length).toBe(1);
    expectZError(() => parseGmsh(enc(HEAD41), {}), 'PARSE_ERROR', 'Gmsh: the file has no $Nodes section');
    const noElements = tet41([1, 2, 3, 4]).replace(/\$Elements[^]*\$EndElements\n/, '');
    expectZError(() => parseGmsh(enc(noElements), {}), 'PARSE_ERROR', 'Gmsh: the file has no $Elements section');
    const swapped = HEAD41 + '$Elements\n0 0 0 0\n$EndElements\n';
    expectZError(() => parseGmsh(enc(swapped), {}), 'PARSE_ERROR', '$Elements comes before $Nodes');
    expectZError(() => parseGmsh(enc('solid cube\n'), {}), 'PARSE_ERROR', "the file starts with 'solid', not $MeshFormat");
  });

  it('an element naming a missing node tag is INVALID_MESH naming both tags', () => {
    expectZError(() => parseGmsh(enc(tet41([1, 2, 3, 4], [1, 2, 3, 9])), {}), 'INVALID_MESH', 'element 1 refers to node 9');
  });

  it('a node tag given twice is INVALID_MESH', () => {
    expectZError(() => parseGmsh(enc(tet41([1, 2, 2, 4], [1, 2, 2, 4])), {}), 'INVALID_MESH', 'node tag 2 appears twice');
  });

  it('other MSH versions are refused in one line', () => {
    for (const v of ['4.0', '3.0', '4.2', '1.0']) {
      expectZError(
        () => parseGmsh(enc(`$MeshFormat\n${v} 0 8\n$EndMeshFormat\n`), {}),
        'UNSUPPORTED_FORMAT',
        `MSH version '${v}' is not read`,
      );
    }
    expectZError(() => parseGmsh(enc('$NOD\n1\n1 0 0 0\n$ENDNOD\n'), {}), 'PARSE_ERROR', 'MSH 1.0 starts with $NOD');
  });

  it('unknown sections are skipped by their end marker', () => {
    const extra =
      '$Periodic\n1\n$EndNodes garbage\n$EndPeriodic\n$Comments\n$EndComments\n$GhostElements\n0\n$EndGhostElements\n';
    const p = parseGmsh(enc(tet41([1, 2, 3, 4], [1, 2, 3, 4], extra)), {});
    expect(p.cellTypes.length).toBe(1);
    expectZError(
      () => parseGmsh(enc(tet41([1, 2, 3, 4], [1, 2, 3, 4], '$Periodic\n1\n')), {}),
      'PARSE_ERROR',
      'Gmsh $Periodic',
      'truncated: the file ends before $EndPeriodic',
    );
  });

  it('higher-order volume elements are refused with their type named', () => {
    const s = HEAD22 + '$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n1\n1 31 0' + ' 1'.repeat(56) + '\n$EndElements\n';
    expectZError(
      () => parseGmsh(enc(s), {}),
      'UNSUPPORTED_FORMAT',
      'Gmsh element type 31 (Tetrahedron 56, order 5) is not read: zsweep reads volume elements of order 1 and 2',
    );
    expectZError(
      () => parseGmsh(enc(s.replace(' 31 ', ' 250 ')), {}),
      'UNSUPPORTED_FORMAT',
      'Gmsh element type 250 is not read: zsweep reads',
    );
  });

  it('a truncated file names the section', () => {
    const s = tet41([1, 2, 3, 4]);
    const cut = s.indexOf('0 1 0\n');
    expectZError(() => parseGmsh(enc(s.slice(0, cut)), {}), 'PARSE_ERROR', 'Gmsh $Nodes', 'truncated');
    expectZError(
      () => parseGmsh(enc(s.slice(0, s.indexOf('$EndElements'))), {}),
      'PARSE_ERROR',
      'Gmsh $Elements',
      'before $EndElements',
    );
  });

  it('an endless word or line is a PARSE_ERROR, not a string of that length', () => {
    expectZError(() => parseGmsh(enc('$MeshFormat\n' + '4'.repeat(1 << 17)), {}), 'PARSE_ERROR', 'Gmsh $MeshFormat');
    const longName = tet41([1, 2, 3, 4], [1, 2, 3, 4], '$NodeData\n1\n"' + 'x'.repeat(1 << 21) + '"\n');
    expectZError(() => parseGmsh(enc(longName), {}), 'PARSE_ERROR', 'Gmsh $NodeData', 'a line of more than');
  });

  it('huge counts are refused before allocating', () => {
    expectZError(
      () => parseGmsh(enc(HEAD22 + '$Nodes\n4000000000\n1 0 0 0\n$EndNodes\n'), {}),
      'PARSE_ERROR',
      'number of nodes 4000000000 is too large',
    );
    const h = HEAD41 + '$Nodes\n1 4000000000 1 4000000000\n';
    expectZError(
      () => parseGmsh(enc(h), {}),
      'PARSE_ERROR',
      'Gmsh $Nodes',
      'the number of nodes 4000000000 is too large: at most',
    );
  });

  it('ElementData of a triangle next to a tetrahedron: per file cell, the triangle left out by loadMesh', () => {
    const s =
      HEAD22 +
      '$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n' +
      '$Elements\n2\n10 2 2 5 1 1 2 3\n20 4 2 6 1 1 2 3 4\n$EndElements\n' +
      '$ElementData\n1\n"e"\n1\n0\n3\n0\n1\n2\n10 100\n20 7\n$EndElementData\n';
    const p = parseGmsh(enc(s), {});
    expect(Array.from(p.cellTypes)).toEqual([5, 10]);
    expect(Array.from(p.arrays.find((a) => a.name === 'e')!.read())).toEqual([100, 7]);
    expect(Array.from(p.arrays.find((a) => a.name === 'gmsh:physical')!.read())).toEqual([5, 6]);
    const d = loadMesh(enc(s), { fileName: 't.msh', scalar: 'e' });
    expect(d.report.cells).toBe(1);
    expect(Array.from(d.scalars)).toEqual([7, 7, 7, 7]);
  });

  it('time steps: the last by default, timeStep chooses, out of range is INVALID_ARGUMENT', () => {
    const view = (step: number, time: number, k: number): string =>
      `$NodeData\n1\n"s"\n1\n${time}\n3\n${step}\n1\n4\n1 ${k}\n2 ${k}\n3 ${k}\n4 ${k}\n$EndNodeData\n`;
    const s = tet41([1, 2, 3, 4], [1, 2, 3, 4], view(0, 0, 10) + view(3, 2.5, 20) + view(7, 4, 30));
    const last = parseGmsh(enc(s), {});
    expect(last.timeSteps).toEqual([
      { index: 0, time: 0 },
      { index: 1, time: 2.5 },
      { index: 2, time: 4 },
    ]);
    expect(last.timeStep).toBe(2);
    expect(Array.from(last.arrays[0].read())).toEqual([30, 30, 30, 30]);
    expect(Array.from(parseGmsh(enc(s), { timeStep: 1 }).arrays[0].read())).toEqual([20, 20, 20, 20]);
    expectZError(() => parseGmsh(enc(s), { timeStep: 3 }), 'INVALID_ARGUMENT', 'time step 3: the file has 3 (0..2)');
  });

  it('many small views on many nodes take time linear in the file (values filled when read)', () => {
    const n = 20000;
    const tags = Array.from({ length: n }, (_, i) => i + 1);
    const nodes = `$Nodes\n1 ${n} 1 ${n}\n3 1 0 ${n}\n${tags.join('\n')}\n${tags.map((t) => `${t} 0 0`).join('\n')}\n$EndNodes\n`;
    const views = tags.map((t) => `$NodeData\n1\n"v${t}"\n1\n0\n3\n0\n1\n1\n${t} ${t}\n$EndNodeData\n`).join('');
    const s = HEAD41 + nodes + '$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 4\n$EndElements\n' + views;
    const t0 = performance.now();
    const p = parseGmsh(enc(s), {});
    expect(performance.now() - t0).toBeLessThan(3000);
    expect(p.arrays.length).toBe(n + 2);
    expect(p.arrays[4].read()[4]).toBe(5);
    expect(p.warnings.length).toBe(n);
  });

  it('view values for nodes the file does not have are ignored, missing values are 0, each with a warning', () => {
    const extra = '$NodeData\n1\n"s"\n1\n0\n3\n0\n1\n4\n1 1\n2 2\n3 3\n8 1\n$EndNodeData\n';
    const q = parseGmsh(enc(tet41([1, 2, 3, 4], [1, 2, 3, 4], extra)), {});
    expect(Array.from(q.arrays[0].read())).toEqual([1, 2, 3, 0]);
    expect(q.warnings).toEqual([
      "NodeData 's': 1 values for nodes the file does not have were ignored",
      "NodeData 's' has no value for 1 nodes: they get 0",
    ]);
    const part = '$NodeData\n1\n"s"\n1\n0\n3\n0\n1\n1\n2 5\n$EndNodeData\n';
    const p = parseGmsh(enc(tet41([1, 2, 3, 4], [1, 2, 3, 4], part)), {});
    expect(Array.from(p.arrays[0].read())).toEqual([0, 5, 0, 0]);
    expect(p.warnings).toEqual(["NodeData 's' has no value for 3 nodes: they get 0"]);
  });
});
