/**
 * Seeds and mutations for the TS property fuzzers. Seeds come from the real files: the
 * loader fixtures, the head of each real mesh file (a real header with its data cut short),
 * and a small piece of each real mesh written out again in every format the loaders read.
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import fc from 'fast-check';
import { COLLECTION_FORMATS, FORMATS, detectFormat, loadMesh, referencedFiles, type MeshFormat } from '../../web/loaders/index';
import type { MeshData } from '../../web/core/types';
import { FIXTURES, PUBLIC_DATA, REPO, SHARED_DATA } from '../loaders/helpers';
import { writeLegacyVtk, writeToff, writeVtu } from '../loaders/serialize';

/** Mutated inputs stay below this, so that no run is slow because its input is big. */
export const MAX_INPUT = 64 * 1024;

/** Runs per property: a few seconds in the unit tests, more from `bash scripts/fuzz.sh`. */
export const NUM_RUNS = Number(process.env.ZSWEEP_FUZZ_RUNS ?? 0) || 0;
/** A fixed seed by default so CI is reproducible; the fuzz command picks a random one. */
export function fcParams(defaultRuns: number): fc.Parameters<unknown> {
  const seed = process.env.ZSWEEP_FUZZ_SEED;
  return {
    numRuns: NUM_RUNS || defaultRuns,
    seed: seed === 'random' ? undefined : Number(seed ?? 20240601),
  };
}

export interface Seed {
  name: string;
  /** Its file name (for the extension and sniffing) and the format that name selects. */
  fileName: string;
  format: MeshFormat;
  bytes: Uint8Array;
  /** For a collection: the files it names, by path relative to its folder. */
  related?: Map<string, Uint8Array>;
}

const VCOUNT: Record<number, number> = { 10: 4, 12: 8, 13: 6, 14: 5 };

/** Up to maxCells cells grown from cell `start` through shared vertices, points renumbered. */
export function submesh(m: MeshData, maxCells: number, start: number) {
  const nc = m.cellTypes.length;
  const off = new Uint32Array(nc + 1);
  for (let c = 0; c < nc; c++) off[c + 1] = off[c] + VCOUNT[m.cellTypes[c]];
  const cellsOf = new Map<number, number[]>();
  for (let c = 0; c < nc; c++)
    for (let i = off[c]; i < off[c + 1]; i++) {
      const v = m.connectivity[i];
      let l = cellsOf.get(v);
      if (!l) cellsOf.set(v, (l = []));
      l.push(c);
    }
  const taken = new Set([start]);
  const queue = [start];
  const cells: number[] = [];
  while (queue.length && cells.length < maxCells) {
    const c = queue.shift()!;
    cells.push(c);
    for (let i = off[c]; i < off[c + 1]; i++)
      for (const d of cellsOf.get(m.connectivity[i]) ?? []) {
        if (taken.has(d)) continue;
        taken.add(d);
        queue.push(d);
      }
  }
  const map = new Map<number, number>();
  const points: number[] = [];
  const scalars: number[] = [];
  const conn: number[][] = [];
  for (const c of cells) {
    const ids: number[] = [];
    for (let i = off[c]; i < off[c + 1]; i++) {
      const v = m.connectivity[i];
      if (!map.has(v)) {
        map.set(v, scalars.length);
        points.push(m.points[3 * v], m.points[3 * v + 1], m.points[3 * v + 2]);
        scalars.push(m.scalars[v]);
      }
      ids.push(map.get(v)!);
    }
    conn.push(ids);
  }
  return { points, scalars, types: cells.map((c) => m.cellTypes[c]), cells: conn, scalarName: m.report.scalarName || 'scalar' };
}

/** A seed's group: one property per group (fuzzFormat in loaders.fuzz.test.ts). */
export type SeedGroup = 'toff' | 'vtk' | 'vtu' | 'structured' | 'collection' | 'msh' | 'cells';

/** The group of a file, by its extension (and folder: fixtures/cells holds the cell-type files). */
function groupOf(path: string): { group: SeedGroup; format: MeshFormat } | undefined {
  const format = formatOfName(path);
  if (!format) return undefined;
  if (/(^|\/)cells\//.test(path)) return { group: 'cells', format };
  if (COLLECTION_FORMATS.has(format)) return { group: 'collection', format };
  if (format === 'vti' || format === 'vts' || format === 'vtr') return { group: 'structured', format };
  if (format === 'toff' || format === 'vtk' || format === 'vtu' || format === 'msh') return { group: format, format };
  return undefined;
}

/** The format loadMesh gives the file by its name; undefined for an extension no format has. */
function formatOfName(path: string): MeshFormat | undefined {
  const ext = /\.([^./]+)$/.exec(path)?.[1]?.toLowerCase() ?? '';
  return (Object.values(FORMATS).flat() as string[]).includes(ext) ? detectFormat(new Uint8Array(0), path) : undefined;
}

/** Every file under dir, as paths relative to it, sorted. */
function walk(dir: string, rel = ''): string[] {
  const out: string[] = [];
  for (const e of readdirSync(join(dir, rel), { withFileTypes: true }).sort((a, b) => (a.name < b.name ? -1 : 1))) {
    const r = rel ? `${rel}/${e.name}` : e.name;
    if (e.isDirectory()) out.push(...walk(dir, r));
    else if (e.isFile()) out.push(r);
  }
  return out;
}

/** The files a collection names, recursively, read from its folder (keys as loadMesh's `related`). */
export function relatedFromDisk(mainPath: string, bytes: Uint8Array): Map<string, Uint8Array> {
  const dir = dirname(mainPath);
  const related = new Map<string, Uint8Array>();
  const queue: [string, Uint8Array][] = [[basename(mainPath), bytes]];
  while (queue.length) {
    const [key, b] = queue.shift()!;
    for (const ref of referencedFiles(b, key)) {
      if (related.has(ref) || !existsSync(join(dir, ref))) continue;
      const r = readFileSync(join(dir, ref));
      related.set(ref, r);
      queue.push([ref, r]);
    }
  }
  return related;
}

/** Real mesh files, from the repository and (when present) the shared data. */
function realFiles(): { name: string; path: string }[] {
  const out = walk(PUBLIC_DATA)
    .filter((f) => groupOf(f) && !COLLECTION_FORMATS.has(formatOfName(f)!))
    .map((f) => ({ name: f.replace(/\//g, '_'), path: join(PUBLIC_DATA, f) }));
  const formats = join(SHARED_DATA, 'formats');
  if (existsSync(formats))
    for (const f of walk(formats)) if (groupOf(f)) out.push({ name: `formats_${f.replace(/\//g, '_')}`, path: join(formats, f) });
  return out;
}

/** The originals cut into small pieces written again in every format the writers know. */
const PIECE_SOURCES = [
  'fea_bracket/original/dataset.vtu',
  'lox_post_small/original/post.vtk',
  'notch_stress/original/notch_stress_fixed.vtk',
];

let cached: Record<SeedGroup, Seed[]> | undefined;

function push(
  s: Record<SeedGroup, Seed[]>,
  name: string,
  fileName: string,
  bytes: Uint8Array,
  related?: Map<string, Uint8Array>,
): void {
  const g = groupOf(fileName);
  if (g) s[g.group].push({ name, fileName: basename(fileName), format: g.format, bytes, related });
}

function pieces(s: Record<SeedGroup, Seed[]>, name: string, bytes: Uint8Array): void {
  const m = loadMesh(bytes, { fileName: name, higherOrder: 'corners' });
  for (const [i, start] of [0, Math.floor(m.cellTypes.length / 2)].entries()) {
    const p = submesh(m, 30, start);
    const tag = `${name} piece ${i}`;
    const scal = { name: p.scalarName, type: 'float32' as const, ncomp: 1, values: p.scalars };
    push(s, `${tag} as TOFF`, 'piece.off', writeToff(p.points, p.scalars, p.cells));
    const legacy = {
      points: p.points,
      cellTypes: p.types,
      cells: p.cells,
      pointData: [{ kind: 'SCALARS' as const, array: scal }],
    };
    push(s, `${tag} as VTK ASCII 4.2`, 'piece.vtk', writeLegacyVtk(legacy, { binary: false, version: '4.2' }));
    const b51 = writeLegacyVtk(legacy, { binary: true, version: '5.1', idType: 'int64', pointType: 'float64' });
    push(s, `${tag} as VTK BINARY 5.1`, 'piece.vtk', b51);
    push(s, `${tag} as VTK BINARY 3.0`, 'piece.vtk', writeLegacyVtk(legacy, { binary: true, version: '3.0' }));
    const vtu = { points: p.points, cellTypes: p.types, cells: p.cells, pointData: [scal] };
    push(s, `${tag} as VTU ascii`, 'piece.vtu', writeVtu(vtu, { format: 'ascii' }));
    push(s, `${tag} as VTU base64 zlib`, 'piece.vtu', writeVtu(vtu, { format: 'binary', compressed: true, blockSize: 256 }));
    const raw64 = writeVtu(vtu, { format: 'appended', encoding: 'raw', headerType: 'UInt64' });
    push(s, `${tag} as VTU appended raw UInt64`, 'piece.vtu', raw64);
    push(
      s,
      `${tag} as VTU appended zlib one block`,
      'piece.vtu',
      writeVtu(vtu, { format: 'appended', encoding: 'raw', compressed: true }),
    );
    const be = writeVtu(vtu, { format: 'appended', encoding: 'raw', compressed: true, byteOrder: 'BigEndian', blockSize: 200 });
    push(s, `${tag} as VTU appended zlib big-endian`, 'piece.vtu', be);
  }
}

/**
 * Seeds by group: every loader fixture (collections with the files they name), the first
 * 12 kB of every real file, and pieces of the originals written again.
 */
export function meshSeeds(): Record<SeedGroup, Seed[]> {
  if (cached) return cached;
  const s: Record<SeedGroup, Seed[]> = { toff: [], vtk: [], vtu: [], structured: [], collection: [], msh: [], cells: [] };
  for (const f of walk(FIXTURES)) {
    const g = groupOf(f);
    if (!g) continue;
    const path = join(FIXTURES, f);
    const bytes = readFileSync(path);
    push(s, `fixture ${f}`, f, bytes, g.group === 'collection' ? relatedFromDisk(path, bytes) : undefined);
  }
  for (const { name, path } of realFiles()) push(s, `head of ${name}`, name, readFileSync(path).subarray(0, 12 * 1024));
  for (const rel of PIECE_SOURCES) {
    const p = join(SHARED_DATA, rel);
    if (existsSync(p)) pieces(s, rel.replace(/\//g, '_'), readFileSync(p));
  }
  for (const list of Object.values(s))
    for (const x of list) if (x.bytes.length > MAX_INPUT) x.bytes = x.bytes.subarray(0, MAX_INPUT);
  return (cached = s);
}

/** The scenes' transfer functions and cameras (public/scenes and the default scene). */
export function jsonSeeds(): { tf: unknown[]; camera: unknown[] } {
  const out = { tf: [] as unknown[], camera: [] as unknown[] };
  for (const dir of [join(REPO, 'public/scenes'), join(REPO, 'scripts/default-scene')]) {
    if (!existsSync(dir)) continue;
    for (const f of readdirSync(dir).sort()) {
      if (f.endsWith('.tf.json')) out.tf.push(JSON.parse(readFileSync(join(dir, f), 'utf8')));
      if (f.endsWith('.camera.json')) out.camera.push(JSON.parse(readFileSync(join(dir, f), 'utf8')));
    }
  }
  return out;
}

// ---- Byte mutations ----

/** Replacements for a number in a header: off by one, wrapped, huge, not a number. */
export const HOSTILE_NUMBERS = [
  '0',
  '1',
  '-1',
  '2',
  '3',
  '8',
  '-0',
  '0.5',
  '1e-320',
  '4294967295',
  '4294967296',
  '4294967297',
  '2147483647',
  '2147483648',
  '-2147483649',
  '9007199254740993',
  '18446744073709551616',
  '1e15',
  '1e308',
  '1e309',
  '-1e309',
  '99999999',
  '100000000',
  '1e6',
  'NaN',
  'nan',
  'inf',
  '-inf',
  'Infinity',
  '0x10',
  '1.5',
  '',
  'x',
  '00000000000000000001',
];

/** Tokens the formats give meaning to, to splice in anywhere. */
export const TOKENS = [
  'POINTS ',
  'CELLS ',
  'CELL_TYPES ',
  'POINT_DATA ',
  'CELL_DATA ',
  'SCALARS s float 1\nLOOKUP_TABLE default\n',
  'SCALARS s double\n',
  'FIELD FieldData 1\nx 1 4294967295 float\n',
  'METADATA\nINFORMATION 0\n\n',
  'OFFSETS vtktypeint64\n',
  'CONNECTIVITY vtktypeint64\n',
  'BINARY\n',
  'ASCII\n',
  'LOOKUP_TABLE t 4294967295\n',
  'COLOR_SCALARS c 100000000\n',
  'VECTORS v float\n',
  'TENSORS t double\n',
  'TEXTURE_COORDINATES t 3000000000 float\n',
  'string',
  'variant',
  'bit',
  'vtkidtype',
  'utf8_string',
  'NULL_ARRAY ',
  '%zz',
  '%00',
  '# vtk DataFile Version 5.1\n',
  'DATASET UNSTRUCTURED_GRID\n',
  '<Piece NumberOfPoints="4294967295" NumberOfCells="1">',
  '<Piece NumberOfPoints="1" NumberOfCells="1"></Piece>',
  '<DataArray type="Float32" Name="x" format="binary">',
  '<DataArray type="Int64" Name="offsets" format="ascii">',
  'format="appended" offset="999999999"',
  'offset="0"',
  '<AppendedData encoding="raw">_',
  '<AppendedData encoding="base64">_',
  'compressor="vtkZLibDataCompressor"',
  'header_type="UInt64"',
  'byte_order="BigEndian"',
  'NumberOfComponents="0"',
  'NumberOfComponents="3000000000"',
  'type="String"',
  'type="Bit"',
  '&#x110000;',
  '&#99999999999;',
  '&#0;',
  '&amp;',
  '&bogus;',
  '<!--',
  '-->',
  '<![CDATA[',
  ']]>',
  '<?xml version="1.0"?>',
  '</',
  '/>',
  '<',
  '>',
  '"',
  "'",
  '=',
  '\0',
  '\xff\xff\xff\xff',
  '\xff\xff\xff\x7f',
  '\x00\x00\x00\x80',
  '\n',
  '\r\n',
  ' ',
  '\t',
  '#',
  '====',
  'AAAA',
  '\xef\xbb\xbf',
];

export type Mutation =
  | { k: 'set'; at: number; v: number }
  | { k: 'digit'; at: number; v: number }
  | { k: 'truncate'; at: number }
  | { k: 'delete'; at: number; n: number }
  | { k: 'insert'; at: number; s: string }
  | { k: 'number'; which: number; s: string }
  | { k: 'scale'; which: number; f: number }
  | { k: 'splice'; at: number; from: number; n: number; other: number }
  | { k: 'dup'; at: number; n: number }
  | { k: 'word'; at: number; v: number; appended: boolean };

/** 32-bit words that make binary counts and sizes hostile. */
const WORDS = [0xffffffff, 0x7fffffff, 0x80000000, 0xfffffffe, 0x10000, 0x40000000, 0, 1, 2, 3, 4, 8, 0x01000000];

// Weighted toward the changes that keep a file mostly readable (a byte, a number), so that
// the parsers get past their headers often enough.
export const mutationArb: fc.Arbitrary<Mutation> = fc.oneof(
  { weight: 4, arbitrary: fc.record({ k: fc.constant('set' as const), at: fc.nat(), v: fc.integer({ min: 0, max: 255 }) }) },
  { weight: 4, arbitrary: fc.record({ k: fc.constant('digit' as const), at: fc.nat(), v: fc.integer({ min: 48, max: 57 }) }) },
  { weight: 1, arbitrary: fc.record({ k: fc.constant('truncate' as const), at: fc.nat() }) },
  { weight: 1, arbitrary: fc.record({ k: fc.constant('delete' as const), at: fc.nat(), n: fc.integer({ min: 1, max: 64 }) }) },
  { weight: 1, arbitrary: fc.record({ k: fc.constant('insert' as const), at: fc.nat(), s: fc.constantFrom(...TOKENS) }) },
  { weight: 1, arbitrary: fc.record({ k: fc.constant('insert' as const), at: fc.nat(), s: fc.string({ maxLength: 8 }) }) },
  {
    weight: 2,
    arbitrary: fc.record({ k: fc.constant('number' as const), which: fc.nat(), s: fc.constantFrom(...HOSTILE_NUMBERS) }),
  },
  {
    weight: 2,
    arbitrary: fc.record({
      k: fc.constant('number' as const),
      which: fc.nat({ max: 40 }),
      s: fc.constantFrom(...HOSTILE_NUMBERS),
    }),
  },
  {
    weight: 2,
    arbitrary: fc.record({
      k: fc.constant('scale' as const),
      which: fc.nat({ max: 40 }),
      f: fc.constantFrom(-1, 0, 0.5, 2, 1000, 1e9),
    }),
  },
  {
    weight: 1,
    arbitrary: fc.record({
      k: fc.constant('splice' as const),
      at: fc.nat(),
      from: fc.nat(),
      n: fc.integer({ min: 1, max: 512 }),
      other: fc.nat(),
    }),
  },
  { weight: 1, arbitrary: fc.record({ k: fc.constant('dup' as const), at: fc.nat(), n: fc.integer({ min: 1, max: 256 }) }) },
  // A 32-bit word overwritten anywhere, or in the first words after a VTU's "_" (the binary
  // headers of the appended arrays), in either byte order.
  {
    weight: 2,
    arbitrary: fc.record({ k: fc.constant('word' as const), at: fc.nat(), v: fc.constantFrom(...WORDS), appended: fc.boolean() }),
  },
);

function latin1Bytes(s: string): Uint8Array {
  const b = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) b[i] = s.charCodeAt(i) & 255;
  return b;
}

/** [start, end) of the ASCII number tokens in the first 16 kB (headers, counts, ASCII data). */
function numberTokens(b: Uint8Array): [number, number][] {
  const out: [number, number][] = [];
  const isNum = (c: number) => (c >= 48 && c <= 57) || c === 46 || c === 45 || c === 43 || c === 101 || c === 69;
  const isWord = (c: number) => (c >= 65 && c <= 90) || (c >= 97 && c <= 122) || c === 95;
  const end = Math.min(b.length, 16 * 1024);
  for (let i = 0; i < end;) {
    if (isNum(b[i]) && (i === 0 || !isWord(b[i - 1]))) {
      let j = i;
      while (j < b.length && isNum(b[j])) j++;
      if (j - i >= 1 && b.subarray(i, j).some((c) => c >= 48 && c <= 57)) out.push([i, j]);
      i = j;
    } else i++;
  }
  return out;
}

function indexOfText(b: Uint8Array, t: string): number {
  outer: for (let i = 0; i + t.length <= b.length; i++) {
    for (let j = 0; j < t.length; j++) if (b[i + j] !== t.charCodeAt(j)) continue outer;
    return i;
  }
  return -1;
}

function concat(...parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let o = 0;
  for (const p of parts) {
    out.set(p, o);
    o += p.length;
  }
  return out;
}

/** Applies the mutations in order; the result is at most MAX_INPUT bytes. */
export function mutate(seed: Uint8Array, muts: Mutation[], others: Seed[]): Uint8Array {
  let b = seed;
  for (const m of muts) {
    const n = b.length;
    switch (m.k) {
      case 'set':
        if (!n) break;
        b = b.slice();
        b[m.at % n] = m.v;
        break;
      case 'digit': {
        // An ASCII digit changed to another: the text still parses, its values change.
        let count = 0;
        for (let i = 0; i < n; i++) if (b[i] >= 48 && b[i] <= 57) count++;
        if (!count) break;
        let k = m.at % count;
        b = b.slice();
        for (let i = 0; i < n; i++)
          if (b[i] >= 48 && b[i] <= 57 && k-- === 0) {
            b[i] = m.v;
            break;
          }
        break;
      }
      case 'truncate':
        b = b.subarray(0, m.at % (n + 1));
        break;
      case 'delete': {
        const at = m.at % (n + 1);
        b = concat(b.subarray(0, at), b.subarray(at + m.n));
        break;
      }
      case 'insert': {
        const at = m.at % (n + 1);
        b = concat(b.subarray(0, at), latin1Bytes(m.s), b.subarray(at));
        break;
      }
      case 'number':
      case 'scale': {
        const t = numberTokens(b);
        if (!t.length) break;
        const [s, e] = t[m.which % t.length];
        let text: string;
        if (m.k === 'number') text = m.s;
        else {
          const v = Number(String.fromCharCode(...b.subarray(s, e)));
          text = String(Number.isFinite(v) ? Math.round(v * m.f) : m.f);
        }
        b = concat(b.subarray(0, s), latin1Bytes(text), b.subarray(e));
        break;
      }
      case 'splice': {
        const src = others[m.other % others.length].bytes;
        const from = m.from % (src.length + 1);
        const at = m.at % (n + 1);
        b = concat(b.subarray(0, at), src.subarray(from, from + m.n), b.subarray(at));
        break;
      }
      case 'word': {
        let at = m.at % (n + 1);
        if (m.appended) {
          const a = indexOfText(b, '<AppendedData');
          const u = a < 0 ? -1 : b.indexOf(95 /* _ */, a);
          if (u < 0) break;
          at = u + 1 + 4 * (m.at % 16);
        }
        if (at + 4 > n) break;
        b = b.slice();
        const big = (m.at >> 4) & 1;
        for (let i = 0; i < 4; i++) b[at + i] = (m.v >>> (8 * (big ? 3 - i : i))) & 255;
        break;
      }
      case 'dup': {
        const at = m.at % (n + 1);
        b = concat(b.subarray(0, at + m.n), b.subarray(at));
        break;
      }
    }
    if (b.length > MAX_INPUT) b = b.subarray(0, MAX_INPUT);
  }
  return b;
}
