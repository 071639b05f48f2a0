// Error of an image against a reference and small statistics, shared by the
// benchmarks. Browser-safe.

const CHANNELS = ['r', 'g', 'b', 'a'];

/** Median of a non-empty list. @param {number[]} v */
export function median(v) {
  if (v.length === 0) return NaN;
  const s = [...v].sort((x, y) => x - y);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/** The contract's 8-bit value of a float channel. @param {number} v */
export function quantize(v) {
  const c = Math.min(1, Math.max(0, v));
  return Math.floor(255 * c + 0.5);
}

/**
 * @typedef {{
 *   max: number[], mean: number[], rms: number[],   // per channel r g b a, in 1/255 units, float images
 *   maxAll: number, meanMax: number, rmsMax: number, // worst channel of each
 *   worstPixel: number[],                            // [i, j] of the largest difference
 *   offByMoreThanOne: number,                        // share of pixels with some 8-bit channel off by > 1
 *   pixelsOffByMoreThanOne: number,
 *   nonFinite: number, negative: number, aboveOne: number,  // raw values of the tested image
 *   outliers: { i: number, j: number, diff: number, test: number[], ref: number[] }[],
 *   outliersAbove: number,                           // pixels beyond options.outlierLevel
 * }} ImageError
 */

/**
 * Error of `test` against `ref` (float RGBA, width*height*4, row 0 at the top).
 * Both are clamped to [0,1] per channel first, as the contract stores a
 * channel; NaN counts as the largest possible error (1) and is also counted in
 * nonFinite, as are Inf and negative values seen before clamping. Pixels
 * off by more than options.outlierLevel (1/255 units, default 2) are counted,
 * the first options.maxOutliers (default 8) listed with their values.
 * @param {Float32Array} test @param {Float32Array} ref @param {number} width @param {number} height
 * @param {{ outlierLevel?: number, maxOutliers?: number }} [options]
 * @returns {ImageError}
 */
export function imageError(test, ref, width, height, options = {}) {
  const outlierLevel = options.outlierLevel ?? 2;
  const maxOutliers = options.maxOutliers ?? 8;
  const outliers = [];
  let outliersAbove = 0;
  const n = width * height;
  if (test.length !== 4 * n || ref.length !== 4 * n) {
    throw new Error(`image sizes differ: ${test.length} vs ${ref.length} values for ${width}x${height}`);
  }
  const max = [0, 0, 0, 0];
  const sum = [0, 0, 0, 0];
  const sq = [0, 0, 0, 0];
  let worst = 0;
  let worstAt = 0;
  let off = 0;
  let nonFinite = 0;
  let negative = 0;
  let aboveOne = 0;
  for (let p = 0; p < n; p++) {
    let pixelOff = false;
    let pixelMax = 0;
    for (let c = 0; c < 4; c++) {
      const raw = test[4 * p + c];
      const r = ref[4 * p + c];
      if (!Number.isFinite(raw)) nonFinite++;
      else if (raw < 0) negative++;
      else if (raw > 1) aboveOne++;
      const t = Number.isNaN(raw) ? (r > 0.5 ? 0 : 1) : Math.min(1, Math.max(0, raw));
      const rc = Math.min(1, Math.max(0, r));
      const d = Math.abs(t - rc) * 255;
      if (d > max[c]) max[c] = d;
      if (d > pixelMax) pixelMax = d;
      if (d > worst) {
        worst = d;
        worstAt = p;
      }
      sum[c] += d;
      sq[c] += d * d;
      if (Math.abs(quantize(t) - quantize(rc)) > 1) pixelOff = true;
    }
    if (pixelOff) off++;
    if (pixelMax > outlierLevel) {
      outliersAbove++;
      if (outliers.length < maxOutliers) {
        outliers.push({
          i: p % width,
          j: Math.floor(p / width),
          diff: pixelMax,
          test: Array.from(test.subarray(4 * p, 4 * p + 4)),
          ref: Array.from(ref.subarray(4 * p, 4 * p + 4)),
        });
      }
    }
  }
  const mean = sum.map((s) => s / n);
  const rms = sq.map((s) => Math.sqrt(s / n));
  return {
    max,
    mean,
    rms,
    maxAll: Math.max(...max),
    meanMax: Math.max(...mean),
    rmsMax: Math.max(...rms),
    worstPixel: [worstAt % width, Math.floor(worstAt / width)],
    offByMoreThanOne: off / n,
    pixelsOffByMoreThanOne: off,
    nonFinite,
    negative,
    aboveOne,
    outliers,
    outliersAbove,
  };
}

/** Share of pixels with alpha above a level (is anything in view?). @param {Float32Array} img @param {number} level */
export function coverage(img, level = 0.02) {
  let k = 0;
  for (let i = 3; i < img.length; i += 4) if (img[i] > level) k++;
  return k / (img.length / 4);
}

export { CHANNELS };
