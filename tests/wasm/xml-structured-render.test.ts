// A structured VTK XML file and VTK's own conversion of it to .vtu (vtkAppendFilter; both
// written by tests/loaders/gen/xml_vtk.py) render the same image, pixel for pixel.
import { readFileSync } from 'node:fs';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { ZSweepRenderer } from '../../web/core/renderer';
import type { MeshData, TransferFunctionJSON } from '../../web/core/types';
import { loadMesh } from '../../web/loaders';
import { GRAY_TF, REPO, frame } from './scenes';

const fixture = (name: string) =>
  loadMesh(new Uint8Array(readFileSync(`${REPO}tests/loaders/fixtures/xml/${name}`)), { fileName: name });

/** GRAY_TF's points spread over the mesh's scalar range. */
function tfFor(m: MeshData): TransferFunctionJSON {
  const [lo, hi] = m.scalarRange;
  return { points: GRAY_TF.points.map(([s, ...rest]) => [lo + s * (hi - lo), ...rest] as (typeof GRAY_TF.points)[number]) };
}

let r: ZSweepRenderer;
beforeEach(async () => {
  r = await ZSweepRenderer.create();
});
afterEach(() => r.dispose());

function render(
  m: MeshData,
  tf: TransferFunctionJSON,
  view: [number, number, number],
): { rgba: Uint8ClampedArray; f: Float32Array } {
  r.setMesh(m);
  r.setTransferFunction(tf);
  r.setCamera(frame(m.bounds, view, 'perspective'));
  r.setOptions({ width: 96, height: 96 });
  r.render();
  return { rgba: r.readPixels().slice(), f: r.readFloatPixels().slice() };
}

describe.each([
  ['i_appended_raw_zlib.vti', 'i_ref.vtu'],
  ['s_bigendian_binary_uint64.vts', 's_ref.vtu'],
])("%s and VTK's conversion %s", (structured, ref) => {
  test.each([[[1, 0.6, 0.4]], [[-0.3, -1, 0.7]]] as [[number, number, number]][])('render identically from %j', (view) => {
    const a = fixture(structured);
    const b = fixture(ref);
    const tf = tfFor(b);
    const ia = render(a, tf, view);
    const ib = render(b, tf, view);
    let lit = 0;
    for (let i = 3; i < ib.rgba.length; i += 4) if (ib.rgba[i] > 0) lit++;
    expect(lit).toBeGreaterThan(96 * 96 * 0.1); // the mesh covers part of the image
    expect(Buffer.from(ia.rgba).equals(Buffer.from(ib.rgba))).toBe(true);
    expect(Buffer.from(ia.f.buffer).equals(Buffer.from(ib.f.buffer))).toBe(true);
  });
});
