/** The smallest use of the library: a viewer on a canvas with a scene's TF and camera.
 *  The browser tests use it to check that the widgets are not bundled into such a page. */
import { createViewer, type RenderResult } from '../viewer';

declare global {
  interface Window {
    __viewerOnly?: { result: RenderResult } | { error: string };
  }
}

const canvas = document.getElementById('view') as HTMLCanvasElement;
const status = document.getElementById('status')!;
const viewer = createViewer(canvas, { width: 256, height: 256 });

async function main(): Promise<void> {
  const get = async (url: string) => (await fetch(url)).json();
  const [transferFunction, camera] = await Promise.all([get('scenes/spx.tf.json'), get('scenes/spx.camera.json')]);
  const report = await viewer.load('data/spx.off', { transferFunction, camera });
  const result = await viewer.render();
  status.textContent = `${report.fileName}: ${report.mesh.cells} cells, ${result.frameMs.toFixed(0)} ms`;
  window.__viewerOnly = { result };
}

main().catch((err: Error) => {
  status.textContent = `Error: ${err.message}`;
  window.__viewerOnly = { error: err.message };
});
