// Failures keep what was shown: a bad file, a bad transfer function or camera leaves the
// previous mesh, TF, camera and image, and the page says what went wrong. Also loading by
// drag-and-drop, with its progress phases.
import { expect, test, type Page } from '@playwright/test';
import fs from 'node:fs';
import path from 'node:path';
import { REPO, canvasImage, compare, fullFrameAfter, fullFrames, openDemo, shownState as state } from './helpers';

test.beforeEach(async ({ page }) => {
  await openDemo(page, 'size=160&dataset=spx');
});

const BAD_FILES = [
  {
    name: 'garbage.vtk',
    text: '# vtk DataFile Version 4.2\nnot a mesh\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 10 float\n\x00\x01',
    code: /PARSE_ERROR|INVALID_MESH/,
  },
  // A TOFF whose tetrahedron names point 7 of 4.
  { name: 'bad-id.off', text: '4 1\n0 0 0 0\n1 0 0 1\n0 1 0 0\n0 0 1 1\n0 1 2 7\n', code: /INVALID_MESH/ },
  {
    name: 'poly.vtk',
    text: '# vtk DataFile Version 3.0\npoly\nASCII\nDATASET POLYDATA\nPOINTS 1 float\n0 0 0\n',
    code: /UNSUPPORTED_FORMAT|PARSE_ERROR/,
  },
];

for (const bad of BAD_FILES) {
  test(`a bad file (${bad.name}) shows its error and keeps the mesh and the image`, async ({ page }) => {
    const before = await state(page);
    const image = await canvasImage(page);
    const errors = await page.evaluate(() => window.__zsweep.errors.length);
    await page
      .locator('#file')
      .setInputFiles({ name: bad.name, mimeType: 'application/octet-stream', buffer: Buffer.from(bad.text, 'binary') });
    await page.waitForFunction((n) => window.__zsweep.errors.length > n, errors);
    const alert = page.getByRole('alert');
    await expect(alert).toBeVisible();
    await expect(alert).toHaveText(bad.code);
    expect(await state(page)).toEqual(before);
    // Nothing was drawn: the canvas still shows the SPX frame, and a new frame is identical.
    expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBe(0);
    await page.evaluate(() => window.__zsweep.viewer.render());
    expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBe(0);
    await expect(page.locator('#mesh-info')).toContainText('spx.off');
  });
}

test('a bad transfer function or camera is refused with its code; state and image stay', async ({ page }) => {
  const before = await state(page);
  const image = await canvasImage(page);
  const tfError = await page.evaluate(() =>
    window.__zsweep.viewer.setTransferFunction({ points: [[0, 0, 0, 0, -1]] } as never).then(
      () => 'accepted',
      (e: { code: string; message: string }) => `${e.code}: ${e.message}`,
    ),
  );
  expect(tfError).toMatch(/^INVALID_TRANSFER_FUNCTION: .*tau/);
  const camError = await page.evaluate(() =>
    window.__zsweep.viewer
      .setCamera({ eye: [1, 2, 3], target: [1, 2, 3], up: [0, 0, 1], projection: 'perspective', fovy: 30 })
      .then(
        () => 'accepted',
        (e: { code: string }) => e.code,
      ),
  );
  expect(camError).toBe('INVALID_CAMERA');
  expect(await state(page)).toEqual(before);
  await page.evaluate(() => window.__zsweep.viewer.render());
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBe(0);
});

test('a dropped file loads, with read, parse, preprocess and render progress', async ({ page }) => {
  const image = await canvasImage(page);
  await page.evaluate(() => (window.__zsweep.progress.length = 0));
  const bytes = fs.readFileSync(path.join(REPO, 'public/data/post_small_tet.vtk'));
  const n = await fullFrames(page);
  await page.evaluate(
    ([b64, name]) => {
      const bin = atob(b64);
      const data = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) data[i] = bin.charCodeAt(i);
      const dt = new DataTransfer();
      dt.items.add(new File([data], name));
      const zone = document.getElementById('drop-zone')!;
      zone.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
      zone.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    [bytes.toString('base64'), 'post_small_tet.vtk'],
  );
  await page.waitForFunction(() => window.__zsweep.viewer.loadReport?.fileName === 'post_small_tet.vtk');
  await fullFrameAfter(page, n);
  await expect(page.locator('#mesh-info')).toContainText('8,750 tetrahedra');
  await expect(page.getByRole('alert')).toBeHidden();
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBeGreaterThan(20);

  // Each phase reports 0 .. 1, in the order of the pipeline.
  const log = await page.evaluate(() => window.__zsweep.progress);
  const phases = ['read', 'parse', 'preprocess', 'render'];
  let last = -1;
  for (const phase of phases) {
    const first = log.findIndex((p) => p.phase === phase);
    const done = log.findIndex((p) => p.phase === phase && p.fraction === 1);
    expect(first, `${phase} reported`).toBeGreaterThan(last);
    expect(done, `${phase} finished`).toBeGreaterThanOrEqual(first);
    last = first;
  }
  for (const p of log) expect(p.fraction >= 0 && p.fraction <= 1).toBe(true);
});

test('after dispose every call rejects with ABORTED', async ({ page }) => {
  const codes = await page.evaluate(async () => {
    const v = window.__zsweep.viewer;
    v.dispose();
    const code = (p: Promise<unknown>) =>
      p.then(
        () => 'ok',
        (e: { code: string }) => e.code,
      );
    return [await code(v.render()), await code(v.load(new ArrayBuffer(4))), await code(v.readPixels())];
  });
  expect(codes).toEqual(['ABORTED', 'ABORTED', 'ABORTED']);
});
