import type { Histogram } from './protocol';

/** Counts of values in `bins` equal bins over range; NaN and out-of-range values are skipped. */
export function histogram(values: ArrayLike<number>, range: [number, number], bins = 128): Histogram {
  const counts = new Array<number>(bins).fill(0);
  const [lo, hi] = range;
  const k = hi > lo ? bins / (hi - lo) : 0;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    if (!(v >= lo && v <= hi)) continue;
    counts[Math.min(bins - 1, Math.floor((v - lo) * k))]++;
  }
  return { counts, range: [lo, hi] };
}
