// Camera interaction on the canvas (mouse, wheel, keys, touch), reduced-resolution previews
// while dragging, and the "latest request wins" frame scheduling.
import { expect, test, type Page } from '@playwright/test';
import { canvasImage, compare, fullFrameAfter, fullFrames, openDemo, viewerImage } from './helpers';

type Cam = { eye: number[]; target: number[]; up: number[]; projection: string; fovy?: number; height?: number };
const camera = (page: Page) => page.evaluate(() => window.__zsweep.viewer.camera as Cam);
const dist = (a: number[], b: number[]) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const reducedFrames = (page: Page) => page.evaluate(() => window.__zsweep.frames - window.__zsweep.fullFrames);

test.beforeEach(async ({ page }) => {
  await openDemo(page, 'size=200&dataset=spx');
});

async function canvasCenter(page: Page): Promise<[number, number]> {
  const b = (await page.locator('#view').boundingBox())!;
  return [b.x + b.width / 2, b.y + b.height / 2];
}

test('left drag orbits about the target with reduced previews, then one full frame', async ({ page }) => {
  const c0 = await camera(page);
  const image = await canvasImage(page);
  const reduced0 = await reducedFrames(page);
  const n = await fullFrames(page);
  const [x, y] = await canvasCenter(page);
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) {
    await page.mouse.move(x + 10 * k, y + 3 * k);
    // Let a preview frame land now and then, as a user's slower drag would.
    if (k % 4 === 0) await page.waitForFunction((r) => window.__zsweep.frames - window.__zsweep.fullFrames > r, reduced0);
  }
  await page.mouse.up();
  await fullFrameAfter(page, n);
  const c1 = await camera(page);
  // Orbit: same target, same distance, another eye.
  expect(c1.target).toEqual(c0.target);
  expect(dist(c1.eye, c1.target)).toBeCloseTo(dist(c0.eye, c0.target), 6);
  expect(dist(c1.eye, c0.eye)).toBeGreaterThan(0.1 * dist(c0.eye, c0.target));
  expect(await reducedFrames(page)).toBeGreaterThan(reduced0);
  // The previews had a quarter of the pixels.
  const preview = await page.evaluate(() => window.__zsweep.lastPreview!);
  expect([preview.reduced, preview.width, preview.height]).toEqual([true, 100, 100]);
  const last = await page.evaluate(() => window.__zsweep.lastRender!);
  expect([last.reduced, last.width, last.height]).toEqual([false, 200, 200]);
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBeGreaterThan(20);
});

test('right drag and shift+drag pan: eye and target move together', async ({ page }) => {
  const [x, y] = await canvasCenter(page);
  for (const how of ['right', 'shift'] as const) {
    const c0 = await camera(page);
    const n = await fullFrames(page);
    if (how === 'shift') await page.keyboard.down('Shift');
    await page.mouse.move(x, y);
    await page.mouse.down({ button: how === 'right' ? 'right' : 'left' });
    await page.mouse.move(x + 30, y - 20, { steps: 4 });
    await page.mouse.up({ button: how === 'right' ? 'right' : 'left' });
    if (how === 'shift') await page.keyboard.up('Shift');
    await fullFrameAfter(page, n);
    const c1 = await camera(page);
    const shiftEye = c1.eye.map((v, i) => v - c0.eye[i]);
    const shiftTarget = c1.target.map((v, i) => v - c0.target[i]);
    expect(Math.hypot(...shiftTarget), how).toBeGreaterThan(0);
    for (let i = 0; i < 3; i++) expect(shiftEye[i]).toBeCloseTo(shiftTarget[i], 9);
  }
});

test('wheel zooms in and out', async ({ page }) => {
  const [x, y] = await canvasCenter(page);
  const c0 = await camera(page);
  await page.mouse.move(x, y);
  const n = await fullFrames(page);
  await page.mouse.wheel(0, -200);
  await fullFrameAfter(page, n);
  const c1 = await camera(page);
  expect(dist(c1.eye, c1.target)).toBeLessThan(0.9 * dist(c0.eye, c0.target));
  const n2 = await fullFrames(page);
  await page.mouse.wheel(0, 400);
  await fullFrameAfter(page, n2);
  expect(dist((await camera(page)).eye, c0.target)).toBeGreaterThan(1.1 * dist(c0.eye, c0.target));
});

test('keyboard on the focused canvas: arrows orbit, shift+arrows pan, +/- zoom, R resets', async ({ page }) => {
  const view = page.locator('#view');
  await view.focus();
  expect(await view.evaluate((el) => el === document.activeElement)).toBe(true);
  await expect(view).toHaveAttribute('aria-label', /arrow keys/);
  const framed = await page.evaluate(async () => {
    await window.__zsweep.viewer.resetCamera();
    return window.__zsweep.viewer.camera;
  });
  const c0 = await camera(page);
  await page.keyboard.press('ArrowLeft');
  const c1 = await camera(page);
  expect(c1.target).toEqual(c0.target);
  expect(dist(c1.eye, c0.eye)).toBeGreaterThan(0);
  await page.keyboard.press('Shift+ArrowUp');
  const c2 = await camera(page);
  expect(dist(c2.target, c1.target)).toBeGreaterThan(0);
  await page.keyboard.press('+');
  const c3 = await camera(page);
  expect(dist(c3.eye, c3.target)).toBeLessThan(dist(c2.eye, c2.target));
  await page.keyboard.press('-');
  await page.keyboard.press('-');
  const c4 = await camera(page);
  expect(dist(c4.eye, c4.target)).toBeGreaterThan(dist(c3.eye, c3.target));
  const n = await fullFrames(page);
  await page.keyboard.press('r');
  await fullFrameAfter(page, n);
  expect(await camera(page)).toEqual(framed);
  // The keys moved the camera, not the page.
  expect(await page.evaluate(() => window.scrollY)).toBe(0);
});

test('two touch pointers pinch to zoom; one orbits', async ({ page }) => {
  const c0 = await camera(page);
  const n = await fullFrames(page);
  await page.evaluate(() => {
    const el = document.getElementById('view')!;
    const r = el.getBoundingClientRect();
    const cx = r.left + r.width / 2;
    const cy = r.top + r.height / 2;
    const ev = (type: string, id: number, x: number, y: number) =>
      el.dispatchEvent(
        new PointerEvent(type, {
          pointerId: id,
          pointerType: 'touch',
          clientX: x,
          clientY: y,
          isPrimary: id === 1,
          bubbles: true,
          button: 0,
          buttons: 1,
        }),
      );
    ev('pointerdown', 1, cx - 20, cy);
    ev('pointerdown', 2, cx + 20, cy);
    for (let k = 1; k <= 5; k++) {
      ev('pointermove', 1, cx - 20 - 8 * k, cy);
      ev('pointermove', 2, cx + 20 + 8 * k, cy);
    }
    ev('pointerup', 1, cx - 60, cy);
    ev('pointerup', 2, cx + 60, cy);
  });
  await fullFrameAfter(page, n);
  const c1 = await camera(page);
  // Fingers spread from 40 to 120 px apart: about 3 times closer.
  const ratio = dist(c0.eye, c0.target) / dist(c1.eye, c1.target);
  expect(ratio).toBeGreaterThan(2);
  expect(ratio).toBeLessThan(4);

  // One finger orbits.
  const n2 = await fullFrames(page);
  await page.evaluate(() => {
    const el = document.getElementById('view')!;
    const r = el.getBoundingClientRect();
    const ev = (type: string, x: number) =>
      el.dispatchEvent(
        new PointerEvent(type, {
          pointerId: 3,
          pointerType: 'touch',
          clientX: x,
          clientY: r.top + 50,
          isPrimary: true,
          bubbles: true,
          button: 0,
          buttons: 1,
        }),
      );
    ev('pointerdown', r.left + 50);
    for (let k = 1; k <= 4; k++) ev('pointermove', r.left + 50 + 15 * k);
    ev('pointerup', r.left + 110);
  });
  await fullFrameAfter(page, n2);
  const c2 = await camera(page);
  expect(c2.target).toEqual(c1.target);
  expect(dist(c2.eye, c2.target)).toBeCloseTo(dist(c1.eye, c1.target), 6);
  expect(dist(c2.eye, c1.eye)).toBeGreaterThan(0.05 * dist(c1.eye, c1.target));
});

test('latest request wins: a burst of camera changes renders far fewer frames, ending on the last camera', async ({ page }) => {
  const result = await page.evaluate(async () => {
    const z = window.__zsweep;
    const v = z.viewer;
    const start = v.camera!;
    const before = z.frames;
    const renders: Promise<unknown>[] = [];
    const cams = [];
    for (let k = 1; k <= 12; k++) {
      const a = (k * Math.PI) / 24;
      const e = [start.eye[0] - start.target[0], start.eye[1] - start.target[1]];
      const cam = {
        ...start,
        eye: [
          start.target[0] + e[0] * Math.cos(a) - e[1] * Math.sin(a),
          start.target[1] + e[0] * Math.sin(a) + e[1] * Math.cos(a),
          start.eye[2],
        ],
      };
      cams.push(cam);
      // Not awaited: each call supersedes the previous one.
      renders.push(v.setCamera(cam).then(() => v.render()));
    }
    const frames = await Promise.all(renders);
    return { drawn: z.frames - before, resolved: frames.length, last: cams[cams.length - 1] };
  });
  expect(result.resolved).toBe(12);
  expect(result.drawn).toBeGreaterThanOrEqual(1);
  expect(result.drawn).toBeLessThan(6);
  expect(await camera(page)).toEqual(result.last);
  // The image on the canvas is the last camera's: a fresh render of it is identical.
  const shown = await canvasImage(page);
  await page.evaluate(() => window.__zsweep.viewer.render());
  expect(compare(await canvasImage(page), shown, 0).maxChannelDiff).toBe(0);
});

test('without OffscreenCanvas the page draws the previews and the final frame itself', async ({ page }) => {
  await openDemo(page, 'size=200&dataset=spx&offscreen=0');
  expect(await page.evaluate(() => window.__zsweep.viewer.usesOffscreenCanvas)).toBe(false);
  const reduced0 = await reducedFrames(page);
  const n = await fullFrames(page);
  const [x, y] = await canvasCenter(page);
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 6; k++) {
    await page.mouse.move(x - 12 * k, y);
    if (k === 3) await page.waitForFunction((r) => window.__zsweep.frames - window.__zsweep.fullFrames > r, reduced0);
  }
  await page.mouse.up();
  await fullFrameAfter(page, n);
  expect(await page.evaluate(() => window.__zsweep.lastPreview!.width)).toBe(100);
  expect(compare(await canvasImage(page), await viewerImage(page), 0).maxChannelDiff).toBe(0);
});
