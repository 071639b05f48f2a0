// The npm package as a user installs it: `npm pack`, unpacked into an empty
// project's node_modules (dependencies linked from ours, no network), then the
// library entry and the `zsweep` bin run from there: the .wasm must be found
// relative to the installed files, not the repository.
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, expect, test } from 'vitest';

const REPO = new URL('../../', import.meta.url).pathname;
let app: string;

beforeAll(() => {
  app = mkdtempSync(join(tmpdir(), 'zsweep-pack-'));
  const out = execFileSync('npm', ['pack', '--silent', '--pack-destination', app], { cwd: REPO, encoding: 'utf8' });
  const tgz = join(app, out.trim().split('\n').pop()!);
  const pkg = join(app, 'node_modules', 'zsweep');
  mkdirSync(pkg, { recursive: true });
  execFileSync('tar', ['-xzf', tgz, '-C', pkg, '--strip-components=1']);
  for (const dep of ['pngjs', 'fflate']) symlinkSync(join(REPO, 'node_modules', dep), join(app, 'node_modules', dep));
  writeFileSync(join(app, 'package.json'), JSON.stringify({ name: 'app', type: 'module', private: true }));
}, 120_000);
afterAll(() => rmSync(app, { recursive: true, force: true }));

test('the installed library loads the module and renders', () => {
  const script = `
    import { ZSweepRenderer, loadMesh } from 'zsweep';
    import { readFileSync } from 'node:fs';
    const r = await ZSweepRenderer.create();
    r.setMesh(loadMesh(readFileSync(${JSON.stringify(join(REPO, 'public/data/spx.off'))}), { fileName: 'spx.off' }));
    r.setTransferFunction({ points: [[0, 1, 1, 1, 0.5]] });
    r.setCamera({ eye: [7, 3.5, 30], target: [7, 3.5, -4], up: [0, 1, 0], projection: 'orthographic', height: 12 });
    r.setOptions({ width: 32, height: 24 });
    const s = r.render();
    const px = r.readPixels();
    console.log(JSON.stringify({ n: px.length, lit: px.filter((v, i) => i % 4 === 0 && v > 0).length, cells: s.cellsTotal }));
  `;
  writeFileSync(join(app, 'main.mjs'), script);
  const res = spawnSync(process.execPath, ['main.mjs'], { cwd: app, encoding: 'utf8', timeout: 60_000 });
  expect(res.stderr).toBe('');
  expect(res.status).toBe(0);
  const out = JSON.parse(res.stdout.trim());
  expect(out.n).toBe(32 * 24 * 4);
  expect(out.cells).toBe(12936);
  expect(out.lit).toBeGreaterThan(20);
});

test('a TypeScript consumer type-checks against the installed declarations', () => {
  writeFileSync(
    join(app, 'consumer.ts'),
    `import { ZSweepRenderer, ZSweepError, loadMesh, type RenderStats, type CameraJSON } from 'zsweep';
     const cam: CameraJSON = { eye: [0, 0, 1], target: [0, 0, 0], up: [0, 1, 0], projection: 'orthographic', height: 2 };
     export async function f(bytes: Uint8Array): Promise<number> {
       const r = await ZSweepRenderer.create();
       r.setMesh(loadMesh(bytes, { fileName: 'a.vtk' }));
       r.setCamera(cam);
       const s: RenderStats = r.render();
       if (!(new ZSweepError('INTERNAL', 'x') instanceof Error)) return -1;
       return s.renderMs + r.readPixels().length;
     }
     // @ts-expect-error: the API takes typed numbers, not strings
     export const bad = (r: ZSweepRenderer) => r.setOptions({ width: 'wide' });
    `,
  );
  const tsc = join(REPO, 'node_modules/typescript/bin/tsc');
  const res = spawnSync(process.execPath, [tsc, '--noEmit', '--strict', '--module', 'esnext', '--moduleResolution', 'bundler', '--target', 'es2022', '--skipLibCheck', 'false', '--types', '', 'consumer.ts'], { cwd: app, encoding: 'utf8', timeout: 60_000 });
  expect(res.stdout + res.stderr).toBe('');
  expect(res.status).toBe(0);
});

test('the installed zsweep bin renders a PNG', () => {
  writeFileSync(join(app, 'tf.json'), readFileSync(join(REPO, 'scripts/default-scene/spx.tf.json')));
  writeFileSync(join(app, 'cam.json'), readFileSync(join(REPO, 'scripts/default-scene/spx.camera.json')));
  const bin = join(app, 'node_modules/zsweep/bin/zsweep.js');
  const res = spawnSync(process.execPath, [bin, 'render', join(REPO, 'public/data/spx.off'), '--tf', 'tf.json', '--camera', 'cam.json', '--size', '40', '30', '--out', 'o.png'], {
    cwd: app,
    encoding: 'utf8',
    timeout: 60_000,
  });
  expect(res.stderr).toBe('');
  expect(res.status).toBe(0);
  const png = PNG.sync.read(readFileSync(join(app, 'o.png')));
  expect([png.width, png.height]).toEqual([40, 30]);
});
