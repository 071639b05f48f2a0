// Defined in core/ so that the command line uses the viewer's default transfer function.
export { DEFAULT_DEPTH, defaultTransferFunction } from '../core/defaults';
