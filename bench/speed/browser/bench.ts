// The page bench/speed/lib/browser.mjs drives in headless Chromium: renders a
// scene (ZSMESH01 mesh, contract TF, one camera per frame) with the package's
// wrapper and reports per-frame timings, the build used and the last image.
import { ZSweepRenderer } from '../../../web/core/renderer';
import type { CameraJSON, MeshData, TransferFunctionJSON } from '../../../web/core/types';
import { parseMeshBin } from '../lib/mesh-bin.mjs';
import { pairedFrames } from '../lib/pair.mjs';

interface Job {
  meshUrl: string;
  tf: TransferFunctionJSON;
  cameras: CameraJSON[];
  size: [number, number];
  threads: number;
  build: 'auto' | 'single' | 'pthreads';
  fullSort: boolean;
}

async function fetchMesh(url: string): Promise<MeshData> {
  return parseMeshBin(await (await fetch(url)).arrayBuffer(), url) as unknown as MeshData;
}

function toBase64(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

async function run(job: Job) {
  const mesh = await fetchMesh(job.meshUrl);
  const r = await ZSweepRenderer.create({ build: job.build });
  try {
    const frames: (ReturnType<ZSweepRenderer['render']> & { wallMs: number })[] = [];
    let setMeshMs = 0;
    for (let i = 0; i < job.cameras.length; i++) {
      const t0 = performance.now();
      if (i === 0) {
        r.setMesh(mesh);
        setMeshMs = performance.now() - t0;
        r.setTransferFunction(job.tf);
        r.setOptions({ width: job.size[0], height: job.size[1], integrator: 'exact', threads: job.threads });
      }
      r.setCamera(job.cameras[i]);
      const stats = r.render();
      frames.push({ wallMs: performance.now() - t0, ...stats });
      // Let the page breathe between frames, as an interactive viewer would.
      await new Promise((res) => setTimeout(res, 0));
    }
    const pixels = toBase64(new Uint8Array(r.readPixels().buffer));
    let fullSort: (ReturnType<ZSweepRenderer['render']> & { wallMs: number }) | null = null;
    if (job.fullSort) {
      r.setOptions({ reuseOrder: false });
      const t0 = performance.now();
      const stats = r.render();
      fullSort = { wallMs: performance.now() - t0, ...stats };
    }
    return {
      build: r.build,
      maxThreads: r.maxThreads,
      crossOriginIsolated: globalThis.crossOriginIsolated === true,
      hardwareConcurrency: navigator.hardwareConcurrency,
      userAgent: navigator.userAgent,
      setMeshMs,
      memoryBytes: r.memoryBytes,
      frames,
      fullSort,
      pixels,
    };
  } finally {
    r.dispose();
  }
}

/** A small check of which build runs and whether its threads do. */
async function probe() {
  const r = await ZSweepRenderer.create();
  try {
    return { build: r.build, maxThreads: r.maxThreads, crossOriginIsolated: globalThis.crossOriginIsolated === true };
  } finally {
    r.dispose();
  }
}

/** A Kuhn-split grid of n^3 cubes (6 tets each) with a radial scalar, built here. */
function gridMesh(n: number): MeshData {
  const id = (i: number, j: number, k: number) => i + (n + 1) * (j + (n + 1) * k);
  const pts: number[] = [];
  const sc: number[] = [];
  for (let k = 0; k <= n; k++)
    for (let j = 0; j <= n; j++)
      for (let i = 0; i <= n; i++) {
        const [x, y, z] = [i / n - 0.5, j / n - 0.5, k / n - 0.5];
        pts.push(x, y, z);
        sc.push(Math.hypot(x, y, z));
      }
  const conn: number[] = [];
  // The 6 tets of a cube around its main diagonal (0 -> 7), all the same orientation class.
  const kuhn = [
    [0, 1, 3, 7],
    [0, 3, 2, 7],
    [0, 2, 6, 7],
    [0, 6, 4, 7],
    [0, 4, 5, 7],
    [0, 5, 1, 7],
  ];
  for (let k = 0; k < n; k++)
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        const c = [0, 1, 2, 3, 4, 5, 6, 7].map((b) => id(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1)));
        for (const t of kuhn) conn.push(...t.map((v) => c[v]));
      }
  const nc = conn.length / 4;
  return {
    points: new Float64Array(pts),
    scalars: new Float32Array(sc),
    cellTypes: new Uint8Array(nc).fill(10),
    connectivity: new Uint32Array(conn),
    scalarRange: [0, Math.sqrt(0.75)],
    bounds: [-0.5, 0.5, -0.5, 0.5, -0.5, 0.5],
    report: {
      format: 'vtk-binary',
      points: sc.length,
      cells: nc,
      cellCounts: { tetra: nc, pyramid: 0, wedge: 0, hexahedron: 0 },
      scalarName: 'r',
      availableScalars: ['r'],
      conversions: [],
      warnings: [],
    },
  };
}

/** Renders a generated grid with 1, 2 and 4 threads: which build ran, the threads each
 *  render used, and whether the images are identical (the tiles are independent). */
async function selfTest() {
  const r = await ZSweepRenderer.create();
  try {
    r.setMesh(gridMesh(12));
    r.setTransferFunction({
      points: [
        [0, 0.2, 0.4, 1, 0.5],
        [0.5, 1, 0.8, 0.2, 3],
        [0.9, 1, 0.1, 0, 6],
      ],
    });
    r.setCamera({ eye: [1.6, 1.1, 2.2], target: [0, 0, 0], up: [0, 1, 0], projection: 'perspective', fovy: 40 });
    const threadsUsed: number[] = [];
    const images: Uint8ClampedArray[] = [];
    for (const threads of [1, 2, 4]) {
      r.setOptions({ width: 96, height: 96, threads });
      threadsUsed.push(r.render().threadsUsed ?? 1);
      images.push(r.readPixels());
    }
    const identical = images.every((im) => im.length === images[0].length && im.every((v, i) => v === images[0][i]));
    let covered = 0;
    for (let i = 0; i < images[0].length; i += 4) covered += images[0][i] + images[0][i + 1] + images[0][i + 2] > 0 ? 1 : 0;
    return {
      build: r.build,
      maxThreads: r.maxThreads,
      crossOriginIsolated: globalThis.crossOriginIsolated === true,
      threadsUsed,
      identical,
      covered,
    };
  } finally {
    r.dispose();
  }
}

/**
 * Paired runs on one page (bench/speed/ab.mjs, and the thread scaling of
 * bench/speed/run.mjs): one renderer per variant (a module URL, or a build,
 * and a thread count), their frames taking turns, so a burst of load on the
 * machine hits every variant alike. Returns each variant's frame times.
 */
interface Variant {
  wasmUrl?: string;
  build?: 'single' | 'pthreads';
  threads?: number;
}
async function pair(job: Job & { variants: Variant[]; frames: number }) {
  const mesh = await fetchMesh(job.meshUrl);
  const rs: ZSweepRenderer[] = [];
  try {
    for (const v of job.variants)
      rs.push(await ZSweepRenderer.create(v.wasmUrl ? { wasmUrl: v.wasmUrl } : { build: v.build ?? 'single' }));
    const frames = await pairedFrames(
      rs,
      mesh,
      job,
      job.frames,
      () => new Promise((res) => setTimeout(res, 0)),
      job.variants.map((v) => v.threads ?? 1),
    );
    return frames.map((f, k) => ({ ...f, build: rs[k].build }));
  } finally {
    for (const r of rs) r.dispose();
  }
}

declare global {
  interface Window {
    zsBench: { run: typeof run; probe: typeof probe; selfTest: typeof selfTest; pair: typeof pair };
  }
}
window.zsBench = { run, probe, selfTest, pair };
document.getElementById('status')!.textContent = 'ready';
