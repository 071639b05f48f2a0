// Node side of the scene data: mesh dump files, content hashes, and the job
// file of the native tool (bench/lib/native/job.h reads it).
import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import { cameraNumbers, decodeMesh, encodeMesh } from './scene.mjs';

/** @typedef {import('./scene.mjs').MeshArrays} MeshArrays */
/** @typedef {import('./scene.mjs').TransferFunction} TransferFunction */
/** @typedef {import('./scene.mjs').Camera} Camera */

/** @param {string} path @param {MeshArrays} m */
export function writeMeshFile(path, m) {
  writeFileSync(path, encodeMesh(m));
}

/** @param {string} path */
export function readMeshFile(path) {
  return decodeMesh(new Uint8Array(readFileSync(path)));
}

/** Hex SHA-256 of byte arrays and strings, in order. @param {...(Uint8Array|string)} parts */
export function sha256(...parts) {
  const h = createHash('sha256');
  for (const p of parts) {
    h.update(typeof p === 'string' ? Buffer.from(p, 'utf8') : p);
    h.update('\u0000');
  }
  return h.digest('hex');
}

/** Doubles exactly as text (shortest round-trip form). @param {number} x */
function num(x) {
  if (!Number.isFinite(x)) throw new Error(`not a finite number: ${x}`);
  return String(x);
}

/**
 * The job file of the native tool (bench/lib/native/bench_native.cpp): one
 * "key values..." line each; numbers in shortest round-trip form.
 * @param {{ mesh: string, width: number, height: number, integrator: string, threads: number,
 *           skipInvisible: boolean, reuseOrder?: boolean, tf: TransferFunction, cameras: Camera[],
 *           image?: string }} job
 */
export function nativeJobText(job) {
  const lines = [
    `mesh ${job.mesh}`,
    `size ${job.width} ${job.height}`,
    `integrator ${job.integrator}`,
    `threads ${job.threads}`,
    `skip ${job.skipInvisible ? 1 : 0}`,
    `reuse ${job.reuseOrder === false ? 0 : 1}`,
    `tf_scale ${num(job.tf.scale ?? 1)}`,
    `tf ${job.tf.points.length}`,
    ...job.tf.points.map((p) => p.map(num).join(' ')),
    `frames ${job.cameras.length}`,
    ...job.cameras.map((c) => cameraNumbers(c).map(num).join(' ')),
  ];
  if (job.image) lines.push(`image ${job.image}`);
  return lines.join('\n') + '\n';
}
