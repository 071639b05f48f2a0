// The demo page as a whole: accessible names and focus order, dataset and scalar pickers,
// statistics on screen, and vertex-order reuse between frames.
import { expect, test } from '@playwright/test';
import { canvasImage, compare, fullFrameAfter, fullFrames, openDemo, viewerImage, watchPage } from './helpers';

test.beforeEach(async ({ page }) => {
  await openDemo(page, 'size=160');
});

test('every control has an accessible name, and the canvas and editor are focusable with a visible ring', async ({ page }) => {
  const unnamed = await page.evaluate(() =>
    [...document.querySelectorAll<HTMLElement>('input, select, button, canvas, [role=button]')]
      .filter((el) => {
        const labelled =
          (el as HTMLInputElement).labels?.length || el.getAttribute('aria-label') || el.getAttribute('aria-labelledby');
        const text = el.tagName === 'BUTTON' || el.getAttribute('role') === 'button' ? el.textContent?.trim() : '';
        return !labelled && !text;
      })
      .map((el) => el.outerHTML.slice(0, 80)),
  );
  expect(unnamed).toEqual([]);
  for (const sel of ['#view', '.zs-opacity-canvas']) {
    const el = page.locator(sel);
    await el.focus();
    // Keyboard focus (focus-visible) draws an outline.
    await page.keyboard.press('Shift');
    const outline = await el.evaluate((e) => getComputedStyle(e).outlineStyle);
    expect(outline, sel).not.toBe('none');
  }
  await expect(page.locator('#view')).toHaveAttribute('role', 'application');
  await expect(page.locator('.zs-opacity-canvas')).toHaveAttribute('aria-roledescription', 'opacity curve editor');
});

test('the dataset picker loads another scene; statistics follow', async ({ page }) => {
  const problems = watchPage(page);
  const image = await canvasImage(page);
  const n = await fullFrames(page);
  await page.getByLabel('Dataset').selectOption('disk_out_ref');
  await page.waitForFunction(() => window.__zsweep.viewer.loadReport?.fileName === 'disk_out_ref.vtk');
  await fullFrameAfter(page, n);
  await expect(page.locator('#mesh-info')).toContainText('7,472 hexahedra');
  await expect(page.locator('#stats')).toContainText('Frame time');
  await expect(page.locator('#stats')).toContainText('Intersections');
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBeGreaterThan(20);
  expect(problems).toEqual([]);
});

test('the scalar picker re-reads the file with another array, keeping the view', async ({ page }) => {
  const n0 = await fullFrames(page);
  await page.getByLabel('Dataset').selectOption('disk_out_ref');
  await page.waitForFunction(() => window.__zsweep.viewer.loadReport?.fileName === 'disk_out_ref.vtk');
  await fullFrameAfter(page, n0);
  const camera = await page.evaluate(() => window.__zsweep.viewer.camera);
  const scalars = await page.locator('#scalar').locator('option').allTextContents();
  expect(scalars).toEqual(expect.arrayContaining(['Temp', 'Pres', 'Speed']));
  const image = await canvasImage(page);
  const n = await fullFrames(page);
  await page.locator('#scalar').selectOption('Speed');
  await page.waitForFunction(() => window.__zsweep.viewer.loadReport?.mesh.scalarName === 'Speed');
  await fullFrameAfter(page, n);
  expect(await page.evaluate(() => window.__zsweep.viewer.camera)).toEqual(camera);
  const range = await page.evaluate(() => window.__zsweep.viewer.loadReport!.scalarRange);
  expect(range[0]).toBeCloseTo(0, 6);
  expect(range[1]).toBeCloseTo(22.4188, 3);
  expect(await page.evaluate(() => window.__zsweep.model.range)).toEqual(range);
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBeGreaterThan(10);
});

test('the vertex order is reused between frames by default, and not when turned off', async ({ page }) => {
  const stats = await page.evaluate(async () => {
    const v = window.__zsweep.viewer;
    const c = v.camera!;
    const moved = { ...c, eye: [c.eye[0] * 1.01, c.eye[1], c.eye[2]] };
    await v.setCamera(moved);
    const reused = (await v.render()).stats.orderReused;
    await v.setOptions({ reuseOrder: false });
    await v.setCamera(c);
    const fresh = (await v.render()).stats.orderReused;
    return { reused, fresh };
  });
  expect(stats).toEqual({ reused: true, fresh: false });
});

test('setSize changes the image size; the canvas shows the new frame pixel for pixel', async ({ page }) => {
  const r = await page.evaluate(async () => {
    const v = window.__zsweep.viewer;
    v.canvas.style.width = '120px';
    v.canvas.style.height = '90px';
    v.setSize(120, 90);
    const f = await v.render();
    return [f.width, f.height, v.width, v.height];
  });
  expect(r).toEqual([120, 90, 120, 90]);
  const shown = await canvasImage(page);
  expect([shown.width, shown.height]).toEqual([120, 90]);
  expect(compare(shown, await viewerImage(page), 0).maxChannelDiff).toBe(0);
});

test('the isolated demo renders its tiles on as many threads as the machine has (up to the pool)', async ({ page }) => {
  expect(await page.evaluate(() => globalThis.crossOriginIsolated)).toBe(true);
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  const used = await page.evaluate(() => window.__zsweep.lastRender?.stats.threadsUsed);
  expect(used).toBe(Math.max(1, Math.min(cores, 5)));
});
