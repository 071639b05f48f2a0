/**
 * What this wrapper and the WASM core must agree on, as this wrapper reads it:
 * the order of the f64 arrays that cross the C ABI (stats, load report,
 * camera), the validation limits and the render-option defaults. The core
 * states the same once (cpp/bindings/wasm_api.cpp's ZS_*_FIELDS tables,
 * cpp/include/zsweep/limits.h, zsweep::RenderOptions) and exports it as JSON
 * (zs_layout_json); renderer.ts refuses a module that differs (layoutMismatch)
 * and tests/wasm/abi-layout.test.ts compares them in CI. validate.ts checks
 * with these LIMITS before anything crosses, so JS and C++ refuse the same input.
 */

/** zs_abi_version: the functions' parameters. */
export const ABI_VERSION = 4;

export const STATS_LAYOUT = [
  'preprocessMs',
  'renderMs',
  'sortMs',
  'orderReused',
  'facesProjected',
  'intersections',
  'maxListLength',
  'thresholdDoublings',
  'finalK',
  'compositingPasses',
  'cellsKept',
  'cellsTotal',
  'insertionDepth0',
  'insertionDepth1',
  'insertionDepth2',
  'insertionDepth3',
  'peakMemoryBytes',
  'cellsSkippedInvisible',
  'cellsSkippedOffscreen',
  'facesSkippedInvisible',
  'threadsUsed',
  'collectMs',
  'binMs',
  'tilesMs',
] as const;

export const LOAD_REPORT_LAYOUT = [
  'points',
  'cells',
  'tetra',
  'pyramids',
  'wedges',
  'hexahedra',
  'invertedCellsReordered',
  'zeroVolumeCells',
  'collapsedTrianglesDropped',
  'triangles',
  'boundaryTriangles',
  'boundaryVertices',
  'cellsKept',
  'preprocessMs',
  'cellsVolume',
  'enclosedVolume',
] as const;

export const CAMERA_LAYOUT = [
  'eyeX',
  'eyeY',
  'eyeZ',
  'targetX',
  'targetY',
  'targetZ',
  'upX',
  'upY',
  'upZ',
  'projection',
  'height',
  'fovy',
] as const;

/** The core's limits (cpp/include/zsweep/limits.h, the README's "Limits"). */
export const LIMITS = {
  maxCoordinate: 1e100,
  maxTransferFunctionPoints: 4096,
  minFovyDegrees: 1e-6,
  maxFovyDegrees: 180,
  minUpSine: 1e-12,
  minOrthoPixel: 1e-12,
  maxImageSize: 16384,
  maxInitialK: 1048576,
  maxThreads: 64,
} as const;

/** zsweep::RenderOptions' defaults in the ABI's terms (integrator 0 = exact). */
export const OPTION_DEFAULTS = {
  width: 512,
  height: 512,
  integrator: 0,
  backgroundR: 0,
  backgroundG: 0,
  backgroundB: 0,
  initialK: 32,
  reuseOrder: 1,
  threads: 1,
  skipInvisible: 1,
  memoryBudgetBytes: 0,
} as const;

/** What zs_layout_json returns. */
export interface CoreLayout {
  abiVersion: number;
  stats: string[];
  loadReport: string[];
  camera: string[];
  limits: Record<string, number>;
  defaults: Record<string, number>;
}

/** This wrapper's side of CoreLayout. */
export const WRAPPER_LAYOUT: CoreLayout = {
  abiVersion: ABI_VERSION,
  stats: [...STATS_LAYOUT],
  loadReport: [...LOAD_REPORT_LAYOUT],
  camera: [...CAMERA_LAYOUT],
  limits: { ...LIMITS },
  defaults: { ...OPTION_DEFAULTS },
};

/** Index of each name in a layout. */
export function fieldIndex<T extends string>(names: readonly T[]): Record<T, number> {
  return Object.fromEntries(names.map((n, i) => [n, i])) as Record<T, number>;
}

/** null when the module's layout is this wrapper's, else the first difference. */
export function layoutMismatch(core: CoreLayout): string | null {
  const w = WRAPPER_LAYOUT;
  if (core.abiVersion !== w.abiVersion) return `ABI version ${core.abiVersion}, expected ${w.abiVersion}`;
  for (const key of ['stats', 'loadReport', 'camera'] as const) {
    const a = core[key] ?? [];
    const b = w[key];
    for (let i = 0; i < Math.max(a.length, b.length); i++) {
      if (a[i] !== b[i]) return `${key}[${i}] is ${a[i] ?? 'missing'}, expected ${b[i] ?? 'nothing'}`;
    }
  }
  for (const key of ['limits', 'defaults'] as const) {
    const a = core[key] ?? {};
    const b = w[key];
    for (const name of new Set([...Object.keys(a), ...Object.keys(b)])) {
      if (a[name] !== b[name]) return `${key}.${name} is ${a[name] ?? 'missing'}, expected ${b[name] ?? 'nothing'}`;
    }
  }
  return null;
}
