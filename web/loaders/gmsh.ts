/**
 * Gmsh .msh 2.2 and 4.1, ASCII and binary.
 * TODO(gmsh): not written yet.
 */
import { ZSweepError } from '../core/errors';
import type { ParsedMesh } from './mesh';

export function parseGmsh(_bytes: Uint8Array, _opts: { timeStep?: number }): ParsedMesh {
  throw new ZSweepError('UNSUPPORTED_FORMAT', 'Gmsh .msh files are not read yet');
}
