// A page that only renders imports the viewer entry point alone: it must work, show the same
// frame as the demo, and ship none of the widgets' code.
import { expect, test, type Page } from '@playwright/test';
import fs from 'node:fs';
import path from 'node:path';
import { HERE, compare, decodePNG, watchPage } from './helpers';

/** The text of every script the page loads (the module graph and its workers). */
function collectScripts(page: Page): Map<string, string> {
  const scripts = new Map<string, string>();
  page.on('response', async (r) => {
    if (/\.js$/.test(new URL(r.url()).pathname)) scripts.set(r.url(), await r.text().catch(() => ''));
  });
  return scripts;
}

// Strings that only the widgets contain.
const WIDGET_MARKERS = ['opacity curve editor', 'zs-opacity-canvas', 'Reset to data range'];

test('the viewer-only page renders the SPX scene and ships no widget code', async ({ page }) => {
  const problems = watchPage(page);
  const scripts = collectScripts(page);
  await page.goto('/viewer-only.html');
  await page.waitForFunction(() => window.__viewerOnly !== undefined);
  const outcome = await page.evaluate(() => window.__viewerOnly!);
  expect(outcome).not.toHaveProperty('error');
  // The same scene and size as the golden of the demo.
  const golden = decodePNG(fs.readFileSync(path.join(HERE, 'golden-spx.png')));
  const shown = decodePNG(await page.locator('#view').screenshot());
  const d = compare(shown, golden, 2);
  expect(d.fractionOver).toBeLessThanOrEqual(0.002);
  expect(problems).toEqual([]);

  expect(scripts.size).toBeGreaterThan(1);
  for (const [url, text] of scripts) for (const m of WIDGET_MARKERS) expect(text.includes(m), `${m} in ${url}`).toBe(false);
});

test('control: the demo page does load the widget code the markers name', async ({ page }) => {
  const scripts = collectScripts(page);
  await page.goto('/?size=64');
  await page.waitForFunction(() => window.__zsweep !== undefined);
  await page.evaluate(() => window.__zsweep.ready);
  const all = [...scripts.values()].join('\n');
  for (const m of WIDGET_MARKERS) expect(all.includes(m), m).toBe(true);
});
