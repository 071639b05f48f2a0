/** The state the transfer-function widgets edit together: a colour map and an opacity
 *  curve over a scalar range, and an extinction scale. It turns into the contract's
 *  JSON ({"points": [[s, r, g, b, tau], ...], "scale": x}) and back. */
import type { TransferFunctionJSON } from '../core/types';
import { parseTransferFunction } from '../core/validate';
import { ZSweepError } from '../core/errors';
import { PRESETS, findPreset, type ColorPoint } from './colormaps';

export interface OpacityPoint {
  /** Position in [0, 1] over the scalar range. */
  x: number;
  /** Extinction relative to the scale, in [0, 1]: tau = y * scale. */
  y: number;
}

/** Editor state stored next to the contract's keys in a saved TF, so the file reopens with
 *  its preset and curve (the core ignores unknown keys; the points stay authoritative). */
export interface EditorState {
  preset: string | null;
  range: [number, number];
  opacity: [number, number][];
}

export type TransferFunctionWithEditor = TransferFunctionJSON & { editor?: EditorState };

export interface ModelChange {
  /** True while the user is still dragging (a preview frame is enough). */
  interactive: boolean;
  /** What changed, for widgets that only draw part of the model. */
  what: 'colors' | 'opacity' | 'range' | 'scale' | 'all';
}

export interface ModelEventMap {
  change: CustomEvent<ModelChange>;
}

const clamp01 = (v: number) => Math.min(1, Math.max(0, v));

/** Value of a piecewise-linear function given by sorted (x, v) at x. A run of points with
 *  equal x is a step: `side` 'left' takes the first of them, 'right' the last (the contract's
 *  "the later point holds"). Constant beyond the ends. */
function evaluate<T>(
  pts: readonly T[],
  xOf: (p: T) => number,
  vOf: (p: T) => number[],
  x: number,
  side: 'left' | 'right',
): number[] {
  const n = pts.length;
  if (x <= xOf(pts[0]) && side === 'left') return vOf(pts[0]);
  if (x < xOf(pts[0])) return vOf(pts[0]);
  if (x >= xOf(pts[n - 1]) && side === 'right') return vOf(pts[n - 1]);
  if (x > xOf(pts[n - 1])) return vOf(pts[n - 1]);
  // Points exactly at x decide; otherwise interpolate inside the bracketing segment.
  let first = -1;
  let last = -1;
  for (let i = 0; i < n; i++) {
    if (xOf(pts[i]) === x) {
      if (first < 0) first = i;
      last = i;
    }
  }
  if (first >= 0) return vOf(pts[side === 'left' ? first : last]);
  let i = 1;
  while (xOf(pts[i]) < x) i++;
  const a = pts[i - 1];
  const b = pts[i];
  const t = (x - xOf(a)) / (xOf(b) - xOf(a));
  const va = vOf(a);
  const vb = vOf(b);
  return va.map((v, k) => v + (vb[k] - v) * t);
}

export const colorAt = (colors: readonly ColorPoint[], x: number, side: 'left' | 'right' = 'right'): [number, number, number] =>
  evaluate(
    colors,
    (p) => p.x,
    (p) => [p.r, p.g, p.b],
    x,
    side,
  ) as [number, number, number];

export const opacityAt = (opacity: readonly OpacityPoint[], x: number, side: 'left' | 'right' = 'right'): number =>
  evaluate(
    opacity,
    (p) => p.x,
    (p) => [p.y],
    x,
    side,
  )[0];

export class TransferFunctionModel extends EventTarget {
  private _range: [number, number] = [0, 1];
  private _dataRange: [number, number] | null = null;
  private _colors: ColorPoint[];
  private _opacity: OpacityPoint[];
  private _scale = 1;
  private _preset: string | null;

  constructor(init: { preset?: string; opacity?: OpacityPoint[]; range?: [number, number]; scale?: number } = {}) {
    super();
    const preset = findPreset(init.preset ?? 'Cool to Warm') ?? PRESETS[0];
    this._preset = preset.name;
    this._colors = preset.points.map((p) => ({ ...p }));
    this._opacity = normalizeOpacity(
      init.opacity ?? [
        { x: 0, y: 0 },
        { x: 1, y: 1 },
      ],
    );
    if (init.range) this._range = checkRange(init.range);
    if (init.scale !== undefined) this._scale = checkScale(init.scale);
  }

  on<K extends keyof ModelEventMap>(type: K, listener: (e: ModelEventMap[K]) => void): () => void {
    const l = listener as EventListener;
    this.addEventListener(type, l);
    return () => this.removeEventListener(type, l);
  }

  get range(): [number, number] {
    return [...this._range];
  }
  get dataRange(): [number, number] | null {
    return this._dataRange && [...this._dataRange];
  }
  get colors(): ColorPoint[] {
    return this._colors.map((p) => ({ ...p }));
  }
  get opacity(): OpacityPoint[] {
    return this._opacity.map((p) => ({ ...p }));
  }
  get scale(): number {
    return this._scale;
  }
  /** The preset the colours came from, or null after loading custom colours. */
  get preset(): string | null {
    return this._preset;
  }

  /** The scalar value at x in [0, 1] of the range, and back. */
  scalarAt(x: number): number {
    return this._range[0] + x * (this._range[1] - this._range[0]);
  }
  xOf(s: number): number {
    return (s - this._range[0]) / (this._range[1] - this._range[0]);
  }

  setPreset(name: string): void {
    const p = findPreset(name);
    if (!p) throw new ZSweepError('INVALID_ARGUMENT', `unknown colour map preset "${name}"`);
    this._preset = p.name;
    this._colors = p.points.map((q) => ({ ...q }));
    this.changed('colors', false);
  }

  setRange(lo: number, hi: number, interactive = false): void {
    this._range = checkRange([lo, hi]);
    this.changed('range', interactive);
  }

  /** The data's scalar range, which resetRange returns to; `reset` also applies it. */
  setDataRange(range: [number, number], reset = true): void {
    this._dataRange = checkRange(range);
    if (reset) this.setRange(this._dataRange[0], this._dataRange[1]);
  }

  resetRange(): void {
    if (this._dataRange) this.setRange(this._dataRange[0], this._dataRange[1]);
  }

  setScale(scale: number, interactive = false): void {
    this._scale = checkScale(scale);
    this.changed('scale', interactive);
  }

  /** Replaces the opacity curve; points are clamped to [0, 1] and kept in x order. */
  setOpacity(points: readonly OpacityPoint[], interactive = false): void {
    this._opacity = normalizeOpacity(points);
    this.changed('opacity', interactive);
  }

  /** Adds a point (clamped) and returns its index. */
  addOpacityPoint(x: number, y: number): number {
    const p = { x: clamp01(x), y: clamp01(y) };
    let i = 0;
    while (i < this._opacity.length && this._opacity[i].x <= p.x) i++;
    this._opacity.splice(i, 0, p);
    this.changed('opacity', false);
    return i;
  }

  /** Moves point i, kept between its neighbours so the order (and any step) is preserved. */
  moveOpacityPoint(i: number, x: number, y: number, interactive = false): void {
    const pts = this._opacity;
    if (i < 0 || i >= pts.length) return;
    const lo = i > 0 ? pts[i - 1].x : 0;
    const hi = i < pts.length - 1 ? pts[i + 1].x : 1;
    pts[i] = { x: Math.min(hi, Math.max(lo, x)), y: clamp01(y) };
    this.changed('opacity', interactive);
  }

  /** Removes point i unless it is the last one left; returns whether it did. */
  removeOpacityPoint(i: number): boolean {
    if (this._opacity.length <= 1 || i < 0 || i >= this._opacity.length) return false;
    this._opacity.splice(i, 1);
    this.changed('opacity', false);
    return true;
  }

  /** Sets several parts at once with one change event (e.g. the defaults for a new mesh). */
  update(parts: { preset?: string; opacity?: readonly OpacityPoint[]; range?: [number, number]; scale?: number }): void {
    const preset = parts.preset === undefined ? undefined : findPreset(parts.preset);
    if (parts.preset !== undefined && !preset)
      throw new ZSweepError('INVALID_ARGUMENT', `unknown colour map preset "${parts.preset}"`);
    const range = parts.range && checkRange(parts.range);
    const scale = parts.scale === undefined ? undefined : checkScale(parts.scale);
    if (parts.opacity && parts.opacity.length === 0)
      throw new ZSweepError('INVALID_ARGUMENT', 'the opacity curve needs at least one point');
    if (preset) {
      this._preset = preset.name;
      this._colors = preset.points.map((q) => ({ ...q }));
    }
    if (parts.opacity) this._opacity = normalizeOpacity(parts.opacity);
    if (range) this._range = range;
    if (scale !== undefined) this._scale = scale;
    this.changed('all', false);
  }

  /** Ends an interactive edit: listeners get one non-interactive change. */
  commit(what: ModelChange['what'] = 'all'): void {
    this.changed(what, false);
  }

  /** The contract's JSON: one point wherever the colour map or the opacity curve bends
   *  (two where either steps), so both stay exactly piecewise linear. */
  toJSON(): TransferFunctionWithEditor {
    const xs = [...new Set([...this._colors.map((p) => p.x), ...this._opacity.map((p) => p.x)])].sort((a, b) => a - b);
    const points: TransferFunctionJSON['points'] = [];
    const round = (v: number) => Math.round(v * 1e9) / 1e9; // keeps saved files readable
    for (const x of xs) {
      const s = this.scalarAt(x);
      const cl = colorAt(this._colors, x, 'left');
      const cr = colorAt(this._colors, x, 'right');
      const ol = opacityAt(this._opacity, x, 'left');
      const or = opacityAt(this._opacity, x, 'right');
      if (cl.some((v, k) => v !== cr[k]) || ol !== or)
        points.push([s, ...cl.map(round), round(ol)] as [number, number, number, number, number]);
      points.push([s, ...cr.map(round), round(or)] as [number, number, number, number, number]);
    }
    const editor: EditorState = {
      preset: this._preset,
      range: [...this._range],
      opacity: this._opacity.map((p) => [p.x, p.y]),
    };
    return { points, scale: this._scale, editor };
  }

  /** Takes a contract TF (validated): its s span becomes the range, its largest tau the
   *  scale, and its colours a custom map. */
  setFromJSON(json: unknown): void {
    const tf = parseTransferFunction(json);
    if (this.restoreEditor(json, tf)) return;
    const ss = tf.points.map((p) => p[0]);
    let lo = ss[0];
    let hi = ss[ss.length - 1];
    if (!(hi > lo)) {
      lo -= 0.5;
      hi += 0.5;
    }
    const maxTau = Math.max(...tf.points.map((p) => p[4]));
    const x = (s: number) => (s - lo) / (hi - lo);
    this._range = [lo, hi];
    this._colors = tf.points.map(([s, r, g, b]) => ({ x: x(s), r, g, b }));
    this._opacity = tf.points.map(([s, , , , tau]) => ({ x: x(s), y: maxTau > 0 ? tau / maxTau : 0 }));
    this._scale = (tf.scale ?? 1) * (maxTau > 0 ? maxTau : 1);
    this._preset = null;
    this.changed('all', false);
  }

  /** Reopens the preset and curve saved in json.editor when they still give json's points. */
  private restoreEditor(json: unknown, tf: TransferFunctionJSON): boolean {
    const e = (json as { editor?: Partial<EditorState> }).editor;
    if (!e || typeof e !== 'object' || typeof e.preset !== 'string' || !Array.isArray(e.opacity) || !Array.isArray(e.range))
      return false;
    const preset = findPreset(e.preset);
    if (!preset || e.opacity.length === 0) return false;
    const candidate = new TransferFunctionModel({
      preset: preset.name,
      opacity: e.opacity.map(([x, y]) => ({ x: Number(x), y: Number(y) })),
      scale: tf.scale ?? 1,
    });
    try {
      candidate._range = checkRange(e.range);
    } catch {
      return false;
    }
    const got = candidate.toJSON().points;
    const same =
      got.length === tf.points.length &&
      got.every((p, i) => p.every((v, k) => Math.abs(v - tf.points[i][k]) <= 1e-6 * Math.max(1, Math.abs(v))));
    if (!same) return false;
    this._preset = candidate._preset;
    this._colors = candidate._colors;
    this._opacity = candidate._opacity;
    this._range = candidate._range;
    this._scale = candidate._scale;
    this.changed('all', false);
    return true;
  }

  private changed(what: ModelChange['what'], interactive: boolean): void {
    this.dispatchEvent(new CustomEvent<ModelChange>('change', { detail: { what, interactive } }));
  }
}

/** Clamped to [0, 1] and sorted by x (stable, so equal x keep their order: a step). */
function normalizeOpacity(points: readonly OpacityPoint[]): OpacityPoint[] {
  if (points.length === 0) throw new ZSweepError('INVALID_ARGUMENT', 'the opacity curve needs at least one point');
  return points.map((p) => ({ x: clamp01(p.x), y: clamp01(p.y) })).sort((a, b) => a.x - b.x);
}

function checkRange([lo, hi]: readonly number[]): [number, number] {
  if (!Number.isFinite(lo) || !Number.isFinite(hi) || !(hi > lo)) {
    throw new ZSweepError('INVALID_ARGUMENT', `the scalar range needs finite min < max, got [${lo}, ${hi}]`);
  }
  return [lo, hi];
}

function checkScale(scale: number): number {
  if (!Number.isFinite(scale) || scale < 0)
    throw new ZSweepError('INVALID_ARGUMENT', `the opacity scale must be finite and >= 0, got ${scale}`);
  return scale;
}
