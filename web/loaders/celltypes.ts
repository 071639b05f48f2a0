/** VTK cell type ids, names, and what zsweep accepts. */
import { ZSweepError } from '../core/errors';

/** Names of VTK's cell types (vtkCellType.h), for error messages. */
const VTK_CELL_NAMES: Record<number, string> = {
  0: 'empty cell',
  1: 'vertex',
  2: 'poly vertex',
  3: 'line',
  4: 'poly line',
  5: 'triangle',
  6: 'triangle strip',
  7: 'polygon',
  8: 'pixel',
  9: 'quad',
  10: 'tetra',
  11: 'voxel',
  12: 'hexahedron',
  13: 'wedge',
  14: 'pyramid',
  15: 'pentagonal prism',
  16: 'hexagonal prism',
  21: 'quadratic edge',
  22: 'quadratic triangle',
  23: 'quadratic quad',
  24: 'quadratic tetra',
  25: 'quadratic hexahedron',
  26: 'quadratic wedge',
  27: 'quadratic pyramid',
  28: 'biquadratic quad',
  29: 'triquadratic hexahedron',
  30: 'quadratic linear quad',
  31: 'quadratic linear wedge',
  32: 'biquadratic quadratic wedge',
  33: 'biquadratic quadratic hexahedron',
  34: 'biquadratic triangle',
  35: 'cubic line',
  36: 'quadratic polygon',
  37: 'triquadratic pyramid',
  41: 'convex point set',
  42: 'polyhedron',
  51: 'parametric curve',
  52: 'parametric surface',
  53: 'parametric tri surface',
  54: 'parametric quad surface',
  55: 'parametric tetra region',
  56: 'parametric hex region',
  60: 'higher order edge',
  61: 'higher order triangle',
  62: 'higher order quad',
  63: 'higher order polygon',
  64: 'higher order tetrahedron',
  65: 'higher order wedge',
  66: 'higher order pyramid',
  67: 'higher order hexahedron',
  68: 'Lagrange curve',
  69: 'Lagrange triangle',
  70: 'Lagrange quadrilateral',
  71: 'Lagrange tetrahedron',
  72: 'Lagrange hexahedron',
  73: 'Lagrange wedge',
  74: 'Lagrange pyramid',
  75: 'Bezier curve',
  76: 'Bezier triangle',
  77: 'Bezier quadrilateral',
  78: 'Bezier tetrahedron',
  79: 'Bezier hexahedron',
  80: 'Bezier wedge',
  81: 'Bezier pyramid',
};

export function cellTypeName(t: number): string {
  return VTK_CELL_NAMES[t] ?? 'not a VTK cell type';
}

/** Point count of each cell type zsweep renders. */
export const LINEAR_POINT_COUNT: Readonly<Record<number, number>> = { 10: 4, 12: 8, 13: 6, 14: 5 };

/**
 * Quadratic (and triquadratic) cells whose first nodes are the corners of a linear cell,
 * in VTK order: linearizeQuadratic keeps those corners.
 */
export const QUADRATIC_TO_LINEAR: Readonly<Record<number, { linear: number; points: number }>> = {
  24: { linear: 10, points: 10 },
  25: { linear: 12, points: 20 },
  26: { linear: 13, points: 15 },
  27: { linear: 14, points: 13 },
  29: { linear: 12, points: 27 },
};

/** Checks that a cell type read as an integer fits the Uint8 cellTypes array. */
export function checkCellTypeValue(cell: number, t: number): void {
  if (!Number.isInteger(t) || t < 0 || t > 255) {
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      `cell ${cell} has VTK type ${t}, which is not a VTK cell type; supported: 10, 12, 13, 14`,
    );
  }
}
