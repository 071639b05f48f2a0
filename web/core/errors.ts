/** Error codes shared by the loaders, the WASM wrapper and the viewer. */
export type ZSweepErrorCode =
  | 'INVALID_ARGUMENT'
  | 'INVALID_MESH'
  | 'INVALID_TRANSFER_FUNCTION'
  | 'INVALID_CAMERA'
  | 'OUT_OF_MEMORY'
  | 'NO_MESH'
  | 'PARSE_ERROR'
  | 'UNSUPPORTED_FORMAT'
  | 'MISSING_FILE'
  | 'ABORTED'
  | 'INTERNAL';

/** The one error type zsweep throws: a stable code plus a message naming the problem. */
export class ZSweepError extends Error {
  readonly code: ZSweepErrorCode;
  constructor(code: ZSweepErrorCode, message: string) {
    super(message);
    this.name = 'ZSweepError';
    this.code = code;
  }
}

/** C++ StatusCode values (cpp/include/zsweep/zsweep.h) to TS codes. */
export const STATUS_CODES: readonly ZSweepErrorCode[] = [
  'INTERNAL', // 0 is Ok and never thrown
  'INVALID_ARGUMENT',
  'INVALID_MESH',
  'INVALID_TRANSFER_FUNCTION',
  'INVALID_CAMERA',
  'OUT_OF_MEMORY',
  'NO_MESH',
  'INTERNAL',
];
