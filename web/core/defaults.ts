// Used by the viewer (its first TF after a load) and the CLI (render without --tf).
import type { TransferFunctionJSON } from './types';
import type { Bounds } from './camera';

/** Optical depth across the bounding box diagonal at the densest scalar, for the default TF. */
export const DEFAULT_DEPTH = 4;

/** The scalar range a transfer function spans: the data's, or for constant data (a file
 *  without arrays renders 0) a range centred on the value, so that it gets the middle colour
 *  and half the opacity instead of the first point's zero. */
export function displayRange(range: [number, number]): [number, number] {
  const [lo, hi] = range;
  if (hi > lo) return [lo, hi];
  const half = Math.max(Math.abs(lo) / 2, 0.5);
  return [lo - half, lo + half];
}

/** A usable first transfer function for a mesh nobody chose one for: Cool to Warm colours
 *  (the end and middle points of ParaView's default map) and extinction rising with the scalar. */
export function defaultTransferFunction(range: [number, number], bounds: Bounds): TransferFunctionJSON {
  const [lo, hi] = displayRange(range);
  const diagonal = Math.hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]) || 1;
  return {
    points: [
      [lo, 0.231373, 0.298039, 0.752941, 0],
      [(lo + hi) / 2, 0.865, 0.865, 0.865, 0.5],
      [hi, 0.705882, 0.0156863, 0.14902, 1],
    ],
    scale: DEFAULT_DEPTH / diagonal,
  };
}
