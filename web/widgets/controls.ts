/** Small form widgets bound to a TransferFunctionModel: colour-map preset, scalar range,
 *  opacity scale, and save/load of the contract's TF JSON. Plain labelled form controls,
 *  so keyboards and screen readers work without extra ARIA. */
import { ZSweepError } from '../core/errors';
import { parseTransferFunction } from '../core/validate';
import { PRESETS } from './colormaps';
import { formatNumber } from './opacity-editor';
import type { EditorState, TransferFunctionModel, TransferFunctionWithEditor } from './tf-model';

let nextId = 1;
const uid = (base: string) => `${base}-${nextId++}`;

function labelled(text: string, control: HTMLElement): HTMLLabelElement {
  const label = document.createElement('label');
  label.className = 'zs-field';
  const span = document.createElement('span');
  span.textContent = text;
  label.append(span, control);
  return label;
}

function button(text: string, onClick: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.addEventListener('click', onClick);
  return b;
}

interface Widget {
  readonly element: HTMLElement;
  dispose(): void;
}

/** A <select> of the colour-map presets. */
export class PresetSelect implements Widget {
  readonly element: HTMLLabelElement;
  readonly select: HTMLSelectElement;
  private readonly off: () => void;

  constructor(private readonly model: TransferFunctionModel) {
    this.select = document.createElement('select');
    this.select.className = 'zs-preset';
    for (const p of PRESETS) this.select.add(new Option(p.name, p.name));
    const custom = new Option('Custom (from file)', '');
    custom.disabled = true;
    this.select.add(custom);
    this.select.addEventListener('change', () => {
      if (this.select.value) this.model.setPreset(this.select.value);
    });
    this.element = labelled('Colour map', this.select);
    this.off = model.on('change', () => this.sync());
    this.sync();
  }

  private sync(): void {
    this.select.value = this.model.preset ?? '';
  }

  dispose(): void {
    this.off();
    this.element.remove();
  }
}

/** Min / max inputs of the scalar range the map spans, and a reset to the data range. */
export class RangeControls implements Widget {
  readonly element: HTMLFieldSetElement;
  readonly min: HTMLInputElement;
  readonly max: HTMLInputElement;
  readonly reset: HTMLButtonElement;
  private readonly message: HTMLSpanElement;
  private readonly off: () => void;

  constructor(private readonly model: TransferFunctionModel) {
    this.element = document.createElement('fieldset');
    this.element.className = 'zs-range';
    const legend = document.createElement('legend');
    legend.textContent = 'Scalar range';
    const mk = () => {
      const i = document.createElement('input');
      i.type = 'number';
      i.step = 'any';
      i.required = true;
      i.addEventListener('change', () => this.apply());
      return i;
    };
    this.min = mk();
    this.max = mk();
    this.message = document.createElement('span');
    this.message.className = 'zs-error-text';
    this.message.id = uid('zs-range-msg');
    this.message.setAttribute('aria-live', 'polite');
    for (const i of [this.min, this.max]) i.setAttribute('aria-describedby', this.message.id);
    this.reset = button('Reset to data range', () => this.model.resetRange());
    this.element.append(legend, labelled('Min', this.min), labelled('Max', this.max), this.reset, this.message);
    this.off = model.on('change', (e) => {
      if (e.detail.what === 'range' || e.detail.what === 'all') this.sync();
    });
    this.sync();
  }

  private apply(): void {
    const lo = this.min.valueAsNumber;
    const hi = this.max.valueAsNumber;
    const ok = Number.isFinite(lo) && Number.isFinite(hi) && hi > lo;
    for (const i of [this.min, this.max]) i.setAttribute('aria-invalid', String(!ok));
    this.message.textContent = ok ? '' : 'Min must be a number below Max.';
    if (ok) this.model.setRange(lo, hi);
  }

  private sync(): void {
    const [lo, hi] = this.model.range;
    this.min.value = String(lo);
    this.max.value = String(hi);
    this.reset.disabled = !this.model.dataRange;
    for (const i of [this.min, this.max]) i.setAttribute('aria-invalid', 'false');
    this.message.textContent = '';
  }

  dispose(): void {
    this.off();
    this.element.remove();
  }
}

/** A logarithmic slider for the extinction scale (the TF's "scale"), around a base value
 *  (e.g. 1 / the mesh diagonal, so the middle means "optical depth about 1 across"). */
export class OpacityScale implements Widget {
  readonly element: HTMLDivElement;
  readonly slider: HTMLInputElement;
  private readonly output: HTMLOutputElement;
  private base = 1;
  private readonly decades: number;
  private readonly off: () => void;

  constructor(
    private readonly model: TransferFunctionModel,
    opts: { base?: number; decades?: number } = {},
  ) {
    this.decades = opts.decades ?? 3;
    this.element = document.createElement('div');
    this.element.className = 'zs-scale';
    this.slider = document.createElement('input');
    this.slider.type = 'range';
    this.slider.step = 'any'; // any value: a step grid would move the scale on first touch
    this.slider.id = uid('zs-scale');
    this.output = document.createElement('output');
    this.output.htmlFor.add(this.slider.id);
    this.slider.addEventListener('input', () => this.model.setScale(10 ** this.slider.valueAsNumber, true));
    this.slider.addEventListener('change', () => this.model.setScale(10 ** this.slider.valueAsNumber, false));
    const label = labelled('Opacity scale (extinction per unit length, log)', this.slider);
    this.element.append(label, this.output);
    this.setBase(opts.base ?? 1);
    this.off = model.on('change', (e) => {
      if (e.detail.what === 'scale' || e.detail.what === 'all') this.sync();
    });
  }

  /** Centres the slider's decades on base (and keeps the current scale in reach). */
  setBase(base: number): void {
    if (!(base > 0) || !Number.isFinite(base))
      throw new ZSweepError('INVALID_ARGUMENT', `opacity scale base must be > 0, got ${base}`);
    this.base = base;
    this.sync();
  }

  private sync(): void {
    const c = Math.log10(this.base);
    const v = this.model.scale > 0 ? Math.log10(this.model.scale) : c - this.decades;
    this.slider.min = String(Math.min(c - this.decades, Math.floor(v * 100) / 100));
    this.slider.max = String(Math.max(c + this.decades, Math.ceil(v * 100) / 100));
    this.slider.value = String(v);
    const text = formatNumber(this.model.scale);
    this.output.textContent = text;
    this.slider.setAttribute('aria-valuetext', text);
  }

  dispose(): void {
    this.off();
    this.element.remove();
  }
}

/** Reads a TF JSON file (the contract's format), validated; editor metadata is kept. */
export async function readTransferFunctionFile(file: Blob): Promise<TransferFunctionWithEditor> {
  let json: unknown;
  try {
    json = JSON.parse(await file.text());
  } catch (err) {
    throw new ZSweepError('INVALID_TRANSFER_FUNCTION', `not JSON: ${(err as Error).message}`);
  }
  const tf: TransferFunctionWithEditor = parseTransferFunction(json);
  const editor = (json as { editor?: unknown }).editor;
  if (editor !== undefined) tf.editor = editor as EditorState;
  return tf;
}

/** Offers data as a file download. */
export function downloadBlob(blob: Blob, fileName: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = fileName;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** "Save transfer function" and "Load transfer function" buttons. Load errors are passed to
 *  onError (the model is left as it was). */
export class TransferFunctionFileControls implements Widget {
  readonly element: HTMLDivElement;
  readonly input: HTMLInputElement;

  constructor(
    private readonly model: TransferFunctionModel,
    opts: { fileName?: string; onError?: (err: ZSweepError) => void } = {},
  ) {
    this.element = document.createElement('div');
    this.element.className = 'zs-tf-file';
    const save = button('Save transfer function', () => {
      const text = JSON.stringify(this.model.toJSON(), null, 1) + '\n';
      downloadBlob(new Blob([text], { type: 'application/json' }), opts.fileName ?? 'transfer-function.json');
    });
    this.input = document.createElement('input');
    this.input.type = 'file';
    this.input.accept = '.json,application/json';
    this.input.className = 'zs-visually-hidden';
    this.input.id = uid('zs-tf-load');
    // Every failure is handed to onError, so the listener need not wait for the promise.
    const loadChosen = async () => {
      const file = this.input.files?.[0];
      this.input.value = '';
      if (!file) return;
      try {
        this.model.setFromJSON(await readTransferFunctionFile(file));
      } catch (err) {
        const e = err instanceof ZSweepError ? err : new ZSweepError('INVALID_TRANSFER_FUNCTION', String(err));
        opts.onError?.(e);
      }
    };
    this.input.addEventListener('change', () => void loadChosen());
    const load = document.createElement('label');
    load.htmlFor = this.input.id;
    load.className = 'zs-button';
    load.textContent = 'Load transfer function';
    // A label is not focusable by itself: make it act as a button for keyboards.
    load.tabIndex = 0;
    load.setAttribute('role', 'button');
    load.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' || e.key === ' ') {
        e.preventDefault();
        this.input.click();
      }
    });
    this.element.append(save, load, this.input);
  }

  dispose(): void {
    this.element.remove();
  }
}
