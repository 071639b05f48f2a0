import { ZSweepError } from '../core/errors';
import type { ParsedMesh } from './mesh';

export function parseVtu(_bytes: Uint8Array): ParsedMesh {
  throw new ZSweepError('UNSUPPORTED_FORMAT', 'vtu reading is not implemented yet');
}
