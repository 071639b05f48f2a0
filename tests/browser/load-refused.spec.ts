// A new mesh the worker has taken whose camera is then refused must leave the viewer showing
// the mesh before, with its camera and image, never half-loaded (a new mesh with the old camera).
// The refusal is injected at the worker boundary: every camera message of the load carries an
// eye equal to its target, which the renderer in the worker refuses after setMesh succeeded.
import { expect, test } from '@playwright/test';

test('a load whose camera the worker refuses goes back to the mesh before', async ({ page }) => {
  await page.goto('/?size=64');
  await page.waitForFunction(() => window.__zsweep !== undefined);
  await page.evaluate(() => window.__zsweep.ready);
  const out = await page.evaluate(async () => {
    const v = window.__zsweep.viewer;
    const worker = (v as unknown as { worker: Worker }).worker;
    const post = worker.postMessage.bind(worker);
    let inject = false;
    worker.postMessage = ((msg: { type: string; camera?: { eye: number[]; target: number[] } }, transfer?: Transferable[]) =>
      post(
        inject && msg.type === 'camera' ? { ...msg, camera: { ...msg.camera!, eye: msg.camera!.target } } : msg,
        transfer ?? [],
      )) as Worker['postMessage'];
    const pixels = async () => Array.from((await v.readPixels()).data);
    const state = async () => ({
      file: v.loadReport!.fileName,
      cells: v.loadReport!.core.cells,
      camera: v.camera,
      image: await pixels(),
    });
    await v.render();
    const before = await state();
    const off = '5\n2\n0 0 0 0\n1 0 0 0.5\n0 1 0 1\n0 0 1 0.5\n1 1 1 1\n0 1 2 3\n1 2 3 4\n';
    let error = '';
    inject = true;
    await v
      .load(new TextEncoder().encode(off), { fileName: 'two.off' })
      .catch((e: Error & { code?: string }) => (error = `${e.code}: ${e.message}`));
    inject = false;
    await v.render();
    const after = await state();
    // The viewer still loads afterwards.
    const again = await v.load(new TextEncoder().encode(off), { fileName: 'two.off' }).then((r) => r.core.cells);
    return { before, after, error, again };
  });
  expect(out.error).toMatch(/^INVALID_CAMERA: camera "eye" and "target" must differ/);
  expect(out.after.file).toBe(out.before.file);
  expect(out.after.cells).toBe(out.before.cells);
  expect(out.after.camera).toEqual(out.before.camera);
  expect(out.after.image).toEqual(out.before.image);
  expect(out.again).toBe(2);
});
