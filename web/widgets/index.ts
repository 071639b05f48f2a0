/** zsweep widgets (a separate entry point: pages that only render do not ship these). */
export { PRESETS, findPreset, divergingInterpolate, sampleDiverging } from './colormaps';
export type { ColorMapPreset, ColorPoint } from './colormaps';
export { TransferFunctionModel, colorAt, opacityAt } from './tf-model';
export type { OpacityPoint, ModelChange, ModelEventMap, EditorState, TransferFunctionWithEditor } from './tf-model';
export { OpacityEditor, formatNumber } from './opacity-editor';
export type { OpacityEditorOptions, HistogramData } from './opacity-editor';
export {
  PresetSelect,
  RangeControls,
  OpacityScale,
  TransferFunctionFileControls,
  readTransferFunctionFile,
  downloadBlob,
} from './controls';
