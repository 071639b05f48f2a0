// Writes the seed corpora of the C++ fuzzers (fuzz/corpus/{mesh,tf,camera}/) from the real
// meshes, transfer functions and cameras, in the byte layout of fuzz/cpp/fuzz_scene.h, plus
// hand-written hostile cases. Run after `npm run build:ts` (it uses dist/lib's loadMesh):
//   node fuzz/seeds/make-seeds.mjs [SHARED_DATA_DIR]
// The output is committed; rerunning rewrites it (deterministically).
import { mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadMesh } from '../../dist/lib/index.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const shared = process.argv[2] ?? join(root, '..', 'shared', 'data');
const out = join(root, 'fuzz', 'corpus');

// ---- The encoding (see fuzz_scene.h) ----
class Bytes {
  constructor() {
    this.a = [];
  }
  u8(v) {
    this.a.push(v & 255);
    return this;
  }
  u16(v) {
    return this.u8(v).u8(v >> 8);
  }
  u32(v) {
    return this.u16(v & 0xffff).u16(v >>> 16);
  }
  small(b) {
    return this.u8(0).u8(b);
  } // tag 0: the kind's small grid
  special(i) {
    return this.u8(6).u8(i);
  } // tag 6: kSpecials[i]
  f64(v) {
    const dv = new DataView(new ArrayBuffer(8));
    dv.setFloat64(0, v, true);
    this.u8(4);
    for (let i = 0; i < 8; i++) this.u8(dv.getUint8(i));
    return this;
  }
  f32(v) {
    const dv = new DataView(new ArrayBuffer(4));
    dv.setFloat32(0, v, true);
    this.u8(5);
    for (let i = 0; i < 4; i++) this.u8(dv.getUint8(i));
    return this;
  }
  // The shortest exact encoding of a number.
  num(v) {
    return Math.fround(v) === v || Number.isNaN(v) ? this.f32(v) : this.f64(v);
  }
  bytes() {
    return Uint8Array.from(this.a);
  }
}
const SPECIAL = {
  zero: 0,
  negzero: 1,
  nan: 4,
  inf: 5,
  neginf: 6,
  e300: 7,
  nege300: 8,
  max: 9,
  min: 11,
  denorm: 12,
  em300: 14,
  em9: 15,
  e9: 16,
  half: 19,
  d180: 20,
  em12: 21,
};

// Options (16x16 unless given), base scene (builtin mesh, TF preset, framing bytes).
function prefix(
  b,
  { w = 16, h = 16, integrator = 0, flags = 3, k = 16, builtin = 0, preset = 0, az = 40, el = 150, dist = 32, proj = 0 } = {},
) {
  b.u8(w - 1)
    .u8(h - 1)
    .u8(integrator)
    .u8(flags)
    .u8(k - 1);
  b.small(0).small(0).small(0); // black background
  b.u8(builtin).u8(preset).u8(az).u8(el).u8(dist).u8(proj);
  return b;
}

// ---- Submeshes of the real meshes ----
const VCOUNT = { 10: 4, 12: 8, 13: 6, 14: 5 };

/** Up to maxCells cells grown from cell `start` through shared vertices, points renumbered. */
function submesh(m, maxCells, start) {
  const nc = m.cellTypes.length;
  const np = m.points.length / 3;
  const off = new Uint32Array(nc + 1);
  for (let c = 0; c < nc; c++) off[c + 1] = off[c] + VCOUNT[m.cellTypes[c]];
  const deg = new Uint32Array(np + 1);
  for (const v of m.connectivity) deg[v + 1]++;
  for (let i = 0; i < np; i++) deg[i + 1] += deg[i];
  const fill = deg.slice(0, np);
  const cellsOf = new Uint32Array(m.connectivity.length);
  for (let c = 0; c < nc; c++) for (let i = off[c]; i < off[c + 1]; i++) cellsOf[fill[m.connectivity[i]]++] = c;
  const taken = new Uint8Array(nc);
  const queue = [start];
  taken[start] = 1;
  const cells = [];
  while (queue.length && cells.length < maxCells) {
    const c = queue.shift();
    cells.push(c);
    for (let i = off[c]; i < off[c + 1]; i++) {
      const v = m.connectivity[i];
      for (let j = deg[v]; j < deg[v + 1]; j++) {
        const d = cellsOf[j];
        if (!taken[d]) {
          taken[d] = 1;
          queue.push(d);
        }
      }
    }
  }
  const map = new Map();
  const points = [];
  const scalars = [];
  const types = [];
  const conn = [];
  for (const c of cells) {
    types.push(m.cellTypes[c]);
    for (let i = off[c]; i < off[c + 1]; i++) {
      const v = m.connectivity[i];
      if (!map.has(v)) {
        map.set(v, scalars.length);
        points.push(m.points[3 * v], m.points[3 * v + 1], m.points[3 * v + 2]);
        scalars.push(m.scalars[v]);
      }
      conn.push(map.get(v));
    }
  }
  return { points, scalars, types, conn };
}

const TYPE_CODE = { 10: 0, 12: 1, 13: 2, 14: 3 };

function encodeMesh(b, m) {
  b.u8(0).u16(m.scalars.length);
  for (let i = 0; i < m.scalars.length; i++) {
    b.u8(0);
    for (let k = 0; k < 3; k++) b.num(m.points[3 * i + k]);
    b.f32(m.scalars[i]);
  }
  b.u16(m.types.length);
  for (const t of m.types) b.u8(TYPE_CODE[t]);
  b.u8(0); // connectivity exactly as the types need
  for (const id of m.conn) b.u8(0).u16(id);
  return b;
}

// ---- Output ----
let written = 0;
function write(target, name, bytes) {
  mkdirSync(join(out, target), { recursive: true });
  writeFileSync(join(out, target, name), bytes);
  written++;
}

for (const t of ['mesh', 'tf', 'camera']) rmSync(join(out, t), { recursive: true, force: true });

const meshes = [
  ['spx', join(root, 'public/data/spx.off')],
  ['post_small_tet', join(root, 'public/data/post_small_tet.vtk')],
  ['notch_stress', join(root, 'public/data/notch_stress.vtk')],
  ['disk_out_ref', join(root, 'public/data/disk_out_ref.vtk')],
  ['slac_pillbox', join(root, 'public/data/slac_pillbox.vtk')],
  ['fea_bracket', join(shared, 'fea_bracket/fea_bracket_tet.vtk')],
  ['bluntfin_hex', join(shared, 'bluntfin/bluntfin_hex.vtk')],
];
const loaded = {};
for (const [name, path] of meshes) {
  if (!existsSync(path)) {
    console.log(`make-seeds: ${path} not found, skipped`);
    continue;
  }
  const m = loadMesh(readFileSync(path), { fileName: path });
  loaded[name] = m;
  const nc = m.cellTypes.length;
  // One piece from the start of the file, one from the middle; and the cells next to the
  // first wedge (notch_stress has 4).
  const starts = [0, Math.floor(nc / 2)];
  const wedge = m.cellTypes.indexOf(13);
  if (wedge >= 0) starts.push(wedge);
  starts.forEach((s, i) => {
    const sub = submesh(m, i === 0 ? 120 : 60, s);
    // Framing camera (0), then the variant byte.
    write(
      'mesh',
      `${name}-${i}`,
      encodeMesh(prefix(new Bytes(), { preset: i, az: 30 * i + 7, proj: i }), sub)
        .u8(0)
        .u8(i)
        .bytes(),
    );
    // A perspective eye inside one of the piece's cells (camera byte 1, then fuzz_scene.h's
    // camera layout: projection, target mode 0, eye mode 3 (centroid) with its cell).
    if (i === 0) {
      const b = encodeMesh(prefix(new Bytes(), { preset: 0, proj: 1 }), sub).u8(1);
      // projection 1, target mode 0, eye mode 3: centroid flag 0, cell 7, edge byte; up mode 0; height; fovy; variant.
      b.u8(1).u8(0).u8(3).u8(0).u16(7).u8(0).u8(0).num(1).num(70).u8(0);
      write('mesh', `${name}-eye-inside`, b.bytes());
    }
  });
}

// Hostile meshes, each from a small real piece.
const base = loaded.spx
  ? submesh(loaded.spx, 8, 100)
  : { points: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1], scalars: [0, 0.3, 0.6, 1], types: [10], conn: [0, 1, 2, 3] };
const hostile = {
  'nan-coordinate': (m) => (m.points[4] = NaN),
  'inf-scalar': (m) => (m.scalars[1] = Infinity),
  'huge-coordinates': (m) => m.points.forEach((v, i) => (m.points[i] = v * 1e300)),
  'denormal-coordinates': (m) => m.points.forEach((v, i) => (m.points[i] = v * 5e-324)),
  'all-points-equal': (m) => m.points.forEach((_, i) => (m.points[i] = 1)),
  'id-out-of-range': (m) => (m.conn[3] = m.scalars.length),
  'repeated-ids': (m) => (m.conn[1] = m.conn[0]),
  'inverted-cells': (m) => {
    for (let c = 0; c < m.types.length; c++)
      if (m.types[c] === 10) [m.conn[4 * c + 1], m.conn[4 * c + 2]] = [m.conn[4 * c + 2], m.conn[4 * c + 1]];
  },
  'duplicated-points': (m) => {
    const n = m.scalars.length;
    for (let i = 0; i < n; i++) {
      m.points.push(m.points[3 * i], m.points[3 * i + 1], m.points[3 * i + 2]);
      m.scalars.push(m.scalars[i]);
    }
    m.conn = m.conn.map((v, i) => (i % 2 ? v + n : v));
  },
  'cell-count-zero': (m) => {
    m.types = [];
    m.conn = [];
  },
};
Object.entries(hostile).forEach(([name, change], i) => {
  const m = structuredClone(base);
  change(m);
  write(
    'mesh',
    `hostile-${name}`,
    encodeMesh(prefix(new Bytes(), { preset: 1, proj: i % 2 }), m)
      .u8(0)
      .u8(i % 4)
      .bytes(),
  );
  // The same mesh seen from inside its first cell (eye mode 3) or from its vertex 0 (mode 2).
  const b = encodeMesh(prefix(new Bytes(), { preset: 1, proj: 1 }), m).u8(1);
  b.u8(1).u8(0);
  if (i % 2)
    b.u8(2).u16(0); // eye on vertex 0
  else b.u8(3).u8(0).u16(0).u8(0); // eye at the centroid of cell 0
  b.u8(0).num(1).num(60).u8(0);
  write('mesh', `hostile-${name}-eye-inside`, b.bytes());
});
{
  // Unknown cell type (raw byte 11) and a truncated connectivity (size adjust -3).
  const b = prefix(new Bytes(), {});
  b.u8(0).u16(4);
  for (const p of [
    [0, 0, 0],
    [8, 0, 0],
    [0, 8, 0],
    [0, 0, 8],
  ]) {
    b.u8(0);
    p.forEach((v) => b.small(v));
    b.small(10);
  }
  b.u16(2).u8(0).u8(7).u8(11).u8(0);
  for (let i = 0; i < 4 + 0; i++) b.u8(0).u16(i);
  write('mesh', 'hostile-unknown-type', b.bytes());
  const t = prefix(new Bytes(), {});
  t.u8(0).u16(4);
  for (const p of [
    [0, 0, 0],
    [8, 0, 0],
    [0, 8, 0],
    [0, 0, 8],
  ]) {
    t.u8(0);
    p.forEach((v) => t.small(v));
    t.small(10);
  }
  t.u16(1)
    .u8(0)
    .u8(256 - 3);
  t.u8(0).u16(0);
  write('mesh', 'hostile-truncated-connectivity', t.bytes());
  // Null arrays.
  const n = prefix(new Bytes(), {});
  n.u8(0xa3).u16(4);
  for (let i = 0; i < 4; i++) {
    n.u8(0);
    for (let k = 0; k < 4; k++) n.small(i === k ? 8 : 0);
  }
  n.u16(1).u8(0).u8(0);
  for (let i = 0; i < 4; i++) n.u8(0).u16(i);
  write('mesh', 'hostile-null-arrays', n.bytes());
}

// ---- Transfer functions: the scenes' TFs with s mapped to [0, 1] ----
function encodeTF(b, points, scale) {
  b.u8(points.length).u8(scale === undefined ? 0 : 2);
  for (const p of points) p.forEach((v) => b.num(v));
  if (scale !== undefined) b.num(scale);
  return b;
}
const scenes = join(root, 'public/scenes');
const tfs = readdirSync(scenes)
  .filter((f) => f.endsWith('.tf.json'))
  .sort();
tfs.forEach((f, i) => {
  const tf = JSON.parse(readFileSync(join(scenes, f), 'utf8'));
  const s0 = tf.points[0][0];
  const s1 = tf.points[tf.points.length - 1][0];
  const pts = tf.points.slice(0, 40).map(([s, r, g, bl, tau]) => [s1 > s0 ? (s - s0) / (s1 - s0) : 0, r, g, bl, tau]);
  // flags 3 (reuse order, skip invisible), every other one on two threads; then the variant byte.
  write(
    'tf',
    f.replace('.tf.json', ''),
    encodeTF(prefix(new Bytes(), { builtin: i, flags: 3 + 4 * (i % 2) }), pts, tf.scale)
      .u8(i % 4)
      .bytes(),
  );
});
const hostileTF = {
  'nan-tau': [[[0, 1, 1, 1, NaN]]],
  'negative-tau': [
    [
      [0, 1, 1, 1, 1],
      [1, 1, 1, 1, -1],
    ],
  ],
  'huge-tau': [
    [
      [0, 1, 0, 0, 1e300],
      [1, 0, 0, 1, 1e300],
    ],
  ],
  'huge-tau-times-scale': [[[0, 1, 0, 0, 1e300]], 1e10],
  unsorted: [
    [
      [1, 1, 1, 1, 1],
      [0, 1, 1, 1, 1],
    ],
  ],
  steps: [
    [
      [0.3, 1, 0, 0, 0],
      [0.3, 0, 1, 0, 5],
      [0.3, 0, 0, 1, 0],
      [0.7, 1, 1, 1, 0],
      [0.7, 1, 1, 1, 50],
    ],
  ],
  'single-point': [[[0.5, 0.2, 0.4, 0.6, 3]]],
  'scale-zero': [
    [
      [0, 1, 1, 1, 5],
      [1, 1, 1, 1, 5],
    ],
    0,
  ],
  'scale-inf': [[[0, 1, 1, 1, 5]], Infinity],
  'scale-nan': [[[0, 1, 1, 1, 5]], NaN],
  'colour-out-of-range': [[[0, 1.5, 0, 0, 1]]],
  'denormal-spacing': [
    [
      [0, 1, 0, 0, 0],
      [5e-324, 0, 1, 0, 10],
      [1e-323, 0, 0, 1, 0],
    ],
  ],
  'huge-s': [
    [
      [-1e308, 1, 0, 0, 0],
      [1e308, 0, 0, 1, 10],
    ],
  ],
  'tiny-tau': [[[0, 1, 1, 1, 5e-324]], 1],
  'no-points': [[]],
};
Object.entries(hostileTF).forEach(([name, [pts, scale]], i) => {
  write(
    'tf',
    `hostile-${name}`,
    encodeTF(prefix(new Bytes(), { builtin: i, flags: 3 }), pts, scale)
      .u8(i % 4)
      .bytes(),
  );
});

// ---- Cameras: the scenes' cameras relative to their mesh's box ----
function box(m) {
  const [x0, x1, y0, y1, z0, z1] = m.bounds;
  const c = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2];
  const d = Math.hypot(x1 - x0, y1 - y0, z1 - z0) || 1;
  return { c, d };
}
const cams = readdirSync(scenes)
  .filter((f) => f.endsWith('.camera.json'))
  .sort();
cams.forEach((f, i) => {
  const name = f.replace('.camera.json', '');
  const m = loaded[name];
  if (!m) return;
  const cam = JSON.parse(readFileSync(join(scenes, f), 'utf8'));
  const { c, d } = box(m);
  const b = prefix(new Bytes(), { builtin: i + 1, flags: 3 });
  b.u8(cam.projection === 'perspective' ? 1 : 0);
  b.u8(1); // target = centre + d * vec
  cam.target.forEach((v, k) => b.num((v - c[k]) / d));
  b.u8(0); // eye = centre + d * vec
  cam.eye.forEach((v, k) => b.num((v - c[k]) / d));
  b.u8(1); // up = vec
  cam.up.forEach((v) => b.num(v));
  b.num(cam.height !== undefined ? cam.height / d : 1);
  b.num(cam.fovy ?? 30);
  b.u8(i % 4);
  write('camera', name, b.bytes());
});
// Hostile cameras on built-in meshes: [projection, target mode, eye mode (+ its bytes), up mode, height, fovy].
const hc = (name, builtin, f) => {
  const b = prefix(new Bytes(), { builtin, flags: 3 });
  f(b);
  write('camera', `hostile-${name}`, b.bytes());
};
// Up +y, then height (times d) and fovy.
const std = (b, height, fovy) => b.u8(0).num(height).num(fovy);
hc('eye-equals-target', 0, (b) => {
  b.u8(1).u8(0).u8(5);
  std(b, 1, 40);
});
hc('eye-target-tiny-offset', 1, (b) => {
  b.u8(1).u8(0).u8(6).small(64);
  std(b, 1, 40);
});
hc('up-parallel', 2, (b) => {
  b.u8(0).u8(0).u8(0);
  [1, 2, 3].forEach((v) => b.small(v * 8));
  b.u8(2).small(8).num(1);
  b.num(30);
});
hc('up-nearly-parallel', 2, (b) => {
  b.u8(0).u8(0).u8(0);
  [1, 2, 3].forEach((v) => b.small(v * 8));
  b.u8(4).small(64).num(1);
  b.num(30);
});
hc('up-zero', 3, (b) => {
  b.u8(0).u8(0).u8(0);
  [2, 0, 0].forEach((v) => b.small(v * 8));
  b.u8(3).num(1);
  b.num(30);
});
hc('nan-eye', 0, (b) => {
  b.u8(1).u8(0).u8(0).special(SPECIAL.nan).small(8).small(8);
  b.u8(0).num(1);
  b.num(30);
});
hc('fovy-zero', 1, (b) => {
  b.u8(1).u8(0).u8(0);
  [2, 2, 2].forEach((v) => b.small(v * 8));
  b.u8(0).num(1).special(SPECIAL.zero);
});
hc('fovy-180', 1, (b) => {
  b.u8(1).u8(0).u8(0);
  [2, 2, 2].forEach((v) => b.small(v * 8));
  b.u8(0).num(1).special(SPECIAL.d180);
});
hc('fovy-1e-9', 2, (b) => {
  b.u8(1).u8(0).u8(0);
  [2, 2, 2].forEach((v) => b.small(v * 8));
  b.u8(0).num(1).special(SPECIAL.em9);
});
hc('fovy-almost-180', 2, (b) => {
  b.u8(1).u8(0).u8(0);
  [2, 2, 2].forEach((v) => b.small(v * 8));
  b.u8(0).num(1).f64(179.99999999999997);
});
hc('height-1e-300', 3, (b) => {
  b.u8(0).u8(0).u8(0);
  [2, 1, 3].forEach((v) => b.small(v * 8));
  b.u8(0).special(SPECIAL.em300).num(30);
});
hc('height-1e300', 3, (b) => {
  b.u8(0).u8(0).u8(0);
  [2, 1, 3].forEach((v) => b.small(v * 8));
  b.u8(0).special(SPECIAL.e300).num(30);
});
hc('height-zero', 4, (b) => {
  b.u8(0).u8(0).u8(0);
  [2, 1, 3].forEach((v) => b.small(v * 8));
  b.u8(0).special(SPECIAL.zero).num(30);
});
hc('eye-inside-cell', 2, (b) => {
  b.u8(1).u8(1);
  [1, 0, 0].forEach((v) => b.small(v * 8));
  b.u8(3).u8(0).u16(13);
  b.u8(0).num(1).num(60);
});
hc('eye-on-edge', 2, (b) => {
  b.u8(1).u8(1);
  [0, 1, 0].forEach((v) => b.small(v * 8));
  b.u8(4).u8(1).u16(13).u8(0x10);
  b.u8(0).num(1).num(60);
});
hc('eye-on-vertex', 4, (b) => {
  b.u8(1).u8(0).u8(2).u16(4);
  b.u8(0).num(1).num(90);
});
hc('eye-inside-ortho', 4, (b) => {
  b.u8(0).u8(0).u8(3).u8(0).u16(0);
  b.u8(0).num(1).num(30);
});
hc('eye-far-away', 5, (b) => {
  b.u8(1).u8(0).u8(0);
  [1, 1, 1].forEach(() => b.special(SPECIAL.e9));
  b.u8(0).num(1).special(SPECIAL.em9);
});
hc('eye-at-1e300', 0, (b) => {
  b.u8(1).u8(0).u8(7);
  [0, 0, 0].forEach(() => b.special(SPECIAL.e300));
  b.u8(0).num(1).num(30);
});
hc('unknown-projection', 0, (b) => {
  b.u8(0xee).u32(7).u8(0).u8(0);
  [2, 2, 2].forEach((v) => b.small(v * 8));
  b.u8(0).num(1).num(30);
});
hc('huge-up', 1, (b) => {
  b.u8(1).u8(0).u8(0);
  [2, 2, 2].forEach((v) => b.small(v * 8));
  b.u8(1).special(SPECIAL.e300).special(SPECIAL.e300).small(0);
  b.num(1).num(30);
});
console.log(`make-seeds: wrote ${written} files to ${out}`);
