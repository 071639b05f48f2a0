// Colour-map presets and the transfer-function model, checked in Node (no page needed).
import { expect, test } from '@playwright/test';
import { PRESETS, divergingInterpolate, findPreset } from '../../web/widgets/colormaps';

// Moreland 2009, table of the cool-to-warm map in 8-bit sRGB (every 4th of 33 samples).
const MORELAND: [number, number, number, number][] = [
  [0, 59, 76, 192],
  [0.125, 98, 130, 234],
  [0.25, 141, 176, 254],
  [0.375, 184, 208, 249],
  [0.5, 221, 221, 221],
  [0.625, 245, 196, 173],
  [0.75, 244, 154, 123],
  [0.875, 222, 96, 77],
  [1, 180, 4, 38],
];

test("Cool to Warm follows Moreland's published diverging table", () => {
  const cool: [number, number, number] = [59 / 255, 76 / 255, 192 / 255];
  const warm: [number, number, number] = [180 / 255, 4 / 255, 38 / 255];
  for (const [x, r, g, b] of MORELAND) {
    const c = divergingInterpolate(cool, warm, x).map((v) => v * 255);
    // The table is rounded to integers; 1.5 allows for that and the colour-space constants.
    expect(Math.abs(c[0] - r), `r at ${x}`).toBeLessThan(1.5);
    expect(Math.abs(c[1] - g), `g at ${x}`).toBeLessThan(1.5);
    expect(Math.abs(c[2] - b), `b at ${x}`).toBeLessThan(1.5);
  }
});

test('every preset is sorted over [0, 1] with colours in [0, 1]', () => {
  for (const p of PRESETS) {
    expect(p.points.length, p.name).toBeGreaterThanOrEqual(2);
    expect(p.points[0].x, p.name).toBe(0);
    expect(p.points[p.points.length - 1].x, p.name).toBeCloseTo(1, 12);
    for (let i = 1; i < p.points.length; i++) expect(p.points[i].x, p.name).toBeGreaterThanOrEqual(p.points[i - 1].x);
    for (const q of p.points) for (const v of [q.r, q.g, q.b]) expect(v >= 0 && v <= 1, p.name).toBe(true);
  }
  for (const name of ['Cool to Warm', 'Viridis', 'Inferno', 'Grayscale', 'Rainbow (Jet)'])
    expect(findPreset(name), name).toBeTruthy();
});
