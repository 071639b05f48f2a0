/**
 * Collections: .pvtu/.pvti/.pvts/.pvtr (pieces), .vtm (blocks, nested), .pvd (time steps).
 * They name other files, which `open` parses (the caller has read them; see index.ts); a
 * reference is resolved relative to the file that names it. Unstructured parts are merged
 * by mergeParts (also used for the Pieces of one .vtu); structured pieces are merged into
 * one grid by extent (vtu.ts assembleGrid), as ParaView shows them.
 * An array is offered only if every part has it (issue 17: a scalar missing from some
 * pieces became 0 there); otherwise a warning names the parts that lack it, or, if it was
 * asked for, an error does. A merge copies at most MAX_RELATED_FILES files' meshes, counting
 * a file once per naming through nested collections (LEAVES), checked before copying.
 */
import { ZSweepError } from '../core/errors';
import { cellTypeName } from './celltypes';
import { MAX_RELATED_FILES, resolveRelative } from './index';
import type { NumArray, ParsedMesh, ScalarArrayInfo, TimeStepInfo } from './mesh';
import { assembleGrid, extentOf, gridOf, imageGeometry, MAX_ARRAY_BYTES, VTK_XML_TYPE } from './vtu';
import type { GridFile, GridPiece } from './vtu';
import { lineOf, parseXml } from './xml';
import type { XmlElement } from './xml';

export type CollectionFormat = 'pvtu' | 'pvti' | 'pvts' | 'pvtr' | 'vtm' | 'pvd';

export interface CollectionOptions {
  timeStep?: number;
  /** The scalar asked for: an array missing from some parts is then an error naming them. */
  scalar?: string;
  /**
   * Parses a file the collection names, by its path relative to the main file's folder.
   * The caller caches it for the whole load (index.ts): nested collections naming the same
   * files must not parse them once per naming.
   */
  open: (path: string) => ParsedMesh;
}

/** A mesh to merge and the name the report and messages give it (piece file, block path). */
export interface Part {
  name: string;
  mesh: ParsedMesh;
}

/** Lists names for a message: at most 10, then how many more (of `total`). */
function listNames(names: string[], total = names.length): string {
  const head = names
    .slice(0, 10)
    .map((n) => `'${n}'`)
    .join(', ');
  return total > 10 ? `${head} and ${total - 10} more` : head;
}

/** The names of the first 11 parts not at the ascending indices `at` (for listNames). */
function lackingNames(parts: { name: string }[], at: number[]): string[] {
  const out: string[] = [];
  for (let i = 0, k = 0; i < parts.length && out.length <= 10; i++) {
    if (at[k] === i) k++;
    else out.push(parts[i].name);
  }
  return out;
}

/** Arrays left out that get a warning each; the rest are counted in one more. */
const MAX_LEFT_OUT_WARNINGS = 10;

/** Starts the warning that no array is common to the parts (index.ts drops the generic "no data array" one after it). */
/**
 * The arrays every part has (same name, association and component count), each as its
 * parts' infos in part order. Others are left out with a warning naming the parts that lack
 * them (the first 10 such arrays; then one warning counts the rest); if `wanted` names one,
 * that is an INVALID_ARGUMENT error instead. Linear in the arrays listed.
 */
export function commonArrays(
  parts: { name: string; arrays: ScalarArrayInfo[] }[],
  warnings: string[],
  wanted?: string,
): ScalarArrayInfo[][] {
  // Per array: its infos and the (ascending) indices of the parts that have it.
  const byKey = new Map<string, { infos: ScalarArrayInfo[]; at: number[] }>();
  parts.forEach((p, i) => {
    for (const a of p.arrays) {
      const k = `${a.association}\0${a.name}`;
      let e = byKey.get(k);
      if (!e) byKey.set(k, (e = { infos: [], at: [] }));
      if (e.at[e.at.length - 1] !== i) {
        e.infos.push(a);
        e.at.push(i);
      }
    }
  });
  const out: ScalarArrayInfo[][] = [];
  let leftOut = 0;
  const ncomp = (a: ScalarArrayInfo) => a.components ?? 1;
  for (const { infos, at } of byKey.values()) {
    const first = infos[0];
    const missing = parts.length - infos.length;
    const mixed = missing === 0 && infos.some((a) => ncomp(a) !== ncomp(first));
    if (missing === 0 && !mixed) {
      out.push(infos);
      continue;
    }
    const isWanted = wanted !== undefined && (wanted === first.name || wanted.startsWith(`${first.name} (`));
    if (++leftOut > MAX_LEFT_OUT_WARNINGS && !isWanted) continue;
    const label = `${first.association} array '${first.name}'`;
    const why = mixed
      ? `has different component counts in different parts (${[...new Set(infos.map(ncomp))].join(', ')})`
      : `is missing from ${missing} of ${parts.length} parts (${listNames(lackingNames(parts, at), missing)})`;
    if (isWanted) throw new ZSweepError('INVALID_ARGUMENT', `scalar '${wanted}': the ${label} ${why}`);
    warnings.push(`the ${label} is left out: it ${why}`);
  }
  if (leftOut > MAX_LEFT_OUT_WARNINGS) {
    warnings.push(
      `${leftOut - MAX_LEFT_OUT_WARNINGS} more arrays are left out: each is missing from some of the ${parts.length} parts or has different component counts`,
    );
  }
  return out;
}

/** One array from the parts' arrays, concatenated in part order. */
function concatRead(list: ScalarArrayInfo[]): () => NumArray {
  return () => {
    const vals = list.map((a) => a.read());
    const out = new Float64Array(vals.reduce((s, v) => s + v.length, 0));
    let o = 0;
    for (const v of vals) {
      out.set(v, o);
      o += v.length;
    }
    return out;
  };
}

/**
 * An id out of its part's range, reported as written in the file (badId keeps a value that
 * did not fit uint32) against the part's own points: after merging it could land on another
 * part's point, and the merged count would make it look valid (issue 17 item 7).
 */
function badPointId(m: ParsedMesh, name: string, c: number, i: number, pn: number): never {
  const v = m.badId && m.badId.position === i ? m.badId.value : m.connectivity[i];
  const what = `cell ${c} of ${name} (${cellTypeName(m.cellTypes[c])})`;
  const j = i - m.offsets[c];
  if (v < 0) throw new ZSweepError('INVALID_MESH', `${what} has a negative point id ${v} at vertex ${j}`);
  throw new ZSweepError(
    'INVALID_MESH',
    `${what} refers to point ${v} at vertex ${j}, but ${name} has ${pn} points (ids 0..${pn - 1})`,
  );
}

/**
 * How many files' meshes a merged mesh copies: a file named n times counts n times, through
 * nested collections too (8 blocks each naming the same 8 files, 7 levels deep, is 8^7).
 */
const LEAVES = new WeakMap<ParsedMesh, number>();

function leavesOf(m: ParsedMesh): number {
  return LEAVES.get(m) ?? 1;
}

/** The parts' leaf count, refused past as many as openMesh reads files, before any copy. */
function checkExpansion(meshes: ParsedMesh[], kind: string): number {
  let n = 0;
  for (const m of meshes) n += leavesOf(m);
  // MAX_RELATED_FILES is read at call time: index.ts imports this module.
  if (n > MAX_RELATED_FILES) {
    const what =
      n === meshes.length
        ? `names ${n} ${kind}`
        : `expands to ${n} parts (its ${meshes.length} ${kind} through the files they name, a file named several times counting each time)`;
    throw new ZSweepError('INVALID_MESH', `the file ${what}, more than zsweep merges (${MAX_RELATED_FILES})`);
  }
  return n;
}

/** Concatenates parts into one mesh: points and cells appended, point ids shifted by the points before. */
export function mergeParts(parts: Part[], format: ParsedMesh['format'], kind: 'pieces' | 'blocks', wanted?: string): ParsedMesh {
  const leaves = checkExpansion(
    parts.map((p) => p.mesh),
    kind,
  );
  let np = 0;
  let nc = 0;
  let nconn = 0;
  for (const { mesh } of parts) {
    np += mesh.points.length / 3;
    nc += mesh.cellTypes.length;
    nconn += mesh.connectivity.length;
  }
  if (Math.max(np * 24, nconn * 4) > MAX_ARRAY_BYTES) {
    throw new ZSweepError(
      'INVALID_MESH',
      `the ${parts.length} ${kind} hold ${np} points and ${nconn} point ids together, more than one mesh may take (${MAX_ARRAY_BYTES} bytes an array)`,
    );
  }
  const points = new Float64Array(np * 3);
  const offsets = new Uint32Array(nc + 1);
  const connectivity = new Uint32Array(nconn);
  const cellTypes = new Uint8Array(nc);
  const anyHidden = parts.some((p) => p.mesh.hiddenCells);
  const hiddenCells = anyHidden ? new Uint8Array(nc) : undefined;
  let polyhedra: Map<number, number[][]> | undefined;
  const warnings: string[] = [];
  const conversions: string[] = [];
  let po = 0;
  let co = 0;
  let wo = 0;
  for (const { name, mesh: m } of parts) {
    const pn = m.points.length / 3;
    points.set(m.points, po * 3);
    cellTypes.set(m.cellTypes, co);
    if (m.hiddenCells) hiddenCells!.set(m.hiddenCells, co);
    for (let c = 0; c < m.cellTypes.length; c++) {
      offsets[co + c + 1] = wo + m.offsets[c + 1];
      for (let i = m.offsets[c]; i < m.offsets[c + 1]; i++) {
        const v = m.connectivity[i];
        if (v >= pn) badPointId(m, name, c, i, pn);
        connectivity[wo + i] = v + po;
      }
    }
    if (m.polyhedra) {
      polyhedra ??= new Map();
      for (const [c, faces] of m.polyhedra) {
        for (const f of faces) {
          for (const v of f) {
            if (!(Number.isInteger(v) && v >= 0 && v < pn)) {
              throw new ZSweepError(
                'INVALID_MESH',
                `polyhedron cell ${c} of ${name} has a face with point id ${v}, but ${name} has ${pn} points (ids 0..${pn - 1})`,
              );
            }
          }
        }
        polyhedra.set(
          co + c,
          faces.map((f) => f.map((v) => v + po)),
        );
      }
    }
    for (const w of m.warnings) warnings.push(`${name}: ${w}`);
    for (const w of m.conversions) conversions.push(`${name}: ${w}`);
    po += pn;
    co += m.cellTypes.length;
    wo += m.connectivity.length;
  }
  const arrays = commonArrays(
    parts.map((p) => ({ name: p.name, arrays: p.mesh.arrays })),
    warnings,
    wanted,
  ).map((list) => ({ ...list[0], read: concatRead(list) }));
  conversions.push(`${parts.length} ${kind} merged into one mesh`);
  // Parts with arrays but none in common: the scalar warning says why there is none.
  const noArrays =
    arrays.length === 0 && parts.some((p) => p.mesh.arrays.length > 0)
      ? `no array is present in every ${kind.replace(/s$/, '')} (${parts.length} ${kind})`
      : undefined;
  return withLeaves(leaves, {
    format,
    points,
    cellTypes,
    offsets,
    connectivity,
    ...(polyhedra ? { polyhedra } : {}),
    ...(hiddenCells ? { hiddenCells } : {}),
    arrays,
    blocks: parts.map((p) => p.name),
    ...(noArrays ? { noArrays } : {}),
    warnings,
    conversions,
  });
}

function withLeaves(n: number, m: ParsedMesh): ParsedMesh {
  LEAVES.set(m, n);
  return m;
}

const PARALLEL: Record<'pvtu' | 'pvti' | 'pvts' | 'pvtr', { piece: 'vtu' | 'vti' | 'vts' | 'vtr' }> = {
  pvtu: { piece: 'vtu' },
  pvti: { piece: 'vti' },
  pvts: { piece: 'vts' },
  pvtr: { piece: 'vtr' },
};

interface Doc {
  b: Uint8Array;
  label: string;
  /** The element under <VTKFile> holding the references. */
  top: XmlElement;
}

function fail(d: Doc, el: XmlElement, msg: string): never {
  throw new ZSweepError('PARSE_ERROR', `${d.label} line ${lineOf(d.b, el.start)}: ${msg}`);
}

function openDoc(bytes: Uint8Array, format: CollectionFormat): Doc {
  const label = format.toUpperCase();
  const { root } = parseXml(bytes, label);
  const type = VTK_XML_TYPE[format];
  if (root.name !== 'VTKFile')
    throw new ZSweepError(
      'PARSE_ERROR',
      `${label} line ${lineOf(bytes, root.start)}: the root element is <${root.name}>, expected <VTKFile>`,
    );
  if (root.attrs.type !== type) {
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      `${label}: VTKFile type "${root.attrs.type ?? ''}" is not supported here; expected ${type}`,
    );
  }
  const top = root.children.find((c) => c.name === type);
  if (!top) throw new ZSweepError('PARSE_ERROR', `${label} line ${lineOf(bytes, root.start)}: <VTKFile> has no <${type}>`);
  return { b: bytes, label, top };
}

/** The Piece Source attributes of a parallel file. */
function pieceSources(d: Doc): { el: XmlElement; source: string }[] {
  const out = d.top.children
    .filter((c) => c.name === 'Piece')
    .map((el) => {
      const source = el.attrs.Source;
      if (!source) fail(d, el, '<Piece> has no Source attribute');
      return { el, source };
    });
  if (out.length === 0) fail(d, d.top, `<${d.top.name}> names no <Piece>`);
  return out;
}

/** The DataSet elements of a .vtm, depth first, with their block path ("outer/inner"). */
function vtmDataSets(d: Doc): { el: XmlElement; file?: string; name: string }[] {
  const out: { el: XmlElement; file?: string; name: string }[] = [];
  const walk = (el: XmlElement, path: string) => {
    el.children.forEach((c, i) => {
      if (c.name !== 'Block' && c.name !== 'DataSet' && c.name !== 'Piece') return;
      const own = c.attrs.name ?? `${c.name === 'DataSet' ? 'dataset' : 'block'} ${c.attrs.index ?? i}`;
      const name = path ? `${path}/${own}` : own;
      if (c.name === 'DataSet') out.push({ el: c, file: c.attrs.file, name });
      else walk(c, name);
    });
  };
  walk(d.top, '');
  return out;
}

interface PvdStep {
  time: number;
  files: { el: XmlElement; file: string; part: string }[];
}

/** The time steps of a .pvd in ascending time (ParaView's order); parts of one step together. */
function pvdSteps(d: Doc): PvdStep[] {
  const byTime = new Map<number, PvdStep>();
  for (const el of d.top.children) {
    if (el.name !== 'DataSet') continue;
    const file = el.attrs.file;
    if (!file) fail(d, el, '<DataSet> has no file attribute');
    const t = el.attrs.timestep;
    const time = t === undefined || t.trim() === '' ? 0 : Number(t);
    if (!Number.isFinite(time)) fail(d, el, `<DataSet> has timestep="${t}", not a number`);
    let step = byTime.get(time);
    if (!step) byTime.set(time, (step = { time, files: [] }));
    step.files.push({ el, file, part: el.attrs.part ?? String(step.files.length) });
  }
  if (byTime.size === 0) fail(d, d.top, '<Collection> names no <DataSet>');
  return [...byTime.values()].sort((a, b) => a.time - b.time);
}

function chosenStep(steps: PvdStep[], timeStep: number | undefined): number {
  const i = timeStep ?? 0;
  if (!(Number.isInteger(i) && i >= 0 && i < steps.length)) {
    throw new ZSweepError(
      'INVALID_ARGUMENT',
      `time step ${i} does not exist: the file has ${steps.length} (0..${steps.length - 1}, times ${steps[0].time} to ${steps[steps.length - 1].time})`,
    );
  }
  return i;
}

/** The files the collection names directly, as written in it (for the time step chosen). */
export function collectionReferences(
  bytes: Uint8Array,
  _key: string,
  format: CollectionFormat,
  opts: { timeStep?: number },
): string[] {
  const d = openDoc(bytes, format);
  if (format === 'vtm') return vtmDataSets(d).flatMap((s) => (s.file ? [s.file] : []));
  if (format === 'pvd') {
    const steps = pvdSteps(d);
    return steps[chosenStep(steps, opts.timeStep)].files.map((f) => f.file);
  }
  return pieceSources(d).map((p) => p.source);
}

/** Collections being parsed (parsing is synchronous): a file that names itself is a cycle. */
const OPENING = new Set<string>();

export function parseCollection(bytes: Uint8Array, key: string, format: CollectionFormat, opts: CollectionOptions): ParsedMesh {
  if (OPENING.has(key)) throw new ZSweepError('PARSE_ERROR', `'${key}' names itself, directly or through other files (a cycle)`);
  OPENING.add(key);
  try {
    const d = openDoc(bytes, format);
    const open = (ref: string) => opts.open(resolveRelative(key, ref));
    if (format === 'vtm') return parseVtm(d, open, opts.scalar);
    if (format === 'pvd') return parsePvd(d, open, opts);
    return parseParallel(d, format, open, opts.scalar);
  } finally {
    OPENING.delete(key);
  }
}

function parseParallel(d: Doc, format: keyof typeof PARALLEL, open: (ref: string) => ParsedMesh, wanted?: string): ParsedMesh {
  const sources = pieceSources(d);
  const meshes = sources.map((s) => ({ name: s.source, mesh: open(s.source) }));
  const want = PARALLEL[format].piece;
  for (const m of meshes) {
    if (m.mesh.format !== want)
      throw new ZSweepError(
        'PARSE_ERROR',
        `${d.label}: piece '${m.name}' is a .${m.mesh.format} file, but a .${format} names .${want} pieces`,
      );
  }
  if (want === 'vtu') {
    const merged = mergeParts(meshes, format, 'pieces', wanted);
    return withLeaves(leavesOf(merged), { ...merged, format });
  }
  // Structured pieces: one grid over the parallel file's WholeExtent.
  const leaves = checkExpansion(
    meshes.map((m) => m.mesh),
    'pieces',
  );
  const pieces: GridPiece[] = [];
  for (const m of meshes) {
    const g = gridOf(m.mesh)!;
    g.pieces.forEach((p) => pieces.push({ ...p, name: g.pieces.length === 1 ? m.name : `${m.name} ${p.name}` }));
  }
  const first = gridOf(meshes[0].mesh)!;
  const g: GridFile = {
    format: want,
    whole: extentOf(d.top, 'WholeExtent', d.label, d.b),
    ...(want === 'vti'
      ? {
          image:
            d.top.attrs.Origin !== undefined || d.top.attrs.Spacing !== undefined
              ? imageGeometry(d.top, d.label, d.b)
              : first.image,
        }
      : {}),
    pieces,
  };
  const mesh = assembleGrid(g, d.label, wanted);
  for (const m of meshes) for (const w of m.mesh.warnings) mesh.warnings.push(`${m.name}: ${w}`);
  return withLeaves(leaves, { ...mesh, format, blocks: meshes.map((m) => m.name) });
}

function parseVtm(d: Doc, open: (ref: string) => ParsedMesh, wanted?: string): ParsedMesh {
  const sets = vtmDataSets(d);
  const parts: Part[] = [];
  const left: string[] = [];
  for (const s of sets) {
    if (!s.file) continue; // an empty block
    try {
      parts.push({ name: s.name, mesh: open(s.file) });
    } catch (e) {
      // A block of a kind zsweep does not read (e.g. a .vtp surface) is left out; anything else is an error.
      if (!(e instanceof ZSweepError && e.code === 'UNSUPPORTED_FORMAT')) throw e;
      left.push(`block '${s.name}' (${s.file}) left out: ${e.message}`);
    }
  }
  if (parts.length === 0) {
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      left.length ? `no block can be read: ${left.join('; ')}` : 'the multiblock file names no dataset file',
    );
  }
  const mesh = mergeParts(parts, 'vtm', 'blocks', wanted);
  mesh.warnings.push(...left);
  return mesh;
}

function parsePvd(d: Doc, open: (ref: string) => ParsedMesh, opts: CollectionOptions): ParsedMesh {
  const steps = pvdSteps(d);
  const i = chosenStep(steps, opts.timeStep);
  const files = steps[i].files;
  const parts = files.map((f) => ({ name: f.file, mesh: open(f.file) }));
  const mesh = parts.length === 1 ? parts[0].mesh : mergeParts(parts, 'pvd', 'blocks', opts.scalar);
  const timeSteps: TimeStepInfo[] = steps.map((s, k) => ({ index: k, time: s.time, file: s.files[0].file }));
  return withLeaves(leavesOf(mesh), { ...mesh, format: 'pvd', timeSteps, timeStep: i });
}
