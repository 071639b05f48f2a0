/**
 * The loaders' invariant for one input, shared by the property fuzzers and the replay of
 * saved inputs (fuzz/regressions/loaders): loadMesh returns consistent MeshData or throws a
 * ZSweepError with a loader code and a message, quickly, and allocates in proportion to the
 * bytes it was given.
 */
import { expect } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { checkMesh } from '../../web/core/validate';
import type { MeshData } from '../../web/core/types';
import { loadMesh, type LoadMeshOptions } from '../../web/loaders/index';

const LOADER_CODES = new Set([
  'PARSE_ERROR',
  'UNSUPPORTED_FORMAT',
  'INVALID_MESH',
  'INVALID_ARGUMENT',
  'OUT_OF_MEMORY',
  'MISSING_FILE',
]);
const VCOUNT: Record<number, number> = { 10: 4, 12: 8, 13: 6, 14: 5 };
/** A parse of at most 64 kB that takes longer than this is a hang (they take milliseconds). */
const SLOW_MS = 3000;

export class HugeAllocation extends Error {}

/** What a file whose points its header implies may allocate, whatever its size. */
const IMPLIED_BYTES = 256 << 20;

function isImageData(b: Uint8Array): boolean {
  const text = new TextDecoder('latin1').decode(b);
  return text.includes('STRUCTURED_POINTS') || text.includes('ImageData');
}

// Typed arrays and ArrayBuffers made while a load runs are counted through Proxies on the
// global constructors (a Proxy keeps instanceof and the instances' type as they were).
const CTOR_NAMES = [
  'ArrayBuffer',
  'Uint8Array',
  'Int8Array',
  'Uint16Array',
  'Int16Array',
  'Uint32Array',
  'Int32Array',
  'Float32Array',
  'Float64Array',
] as const;
const g = globalThis as unknown as Record<string, unknown>;
let limitBytes = Infinity;
const originals = new Map<string, unknown>();

function installGuard(): void {
  if (originals.size) return;
  for (const name of CTOR_NAMES) {
    const C = g[name] as { BYTES_PER_ELEMENT?: number; new (...a: unknown[]): object };
    originals.set(name, C);
    const per = C.BYTES_PER_ELEMENT ?? 1;
    g[name] = new Proxy(C, {
      construct(target, args, newTarget) {
        if (typeof args[0] === 'number') {
          const bytes = args[0] * per;
          if (bytes > limitBytes) throw new HugeAllocation(`new ${name}(${args[0]}): ${bytes} bytes`);
        }
        return Reflect.construct(target, args, newTarget);
      },
    });
  }
}

function guarded<T>(limit: number, fn: () => T): T {
  installGuard();
  limitBytes = limit;
  try {
    return fn();
  } finally {
    limitBytes = Infinity;
  }
}

function checkMeshData(d: MeshData): void {
  const np = d.points.length / 3;
  expect(d.points).toBeInstanceOf(Float64Array);
  expect(d.scalars).toBeInstanceOf(Float32Array);
  expect(d.cellTypes).toBeInstanceOf(Uint8Array);
  expect(d.connectivity).toBeInstanceOf(Uint32Array);
  expect(Number.isInteger(np) && np > 0).toBe(true);
  expect(d.scalars.length).toBe(np);
  expect(d.cellTypes.length).toBeGreaterThan(0);
  let need = 0;
  for (const t of d.cellTypes) {
    expect(VCOUNT[t], `cell type ${t}`).toBeDefined();
    need += VCOUNT[t];
  }
  expect(d.connectivity.length).toBe(need);
  for (const id of d.connectivity) if (!(id < np)) throw new Error(`point id ${id} >= ${np} points`);
  for (const v of d.points) if (!Number.isFinite(v)) throw new Error(`non-finite coordinate ${v}`);
  // Range and bounds are over the points the cells use (points no cell uses are ignored).
  const used = new Uint8Array(np);
  for (const id of d.connectivity) used[id] = 1;
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < np; i++) {
    const v = d.scalars[i];
    if (!Number.isFinite(v)) throw new Error(`non-finite scalar ${v}`);
    if (!used[i]) continue;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  expect(d.scalarRange[0] === lo && d.scalarRange[1] === hi, `scalarRange ${d.scalarRange} vs ${lo} ${hi}`).toBe(true);
  for (let a = 0; a < 3; a++) {
    let bl = Infinity;
    let bh = -Infinity;
    for (let i = 0; i < np; i++) {
      if (!used[i]) continue;
      bl = Math.min(bl, d.points[3 * i + a]);
      bh = Math.max(bh, d.points[3 * i + a]);
    }
    expect(d.bounds[2 * a] === bl && d.bounds[2 * a + 1] === bh, `bounds axis ${a}`).toBe(true);
  }
  expect(d.report.points).toBe(np);
  expect(d.report.cells).toBe(d.cellTypes.length);
  const c = d.report.cellCounts;
  expect(c.tetra + c.pyramid + c.wedge + c.hexahedron).toBe(d.cellTypes.length);
  checkMesh(d); // what ZSweepRenderer.setMesh checks before the data crosses into WASM
}

/**
 * The invariant for one input (with the files it names in opts.related). `inflates`: the
 * format may hold zlib data (VTK XML). Returns the outcome for the statistics.
 */
export function checkLoad(bytes: Uint8Array, opts: LoadMeshOptions, inflates: boolean): string {
  // zlib may inflate 1032:1 and float32 data doubles as Float64Array; text and raw binary
  // data never expand by more than a small factor.
  let size = bytes.length;
  for (const b of opts.related?.values() ?? []) size += b.length;
  // Image data (.vti, .pvti's pieces, legacy STRUCTURED_POINTS) has points its header
  // implies, not bytes: an extent of 10^6 points is a few characters. Those loads may
  // allocate up to IMPLIED_BYTES (the loaders' own limit is 4 GB of coordinates: see
  // fuzz/README.md, finding 7).
  const implied = [bytes, ...(opts.related?.values() ?? [])].some(isImageData);
  const limit = implied ? IMPLIED_BYTES : 1 << 20;
  const perByte = inflates ? 2100 : 64;
  const t0 = performance.now();
  let out: MeshData | undefined;
  let err: unknown;
  try {
    out = guarded(limit + perByte * size, () => loadMesh(bytes, opts));
  } catch (e) {
    err = e;
  }
  const ms = performance.now() - t0;
  if (ms > SLOW_MS) throw new Error(`loadMesh took ${ms.toFixed(0)} ms on ${size} bytes`);
  if (err !== undefined) {
    if (err instanceof HugeAllocation) throw new Error(`huge allocation for a ${size}-byte input: ${err.message}`);
    if (!(err instanceof ZSweepError)) {
      const e = err as Error;
      throw new Error(`loadMesh threw ${e?.constructor?.name ?? typeof err}, not ZSweepError: ${e?.message}\n${e?.stack ?? ''}`);
    }
    expect(LOADER_CODES.has(err.code), `code ${err.code}`).toBe(true);
    expect(typeof err.message === 'string' && err.message.length > 0).toBe(true);
    return err.code;
  }
  checkMeshData(out!);
  return 'ok';
}
