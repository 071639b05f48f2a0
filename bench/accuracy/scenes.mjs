// The fixed scenes of the error-against-run-time benchmark: a mesh (a file
// read with the library's loader, or a generator), a transfer function and a
// camera. Changing any of them changes the reference cache key.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { mixedCellMesh, stiffSlab, stiffTransferFunction } from './generators.mjs';

const REPO = new URL('../../', import.meta.url).pathname;
const DATA = process.env.ZSWEEP_DATA ?? join(REPO, '../shared/data');

function json(rel) {
  return JSON.parse(readFileSync(join(REPO, rel), 'utf8'));
}

/** Eye on the direction dir from the box centre, far enough for the box to fit. */
function frame(bounds, dir, projection, fovy = 36, up = [0, 0, 1], fill = 1) {
  const c = [0, 1, 2].map((k) => (bounds[2 * k] + bounds[2 * k + 1]) / 2);
  const r = 0.5 * Math.hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
  const l = Math.hypot(...dir);
  const d = dir.map((x) => x / l);
  if (projection === 'orthographic') {
    const eye = c.map((x, k) => x + 3 * r * d[k]);
    return { eye, target: c, up, projection, height: (2 * r) / fill };
  }
  const dist = r / Math.sin(((fovy / 2) * Math.PI) / 180) / fill;
  return { eye: c.map((x, k) => x + dist * d[k]), target: c, up, projection, fovy };
}

/**
 * @typedef {{
 *   id: string, title: string, cells: string,
 *   source: { file: string } | { generate: () => import('../lib/scene.mjs').MeshArrays },
 *   tf: import('../lib/scene.mjs').TransferFunction | null, // null: another scene's, set below
 *   camera: (bounds: number[]) => import('../lib/scene.mjs').Camera,
 *   quick?: boolean,  // part of --quick
 * }} Scene
 */

/** @type {Scene[]} */
export const SCENES = [
  {
    id: 'spx',
    title: 'SPX',
    cells: '12,936 tets',
    source: { file: join(REPO, 'public/data/spx.off') },
    tf: json('scripts/default-scene/spx.tf.json'),
    camera: () => json('scripts/default-scene/spx.camera.json'),
    quick: true,
  },
  {
    id: 'bluntfin_tet',
    title: 'Blunt Fin (tets)',
    cells: '187,395 tets',
    source: { file: join(DATA, 'bluntfin/bluntfin_tet.vtk') },
    tf: {
      points: [
        [0.19, 0.1, 0.2, 0.8, 0],
        [0.6, 0.1, 0.3, 0.9, 0.02],
        [1.0, 0.2, 0.8, 0.7, 0.15],
        [1.6, 0.95, 0.85, 0.3, 0.5],
        [1.6, 0.95, 0.55, 0.1, 0.25],
        [3.0, 0.85, 0.15, 0.1, 1.2],
        [4.98, 1, 1, 1, 3],
      ],
    },
    camera: (b) => frame(b, [-0.45, -0.6, 0.75], 'perspective', 36),
  },
  {
    id: 'bluntfin_hex',
    title: 'Blunt Fin (hexes)',
    cells: '37,479 hexes',
    source: { file: join(DATA, 'bluntfin/bluntfin_hex.vtk') },
    tf: null, // the tet scene's, set below
    camera: (b) => frame(b, [-0.45, -0.6, 0.75], 'perspective', 36),
  },
  {
    id: 'lox_post',
    title: 'LOx post',
    cells: '513,375 tets',
    source: { file: join(DATA, 'lox_post/post_tet.vtk') },
    tf: {
      // A quarter of the points (StagnationEnergy < 1.54) is invisible: skipping matters.
      points: [
        [-0.55, 0.2, 0.2, 0.8, 0],
        [1.54, 0.2, 0.3, 0.9, 0],
        [1.8, 0.2, 0.7, 0.9, 0.05],
        [2.2, 0.9, 0.9, 0.4, 0.15],
        [2.2, 0.9, 0.5, 0.2, 0.05],
        [3.0, 0.9, 0.2, 0.1, 0.4],
        [4.4, 1, 1, 1, 1.5],
      ],
      scale: 0.35,
    },
    camera: (b) => frame(b, [0.35, -0.55, 0.75], 'perspective', 34),
  },
  {
    id: 'notch',
    title: 'Notched plate (hex + wedge)',
    cells: '2,188 hexes + 4 wedges',
    source: { file: join(REPO, 'public/data/notch_stress.vtk') },
    tf: {
      points: [
        [3e3, 0.1, 0.1, 0.5, 2],
        [1e6, 0.1, 0.6, 0.9, 10],
        [2e6, 0.3, 0.9, 0.4, 30],
        [4e6, 0.95, 0.8, 0.2, 60],
        [8.2e6, 1, 0.2, 0.1, 150],
      ],
    },
    camera: (b) => frame(b, [0.1, -0.35, 1], 'orthographic', 36, [0, 1, 0], 2.2),
    quick: true,
  },
  {
    id: 'mixed4',
    title: 'Generated, all four cell types',
    cells: '6^3 cubes: hex, 6 tets, 2 wedges or 6 pyramids',
    source: { generate: () => mixedCellMesh(6) },
    tf: {
      points: [
        [0.2, 0.1, 0.3, 0.9, 0.05],
        [0.4, 0.2, 0.9, 0.6, 0.6],
        [0.5, 0.95, 0.9, 0.3, 1.5],
        [0.5, 0.9, 0.4, 0.1, 0.4],
        [0.7, 0.9, 0.1, 0.3, 1.2],
        [0.85, 1, 1, 1, 2.5],
      ],
    },
    camera: (b) => frame(b, [0.6, -0.45, 0.65], 'orthographic'),
    quick: true,
  },
  {
    id: 'stiff',
    title: 'Stiff: tau 1e-6..1e5 per unit, steps',
    cells: '16x4x4 cubes as 6 tets',
    source: { generate: () => stiffSlab() },
    tf: stiffTransferFunction(),
    camera: (b) => frame(b, [0.15, -0.35, 1], 'orthographic', 36, [0, 1, 0], 1.6),
    quick: true,
  },
  {
    id: 'inside',
    title: 'Camera inside (all four types)',
    cells: '6^3 cubes, eye in the mesh, fovy 70',
    source: { generate: () => mixedCellMesh(6) },
    tf: null, // mixed4's, set below
    camera: () => ({ eye: [2.35, 2.65, 3.1], target: [5.5, 4.2, 3.6], up: [0, 0, 1], projection: 'perspective', fovy: 70 }),
    quick: true,
  },
];

/** The scene with this id (the list above has it). */
const scene = (id) => /** @type {Scene} */ (SCENES.find((s) => s.id === id));
scene('bluntfin_hex').tf = scene('bluntfin_tet').tf;
scene('inside').tf = { .../** @type {import('../lib/scene.mjs').TransferFunction} */ (scene('mixed4').tf), scale: 0.4 };
