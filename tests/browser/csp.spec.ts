// The demo under its strict Content-Security-Policy: no 'unsafe-eval' anywhere, WebAssembly
// through 'wasm-unsafe-eval', the worker under the same policy, cross-origin isolation.
import { expect, test } from '@playwright/test';
import { openDemo, watchPage } from './helpers';

const parse = (csp: string) =>
  Object.fromEntries(
    csp
      .split(';')
      .map((d) => d.trim().split(/\s+/))
      .filter((d) => d[0])
      .map(([k, ...v]) => [k, v]),
  );

test('the page and its worker are served with the strict policy and COOP/COEP', async ({ page }) => {
  const workerResponses: Record<string, string>[] = [];
  page.on('response', (r) => {
    if (/worker[^/]*\.js$/.test(new URL(r.url()).pathname)) workerResponses.push(r.headers());
  });
  const response = await page.goto('/?size=128');
  const headers = response!.headers();
  const csp = parse(headers['content-security-policy']);
  expect(csp['script-src']).toEqual(["'self'", "'wasm-unsafe-eval'"]);
  expect(headers['content-security-policy']).not.toContain("'unsafe-eval'");
  expect(headers['content-security-policy']).not.toContain("'unsafe-inline'");
  expect(headers['cross-origin-opener-policy']).toBe('same-origin');
  expect(headers['cross-origin-embedder-policy']).toBe('require-corp');
  // The built page carries the same policy as a meta tag (for static hosting).
  const meta = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  expect(parse(meta!)).toEqual(csp);

  await page.waitForFunction(() => window.__zsweep !== undefined);
  await page.evaluate(() => window.__zsweep.ready);
  expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
  // A dedicated worker takes its policy from its own response: the viewer's worker, and any
  // pthread workers the core starts from it, all get the strict one.
  expect(workerResponses.length).toBeGreaterThanOrEqual(1);
  for (const h of workerResponses) expect(parse(h['content-security-policy'])).toEqual(csp);
});

test('rendering raises no CSP violation or console error, and the policy is enforced', async ({ page }) => {
  const problems = watchPage(page);
  await openDemo(page, 'size=128&dataset=post_small_tet');
  expect(await page.evaluate(() => window.__zsweep.cspViolations)).toEqual([]);
  expect(problems).toEqual([]);
  // An inline script and a string timer (eval) are refused. Code the test runner evaluates
  // is exempt from CSP itself, so it asks the page to do both.
  await page.evaluate(() => {
    const s = document.createElement('script');
    s.textContent = 'window.__inlineRan = true';
    document.head.append(s);
    (setTimeout as unknown as (code: string, ms: number) => number)('window.__evalRan = true', 0);
  });
  await page.waitForFunction(() => window.__zsweep.cspViolations.length >= 2);
  const ran = await page.evaluate(() => {
    const w = window as unknown as { __inlineRan?: boolean; __evalRan?: boolean };
    return [w.__inlineRan ?? false, w.__evalRan ?? false];
  });
  expect(ran).toEqual([false, false]);
  const violations = await page.evaluate(() => window.__zsweep.cspViolations);
  // Chromium may report one refusal more than once; what matters is what was refused.
  expect(new Set(violations)).toEqual(new Set(['script-src-elem: inline', 'script-src: eval']));
});
