// The command line's outputs: two flags naming one file however spelt are refused before any
// work (a previous file surviving a failed write: cli-input.test.ts), --out must be a .png,
// and --threads says when it is capped.
import { linkSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { OPTION_DEFAULTS } from '../../web/core/abi';
import { SPX, errorLines, readPng, run as runIn } from './cli-helpers';
import type { Run } from './cli-helpers';

let dir: string;
beforeEach(() => {
  dir = mkdtempSync(join(tmpdir(), 'zsweep-cli-outputs-'));
});
afterEach(() => rmSync(dir, { recursive: true, force: true }));
const run = (args: string[]): Run => runIn(dir, args);
const render = (...extra: string[]): string[] => ['render', SPX, '--size', '16', '16', ...extra];

function expectRefused(res: Run, message: RegExp): void {
  expect(res.status).toBe(2);
  expect(errorLines(res.stderr)).toEqual([expect.stringMatching(message)]);
  expect(res.stdout).not.toMatch(/^frame /m); // refused before rendering
}

describe('--out and --stats naming one file', () => {
  test.each([
    ['./a.png', 'a.png'],
    ['sub/../a.png', 'a.png'],
    ['link/a.png', 'real/a.png'],
    ['hard.png', 'a.png'],
  ])('--stats %s with --out %s: refused before rendering, the old file kept', (stats, out) => {
    mkdirSync(join(dir, 'sub'));
    mkdirSync(join(dir, 'real'));
    symlinkSync('real', join(dir, 'link'));
    writeFileSync(join(dir, out), 'OLD\n');
    if (stats === 'hard.png') linkSync(join(dir, out), join(dir, 'hard.png'));
    const res = run(render('--out', out, '--stats', stats));
    expectRefused(res, /^zsweep: --out ".*" and --stats ".*" name the same file$/);
    expect(readFileSync(join(dir, out), 'utf8')).toBe('OLD\n');
  });

  test('two different files in one folder are both written over the old ones, nothing else left', () => {
    writeFileSync(join(dir, 'a.png'), 'OLD\n');
    writeFileSync(join(dir, 'a.json'), 'OLD\n');
    const res = run(render('--out', 'a.png', '--stats', './a.json'));
    expect(res.status).toBe(0);
    expect(readPng(join(dir, 'a.png')).width).toBe(16);
    expect(JSON.parse(readFileSync(join(dir, 'a.json'), 'utf8')).width).toBe(16);
    expect(readdirSync(dir).sort()).toEqual(['a.json', 'a.png']);
  });
});

describe('--out is a PNG', () => {
  test.each(['x.jpg', 'x.png.tmp', 'x'])('--out %s: refused before rendering, nothing written', (out) => {
    const res = run(render('--out', out));
    expectRefused(res, /^zsweep: --out must name a \.png file \(the only format written\), got ".*"$/);
    expect(readdirSync(dir)).toEqual([]);
  });

  test('--out X.PNG (any case) is written', () => {
    expect(run(render('--out', 'X.PNG')).status).toBe(0);
    expect(readPng(join(dir, 'X.PNG')).width).toBe(16);
  });
});

describe('--threads more than the module runs', () => {
  test('capped with one note line on stderr; the stats record the count used', () => {
    const probe = run(render('--out', 'a.png', '--threads', '64', '--stats', 'a.json'));
    expect(probe.status).toBe(0);
    const notes = probe.stderr.split('\n').filter((l) => l.startsWith('note: '));
    expect(notes).toEqual([expect.stringMatching(/^note: --threads 64 capped to \d+, the most this WebAssembly module runs$/)]);
    const max = Number(/capped to (\d+)/.exec(notes[0])![1]);
    expect(max).toBeGreaterThanOrEqual(1);
    expect(JSON.parse(readFileSync(join(dir, 'a.json'), 'utf8')).threads).toBe(max);
    // The count the note names is not capped again.
    const exact = run(render('--out', 'b.png', '--threads', String(max)));
    expect(exact.status).toBe(0);
    expect(exact.stderr).not.toMatch(/^note: /m);
  });

  test('--help states the cap as the behaviour does', () => {
    const help = run(['--help']).stdout;
    expect(help).toMatch(/--threads N [^-]*is capped, with a note on stderr/);
    expect(help).toContain(`image size in pixels (default ${OPTION_DEFAULTS.width} ${OPTION_DEFAULTS.height})`);
  });
});
