/**
 * What every format parser produces (ParsedMesh), and the shared last step that turns it
 * into MeshData: cell type checks, optional linearisation of quadratic cells, index and
 * finiteness validation, scalar choice (with cell-to-point averaging), bounds and ranges.
 */
import { ZSweepError } from '../core/errors';
import type { CellTypeId, MeshData, MeshLoadReport } from '../core/types';
import { cellTypeName, LINEAR_POINT_COUNT, QUADRATIC_TO_LINEAR } from './celltypes';

export type NumArray =
  | Float32Array
  | Float64Array
  | Int8Array
  | Uint8Array
  | Int16Array
  | Uint16Array
  | Int32Array
  | Uint32Array;

/** A one-component data array of the file, decoded only if it is the scalar chosen. */
export interface ScalarArrayInfo {
  name: string;
  association: 'point' | 'cell';
  read: () => NumArray;
}

export interface ParsedMesh {
  format: MeshLoadReport['format'];
  points: Float64Array;
  /** VTK type of each cell, as in the file (unsupported ones are rejected in finalizeMesh). */
  cellTypes: Uint8Array;
  /** ncells + 1 entries, offsets[0] = 0: cell c uses connectivity[offsets[c] .. offsets[c+1]). */
  offsets: Uint32Array;
  connectivity: Uint32Array;
  /**
   * The first point id that did not fit in uint32 (negative, or >= 2^32), if any. Parsers
   * store 0xffffffff in its place so that the range check finds it and names the real value.
   */
  badId?: { position: number; value: number };
  /** One-component arrays in file order. */
  arrays: ScalarArrayInfo[];
  warnings: string[];
  conversions: string[];
}

export interface FinalizeOptions {
  scalar?: string;
  linearizeQuadratic?: boolean;
}

function invalid(msg: string): never {
  throw new ZSweepError('INVALID_MESH', msg);
}

/** Index of the cell that holds connectivity position `pos` (offsets ascending). */
function cellOfPosition(offsets: Uint32Array, pos: number): number {
  let lo = 0;
  let hi = offsets.length - 2;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (offsets[mid] <= pos) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/**
 * Entries of availableScalars: plain array names; a name used by both a point and a cell
 * array is listed twice as "name (point)" and "name (cell)". The scalar option takes either
 * form (a plain name picks the point array).
 */
function scalarLabels(arrays: ScalarArrayInfo[]): string[] {
  const count = new Map<string, Set<string>>();
  for (const a of arrays) {
    let s = count.get(a.name);
    if (!s) count.set(a.name, (s = new Set()));
    s.add(a.association);
  }
  return arrays.map((a) => ((count.get(a.name)?.size ?? 0) > 1 ? `${a.name} (${a.association})` : a.name));
}

function chooseScalar(
  arrays: ScalarArrayInfo[],
  labels: string[],
  wanted: string | undefined,
): ScalarArrayInfo | undefined {
  if (wanted === undefined) {
    return arrays.find((a) => a.association === 'point') ?? arrays.find((a) => a.association === 'cell');
  }
  const byLabel = labels.indexOf(wanted);
  if (byLabel >= 0) return arrays[byLabel];
  const m = /^(.*) \((point|cell)\)$/.exec(wanted);
  const found =
    arrays.find((a) => a.name === wanted && a.association === 'point') ??
    arrays.find((a) => a.name === wanted) ??
    (m ? arrays.find((a) => a.name === m[1] && a.association === m[2]) : undefined);
  if (found) return found;
  const list = labels.length ? labels.map((l) => `'${l}'`).join(', ') : 'none (the file has no one-component arrays)';
  throw new ZSweepError('INVALID_ARGUMENT', `no scalar named '${wanted}' in this file; available: ${list}`);
}

export function finalizeMesh(p: ParsedMesh, opts: FinalizeOptions): MeshData {
  const warnings = p.warnings.slice();
  const conversions = p.conversions.slice();
  const nFilePoints = p.points.length / 3;
  const ncells = p.cellTypes.length;
  const { offsets, cellTypes } = p;
  if (nFilePoints === 0) invalid('empty mesh: the file has no points');
  if (ncells === 0) invalid('empty mesh: the file has no cells');
  if (offsets.length !== ncells + 1 || offsets[0] !== 0) {
    throw new ZSweepError('INTERNAL', `parser produced ${offsets.length} offsets for ${ncells} cells`);
  }
  if (offsets[ncells] !== p.connectivity.length) {
    invalid(`the cell offsets end at ${offsets[ncells]} but the connectivity has ${p.connectivity.length} point ids`);
  }

  // Cell types and their point counts.
  let needLinearize = false;
  for (let c = 0; c < ncells; c++) {
    const t = cellTypes[c];
    const start = offsets[c];
    const end = offsets[c + 1];
    if (end < start) invalid(`cell offsets decrease at cell ${c} (${start} then ${end})`);
    const k = end - start;
    let expected = LINEAR_POINT_COUNT[t];
    if (expected === undefined) {
      const q = QUADRATIC_TO_LINEAR[t];
      if (q && opts.linearizeQuadratic) {
        expected = q.points;
        needLinearize = true;
      } else {
        const hint = q ? ` (load with linearizeQuadratic: true to keep its corner nodes as a ${cellTypeName(q.linear)})` : '';
        throw new ZSweepError(
          'UNSUPPORTED_FORMAT',
          `cell ${c} has VTK type ${t} (${cellTypeName(t)}), which zsweep does not render; supported: 10, 12, 13, 14${hint}`,
        );
      }
    }
    if (k !== expected) {
      invalid(`cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; a ${cellTypeName(t)} has ${expected}`);
    }
  }

  // Point ids in range (before linearising, so that bad mid-edge ids are caught too).
  {
    const conn = p.connectivity;
    for (let i = 0; i < conn.length; i++) {
      if (conn[i] >= nFilePoints) {
        const c = cellOfPosition(offsets, i);
        const j = i - offsets[c];
        const v = p.badId && p.badId.position === i ? p.badId.value : conn[i];
        if (v < 0) invalid(`cell ${c} (${cellTypeName(cellTypes[c])}) has a negative point id ${v} at vertex ${j}`);
        invalid(
          `cell ${c} (${cellTypeName(cellTypes[c])}) refers to point ${v} at vertex ${j}, but the mesh has ${nFilePoints} points (ids 0..${nFilePoints - 1})`,
        );
      }
    }
  }

  // Finite coordinates.
  {
    const pts = p.points;
    for (let i = 0; i < pts.length; i++) {
      if (!Number.isFinite(pts[i])) {
        invalid(`point ${Math.floor(i / 3)} has a non-finite coordinate: ${'xyz'[i % 3]} = ${pts[i]}`);
      }
    }
  }

  let types: Uint8Array = cellTypes;
  let connectivity = p.connectivity;
  let points = p.points;
  let pointMap: Int32Array | undefined; // file point id -> output id (-1 dropped)
  if (needLinearize) {
    types = new Uint8Array(ncells);
    let size = 0;
    for (let c = 0; c < ncells; c++) {
      const q = QUADRATIC_TO_LINEAR[cellTypes[c]];
      types[c] = q ? q.linear : cellTypes[c];
      size += LINEAR_POINT_COUNT[types[c]];
    }
    connectivity = new Uint32Array(size);
    const converted = new Map<number, number>();
    let w = 0;
    for (let c = 0; c < ncells; c++) {
      const k = LINEAR_POINT_COUNT[types[c]];
      const s = offsets[c];
      for (let j = 0; j < k; j++) connectivity[w++] = p.connectivity[s + j];
      if (types[c] !== cellTypes[c]) converted.set(cellTypes[c], (converted.get(cellTypes[c]) ?? 0) + 1);
    }
    for (const [t, n] of converted) {
      const lin = QUADRATIC_TO_LINEAR[t].linear;
      conversions.push(`${n} cells of VTK type ${t} (${cellTypeName(t)}) reduced to their corner nodes as type ${lin} (${cellTypeName(lin)})`);
    }
    // Drop the points no cell uses any more (the mid-edge nodes), keeping the order.
    const used = new Uint8Array(nFilePoints);
    for (let i = 0; i < connectivity.length; i++) used[connectivity[i]] = 1;
    let kept = 0;
    for (let i = 0; i < nFilePoints; i++) kept += used[i];
    if (kept < nFilePoints) {
      pointMap = new Int32Array(nFilePoints).fill(-1);
      points = new Float64Array(kept * 3);
      let o = 0;
      for (let i = 0; i < nFilePoints; i++) {
        if (used[i]) {
          pointMap[i] = o;
          points[3 * o] = p.points[3 * i];
          points[3 * o + 1] = p.points[3 * i + 1];
          points[3 * o + 2] = p.points[3 * i + 2];
          o++;
        }
      }
      for (let i = 0; i < connectivity.length; i++) connectivity[i] = pointMap[connectivity[i]];
      conversions.push(`dropped ${nFilePoints - kept} points that no cell uses after linearisation; points renumbered in file order`);
    }
  }
  const npoints = points.length / 3;

  // Scalar.
  const labels = scalarLabels(p.arrays);
  const chosen = chooseScalar(p.arrays, labels, opts.scalar);
  const scalars = new Float32Array(npoints);
  let scalarName = '';
  if (!chosen) {
    warnings.push('the file has no one-component scalar array; the scalar is 0 everywhere');
  } else {
    scalarName = chosen.name;
    const values = chosen.read();
    if (chosen.association === 'point') {
      if (values.length !== nFilePoints) {
        invalid(`point scalar '${chosen.name}' has ${values.length} values for ${nFilePoints} points`);
      }
      for (let i = 0; i < nFilePoints; i++) {
        const v = values[i];
        const o = pointMap ? pointMap[i] : i;
        if (o < 0) continue;
        const f = Math.fround(v);
        if (!Number.isFinite(f)) {
          if (Number.isFinite(v)) invalid(`scalar '${chosen.name}' at point ${i} is ${v}, outside the float32 range`);
          invalid(`scalar '${chosen.name}' at point ${i} is ${v}`);
        }
        scalars[o] = f;
      }
    } else {
      if (values.length !== ncells) {
        invalid(`cell scalar '${chosen.name}' has ${values.length} values for ${ncells} cells`);
      }
      // As ParaView's Cell Data to Point Data: each point gets the mean of its cells' values.
      const sum = new Float64Array(npoints);
      const cnt = new Uint32Array(npoints);
      let w = 0;
      for (let c = 0; c < ncells; c++) {
        const v = values[c];
        if (!Number.isFinite(v)) invalid(`cell scalar '${chosen.name}' at cell ${c} is ${v}`);
        const k = LINEAR_POINT_COUNT[types[c]];
        for (let j = 0; j < k; j++) {
          const id = connectivity[w++];
          sum[id] += v;
          cnt[id]++;
        }
      }
      let lonely = 0;
      for (let i = 0; i < npoints; i++) {
        if (cnt[i] === 0) lonely++;
        else {
          const f = Math.fround(sum[i] / cnt[i]);
          if (!Number.isFinite(f)) invalid(`cell scalar '${chosen.name}' averaged at point ${i} is ${sum[i] / cnt[i]}, outside the float32 range`);
          scalars[i] = f;
        }
      }
      conversions.push(`cell scalar '${chosen.name}' averaged to points (mean of the cells around each point, as ParaView's Cell Data to Point Data)`);
      if (lonely > 0) warnings.push(`${lonely} points belong to no cell; their averaged scalar is 0`);
    }
  }

  // Ranges.
  let smin = Infinity;
  let smax = -Infinity;
  for (let i = 0; i < npoints; i++) {
    const v = scalars[i];
    if (v < smin) smin = v;
    if (v > smax) smax = v;
  }
  const bounds: MeshData['bounds'] = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < npoints; i++) {
    for (let a = 0; a < 3; a++) {
      const v = points[3 * i + a];
      if (v < bounds[2 * a]) bounds[2 * a] = v;
      if (v > bounds[2 * a + 1]) bounds[2 * a + 1] = v;
    }
  }

  const cellCounts = { tetra: 0, pyramid: 0, wedge: 0, hexahedron: 0 };
  for (let c = 0; c < ncells; c++) {
    switch (types[c] as CellTypeId) {
      case 10: cellCounts.tetra++; break;
      case 12: cellCounts.hexahedron++; break;
      case 13: cellCounts.wedge++; break;
      case 14: cellCounts.pyramid++; break;
    }
  }

  return {
    points,
    scalars,
    cellTypes: types,
    connectivity,
    scalarRange: [smin, smax],
    bounds,
    report: {
      format: p.format,
      points: npoints,
      cells: ncells,
      cellCounts,
      scalarName,
      availableScalars: labels,
      conversions,
      warnings,
    },
  };
}
