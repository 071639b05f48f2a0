// A render that runs out of memory loses nothing: in the demo, a frame whose framebuffers
// alone exceed the 4 GB of 32-bit WebAssembly memory (16384 x 16384, the core's largest image:
// RGBA8 + float RGBA is 20 bytes a pixel, ~5.4 GB) is refused with OUT_OF_MEMORY and a message
// naming the problem; the page shows the error; the canvas, the viewer's last frame, the mesh,
// the transfer function and the camera stay; failing again and again does not wear the module
// out; and back at the original size the viewer draws the very same image as before.
// Both WebAssembly builds (the pthread module where the page is cross-origin isolated, the
// single-thread one where it is not: the document's COOP/COEP headers are dropped on the way),
// and both ways of drawing (the worker onto a transferred OffscreenCanvas, the main thread).
import { expect, test, type Page } from '@playwright/test';
import { canvasImage, compare, openDemo, viewerImage, watchPage } from './helpers';

const SIZE = 160;
/** The core's largest image side (cpp/sweep/raster.h kMaxImageSize). */
const HUGE = 16384;

const state = (page: Page) =>
  page.evaluate(() => ({
    fileName: window.__zsweep.viewer.loadReport?.fileName,
    cells: window.__zsweep.viewer.loadReport?.core.cells,
    tf: window.__zsweep.viewer.transferFunction,
    camera: window.__zsweep.viewer.camera,
    loads: window.__zsweep.loads,
    size: [window.__zsweep.viewer.width, window.__zsweep.viewer.height],
  }));

/** Asks the viewer for a frame at w x h; what the promise settles with. */
const renderAt = (page: Page, w: number, h: number) =>
  page.evaluate(
    ([w, h]) => {
      const v = window.__zsweep.viewer;
      v.setSize(w, h);
      return v.render().then(
        (r) => ({ ok: true as const, width: r.width, height: r.height, cells: r.stats.cellsTotal, reduced: r.reduced }),
        (e: Error & { code?: string }) => ({
          ok: false as const,
          name: e.name,
          code: e.code,
          message: e.message,
          isError: e instanceof Error,
        }),
      );
    },
    [w, h],
  );

/** Removes the headers that make the demo's document cross-origin isolated. */
async function dropIsolation(page: Page): Promise<void> {
  await page.route(
    (url) => url.pathname === '/',
    async (route) => {
      const response = await route.fetch();
      const headers = { ...response.headers() };
      for (const h of ['cross-origin-opener-policy', 'cross-origin-embedder-policy']) delete headers[h];
      await route.fulfill({ response, headers });
    },
  );
}

for (const isolated of [true, false]) {
  for (const offscreen of [true, false]) {
    const setup = `${isolated ? 'isolated: pthread module' : 'not isolated: single-thread module'}, ${offscreen ? 'worker draws (OffscreenCanvas)' : 'main thread draws'}`;
    test(`a render that cannot fit in WebAssembly memory fails with OUT_OF_MEMORY and loses nothing (${setup})`, async ({
      page,
    }, testInfo) => {
      test.setTimeout(120_000);
      const problems = watchPage(page);
      if (!isolated) await dropIsolation(page);
      await openDemo(page, `size=${SIZE}&dataset=spx${offscreen ? '' : '&offscreen=0'}`);

      // The setup is the one this test names.
      expect(await page.evaluate(() => globalThis.crossOriginIsolated)).toBe(isolated);
      expect(await page.evaluate(() => window.__zsweep.viewer.usesOffscreenCanvas)).toBe(offscreen);
      const cores = await page.evaluate(() => navigator.hardwareConcurrency);
      const first = await page.evaluate(() => window.__zsweep.lastRender!);
      expect(first.stats.threadsUsed).toBe(isolated ? Math.max(1, Math.min(cores, 5)) : 1);
      expect([first.width, first.height, first.reduced]).toEqual([SIZE, SIZE, false]);

      const before = await state(page);
      expect(before.cells).toBeGreaterThan(1000);
      const shown = await canvasImage(page);
      const frame = await viewerImage(page);
      expect([frame.width, frame.height]).toEqual([SIZE, SIZE]);
      // The scene is on the canvas (so "unchanged" below means something).
      expect(compare(shown, frame, 0).maxChannelDiff).toBe(0);
      const meshInfo = await page.locator('#mesh-info').textContent();
      expect(meshInfo).toContain(before.cells!.toLocaleString('en'));
      const statsText = await page.locator('#stats').textContent();
      const counters = await page.evaluate(() => ({
        frames: window.__zsweep.frames,
        full: window.__zsweep.fullFrames,
        errors: window.__zsweep.errors.length,
      }));
      await expect(page.getByRole('alert')).toBeHidden();

      // Three times: a failure that leaked its framebuffers would make a later one abort the
      // module (INTERNAL) instead of refusing the frame.
      for (let attempt = 1; attempt <= 3; attempt++) {
        const r = await renderAt(page, HUGE, HUGE);
        expect(r.ok, `attempt ${attempt}: a ${HUGE}x${HUGE} render must not succeed`).toBe(false);
        if (r.ok) return;
        expect(r.isError).toBe(true);
        expect(r.name).toBe('ZSweepError');
        expect(r.code, `attempt ${attempt}: ${r.message}`).toBe('OUT_OF_MEMORY');
        expect(r.message).toMatch(/memory/i);
        expect(r.message).not.toMatch(/aborted/i);
        if (attempt === 1) testInfo.annotations.push({ type: 'refused', description: r.message });

        // The page says so.
        const alert = page.getByRole('alert');
        await expect(alert).toBeVisible();
        await expect(alert).toHaveText(/^OUT_OF_MEMORY: .*memory/i);
        const shownError = await page.evaluate(() => ({ last: window.__zsweep.lastError, n: window.__zsweep.errors.length }));
        expect(shownError.last).toEqual({ code: 'OUT_OF_MEMORY', message: r.message });
        expect(shownError.n).toBe(counters.errors + attempt);

        // Nothing was drawn or lost: the canvas, the viewer's last frame, the mesh and its
        // statistics, the transfer function and the camera are those of before.
        expect(compare(await canvasImage(page), shown, 0).maxChannelDiff, `attempt ${attempt}: canvas`).toBe(0);
        expect(compare(await viewerImage(page), frame, 0).maxChannelDiff, `attempt ${attempt}: last frame`).toBe(0);
        expect(await state(page)).toEqual({ ...before, size: [HUGE, HUGE] });
        expect(await page.locator('#mesh-info').textContent()).toBe(meshInfo);
        expect(await page.locator('#stats').textContent()).toBe(statsText);
        expect(await page.evaluate(() => ({ frames: window.__zsweep.frames, full: window.__zsweep.fullFrames }))).toEqual({
          frames: counters.frames,
          full: counters.full,
        });
      }

      // Back at the original size the viewer renders again, and the frame is the same image.
      const again = await renderAt(page, SIZE, SIZE);
      expect(again).toEqual({ ok: true, width: SIZE, height: SIZE, cells: before.cells, reduced: false });
      expect(await state(page)).toEqual(before);
      const after = await viewerImage(page);
      expect(compare(after, frame, 0).maxChannelDiff).toBe(0);
      expect(compare(await canvasImage(page), shown, 0).maxChannelDiff).toBe(0);
      await expect(page.locator('#mesh-info')).toHaveText(meshInfo!);
      await expect(page.locator('#stats')).toContainText(
        `Cells kept${first.stats.cellsKept.toLocaleString('en')} of ${before.cells!.toLocaleString('en')}`,
      );
      await expect(page.locator('#stats')).toContainText(`Image${SIZE} x ${SIZE}`);
      expect(await page.evaluate(() => window.__zsweep.fullFrames)).toBe(counters.full + 1);

      // And it keeps working: a camera further out gives another frame, and the old camera the old one.
      const changed = await page.evaluate(async () => {
        const v = window.__zsweep.viewer;
        const c = v.camera!;
        const original = (await v.readPixels()).data;
        await v.setCamera({ ...c, eye: c.eye.map((e, k) => e + (e - c.target[k]) * 0.5) });
        await v.render();
        const turned = (await v.readPixels()).data;
        await v.setCamera(c);
        await v.render();
        let n = 0;
        for (let i = 0; i < turned.length; i++) if (turned[i] !== original[i]) n++;
        return n;
      });
      expect(changed).toBeGreaterThan(100);
      expect(compare(await viewerImage(page), frame, 0).maxChannelDiff).toBe(0);
      expect(compare(await canvasImage(page), shown, 0).maxChannelDiff).toBe(0);
      expect(problems).toEqual([]);
    });
  }
}
