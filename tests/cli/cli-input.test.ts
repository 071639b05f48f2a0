// Hostile inputs to the command line (issue 17): endless inputs are refused at the stated
// limit within bounded time and memory, nothing is written unless everything succeeded,
// and errors the JavaScript engine raises reach the user as one line naming the file.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { DEFAULT_MAX_JSON_BYTES } from '../../web/cli/args';
import { CliError, inputError, readLimited } from '../../web/cli/input';
import { writeAll } from '../../web/cli/output';
import { ZSweepError } from '../../web/core/errors';
import { BIN, SPX, run as runIn } from './cli-helpers';
import type { Run } from './cli-helpers';

let dir: string;
beforeEach(() => {
  dir = mkdtempSync(join(tmpdir(), 'zsweep-cli-input-'));
});
afterEach(() => rmSync(dir, { recursive: true, force: true }));
const run = (args: string[], opts?: { timeoutMs?: number; rss?: boolean }): Run => runIn(dir, args, opts);

/** Peak memory allowed for refusing a 1 MB-limited endless input: node itself is ~50 MB. */
const RSS_BOUND_KB = 200_000;
const LIMIT = 1_000_000;

function expectOneError(res: Run, message: RegExp): void {
  expect(res.status).toBe(2);
  const lines = res.stderr.split('\n').filter((l) => l.length > 0);
  expect(lines).toHaveLength(1);
  expect(lines[0]).toMatch(/^zsweep: /);
  expect(lines[0]).toMatch(message);
}

describe('endless inputs: refused at the limit, in bounded time and memory', () => {
  const devZero: [string, (limit: string[]) => string[], RegExp][] = [
    [
      'the mesh',
      (l) => ['render', '/dev/zero', '--out', 'out.png', ...l],
      /^zsweep: MESH "\/dev\/zero": more than 1000000 bytes, the input limit \(--max-input-bytes raises it\)$/,
    ],
    [
      '--tf',
      (l) => ['render', SPX, '--tf', '/dev/zero', '--out', 'out.png', ...l],
      /^zsweep: --tf "\/dev\/zero": more than 1000000 bytes/,
    ],
    [
      '--camera',
      (l) => ['render', SPX, '--camera', '/dev/zero', '--out', 'out.png', ...l],
      /^zsweep: --camera "\/dev\/zero": more than 1000000 bytes/,
    ],
    ["info's mesh", (l) => ['info', '/dev/zero', ...l], /^zsweep: MESH "\/dev\/zero": more than 1000000 bytes/],
  ];
  test.each(devZero)('/dev/zero as %s', (_name, args, message) => {
    const res = run(args(['--max-input-bytes', String(LIMIT)]), { timeoutMs: 20_000, rss: true });
    expectOneError(res, message);
    expect(res.maxRssKb).toBeGreaterThan(0);
    expect(res.maxRssKb).toBeLessThan(RSS_BOUND_KB);
    expect(readdirSync(dir)).toEqual([]);
  });

  test('/dev/zero as --tf with no option: the 16 MiB JSON limit', () => {
    const res = run(['render', SPX, '--tf', '/dev/zero', '--out', 'out.png'], { timeoutMs: 20_000, rss: true });
    expectOneError(res, new RegExp(`^zsweep: --tf "/dev/zero": more than ${DEFAULT_MAX_JSON_BYTES} bytes`));
    expect(res.maxRssKb).toBeLessThan(RSS_BOUND_KB);
  });

  test('a pipe that never ends (yes | zsweep render /dev/stdin)', () => {
    const p = spawnSync(
      'bash',
      ['-c', `yes | "${process.execPath}" "${BIN}" render /dev/stdin --out out.png --max-input-bytes 3000000`],
      {
        cwd: dir,
        encoding: 'utf8',
        timeout: 20_000,
      },
    );
    expect(p.status).toBe(2);
    expect(p.stderr.trim()).toBe(
      'zsweep: MESH "/dev/stdin": more than 3000000 bytes, the input limit (--max-input-bytes raises it)',
    );
  });

  test('a regular file over the limit is refused from its size, before reading', () => {
    writeFileSync(join(dir, 'big.off'), Buffer.alloc(2 * LIMIT, 0x20));
    const res = run(['info', 'big.off', '--max-input-bytes', String(LIMIT)]);
    expectOneError(
      res,
      /^zsweep: MESH "big.off": more than 1000000 bytes, the input limit \(--max-input-bytes raises it\); the file has 2000000$/,
    );
  });

  test('readLimited returns a file of exactly the limit, and a stream at the limit', async () => {
    writeFileSync(join(dir, 'f'), Buffer.alloc(5000, 7));
    const b = await readLimited('F', join(dir, 'f'), 5000);
    expect(b.length).toBe(5000);
    expect(b.every((x) => x === 7)).toBe(true);
    await expect(readLimited('F', join(dir, 'f'), 4999)).rejects.toThrow(/^F: more than 4999 bytes/);
    await expect(readLimited('Z', '/dev/zero', 3 << 20)).rejects.toThrow(/^Z: more than 3145728 bytes/);
    await expect(readLimited('D', dir, 10)).rejects.toThrow(/^cannot read D: is a directory$/);
    await expect(readLimited('N', join(dir, 'none'), 10)).rejects.toThrow(/^cannot read N: no such file$/);
  });
});

describe('nothing is written unless everything succeeded', () => {
  test('--out a directory: exit 2 before rendering, no stats file', () => {
    mkdirSync(join(dir, 'out.png'));
    const res = run(['render', SPX, '--out', 'out.png', '--stats', 'stats.json', '--size', '16', '16']);
    expectOneError(res, /^zsweep: --out "out.png" is a directory$/);
    expect(res.stdout).not.toMatch(/^frame /m); // refused before rendering
    expect(existsSync(join(dir, 'stats.json'))).toBe(false);
    expect(readdirSync(dir)).toEqual(['out.png']);
  });

  test('--out "": rejected at argument parsing', () => {
    const res = run(['render', SPX, '--out', '', '--stats', 'stats.json']);
    expectOneError(res, /^zsweep: --out needs a file name, got ""$/);
    expect(readdirSync(dir)).toEqual([]);
  });

  test.each([
    ['is removed', undefined],
    ['gets its old content back', 'OLD\n'],
  ])('writeAll: when the second rename fails, the first file %s, and no temporary file stays', async (_what, old) => {
    if (old !== undefined) writeFileSync(join(dir, 'out.png'), old);
    // A non-empty directory where the stats go: its temporary file is written, its rename fails.
    mkdirSync(join(dir, 'stats.json'));
    writeFileSync(join(dir, 'stats.json/keep'), 'x');
    const err = await writeAll([
      [join(dir, 'out.png'), new Uint8Array([1, 2, 3])],
      [join(dir, 'stats.json'), '{}'],
    ]).catch((e: CliError) => e);
    expect(err).toBeInstanceOf(CliError);
    expect((err as CliError).status).toBe(2);
    expect((err as CliError).message).toMatch(/^cannot write ".*stats\.json": /);
    expect(readdirSync(dir).sort()).toEqual(old === undefined ? ['stats.json'] : ['out.png', 'stats.json']);
    if (old !== undefined) expect(readFileSync(join(dir, 'out.png'), 'utf8')).toBe(old);
    expect(readdirSync(join(dir, 'stats.json'))).toEqual(['keep']);
  });

  test('an --out the system refuses to create: exit 2, nothing left', () => {
    const res = run(['render', SPX, '--out', '/proc/zsweep-test.png', '--stats', 'stats.json', '--size', '16', '16']);
    expect(res.status).toBe(2);
    expect(res.stderr.split('\n').filter((l) => l.startsWith('zsweep: '))).toEqual([
      expect.stringMatching(/^zsweep: cannot write "\/proc\/zsweep-test.png": /),
    ]);
    expect(readdirSync(dir)).toEqual([]);
  });

  test('success writes both files and no temporary file', () => {
    const res = run(['render', SPX, '--out', 'out.png', '--stats', 'stats.json', '--size', '16', '16']);
    expect(res.status).toBe(0);
    expect(readdirSync(dir).sort()).toEqual(['out.png', 'stats.json']);
  });
});

describe('errors of the JavaScript engine reach the user as one line naming the file', () => {
  test('a RangeError from loading is an input error (exit 2) naming the file', () => {
    const e = inputError('MESH "a.vtu"', new RangeError('Invalid typed array length: 6000000000'), 'a.vtu');
    expect(e).toBeInstanceOf(CliError);
    expect(e.status).toBe(2);
    expect(e.message).toMatch(/^MESH "a.vtu": the file asks for more memory than JavaScript allows/);
  });

  test('a ZSweepError already naming the file is not named twice; internal codes exit 1', () => {
    const named = inputError('MESH "a.vtu"', new ZSweepError('PARSE_ERROR', 'a.vtu: bad header'), 'a.vtu');
    expect([named.message, named.status]).toEqual(['a.vtu: bad header', 2]);
    const internal = inputError('MESH "a.vtu"', new ZSweepError('INTERNAL', 'oops'), 'a.vtu');
    expect([internal.message, internal.status]).toEqual(['MESH "a.vtu": oops', 1]);
  });
});
