// Issue 13: "a structured file and VTK's own conversion of it to an unstructured grid must give
// the same image". Each legacy structured fixture (tests/loaders/gen/legacy_vtk.py) and its
// vtkAppendFilter conversion are loaded and rendered by the WASM module; the images are equal
// bit for bit, 8-bit and float.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { frameBounds } from '../../web/core/camera';
import { defaultTransferFunction } from '../../web/core/defaults';
import { ZSweepRenderer } from '../../web/core/renderer';
import { loadMesh } from '../../web/loaders';
import type { MeshData } from '../../web/core/types';
import { REPO } from './scenes';

const SIZE = 96;
const read = (name: string) => new Uint8Array(readFileSync(`${REPO}tests/loaders/fixtures/legacy/${name}`));

let r: ZSweepRenderer;
beforeAll(async () => {
  r = await ZSweepRenderer.create({ build: 'single' });
});
afterAll(() => r.dispose());

/** Renders a mesh framed as the viewer frames it, with the default transfer function. */
function render(m: MeshData): { rgba: Uint8ClampedArray; float: Float32Array } {
  r.setMesh(m);
  r.setTransferFunction(defaultTransferFunction(m.scalarRange, m.bounds));
  r.setCamera(frameBounds(m.bounds));
  r.setOptions({ width: SIZE, height: SIZE });
  r.render();
  return { rgba: r.readPixels().slice(), float: r.readFloatPixels().slice() };
}

function covered(rgba: Uint8ClampedArray): number {
  let n = 0;
  for (let i = 3; i < rgba.length; i += 4) if (rgba[i] > 0) n++;
  return n;
}

function firstDifference(a: ArrayLike<number>, b: ArrayLike<number>): number {
  for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return i;
  return a.length === b.length ? -1 : Math.min(a.length, b.length);
}

const NAMES = ['image', 'rectilinear', 'curvilinear', 'blanked'].flatMap((n) => [`${n}_ascii`, `${n}_binary`]);

describe.each(NAMES)("%s.vtk renders as VTK's unstructured conversion of it", (name) => {
  test.each(['temperature', 'velocity (Magnitude)', 'material'])('scalar %s: identical images', (scalar) => {
    const a = render(loadMesh(read(`${name}.vtk`), { scalar }));
    const b = render(loadMesh(read(`${name}_ug.vtk`), { scalar }));
    expect(covered(a.rgba)).toBeGreaterThan(SIZE * SIZE * 0.2);
    expect(firstDifference(a.rgba, b.rgba)).toBe(-1);
    expect(firstDifference(a.float, b.float)).toBe(-1);
  });
});

test('the comparison sees a difference: another scalar, or blanked cells shown, change the image', () => {
  const t = render(loadMesh(read('curvilinear_binary.vtk'), { scalar: 'temperature' }));
  const v = render(loadMesh(read('curvilinear_binary.vtk'), { scalar: 'velocity (Magnitude)' }));
  expect(firstDifference(t.rgba, v.rgba)).toBeGreaterThanOrEqual(0);
  // The blanked grid with its ghost array ignored (the same cells, none hidden) renders differently.
  const blanked = loadMesh(read('blanked_binary.vtk'));
  const text = new TextDecoder('latin1').decode(read('blanked_ascii.vtk')).replace(/vtkGhostType/g, 'notGhost');
  const shown = loadMesh(
    Uint8Array.from(text, (c) => c.charCodeAt(0)),
    { scalar: 'temperature' },
  );
  expect(shown.report.cells).toBe(blanked.report.cells + 3);
  expect(firstDifference(render(blanked).rgba, render(shown).rgba)).toBeGreaterThanOrEqual(0);
});
