// The transfer-function widgets driven like a user would (mouse, keyboard, form controls),
// checked by what the image does. SPX scene, 200 x 200.
import { expect, test, type Page } from '@playwright/test';
import fs from 'node:fs';
import { canvasImage, compare, decodePNG, fullFrameAfter, fullFrames, meanBrightness, openDemo, viewerImage } from './helpers';

const QUERY = 'size=200&dataset=spx';

/** Page position of opacity point i of the editor (its geometry: 340 x 170 CSS pixels,
 *  padding 8 left/right/top and 26 at the bottom). */
async function pointPosition(page: Page, x: number, y: number): Promise<[number, number]> {
  const box = (await page.locator('.zs-opacity-canvas').boundingBox())!;
  return [box.x + 8 + x * (box.width - 16), box.y + 8 + (1 - y) * (box.height - 34)];
}

const opacity = (page: Page) => page.evaluate(() => window.__zsweep.model.opacity);

async function dragPoint(page: Page, index: number, toY: number): Promise<void> {
  const p = (await opacity(page))[index];
  const [x0, y0] = await pointPosition(page, p.x, p.y);
  const [, y1] = await pointPosition(page, p.x, toY);
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++) await page.mouse.move(x0, y0 + ((y1 - y0) * k) / 5);
  await page.mouse.up();
}

test.beforeEach(async ({ page }) => {
  await openDemo(page, QUERY);
});

test('dragging an opacity point down darkens the image, up brightens it; drags preview at reduced size', async ({ page }) => {
  const before = meanBrightness(await canvasImage(page));
  const frames0 = await page.evaluate(() => window.__zsweep.frames - window.__zsweep.fullFrames);
  let n = await fullFrames(page);
  await dragPoint(page, 2, 0.1);
  await fullFrameAfter(page, n);
  expect((await opacity(page))[2].y).toBeCloseTo(0.1, 1);
  const darker = meanBrightness(await canvasImage(page));
  expect(darker).toBeLessThan(before - 1);
  // The moves in between were drawn as reduced previews.
  expect(await page.evaluate(() => window.__zsweep.frames - window.__zsweep.fullFrames)).toBeGreaterThan(frames0);
  expect(await page.evaluate(() => window.__zsweep.lastRender!.reduced)).toBe(false);

  // Point 1 (x 0.45, y 0.15) has room above: the medium there is thin, so more extinction
  // means more emission reaching the eye.
  n = await fullFrames(page);
  await dragPoint(page, 1, 0.9);
  await fullFrameAfter(page, n);
  expect((await opacity(page))[1].y).toBeCloseTo(0.9, 1);
  const brighter = meanBrightness(await canvasImage(page));
  expect(brighter).toBeGreaterThan(darker + 1);
});

test('a colour preset changes the image: Grayscale gives grey pixels only', async ({ page }) => {
  const colourful = await canvasImage(page);
  let chroma = 0;
  for (let i = 0; i < colourful.data.length; i += 4)
    chroma = Math.max(chroma, Math.abs(colourful.data[i] - colourful.data[i + 2]));
  expect(chroma, 'Cool to Warm has blue and red pixels').toBeGreaterThan(40);

  const n = await fullFrames(page);
  await page.getByLabel('Colour map').selectOption('Grayscale');
  await fullFrameAfter(page, n);
  const grey = await canvasImage(page);
  let maxSpread = 0;
  for (let i = 0; i < grey.data.length; i += 4) {
    const [r, g, b] = [grey.data[i], grey.data[i + 1], grey.data[i + 2]];
    maxSpread = Math.max(maxSpread, Math.abs(r - g), Math.abs(g - b));
  }
  expect(maxSpread).toBeLessThanOrEqual(1);
  expect(meanBrightness(grey)).toBeGreaterThan(2);
});

test('keyboard: Tab selects points, arrows move them, Delete removes, Tab leaves at the end', async ({ page }) => {
  const editor = page.locator('.zs-opacity-canvas');
  await editor.focus();
  const status = page.locator('.zs-status');
  await expect(status).toHaveText(/Point 1 of 4/);
  await page.keyboard.press('Tab');
  await page.keyboard.press('Tab');
  await expect(status).toHaveText(/Point 3 of 4/);
  const before = meanBrightness(await canvasImage(page));
  const n = await fullFrames(page);
  for (let k = 0; k < 7; k++) await page.keyboard.press('Shift+ArrowDown');
  await expect.poll(async () => (await opacity(page))[2].y).toBeCloseTo(0.1, 5);
  await fullFrameAfter(page, n);
  expect(meanBrightness(await canvasImage(page))).toBeLessThan(before - 1);

  await page.keyboard.press('Delete');
  expect(await opacity(page)).toHaveLength(3);
  await page.keyboard.press('End');
  await expect(status).toHaveText(/Point 3 of 3/);
  await page.keyboard.press('Tab');
  expect(await page.evaluate(() => document.activeElement?.classList.contains('zs-opacity-canvas'))).toBe(false);
});

test('click adds a point, double-click removes it', async ({ page }) => {
  const [x, y] = await pointPosition(page, 0.25, 0.6);
  await page.mouse.click(x, y);
  const pts = await opacity(page);
  expect(pts).toHaveLength(5);
  const added = pts.findIndex((p) => Math.abs(p.x - 0.25) < 0.01);
  expect(pts[added].y).toBeCloseTo(0.6, 1);
  await page.mouse.dblclick(x, y);
  // The double-click's first click lands on the new point (selects it), the second removes it.
  await expect.poll(async () => (await opacity(page)).length).toBe(4);
});

test('range controls set the scalar range the TF spans, and reset it to the data range', async ({ page }) => {
  const min = page.getByLabel('Min', { exact: true });
  const max = page.getByLabel('Max', { exact: true });
  await min.fill('0.5');
  await min.press('Enter');
  await max.fill('0.9');
  await max.press('Enter');
  // Both edits reach the viewer asynchronously: wait for the pair, not for the first alone.
  await expect
    .poll(async () => {
      const pts = (await page.evaluate(() => window.__zsweep.viewer.transferFunction!)).points;
      return [pts[0][0], pts[pts.length - 1][0]];
    })
    .toEqual([0.5, 0.9]);
  // min >= max is refused and flagged; the model keeps its range.
  await min.fill('2');
  await min.press('Enter');
  await expect(min).toHaveAttribute('aria-invalid', 'true');
  expect(await page.evaluate(() => window.__zsweep.model.range)).toEqual([0.5, 0.9]);
  await page.getByRole('button', { name: 'Reset to data range' }).click();
  const data = await page.evaluate(() => window.__zsweep.lastLoad!.scalarRange);
  expect(await page.evaluate(() => window.__zsweep.model.range)).toEqual(data);
  await expect(min).toHaveAttribute('aria-invalid', 'false');
});

test('the opacity scale slider is logarithmic and lowers the brightness', async ({ page }) => {
  const slider = page.getByLabel(/Opacity scale/);
  const before = meanBrightness(await canvasImage(page));
  const scale0 = await page.evaluate(() => window.__zsweep.model.scale);
  const v = Number(await slider.inputValue());
  expect(v).toBeCloseTo(Math.log10(scale0), 2);
  const n = await fullFrames(page);
  await slider.fill(String(v - 1));
  await fullFrameAfter(page, n);
  expect(await page.evaluate(() => window.__zsweep.model.scale)).toBeCloseTo(scale0 / 10, 6);
  expect(meanBrightness(await canvasImage(page))).toBeLessThan(before * 0.7);
});

test('save and load the TF JSON; a bad TF file is reported and changes nothing', async ({ page }, testInfo) => {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Save transfer function' }).click();
  const file = await (await download).path();
  const saved = JSON.parse(fs.readFileSync(file!, 'utf8'));
  const model = await page.evaluate(() => window.__zsweep.model.toJSON());
  expect(saved).toEqual(model);
  expect(saved.points.length).toBeGreaterThan(2);

  // Load a grey ramp made by hand (no editor metadata): custom colours.
  const grey = {
    points: [
      [0.2, 0, 0, 0, 0],
      [1, 1, 1, 1, 1],
    ],
    scale: saved.scale,
  };
  const n = await fullFrames(page);
  await page
    .locator('.zs-tf-file input[type=file]')
    .setInputFiles({ name: 'grey.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(grey)) });
  await fullFrameAfter(page, n);
  expect(await page.evaluate(() => window.__zsweep.viewer.transferFunction!.points.map((p) => p[0]))).toEqual([0.2, 1]);
  await expect(page.getByLabel('Colour map')).toHaveValue('');
  const greyImage = await canvasImage(page);

  // Re-load what was saved: the preset and curve come back, and so does the image.
  const savedPath = testInfo.outputPath('saved-tf.json');
  fs.writeFileSync(savedPath, JSON.stringify(saved));
  const n2 = await fullFrames(page);
  await page.locator('.zs-tf-file input[type=file]').setInputFiles(savedPath);
  await fullFrameAfter(page, n2);
  await expect(page.getByLabel('Colour map')).toHaveValue('Cool to Warm');
  expect(await page.evaluate(() => window.__zsweep.model.opacity)).toEqual(
    saved.editor.opacity.map(([x, y]: number[]) => ({ x, y })),
  );
  const savedImage = await canvasImage(page);
  expect(compare(savedImage, greyImage, 0).maxChannelDiff).toBeGreaterThan(20);

  // A TF with unsorted points is refused with its reason; nothing changes.
  const before = await page.evaluate(() => window.__zsweep.viewer.transferFunction);
  await page.locator('.zs-tf-file input[type=file]').setInputFiles({
    name: 'bad.json',
    mimeType: 'application/json',
    buffer: Buffer.from('{"points": [[1, 0, 0, 0, 1], [0, 1, 1, 1, 1]]}'),
  });
  await expect(page.getByRole('alert')).toContainText('INVALID_TRANSFER_FUNCTION');
  await expect(page.getByRole('alert')).toContainText('sorted');
  expect(await page.evaluate(() => window.__zsweep.viewer.transferFunction)).toEqual(before);
  expect(compare(await canvasImage(page), savedImage, 0).maxChannelDiff).toBe(0);
});

test('Export PNG downloads the rendered frame', async ({ page }) => {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export PNG' }).click();
  const d = await download;
  expect(d.suggestedFilename()).toBe('spx.png');
  const png = decodePNG(fs.readFileSync((await d.path())!));
  expect(compare(png, await viewerImage(page), 0).maxChannelDiff).toBe(0);
  expect(compare(png, await canvasImage(page), 0).maxChannelDiff).toBe(0);
});
