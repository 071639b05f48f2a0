// The viewer's canvas against the command line's PNG for the same mesh, TF, camera and size:
// both run the same core, so every channel must agree within 1/255.
import { expect, test } from '@playwright/test';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { REPO, canvasImage, compare, coverage, decodePNG, openDemo } from './helpers';

const SCENES = [
  { dataset: 'spx', mesh: 'public/data/spx.off', size: [256, 256] },
  // Hexahedra and wedges, and a non-square image.
  { dataset: 'notch_stress', mesh: 'public/data/notch_stress.vtk', size: [240, 180] },
];

for (const s of SCENES) {
  test(`canvas matches the CLI's PNG: ${s.dataset} ${s.size[0]}x${s.size[1]}`, async ({ page }, testInfo) => {
    const out = testInfo.outputPath(`cli-${s.dataset}.png`);
    fs.mkdirSync(path.dirname(out), { recursive: true });
    const tf = `public/scenes/${s.dataset}.tf.json`;
    const camera = `public/scenes/${s.dataset}.camera.json`;
    execFileSync(
      'node',
      [
        'bin/zsweep.js',
        'render',
        s.mesh,
        '--tf',
        tf,
        '--camera',
        camera,
        '--size',
        String(s.size[0]),
        String(s.size[1]),
        '--out',
        out,
      ],
      { cwd: REPO, stdio: 'pipe' },
    );
    const cli = decodePNG(fs.readFileSync(out));
    expect([cli.width, cli.height]).toEqual(s.size);

    // The same scene files the CLI read, through the page's URL parameters.
    const q = new URLSearchParams({
      size: `${s.size[0]}x${s.size[1]}`,
      data: s.mesh.replace('public/', ''),
      tf: tf.replace('public/', ''),
      camera: camera.replace('public/', ''),
    });
    await openDemo(page, q.toString());
    const shown = await canvasImage(page);
    expect(coverage(shown)).toBeGreaterThan(0.05);
    const d = compare(shown, cli, 1);
    expect(d.fractionOver, `pixels off by more than 1/255 (max ${d.maxChannelDiff})`).toBe(0);
  });
}
