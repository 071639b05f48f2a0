/** The zsweep viewer entry point: createViewer and the camera helpers. */
export { createViewer, Viewer } from './viewer';
export type { ViewerOptions, LoadOptions, RenderResult, ProgressDetail, ViewerEventMap, LoadReport, Phase } from './viewer';
export type { Histogram } from './protocol';
export { frameBounds, orbit, pan, zoom, cameraFrame, DEFAULT_VIEW } from './camera';
export type { Bounds, FrameOptions } from './camera';
export { defaultTransferFunction, DEFAULT_DEPTH } from './defaults';
export { ZSweepError } from '../core/errors';
export type { ZSweepErrorCode } from '../core/errors';
// The contract's JSON and the frame statistics, so 'zsweep/viewer' users need no second import.
export type { CameraJSON, TransferFunctionJSON, RenderStats, IntegratorName } from '../core/types';
export { displayRange } from '../core/defaults';
export { droppedFiles, pickMainFile, pathOfFile, type PathFile } from './files';
export type { MeshSource, ReadOptions } from './viewer';
export { relatedFiles } from './files';
export { MESH_FILE_ACCEPT } from '../loaders';
