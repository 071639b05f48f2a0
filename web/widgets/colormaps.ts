/** Colour-map presets ParaView users know, as control points over [0, 1].
 *  Our transfer function is piecewise linear in RGB, so maps that ParaView interpolates
 *  in another space are stored sampled densely enough for linear RGB to follow them. */

export interface ColorPoint {
  /** Position in [0, 1] over the scalar range. */
  x: number;
  r: number;
  g: number;
  b: number;
}

export interface ColorMapPreset {
  name: string;
  points: ColorPoint[];
}

const fromRows = (rows: readonly (readonly number[])[]): ColorPoint[] => rows.map(([x, r, g, b]) => ({ x, r, g, b }));

// ---- Moreland's diverging map (Moreland 2009, "Diverging Color Maps for Scientific
// Visualization"), which ParaView's "Cool to Warm" uses: interpolation in Msh space. ----

type Vec3 = [number, number, number];
// D65 reference white, as in Moreland's paper.
const WHITE: Vec3 = [0.95047, 1.0, 1.08883];

const toLinear = (c: number) => (c > 0.04045 ? Math.pow((c + 0.055) / 1.055, 2.4) : c / 12.92);
const toSrgb = (c: number) => (c > 0.0031308 ? 1.055 * Math.pow(c, 1 / 2.4) - 0.055 : 12.92 * c);
const labF = (t: number) => (t > 0.008856 ? Math.cbrt(t) : 7.787 * t + 16 / 116);
const labFInv = (t: number) => (t > 0.20689 ? t * t * t : (t - 16 / 116) / 7.787);

function rgbToMsh([r, g, b]: Vec3): Vec3 {
  const [lr, lg, lb] = [toLinear(r), toLinear(g), toLinear(b)];
  const X = 0.4124 * lr + 0.3576 * lg + 0.1805 * lb;
  const Y = 0.2126 * lr + 0.7152 * lg + 0.0722 * lb;
  const Z = 0.0193 * lr + 0.1192 * lg + 0.9505 * lb;
  const [fx, fy, fz] = [labF(X / WHITE[0]), labF(Y / WHITE[1]), labF(Z / WHITE[2])];
  const L = 116 * fy - 16;
  const a = 500 * (fx - fy);
  const bb = 200 * (fy - fz);
  const M = Math.hypot(L, a, bb);
  return [M, M > 0 ? Math.acos(L / M) : 0, Math.atan2(bb, a)];
}

function mshToRgb([M, s, h]: Vec3): Vec3 {
  const L = M * Math.cos(s);
  const a = M * Math.sin(s) * Math.cos(h);
  const bb = M * Math.sin(s) * Math.sin(h);
  const fy = (L + 16) / 116;
  const X = WHITE[0] * labFInv(fy + a / 500);
  const Y = WHITE[1] * labFInv(fy);
  const Z = WHITE[2] * labFInv(fy - bb / 200);
  const lr = 3.2406 * X - 1.5372 * Y - 0.4986 * Z;
  const lg = -0.9689 * X + 1.8758 * Y + 0.0415 * Z;
  const lb = 0.0557 * X - 0.204 * Y + 1.057 * Z;
  const clamp = (v: number) => Math.min(1, Math.max(0, v));
  return [clamp(toSrgb(lr)), clamp(toSrgb(lg)), clamp(toSrgb(lb))];
}

function adjustHue([M, s, h]: Vec3, mUnsat: number): number {
  if (M >= mUnsat) return h;
  const spin = (s * Math.sqrt(mUnsat * mUnsat - M * M)) / (M * Math.sin(s));
  return h > -Math.PI / 3 ? h + spin : h - spin;
}

/** Moreland's diverging interpolation between two sRGB colours at x in [0, 1]. */
export function divergingInterpolate(c1: Vec3, c2: Vec3, x: number): Vec3 {
  let m1 = rgbToMsh(c1);
  let m2 = rgbToMsh(c2);
  // Two distinct saturated ends: pass through an unsaturated (white) middle.
  if (m1[1] > 0.05 && m2[1] > 0.05 && Math.abs(m1[2] - m2[2]) > Math.PI / 3) {
    const mid = Math.max(m1[0], m2[0], 88);
    if (x < 0.5) {
      m2 = [mid, 0, 0];
      x = 2 * x;
    } else {
      m1 = [mid, 0, 0];
      x = 2 * x - 1;
    }
  }
  if (m1[1] < 0.05 && m2[1] > 0.05) m1 = [m1[0], m1[1], adjustHue(m2, m1[0])];
  else if (m2[1] < 0.05 && m1[1] > 0.05) m2 = [m2[0], m2[1], adjustHue(m1, m2[0])];
  return mshToRgb([m1[0] + (m2[0] - m1[0]) * x, m1[1] + (m2[1] - m1[1]) * x, m1[2] + (m2[2] - m1[2]) * x]);
}

/** Samples of a diverging map between two colours (n intervals). */
export function sampleDiverging(c1: Vec3, c2: Vec3, n: number): ColorPoint[] {
  const out: ColorPoint[] = [];
  for (let i = 0; i <= n; i++) {
    const x = i / n;
    const [r, g, b] = divergingInterpolate(c1, c2, x);
    out.push({ x, r, g, b });
  }
  return out;
}

// ParaView's "Cool to Warm" end colours (59,76,192) and (180,4,38), Moreland's map.
const COOL: Vec3 = [0.23137254902, 0.298039215686, 0.752941176471];
const WARM: Vec3 = [0.705882352941, 0.0156862745098, 0.149019607843];

// Matplotlib's viridis and inferno (CC0, van der Walt & Smith), every 8th of their 256
// entries plus the last, as in ParaView's "Viridis (matplotlib)" / "Inferno (matplotlib)".
const VIRIDIS = fromRows([
  [0 / 255, 0.267004, 0.004874, 0.329415],
  [8 / 255, 0.277018, 0.050344, 0.375715],
  [16 / 255, 0.282327, 0.094955, 0.417331],
  [24 / 255, 0.282884, 0.13592, 0.453427],
  [32 / 255, 0.278826, 0.17549, 0.483397],
  [40 / 255, 0.270595, 0.214069, 0.507052],
  [48 / 255, 0.258965, 0.251537, 0.524736],
  [56 / 255, 0.244972, 0.287675, 0.53726],
  [64 / 255, 0.229739, 0.322361, 0.545706],
  [72 / 255, 0.214298, 0.355619, 0.551184],
  [80 / 255, 0.19943, 0.387607, 0.554642],
  [88 / 255, 0.185556, 0.41857, 0.556753],
  [96 / 255, 0.172719, 0.448791, 0.557885],
  [104 / 255, 0.160665, 0.47854, 0.558115],
  [112 / 255, 0.149039, 0.508051, 0.55725],
  [120 / 255, 0.13777, 0.537492, 0.554906],
  [128 / 255, 0.127568, 0.566949, 0.550556],
  [136 / 255, 0.120565, 0.596422, 0.543611],
  [144 / 255, 0.120638, 0.625828, 0.533488],
  [152 / 255, 0.132268, 0.655014, 0.519661],
  [160 / 255, 0.157851, 0.683765, 0.501686],
  [168 / 255, 0.196571, 0.711827, 0.479221],
  [176 / 255, 0.24607, 0.73891, 0.452024],
  [184 / 255, 0.304148, 0.764704, 0.419943],
  [192 / 255, 0.369214, 0.788888, 0.382914],
  [200 / 255, 0.440137, 0.811138, 0.340967],
  [208 / 255, 0.515992, 0.831158, 0.294279],
  [216 / 255, 0.595839, 0.848717, 0.243329],
  [224 / 255, 0.678489, 0.863742, 0.189503],
  [232 / 255, 0.762373, 0.876424, 0.137064],
  [240 / 255, 0.845561, 0.887322, 0.099702],
  [248 / 255, 0.926106, 0.89733, 0.104071],
  [255 / 255, 0.993248, 0.906157, 0.143936],
]);

const INFERNO = fromRows([
  [0 / 255, 0.001462, 0.000466, 0.013866],
  [8 / 255, 0.013995, 0.011225, 0.071862],
  [16 / 255, 0.042253, 0.028139, 0.141141],
  [24 / 255, 0.081962, 0.043328, 0.215289],
  [32 / 255, 0.129285, 0.047293, 0.290788],
  [40 / 255, 0.183429, 0.040329, 0.354971],
  [48 / 255, 0.238273, 0.036621, 0.396353],
  [56 / 255, 0.290763, 0.045644, 0.418637],
  [64 / 255, 0.3415, 0.062325, 0.429425],
  [72 / 255, 0.391453, 0.080927, 0.433109],
  [80 / 255, 0.441207, 0.099338, 0.431594],
  [88 / 255, 0.491022, 0.117179, 0.425552],
  [96 / 255, 0.54092, 0.134729, 0.415123],
  [104 / 255, 0.590734, 0.152563, 0.40029],
  [112 / 255, 0.640135, 0.171438, 0.381065],
  [120 / 255, 0.688653, 0.192239, 0.357603],
  [128 / 255, 0.735683, 0.215906, 0.330245],
  [136 / 255, 0.780517, 0.243327, 0.299523],
  [144 / 255, 0.822386, 0.275197, 0.266085],
  [152 / 255, 0.860533, 0.311892, 0.230606],
  [160 / 255, 0.894305, 0.353399, 0.193584],
  [168 / 255, 0.923215, 0.399359, 0.155193],
  [176 / 255, 0.946965, 0.449191, 0.115272],
  [184 / 255, 0.965397, 0.502249, 0.073859],
  [192 / 255, 0.978422, 0.557937, 0.034931],
  [200 / 255, 0.985952, 0.61575, 0.025592],
  [208 / 255, 0.987874, 0.675267, 0.065257],
  [216 / 255, 0.984075, 0.736087, 0.129527],
  [224 / 255, 0.974638, 0.797692, 0.206332],
  [232 / 255, 0.960626, 0.859069, 0.29801],
  [240 / 255, 0.947594, 0.917399, 0.410665],
  [248 / 255, 0.954529, 0.965896, 0.540361],
  [255 / 255, 0.988362, 0.998364, 0.644924],
]);

// ParaView's "Jet" (RGB space), its points -1..1 mapped to 0..1.
const JET = fromRows(
  [
    [-1, 0, 0, 0.5625],
    [-0.777778, 0, 0, 1],
    [-0.269841, 0, 1, 1],
    [-0.015873, 0.5, 1, 0.5],
    [0.238095, 1, 1, 0],
    [0.746032, 1, 0, 0],
    [1, 0.5, 0, 0],
  ].map(([x, r, g, b]) => [(x + 1) / 2, r, g, b]),
);

export const PRESETS: readonly ColorMapPreset[] = [
  { name: 'Cool to Warm', points: sampleDiverging(COOL, WARM, 32) },
  { name: 'Viridis', points: VIRIDIS },
  { name: 'Inferno', points: INFERNO },
  {
    name: 'Grayscale',
    points: fromRows([
      [0, 0, 0, 0],
      [1, 1, 1, 1],
    ]),
  },
  { name: 'Rainbow (Jet)', points: JET },
  // ParaView's "Black-Body Radiation" and "X Ray" (RGB space).
  {
    name: 'Black-Body Radiation',
    points: fromRows([
      [0, 0, 0, 0],
      [0.4, 0.901960784314, 0, 0],
      [0.8, 0.901960784314, 0.901960784314, 0],
      [1, 1, 1, 1],
    ]),
  },
  {
    name: 'X Ray',
    points: fromRows([
      [0, 1, 1, 1],
      [1, 0, 0, 0],
    ]),
  },
];

export function findPreset(name: string): ColorMapPreset | undefined {
  return PRESETS.find((p) => p.name.toLowerCase() === name.toLowerCase());
}
