// Totals the results the runners wrote (ctest JUnit XML, gtest, vitest and
// Playwright JSON) into one closing line: "N passed, N failed" (", N skipped" if any).
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

const dir = process.argv[2] ?? 'build/test-results';
let passed = 0;
let failed = 0;
let skipped = 0;
const parts = [];

const ctest = join(dir, 'ctest.xml');
if (existsSync(ctest)) {
  const xml = readFileSync(ctest, 'utf8');
  const attr = (name) => Number(new RegExp(`<testsuite[^>]*\\b${name}="(\\d+)"`).exec(xml)?.[1] ?? 0);
  const total = attr('tests');
  const f = attr('failures') + attr('errors');
  const s = attr('skipped') + attr('disabled');
  passed += total - f - s;
  failed += f;
  skipped += s;
  parts.push(`ctest ${total - f - s}/${total}`);
}
const gtestWasm = join(dir, 'gtest-wasm.json');
if (existsSync(gtestWasm)) {
  const j = JSON.parse(readFileSync(gtestWasm, 'utf8'));
  const total = j.tests ?? 0;
  const f = (j.failures ?? 0) + (j.errors ?? 0);
  const s = j.disabled ?? 0;
  passed += total - f;
  failed += f;
  skipped += s;
  parts.push(`gtest-wasm ${total - f}/${total}`);
}
for (const name of ['vitest-unit', 'vitest-wasm']) {
  const file = join(dir, `${name}.json`);
  if (!existsSync(file)) continue;
  const j = JSON.parse(readFileSync(file, 'utf8'));
  passed += j.numPassedTests ?? 0;
  // A file that fails to load fails its suite without failing a test: count the suite.
  failed += j.numFailedTests || j.numFailedTestSuites || 0;
  skipped += (j.numPendingTests ?? 0) + (j.numTodoTests ?? 0);
  parts.push(`${name} ${j.numPassedTests ?? 0}/${j.numTotalTests ?? 0}`);
}
const pw = join(dir, 'playwright.json');
if (existsSync(pw)) {
  const s = JSON.parse(readFileSync(pw, 'utf8')).stats ?? {};
  passed += (s.expected ?? 0) + (s.flaky ?? 0);
  failed += s.unexpected ?? 0;
  skipped += s.skipped ?? 0;
  parts.push(
    `playwright ${(s.expected ?? 0) + (s.flaky ?? 0)}/${(s.expected ?? 0) + (s.flaky ?? 0) + (s.unexpected ?? 0) + (s.skipped ?? 0)}`,
  );
}
console.log(`test summary: ${parts.join(', ') || 'no results found'}`);
console.log(`${passed} passed, ${failed} failed${skipped ? `, ${skipped} skipped` : ''}`);
