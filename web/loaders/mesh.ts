/**
 * What every format parser produces (ParsedMesh), and the shared last step that turns it
 * into MeshData: index and finiteness validation, the cells the core renders (cells.ts),
 * the points they use, the scalar (scalars.ts), bounds and ranges.
 */
import { ZSweepError } from '../core/errors';
import type { MeshData, MeshLoadReport } from '../core/types';
import { cellTypeCount, cellTypeName } from './celltypes';
import { LOWER_DIMENSIONAL, toLinearCells } from './cells';
import type { LinearCells } from './cells';
import { coincidentCells } from './overlap';
import { computeScalars } from './scalars';

export type NumArray = Float32Array | Float64Array | Int8Array | Uint8Array | Int16Array | Uint16Array | Int32Array | Uint32Array;

/**
 * A data array of the file, decoded only when it is chosen: `components` values per tuple,
 * interleaved (1: a scalar; 3: a vector; 6 or 9: a tensor; ...). finalizeMesh offers
 * multi-component arrays as "NAME (Magnitude)" and "NAME (X)"/"(Y)"/"(Z)" (or "NAME (k)").
 */
export interface ScalarArrayInfo {
  name: string;
  association: 'point' | 'cell';
  /** Values per tuple; 1 when absent. */
  components?: number;
  read: () => NumArray;
}

/** One time step of a file that has several (.pvd, Gmsh $NodeData, Exodus, ...). */
export interface TimeStepInfo {
  index: number;
  time: number;
  /** The file that holds it, for collections (.pvd). */
  file?: string;
}

export interface ParsedMesh {
  format: MeshLoadReport['format'];
  points: Float64Array;
  /** VTK type of each cell, as in the file; cells.ts converts or leaves out what the core does not render. */
  cellTypes: Uint8Array;
  /** ncells + 1 entries, offsets[0] = 0: cell c uses connectivity[offsets[c] .. offsets[c+1]). */
  offsets: Uint32Array;
  connectivity: Uint32Array;
  /**
   * Faces of polyhedron cells (VTK 42), by cell index: each face a list of point ids (file
   * ids), in either orientation. A polyhedron's connectivity lists its distinct points.
   */
  polyhedra?: Map<number, number[][]>;
  /**
   * Cells to leave out (1 = hidden): blanked or duplicate ghost cells (vtkGhostType
   * HIDDENCELL 32 or DUPLICATECELL 1, or cells using a HIDDENPOINT). Counted in a warning.
   */
  hiddenCells?: Uint8Array;
  /**
   * The first point id that did not fit in uint32 (negative, or >= 2^32), if any. Parsers
   * store 0xffffffff in its place so that the range check finds it and names the real value.
   * `piece` names the piece (or block) it was in, for the message.
   */
  badId?: { position: number; value: number; piece?: string };
  /** Data arrays in file order. */
  arrays: ScalarArrayInfo[];
  /** Why `arrays` is empty though the file has arrays (merged parts with none in common). */
  noArrays?: string;
  /** Blocks (.vtm), pieces (.pvtu, multi-piece .vtu) or element blocks merged, for the report. */
  blocks?: string[];
  /** The file's time steps, if it has several, and which one was read. */
  timeSteps?: TimeStepInfo[];
  timeStep?: number;
  warnings: string[];
  conversions: string[];
}

export interface FinalizeOptions {
  scalar?: string;
  /**
   * Quadratic and higher-order cells: 'subdivide' (default) splits them at their nodes into
   * linear cells; 'corners' keeps only their corner nodes as one linear cell.
   */
  higherOrder?: 'subdivide' | 'corners';
  /** @deprecated the same as higherOrder: 'corners'. */
  linearizeQuadratic?: boolean;
  /** Compute every data array's range for the report (zsweep info); decodes all arrays. */
  arrayRanges?: boolean;
  /** The time step to read, of a file that has several (default: the format's, see its loader). */
  timeStep?: number;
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

function checkStructure(p: ParsedMesh, nFilePoints: number): void {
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
  for (let c = 0; c < ncells; c++) {
    if (offsets[c + 1] < offsets[c]) invalid(`cell offsets decrease at cell ${c} (${offsets[c]} then ${offsets[c + 1]})`);
  }
  // Point ids in range, mid-edge and face ids included.
  const conn = p.connectivity;
  const where = p.badId?.piece ? ` of ${p.badId.piece}` : '';
  for (let i = 0; i < conn.length; i++) {
    if (conn[i] >= nFilePoints) {
      const c = cellOfPosition(offsets, i);
      const j = i - offsets[c];
      const v = p.badId && p.badId.position === i ? p.badId.value : conn[i];
      const w = p.badId && p.badId.position === i ? where : '';
      if (v < 0) invalid(`cell ${c}${w} (${cellTypeName(cellTypes[c])}) has a negative point id ${v} at vertex ${j}`);
      invalid(
        `cell ${c}${w} (${cellTypeName(cellTypes[c])}) refers to point ${v} at vertex ${j}, but the mesh has ${nFilePoints} points (ids 0..${nFilePoints - 1})`,
      );
    }
  }
  if (p.polyhedra) {
    for (const [c, faces] of p.polyhedra) {
      for (const f of faces) {
        for (const v of f) {
          if (!(v >= 0 && v < nFilePoints && Number.isInteger(v))) {
            invalid(
              `polyhedron cell ${c} has a face with point id ${v}, but the mesh has ${nFilePoints} points (ids 0..${nFilePoints - 1})`,
            );
          }
        }
      }
    }
  }
  const pts = p.points;
  for (let i = 0; i < pts.length; i++) {
    if (!Number.isFinite(pts[i])) {
      invalid(`point ${Math.floor(i / 3)} has a non-finite coordinate: ${'xyz'[i % 3]} = ${pts[i]}`);
    }
  }
}

/**
 * Positions of the file points followed by the derived points some cell uses. File points
 * keep their ids unless `dropUnused`: then only used ones remain.
 */
function compactPoints(
  filePoints: Float64Array,
  lin: LinearCells,
  dropUnused: boolean,
): { points: Float64Array; map: Int32Array; used: number } {
  const nFile = filePoints.length / 3;
  const nDerived = lin.derived.offsets.length - 1;
  const total = nFile + nDerived;
  if (nDerived === 0 && !dropUnused) {
    // Linear cells only: the file's points and ids as they are.
    const map = new Int32Array(nFile);
    for (let i = 0; i < nFile; i++) map[i] = i;
    return { points: filePoints, map, used: nFile };
  }
  const usedFlag = new Uint8Array(total);
  const conn = lin.connectivity;
  if (!dropUnused) usedFlag.fill(1, 0, nFile);
  for (let i = 0; i < conn.length; i++) usedFlag[conn[i]] = 1;
  const map = new Int32Array(total).fill(-1);
  let used = 0;
  for (let i = 0; i < total; i++) if (usedFlag[i]) map[i] = used++;
  const points = new Float64Array(used * 3);
  const { offsets, ids, weights } = lin.derived;
  for (let i = 0; i < total; i++) {
    const o = map[i];
    if (o < 0) continue;
    if (i < nFile) {
      points[3 * o] = filePoints[3 * i];
      points[3 * o + 1] = filePoints[3 * i + 1];
      points[3 * o + 2] = filePoints[3 * i + 2];
    } else {
      const d = i - nFile;
      let x = 0;
      let y = 0;
      let z = 0;
      for (let k = offsets[d]; k < offsets[d + 1]; k++) {
        const w = weights[k];
        const q = 3 * ids[k];
        x += w * filePoints[q];
        y += w * filePoints[q + 1];
        z += w * filePoints[q + 2];
      }
      points[3 * o] = x;
      points[3 * o + 1] = y;
      points[3 * o + 2] = z;
    }
  }
  for (let i = 0; i < conn.length; i++) conn[i] = map[conn[i]];
  return { points, map, used };
}

export function finalizeMesh(p: ParsedMesh, opts: FinalizeOptions): MeshData {
  const nFilePoints = p.points.length / 3;
  checkTimeStep(p, opts.timeStep);
  checkStructure(p, nFilePoints);
  const mode = opts.higherOrder ?? (opts.linearizeQuadratic ? 'corners' : 'subdivide');
  const lin = toLinearCells(p, nFilePoints, mode);
  const warnings = [...p.warnings, ...lin.warnings];
  const conversions = [...p.conversions, ...lin.conversions];
  const ncells = lin.cellTypes.length;
  if (ncells === 0) {
    const hidden = hidden3DCells(p);
    if (hidden > 0) invalid(`all ${hidden} 3D cells are hidden (blanked or ghost cells)`);
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      `the file has no 3D cells (${describeCellTypes(p.cellTypes)}); zsweep renders volume meshes (tetrahedra, hexahedra, wedges, pyramids and the cells that convert to them)`,
    );
  }
  // Corner-only cells leave their other nodes unused: those are dropped, as they are not part
  // of the mesh rendered (their scalars would widen the range).
  const { points, map, used } = compactPoints(p.points, lin, mode === 'corners');
  const dropped = nFilePoints + (lin.derived.offsets.length - 1) - used;
  if (dropped > 0) conversions.push(`dropped ${dropped} points that no rendered cell uses; points renumbered in file order`);
  const coincident = coincidentCells(points, lin.cellTypes, lin.connectivity);
  if (coincident > 0) {
    warnings.push(
      `${coincident} of ${lin.cellTypes.length} cells coincide with another cell through points of their own (the same mesh written twice, ` +
        'e.g. a parallel file whose every piece holds the whole mesh?): overlapping cells cancel, and the image shows less than the cells',
    );
  }

  const scalar = computeScalars(p.arrays, opts.scalar, {
    nFilePoints,
    nFileCells: p.cellTypes.length,
    lin,
    map,
    npoints: used,
    ranges: opts.arrayRanges,
    noArrays: p.noArrays,
  });
  warnings.push(...scalar.warnings);
  conversions.push(...scalar.conversions);
  const scalars = scalar.values;

  // Points no rendered cell uses keep their ids but are ignored: they set neither the bounds
  // nor the scalar range (a stray point, a hidden cell's, one a cell-data mean left at 0).
  const rendered = new Uint8Array(used);
  for (let i = 0; i < lin.connectivity.length; i++) rendered[lin.connectivity[i]] = 1;
  let smin = Infinity;
  let smax = -Infinity;
  const bounds: MeshData['bounds'] = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < used; i++) {
    if (!rendered[i]) continue;
    const v = scalars[i];
    if (v < smin) smin = v;
    if (v > smax) smax = v;
    for (let a = 0; a < 3; a++) {
      const x = points[3 * i + a];
      if (x < bounds[2 * a]) bounds[2 * a] = x;
      if (x > bounds[2 * a + 1]) bounds[2 * a + 1] = x;
    }
  }

  const byType = new Map(countTypes(lin.cellTypes));
  const cellCounts = {
    tetra: byType.get(10) ?? 0,
    pyramid: byType.get(14) ?? 0,
    wedge: byType.get(13) ?? 0,
    hexahedron: byType.get(12) ?? 0,
  };
  const fileCellCounts: Record<string, number> = {};
  for (const [t, n] of countTypes(p.cellTypes)) fileCellCounts[cellTypeName(t)] = n;

  return {
    points,
    scalars,
    cellTypes: lin.cellTypes,
    connectivity: lin.connectivity,
    scalarRange: [smin, smax],
    bounds,
    report: {
      format: p.format,
      points: used,
      cells: ncells,
      cellCounts,
      fileCells: p.cellTypes.length,
      fileCellCounts,
      scalarName: scalar.name,
      availableScalars: scalar.labels,
      arrays: scalar.arrays,
      ...(p.blocks ? { blocks: p.blocks } : {}),
      ...(p.timeSteps ? { timeSteps: p.timeSteps, timeStep: p.timeStep ?? 0 } : {}),
      conversions,
      warnings,
    },
  };
}

/** [VTK type, count] of the types present, in type order. */
function countTypes(types: Uint8Array): [number, number][] {
  const n = new Uint32Array(256);
  for (let c = 0; c < types.length; c++) n[types[c]]++;
  const out: [number, number][] = [];
  for (let t = 0; t < 256; t++) if (n[t] > 0) out.push([t, n[t]]);
  return out;
}

function describeCellTypes(types: Uint8Array): string {
  return countTypes(types)
    .map(([t, k]) => cellTypeCount(k, t))
    .join(', ');
}

/** Hidden cells that are not lower-dimensional: what a file whose every cell is hidden had. */
function hidden3DCells(p: ParsedMesh): number {
  let n = 0;
  if (p.hiddenCells)
    for (let c = 0; c < p.cellTypes.length; c++) if (p.hiddenCells[c] && !LOWER_DIMENSIONAL.has(p.cellTypes[c])) n++;
  return n;
}

/** A time step asked of a file with one (those set no timeSteps): refused as Gmsh's reader does. */
function checkTimeStep(p: ParsedMesh, step: number | undefined): void {
  if (step !== undefined && step > 0 && !p.timeSteps) {
    throw new ZSweepError('INVALID_ARGUMENT', `time step ${step}: the file has one (0)`);
  }
}
