/**
 * TOFF, the seed paper's text format, read as its authors' reader (zs_readToff.cpp) reads it:
 * `#` lines and blank lines skipped; a header `npoints ncells` on one line or on two lines;
 * one point per line `x y z s`; one cell per line, 0-based point ids whose count gives the
 * type: 4 tetra, 8 hexahedron (VTK order) and, as zsweep's extension, 5 pyramid, 6 wedge.
 * Stricter than the authors' reader where it would silently misread: a point line must hold
 * exactly 4 numbers, ids must be integers in range.
 */
import { ZSweepError } from '../core/errors';
import type { ParsedMesh } from './mesh';
import { TextScanner } from './text';

const TYPE_OF_COUNT: Record<number, number> = { 4: 10, 5: 14, 6: 13, 8: 12 };
const MAX_IDS = 8;

function grow<T extends Float64Array | Uint32Array | Uint8Array>(a: T, n: number): T {
  const b = new (a.constructor as new (n: number) => T)(n);
  b.set(a);
  return b;
}

/** Moves to the first byte of the next line that is neither blank nor a `#` comment. */
function nextContentLine(s: TextScanner): boolean {
  for (;;) {
    s.skipBlank();
    if (s.atEnd()) return false;
    const c = s.b[s.pos];
    if (c === 10 || c === 35 /* # */) {
      s.restOfLine();
      continue;
    }
    return true;
  }
}

/** Reads the numbers of the current line (at most `max`, more is an error) into out. */
function lineNumbers(s: TextScanner, out: Float64Array, max: number, what: string): number {
  let k = 0;
  for (;;) {
    s.skipBlank();
    if (s.atEol()) break;
    if (k === max) s.fail(`too many values on one line for ${what} (more than ${max})`);
    out[k++] = s.number(`a number (${what})`);
  }
  if (!s.atEnd()) s.restOfLine();
  return k;
}

/**
 * A short cell line that is the file's last, with cells still to come or no line end after it:
 * the file was cut there (a copy interrupted), which says more than the id count.
 */
function checkCutShort(s: TextScanner, c: number, ncells: number): void {
  const last = s.b[s.b.length - 1];
  const endsLine = last === 10 || last === 13;
  if (!nextContentLine(s) && (c < ncells - 1 || !endsLine)) {
    throw new ZSweepError(
      'PARSE_ERROR',
      `TOFF: the file is truncated: ${c} of ${ncells} cells present (cell ${c}'s line is cut short)`,
    );
  }
}

export function parseToff(bytes: Uint8Array): ParsedMesh {
  const s: TextScanner = new TextScanner(bytes, 'TOFF');
  s.detectLineEnds(); // old Mac files end lines with CR alone
  const vals = new Float64Array(MAX_IDS + 1);

  if (!nextContentLine(s)) throw new ZSweepError('PARSE_ERROR', 'TOFF: the file holds no header (it is empty or only comments)');
  const headerLine = s.line;
  let k = lineNumbers(s, vals, 2, 'the header "npoints ncells"');
  if (k === 0) s.fail('expected the header "npoints ncells"');
  const npoints = vals[0];
  let ncells: number;
  if (k === 2) {
    ncells = vals[1];
  } else {
    if (!nextContentLine(s)) s.fail('the file ends after the point count; expected the cell count');
    k = lineNumbers(s, vals, 1, 'the cell count');
    ncells = vals[0];
  }
  for (const [v, what] of [
    [npoints, 'point count'],
    [ncells, 'cell count'],
  ] as const) {
    if (!Number.isInteger(v) || v < 0) {
      throw new ZSweepError('PARSE_ERROR', `TOFF line ${headerLine}: the ${what} must be a non-negative integer, found ${v}`);
    }
    if (v > 0xffffffff) {
      throw new ZSweepError('PARSE_ERROR', `TOFF line ${headerLine}: the ${what} ${v} is more than zsweep supports (2^32 - 1)`);
    }
  }
  // Every line takes at least 2 bytes ("0\n"): refuse a header the bytes cannot hold before
  // allocating anything. Arrays start at what the bytes can hold for valid lines (8 bytes
  // per point or cell line) and grow only if the file's lines are shorter.
  const minBytes = (npoints + ncells) * 2 - 1;
  if (minBytes > s.remaining) {
    throw new ZSweepError(
      'PARSE_ERROR',
      `TOFF line ${headerLine}: the header declares ${npoints} points and ${ncells} cells, which need at least ${minBytes} bytes, but only ${s.remaining} bytes follow`,
    );
  }

  let cap = Math.min(npoints, Math.floor(s.remaining / 8) + 1);
  let points = new Float64Array(cap * 3);
  let scalar = new Float64Array(cap);
  for (let i = 0; i < npoints; i++) {
    if (!nextContentLine(s)) s.fail(`the file ends after ${i} of ${npoints} points`);
    const line = s.line;
    k = lineNumbers(s, vals, 4, `point ${i}: x y z s`);
    if (k !== 4) {
      throw new ZSweepError('PARSE_ERROR', `TOFF line ${line}: point ${i} has ${k} values; a point line is "x y z s"`);
    }
    for (let a = 0; a < 4; a++) {
      if (!Number.isFinite(vals[a])) {
        const what = a < 3 ? `coordinate ${'xyz'[a]}` : 'scalar';
        throw new ZSweepError('INVALID_MESH', `TOFF line ${line}: point ${i} has a non-finite ${what} = ${vals[a]}`);
      }
    }
    if (i === cap) {
      cap = Math.min(npoints, cap * 2);
      points = grow(points, cap * 3);
      scalar = grow(scalar, cap);
    }
    points[3 * i] = vals[0];
    points[3 * i + 1] = vals[1];
    points[3 * i + 2] = vals[2];
    scalar[i] = vals[3];
  }

  let ccap = Math.min(ncells, Math.floor(s.remaining / 8) + 1);
  let cellTypes = new Uint8Array(ccap);
  let offsets = new Uint32Array(ccap + 1);
  // Ids take at least 2 bytes each: bounded by the bytes left, not by the header.
  let connectivity = new Uint32Array(Math.min(ncells * MAX_IDS, Math.ceil(s.remaining / 2) + MAX_IDS));
  let w = 0;
  for (let c = 0; c < ncells; c++) {
    if (!nextContentLine(s)) s.fail(`the file ends after ${c} of ${ncells} cells`);
    if (c === ccap) {
      ccap = Math.min(ncells, ccap * 2);
      cellTypes = grow(cellTypes, ccap);
      offsets = grow(offsets, ccap + 1);
    }
    const line = s.line;
    k = lineNumbers(s, vals, MAX_IDS, `cell ${c}: point ids`);
    const t = TYPE_OF_COUNT[k];
    if (t === undefined && k < MAX_IDS) checkCutShort(s, c, ncells);
    if (t === undefined) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `TOFF line ${line}: cell ${c} has ${k} point ids; a TOFF cell has 4 (tetra), 5 (pyramid), 6 (wedge) or 8 (hexahedron)`,
      );
    }
    for (let j = 0; j < k; j++) {
      const v = vals[j];
      if (!Number.isInteger(v)) {
        throw new ZSweepError('PARSE_ERROR', `TOFF line ${line}: cell ${c} has a point id ${v} that is not an integer`);
      }
      if (v < 0) throw new ZSweepError('INVALID_MESH', `TOFF line ${line}: cell ${c} has a negative point id ${v}`);
      if (v >= npoints) {
        throw new ZSweepError(
          'INVALID_MESH',
          `TOFF line ${line}: cell ${c} refers to point ${v}, but the file has ${npoints} points (ids 0..${npoints - 1})`,
        );
      }
      connectivity[w++] = v;
    }
    cellTypes[c] = t;
    offsets[c + 1] = w;
  }
  const warnings: string[] = [];
  if (nextContentLine(s)) warnings.push(`TOFF line ${s.line}: content after the last cell ignored`);
  if (w !== connectivity.length) connectivity = connectivity.slice(0, w);

  return {
    format: 'toff',
    points,
    cellTypes,
    offsets,
    connectivity,
    arrays: [{ name: 'scalar', association: 'point', read: () => scalar }],
    warnings,
    conversions: [],
  };
}
