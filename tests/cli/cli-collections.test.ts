// Collections from disk: `zsweep info` and `render` read the files a .pvtu/.vtm/.pvd names,
// relative to that file (not to the working directory), through the same size-limited
// reader; a missing or endless piece is one line naming it. Files: vtk 9.7.2's writers
// (public/data/gen/make_demo_data.py).
import { execFileSync } from 'node:child_process';
import { cpSync, mkdirSync, mkdtempSync, readFileSync, rmSync, symlinkSync, truncateSync, writeFileSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { openMesh } from '../../web/loaders';
import { REPO, errorLines, litPixels, readPng, run as runIn } from './cli-helpers';
import type { Run } from './cli-helpers';

const PIECES = join(REPO, 'tests/browser/fixtures/pieces');
const PVD = join(REPO, 'public/data/series/pulse.pvd');

let dir: string;
beforeEach(() => {
  dir = mkdtempSync(join(tmpdir(), 'zsweep-cli-collections-'));
});
afterEach(() => rmSync(dir, { recursive: true, force: true }));
const run = (args: string[]): Run => runIn(dir, args);

/** The library's reading of a collection, its files read relative to it. */
async function reference(file: string, timeStep?: number) {
  const read = (p: string) => readFile(resolve(dirname(file), p));
  return openMesh(readFileSync(file), read, { fileName: file, arrayRanges: true, timeStep });
}

async function expectInfo(file: string, extra: string[] = [], timeStep?: number) {
  const res = run(['info', file, '--json', ...extra]);
  expect(errorLines(res.stderr)).toEqual([]);
  expect(res.status).toBe(0);
  const mesh = await reference(resolve(dir, file), timeStep);
  expect(JSON.parse(res.stdout).report).toEqual(JSON.parse(JSON.stringify(mesh.report)));
  return mesh;
}

describe('collections read from disk relative to the main file', () => {
  test('.vtm with its blocks in a subfolder, named by a path relative to the working directory', async () => {
    cpSync(PIECES, join(dir, 'sub'), { recursive: true });
    const mesh = await expectInfo('sub/blocks.vtm');
    expect(mesh.report.blocks).toHaveLength(2);
    expect(mesh.report.cells).toBeGreaterThan(0);
  });

  test('.pvtu by absolute path; render with no settings gives an image', async () => {
    const mesh = await expectInfo(join(PIECES, 'block.pvtu'));
    expect(mesh.report.format).toBe('pvtu');
    const res = run(['render', join(PIECES, 'block.pvtu'), '--out', 'p.png', '--size', '48', '48']);
    expect(res.status).toBe(0);
    expect(litPixels(readPng(join(dir, 'p.png')))).toBeGreaterThan(50);
  });

  test('.pvd: the time steps listed with their times, --time-step reads one', async () => {
    const last = await expectInfo(PVD);
    const steps = last.report.timeSteps!;
    expect(steps.length).toBe(5);
    const second = await expectInfo(PVD, ['--time-step', '1'], 1);
    expect(second.report.timeStep).toBe(1);
    const text = run(['info', PVD, '--time-step', '1']).stdout;
    for (const s of steps) expect(text).toContain(`  ${s.index}: time ${s.time}`);
    expect(text).toMatch(/^time steps \(--time-step\): 5, read: 1$/m);
  });
});

describe("a collection's bad files: one line naming the file, exit 2", () => {
  const partial = (): string => {
    mkdirSync(join(dir, 'p'));
    cpSync(join(PIECES, 'block.pvtu'), join(dir, 'p/block.pvtu'));
    cpSync(join(PIECES, 'block_0.vtu'), join(dir, 'p/block_0.vtu'));
    return 'p/block.pvtu';
  };

  test('a missing piece', () => {
    const res = run(['info', partial()]);
    expect(res.status).toBe(2);
    expect(res.stderr.trim()).toBe("zsweep: p/block.pvtu: 'block_1.vtu', named by 'block.pvtu', cannot be read: no such file");
  });

  test('the limit counts the mesh and its files together (a sparse 2 MB piece, 1 MB limit)', () => {
    const file = partial();
    writeFileSync(join(dir, 'p/block_1.vtu'), '');
    truncateSync(join(dir, 'p/block_1.vtu'), 2_000_000);
    const res = run(['render', file, '--out', 'o.png', '--max-input-bytes', '1000000']);
    expect(res.status).toBe(2);
    expect(res.stderr.trim()).toBe(
      "zsweep: p/block.pvtu: 'block_1.vtu': the mesh and the files it names have more than 1000000 bytes, the input limit (--max-input-bytes raises it)",
    );
  });

  // Opening a FIFO blocks until a writer comes; a device never ends. Only MESH may be a stream.
  test.each([
    ['a FIFO', () => execFileSync('mkfifo', [join(dir, 'p/block_1.vtu')]), 'is a pipe (FIFO), not a regular file'],
    [
      '/dev/stdin',
      () => symlinkSync('/dev/stdin', join(dir, 'p/block_1.vtu')),
      /is a (pipe \(FIFO\)|device|socket), not a regular file/,
    ],
    ['/dev/zero', () => symlinkSync('/dev/zero', join(dir, 'p/block_1.vtu')), 'is a device, not a regular file'],
  ])('a piece that is %s: refused at once, naming it', (_name, make, reason) => {
    const file = partial();
    make();
    const res = runIn(dir, ['info', file], { timeoutMs: 10_000 });
    expect(res.status).toBe(2);
    const prefix = "zsweep: p/block.pvtu: 'block_1.vtu', named by 'block.pvtu', cannot be read: ";
    expect(res.stderr.trim().startsWith(prefix)).toBe(true);
    expect(res.stderr.trim().slice(prefix.length)).toMatch(reason);
  });

  test('a .vtm naming a FIFO: refused, the FIFO never opened for reading', () => {
    cpSync(PIECES, join(dir, 'sub'), { recursive: true });
    rmSync(join(dir, 'sub/blocks/blocks_1.vtu'));
    execFileSync('mkfifo', [join(dir, 'sub/blocks/blocks_1.vtu')]);
    const res = runIn(dir, ['info', 'sub/blocks.vtm'], { timeoutMs: 10_000 });
    expect(res.status).toBe(2);
    expect(errorLines(res.stderr)).toEqual([
      expect.stringMatching(/^zsweep: sub\/blocks\.vtm: .*blocks_1\.vtu.*is a pipe \(FIFO\), not a regular file$/),
    ]);
  });

  test('a time step the .pvd does not have', async () => {
    const res = run(['info', PVD, '--time-step', '9']);
    expect(res.status).toBe(2);
    let message = '';
    await reference(PVD, 9).catch((e: Error) => (message = e.message));
    expect(message).not.toBe('');
    expect(res.stderr.trim()).toBe(`zsweep: ${message}`);
  });
});
