/**
 * Cells that coincide with another cell through distinct but coincident points. The image
 * of overlapping cells is decided by boundary crossings, so two copies of a cell cancel and
 * render as nothing (the contract's meaning). When they share point ids the core sees their
 * faces as internal and warns ("cells overlap and cancel"); when each copy has its own points,
 * as in a parallel file whose every piece holds the whole mesh, it cannot: this finds them.
 * Linear in the points and cells; a mesh without coincident points costs one hash pass.
 */
import { vertexStarts } from './celltypes';

/** Mixes one 32-bit word into a hash; the shifts bring high bits down (float32 coordinates stored as doubles have all-zero low words). */
function mix(h: number, w: number): number {
  h = Math.imul(h ^ w, 0x9e3779b1);
  return h ^ (h >>> 15);
}

/** Open-addressing table size: a power of two at least twice n. */
function tableSize(n: number): number {
  let s = 16;
  while (s < 2 * n) s *= 2;
  return s;
}

/** Per point, the first point with the same coordinates (itself if none); null if no point repeats. */
function canonicalPoints(points: Float64Array): Int32Array | null {
  const n = points.length / 3;
  const bits = new Uint32Array(points.buffer, points.byteOffset, points.length * 2);
  const size = tableSize(n);
  const table = new Int32Array(size).fill(-1);
  const canon = new Int32Array(n);
  let repeats = 0;
  for (let i = 0; i < n; i++) {
    let h = 0x811c9dc5;
    for (let k = 6 * i; k < 6 * i + 6; k++) h = mix(h, bits[k]);
    let slot = h & (size - 1);
    canon[i] = i;
    for (;;) {
      const j = table[slot];
      if (j < 0) {
        table[slot] = i;
        break;
      }
      if (points[3 * j] === points[3 * i] && points[3 * j + 1] === points[3 * i + 1] && points[3 * j + 2] === points[3 * i + 2]) {
        canon[i] = j;
        repeats++;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  return repeats > 0 ? canon : null;
}

/** Number of cells whose points coincide with those of an earlier cell of the same type. */
export function coincidentCells(points: Float64Array, types: Uint8Array, connectivity: Uint32Array): number {
  const canon = canonicalPoints(points);
  if (!canon) return 0;
  const n = types.length;
  const starts = vertexStarts(types);
  // Each cell's canonical ids, sorted, as its key.
  const keys = new Int32Array(connectivity.length);
  for (let c = 0; c < n; c++) {
    const s = starts[c];
    const e = starts[c + 1];
    // Insertion sort: at most 8 ids, and no subarray object per cell.
    for (let w = s; w < e; w++) {
      const v = canon[connectivity[w]];
      let q = w;
      while (q > s && keys[q - 1] > v) {
        keys[q] = keys[q - 1];
        q--;
      }
      keys[q] = v;
    }
  }
  const same = (a: number, b: number): boolean => {
    if (types[a] !== types[b]) return false;
    for (let k = 0; k < starts[a + 1] - starts[a]; k++) if (keys[starts[a] + k] !== keys[starts[b] + k]) return false;
    return true;
  };
  const size = tableSize(n);
  const table = new Int32Array(size).fill(-1);
  let count = 0;
  for (let c = 0; c < n; c++) {
    let h = 0x811c9dc5 ^ types[c];
    for (let w = starts[c]; w < starts[c + 1]; w++) h = mix(h, keys[w]);
    let slot = h & (size - 1);
    for (;;) {
      const d = table[slot];
      if (d < 0) {
        table[slot] = c;
        break;
      }
      if (same(c, d)) {
        count++;
        break;
      }
      slot = (slot + 1) & (size - 1);
    }
  }
  return count;
}
