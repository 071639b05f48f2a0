/** Opacity-curve editor: the curve drawn on a canvas over a histogram of the scalar, the
 *  colour map as a strip below. Click adds a point, drag moves it, double-click or
 *  Delete/Backspace removes it. Keyboard: Tab / Shift+Tab select the next / previous point
 *  (then leave the editor), arrows move it (Shift: 10x), Home/End pick the ends,
 *  Insert or + adds a point after the selected one. */
import type { TransferFunctionModel } from './tf-model';
import { colorAt, opacityAt } from './tf-model';

export interface HistogramData {
  counts: readonly number[];
  range: readonly [number, number];
}

export interface OpacityEditorOptions {
  width?: number;
  height?: number;
  /** Accessible name of the editor. */
  label?: string;
}

const PAD = { left: 8, right: 8, top: 8, bottom: 26 };
const STRIP = 10; // colour strip height, inside the bottom padding
const HIT_RADIUS = 8;
const KEY_STEP = 0.01;

let nextEditorId = 1;

export class OpacityEditor {
  readonly element: HTMLDivElement;
  readonly canvas: HTMLCanvasElement;
  private readonly status: HTMLDivElement;
  private readonly ctx: CanvasRenderingContext2D;
  private hist: HistogramData | null = null;
  private selectedIndex = -1;
  private drag: { index: number; pointerId: number } | null = null;
  private readonly off: () => void;

  constructor(
    private readonly model: TransferFunctionModel,
    opts: OpacityEditorOptions = {},
  ) {
    const id = `zs-opacity-editor-${nextEditorId++}`;
    this.element = document.createElement('div');
    this.element.className = 'zs-opacity-editor';
    this.canvas = document.createElement('canvas');
    const dpr = Math.max(1, Math.round(globalThis.devicePixelRatio || 1));
    const w = opts.width ?? 320;
    const h = opts.height ?? 160;
    this.canvas.width = w * dpr;
    this.canvas.height = h * dpr;
    this.canvas.style.width = `${w}px`;
    this.canvas.style.height = `${h}px`;
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('role', 'application');
    this.canvas.setAttribute('aria-roledescription', 'opacity curve editor');
    this.canvas.setAttribute('aria-label', opts.label ?? 'Opacity transfer function');
    this.canvas.setAttribute('aria-describedby', `${id}-status ${id}-help`);
    this.canvas.className = 'zs-opacity-canvas';
    const help = document.createElement('p');
    help.id = `${id}-help`;
    help.className = 'zs-help';
    help.textContent =
      'Click to add a point, drag to move, double-click or Delete to remove. Keys: Tab selects, arrows move, Insert adds.';
    this.status = document.createElement('div');
    this.status.id = `${id}-status`;
    this.status.className = 'zs-status';
    this.status.setAttribute('aria-live', 'polite');
    this.element.append(this.canvas, this.status, help);
    this.ctx = this.canvas.getContext('2d')!;
    this.ctx.scale(dpr, dpr);

    this.canvas.addEventListener('pointerdown', (e) => this.onDown(e));
    this.canvas.addEventListener('pointermove', (e) => this.onMove(e));
    this.canvas.addEventListener('pointerup', (e) => this.onUp(e));
    this.canvas.addEventListener('pointercancel', (e) => this.onUp(e));
    this.canvas.addEventListener('dblclick', (e) => this.onDoubleClick(e));
    this.canvas.addEventListener('keydown', (e) => this.onKey(e));
    this.canvas.addEventListener('focus', () => {
      if (this.selectedIndex < 0) this.select(0);
      this.draw();
    });
    this.canvas.addEventListener('blur', () => this.draw());
    this.off = model.on('change', () => {
      if (this.selectedIndex >= this.model.opacity.length) this.selectedIndex = this.model.opacity.length - 1;
      this.draw();
    });
    this.draw();
  }

  /** The histogram drawn behind the curve (counts over its own scalar range). */
  setHistogram(h: HistogramData | null): void {
    this.hist = h;
    this.draw();
  }

  get selected(): number {
    return this.selectedIndex;
  }

  dispose(): void {
    this.off();
    this.element.remove();
  }

  // ---- geometry ----

  private get plotWidth(): number {
    return parseFloat(this.canvas.style.width) - PAD.left - PAD.right;
  }
  private get plotHeight(): number {
    return parseFloat(this.canvas.style.height) - PAD.top - PAD.bottom;
  }
  private toPx(x: number, y: number): [number, number] {
    return [PAD.left + x * this.plotWidth, PAD.top + (1 - y) * this.plotHeight];
  }
  private fromEvent(e: MouseEvent): [number, number] {
    const r = this.canvas.getBoundingClientRect();
    const px = ((e.clientX - r.left) * parseFloat(this.canvas.style.width)) / r.width;
    const py = ((e.clientY - r.top) * parseFloat(this.canvas.style.height)) / r.height;
    return [(px - PAD.left) / this.plotWidth, 1 - (py - PAD.top) / this.plotHeight];
  }
  private hit(e: MouseEvent): number {
    const r = this.canvas.getBoundingClientRect();
    const px = ((e.clientX - r.left) * parseFloat(this.canvas.style.width)) / r.width;
    const py = ((e.clientY - r.top) * parseFloat(this.canvas.style.height)) / r.height;
    let best = -1;
    let bestD = HIT_RADIUS;
    this.model.opacity.forEach((p, i) => {
      const [x, y] = this.toPx(p.x, p.y);
      const d = Math.hypot(x - px, y - py);
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    });
    return best;
  }

  // ---- input ----

  private onDown(e: PointerEvent): void {
    if (e.button !== 0) return;
    e.preventDefault();
    this.canvas.focus({ preventScroll: true });
    let i = this.hit(e);
    if (i < 0) {
      const [x, y] = this.fromEvent(e);
      i = this.model.addOpacityPoint(x, y);
    }
    this.select(i);
    this.drag = { index: i, pointerId: e.pointerId };
    try {
      this.canvas.setPointerCapture(e.pointerId);
    } catch {
      // a synthetic or already released pointer cannot be captured
    }
  }

  private onMove(e: PointerEvent): void {
    if (!this.drag || e.pointerId !== this.drag.pointerId) {
      this.canvas.style.cursor = this.hit(e) >= 0 ? 'grab' : 'crosshair';
      return;
    }
    const [x, y] = this.fromEvent(e);
    this.model.moveOpacityPoint(this.drag.index, x, y, true);
    this.announce();
  }

  private onUp(e: PointerEvent): void {
    if (!this.drag || e.pointerId !== this.drag.pointerId) return;
    this.drag = null;
    this.model.commit('opacity');
  }

  private onDoubleClick(e: MouseEvent): void {
    const i = this.hit(e);
    if (i >= 0) this.remove(i);
  }

  private onKey(e: KeyboardEvent): void {
    const n = this.model.opacity.length;
    const i = this.selectedIndex;
    const step = e.shiftKey ? KEY_STEP * 10 : KEY_STEP;
    const move = (dx: number, dy: number) => {
      if (i < 0) return;
      const p = this.model.opacity[i];
      this.model.moveOpacityPoint(i, p.x + dx, p.y + dy);
      this.announce();
    };
    switch (e.key) {
      case 'Tab': {
        // Walk the points; past either end, let the focus leave the editor.
        const next = i + (e.shiftKey ? -1 : 1);
        if (next < 0 || next >= n) return;
        e.preventDefault();
        this.select(next);
        return;
      }
      case 'ArrowLeft':
        move(-step, 0);
        break;
      case 'ArrowRight':
        move(step, 0);
        break;
      case 'ArrowUp':
        move(0, step);
        break;
      case 'ArrowDown':
        move(0, -step);
        break;
      case 'Home':
        this.select(0);
        break;
      case 'End':
        this.select(n - 1);
        break;
      case 'Delete':
      case 'Backspace':
        if (i >= 0) this.remove(i);
        break;
      case 'Insert':
      case '+': {
        const pts = this.model.opacity;
        const a = pts[Math.max(0, i)];
        const b = pts[Math.min(n - 1, Math.max(0, i) + 1)];
        const x = a === b ? Math.min(1, a.x + 0.05) : (a.x + b.x) / 2;
        this.select(this.model.addOpacityPoint(x, opacityAt(pts, x)));
        break;
      }
      default:
        return;
    }
    e.preventDefault();
  }

  private remove(i: number): void {
    if (this.model.removeOpacityPoint(i)) this.select(Math.min(i, this.model.opacity.length - 1));
    else this.status.textContent = 'The curve needs at least one point.';
  }

  private select(i: number): void {
    this.selectedIndex = i;
    this.draw();
    this.announce();
  }

  private announce(): void {
    const pts = this.model.opacity;
    const p = pts[this.selectedIndex];
    if (!p) return;
    const s = this.model.scalarAt(p.x);
    this.status.textContent = `Point ${this.selectedIndex + 1} of ${pts.length}: scalar ${formatNumber(s)}, opacity ${p.y.toFixed(2)}`;
  }

  // ---- drawing ----

  draw(): void {
    const ctx = this.ctx;
    const W = parseFloat(this.canvas.style.width);
    const H = parseFloat(this.canvas.style.height);
    const pw = this.plotWidth;
    const ph = this.plotHeight;
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = '#16181d';
    ctx.fillRect(0, 0, W, H);

    // Histogram, log counts, mapped from its own range onto the model's range.
    if (this.hist && this.hist.counts.length) {
      const { counts, range } = this.hist;
      const maxLog = Math.log1p(Math.max(...counts));
      const binW = (range[1] - range[0]) / counts.length;
      ctx.fillStyle = '#3a3f4b';
      counts.forEach((c, k) => {
        if (!c || !maxLog) return;
        const x0 = this.model.xOf(range[0] + k * binW);
        const x1 = this.model.xOf(range[0] + (k + 1) * binW);
        if (x1 < 0 || x0 > 1) return;
        const hgt = (Math.log1p(c) / maxLog) * ph;
        const a = PAD.left + Math.max(0, x0) * pw;
        const b = PAD.left + Math.min(1, x1) * pw;
        ctx.fillRect(a, PAD.top + ph - hgt, Math.max(1, b - a), hgt);
      });
    }

    // Colour strip under the plot.
    const colors = this.model.colors;
    const stripY = PAD.top + ph + 6;
    for (let px = 0; px < pw; px++) {
      const [r, g, b] = colorAt(colors, (px + 0.5) / pw);
      ctx.fillStyle = `rgb(${Math.round(r * 255)},${Math.round(g * 255)},${Math.round(b * 255)})`;
      ctx.fillRect(PAD.left + px, stripY, 1, STRIP);
    }

    // The curve, filled below with the colour map.
    const pts = this.model.opacity;
    const grad = ctx.createLinearGradient(PAD.left, 0, PAD.left + pw, 0);
    for (const c of colors) grad.addColorStop(Math.min(1, Math.max(0, c.x)), `rgba(${c.r * 255},${c.g * 255},${c.b * 255},0.35)`);
    ctx.beginPath();
    ctx.moveTo(...this.toPx(0, 0));
    ctx.lineTo(...this.toPx(0, pts[0].y));
    for (const p of pts) ctx.lineTo(...this.toPx(p.x, p.y));
    ctx.lineTo(...this.toPx(1, pts[pts.length - 1].y));
    ctx.lineTo(...this.toPx(1, 0));
    ctx.closePath();
    ctx.fillStyle = grad;
    ctx.fill();
    ctx.beginPath();
    ctx.moveTo(...this.toPx(0, pts[0].y));
    for (const p of pts) ctx.lineTo(...this.toPx(p.x, p.y));
    ctx.lineTo(...this.toPx(1, pts[pts.length - 1].y));
    ctx.strokeStyle = '#e8e8e8';
    ctx.lineWidth = 1.5;
    ctx.stroke();

    const focused = document.activeElement === this.canvas;
    pts.forEach((p, i) => {
      const [x, y] = this.toPx(p.x, p.y);
      ctx.beginPath();
      ctx.arc(x, y, i === this.selectedIndex ? 5.5 : 4, 0, 2 * Math.PI);
      ctx.fillStyle = i === this.selectedIndex ? '#ffd84d' : '#ffffff';
      ctx.fill();
      ctx.strokeStyle = '#000';
      ctx.lineWidth = 1;
      ctx.stroke();
      if (i === this.selectedIndex && focused) {
        ctx.beginPath();
        ctx.arc(x, y, 9, 0, 2 * Math.PI);
        ctx.strokeStyle = '#ffd84d';
        ctx.lineWidth = 2;
        ctx.stroke();
      }
    });

    // Range labels.
    const [lo, hi] = this.model.range;
    ctx.fillStyle = '#c8ccd4';
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'bottom';
    ctx.textAlign = 'left';
    ctx.fillText(formatNumber(lo), PAD.left, H - 1);
    ctx.textAlign = 'right';
    ctx.fillText(formatNumber(hi), PAD.left + pw, H - 1);
  }
}

export function formatNumber(v: number): string {
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(3);
  return String(Number(v.toPrecision(5)));
}
