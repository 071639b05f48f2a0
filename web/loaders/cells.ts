/**
 * From the file's cells to the ones the core renders (VTK 10 tetra, 12 hexahedron, 13 wedge,
 * 14 pyramid). Every rule is in docs/contract-choices.md ("Cells the core does not render"):
 * - linear 3D cells pass through; a voxel (11) becomes a hexahedron (vertex order converted);
 * - quadratic and higher-order cells are subdivided at their nodes (or, with 'corners', kept
 *   as their corner cell);
 * - prisms (15, 16) and polyhedra (42) are fanned to a centroid point;
 * - lower-dimensional cells are left out and counted in a warning; hidden cells likewise.
 * New points (centroids, face centres) are weighted means of file points (`derived`), so that
 * positions and point scalars are interpolated the same way, and a face two cells share gets
 * the same new point from both sides (keyed by its sorted corner ids).
 */
import { ZSweepError } from '../core/errors';
import { cellTypeName, LINEAR_POINT_COUNT, QUADRATIC_TO_LINEAR } from './celltypes';
import type { ParsedMesh } from './mesh';

/** Point nFilePoints + d is sum over k in offsets[d]..offsets[d+1] of weights[k] * point ids[k]. */
export interface DerivedPoints {
  offsets: Uint32Array;
  ids: Uint32Array;
  weights: Float64Array;
}

export interface LinearCells {
  /** 10, 12, 13 or 14 only. */
  cellTypes: Uint8Array;
  /** Concatenated vertex ids: below nFilePoints a file point, from it on a derived point. */
  connectivity: Uint32Array;
  /** The file cell each output cell came from (for cell data). */
  sourceCell: Uint32Array;
  derived: DerivedPoints;
  conversions: string[];
  warnings: string[];
}

export type HigherOrderMode = 'subdivide' | 'corners';

/** Growable typed arrays for the output. */
class Out {
  types: number[] = [];
  conn: number[] = [];
  source: number[] = [];
  dOffsets: number[] = [0];
  dIds: number[] = [];
  dWeights: number[] = [];

  cell(type: number, ids: ArrayLike<number>, source: number): void {
    this.types.push(type);
    for (let i = 0; i < ids.length; i++) this.conn.push(ids[i]);
    this.source.push(source);
  }
}

function invalid(msg: string): never {
  throw new ZSweepError('INVALID_MESH', msg);
}

const VOXEL_TO_HEX = [0, 1, 3, 2, 4, 5, 7, 6];

export function toLinearCells(p: ParsedMesh, nFilePoints: number, mode: HigherOrderMode): LinearCells {
  const { cellTypes, offsets, connectivity } = p;
  const ncells = cellTypes.length;
  const out = new Out();
  const conversions: string[] = [];
  const warnings: string[] = [];
  const skipped = new Map<number, number>();
  const converted = new Map<number, { cells: number; made: number }>();
  let hidden = 0;
  const ids: number[] = [];
  for (let c = 0; c < ncells; c++) {
    const t = cellTypes[c];
    const s = offsets[c];
    const k = offsets[c + 1] - s;
    if (p.hiddenCells && p.hiddenCells[c]) {
      hidden++;
      continue;
    }
    const before = out.types.length;
    const linear = LINEAR_POINT_COUNT[t];
    if (linear !== undefined) {
      if (k !== linear) invalid(`cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; a ${cellTypeName(t)} has ${linear}`);
      out.cell(t, connectivity.subarray(s, s + k), c);
      continue;
    }
    if (t === 11) {
      if (k !== 8) invalid(`cell ${c} has VTK type 11 (voxel) with ${k} point ids; a voxel has 8`);
      ids.length = 0;
      for (const j of VOXEL_TO_HEX) ids.push(connectivity[s + j]);
      out.cell(12, ids, c);
    } else if (QUADRATIC_TO_LINEAR[t] && mode === 'corners') {
      const q = QUADRATIC_TO_LINEAR[t];
      if (k !== q.points) invalid(`cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; a ${cellTypeName(t)} has ${q.points}`);
      out.cell(q.linear, connectivity.subarray(s, s + LINEAR_POINT_COUNT[q.linear]), c);
    } else if (LOWER_DIMENSIONAL.has(t)) {
      skipped.set(t, (skipped.get(t) ?? 0) + 1);
      continue;
    } else {
      throw new ZSweepError('UNSUPPORTED_FORMAT', `cell ${c} has VTK type ${t} (${cellTypeName(t)}), which zsweep does not render`);
    }
    const e = converted.get(t) ?? { cells: 0, made: 0 };
    e.cells++;
    e.made += out.types.length - before;
    converted.set(t, e);
  }
  for (const [t, e] of converted) {
    conversions.push(`${e.cells} ${cellTypeName(t)} cells (VTK ${t}) became ${e.made} linear cells`);
  }
  if (skipped.size > 0) {
    const list = [...skipped].map(([t, n]) => `${n} ${cellTypeName(t)}`).join(', ');
    const total = [...skipped.values()].reduce((a, b) => a + b, 0);
    warnings.push(`${total} lower-dimensional cells left out (${list}): zsweep renders volumes`);
  }
  if (hidden > 0) warnings.push(`${hidden} hidden or duplicate ghost cells left out`);
  return {
    cellTypes: Uint8Array.from(out.types),
    connectivity: Uint32Array.from(out.conn),
    sourceCell: Uint32Array.from(out.source),
    derived: {
      offsets: Uint32Array.from(out.dOffsets),
      ids: Uint32Array.from(out.dIds),
      weights: Float64Array.from(out.dWeights),
    },
    conversions,
    warnings,
  };
}

/** Vertex, lines, surfaces and their quadratic and higher-order forms: left out next to 3D cells. */
export const LOWER_DIMENSIONAL: ReadonlySet<number> = new Set([
  1, 2, 3, 4, 5, 6, 7, 8, 9, 21, 22, 23, 28, 30, 34, 35, 36, 51, 52, 53, 54, 60, 61, 62, 63, 68, 69, 70, 75, 76, 77,
]);
