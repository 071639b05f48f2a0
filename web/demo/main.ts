/** The zsweep demo: the viewer, the transfer-function widgets, datasets from public/data.
 *  URL parameters (used by the browser tests too): dataset=<id from scenes/index.json>,
 *  or data=<url> with optional tf=<url> and camera=<url>; size=<N> or <W>x<H>; offscreen=0. */
import { DEFAULT_DEPTH, createViewer, type LoadReport, type RenderResult } from '../viewer';
import { ZSweepError } from '../core/errors';
import type { CameraJSON, TransferFunctionJSON } from '../core/types';
import {
  OpacityEditor,
  OpacityScale,
  PresetSelect,
  RangeControls,
  TransferFunctionFileControls,
  TransferFunctionModel,
  downloadBlob,
  formatNumber,
} from '../widgets';
import '../widgets/widgets.css';
import './demo.css';

interface DatasetEntry {
  id: string;
  label: string;
  file: string;
}
interface SceneIndex {
  default: string;
  datasets: DatasetEntry[];
}

/** What the tests read: counters and the latest results, plus the live objects. */
interface DemoHandle {
  viewer: ReturnType<typeof createViewer>;
  model: TransferFunctionModel;
  frames: number;
  fullFrames: number;
  loads: number;
  lastRender: RenderResult | null;
  /** The latest reduced-resolution preview frame. */
  lastPreview: RenderResult | null;
  lastLoad: LoadReport | null;
  lastError: { code: string; message: string } | null;
  errors: { code: string; message: string }[];
  cspViolations: string[];
  /** Every progress event, in order (cleared by the tests when they like). */
  progress: { phase: string; fraction: number }[];
  ready: Promise<void>;
  loadUrl(url: string, opts?: { tf?: string; camera?: string; scalar?: string }): Promise<LoadReport>;
}
declare global {
  interface Window {
    __zsweep: DemoHandle;
  }
}

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const params = new URLSearchParams(location.search);

const cspViolations: string[] = [];
document.addEventListener('securitypolicyviolation', (e) => cspViolations.push(`${e.violatedDirective}: ${e.blockedURI}`));

function parseSize(text: string | null): [number, number] {
  const m = /^(\d+)(?:x(\d+))?$/.exec(text ?? '');
  if (!m) return [512, 512];
  const w = Math.min(4096, Math.max(16, Number(m[1])));
  return [w, m[2] ? Math.min(4096, Math.max(16, Number(m[2]))) : w];
}

const [W, H] = parseSize(params.get('size'));
const canvas = $<HTMLCanvasElement>('view');
canvas.width = W;
canvas.height = H;
canvas.style.width = `${W}px`;
canvas.style.height = `${H}px`;

// The demo asks for frames itself (after the TF for a new mesh is known); the viewer's own
// interaction still renders on drags and keys.
const viewer = createViewer(canvas, { width: W, height: H, offscreen: params.get('offscreen') !== '0', autoRender: false });
const model = new TransferFunctionModel();

// ---- widgets ----
const tfBox = $('tf');
const presets = new PresetSelect(model);
const editor = new OpacityEditor(model, { width: 340, height: 170, label: 'Opacity curve over the scalar histogram' });
const range = new RangeControls(model);
const scale = new OpacityScale(model);
const files = new TransferFunctionFileControls(model, { onError: (e) => showError(e) });
tfBox.append(presets.element, editor.element, range.element, scale.element, files.element);

// Every model change goes to the viewer; drags give reduced previews, the release a full frame.
// Before a mesh is loaded there is nothing to apply it to.
// `synced` settles when the viewer shows the model's latest state.
let synced: Promise<unknown> = Promise.resolve();
model.on('change', (e) => {
  if (!viewer.loadReport) return;
  const preview = e.detail.interactive;
  synced = viewer
    .setTransferFunction(model.toJSON())
    .then(() => viewer.render({ preview }))
    .catch(() => {}); // shown through the 'error' event
});

// ---- status: progress, errors, statistics ----
const progress = $<HTMLProgressElement>('progress');
const progressLabel = $('progress-label');
const phaseNames = { read: 'Reading file', parse: 'Parsing', preprocess: 'Preprocessing', render: 'Rendering' } as const;
viewer.on('progress', (e) => {
  const { phase, fraction } = e.detail;
  handle.progress.push({ phase, fraction });
  if (handle.progress.length > 1000) handle.progress.splice(0, 500);
  progress.value = fraction;
  progressLabel.textContent = phase === 'render' && fraction >= 1 ? 'Done' : `${phaseNames[phase]} ${Math.round(fraction * 100)}%`;
});

const errorBox = $('error');
function showError(err: unknown): void {
  const e = err instanceof ZSweepError ? err : new ZSweepError('INTERNAL', String(err));
  errorBox.hidden = false;
  errorBox.textContent = `${e.code}: ${e.message}`;
  handle.lastError = { code: e.code, message: e.message };
  handle.errors.push(handle.lastError);
}
function clearError(): void {
  errorBox.hidden = true;
  errorBox.textContent = '';
}
viewer.on('error', (e) => {
  showError(e.detail);
  progress.value = 0;
  progressLabel.textContent = 'Failed (see the message below)';
});

const statsList = $('stats');
function showStats(r: RenderResult): void {
  const s = r.stats;
  const rows: [string, string][] = [
    ['Frame', `${r.frame}${r.reduced ? ' (reduced preview)' : ''}`],
    ['Image', `${r.width} x ${r.height}`],
    ['Frame time', `${r.frameMs.toFixed(1)} ms`],
    ['Render (core)', `${s.renderMs.toFixed(1)} ms`],
    ['Sort', `${s.sortMs.toFixed(1)} ms${s.orderReused ? ' (order reused)' : ''}`],
    ['Faces projected', s.facesProjected.toLocaleString('en')],
    ['Intersections', s.intersections.toLocaleString('en')],
    ['Max list length', String(s.maxListLength)],
    ['Final K', `${s.finalK} (${s.thresholdDoublings} doublings)`],
    ['Compositing passes', s.compositingPasses.toLocaleString('en')],
    ['Cells kept', `${s.cellsKept.toLocaleString('en')} of ${s.cellsTotal.toLocaleString('en')}`],
    ['Peak memory', `${(s.peakMemoryBytes / 2 ** 20).toFixed(1)} MiB`],
  ];
  statsList.replaceChildren(
    ...rows.flatMap(([k, v]) => {
      const dt = document.createElement('dt');
      dt.textContent = k;
      const dd = document.createElement('dd');
      dd.textContent = v;
      return [dt, dd];
    }),
  );
}
viewer.on('render', (e) => {
  handle.frames++;
  if (!e.detail.reduced) handle.fullFrames++;
  else handle.lastPreview = e.detail;
  handle.lastRender = e.detail;
  showStats(e.detail);
});

const meshInfo = $('mesh-info');
const scalarSelect = $<HTMLSelectElement>('scalar');
function showMesh(r: LoadReport): void {
  const c = r.mesh.cellCounts;
  const kinds = [
    ['tetrahedra', c.tetra],
    ['pyramids', c.pyramid],
    ['wedges', c.wedge],
    ['hexahedra', c.hexahedron],
  ]
    .filter(([, n]) => n)
    .map(([k, n]) => `${n.toLocaleString('en')} ${k}`)
    .join(', ');
  const lines = [
    `${r.fileName} (${r.mesh.format}, ${(r.bytes / 1024).toFixed(0)} KiB)`,
    `${r.mesh.points.toLocaleString('en')} points; ${kinds}`,
    `Scalar ${r.mesh.scalarName}: ${formatNumber(r.scalarRange[0])} .. ${formatNumber(r.scalarRange[1])}`,
    `Parse ${r.parseMs.toFixed(0)} ms, preprocess ${r.preprocessMs.toFixed(0)} ms; ${r.core.boundaryTriangles.toLocaleString('en')} boundary of ${r.core.triangles.toLocaleString('en')} triangles`,
    ...r.mesh.conversions,
    ...r.mesh.warnings.map((w) => `Warning: ${w}`),
  ];
  meshInfo.textContent = lines.join('\n');
  scalarSelect.replaceChildren(...r.mesh.availableScalars.map((n) => new Option(n, n, false, n === r.mesh.scalarName)));
  scalarSelect.disabled = r.mesh.availableScalars.length < 2;
}

// ---- loading ----
type Source = { kind: 'url'; url: string } | { kind: 'file'; file: File };
let current: Source | null = null;

async function fetchJSON(url: string): Promise<unknown> {
  const res = await fetch(url);
  if (!res.ok) throw new ZSweepError('INVALID_ARGUMENT', `cannot fetch ${url}: HTTP ${res.status}`);
  try {
    return await res.json();
  } catch (err) {
    throw new ZSweepError('INVALID_ARGUMENT', `${url} is not JSON: ${(err as Error).message}`);
  }
}

/** Loads a mesh; with a scene TF/camera those are used, else defaults for the data (the
 *  current preset, a ramp, optical depth DEFAULT_DEPTH across the diagonal). On failure what was shown stays. */
async function loadSource(
  source: Source,
  opts: { tf?: TransferFunctionJSON; camera?: CameraJSON; scalar?: string; keepView?: boolean } = {},
): Promise<LoadReport> {
  clearError();
  // A scene TF goes through a scratch model first, so a bad one fails before the load.
  const scene = opts.tf ? new TransferFunctionModel() : null;
  scene?.setFromJSON(opts.tf);
  const report = await viewer.load(source.kind === 'url' ? source.url : source.file, {
    scalar: opts.scalar,
    camera: opts.camera,
    keepCamera: opts.keepView,
  });
  current = source;
  handle.loads++;
  handle.lastLoad = report;
  showMesh(report);
  editor.setHistogram(report.histogram);
  const b = report.bounds;
  const diag = Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]) || 1;
  scale.setBase(1 / diag);
  // Each branch ends in one model change, which sends the TF and asks for the frame.
  if (scene) {
    model.setDataRange(report.scalarRange, false);
    model.setFromJSON(scene.toJSON());
  } else if (opts.keepView) {
    model.setDataRange(report.scalarRange, true);
  } else {
    model.setDataRange(report.scalarRange, false);
    model.update({ range: report.scalarRange, scale: DEFAULT_DEPTH / diag, opacity: [{ x: 0, y: 0 }, { x: 1, y: 1 }] });
  }
  await synced;
  return report;
}

async function loadDataset(entry: DatasetEntry): Promise<LoadReport> {
  const [tf, camera] = await Promise.all([
    fetchJSON(`scenes/${entry.id}.tf.json`).catch(() => undefined),
    fetchJSON(`scenes/${entry.id}.camera.json`).catch(() => undefined),
  ]);
  return loadSource({ kind: 'url', url: entry.file }, { tf: tf as TransferFunctionJSON | undefined, camera: camera as CameraJSON | undefined });
}

async function loadUrl(url: string, opts: { tf?: string; camera?: string; scalar?: string } = {}): Promise<LoadReport> {
  const [tf, camera] = await Promise.all([opts.tf ? fetchJSON(opts.tf) : undefined, opts.camera ? fetchJSON(opts.camera) : undefined]);
  return loadSource({ kind: 'url', url }, { tf: tf as TransferFunctionJSON, camera: camera as CameraJSON, scalar: opts.scalar });
}

const fileInput = $<HTMLInputElement>('file');
fileInput.addEventListener('change', () => {
  const file = fileInput.files?.[0];
  fileInput.value = '';
  if (file) loadSource({ kind: 'file', file }).catch(() => {}); // shown through the 'error' event
});

const drop = $('drop-zone');
drop.addEventListener('dragover', (e) => {
  e.preventDefault();
  drop.classList.add('dragging');
});
drop.addEventListener('dragleave', () => drop.classList.remove('dragging'));
drop.addEventListener('drop', (e) => {
  e.preventDefault();
  drop.classList.remove('dragging');
  const file = e.dataTransfer?.files[0];
  if (file) loadSource({ kind: 'file', file }).catch(() => {});
});

scalarSelect.addEventListener('change', () => {
  if (current) loadSource(current, { scalar: scalarSelect.value, keepView: true }).catch(() => {});
});

const datasetSelect = $<HTMLSelectElement>('dataset');

$('reset-camera').addEventListener('click', () =>
  viewer
    .resetCamera()
    .then(() => viewer.render())
    .catch(() => {}),
);
$('export-png').addEventListener('click', async () => {
  try {
    downloadBlob(await viewer.toPNG(), `${viewer.loadReport?.fileName.replace(/\.[^.]*$/, '') ?? 'zsweep'}.png`);
  } catch (err) {
    showError(err);
  }
});
const integrator = $<HTMLSelectElement>('integrator');
integrator.addEventListener('change', () =>
  viewer
    .setOptions({ integrator: integrator.value as 'exact' | 'paper' | 'table' })
    .then(() => viewer.render())
    .catch(() => {}),
);

const handle: DemoHandle = {
  viewer,
  model,
  frames: 0,
  fullFrames: 0,
  loads: 0,
  lastRender: null,
  lastPreview: null,
  lastLoad: null,
  lastError: null,
  errors: [],
  cspViolations,
  progress: [],
  ready: Promise.resolve(),
  loadUrl,
};
window.__zsweep = handle;

async function start(): Promise<void> {
  const index = (await fetchJSON('scenes/index.json')) as SceneIndex;
  datasetSelect.replaceChildren(...index.datasets.map((d) => new Option(d.label, d.id)));
  datasetSelect.addEventListener('change', () => {
    const entry = index.datasets.find((d) => d.id === datasetSelect.value);
    if (entry) loadDataset(entry).catch(() => {});
  });
  const data = params.get('data');
  if (data) {
    datasetSelect.value = '';
    await loadUrl(data, { tf: params.get('tf') ?? undefined, camera: params.get('camera') ?? undefined, scalar: params.get('scalar') ?? undefined });
  } else {
    const id = params.get('dataset') ?? index.default;
    const entry = index.datasets.find((d) => d.id === id) ?? index.datasets[0];
    datasetSelect.value = entry.id;
    await loadDataset(entry);
  }
}

handle.ready = start().catch((err) => {
  showError(err);
  throw err;
});
