/**
 * Property-based fuzzing of parseTransferFunction and parseCamera, seeded from the scenes'
 * JSON (public/scenes, scripts/default-scene): values replaced by hostile ones (NaN,
 * Infinity, -0, 1e308, strings, null, arrays of the wrong length, objects), entries
 * dropped, duplicated, swapped and reordered, keys removed or added; and the JSON text
 * itself mutated byte by byte. Whatever the input, the parser returns a clean copy that
 * satisfies the contract (and parses to itself again), or throws a ZSweepError with its code
 * (INVALID_TRANSFER_FUNCTION / INVALID_CAMERA) and a message; never another exception.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { parseCamera, parseTransferFunction } from '../../web/core/validate';
import { fcParams, jsonSeeds } from './seeds';

const hostileValue = fc.oneof(
  fc.constantFrom(NaN, Infinity, -Infinity, -0, 0, 1, -1, 1e308, -1e308, 5e-324, 1e-300, 0.5, 180, 1e300, 2, 1 + 2 ** -52),
  fc.constantFrom(
    null,
    undefined,
    true,
    '1',
    '',
    'perspective',
    'orthographic',
    [],
    {},
    [1, 2, 3],
    [0, 0, 0],
    [1, 2],
    [NaN, 0, 0],
  ),
  fc.double(),
  fc.integer(),
  fc.jsonValue({ maxDepth: 2 }),
);

type Path = (string | number)[];

/** Every path to a value inside v (arrays and plain objects), v itself included. */
function paths(v: unknown, prefix: Path = [], out: Path[] = []): Path[] {
  out.push(prefix);
  if (Array.isArray(v)) v.forEach((x, i) => paths(x, [...prefix, i], out));
  else if (v && typeof v === 'object')
    for (const k of Object.keys(v)) paths((v as Record<string, unknown>)[k], [...prefix, k], out);
  return out;
}

type Edit =
  | { op: 'set'; at: number; v: unknown }
  | { op: 'drop' | 'dup' | 'swap' | 'reverse'; at: number }
  | { op: 'key'; at: number; k: string; v: unknown };
const editArb: fc.Arbitrary<Edit> = fc.oneof(
  { weight: 4, arbitrary: fc.record({ op: fc.constant('set' as const), at: fc.nat(), v: hostileValue }) },
  {
    weight: 1,
    arbitrary: fc.record({
      op: fc.constantFrom('drop' as const, 'dup' as const, 'swap' as const, 'reverse' as const),
      at: fc.nat(),
    }),
  },
  {
    weight: 1,
    arbitrary: fc.record({
      op: fc.constant('key' as const),
      at: fc.nat(),
      k: fc.constantFrom('scale', 'projection', 'height', 'fovy', 'eye', 'up', 'points', '__proto__', 'constructor', 'extra'),
      v: hostileValue,
    }),
  },
);

/** Applies the edits to a deep copy. */
function edit(seed: unknown, edits: Edit[]): unknown {
  let root: unknown = structuredClone(seed);
  for (const e of edits) {
    const all = paths(root);
    const p = all[e.at % all.length];
    // JSON of any shape, indexed by the path's keys.
    type Node = Record<string | number, unknown> & unknown[];
    const at = (keys: (string | number)[]) => keys.reduce<unknown>((o, k) => (o as Node)[k], root) as Node;
    const parent = p.length ? at(p.slice(0, -1)) : undefined;
    const key = p[p.length - 1];
    const here = at(p);
    switch (e.op) {
      case 'set': {
        const v = structuredClone(e.v); // the constants are shared between runs
        if (!parent) root = v;
        else parent[key] = v;
        break;
      }
      case 'key':
        if (here && typeof here === 'object' && !Array.isArray(here)) {
          if (e.v === undefined) delete here[e.k];
          else
            Object.defineProperty(here, e.k, {
              value: structuredClone(e.v),
              enumerable: true,
              writable: true,
              configurable: true,
            });
        }
        break;
      case 'drop':
        if (Array.isArray(parent)) parent.splice(key as number, 1);
        else if (parent) delete parent[key];
        break;
      case 'dup':
        if (Array.isArray(parent)) parent.splice(key as number, 0, structuredClone(here));
        break;
      case 'swap':
        if (Array.isArray(parent) && parent.length > 1) {
          const j = ((key as number) + 1) % parent.length;
          [parent[key as number], parent[j]] = [parent[j], parent[key as number]];
        }
        break;
      case 'reverse':
        if (Array.isArray(here)) here.reverse();
        break;
    }
  }
  return root;
}

/** Byte mutations of the JSON text; inputs that no longer parse as JSON are skipped. */
function mutateText(text: string, muts: { at: number; s: string; del: number }[]): unknown {
  let t = text;
  for (const m of muts) {
    const at = m.at % (t.length + 1);
    t = t.slice(0, at) + m.s + t.slice(at + m.del);
  }
  try {
    return JSON.parse(t);
  } catch {
    return undefined;
  }
}
const textMutArb = fc.record({
  at: fc.nat(),
  s: fc.oneof(
    fc.constantFrom('', '-', '0', '1e400', 'e9', '.', ',', '[', ']', '{}', 'null', '"x"', '1e-400', '9'),
    fc.string({ maxLength: 4 }),
  ),
  del: fc.integer({ min: 0, max: 6 }),
});

function expectError(e: unknown, code: string): string {
  if (!(e instanceof ZSweepError)) {
    const x = e as Error;
    throw new Error(`threw ${x?.constructor?.name ?? typeof e}, not ZSweepError: ${x?.message}\n${x?.stack ?? ''}`);
  }
  expect(e.code).toBe(code);
  expect(typeof e.message === 'string' && e.message.length > 0).toBe(true);
  return 'error';
}

function checkTF(input: unknown): string {
  let tf;
  try {
    tf = parseTransferFunction(input);
  } catch (e) {
    return expectError(e, 'INVALID_TRANSFER_FUNCTION');
  }
  // The contract: a non-empty list of [s, r, g, b, tau], sorted by s, r g b in [0, 1],
  // tau >= 0, everything finite; scale finite and >= 0 if given.
  expect(Array.isArray(tf.points) && tf.points.length > 0).toBe(true);
  tf.points.forEach((p, i) => {
    expect(p.length).toBe(5);
    for (const v of p) expect(Number.isFinite(v), `points[${i}] = ${p}`).toBe(true);
    for (let k = 1; k <= 3; k++) expect(p[k] >= 0 && p[k] <= 1).toBe(true);
    expect(p[4] >= 0).toBe(true);
    if (i > 0) expect(p[0] >= tf.points[i - 1][0]).toBe(true);
  });
  if (tf.scale !== undefined) expect(Number.isFinite(tf.scale) && tf.scale >= 0).toBe(true);
  // A clean copy: not the caller's arrays, and stable under a second parse.
  if (input && typeof input === 'object') expect(tf.points).not.toBe((input as { points: unknown }).points);
  expect(parseTransferFunction(tf)).toEqual(tf);
  return 'ok';
}

function checkCam(input: unknown): string {
  let c;
  try {
    c = parseCamera(input);
  } catch (e) {
    return expectError(e, 'INVALID_CAMERA');
  }
  for (const k of ['eye', 'target', 'up'] as const) {
    expect(c[k].length).toBe(3);
    for (const v of c[k]) expect(Number.isFinite(v)).toBe(true);
    if (input && typeof input === 'object') expect(c[k]).not.toBe((input as Record<string, unknown>)[k]);
  }
  const f = c.target.map((v, i) => v - c.eye[i]);
  const fl = Math.hypot(...f);
  const ul = Math.hypot(...c.up);
  expect(fl > 0 && ul > 0).toBe(true);
  const cr = [f[1] * c.up[2] - f[2] * c.up[1], f[2] * c.up[0] - f[0] * c.up[2], f[0] * c.up[1] - f[1] * c.up[0]];
  // Not parallel (within the parser's own relative 1e-12, minus rounding).
  expect(Math.hypot(...cr) > 1e-13 * fl * ul, `up ${c.up} against ${f}`).toBe(true);
  if (c.projection === 'orthographic') expect(Number.isFinite(c.height) && c.height > 0).toBe(true);
  else {
    expect(c.projection).toBe('perspective');
    expect(c.fovy > 0 && c.fovy < 180).toBe(true);
  }
  expect(parseCamera(c)).toEqual(c);
  return 'ok';
}

describe('JSON fuzzing', () => {
  const seeds = jsonSeeds();
  it('has seeds', () => {
    expect(seeds.tf.length).toBeGreaterThan(0);
    expect(seeds.camera.length).toBeGreaterThan(0);
  });

  for (const [name, list, check] of [
    ['parseTransferFunction', seeds.tf, checkTF],
    ['parseCamera', seeds.camera, checkCam],
  ] as const) {
    it(`${name}: values edited`, () => {
      const outcomes: Record<string, number> = {};
      fc.assert(
        fc.property(fc.nat({ max: list.length - 1 }), fc.array(editArb, { minLength: 1, maxLength: 4 }), (i, edits) => {
          const r = check(edit(list[i], edits));
          outcomes[r] = (outcomes[r] ?? 0) + 1;
        }),
        fcParams(1000),
      );
      expect(Object.keys(outcomes).length, JSON.stringify(outcomes)).toBe(2);
    });
    it(`${name}: JSON text mutated`, () => {
      fc.assert(
        fc.property(fc.nat({ max: list.length - 1 }), fc.array(textMutArb, { minLength: 1, maxLength: 3 }), (i, muts) => {
          const v = mutateText(JSON.stringify(list[i]), muts);
          if (v !== undefined) check(v);
        }),
        fcParams(1000),
      );
    });
    it(`${name}: any JSON value`, () => {
      fc.assert(
        fc.property(fc.jsonValue(), (v) => void check(v)),
        fcParams(500),
      );
    });
  }
});
