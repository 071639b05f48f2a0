import { ZSweepError } from '../core/errors';
import type { ParsedMesh } from './mesh';

export function parseLegacyVtk(_bytes: Uint8Array): ParsedMesh {
  throw new ZSweepError('UNSUPPORTED_FORMAT', 'vtk reading is not implemented yet');
}
