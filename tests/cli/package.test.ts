// The npm package as a user installs it: `npm pack`, unpacked into an empty
// project's node_modules (dependencies linked from ours, no network), then the
// library entry and the `zsweep` bin run from there: the .wasm must be found
// relative to the installed files, not the repository. The browser entry points are
// checked here for their files and types; tests/browser/package.spec.ts runs them in pages.
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, expect, test } from 'vitest';
import { REPO, exportTargets, packAndInstall } from './install-package';

let app: string;
let pkg: string;

beforeAll(() => {
  ({ app, pkg } = packAndInstall());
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
  const res = spawnSync(
    process.execPath,
    [
      tsc,
      '--noEmit',
      '--strict',
      '--module',
      'esnext',
      '--moduleResolution',
      'bundler',
      '--target',
      'es2022',
      '--skipLibCheck',
      'false',
      '--types',
      '',
      'consumer.ts',
    ],
    { cwd: app, encoding: 'utf8', timeout: 60_000 },
  );
  expect(res.stdout + res.stderr).toBe('');
  expect(res.status).toBe(0);
});

test('the installed zsweep bin renders a PNG', () => {
  writeFileSync(join(app, 'tf.json'), readFileSync(join(REPO, 'scripts/default-scene/spx.tf.json')));
  writeFileSync(join(app, 'cam.json'), readFileSync(join(REPO, 'scripts/default-scene/spx.camera.json')));
  const bin = join(app, 'node_modules/zsweep/bin/zsweep.js');
  const res = spawnSync(
    process.execPath,
    [
      bin,
      'render',
      join(REPO, 'public/data/spx.off'),
      '--tf',
      'tf.json',
      '--camera',
      'cam.json',
      '--size',
      '40',
      '30',
      '--out',
      'o.png',
    ],
    {
      cwd: app,
      encoding: 'utf8',
      timeout: 60_000,
    },
  );
  expect(res.stderr).toBe('');
  expect(res.status).toBe(0);
  const png = PNG.sync.read(readFileSync(join(app, 'o.png')));
  expect([png.width, png.height]).toEqual([40, 30]);
});

test('every exports, main, types and bin target is in the installed package', () => {
  const pkgJson = JSON.parse(readFileSync(join(pkg, 'package.json'), 'utf8'));
  expect(Object.keys(pkgJson.exports)).toEqual(expect.arrayContaining(['.', './viewer', './widgets', './widgets.css']));
  const targets = exportTargets(pkgJson);
  expect(targets).toEqual(
    expect.arrayContaining([
      'dist/browser/viewer.js',
      'dist/browser/widgets.js',
      'dist/types/viewer/index.d.ts',
      'dist/types/widgets/index.d.ts',
    ]),
  );
  expect(targets.filter((f) => !existsSync(join(pkg, f)))).toEqual([]);
  // Side-effect free apart from the stylesheet, so bundlers drop what a page does not use.
  expect(pkgJson.sideEffects).toEqual(['*.css']);
});

/** Relative files a browser module loads: static and dynamic imports, new URL(..., import.meta.url). */
function relativeRefs(code: string): string[] {
  const refs: string[] = [];
  for (const re of [
    /\bfrom\s*["'`](\.{1,2}\/[^"'`]+)["'`]/g,
    /\bimport\s*\(\s*["'`](\.{1,2}\/[^"'`]+)["'`]\s*\)/g,
    /\bimport\s*["'`](\.{1,2}\/[^"'`]+)["'`]/g,
    /new URL\(\s*["'`]([^"'`]+)["'`]\s*,\s*import\.meta\.url\s*\)/g,
  ]) {
    for (const m of code.matchAll(re)) refs.push(m[1]);
  }
  return refs;
}

test('the browser modules find their worker, chunks and .wasm files inside the package', () => {
  const root = join(pkg, 'dist/browser');
  const seen = new Set<string>();
  const missing: string[] = [];
  const visit = (file: string) => {
    if (seen.has(file)) return;
    seen.add(file);
    if (!existsSync(file)) {
      missing.push(relative(pkg, file));
      return;
    }
    if (file.endsWith('.js')) for (const ref of relativeRefs(readFileSync(file, 'utf8'))) visit(join(dirname(file), ref));
  };
  visit(join(root, 'viewer.js'));
  const fromViewer = [...seen].map((f) => relative(root, f));
  visit(join(root, 'widgets.js'));
  expect(missing).toEqual([]);
  // The viewer reaches its worker, both WebAssembly builds and the pthread worker script ...
  expect(fromViewer.filter((f) => f.endsWith('.wasm'))).toHaveLength(2);
  expect(fromViewer.some((f) => /^assets\/worker-.*\.js$/.test(f))).toBe(true);
  expect(fromViewer.some((f) => /^assets\/zsweep_core\.worker-.*\.js$/.test(f))).toBe(true);
  // ... but never the widgets, and every file in dist/browser is reached from an entry.
  expect(fromViewer).not.toContain('widgets.js');
  const all = (dir: string): string[] =>
    readdirSync(dir, { withFileTypes: true }).flatMap((e) => (e.isDirectory() ? all(join(dir, e.name)) : [join(dir, e.name)]));
  expect(
    all(root)
      .filter((f) => !seen.has(f))
      .map((f) => relative(root, f)),
  ).toEqual([]);
});

test('a TypeScript page type-checks against the installed viewer and widgets declarations', () => {
  writeFileSync(
    join(app, 'page.ts'),
    `import { createViewer, ZSweepError, type RenderResult, type CameraJSON, type LoadReport } from 'zsweep/viewer';
     import { TransferFunctionModel, OpacityEditor, PresetSelect } from 'zsweep/widgets';
     export async function f(canvas: HTMLCanvasElement): Promise<number> {
       const viewer = createViewer(canvas, { width: 64, height: 48, interactionScale: 0.5 });
       const report: LoadReport = await viewer.load('a.vtu', { scalar: 'T' });
       const model = new TransferFunctionModel({ preset: 'Viridis', range: report.scalarRange });
       new OpacityEditor(model).setHistogram(report.histogram);
       canvas.after(new PresetSelect(model).element);
       await viewer.setTransferFunction(model.toJSON());
       const cam: CameraJSON = { eye: [0, 0, 1], target: [0, 0, 0], up: [0, 1, 0], projection: 'perspective', fovy: 30 };
       await viewer.setCamera(cam);
       viewer.on('error', (e) => console.log(e.detail.code));
       const r: RenderResult = await viewer.render({ preview: true });
       if (!(new ZSweepError('NO_MESH', 'x') instanceof Error)) return -1;
       return r.stats.renderMs + r.frameMs + (r.reduced ? 1 : 0);
     }
     // @ts-expect-error: load options are checked
     export const bad = (c: HTMLCanvasElement) => createViewer(c).load('a.off', { format: 'obj' });
    `,
  );
  const tsc = join(REPO, 'node_modules/typescript/bin/tsc');
  const res = spawnSync(
    process.execPath,
    [
      tsc,
      '--noEmit',
      '--strict',
      '--module',
      'esnext',
      '--moduleResolution',
      'bundler',
      '--target',
      'es2022',
      '--lib',
      'es2022,dom',
      '--skipLibCheck',
      'false',
      '--types',
      '',
      'page.ts',
    ],
    { cwd: app, encoding: 'utf8', timeout: 60_000 },
  );
  expect(res.stdout + res.stderr).toBe('');
  expect(res.status).toBe(0);
});
