/** Plain data that crosses between the loaders, the WASM wrapper and the viewer. */

/** VTK cell type ids: 10 tetra, 12 hexahedron, 13 wedge, 14 pyramid. */
export type CellTypeId = 10 | 12 | 13 | 14;

export interface MeshLoadReport {
  /** The file's format ('vtk-ascii' / 'vtk-binary' for legacy VTK; the XML kinds by extension). */
  format:
    | 'toff'
    | 'vtk-ascii'
    | 'vtk-binary'
    | 'vtu'
    | 'vti'
    | 'vts'
    | 'vtr'
    | 'pvtu'
    | 'pvti'
    | 'pvts'
    | 'pvtr'
    | 'vtm'
    | 'pvd'
    | 'msh';
  /** Points and cells given to the core (after conversions). */
  points: number;
  cells: number;
  cellCounts: { tetra: number; pyramid: number; wedge: number; hexahedron: number };
  /** Cells in the file, and their count by VTK cell type name. */
  fileCells?: number;
  fileCellCounts?: Record<string, number>;
  /** The label of the scalar rendered ('' when the file has no data array: constant 0). */
  scalarName: string;
  /** Every scalar the file offers, by ParaView's labels ("p", "U (Magnitude)", "U (X)", ...). */
  availableScalars: string[];
  /** The file's data arrays (range only when asked for, as `zsweep info` does). */
  arrays?: { name: string; association: 'point' | 'cell'; components: number; range?: [number, number] }[];
  /** Pieces or blocks merged (.pvtu, .vtm, multi-piece files). */
  blocks?: string[];
  /** Time steps of the file (.pvd, Gmsh, ...), and the one read. */
  timeSteps?: { index: number; time: number; file?: string }[];
  timeStep?: number;
  /** e.g. "cell scalar 'X' averaged to points" */
  conversions: string[];
  warnings: string[];
}

/** A mesh as typed arrays, ready for the renderer. */
export interface MeshData {
  points: Float64Array; // xyz interleaved
  scalars: Float32Array; // one per point
  cellTypes: Uint8Array; // VTK ids
  connectivity: Uint32Array; // vertex ids of all cells, concatenated
  scalarRange: [number, number];
  bounds: [number, number, number, number, number, number]; // xmin xmax ymin ymax zmin zmax
  report: MeshLoadReport;
}

/** The contract's transfer-function JSON: points [s, r, g, b, tau], sorted by s. */
export interface TransferFunctionJSON {
  points: [number, number, number, number, number][];
  scale?: number;
}

/** The contract's camera JSON. */
export type CameraJSON =
  | { eye: number[]; target: number[]; up: number[]; projection: 'orthographic'; height: number }
  | { eye: number[]; target: number[]; up: number[]; projection: 'perspective'; fovy: number };

/** exact: the contract's integral; paper: the seed's closed form; table: pre-integrated weights (error <= 6e-4 of a piece's opacity). */
export type IntegratorName = 'exact' | 'paper' | 'table';

export interface RenderOptions {
  width: number;
  height: number;
  integrator: IntegratorName;
  background: [number, number, number];
  initialK: number;
  reuseOrder: boolean;
  /** Image tiles rendered in parallel (the WASM build has no threads and uses 1). Default 1. */
  threads?: number;
  /** Leave out invisible (tau = 0) and off-screen cells; the image is identical. Default true. */
  skipInvisible?: boolean;
  /** Refuse (OUT_OF_MEMORY, nothing lost) a frame whose estimated memory, mesh included,
   *  exceeds this many bytes; 0 (default): no budget but the 4 GB WebAssembly memory. */
  memoryBudgetBytes?: number;
}

/** What the C++ core reports after setMesh. */
export interface CoreLoadReport {
  points: number;
  cells: number;
  /** Cells of each type as the core counted them (the WASM wrapper always fills this). */
  cellCounts?: { tetra: number; pyramid: number; wedge: number; hexahedron: number };
  invertedCellsReordered: number;
  zeroVolumeCells: number;
  collapsedTrianglesDropped: number;
  triangles: number;
  boundaryTriangles: number;
  boundaryVertices: number;
  cellsKept: number;
  preprocessMs: number;
  /** Sum of |cell volume|, and the volume inside the boundary (what rays see as inside). */
  cellsVolume?: number;
  enclosedVolume?: number;
  /** Zero-volume cells, cells that overlap and cancel (filled by the WASM wrapper). */
  warnings?: string[];
}

export interface RenderStats {
  preprocessMs: number;
  renderMs: number;
  sortMs: number;
  orderReused: boolean;
  facesProjected: number;
  intersections: number;
  maxListLength: number;
  thresholdDoublings: number;
  finalK: number;
  compositingPasses: number;
  cellsKept: number;
  cellsTotal: number;
  /** Insertions landing 0, 1, 2, 3+ places before the list tail. */
  insertionDepthHistogram: [number, number, number, number];
  peakMemoryBytes: number;
  /** Work left out because the scene does not need it (filled by the WASM wrapper). */
  cellsSkippedInvisible?: number;
  cellsSkippedOffscreen?: number;
  facesSkippedInvisible?: number;
  threadsUsed?: number;
  /** Phases of renderMs: the vertex sweep listing faces, binning into tiles, the tiles. */
  collectMs?: number;
  binMs?: number;
  tilesMs?: number;
}
