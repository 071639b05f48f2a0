/**
 * Issue 17's VTK XML findings, each a regression test: reading many ascii Pieces is linear
 * (no line counting on the success path), sizes past the limits are ZSweepErrors checked
 * before allocating, an out-of-range id in a Piece is reported as written with its piece,
 * NumberOfPoints="" and huge UInt64 header words are clear errors.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { zlibSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { loadMesh } from '../../web/loaders/index';
import { lineOfStats } from '../../web/loaders/xml';
import { enc, expectZError, FIXTURES } from './helpers';

/** An ascii .vtu of `n` Pieces, one tetrahedron each, with a point scalar. */
function manyPieces(n: number, badPiece = -1): Uint8Array {
  const parts: string[] = ['<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0">\n<UnstructuredGrid>\n'];
  for (let i = 0; i < n; i++) {
    const conn = i === badPiece ? '0 1 2 7' : '0 1 2 3';
    parts.push(`<Piece NumberOfPoints="4" NumberOfCells="1">
<PointData><DataArray type="Float32" Name="T" format="ascii">${i} ${i} ${i} ${i + 1}</DataArray></PointData>
<Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">
${i} 0 0
${i + 1} 0 0
${i} 1 0
${i} 0 1
</DataArray></Points>
<Cells><DataArray type="Int32" Name="connectivity" format="ascii">${conn}</DataArray>
<DataArray type="Int32" Name="offsets" format="ascii">4</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>
</Piece>\n`);
  }
  parts.push('</UnstructuredGrid>\n</VTKFile>\n');
  return enc(parts.join(''));
}

describe('many ascii Pieces (issue 17 item 1)', () => {
  it('load without counting lines; time is printed for 1,000 and 10,000 pieces', () => {
    const times: number[] = [];
    for (const n of [1000, 10000]) {
      const b = manyPieces(n);
      const before = lineOfStats.scanned;
      const t0 = performance.now();
      const m = loadMesh(b, { fileName: `many${n}.vtu` });
      times.push(performance.now() - t0);
      // The gate: no line counting (which scanned from the file's start) on the success path.
      expect(lineOfStats.scanned - before).toBe(0);
      expect(m.report.cells).toBe(n);
      expect(m.report.points).toBe(4 * n);
      expect(m.report.blocks?.length).toBe(n);
      expect(m.scalarRange).toEqual([0, n]);
    }
    console.log(
      `[bench] ascii .vtu: 1,000 pieces ${times[0].toFixed(0)} ms, 10,000 pieces ${times[1].toFixed(0)} ms (ratio ${(times[1] / times[0]).toFixed(1)})`,
    );
  });

  it('an error in the last of 10,000 pieces counts lines once, and names the line', () => {
    const b = manyPieces(10000);
    const t = new TextDecoder().decode(b);
    const cut = t.lastIndexOf('4</DataArray>');
    const bad = enc(t.slice(0, cut) + 'x4</DataArray>' + t.slice(cut + '4</DataArray>'.length));
    const before = lineOfStats.scanned;
    const e = expectZError(() => loadMesh(bad, { fileName: 'bad.vtu' }), 'PARSE_ERROR', /bad\.vtu: VTU line \d+: /);
    const line = Number(/line (\d+)/.exec(e.message)![1]);
    expect(line).toBe(t.slice(0, cut).split('\n').length);
    expect(lineOfStats.scanned - before).toBeLessThanOrEqual(2 * bad.length);
  });
});

describe('ids out of range inside a Piece (issue 17 item 7)', () => {
  it('are reported as written, with the piece', () => {
    expectZError(
      () => loadMesh(manyPieces(3, 1), { fileName: 'p.vtu' }),
      'INVALID_MESH',
      'p.vtu: cell 0 of piece 1 (tetra) refers to point 7 at vertex 3, but piece 1 has 4 points (ids 0..3)',
    );
    // A negative id, and one past 2^32, as written.
    const t = new TextDecoder().decode(manyPieces(3, 2));
    const neg = enc(t.replace('0 1 2 7', '0 1 -5 3'));
    expectZError(
      () => loadMesh(neg, { fileName: 'p.vtu' }),
      'INVALID_MESH',
      'p.vtu: cell 0 of piece 2 (tetra) has a negative point id -5 at vertex 2',
    );
    const huge = enc(t.replace('0 1 2 7', '0 1 2 4294967297'));
    expectZError(
      () => loadMesh(huge, { fileName: 'p.vtu' }),
      'INVALID_MESH',
      'p.vtu: cell 0 of piece 2 (tetra) refers to point 4294967297 at vertex 3, but piece 2 has 4 points',
    );
  });
});

/** A one-tet .vtu whose Points are one zlib-compressed base64 array with the given header words. */
function zlibPoints(headerWords: number[] | bigint[], data: Uint8Array, uint64 = false, np = 4): Uint8Array {
  const words = uint64
    ? new BigUint64Array((headerWords as bigint[]).map((w) => BigInt(w)))
    : new Uint32Array(headerWords as number[]);
  const b64 = (u: Uint8Array) => Buffer.from(u).toString('base64');
  const head = b64(new Uint8Array(words.buffer));
  return enc(`<VTKFile type="UnstructuredGrid" header_type="${uint64 ? 'UInt64' : 'UInt32'}" compressor="vtkZLibDataCompressor"><UnstructuredGrid>
<Piece NumberOfPoints="${np}" NumberOfCells="1"><Points><DataArray type="Float32" NumberOfComponents="3" format="binary">${head}${b64(data)}</DataArray></Points>
<Cells><DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray><DataArray type="Int32" Name="offsets" format="ascii">4</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>`);
}

describe('sizes past the limits (issue 17 item 6)', () => {
  const pts = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
  const block = zlibSync(new Uint8Array(pts.buffer));

  it('the zlib fixture itself loads (the tests below change one thing)', () => {
    expect(loadMesh(zlibPoints([1, 48, 48, block.length], block)).report.points).toBe(4);
  });

  it('a zlib block that inflates past its declared size', () => {
    const bomb = zlibSync(new Uint8Array(1 << 24)); // 16 MiB of zeros in ~16 KB
    expectZError(
      () => loadMesh(zlibPoints([1, 48, 48, bomb.length], bomb)),
      'PARSE_ERROR',
      "DataArray '(unnamed)'",
      'zlib block 0 of 1 inflates to more than 48 bytes, expected 48',
    );
  });

  it('a compression header claiming more than the 4 GiB an array may take, checked before allocating', () => {
    // 4.8e9 bytes declared over 5 MB of compressed bytes (a ratio zlib can reach, so only the size limit refuses it).
    const np = 400_000_000;
    const need = np * 12;
    const nblocks = Math.ceil(need / 2 ** 31);
    const data = new Uint8Array(5 << 20).map((_, i) => (i * 2654435761) >>> 24);
    const csize = data.length / 4;
    const words = [nblocks, 2 ** 31, need - (nblocks - 1) * 2 ** 31, csize, csize, data.length - 2 * csize];
    expectZError(
      () => loadMesh(zlibPoints(words.map(BigInt), data, true, np)),
      'PARSE_ERROR',
      `1200000000 Float32 values need 4800000000 bytes, more than one array may take (4294967296, the WebAssembly memory limit)`,
    );
  });

  it('a UInt64 header word past 2^53 is named, not "NaN bytes (... blocks of Infinity)"', () => {
    const e = expectZError(
      () => loadMesh(zlibPoints([1n, 2n ** 60n, 48n, BigInt(block.length)], block, true)),
      'PARSE_ERROR',
      'its UInt64 header word 1 is more than 2^53 (corrupt header)',
    );
    expect(e.message).not.toMatch(/NaN|Infinity/);
  });

  it('an attribute value longer than 1 MiB is refused before it becomes a string', () => {
    const long = 'x'.repeat(2 << 20);
    expectZError(
      () => loadMesh(enc(`<VTKFile type="UnstructuredGrid" note="${long}"><UnstructuredGrid/></VTKFile>`), { fileName: 'a.vtu' }),
      'PARSE_ERROR',
      `a.vtu: VTU line 1: attribute note of <VTKFile> is ${2 << 20} bytes long, more than 1048576`,
    );
  });
});

describe('smaller findings', () => {
  it('NumberOfPoints="" is an error, not 0', () => {
    const t = new TextDecoder().decode(manyPieces(1)).replace('NumberOfPoints="4"', 'NumberOfPoints=""');
    expectZError(
      () => loadMesh(enc(t), { fileName: 'e.vtu' }),
      'PARSE_ERROR',
      'e.vtu: VTU line 4: <Piece> needs a non-negative integer NumberOfPoints, found ""',
    );
  });

  it('loadMesh(null) and loadMesh(bytes, null) are ZSweepErrors or load', () => {
    expect(() => loadMesh(null as unknown as Uint8Array)).toThrow(ZSweepError);
    expect(loadMesh(manyPieces(1), null).report.cells).toBe(1);
  });
});

/** A small deterministic generator (xorshift32), so a failure can be replayed. */
const rng = (seed: number) => () => ((seed ^= seed << 13), (seed ^= seed >>> 17), (seed ^= seed << 5), (seed >>> 0) / 2 ** 32);

describe('fuzz: cut and corrupted VTK-written files give a mesh or a ZSweepError, nothing else', () => {
  const dir = resolve(FIXTURES, 'xml');
  const files = readdirSync(dir).filter((f) => /\.(vtu|vti|vts|vtr)$/.test(f));

  it.each(files)('%s', (name) => {
    const good = new Uint8Array(readFileSync(resolve(dir, name)));
    const rand = rng(0x9e3779b9 ^ good.length);
    const cases: Uint8Array[] = [];
    for (let k = 1; k <= 24; k++) cases.push(good.subarray(0, Math.floor((good.length * k) / 25)));
    for (let k = 0; k < 40; k++) {
      const b = good.slice();
      for (let n = 1 + Math.floor(rand() * 4); n > 0; n--) b[Math.floor(rand() * b.length)] = Math.floor(rand() * 256);
      cases.push(b);
    }
    let errors = 0;
    for (const b of cases) {
      try {
        loadMesh(b, { fileName: name });
      } catch (e) {
        if (!(e instanceof ZSweepError)) throw new Error(`${name}: not a ZSweepError: ${String(e)}`);
        expect(e.message.length).toBeLessThan(600);
        expect(e.message).not.toContain('\n');
        errors++;
      }
    }
    expect(errors).toBeGreaterThanOrEqual(20); // the cut files at least
  });
});

describe('fuzz: corrupted collection files', () => {
  const dir = resolve(FIXTURES, 'xml');
  it.each(['wavelet.pvti', 'wavelet.pvts', 'wavelet.pvtr', 'wavelet.pvtu', 'blocks.vtm', 'series.pvd'])('%s', (name) => {
    const good = new Uint8Array(readFileSync(resolve(dir, name)));
    const related = new Map(
      readdirSync(dir, { recursive: true })
        .map(String)
        .filter((f) => /\.vt[uisr]$/.test(f))
        .map((f) => [f.replace(/\\/g, '/'), new Uint8Array(readFileSync(resolve(dir, f)))]),
    );
    const rand = rng(0x85ebca6b ^ good.length);
    let errors = 0;
    for (let k = 0; k < 60; k++) {
      const b = k < 20 ? good.subarray(0, Math.floor((good.length * (k + 1)) / 21)) : good.slice();
      if (k >= 20)
        for (let n = 1 + Math.floor(rand() * 3); n > 0; n--) b[Math.floor(rand() * b.length)] = Math.floor(rand() * 256);
      try {
        loadMesh(b, { fileName: name, related });
      } catch (e) {
        if (!(e instanceof ZSweepError)) throw new Error(`${name}: not a ZSweepError: ${String(e)}`);
        expect(e.message).not.toContain('\n');
        errors++;
      }
    }
    expect(errors).toBeGreaterThanOrEqual(15);
  });
});

describe('found by fuzzing', () => {
  it('NumberOfComponents="99999999999999999999" is an error, not billions of scalar labels (heap exhausted)', () => {
    const t = new TextDecoder('latin1').decode(readFileSync(resolve(FIXTURES, 'xml/i_binary.vti')));
    const bad = Uint8Array.from(t.replace('NumberOfComponents="6"', 'NumberOfComponents="99999999999999999999"'), (c) =>
      c.charCodeAt(0),
    );
    expectZError(
      () => loadMesh(bad, { fileName: 'c.vti' }),
      'PARSE_ERROR',
      `c.vti: VTI line 20: DataArray 'stress' has NumberOfComponents="99999999999999999999", more than zsweep reads (1024)`,
    );
  });
});
