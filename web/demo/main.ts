/** The zsweep demo: the viewer, the transfer-function widgets, datasets from public/data.
 *  URL parameters (used by the browser tests too): dataset=<id from scenes/index.json>,
 *  or data=<url> with optional tf=<url> and camera=<url>; size=<N> or <W>x<H>; offscreen=0. */
import {
  DEFAULT_DEPTH,
  MESH_FILE_ACCEPT,
  createViewer,
  displayRange,
  droppedFiles,
  pathOfFile,
  pickMainFile,
  relatedFiles,
  type LoadReport,
  type PathFile,
  type ReadOptions,
  type RenderResult,
} from '../viewer';
import { baseName } from '../loaders';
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
// It rejects when that failed (also shown through the 'error' event).
let synced: Promise<unknown> = Promise.resolve();
function applyModel(preview: boolean): Promise<unknown> {
  const p = viewer.setTransferFunction(model.toJSON()).then(() => viewer.render({ preview }));
  p.catch(() => {});
  return p;
}
model.on('change', (e) => {
  if (viewer.loadReport) synced = applyModel(e.detail.interactive);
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
  progressLabel.textContent =
    phase === 'render' && fraction >= 1 ? 'Done' : `${phaseNames[phase]} ${Math.round(fraction * 100)}%`;
});

const errorBox = $('error');
const FAILED = 'Failed (see the message below)';
/** Shows an error; `record` false for one shown already (put back after a restore). */
function showError(err: unknown, record = true): void {
  const e = err instanceof ZSweepError ? err : new ZSweepError('INTERNAL', String(err));
  errorBox.hidden = false;
  errorBox.textContent = `${e.code}: ${e.message}`;
  if (!record) return;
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
  progressLabel.textContent = FAILED;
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
const timeField = $('time-field');
const timeSelect = $<HTMLSelectElement>('time-step');
const cornersField = $('corners-field');
const cornersBox = $<HTMLInputElement>('corners');
/** The loaders' names of quadratic and higher-order volume cells (celltypes.ts). */
const HIGHER_ORDER_3D = /(quadratic|lagrange|bezier).*(tetra|hexahedron|wedge|pyramid)/i;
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
    `Scalar ${r.mesh.scalarName || '(none: constant 0)'}: ${formatNumber(r.scalarRange[0])} .. ${formatNumber(r.scalarRange[1])}`,
    `Parse ${r.parseMs.toFixed(0)} ms, preprocess ${r.preprocessMs.toFixed(0)} ms; ${r.core.boundaryTriangles.toLocaleString('en')} boundary of ${r.core.triangles.toLocaleString('en')} triangles`,
    ...(r.mesh.blocks?.length ? [`${r.mesh.blocks.length} blocks or pieces: ${r.mesh.blocks.join(', ')}`] : []),
    ...r.mesh.conversions,
    ...[...r.mesh.warnings, ...(r.core.warnings ?? [])].map((w) => `Warning: ${w}`),
  ];
  meshInfo.textContent = lines.join('\n');
  scalarSelect.replaceChildren(...r.mesh.availableScalars.map((n) => new Option(n, n, false, n === r.mesh.scalarName)));
  scalarSelect.disabled = r.mesh.availableScalars.length < 2;
  const steps = r.mesh.timeSteps ?? [];
  timeField.hidden = steps.length < 2;
  timeSelect.replaceChildren(
    ...steps.map(
      (t) =>
        new Option(
          `${t.index + 1} of ${steps.length}: t = ${formatNumber(t.time)}`,
          String(t.index),
          false,
          t.index === r.mesh.timeStep,
        ),
    ),
  );
  // Shown for files with higher-order cells, which the loaders subdivide unless told 'corners'.
  cornersField.hidden = !Object.keys(r.mesh.fileCellCounts ?? {}).some((name) => HIGHER_ORDER_3D.test(name));
}

// ---- loading ----
/** What the demo loaded: a URL (a collection's files fetched relative to it), or a file of a
 *  pick, drop or folder with the files it may name. */
type Source = { kind: 'url'; url: string } | { kind: 'file'; main: PathFile; files: PathFile[] };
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

/** How the TF follows a new mesh: a scene's, the default ramp, the range reset to the new data
 *  (another scalar), or kept as it is (another time step or cell conversion). */
type TfMode = { kind: 'scene'; tf: TransferFunctionJSON } | { kind: 'default' } | { kind: 'data-range' } | { kind: 'keep' };

/** The shown state, to put back when a mesh was accepted but could not be shown. */
interface Shown {
  source: Source;
  read: ReadOptions;
  tf: TransferFunctionJSON;
  camera: CameraJSON;
}
function shownState(): Shown | null {
  const report = viewer.loadReport;
  const camera = viewer.camera;
  if (!current || !report || !camera) return null;
  const read: ReadOptions = {
    scalar: report.mesh.scalarName || undefined,
    timeStep: report.mesh.timeStep,
    higherOrder: higherOrder(),
  };
  return { source: current, read, tf: model.toJSON(), camera };
}

const higherOrder = () => (cornersBox.checked ? 'corners' : 'subdivide') as 'corners' | 'subdivide';

/** Loads a mesh; with a scene TF/camera those are used, else defaults for the data (the
 *  current preset, a ramp, optical depth DEFAULT_DEPTH across the diagonal). On failure what
 *  was shown stays: the viewer refuses a file before changing anything, and a mesh it accepted
 *  whose frame then fails is replaced by the previous one again. */
async function loadSource(
  source: Source,
  opts: { tf?: TransferFunctionJSON; camera?: CameraJSON; read?: ReadOptions } = {},
): Promise<LoadReport> {
  clearError();
  // A scene TF goes through a scratch model first, so a bad one fails before the load.
  const scene = opts.tf ? new TransferFunctionModel() : null;
  scene?.setFromJSON(opts.tf);
  const previous = shownState();
  const read = { higherOrder: higherOrder(), ...opts.read };
  const report =
    source.kind === 'url'
      ? await viewer.load(source.url, { ...read, camera: opts.camera })
      : await viewer.load(source.main.file, {
          ...read,
          camera: opts.camera,
          fileName: baseName(source.main.path),
          files: relatedFiles(source.main.path, source.files),
        });
  current = source;
  return show(report, scene ? { kind: 'scene', tf: scene.toJSON() } : { kind: 'default' }, previous);
}

/** Reads the shown file again with other read options (time step, scalar, corners). */
async function reread(read: ReadOptions, tf: TfMode): Promise<LoadReport> {
  clearError();
  const previous = shownState();
  return show(await viewer.reload(read), tf, previous);
}

/** Shows a mesh the viewer accepted: its report, histogram and TF, then the frame. */
async function show(report: LoadReport, tf: TfMode, previous: Shown | null): Promise<LoadReport> {
  try {
    handle.loads++;
    handle.lastLoad = report;
    showMesh(report);
    const range = displayRange(report.scalarRange);
    editor.setHistogram(report.histogram);
    const b = report.bounds;
    const diag = Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]) || 1;
    scale.setBase(1 / diag);
    // Each branch but 'keep' ends in one model change, which sends the TF and asks for the frame.
    model.setDataRange(range, tf.kind === 'data-range');
    if (tf.kind === 'scene') model.setFromJSON(tf.tf);
    else if (tf.kind === 'default')
      model.update({
        range,
        scale: DEFAULT_DEPTH / diag,
        opacity: [
          { x: 0, y: 0 },
          { x: 1, y: 1 },
        ],
      });
    else if (tf.kind === 'keep') synced = applyModel(false);
    await synced;
    return report;
  } catch (err) {
    if (previous) {
      // Put back what was shown (a failure there is reported too), then show the first error again.
      await loadSource(previous.source, { tf: previous.tf, camera: previous.camera, read: previous.read }).catch(() => {});
      showError(err, false);
      progressLabel.textContent = FAILED;
    }
    throw err;
  }
}

async function loadDataset(entry: DatasetEntry): Promise<LoadReport> {
  const [tf, camera] = await Promise.all([
    fetchJSON(`scenes/${entry.id}.tf.json`).catch(() => undefined),
    fetchJSON(`scenes/${entry.id}.camera.json`).catch(() => undefined),
  ]);
  return loadSource(
    { kind: 'url', url: entry.file },
    { tf: tf as TransferFunctionJSON | undefined, camera: camera as CameraJSON | undefined },
  );
}

async function loadUrl(url: string, opts: { tf?: string; camera?: string; scalar?: string } = {}): Promise<LoadReport> {
  const [tf, camera] = await Promise.all([
    opts.tf ? fetchJSON(opts.tf) : undefined,
    opts.camera ? fetchJSON(opts.camera) : undefined,
  ]);
  return loadSource(
    { kind: 'url', url },
    { tf: tf as TransferFunctionJSON, camera: camera as CameraJSON, read: { scalar: opts.scalar } },
  );
}

/** Opens what the user picked or dropped: one mesh file, or a collection with its files. */
function openFiles(files: PathFile[]): void {
  const main = pickMainFile(files);
  if (!main) {
    showError(
      new ZSweepError(
        'UNSUPPORTED_FORMAT',
        `no mesh file among ${files.map((f) => f.path).join(', ') || 'the files given'} (zsweep opens ${MESH_FILE_ACCEPT})`,
      ),
    );
    return;
  }
  loadSource({ kind: 'file', main, files }).catch(() => {}); // shown through the 'error' event
}

const pickedFiles = (input: HTMLInputElement): PathFile[] => {
  const list = [...(input.files ?? [])].map((f) => ({ path: pathOfFile(f), file: f }));
  input.value = '';
  return list;
};
const fileInput = $<HTMLInputElement>('file');
fileInput.accept = MESH_FILE_ACCEPT;
fileInput.addEventListener('change', () => openFiles(pickedFiles(fileInput)));
const folderInput = $<HTMLInputElement>('folder');
folderInput.addEventListener('change', () => openFiles(pickedFiles(folderInput)));

const drop = $('drop-zone');
drop.addEventListener('dragover', (e) => {
  e.preventDefault();
  drop.classList.add('dragging');
});
drop.addEventListener('dragleave', () => drop.classList.remove('dragging'));
drop.addEventListener('drop', (e) => {
  e.preventDefault();
  drop.classList.remove('dragging');
  if (!e.dataTransfer) return;
  // The drop's items are read before its handler returns; folders are walked after.
  droppedFiles(e.dataTransfer).then(openFiles, (err) => showError(err));
});

scalarSelect.addEventListener('change', () => {
  reread({ scalar: scalarSelect.value }, { kind: 'data-range' }).catch(() => {});
});
timeSelect.addEventListener('change', () => {
  reread({ timeStep: Number(timeSelect.value) }, { kind: 'keep' }).catch(() => {});
});
cornersBox.addEventListener('change', () => {
  reread({ higherOrder: higherOrder() }, { kind: 'keep' }).catch(() => {});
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
    await loadUrl(data, {
      tf: params.get('tf') ?? undefined,
      camera: params.get('camera') ?? undefined,
      scalar: params.get('scalar') ?? undefined,
    });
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
