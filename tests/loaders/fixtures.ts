/**
 * The generated fixtures in tests/loaders/fixtures: one small mixed mesh (hexahedron, wedge,
 * pyramid, tetrahedra) written in every legacy-VTK and VTU variant the loaders read.
 * fixtures.test.ts checks the committed files equal this output; to regenerate them run
 *   UPDATE_FIXTURES=1 npx vitest run tests/loaders/fixtures.test.ts
 */
import type { LegacyBlock, NamedArray, SerialMesh, VtuMesh, VtuOptions } from './serialize';
import { writeLegacyVtk, writeVtu } from './serialize';

/** Points: unit cube 0-7 (VTK hexahedron order), wedge top 8-9, pyramid apex 10, tet tip 11. */
export const MODEL_POINTS = [
  0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0.5, 0, 2, 0.5, 1, 2, 0.5, 0.5, -1, 2.25, 0.5, 0.5,
];
export const MODEL_CELLS = [
  [0, 1, 2, 3, 4, 5, 6, 7], // hexahedron
  [4, 5, 8, 7, 6, 9], // wedge
  [0, 3, 2, 1, 10], // pyramid
  [1, 2, 5, 11], // tetra
  [2, 6, 5, 11], // tetra
];
export const MODEL_TYPES = [12, 13, 14, 10, 10];
export const NP = MODEL_POINTS.length / 3;
export const NC = MODEL_CELLS.length;

const seq = <T = number>(n: number, f: (i: number) => T): T[] => Array.from({ length: n }, (_, i) => f(i));

/** The one-component arrays every fixture holds, with their values. */
export const MODEL_POINT_SCALARS: NamedArray[] = [
  { name: 'temp', type: 'float32', ncomp: 1, values: seq(NP, (i) => Math.fround(300 + 7.25 * i - 0.1 * i * i)) },
  { name: 'pressure', type: 'float64', ncomp: 1, values: seq(NP, (i) => 1e5 + 1 / (i + 3)) },
];
export const MODEL_CELL_SCALARS: NamedArray[] = [
  { name: 'mat', type: 'int32', ncomp: 1, values: [3, -1, 7, 2, 2] },
  { name: 'quality', type: 'float32', ncomp: 1, values: seq(NC, (i) => Math.fround(0.5 + i / 8)) },
];
const VEL: NamedArray = { name: 'vel', type: 'float64', ncomp: 3, values: seq(3 * NP, (i) => Math.sin(i) * 10) };

/** Legacy blocks of every kind between the scalars: a wrong skip size garbles what follows. */
export function legacyModel(): SerialMesh {
  const [temp, pressure] = MODEL_POINT_SCALARS;
  const [mat, quality] = MODEL_CELL_SCALARS;
  const pointData: LegacyBlock[] = [
    { kind: 'SCALARS', array: temp, metadata: true },
    { kind: 'VECTORS', array: VEL, metadata: true },
    { kind: 'SCALARS', array: { name: 'rgb', type: 'uint8', ncomp: 3, values: seq(3 * NP, (i) => (i * 37) & 255) } },
    { kind: 'NORMALS', array: { name: 'n', type: 'float32', ncomp: 3, values: seq(3 * NP, (i) => Math.fround(i / 7)) } },
    { kind: 'TENSORS', array: { name: 't', type: 'float64', ncomp: 9, values: seq(9 * NP, (i) => i * 0.5) } },
    { kind: 'TENSORS6', array: { name: 't6', type: 'float32', ncomp: 6, values: seq(6 * NP, (i) => i) } },
    {
      kind: 'TEXTURE_COORDINATES',
      array: { name: 'uv', type: 'float32', ncomp: 2, values: seq(2 * NP, (i) => Math.fround(i / 3)) },
    },
    { kind: 'COLOR_SCALARS', name: 'col', ncomp: 4, values: seq(4 * NP, (i) => (i % 5) / 4) },
    { kind: 'LOOKUP_TABLE', name: 'lut', rgba: seq(12, (i) => (i % 3) / 2) },
    {
      kind: 'FIELD',
      name: 'FieldData',
      metadata: true,
      arrays: [
        pressure,
        { name: 'stress', type: 'float32', ncomp: 6, values: seq(6 * NP, (i) => i - 3) },
        { name: 'count', type: 'int16', ncomp: 1, values: seq(NP, (i) => i * 3 - 5) },
        { name: 'wrong', type: 'float32', ncomp: 1, values: [1, 2, 3] },
      ],
    },
    { kind: 'GLOBAL_IDS', array: { name: 'gid', type: 'int32', ncomp: 1, values: seq(NP, (i) => 100 + i) } },
    { kind: 'STRINGS', name: 'labels', values: seq(NP, (i) => `p ${i}`) },
    { kind: 'SCALARS', array: { name: 'id64', type: 'int64', ncomp: 1, values: seq(NP, (i) => 2 ** 40 + i) }, omitNcomp: true },
    { kind: 'SCALARS', array: { name: 'my var', type: 'int16', ncomp: 1, values: seq(NP, (i) => 5 - 2 * i) } },
  ];
  const cellData: LegacyBlock[] = [
    { kind: 'SCALARS', array: mat },
    { kind: 'VECTORS', array: { name: 'cv', type: 'float32', ncomp: 3, values: seq(3 * NC, (i) => i) } },
    { kind: 'FIELD', name: 'cf', arrays: [quality] },
  ];
  return {
    points: MODEL_POINTS,
    cellTypes: MODEL_TYPES,
    cells: MODEL_CELLS,
    fieldData: [{ name: 'Properties', type: 'float32', ncomp: 4, values: [1, 1, 1000, 46] }],
    pointData,
    cellData,
  };
}

/** The one-component arrays of legacyModel, in file order, as availableScalars lists them. */
export const LEGACY_SCALARS: { label: string; assoc: 'point' | 'cell'; values: ArrayLike<number> }[] = [
  { label: 'temp', assoc: 'point', values: MODEL_POINT_SCALARS[0].values },
  { label: 'pressure', assoc: 'point', values: MODEL_POINT_SCALARS[1].values },
  { label: 'count', assoc: 'point', values: seq(NP, (i) => i * 3 - 5) },
  { label: 'id64', assoc: 'point', values: seq(NP, (i) => 2 ** 40 + i) },
  { label: 'my var', assoc: 'point', values: seq(NP, (i) => 5 - 2 * i) },
  { label: 'mat', assoc: 'cell', values: MODEL_CELL_SCALARS[0].values },
  { label: 'quality', assoc: 'cell', values: MODEL_CELL_SCALARS[1].values },
];

export function vtuModel(): VtuMesh {
  return {
    points: MODEL_POINTS,
    cellTypes: MODEL_TYPES,
    cells: MODEL_CELLS,
    pointData: [MODEL_POINT_SCALARS[0], VEL, MODEL_POINT_SCALARS[1]],
    cellData: MODEL_CELL_SCALARS,
  };
}

export const VTU_VARIANTS: Record<string, VtuOptions> = {
  'ascii.vtu': { format: 'ascii' },
  'binary_base64.vtu': { format: 'binary' },
  'binary_base64_uint64.vtu': { format: 'binary', headerType: 'UInt64', idType: 'int32', pointType: 'float64' },
  'binary_zlib.vtu': { format: 'binary', compressed: true, blockSize: 64 },
  'binary_zlib_uint64.vtu': { format: 'binary', compressed: true, headerType: 'UInt64', blockSize: 100 },
  'appended_raw.vtu': { format: 'appended', encoding: 'raw' },
  'appended_raw_zlib.vtu': { format: 'appended', encoding: 'raw', compressed: true, blockSize: 48 },
  'appended_raw_uint64.vtu': { format: 'appended', encoding: 'raw', headerType: 'UInt64', pointType: 'float64' },
  'appended_base64.vtu': { format: 'appended', encoding: 'base64' },
  'appended_base64_zlib_uint64.vtu': { format: 'appended', encoding: 'base64', compressed: true, headerType: 'UInt64' },
  'bigendian_binary.vtu': { format: 'binary', byteOrder: 'BigEndian', pointType: 'float64' },
  'bigendian_appended_raw_zlib.vtu': {
    format: 'appended',
    encoding: 'raw',
    compressed: true,
    byteOrder: 'BigEndian',
    blockSize: 64,
  },
};

export const LEGACY_VARIANTS: Record<string, Parameters<typeof writeLegacyVtk>[1]> = {
  'blocks_ascii_4.2.vtk': { binary: false, version: '4.2' },
  'blocks_binary_4.2.vtk': { binary: true, version: '4.2' },
  'blocks_binary_4.2_double.vtk': { binary: true, version: '4.2', pointType: 'float64' },
  'blocks_ascii_5.1.vtk': { binary: false, version: '5.1', idType: 'int64' },
  'blocks_binary_5.1_int64.vtk': { binary: true, version: '5.1', idType: 'int64', pointType: 'float64' },
  'blocks_binary_5.1_int32.vtk': { binary: true, version: '5.1', idType: 'int32' },
  'blocks_binary_3.0.vtk': { binary: true, version: '3.0' },
};

/** Every generated fixture: file name -> bytes. */
export function generatedFixtures(): Map<string, Uint8Array> {
  const out = new Map<string, Uint8Array>();
  for (const [name, o] of Object.entries(VTU_VARIANTS)) out.set(name, writeVtu(vtuModel(), o));
  for (const [name, o] of Object.entries(LEGACY_VARIANTS)) out.set(name, writeLegacyVtk(legacyModel(), o));
  return out;
}
