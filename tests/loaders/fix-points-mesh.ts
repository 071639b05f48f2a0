/** A ParsedMesh of one unit tetra (points 0-3), with whatever the test changes. */
import type { ParsedMesh } from '../../web/loaders/mesh';

export const TET_POINTS = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];

export function tetMesh(extra: Partial<ParsedMesh> = {}): ParsedMesh {
  return {
    format: 'vtu',
    points: Float64Array.from(TET_POINTS),
    cellTypes: Uint8Array.from([10]),
    offsets: Uint32Array.from([0, 4]),
    connectivity: Uint32Array.from([0, 1, 2, 3]),
    arrays: [],
    warnings: [],
    conversions: [],
    ...extra,
  };
}
