// The zsweep command line, run as a user runs it (node bin/zsweep.js, built by
// npm run build): a PNG of the right size on success; for each bad argument or
// input, exit status 2, one line on stderr and no output file.
import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { rotateCamera } from '../../web/cli/main';
import type { CameraJSON } from '../../web/core/types';
import { sharedData } from '../wasm/scenes';
import { SPX, errorLines, litPixels, readPng, run as runIn } from './cli-helpers';
import type { Run } from './cli-helpers';

const TF = {
  points: [
    [0.2, 0.2, 0.3, 0.8, 0.1],
    [0.6, 0.9, 0.9, 0.9, 0.6],
    [1, 0.8, 0.1, 0.1, 1.5],
  ],
};
const CAM: CameraJSON = { eye: [20, 10, 14], target: [7.03, 3.47, -3.97], up: [0, 1, 0], projection: 'perspective', fovy: 40 };

let dir: string;
beforeEach(() => {
  dir = mkdtempSync(join(tmpdir(), 'zsweep-cli-'));
  writeFileSync(join(dir, 'tf.json'), JSON.stringify(TF));
  writeFileSync(join(dir, 'cam.json'), JSON.stringify(CAM));
});
afterEach(() => rmSync(dir, { recursive: true, force: true }));

const run = (args: string[]): Run => runIn(dir, args);

const base = (): string[] => ['render', SPX, '--tf', 'tf.json', '--camera', 'cam.json', '--size', '64', '48', '--out', 'out.png'];

describe('success', () => {
  test("--integrator table renders within its stated bound of exact (6e-4 of a piece's opacity: at most 1 level here)", () => {
    expect(run([...base(), '--integrator', 'table', '--stats', 'stats.json']).status).toBe(0);
    expect(JSON.parse(readFileSync(join(dir, 'stats.json'), 'utf8')).integrator).toBe('table');
    const table = readPng(join(dir, 'out.png'));
    expect(run(base()).status).toBe(0);
    const exact = readPng(join(dir, 'out.png'));
    let worst = 0;
    for (let i = 0; i < exact.data.length; i++) worst = Math.max(worst, Math.abs(exact.data[i] - table.data[i]));
    expect(worst).toBeLessThanOrEqual(1);
  });

  test('renders a PNG of the requested size with one summary line per frame', () => {
    const res = run(base());
    // spx.off's tetrahedra are nearly all inverted; the core reorders them silently.
    expect(res.stderr).toBe('');
    expect(res.status).toBe(0);
    const png = readPng(join(dir, 'out.png'));
    expect([png.width, png.height]).toEqual([64, 48]);
    for (let i = 0; i < png.data.length; i += 4) expect(png.data[i + 3]).toBe(255);
    expect(litPixels(png)).toBeGreaterThan(100);
    expect(res.stdout.split('\n').filter((l) => l.startsWith('frame ')).length).toBe(1);
    expect(readdirSync(dir).sort()).toEqual(['cam.json', 'out.png', 'tf.json']);
  });

  test('--frames N --rotate DEG: N stats entries, the PNG is the last frame', () => {
    const res = run([
      ...base(),
      '--frames',
      '3',
      '--rotate',
      '15',
      '--stats',
      'stats.json',
      '--integrator',
      'paper',
      '--background',
      '0,0,0.2',
    ]);
    expect(errorLines(res.stderr)).toEqual([]);
    expect(res.status).toBe(0);
    expect(res.stdout.split('\n').filter((l) => /^frame \d\/3: /.test(l)).length).toBe(3);
    const stats = JSON.parse(readFileSync(join(dir, 'stats.json'), 'utf8'));
    expect(stats.frames).toHaveLength(3);
    expect(stats.frames.map((f: { rotationDeg: number }) => f.rotationDeg)).toEqual([0, 15, 30]);
    for (const f of stats.frames) expect(f.renderMs).toBeGreaterThan(0);
    const sorted = stats.frames.map((f: { renderMs: number }) => f.renderMs).sort((a: number, b: number) => a - b);
    expect(stats.medianRenderMs).toBe(sorted[1]);
    expect(stats.loadReport.cells).toBe(12936);
    expect(stats.coreLoadReport.cells).toBe(12936);
    expect(stats.integrator).toBe('paper');

    // The same camera turned by 2 x 15 degrees, rendered once, gives the same picture.
    writeFileSync(join(dir, 'cam30.json'), JSON.stringify(rotateCamera(CAM, 30)));
    const once = run([
      'render',
      SPX,
      '--tf',
      'tf.json',
      '--camera',
      'cam30.json',
      '--size',
      '64',
      '48',
      '--out',
      'once.png',
      '--integrator',
      'paper',
      '--background',
      '0,0,0.2',
    ]);
    expect(once.status).toBe(0);
    expect(readPng(join(dir, 'once.png')).data).toEqual(readPng(join(dir, 'out.png')).data);
    // ... and differs from the unrotated frame.
    const first = run([
      'render',
      SPX,
      '--tf',
      'tf.json',
      '--camera',
      'cam.json',
      '--size',
      '64',
      '48',
      '--out',
      'first.png',
      '--integrator',
      'paper',
      '--background',
      '0,0,0.2',
    ]);
    expect(first.status).toBe(0);
    expect(readPng(join(dir, 'first.png')).data).not.toEqual(readPng(join(dir, 'out.png')).data);
  });

  test('--scalar picks the array rendered from a VTK file with several', () => {
    const notch = sharedData('notch_stress/notch_stress.vtk');
    writeFileSync(
      join(dir, 'plate.json'),
      JSON.stringify({ eye: [0.2, -0.1, 0.6], target: [0.2, 0.05, 0.005], up: [0, 1, 0], projection: 'perspective', fovy: 40 }),
    );
    const render = (scalar: string, out: string, tf: string): string => {
      const res = run([
        'render',
        notch,
        '--tf',
        tf,
        '--camera',
        'plate.json',
        '--size',
        '48',
        '32',
        '--out',
        out,
        '--scalar',
        scalar,
        '--stats',
        `${out}.json`,
      ]);
      expect(errorLines(res.stderr)).toEqual([]);
      expect(res.status).toBe(0);
      return JSON.parse(readFileSync(join(dir, `${out}.json`), 'utf8')).loadReport.scalarName;
    };
    // tau rises over each array's own range so both images show the plate.
    writeFileSync(
      join(dir, 'norm.json'),
      JSON.stringify({
        points: [
          [3206, 0.2, 0.4, 1, 50],
          [8.1e6, 1, 0.2, 0.1, 300],
        ],
      }),
    );
    writeFileSync(
      join(dir, 'xx.json'),
      JSON.stringify({
        points: [
          [-145362, 0.2, 0.4, 1, 50],
          [8.1e6, 1, 0.2, 0.1, 300],
        ],
      }),
    );
    expect(render('StressNorm', 'norm.png', 'norm.json')).toBe('StressNorm');
    expect(render('StressXX', 'xx.png', 'xx.json')).toBe('StressXX');
    expect(readPng(join(dir, 'norm.png')).data).not.toEqual(readPng(join(dir, 'xx.png')).data);
  });

  test('--threads renders the same PNG on several threads', () => {
    const one = run([...base(), '--stats', 's1.json']);
    expect(one.status).toBe(0);
    const args = base().map((a) => (a === 'out.png' ? 'out4.png' : a));
    const four = run([...args, '--threads', '4', '--stats', 's4.json']);
    expect(errorLines(four.stderr)).toEqual([]);
    expect(four.status).toBe(0);
    expect(readPng(join(dir, 'out4.png')).data).toEqual(readPng(join(dir, 'out.png')).data);
    const s4 = JSON.parse(readFileSync(join(dir, 's4.json'), 'utf8'));
    expect(s4.threads).toBe(4);
    expect(s4.frames[0].threadsUsed).toBeGreaterThanOrEqual(1);
  });

  test('--help prints the usage and exits 0', () => {
    const res = run(['--help']);
    expect(res.status).toBe(0);
    expect(res.stdout).toMatch(/zsweep render MESH --out OUT.png \[--tf TF.json\] \[--camera CAM.json\] \[--size W H\]/);
    expect(res.stdout).toMatch(/zsweep info MESH \[--json\]/);
  });
});

test('rotateCamera turns the eye about the target around up, keeping the distance', () => {
  const c = rotateCamera({ eye: [1, 5, 0], target: [0, 5, 0], up: [0, 2, 0], projection: 'orthographic', height: 1 }, 90);
  expect(c.eye[0]).toBeCloseTo(0, 12);
  expect(c.eye[1]).toBeCloseTo(5, 12);
  expect(c.eye[2]).toBeCloseTo(-1, 12);
  expect(c.target).toEqual([0, 5, 0]);
});

describe('bad arguments and inputs: exit 2, one stderr line, no output file', () => {
  const write = (name: string, text: string): void => writeFileSync(join(dir, name), text);
  const cases: [string, () => string[], RegExp][] = [
    ['no arguments', () => [], /missing command/],
    ['unknown command', () => ['draw'], /unknown command/],
    ['unknown option', () => [...base(), '--fast'], /unknown option --fast/],
    ['missing --out', () => base().filter((_, i, a) => a[i] !== '--out' && a[i - 1] !== '--out'), /needs --out/],
    ['--out ""', () => base().map((a) => (a === 'out.png' ? '' : a)), /--out needs a file name, got ""/],
    ['--tf ""', () => base().map((a) => (a === 'tf.json' ? '' : a)), /--tf needs a file name/],
    // The old order wrote stats.json before failing on the PNG.
    [
      '--out a directory',
      () => (
        mkdirSync(join(dir, 'outdir.png')),
        [...base().map((a) => (a === 'out.png' ? 'outdir.png' : a)), '--stats', 'stats.json']
      ),
      /--out "outdir.png" is a directory/,
    ],
    [
      '--stats a directory',
      () => (mkdirSync(join(dir, 'sdir')), [...base(), '--stats', 'sdir']),
      /--stats "sdir" is a directory/,
    ],
    ['--stats and --out the same', () => [...base(), '--stats', 'out.png'], /same file/],
    ['--rotate 1e308', () => [...base(), '--frames', '2', '--rotate', '1e308'], /^zsweep: --rotate must be between -360 and 360/],
    ['--rotate Infinity', () => [...base(), '--frames', '2', '--rotate', 'Infinity'], /^zsweep: --rotate needs a finite number/],
    ['--rotate NaN', () => [...base(), '--frames', '2', '--rotate', 'NaN'], /^zsweep: --rotate needs a finite number/],
    ['--background NaN', () => [...base(), '--background', '0,NaN,0'], /^zsweep: --background needs a finite number/],
    ['--size Infinity', () => base().map((a) => (a === '64' ? 'Infinity' : a)), /^zsweep: --size W needs a positive integer/],
    ['--size 1e3', () => base().map((a) => (a === '48' ? '1e3' : a)), /^zsweep: --size H needs a positive integer/],
    ['--frames NaN', () => [...base(), '--frames', 'NaN'], /^zsweep: --frames needs a positive integer/],
    ['--threads Infinity', () => [...base(), '--threads', 'Infinity'], /^zsweep: --threads needs a positive integer/],
    ['--time-step -1', () => [...base(), '--time-step', '-1'], /^zsweep: --time-step needs a non-negative integer/],
    ['--max-input-bytes 0', () => [...base(), '--max-input-bytes', '0'], /^zsweep: --max-input-bytes must be between 1 and/],
    [
      '--max-input-bytes NaN',
      () => [...base(), '--max-input-bytes', 'NaN'],
      /^zsweep: --max-input-bytes needs a positive integer/,
    ],
    ["--json is info's", () => [...base(), '--json'], /unknown option --json for render/],
    ['missing mesh', () => ['render', '--tf', 'tf.json', '--camera', 'cam.json', '--size', '8', '8', '--out', 'out.png'], /MESH/],
    ['mesh file not found', () => ['render', 'nope.off', ...base().slice(2)], /nope\.off.*no such file/],
    ['size zero', () => base().map((a) => (a === '64' ? '0' : a)), /--size W/],
    ['size not a number', () => base().map((a) => (a === '48' ? 'tall' : a)), /--size H/],
    ['integrator', () => [...base(), '--integrator', 'fast'], /--integrator/],
    ['background', () => [...base(), '--background', '1,2'], /--background/],
    ['frames zero', () => [...base(), '--frames', '0'], /--frames/],
    ['threads too many', () => [...base(), '--threads', '65'], /--threads/],
    ['rotate not a number', () => [...base(), '--frames', '2', '--rotate', 'x'], /--rotate/],
    ['option given twice', () => [...base(), '--tf', 'tf.json'], /--tf given twice/],
    ['tf not JSON', () => (write('tf.json', '{ points: '), base()), /--tf.*not valid JSON/],
    [
      'tf unsorted',
      () => (
        write(
          'tf.json',
          JSON.stringify({
            points: [
              [1, 0, 0, 0, 1],
              [0, 0, 0, 0, 1],
            ],
          }),
        ),
        base()
      ),
      /sorted/,
    ],
    ['tf NaN-like', () => (write('tf.json', '{"points": [[0, 1, 1, 1, null]]}'), base()), /points\[0\]\[4\]/],
    ['camera eye == target', () => (write('cam.json', JSON.stringify({ ...CAM, eye: CAM.target })), base()), /--camera.*differ/],
    ['camera missing fovy', () => (write('cam.json', JSON.stringify({ ...CAM, fovy: undefined })), base()), /fovy/],
    ['mesh garbage', () => (write('bad.off', 'hello world\n1 2 3\n'), ['render', 'bad.off', ...base().slice(2)]), /bad\.off/],
    [
      'mesh ids out of range',
      () => (write('bad.off', '4 1\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n0 1 2 9\n'), ['render', 'bad.off', ...base().slice(2)]),
      /bad\.off/,
    ],
    ['scalar not in file', () => [...base(), '--scalar', 'Pressure'], /Pressure/],
    ['output directory missing', () => base().map((a) => (a === 'out.png' ? 'no/such/dir/out.png' : a)), /does not exist/],
    ['stats directory missing', () => [...base(), '--stats', 'no/dir/s.json'], /--stats.*does not exist/],
  ];
  test.each(cases)('%s', (_name, args, message) => {
    const argv = args(); // may write the bad input file first
    const before = new Set(readdirSync(dir));
    const res = run(argv);
    expect(res.status).toBe(2);
    const lines = res.stderr.split('\n').filter((l) => l.length > 0);
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^zsweep: /);
    expect(lines[0]).toMatch(message);
    expect(res.stderr).not.toMatch(/\n\s+at /);
    expect(existsSync(join(dir, 'out.png'))).toBe(false);
    // Nothing new left behind, not even a temporary file.
    expect(readdirSync(dir).filter((f) => !before.has(f))).toEqual([]);
  });
});
