/**
 * The scalar the core renders, from the file's data arrays. Every array is offered under
 * ParaView's names: a one-component array by its name; a vector or tensor as
 * "NAME (Magnitude)" and its components "NAME (X)", "(Y)", "(Z)" (3 components),
 * "(XX)" ... (6: symmetric tensor, 9: tensor) or "(0)", "(1)", ... (other counts). A name
 * used by a point and a cell array gets " (point)" / " (cell)" appended to each label.
 * Default: the first one-component point array, else the magnitude of the first vector point
 * array, else the first cell array (averaged to points), else a constant 0 (reported).
 * Cell data is averaged to points as ParaView's Cell Data to Point Data does: the mean over the
 * file cells around a point, each counted once. Derived points (centroids, face centres) get,
 * of point data, the weighted mean of their file points; of cell data, the mean over the file
 * cells around them too (a centroid: its cell's value).
 */
import { ZSweepError } from '../core/errors';
import type { LinearCells } from './cells';
import { vertexStarts } from './celltypes';
import type { NumArray, ScalarArrayInfo } from './mesh';

export interface ArrayReport {
  name: string;
  association: 'point' | 'cell';
  components: number;
  /** Range of the array's values (of its magnitude if it has several components), if asked for. */
  range?: [number, number];
}

interface Choice {
  array: ScalarArrayInfo;
  /** -1: magnitude; otherwise the component. */
  component: number;
  label: string;
}

const COMPONENT_NAMES: Record<number, string[]> = {
  2: ['X', 'Y'],
  3: ['X', 'Y', 'Z'],
  6: ['XX', 'YY', 'ZZ', 'XY', 'YZ', 'XZ'],
  9: ['XX', 'XY', 'XZ', 'YX', 'YY', 'YZ', 'ZX', 'ZY', 'ZZ'],
};

/** Most components an array may have (VTK's readers have no limit; ParaView lists them all). */
export const MAX_COMPONENTS = 1024;

function componentsOf(a: ScalarArrayInfo): number {
  const n = a.components ?? 1;
  if (!Number.isInteger(n) || n < 1 || n > MAX_COMPONENTS) {
    throw new ZSweepError('UNSUPPORTED_FORMAT', `array '${a.name}' has ${n} components; zsweep reads 1 to ${MAX_COMPONENTS}`);
  }
  return n;
}

/** Every choice the file offers, in file order, with its label. */
export function scalarChoices(arrays: ScalarArrayInfo[]): Choice[] {
  const assocs = new Map<string, Set<string>>();
  for (const a of arrays) {
    let s = assocs.get(a.name);
    if (!s) assocs.set(a.name, (s = new Set()));
    s.add(a.association);
  }
  const out: Choice[] = [];
  for (const a of arrays) {
    const suffix = (assocs.get(a.name)?.size ?? 0) > 1 ? ` (${a.association})` : '';
    const n = componentsOf(a);
    if (n === 1) {
      out.push({ array: a, component: 0, label: a.name + suffix });
      continue;
    }
    out.push({ array: a, component: -1, label: `${a.name} (Magnitude)${suffix}` });
    const names = COMPONENT_NAMES[n];
    for (let k = 0; k < n; k++) out.push({ array: a, component: k, label: `${a.name} (${names ? names[k] : k})${suffix}` });
  }
  return out;
}

function defaultChoice(choices: Choice[]): Choice | undefined {
  return (
    choices.find((c) => c.array.association === 'point' && componentsOf(c.array) === 1) ??
    choices.find((c) => c.array.association === 'point' && c.component === -1) ??
    choices.find((c) => c.array.association === 'cell' && componentsOf(c.array) === 1) ??
    choices.find((c) => c.array.association === 'cell' && c.component === -1)
  );
}

function findChoice(choices: Choice[], wanted: string): Choice {
  const exact = choices.find((c) => c.label === wanted);
  if (exact) return exact;
  // A plain name of an array that also has a cell twin: the point array; "NAME (point)" / "(cell)".
  const m = /^(.*) \((point|cell)\)$/.exec(wanted);
  const found =
    choices.find(
      (c) => c.array.name === wanted && c.array.association === 'point' && (componentsOf(c.array) === 1 || c.component === -1),
    ) ??
    choices.find((c) => c.array.name === wanted && (componentsOf(c.array) === 1 || c.component === -1)) ??
    (m
      ? choices.find(
          (c) =>
            c.label === m[1] ||
            (c.array.name === m[1] && c.array.association === m[2] && (componentsOf(c.array) === 1 || c.component === -1)),
        )
      : undefined);
  if (found) return found;
  const list = choices.length ? choices.map((c) => `'${c.label}'`).join(', ') : 'none (the file has no data arrays)';
  throw new ZSweepError('INVALID_ARGUMENT', `no scalar named '${wanted}' in this file; available: ${list}`);
}

/** One value per tuple: the component, or the magnitude. */
function tupleValues(values: NumArray, ncomp: number, component: number, tuples: number, label: string): Float64Array {
  if (values.length !== tuples * ncomp) {
    throw new ZSweepError(
      'INVALID_MESH',
      `array '${label}' has ${values.length} values for ${tuples} tuples of ${ncomp} components`,
    );
  }
  const out = new Float64Array(tuples);
  if (component >= 0) {
    for (let i = 0; i < tuples; i++) out[i] = values[i * ncomp + component];
  } else {
    for (let i = 0; i < tuples; i++) {
      let s = 0;
      for (let k = 0; k < ncomp; k++) {
        const v = values[i * ncomp + k];
        s += v * v;
      }
      out[i] = Math.sqrt(s);
    }
  }
  return out;
}

export interface ScalarContext {
  nFilePoints: number;
  nFileCells: number;
  lin: LinearCells;
  /** File point, then derived point, to output point (-1: unused). */
  map: Int32Array;
  npoints: number;
  /** Compute each array's range for the report. */
  ranges?: boolean;
  /** ParsedMesh.noArrays: why there is no array, for the warning. */
  noArrays?: string;
}

export interface ScalarResult {
  values: Float32Array;
  name: string;
  labels: string[];
  arrays: ArrayReport[];
  warnings: string[];
  conversions: string[];
}

function toFloat32(v: number, label: string, where: string): number {
  const f = Math.fround(v);
  if (!Number.isFinite(f)) {
    if (Number.isFinite(v))
      throw new ZSweepError('INVALID_MESH', `scalar '${label}' at ${where} is ${v}, outside the float32 range`);
    throw new ZSweepError('INVALID_MESH', `scalar '${label}' at ${where} is ${v}`);
  }
  return f;
}

export function computeScalars(arrays: ScalarArrayInfo[], wanted: string | undefined, ctx: ScalarContext): ScalarResult {
  const choices = scalarChoices(arrays);
  const labels = choices.map((c) => c.label);
  const warnings: string[] = [];
  const conversions: string[] = [];
  const report: ArrayReport[] = arrays.map((a) => ({ name: a.name, association: a.association, components: componentsOf(a) }));
  const values = new Float32Array(ctx.npoints);
  const choice = wanted === undefined ? defaultChoice(choices) : findChoice(choices, wanted);
  if (!choice) {
    warnings.push(
      `${ctx.noArrays ?? 'the file has no data array'}: the mesh renders with the constant scalar 0, so the transfer function shows its shape`,
    );
    return { values, name: '', labels, arrays: report, warnings, conversions };
  }
  const { array, component, label } = choice;
  const ncomp = componentsOf(array);
  const { lin, map, nFilePoints } = ctx;
  const nDerived = lin.derived.offsets.length - 1;
  if (array.association === 'point') {
    const v = tupleValues(array.read(), ncomp, component, nFilePoints, label);
    for (let i = 0; i < nFilePoints; i++) {
      const o = map[i];
      if (o >= 0) values[o] = toFloat32(v[i], label, `point ${i}`);
    }
    const { offsets, ids, weights } = lin.derived;
    for (let d = 0; d < nDerived; d++) {
      const o = map[nFilePoints + d];
      if (o < 0) continue;
      let s = 0;
      for (let k = offsets[d]; k < offsets[d + 1]; k++) s += weights[k] * v[ids[k]];
      values[o] = toFloat32(s, label, `a point made by subdivision`);
    }
  } else {
    const v = tupleValues(array.read(), ncomp, component, ctx.nFileCells, label);
    const sum = new Float64Array(ctx.npoints);
    const cnt = new Uint32Array(ctx.npoints);
    // Each file cell counts once per point, however many pieces it became (ParaView counts
    // file cells). A cell's pieces are contiguous, so the last cell seen at a point suffices.
    const last = new Int32Array(ctx.npoints).fill(-1);
    const conn = lin.connectivity;
    const starts = vertexStarts(lin.cellTypes);
    for (let c = 0; c < lin.cellTypes.length; c++) {
      const src = lin.sourceCell[c];
      const x = v[src];
      if (!Number.isFinite(x)) throw new ZSweepError('INVALID_MESH', `cell scalar '${label}' at cell ${src} is ${x}`);
      for (let w = starts[c]; w < starts[c + 1]; w++) {
        const q = conn[w];
        if (last[q] === src) continue;
        last[q] = src;
        sum[q] += x;
        cnt[q]++;
      }
    }
    for (let i = 0; i < ctx.npoints; i++) if (cnt[i] > 0) values[i] = toFloat32(sum[i] / cnt[i], label, `point ${i} (averaged)`);
    conversions.push(
      `cell scalar '${label}' averaged to points (mean of the cells around each point, as ParaView's Cell Data to Point Data)`,
    );
  }
  if (ctx.ranges) {
    for (let i = 0; i < arrays.length; i++) {
      const a = arrays[i];
      const n = componentsOf(a);
      const tuples = a.association === 'point' ? nFilePoints : ctx.nFileCells;
      const t = tupleValues(a.read(), n, n === 1 ? 0 : -1, tuples, a.name);
      let lo = Infinity;
      let hi = -Infinity;
      for (let k = 0; k < t.length; k++) {
        if (t[k] < lo) lo = t[k];
        if (t[k] > hi) hi = t[k];
      }
      report[i].range = [lo, hi];
    }
  }
  return { values, name: label, labels, arrays: report, warnings, conversions };
}
