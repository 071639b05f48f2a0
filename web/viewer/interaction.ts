/** Mouse, touch and keyboard camera controls on the viewer's canvas.
 *  Left drag orbits, right or shift drag pans, wheel or pinch zooms; arrows orbit,
 *  shift+arrows pan, +/- zoom, R resets. Moves render reduced; `end` asks for the full frame. */
import type { CameraJSON } from '../core/types';
import { orbit, pan, zoom } from './camera';

export interface InteractionHost {
  camera(): CameraJSON | null;
  /** CSS pixel height of the canvas, for pan distances. */
  imageHeight(): number;
  move(camera: CameraJSON): void;
  end(): void;
  reset(): void;
  refineDelayMs: number;
}

/** Radians of orbit per CSS pixel of drag. */
const ORBIT_PER_PIXEL = Math.PI / 400;
const KEY_ORBIT = Math.PI / 36; // 5 degrees
const KEY_PAN_PIXELS = 20;
const KEY_ZOOM = 1.15;

interface PointerInfo {
  x: number;
  y: number;
  mode: 'orbit' | 'pan';
}

export class InteractionController {
  private readonly pointers = new Map<number, PointerInfo>();
  private refineTimer: ReturnType<typeof setTimeout> | null = null;
  private pinch: { distance: number; cx: number; cy: number } | null = null;
  private readonly listeners: [string, EventListener, AddEventListenerOptions?][] = [];

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly host: InteractionHost,
  ) {
    if (!canvas.hasAttribute('tabindex')) canvas.tabIndex = 0;
    if (!canvas.hasAttribute('role')) canvas.setAttribute('role', 'application');
    if (!canvas.hasAttribute('aria-roledescription')) canvas.setAttribute('aria-roledescription', '3D volume view');
    if (!canvas.hasAttribute('aria-label'))
      canvas.setAttribute(
        'aria-label',
        'Volume rendering. Drag or arrow keys to rotate, right drag or shift+arrows to pan, wheel or +/- to zoom, R to reset the view.',
      );
    canvas.style.touchAction = 'none';
    this.listen('pointerdown', (e) => this.onDown(e as PointerEvent));
    this.listen('pointermove', (e) => this.onMove(e as PointerEvent));
    this.listen('pointerup', (e) => this.onUp(e as PointerEvent));
    this.listen('pointercancel', (e) => this.onUp(e as PointerEvent));
    this.listen('wheel', (e) => this.onWheel(e as WheelEvent), { passive: false });
    this.listen('keydown', (e) => this.onKey(e as KeyboardEvent));
    this.listen('contextmenu', (e) => e.preventDefault());
  }

  dispose(): void {
    for (const [type, l, o] of this.listeners) this.canvas.removeEventListener(type, l, o);
    this.listeners.length = 0;
    if (this.refineTimer) clearTimeout(this.refineTimer);
  }

  private listen(type: string, l: EventListener, o?: AddEventListenerOptions): void {
    this.canvas.addEventListener(type, l, o);
    this.listeners.push([type, l, o]);
  }

  private update(next: (c: CameraJSON) => CameraJSON): boolean {
    const c = this.host.camera();
    if (!c) return false;
    this.host.move(next(c));
    return true;
  }

  /** Wheel and key moves have no "up" event: refine after a pause. */
  private refineLater(): void {
    if (this.refineTimer) clearTimeout(this.refineTimer);
    this.refineTimer = setTimeout(() => {
      this.refineTimer = null;
      if (this.pointers.size === 0) this.host.end();
    }, this.host.refineDelayMs);
  }

  private onDown(e: PointerEvent): void {
    this.canvas.focus({ preventScroll: true });
    try {
      this.canvas.setPointerCapture(e.pointerId);
    } catch {
      // a synthetic or already released pointer cannot be captured; the drag still works
    }
    const mode = e.button === 2 || e.button === 1 || e.shiftKey ? 'pan' : 'orbit';
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, mode });
    if (this.pointers.size === 2) this.pinch = this.pinchState();
    e.preventDefault();
  }

  private onMove(e: PointerEvent): void {
    const p = this.pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x;
    const dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    if (dx === 0 && dy === 0) return;
    if (this.pointers.size >= 2) {
      // Two fingers: the spread zooms and the midpoint pans.
      const now = this.pinchState();
      const before = this.pinch ?? now;
      this.pinch = now;
      const h = this.host.imageHeight();
      this.update((c) => pan(zoom(c, now.distance / Math.max(before.distance, 1)), now.cx - before.cx, now.cy - before.cy, h));
      return;
    }
    if (p.mode === 'pan') this.update((c) => pan(c, dx, dy, this.host.imageHeight()));
    else this.update((c) => orbit(c, dx * ORBIT_PER_PIXEL, dy * ORBIT_PER_PIXEL));
  }

  private onUp(e: PointerEvent): void {
    if (!this.pointers.delete(e.pointerId)) return;
    this.pinch = this.pointers.size === 2 ? this.pinchState() : null;
    if (this.pointers.size === 0) this.host.end();
  }

  private pinchState(): { distance: number; cx: number; cy: number } {
    const [a, b] = [...this.pointers.values()];
    return { distance: Math.hypot(a.x - b.x, a.y - b.y), cx: (a.x + b.x) / 2, cy: (a.y + b.y) / 2 };
  }

  private onWheel(e: WheelEvent): void {
    e.preventDefault();
    // deltaMode 1 is lines, 2 pages; normalise to pixels.
    const pixels = e.deltaY * (e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1);
    if (this.update((c) => zoom(c, Math.exp(-pixels * 0.002)))) this.refineLater();
  }

  private onKey(e: KeyboardEvent): void {
    if (e.altKey || e.ctrlKey || e.metaKey) return;
    const h = this.host.imageHeight();
    let move: ((c: CameraJSON) => CameraJSON) | null = null;
    switch (e.key) {
      case 'ArrowLeft':
        move = e.shiftKey ? (c) => pan(c, -KEY_PAN_PIXELS, 0, h) : (c) => orbit(c, -KEY_ORBIT, 0);
        break;
      case 'ArrowRight':
        move = e.shiftKey ? (c) => pan(c, KEY_PAN_PIXELS, 0, h) : (c) => orbit(c, KEY_ORBIT, 0);
        break;
      case 'ArrowUp':
        move = e.shiftKey ? (c) => pan(c, 0, -KEY_PAN_PIXELS, h) : (c) => orbit(c, 0, -KEY_ORBIT);
        break;
      case 'ArrowDown':
        move = e.shiftKey ? (c) => pan(c, 0, KEY_PAN_PIXELS, h) : (c) => orbit(c, 0, KEY_ORBIT);
        break;
      case '+':
      case '=':
        move = (c) => zoom(c, KEY_ZOOM);
        break;
      case '-':
      case '_':
        move = (c) => zoom(c, 1 / KEY_ZOOM);
        break;
      case 'r':
      case 'R':
        e.preventDefault();
        this.host.reset();
        return;
      default:
        return;
    }
    e.preventDefault();
    if (this.update(move)) this.refineLater();
  }
}
