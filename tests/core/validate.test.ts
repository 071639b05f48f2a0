// parseTransferFunction / parseCamera on their own: clean copies of valid JSON,
// and errors that name the field (and index) at fault.
import fc from 'fast-check';
import { describe, expect, test } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { parseCamera, parseTransferFunction } from '../../web/core/validate';

function messageOf(f: () => unknown, code: string): string {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(ZSweepError);
    expect((e as ZSweepError).code).toBe(code);
    return (e as ZSweepError).message;
  }
  throw new Error('nothing thrown');
}

describe('parseTransferFunction', () => {
  test('returns a copy with scale, ignoring unknown keys', () => {
    const json = {
      points: [
        [0, 0, 0, 0, 0],
        [0, 1, 1, 1, 2],
        [1, 0.5, 0.5, 0.5, 1],
      ],
      scale: 3,
      name: 'step',
    };
    const tf = parseTransferFunction(json);
    expect(tf).toEqual({ points: json.points, scale: 3 });
    expect(tf.points[0]).not.toBe(json.points[0]);
  });

  test('equal s (a step) is sorted; any strictly decreasing s is not', () => {
    fc.assert(
      fc.property(fc.array(fc.double({ min: -1e6, max: 1e6, noNaN: true }), { minLength: 2, maxLength: 12 }), (ss) => {
        const json = { points: ss.map((s) => [s, 0.5, 0.5, 0.5, 1]) };
        const sorted = ss.every((s, i) => i === 0 || s >= ss[i - 1]);
        if (sorted) expect(parseTransferFunction(json).points.length).toBe(ss.length);
        else expect(messageOf(() => parseTransferFunction(json), 'INVALID_TRANSFER_FUNCTION')).toMatch(/sorted/);
      }),
    );
  });

  test('names the point and the component', () => {
    expect(
      messageOf(
        () =>
          parseTransferFunction({
            points: [
              [0, 0, 0, 0, 1],
              [1, 0, -0.1, 0, 1],
            ],
          }),
        'INVALID_TRANSFER_FUNCTION',
      ),
    ).toMatch(/points\[1\]\[2\] \(g\)/);
    expect(messageOf(() => parseTransferFunction({ points: [[0, 0, 0, 0, Infinity]] }), 'INVALID_TRANSFER_FUNCTION')).toMatch(
      /points\[0\]\[4\] \(tau\)/,
    );
    expect(messageOf(() => parseTransferFunction({ point: [] }), 'INVALID_TRANSFER_FUNCTION')).toMatch(/"points"/);
    expect(messageOf(() => parseTransferFunction(null), 'INVALID_TRANSFER_FUNCTION')).toMatch(/object/);
  });
});

describe('parseCamera', () => {
  test('keeps only the fields of its projection', () => {
    const cam = parseCamera({
      eye: [0, 0, 5],
      target: [0, 0, 0],
      up: [0, 1, 0],
      projection: 'perspective',
      fovy: 30,
      height: 9,
      extra: 1,
    });
    expect(cam).toEqual({ eye: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0], projection: 'perspective', fovy: 30 });
  });

  test('up need not be orthogonal to the view direction, only not parallel', () => {
    expect(() =>
      parseCamera({ eye: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 1], projection: 'orthographic', height: 1 }),
    ).not.toThrow();
    expect(
      messageOf(
        () => parseCamera({ eye: [0, 0, 5], target: [0, 0, 0], up: [0, 0, -3], projection: 'orthographic', height: 1 }),
        'INVALID_CAMERA',
      ),
    ).toMatch(/parallel/);
  });

  test('names the field at fault', () => {
    const ok = { eye: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0], projection: 'orthographic', height: 1 };
    expect(messageOf(() => parseCamera({ ...ok, up: [0, 1, '0'] }), 'INVALID_CAMERA')).toMatch(/"up"\[2\]/);
    expect(messageOf(() => parseCamera({ ...ok, height: -1 }), 'INVALID_CAMERA')).toMatch(/"height"/);
    expect(messageOf(() => parseCamera({ ...ok, projection: undefined }), 'INVALID_CAMERA')).toMatch(/"projection"/);
    expect(messageOf(() => parseCamera({ ...ok, projection: 'perspective', fovy: 0 }), 'INVALID_CAMERA')).toMatch(/"fovy"/);
  });
});
