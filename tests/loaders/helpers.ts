/** Shared test helpers: file locations and error assertions. */
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import type { ZSweepErrorCode } from '../../web/core/errors';

export const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
/** The project's real meshes, beside the repository (CI has them there too). */
export const SHARED_DATA = resolve(REPO, '../shared/data');
export const PUBLIC_DATA = resolve(REPO, 'public/data');
export const FIXTURES = resolve(REPO, 'tests/loaders/fixtures');

export function readShared(rel: string): Uint8Array {
  return new Uint8Array(readFileSync(resolve(SHARED_DATA, rel)));
}

export function readPublic(rel: string): Uint8Array {
  return new Uint8Array(readFileSync(resolve(PUBLIC_DATA, rel)));
}

export function readFixture(rel: string): Uint8Array {
  return new Uint8Array(readFileSync(resolve(FIXTURES, rel)));
}

export const enc = (s: string): Uint8Array => new TextEncoder().encode(s);

/** Runs fn, expects a ZSweepError with this code whose message matches every pattern. */
export function expectZError(fn: () => unknown, code: ZSweepErrorCode, ...patterns: (RegExp | string)[]): ZSweepError {
  let caught: unknown;
  try {
    fn();
  } catch (e) {
    caught = e;
  }
  expect(caught, `expected a ZSweepError to be thrown, got ${String(caught)}`).toBeInstanceOf(ZSweepError);
  const err = caught as ZSweepError;
  expect(err.code, `code of: ${err.message}`).toBe(code);
  for (const p of patterns) {
    if (typeof p === 'string') expect(err.message).toContain(p);
    else expect(err.message).toMatch(p);
  }
  return err;
}

export function minMax(a: ArrayLike<number>, stride = 1, offset = 0): [number, number] {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = offset; i < a.length; i += stride) {
    if (a[i] < lo) lo = a[i];
    if (a[i] > hi) hi = a[i];
  }
  return [lo, hi];
}

/** Asserts x equals a README figure printed with `digits` significant digits. */
export function expectSig(x: number, readme: number, digits: number): void {
  if (readme === 0) {
    expect(Math.abs(x)).toBeLessThan(10 ** -digits);
    return;
  }
  const scale = 10 ** (Math.floor(Math.log10(Math.abs(readme))) - digits + 1);
  expect(Math.abs(x - readme), `${x} vs README ${readme} (${digits} significant digits)`).toBeLessThanOrEqual(
    scale / 2 + Math.abs(readme) * 1e-12,
  );
}

/**
 * Asserts x equals a figure as the data README prints it ("0.1926", "8.1098e6", "-14.987"),
 * to the precision printed: |x - figure| <= half a unit of its last significant digit.
 */
export function expectReadme(x: number, figure: string): void {
  const m = /^-?(\d*)\.?(\d*)(?:e([-+]?\d+))?$/i.exec(figure);
  if (!m) throw new Error(`bad README figure ${figure}`);
  const v = Number(figure);
  const frac = m[2].length;
  const exp = m[3] ? Number(m[3]) : 0;
  const unit = 10 ** (exp - frac);
  expect(Math.abs(x - v), `${x} vs README ${figure}`).toBeLessThanOrEqual(unit / 2 + Math.abs(v) * 1e-12);
}

/**
 * Element-wise identity of two numeric arrays (Object.is, so -0 and NaN count), reporting the
 * first difference. Much faster than toEqual on arrays of 10^5 elements.
 */
export function expectSameArray(a: ArrayLike<number>, b: ArrayLike<number>, what = 'array'): void {
  expect(a.length, `${what} length`).toBe(b.length);
  for (let i = 0; i < a.length; i++) {
    if (!Object.is(a[i], b[i])) {
      expect(a[i], `${what}[${i}]`).toBe(b[i]);
    }
  }
}
