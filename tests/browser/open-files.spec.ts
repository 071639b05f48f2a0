// Opening the files users have: a mesh without any data array (constant 0, with a warning),
// the picker, a drop of one or several files, a folder, collections fetched relative to their
// URL, a missing piece, time steps, and the demo's datasets of each kind.
import { expect, test, type Page } from '@playwright/test';
import fs from 'node:fs';
import path from 'node:path';
import { REPO, canvasImage, compare, coverage, fullFrameAfter, openDemo, shownState as state, viewerImage } from './helpers';

const FORMATS = path.resolve(REPO, '../shared/data/formats');

const errorCount = (page: Page) => page.evaluate(() => window.__zsweep.errors.length);
/** Counts before an action that loads: loads and full frames. */
const mark = (page: Page) => page.evaluate(() => ({ loads: window.__zsweep.loads, frames: window.__zsweep.fullFrames }));

/** Waits for a load after `before` and its first full frame (counted from before the action). */
async function loaded(page: Page, before: { loads: number; frames: number }): Promise<void> {
  await page.waitForFunction((k) => window.__zsweep.loads > k || window.__zsweep.errors.length > 0, before.loads);
  expect(await page.evaluate(() => window.__zsweep.lastError)).toBeNull();
  await fullFrameAfter(page, before.frames);
}

/** A failed load: the error names `what`, and mesh, TF, camera and image are what they were.
 *  `restored`: the demo took the mesh and then put the previous one back (two more loads). */
async function expectRefusedKeepingState(page: Page, act: () => Promise<void>, what: RegExp, restored = false): Promise<void> {
  const before = await state(page);
  if (restored) before.loads += 2;
  const image = await canvasImage(page);
  const errors = await errorCount(page);
  await act();
  await page.waitForFunction((n) => window.__zsweep.errors.length > n, errors);
  if (restored) await page.waitForFunction((n) => window.__zsweep.loads >= n, before.loads);
  await expect(page.getByRole('alert')).toHaveText(what);
  expect(await state(page)).toEqual(before);
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBe(0);
  await page.evaluate(() => window.__zsweep.viewer.render());
  expect(compare(await canvasImage(page), image, 0).maxChannelDiff).toBe(0);
}

test.beforeEach(async ({ page }) => {
  await openDemo(page, 'size=160&dataset=spx');
});

test('a mesh without any data array renders its shape with the default TF and says so', async ({ page }) => {
  const file = path.join(FORMATS, 'Cells__Pyramid.vtk');
  const n = await mark(page);
  await page.locator('#file').setInputFiles(file);
  await loaded(page, n);
  const report = await page.evaluate(() => window.__zsweep.lastLoad!);
  expect(report.fileName).toBe('Cells__Pyramid.vtk');
  expect(report.scalarRange).toEqual([0, 0]);
  expect(report.mesh.warnings.join('\n')).toMatch(/no data array|constant/i);
  await expect(page.locator('#mesh-info')).toContainText('Warning:');
  await expect(page.locator('#mesh-info')).toContainText('Cells__Pyramid.vtk');
  await expect(page.locator('#progress-label')).toHaveText('Done');
  // The constant value lies inside the TF's range with some opacity: the pyramid is visible.
  const tf = (await page.evaluate(() => window.__zsweep.viewer.transferFunction))!;
  expect(tf.points[0][0]).toBeLessThan(0);
  expect(tf.points[tf.points.length - 1][0]).toBeGreaterThan(0);
  expect(coverage(await viewerImage(page))).toBeGreaterThan(0.02);
  expect(coverage(await canvasImage(page))).toBeGreaterThan(0.02);
});

const PIECES = path.join(REPO, 'tests/browser/fixtures/pieces');

/** Files as the page's File objects, then dropped on the drop zone as a DataTransfer. */
async function dropFiles(page: Page, names: string[]): Promise<void> {
  const files = names.map((n) => ({ name: path.basename(n), b64: fs.readFileSync(path.join(PIECES, n)).toString('base64') }));
  await page.evaluate((list) => {
    const dt = new DataTransfer();
    for (const f of list) dt.items.add(new File([Uint8Array.from(atob(f.b64), (c) => c.charCodeAt(0))], f.name));
    document
      .getElementById('drop-zone')!
      .dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
}

test('a drop of a .pvtu with its pieces loads both pieces', async ({ page }) => {
  const n = await mark(page);
  await dropFiles(page, ['block_1.vtu', 'block.pvtu', 'block_0.vtu']);
  await loaded(page, n);
  const report = await page.evaluate(() => window.__zsweep.lastLoad!);
  expect(report.fileName).toBe('block.pvtu');
  expect(report.mesh.format).toBe('pvtu');
  const sizes = ['block.pvtu', 'block_0.vtu', 'block_1.vtu'].map((f) => fs.statSync(path.join(PIECES, f)).size);
  expect(report.bytes).toBe(sizes.reduce((a, b) => a + b));
  // 4x4x4 voxels (hexahedra for the core) split in two pieces by VTK's writer.
  expect(report.mesh.cellCounts.hexahedron).toBe(64);
  expect(report.mesh.blocks).toHaveLength(2);
  expect(report.mesh.scalarName).toBe('RTData');
  expect(coverage(await viewerImage(page))).toBeGreaterThan(0.02);
});

test('the picker takes several files: a .pvtu and its pieces', async ({ page }) => {
  const n = await mark(page);
  await page.locator('#file').setInputFiles(['block.pvtu', 'block_0.vtu', 'block_1.vtu'].map((f) => path.join(PIECES, f)));
  await loaded(page, n);
  const report = await page.evaluate(() => window.__zsweep.lastLoad!);
  expect([report.fileName, report.mesh.cellCounts.hexahedron]).toEqual(['block.pvtu', 64]);
});

test('a folder opens its collection, whose blocks lie in a sub-folder', async ({ page }) => {
  expect(await page.locator('#folder').evaluate((e: HTMLInputElement) => e.webkitdirectory)).toBe(true);
  const n = await mark(page);
  await page.locator('#folder').setInputFiles(PIECES);
  await loaded(page, n);
  const report = await page.evaluate(() => window.__zsweep.lastLoad!);
  // The .vtm ranks above the .pvtu; its blocks are blocks/blocks_0.vtu and blocks/blocks_1.vtu.
  expect(report.fileName).toBe('blocks.vtm');
  expect(report.mesh.format).toBe('vtm');
  expect(report.mesh.cellCounts.hexahedron).toBe(2 * 27);
  expect(report.mesh.blocks).toHaveLength(2);
  expect(coverage(await viewerImage(page))).toBeGreaterThan(0.02);
});

test('a missing piece is an error naming it; what was shown stays', async ({ page }) => {
  await expectRefusedKeepingState(page, () => dropFiles(page, ['block.pvtu', 'block_0.vtu']), /MISSING_FILE: .*block_1\.vtu/);
  await expect(page.locator('#mesh-info')).toContainText('spx.off');
});

test('a collection loaded by URL fetches its files relative to that URL; a missing one is named', async ({ page }) => {
  const report = await page.evaluate(() => window.__zsweep.viewer.load('data/series/pulse.pvd', { timeStep: 2 }));
  expect(report.mesh.timeStep).toBe(2);
  expect(report.mesh.timeSteps?.map((t) => t.time)).toEqual([0, 0.25, 0.5, 0.75, 1]);
  // A .pvd naming a step that is not on the server.
  const pvd =
    '<?xml version="1.0"?><VTKFile type="Collection" version="0.1"><Collection><DataSet timestep="0" file="nowhere_0.vtu"/></Collection></VTKFile>';
  const err = await page.evaluate(async (text) => {
    const url = URL.createObjectURL(new Blob([text]));
    try {
      await window.__zsweep.viewer.load(new File([text], 'lost.pvd'));
      return 'loaded';
    } catch (e) {
      return `${(e as { code: string }).code}: ${(e as Error).message}`;
    } finally {
      URL.revokeObjectURL(url);
    }
  }, pvd);
  expect(err).toMatch(/^MISSING_FILE: .*nowhere_0\.vtu/);
  const err404 = await page.evaluate(() =>
    window.__zsweep.viewer
      .load('data/series/pulse_0.vtu')
      .then(() => window.__zsweep.viewer.load(`data/series/${'pulse.pvd'.replace('pulse', 'nothing')}`))
      .then(
        () => 'loaded',
        (e: { code: string; message: string }) => `${e.code}: ${e.message}`,
      ),
  );
  // The preview server answers a missing file with its HTML page and status 200.
  expect(err404).toMatch(/^INVALID_ARGUMENT: cannot fetch .*nothing\.pvd: .*HTML/);
});

test('time steps are listed with their times; choosing one reads it, keeping camera and TF', async ({ page }) => {
  const n = await mark(page);
  await page.getByLabel('Dataset').selectOption('pulse');
  await loaded(page, n);
  const steps = page.locator('#time-step');
  await expect(page.locator('#time-field')).toBeVisible();
  expect(await steps.locator('option').allTextContents()).toEqual([
    '1 of 5: t = 0',
    '2 of 5: t = 0.25',
    '3 of 5: t = 0.5',
    '4 of 5: t = 0.75',
    '5 of 5: t = 1',
  ]);
  const before = await state(page);
  const step0 = await page.evaluate(() => window.__zsweep.lastLoad!.mesh.timeStep!);
  await expect(steps).toHaveValue(String(step0));
  const other = step0 === 4 ? 0 : 4;
  const image = await viewerImage(page);
  const fetched: string[] = [];
  page.on('request', (r) => fetched.push(new URL(r.url()).pathname));
  const n2 = await mark(page);
  await steps.selectOption(String(other));
  await loaded(page, n2);
  // The worker kept the .pvd: only the new step's file is fetched.
  expect(fetched).toEqual([`/data/series/pulse_${other}.vtu`]);
  const after = await state(page);
  expect(await page.evaluate(() => window.__zsweep.lastLoad!.mesh.timeStep)).toBe(other);
  expect(after.fileName).toBe('pulse.pvd');
  expect(after.camera).toEqual(before.camera);
  expect(after.tf).toEqual(before.tf);
  // The pulse moved: another image.
  expect(compare(await viewerImage(page), image, 0).maxChannelDiff).toBeGreaterThan(20);
  await expect(steps).toHaveValue(String(other));
  // The same step read again (another cell conversion) fetches nothing.
  await page.evaluate(() =>
    window.__zsweep.viewer.reload({ higherOrder: 'corners' }).then(() => window.__zsweep.viewer.render()),
  );
  expect(await page.evaluate(() => window.__zsweep.viewer.loadReport!.mesh.timeStep)).toBe(other);
  expect(fetched).toHaveLength(1);
});

test('a mesh accepted whose frame then fails is replaced by what was shown, with the error', async ({ page }) => {
  // A memory budget the SPX frame fits in and the 31k-tet pillbox's does not: the core's
  // estimate for SPX, read from its refusal of a tiny budget, plus 1 MiB.
  const refusal = await page.evaluate(() =>
    window.__zsweep.viewer
      .setOptions({ memoryBudgetBytes: 1 } as never)
      .then(() => window.__zsweep.viewer.render())
      .then(
        () => 'rendered',
        (e: Error) => e.message,
      ),
  );
  const need = Number(/needs about (\d+) MiB/.exec(refusal)?.[1]);
  expect(need).toBeGreaterThan(0);
  await page.evaluate((b) => window.__zsweep.viewer.setOptions({ memoryBudgetBytes: b } as never), (need + 1) * 2 ** 20);
  await page.evaluate(() => window.__zsweep.viewer.render());
  await expectRefusedKeepingState(
    page,
    async () => {
      await page.getByLabel('Dataset').selectOption('slac_pillbox');
    },
    /OUT_OF_MEMORY: .*memory budget/,
    true,
  );
  await expect(page.locator('#mesh-info')).toContainText('spx.off');
});

const DATASETS = [
  { id: 'multicomb', file: 'multicomb_0.vts', format: 'vts' },
  { id: 'quadratic_sphere', file: 'quadratic_sphere.vtu', format: 'vtu' },
  { id: 'pulse', file: 'pulse.pvd', format: 'pvd' },
  { id: 'torus', file: 'torus.msh', format: 'msh' },
];
for (const d of DATASETS) {
  test(`the demo dataset ${d.id} (${d.format}) renders`, async ({ page }) => {
    const n = await mark(page);
    await page.getByLabel('Dataset').selectOption(d.id);
    await loaded(page, n);
    const report = await page.evaluate(() => window.__zsweep.lastLoad!);
    expect([report.fileName, report.mesh.format]).toEqual([d.file, d.format]);
    expect(report.scalarRange[1]).toBeGreaterThan(report.scalarRange[0]);
    const img = await viewerImage(page);
    expect(coverage(img)).toBeGreaterThan(0.05);
  });
}

test('a quadratic mesh offers "corners only", which reads it again as linear cells', async ({ page }) => {
  const n = await mark(page);
  await page.getByLabel('Dataset').selectOption('quadratic_sphere');
  await loaded(page, n);
  await expect(page.locator('#corners-field')).toBeVisible();
  const sub = await page.evaluate(() => window.__zsweep.lastLoad!.mesh);
  expect(sub.cellCounts.tetra).toBe(8 * 679);
  const image = await viewerImage(page);
  const before = await state(page);
  const n2 = await mark(page);
  await page.getByLabel(/Corners only/).check();
  await loaded(page, n2);
  const corners = await page.evaluate(() => window.__zsweep.lastLoad!.mesh);
  expect(corners.cellCounts.tetra).toBe(679);
  expect((await state(page)).camera).toEqual(before.camera);
  expect(compare(await viewerImage(page), image, 0).maxChannelDiff).toBeGreaterThan(10);
  // A linear mesh has no such option.
  const n3 = await mark(page);
  await page.getByLabel('Dataset').selectOption('disk_out_ref');
  await loaded(page, n3);
  await expect(page.locator('#corners-field')).toBeHidden();
});

test('a dropped folder is walked (webkitGetAsEntry, readEntries in batches) and its collection opens', async ({ page }) => {
  // Chromium gives entries only for drops from the system; this drop carries stand-in entries
  // with the FileSystemEntry interface the demo walks, over the real fixture files.
  const names = ['blocks.vtm', 'blocks/blocks_0.vtu', 'blocks/blocks_1.vtu', 'block.pvtu', 'block_0.vtu', 'block_1.vtu'];
  const files = names.map((n) => ({ path: n, b64: fs.readFileSync(path.join(PIECES, n)).toString('base64') }));
  const n = await mark(page);
  await page.evaluate((list) => {
    type Node = { name: string; children?: Map<string, Node>; file?: File };
    const root: Node = { name: 'pieces', children: new Map() };
    for (const f of list) {
      const parts = f.path.split('/');
      let dir = root;
      for (const p of parts.slice(0, -1)) {
        if (!dir.children!.has(p)) dir.children!.set(p, { name: p, children: new Map() });
        dir = dir.children!.get(p)!;
      }
      const name = parts[parts.length - 1];
      dir.children!.set(name, { name, file: new File([Uint8Array.from(atob(f.b64), (c) => c.charCodeAt(0))], name) });
    }
    const entry = (node: Node, parent: string): unknown => {
      const fullPath = `${parent}/${node.name}`;
      if (node.file)
        return {
          isFile: true,
          isDirectory: false,
          name: node.name,
          fullPath,
          file: (ok: (f: File) => void) => setTimeout(() => ok(node.file!)),
        };
      const kids = [...node.children!.values()].map((c) => entry(c, fullPath));
      return {
        isFile: false,
        isDirectory: true,
        name: node.name,
        fullPath,
        // Two entries a batch, then an empty batch, as browsers hand out large folders.
        createReader: () => {
          let at = 0;
          return { readEntries: (ok: (e: unknown[]) => void) => setTimeout(() => ok(kids.slice(at, (at += 2)))) };
        },
      };
    };
    const dt = new DataTransfer();
    const fakeItems = [{ kind: 'file', webkitGetAsEntry: () => entry(root, '') }];
    Object.defineProperty(dt, 'items', { value: fakeItems });
    document
      .getElementById('drop-zone')!
      .dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
  await loaded(page, n);
  const report = await page.evaluate(() => window.__zsweep.lastLoad!);
  expect([report.fileName, report.mesh.format, report.mesh.cellCounts.hexahedron]).toEqual(['blocks.vtm', 'vtm', 54]);
});

test('the scalar menu offers a vector as its magnitude and components; picking one reads it', async ({ page }) => {
  const n = await mark(page);
  await page.getByLabel('Dataset').selectOption('multicomb');
  await loaded(page, n);
  const labels = await page.locator('#scalar option').allTextContents();
  expect(labels).toEqual(
    expect.arrayContaining([
      'Density',
      'Momentum (Magnitude)',
      'Momentum (X)',
      'Momentum (Y)',
      'Momentum (Z)',
      'StagnationEnergy',
    ]),
  );
  const n2 = await mark(page);
  await page.locator('#scalar').selectOption('Momentum (Magnitude)');
  await loaded(page, n2);
  const report = await page.evaluate(() => window.__zsweep.lastLoad!);
  expect(report.mesh.scalarName).toBe('Momentum (Magnitude)');
  expect(report.scalarRange[1]).toBeGreaterThan(report.scalarRange[0]);
  expect(coverage(await viewerImage(page))).toBeGreaterThan(0.05);
});
