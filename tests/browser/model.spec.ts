// The transfer-function model and the camera helpers, in Node (no page): the JSON the
// widgets produce is exactly the colour map and the opacity curve they show, and framing
// puts every corner of the bounds inside the image.
import { expect, test } from '@playwright/test';
import fc from 'fast-check';
import { TransferFunctionModel, colorAt, opacityAt } from '../../web/widgets/tf-model';
import { PRESETS } from '../../web/widgets/colormaps';
import { frameBounds, orbit, pan, zoom, cameraFrame, type Bounds } from '../../web/viewer/camera';
import type { CameraJSON, TransferFunctionJSON } from '../../web/core/types';
import { parseCamera } from '../../web/core/validate';

/** The contract's TF evaluation, written independently of the model: piecewise linear in s,
 *  constant beyond the ends, at a step the later point holds. Returns [r, g, b, tau * scale]. */
function contractTF(tf: TransferFunctionJSON, s: number): number[] {
  const p = tf.points;
  const k = tf.scale ?? 1;
  const out = (q: number[]) => [q[1], q[2], q[3], q[4] * k];
  if (s < p[0][0]) return out(p[0]);
  // Last point with p.s <= s.
  let i = -1;
  for (let j = 0; j < p.length; j++) if (p[j][0] <= s) i = j;
  if (i === p.length - 1) return out(p[i]);
  const a = p[i];
  const b = p[i + 1];
  if (b[0] === a[0]) return out(b);
  const t = (s - a[0]) / (b[0] - a[0]);
  return out(a.map((v, m) => v + (b[m] - v) * t));
}

test('toJSON is exactly the colour map and the opacity curve, for any curve and preset', () => {
  fc.assert(
    fc.property(
      fc.constantFrom(...PRESETS.map((p) => p.name)),
      // Positions on a grid: points closer than the scalar's float resolution would merge in s.
      fc.array(
        fc.record({ x: fc.integer({ min: 0, max: 1000 }).map((k) => k / 1000), y: fc.double({ min: 0, max: 1, noNaN: true }) }),
        { minLength: 1, maxLength: 8 },
      ),
      fc.double({ min: -1e3, max: 1e3, noNaN: true }),
      fc.double({ min: 1e-2, max: 1e4, noNaN: true }),
      fc.double({ min: 0, max: 100, noNaN: true }),
      fc.array(
        fc.integer({ min: -20000, max: 120000 }).map((k) => k / 100000),
        { minLength: 5, maxLength: 20 },
      ),
      (preset, opacity, lo, width, scale, probes) => {
        const m = new TransferFunctionModel({ preset, opacity, range: [lo, lo + width], scale });
        const tf = m.toJSON();
        // Plain checks inside the property (an expect per probe would make a report step each).
        for (let i = 1; i < tf.points.length; i++)
          if (tf.points[i][0] < tf.points[i - 1][0]) throw new Error(`points not sorted at ${i}`);
        for (const x of probes) {
          const got = contractTF(tf, m.scalarAt(x));
          // At a step both take the later point (colorAt / opacityAt default to that side).
          const c = colorAt(m.colors, x);
          const o = opacityAt(m.opacity, x) * scale;
          for (let ch = 0; ch < 3; ch++)
            if (!(Math.abs(got[ch] - c[ch]) < 1e-6)) throw new Error(`colour ${ch} at x ${x}: ${got[ch]} vs ${c[ch]}`);
          if (!(Math.abs(got[3] - o) <= 1e-6 * Math.max(1, o))) throw new Error(`tau at x ${x}: ${got[3]} vs ${o}`);
        }
      },
    ),
    { numRuns: 200 },
  );
});

test('an opacity step (two points at one x) becomes a step in the JSON, the later point holding', () => {
  const m = new TransferFunctionModel({
    preset: 'Grayscale',
    opacity: [
      { x: 0, y: 0 },
      { x: 0.5, y: 0.2 },
      { x: 0.5, y: 0.9 },
      { x: 1, y: 1 },
    ],
    range: [0, 10],
    scale: 2,
  });
  const tf = m.toJSON();
  const at5 = tf.points.filter((p) => p[0] === 5);
  expect(at5.map((p) => p[4])).toEqual([0.2, 0.9]);
  expect(contractTF(tf, 5)[3]).toBeCloseTo(1.8, 12);
  expect(contractTF(tf, 4.999999)[3]).toBeCloseTo(0.4, 4);
});

test('setFromJSON round-trips: the same effective TF, and the editor state when saved with it', () => {
  const m = new TransferFunctionModel({
    preset: 'Viridis',
    opacity: [
      { x: 0, y: 0.1 },
      { x: 0.3, y: 0.7 },
      { x: 1, y: 0.4 },
    ],
    range: [-3, 7],
    scale: 0.25,
  });
  const saved = JSON.parse(JSON.stringify(m.toJSON()));
  const back = new TransferFunctionModel();
  back.setFromJSON(saved);
  expect(back.preset).toBe('Viridis');
  expect(back.opacity).toEqual(m.opacity);
  expect(back.range).toEqual([-3, 7]);
  expect(back.toJSON().points).toEqual(saved.points);

  // Without the editor metadata (a hand-written file): custom colours, same effective TF.
  const plain: TransferFunctionJSON = { points: saved.points, scale: saved.scale };
  const custom = new TransferFunctionModel();
  custom.setFromJSON(plain);
  expect(custom.preset).toBeNull();
  const again = custom.toJSON();
  for (const s of [-4, -3, -1.5, 0, 2.2, 6.9, 7, 8]) {
    const a = contractTF(again, s);
    const b = contractTF(plain, s);
    for (let k = 0; k < 4; k++) expect(a[k]).toBeCloseTo(b[k], 9);
  }

  // Metadata that no longer matches the points is ignored: the points win.
  const edited = { ...saved, points: saved.points.map((p: number[]) => [p[0], p[1], p[2], p[3], p[4] * 0.5]) };
  const e = new TransferFunctionModel();
  e.setFromJSON(edited);
  expect(e.preset).toBeNull();
  expect(contractTF(e.toJSON(), 0)[3]).toBeCloseTo(contractTF(edited, 0)[3], 9);
});

test('the model refuses bad input with ZSweepError and keeps its state', () => {
  const m = new TransferFunctionModel({ range: [0, 1] });
  const before = JSON.stringify(m.toJSON());
  expect(() => m.setRange(1, 1)).toThrow(expect.objectContaining({ code: 'INVALID_ARGUMENT' }));
  expect(() => m.setScale(-1)).toThrow(expect.objectContaining({ code: 'INVALID_ARGUMENT' }));
  expect(() => m.setPreset('No such map')).toThrow(expect.objectContaining({ code: 'INVALID_ARGUMENT' }));
  expect(() => m.setFromJSON({ points: [[0, 2, 0, 0, 1]] })).toThrow(
    expect.objectContaining({ code: 'INVALID_TRANSFER_FUNCTION' }),
  );
  expect(JSON.stringify(m.toJSON())).toBe(before);
  expect(m.removeOpacityPoint(0)).toBe(true);
  expect(m.removeOpacityPoint(0)).toBe(false); // the last point stays
  expect(m.opacity).toHaveLength(1);
});

/** Pixel coordinates (u, v in [-1, 1]) of a world point, by the contract's camera model. */
function project(c: CameraJSON, aspect: number, p: number[]): [number, number, number] {
  const f = cameraFrame(c);
  const d = [p[0] - c.eye[0], p[1] - c.eye[1], p[2] - c.eye[2]];
  const x = d[0] * f.right[0] + d[1] * f.right[1] + d[2] * f.right[2];
  const y = d[0] * f.up[0] + d[1] * f.up[1] + d[2] * f.up[2];
  const z = d[0] * f.forward[0] + d[1] * f.forward[1] + d[2] * f.forward[2];
  if (c.projection === 'orthographic') return [x / ((c.height * aspect) / 2), y / (c.height / 2), z];
  const t = Math.tan((c.fovy * Math.PI) / 360);
  return [x / (z * t * aspect), y / (z * t), z];
}

test('frameBounds puts every corner of the box in front of the eye and inside the image', () => {
  fc.assert(
    fc.property(
      fc.tuple(
        fc.double({ min: -100, max: 100, noNaN: true }),
        fc.double({ min: -100, max: 100, noNaN: true }),
        fc.double({ min: -100, max: 100, noNaN: true }),
      ),
      fc.tuple(
        fc.double({ min: 1e-3, max: 50, noNaN: true }),
        fc.double({ min: 1e-3, max: 50, noNaN: true }),
        fc.double({ min: 1e-3, max: 50, noNaN: true }),
      ),
      fc
        .tuple(
          fc.double({ min: -1, max: 1, noNaN: true }),
          fc.double({ min: -1, max: 1, noNaN: true }),
          fc.double({ min: -1, max: 1, noNaN: true }),
        )
        .filter((d) => Math.hypot(...d) > 0.1),
      fc.constantFrom('perspective' as const, 'orthographic' as const),
      fc.double({ min: 0.3, max: 3, noNaN: true }),
      (lo, size, direction, projection, aspect) => {
        const b: Bounds = [lo[0], lo[0] + size[0], lo[1], lo[1] + size[1], lo[2], lo[2] + size[2]];
        const c = frameBounds(b, { direction, projection, aspect });
        let widest = 0;
        let nearest = Infinity;
        let farthest = 0;
        for (const x of [b[0], b[1]])
          for (const y of [b[2], b[3]])
            for (const z of [b[4], b[5]]) {
              const [u, v, depth] = project(c, aspect, [x, y, z]);
              if (!(depth > 0)) throw new Error(`corner ${[x, y, z]} behind the eye`);
              if (!(Math.abs(u) <= 1 + 1e-9 && Math.abs(v) <= 1 + 1e-9))
                throw new Error(`corner ${[x, y, z]} outside: u ${u} v ${v}`);
              widest = Math.max(widest, Math.abs(u), Math.abs(v));
              nearest = Math.min(nearest, depth);
              farthest = Math.max(farthest, depth);
            }
        // ...and fills it: the widest corner reaches the margin (1 / 1.05), unless the eye had
        // to stay outside a box long along the view (then its near face is just in front).
        if (widest <= 0.9 && !(nearest < 0.02 * farthest)) throw new Error(`loose framing: widest corner at ${widest}`);
      },
    ),
    { numRuns: 300 },
  );
});

test('a box of no size still gets a valid camera, looking at it', () => {
  for (const projection of ['perspective', 'orthographic'] as const) {
    const c = frameBounds([1, 1, 2, 2, 3, 3], { projection });
    expect(() => parseCamera(c)).not.toThrow();
    expect(c.target).toEqual([1, 2, 3]);
  }
});

test('orbit keeps target and distance, pan moves eye and target together, zoom scales', () => {
  const c: CameraJSON = { eye: [3, -4, 2], target: [1, 1, 0], up: [0, 0, 1], projection: 'perspective', fovy: 30 };
  const d0 = cameraFrame(c).distance;
  const o = orbit(c, 0.7, -0.3);
  expect(o.target).toEqual(c.target);
  expect(cameraFrame(o).distance).toBeCloseTo(d0, 12);
  // A full turn about up' comes back.
  const back = orbit(orbit(c, Math.PI, 0), Math.PI, 0);
  for (let i = 0; i < 3; i++) expect(back.eye[i]).toBeCloseTo(c.eye[i], 9);
  // Panning by 100 px moves the target point by 100 px on the screen: its projection shifts.
  const p = pan(c, 100, 0, 200);
  const [u] = project(p, 1, c.target);
  expect(u).toBeCloseTo(1, 6); // 100 px of a 200 px image = half the width: u from 0 to 1
  expect(cameraFrame(zoom(c, 2)).distance).toBeCloseTo(d0 / 2, 12);
  const ortho: CameraJSON = { ...c, projection: 'orthographic', height: 4 };
  expect((zoom(ortho, 2) as { height: number }).height).toBe(2);
});
