// Generated meshes of the error-against-run-time benchmark. Deterministic
// (the jitter comes from a fixed splitmix64 stream), so the reference cache
// key, a hash of the mesh bytes, stays the same from run to run.

/** splitmix64 as doubles in [0, 1). @param {bigint} seed */
function rng(seed) {
  let s = BigInt.asUintN(64, seed);
  return () => {
    s = BigInt.asUintN(64, s + 0x9e3779b97f4a7c15n);
    let z = s;
    z = BigInt.asUintN(64, (z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n);
    z = BigInt.asUintN(64, (z ^ (z >> 27n)) * 0x94d049bb133111ebn);
    z ^= z >> 31n;
    return Number(z >> 11n) / 2 ** 53;
  };
}

function det3(a, b, c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

class Builder {
  constructor() {
    this.points = [];
    this.types = [];
    this.conn = [];
  }
  point(x, y, z) {
    this.points.push(x, y, z);
    return this.points.length / 3 - 1;
  }
  p(i) {
    return this.points.slice(3 * i, 3 * i + 3);
  }
  tet(a, b, c, d) {
    const p0 = this.p(a);
    const sub = (i) => this.p(i).map((v, k) => v - p0[k]);
    // VTK orientation: det(p1 - p0, p2 - p0, p3 - p0) > 0.
    if (det3(sub(b), sub(c), sub(d)) < 0) [b, c] = [c, b];
    this.types.push(10);
    this.conn.push(a, b, c, d);
  }
  cell(type, ids) {
    this.types.push(type);
    this.conn.push(...ids);
  }
  mesh(scalar) {
    const np = this.points.length / 3;
    const scalars = new Float32Array(np);
    for (let i = 0; i < np; i++) scalars[i] = scalar(this.points[3 * i], this.points[3 * i + 1], this.points[3 * i + 2]);
    return {
      points: new Float64Array(this.points),
      scalars,
      cellTypes: new Uint8Array(this.types),
      connectivity: new Uint32Array(this.conn),
    };
  }
}

/** Grid points of nx x ny x nz unit cubes; interior points jittered by up to `jitter`. */
function grid(b, nx, ny, nz, jitter, seed) {
  const rand = rng(seed);
  const id = (i, j, k) => i + (nx + 1) * (j + (ny + 1) * k);
  for (let k = 0; k <= nz; k++) {
    for (let j = 0; j <= ny; j++) {
      for (let i = 0; i <= nx; i++) {
        const inner = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        const d = () => (inner ? (2 * rand() - 1) * jitter : 0);
        b.point(i + d(), j + d(), k + d());
      }
    }
  }
  return id;
}

/** The 6 tets of a cube around its diagonal v000-v111 (Kuhn). Their face
 *  diagonals all go through the cube vertex of smallest grid id, as the
 *  contract splits a neighbouring hexahedron's quads, so they conform to it. */
function kuhn(b, v) {
  const paths = [
    [1, 3],
    [1, 5],
    [2, 3],
    [2, 6],
    [4, 5],
    [4, 6],
  ];
  for (const [a, c] of paths) b.tet(v[0], v[a], v[c], v[7]);
}

/**
 * n^3 cubes, each a hexahedron, six Kuhn tets, two wedges or six pyramids
 * around its centre (chosen by a hash of its position), conforming across
 * cube faces under the contract's quad split. Interior points jittered.
 * @param {number} n
 */
export function mixedCellMesh(n = 6, jitter = 0.08) {
  const b = new Builder();
  const id = grid(b, n, n, n, jitter, 0x5eedn);
  for (let k = 0; k < n; k++) {
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        // v[bits]: bit 0 = +x, bit 1 = +y, bit 2 = +z.
        const v = [];
        for (let q = 0; q < 8; q++) v.push(id(i + (q & 1), j + ((q >> 1) & 1), k + ((q >> 2) & 1)));
        const kind = (i * 7 + j * 13 + k * 5 + ((i * j + k) % 3)) % 4;
        if (kind === 0) {
          b.cell(12, [v[0], v[1], v[3], v[2], v[4], v[5], v[7], v[6]]);
        } else if (kind === 1) {
          kuhn(b, v);
        } else if (kind === 2) {
          // Split along the bottom/top diagonals v0-v3 / v4-v7 (through the smallest id).
          b.cell(13, [v[0], v[1], v[3], v[4], v[5], v[7]]);
          b.cell(13, [v[0], v[3], v[2], v[4], v[7], v[6]]);
        } else {
          const c = [0, 1, 2].map((a) => v.reduce((s, vi) => s + b.points[3 * vi + a], 0) / 8);
          const ctr = b.point(c[0], c[1], c[2]);
          // Bases ordered so their normals point at the centre (VTK pyramid).
          const bases = [
            [0, 1, 3, 2],
            [4, 6, 7, 5], // z = 0, z = 1
            [0, 2, 6, 4],
            [1, 5, 7, 3], // x = 0, x = 1
            [0, 4, 5, 1],
            [2, 3, 7, 6], // y = 0, y = 1
          ];
          for (const q of bases) b.cell(14, [...q.map((x) => v[x]), ctr]);
        }
      }
    }
  }
  const s = n;
  return b.mesh(
    (x, y, z) => 0.5 + 0.3 * Math.sin(((1.7 * x) / s) * Math.PI) * Math.cos(((1.1 * y) / s) * Math.PI) + 0.2 * (z / s - 0.5),
  );
}

/**
 * The stiff scene's slab: nx x ny x nz unit cubes as Kuhn tets, the scalar
 * rising along x (and a little along z, so it changes along an oblique ray):
 * with stiffTransferFunction the optical depth of one cell ranges from ~1e-6
 * to ~1e5 across the image, with steps.
 */
export function stiffSlab(nx = 16, ny = 4, nz = 4) {
  const b = new Builder();
  const id = grid(b, nx, ny, nz, 0, 1n);
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const v = [];
        for (let q = 0; q < 8; q++) v.push(id(i + (q & 1), j + ((q >> 1) & 1), k + ((q >> 2) & 1)));
        kuhn(b, v);
      }
    }
  }
  return b.mesh((x, y, z) => (x + 0.25 * z) / (nx + 0.25 * nz));
}

/** tau from 1e-6 to 1e5 per unit length, log-spaced over s in [0, 1], with three steps. */
export function stiffTransferFunction() {
  const pts = [];
  const n = 12;
  for (let k = 0; k <= n; k++) {
    const s = k / n;
    const tau = 10 ** (-6 + (11 * k) / n);
    const h = k / n;
    const c = [
      0.5 + 0.5 * Math.cos(2 * Math.PI * h),
      0.5 + 0.5 * Math.cos(2 * Math.PI * (h - 1 / 3)),
      0.5 + 0.5 * Math.cos(2 * Math.PI * (h - 2 / 3)),
    ];
    pts.push([s, ...c.map((x) => Number(x.toFixed(4))), Number(tau.toPrecision(6))]);
    // Steps: tau jumps by 1e4 up, then back down, inside the range.
    if (k === 3) pts.push([s, 0.9, 0.9, 0.2, Number((tau * 1e4).toPrecision(6))]);
    if (k === 4) pts.push([s, 0.2, 0.9, 0.9, Number((tau * 1e-4).toPrecision(6))]);
    if (k === 8) pts.push([s, 1, 1, 1, Number((tau * 1e3).toPrecision(6))]);
  }
  return { points: pts, scale: 1 };
}
