/**
 * Cells of a structured dataset (ImageData, RectilinearGrid, StructuredGrid; legacy
 * STRUCTURED_POINTS, RECTILINEAR_GRID, STRUCTURED_GRID), in VTK's order: points vary fastest
 * in x, then y, then z, and cell (i, j, k) has index i + (nx-1) * (j + (ny-1) * k).
 * Axis-aligned grids give voxels (VTK 11), curvilinear ones hexahedra (12), as VTK's own
 * conversion to an unstructured grid does. A grid that is flat in one or two axes (one
 * point layer) has no 3D cells: its cells are quads or lines, which the loaders count and
 * leave out like any lower-dimensional cell.
 */
import { ZSweepError } from '../core/errors';

export interface GridCells {
  cellTypes: Uint8Array;
  offsets: Uint32Array;
  connectivity: Uint32Array;
}

/** Points of an axis-aligned grid from its axis coordinates (x fastest). */
export function rectilinearPoints(x: ArrayLike<number>, y: ArrayLike<number>, z: ArrayLike<number>): Float64Array {
  const nx = x.length;
  const ny = y.length;
  const nz = z.length;
  const out = new Float64Array(nx * ny * nz * 3);
  let o = 0;
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        out[o++] = x[i];
        out[o++] = y[j];
        out[o++] = z[k];
      }
    }
  }
  return out;
}

/** Points of an image (origin, spacing, x fastest); `direction` is a 3x3 row-major matrix. */
export function imagePoints(
  dims: [number, number, number],
  origin: ArrayLike<number>,
  spacing: ArrayLike<number>,
  direction?: ArrayLike<number>,
): Float64Array {
  const [nx, ny, nz] = dims;
  const out = new Float64Array(nx * ny * nz * 3);
  const d = direction ?? [1, 0, 0, 0, 1, 0, 0, 0, 1];
  let o = 0;
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const a = i * spacing[0];
        const b = j * spacing[1];
        const c = k * spacing[2];
        out[o++] = origin[0] + d[0] * a + d[1] * b + d[2] * c;
        out[o++] = origin[1] + d[3] * a + d[4] * b + d[5] * c;
        out[o++] = origin[2] + d[6] * a + d[7] * b + d[8] * c;
      }
    }
  }
  return out;
}

/**
 * Points a structured grid may have without the file holding data for them: an image's or a
 * grid's points are implied by its header, so a tiny file could ask for billions. Past this, a
 * grid may have one point per byte of its file's data (a grid with data arrays has at least
 * that; compressed data counts as what it may inflate to).
 */
export const MAX_EMPTY_GRID_POINTS = 2 ** 22;

/** Largest point count a structured grid may have: its coordinates (24 bytes a point) in one 4 GiB array. */
const MAX_GRID_POINTS = Math.floor(2 ** 32 / 24);

const parseError = (m: string): never => {
  throw new ZSweepError('PARSE_ERROR', m);
};

/**
 * The one size rule of structured grids (legacy and XML readers): at most
 * max(MAX_EMPTY_GRID_POINTS, fileBytes * inflation) points, checked before anything of that
 * size is allocated. `inflation`: how many bytes one file byte of data may decode to (the zlib
 * ratio for a compressed file with arrays, else 1). `what` names the extent ("DIMENSIONS 2 x 3
 * x 4", "Extent ..."). Returns the point count.
 */
export function checkGridSize(
  dims: [number, number, number],
  fileBytes: number,
  what: string,
  fail: (m: string) => never = parseError,
  inflation = 1,
): number {
  const n = dims[0] * dims[1] * dims[2];
  if (n > Math.min(MAX_GRID_POINTS, Math.max(MAX_EMPTY_GRID_POINTS, fileBytes * inflation))) {
    const data = inflation > 1 ? `, compressed at most ${inflation}:1,` : '';
    fail(
      `${what} make ${n} points, more than the file's ${fileBytes} bytes${data} hold data for (a grid may have ${MAX_EMPTY_GRID_POINTS} points, or one per byte of its data)`,
    );
  }
  return n;
}

/**
 * The cells of an nx x ny x nz point grid (its size checked by checkGridSize). `voxels`:
 * axis-aligned (VTK 11, else 12). Grids
 * with a single layer in an axis produce quads (9), and in two axes lines (3), so that the
 * loaders report them as lower-dimensional cells.
 */
export function gridCells(dims: [number, number, number], voxels: boolean, what: string): GridCells {
  const [nx, ny, nz] = dims;
  for (const n of dims) {
    if (!Number.isInteger(n) || n < 1)
      throw new ZSweepError('PARSE_ERROR', `${what}: dimensions ${dims.join(' x ')} are not positive integers`);
  }
  // Axes with more than one point layer; cells span those.
  const axes = [nx, ny, nz].map((n, a) => (n > 1 ? a : -1)).filter((a) => a >= 0);
  const cx = Math.max(nx - 1, 1);
  const cy = Math.max(ny - 1, 1);
  const cz = Math.max(nz - 1, 1);
  const ncells = axes.length === 0 ? 0 : cx * cy * cz;
  const per = axes.length === 3 ? 8 : axes.length === 2 ? 4 : axes.length === 1 ? 2 : 0;
  const type = axes.length === 3 ? (voxels ? 11 : 12) : axes.length === 2 ? 9 : 3;
  const cellTypes = new Uint8Array(ncells).fill(type);
  const offsets = new Uint32Array(ncells + 1);
  const connectivity = new Uint32Array(ncells * per);
  const id = (i: number, j: number, k: number) => i + nx * (j + ny * k);
  let w = 0;
  let c = 0;
  for (let k = 0; k < cz; k++) {
    for (let j = 0; j < cy; j++) {
      for (let i = 0; i < cx; i++) {
        const di = nx > 1 ? 1 : 0;
        const dj = ny > 1 ? 1 : 0;
        const dk = nz > 1 ? 1 : 0;
        if (per === 8) {
          if (voxels) {
            // Voxel order: x fastest, then y, then z.
            connectivity[w++] = id(i, j, k);
            connectivity[w++] = id(i + 1, j, k);
            connectivity[w++] = id(i, j + 1, k);
            connectivity[w++] = id(i + 1, j + 1, k);
            connectivity[w++] = id(i, j, k + 1);
            connectivity[w++] = id(i + 1, j, k + 1);
            connectivity[w++] = id(i, j + 1, k + 1);
            connectivity[w++] = id(i + 1, j + 1, k + 1);
          } else {
            // Hexahedron order: the bottom quad counter-clockwise, then the top.
            connectivity[w++] = id(i, j, k);
            connectivity[w++] = id(i + 1, j, k);
            connectivity[w++] = id(i + 1, j + 1, k);
            connectivity[w++] = id(i, j + 1, k);
            connectivity[w++] = id(i, j, k + 1);
            connectivity[w++] = id(i + 1, j, k + 1);
            connectivity[w++] = id(i + 1, j + 1, k + 1);
            connectivity[w++] = id(i, j + 1, k + 1);
          }
        } else if (per === 4) {
          const [a, b] = axes;
          const step = (ax: number) => [ax === 0 ? 1 : 0, ax === 1 ? 1 : 0, ax === 2 ? 1 : 0];
          const sa = step(a);
          const sb = step(b);
          connectivity[w++] = id(i, j, k);
          connectivity[w++] = id(i + sa[0], j + sa[1], k + sa[2]);
          connectivity[w++] = id(i + sa[0] + sb[0], j + sa[1] + sb[1], k + sa[2] + sb[2]);
          connectivity[w++] = id(i + sb[0], j + sb[1], k + sb[2]);
        } else if (per === 2) {
          connectivity[w++] = id(i, j, k);
          connectivity[w++] = id(i + di, j + dj, k + dk);
        }
        offsets[++c] = w;
      }
    }
  }
  return { cellTypes, offsets, connectivity };
}

/**
 * Hidden cells of a structured grid from vtkGhostType arrays (either may be absent): a cell is
 * left out when it is HIDDENCELL (32) or DUPLICATECELL (1), or uses a HIDDENPOINT (2) point.
 */
export function hiddenGridCells(
  grid: GridCells,
  cellGhost: ArrayLike<number> | undefined,
  pointGhost: ArrayLike<number> | undefined,
): Uint8Array | undefined {
  if (!cellGhost && !pointGhost) return undefined;
  const n = grid.cellTypes.length;
  const hidden = new Uint8Array(n);
  let any = false;
  for (let c = 0; c < n; c++) {
    let h = cellGhost ? (cellGhost[c] & 33) !== 0 : false;
    if (!h && pointGhost) {
      for (let w = grid.offsets[c]; w < grid.offsets[c + 1]; w++) {
        if (pointGhost[grid.connectivity[w]] & 2) {
          h = true;
          break;
        }
      }
    }
    if (h) {
      hidden[c] = 1;
      any = true;
    }
  }
  return any ? hidden : undefined;
}
