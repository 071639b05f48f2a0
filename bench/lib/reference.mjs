// Reference images from the independent brute-force renderer
// (tests/cpp/reference, run by build/bench-native/zsweep_reference_native),
// cached on disk. The key hashes the mesh dump's bytes, the transfer function,
// the camera, the image size and the reference's own sources, so a run reuses
// what it can and any change to a scene (or to the reference) regenerates it.
import { execFile } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, renameSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { REPO } from './runners.mjs';
import { nativeJobText, sha256 } from './scene-io.mjs';

const REFERENCE_SOURCES = [
  'tests/cpp/reference/reference.h',
  'tests/cpp/reference/reference.cpp',
  'tests/cpp/reference/reference_tiled.h',
  'tests/cpp/reference/reference_tiled.cpp',
  'bench/lib/native/reference_native.cpp',
  'bench/lib/native/job.h',
];

/** Hash of the reference renderer's sources: its "version". */
export function referenceVersion() {
  return sha256(...REFERENCE_SOURCES.map((f) => readFileSync(join(REPO, f))));
}

/**
 * @typedef {{ meshPath: string, meshHash: string, width: number, height: number,
 *             tf: import('./scene.mjs').TransferFunction, camera: import('./scene.mjs').Camera,
 *             label?: string }} ReferenceRequest
 */

/** Cache key of one reference image. @param {ReferenceRequest} q @param {string} version */
export function referenceKey(q, version) {
  return sha256(q.meshHash, JSON.stringify(q.tf), JSON.stringify(q.camera), `${q.width}x${q.height}`, version);
}

function runReference(binary, jobFile, threads) {
  return new Promise((resolve, reject) => {
    execFile(binary, [jobFile, '--threads', String(threads)], { maxBuffer: 1 << 20 }, (err, stdout, stderr) => {
      if (err) reject(new Error(`zsweep_reference_native: ${String(stderr).trim() || err.message}`));
      else resolve(JSON.parse(String(stdout).trim().split('\n').pop() ?? ''));
    });
  });
}

/**
 * The reference images of all requests, from the cache or computed (at most
 * `parallel` reference processes at once). Resolves with, per request,
 * { path, key, cached, ms } where path holds width*height*4 f32.
 * @param {ReferenceRequest[]} requests
 * @param {{ binary: string, cacheDir: string, parallel?: number, threads?: number,
 *           log?: (line: string) => void }} o
 */
export async function referenceImages(requests, o) {
  const version = referenceVersion();
  mkdirSync(o.cacheDir, { recursive: true });
  const out = new Array(requests.length);
  const todo = [];
  requests.forEach((q, i) => {
    const key = referenceKey(q, version);
    const path = join(o.cacheDir, `${key.slice(0, 24)}.f32`);
    const meta = `${path}.json`;
    if (existsSync(path) && existsSync(meta)) {
      out[i] = { path, key, cached: true, ms: JSON.parse(readFileSync(meta, 'utf8')).ms };
    } else {
      todo.push({ i, q, key, path, meta });
    }
  });
  let next = 0;
  const worker = async () => {
    while (next < todo.length) {
      const t = todo[next++];
      const jobFile = `${t.path}.job`;
      const tmp = `${t.path}.tmp`;
      writeFileSync(
        jobFile,
        nativeJobText({
          mesh: t.q.meshPath,
          width: t.q.width,
          height: t.q.height,
          integrator: 'exact',
          threads: 1,
          skipInvisible: true,
          tf: t.q.tf,
          cameras: [t.q.camera],
          image: tmp,
        }),
      );
      const res = await runReference(o.binary, jobFile, o.threads ?? 1);
      renameSync(tmp, t.path);
      writeFileSync(
        t.meta,
        JSON.stringify(
          {
            ...res,
            label: t.q.label,
            width: t.q.width,
            height: t.q.height,
            key: t.key,
            version,
            created: new Date().toISOString(),
          },
          null,
          1,
        ),
      );
      o.log?.(
        `reference ${t.q.label ?? t.key.slice(0, 8)} ${t.q.width}x${t.q.height}: ${(res.ms / 1000).toFixed(1)} s (${res.tiles} tiles)`,
      );
      out[t.i] = { path: t.path, key: t.key, cached: false, ms: res.ms };
    }
  };
  await Promise.all(Array.from({ length: Math.max(1, o.parallel ?? 2) }, worker));
  return out;
}

/** Reads an f32 image file. @param {string} path */
export function readFloatImage(path) {
  const b = readFileSync(path);
  return new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
}
