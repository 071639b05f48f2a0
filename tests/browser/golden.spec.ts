// Golden images of the demo's scenes (public/scenes/*.json) at 256 x 256: the canvas as the
// page shows it, compared with tests/browser/golden-<dataset>.png. UPDATE_GOLDENS=1 rewrites
// them (look at them before committing).
import { expect, test } from '@playwright/test';
import { canvasImage, compare, coverage, expectGolden, openDemo, viewerImage, watchPage, type Tolerance } from './helpers';

// Same WASM, same browser: frames should match exactly; the margin lets the core change its
// summation order (exact integrator: 1e-4 per channel, so rounding may flip a level).
const TOLERANCE: Record<string, Tolerance> = {
  spx: { maxChannelDiff: 2, maxFraction: 0.002 },
  post_small_tet: { maxChannelDiff: 2, maxFraction: 0.002 },
  notch_stress: { maxChannelDiff: 2, maxFraction: 0.002 },
  disk_out_ref: { maxChannelDiff: 2, maxFraction: 0.002 },
};

for (const [dataset, tol] of Object.entries(TOLERANCE)) {
  test(`golden image: ${dataset}`, async ({ page }, testInfo) => {
    const problems = watchPage(page);
    await openDemo(page, `size=256&dataset=${dataset}`);
    const shown = await canvasImage(page);
    // The canvas shows exactly the frame the worker rendered.
    const rendered = await viewerImage(page);
    expect(compare(shown, rendered, 0).maxChannelDiff, 'canvas vs rendered frame').toBe(0);
    // A golden of an empty canvas would prove nothing.
    expect(coverage(shown), 'fraction of lit pixels').toBeGreaterThan(0.05);
    await expectGolden(testInfo, `golden-${dataset}`, shown, tol);
    expect(problems).toEqual([]);
  });
}

test('golden image without OffscreenCanvas (pixels sent to the page) matches too', async ({ page }, testInfo) => {
  await openDemo(page, 'size=256&dataset=spx&offscreen=0');
  expect(await page.evaluate(() => window.__zsweep.viewer.usesOffscreenCanvas)).toBe(false);
  // Compared with the golden the OffscreenCanvas path wrote, never writing it.
  await expectGolden(testInfo, 'golden-spx', await canvasImage(page), TOLERANCE.spx, { mayWrite: false });
});
