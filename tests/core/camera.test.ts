// rotateCamera (web/core/camera.ts): huge angles turn by their remainder, non-finite ones are refused.
import { describe, expect, test } from 'vitest';
import { rotateCamera } from '../../web/core/camera';
import { ZSweepError } from '../../web/core/errors';
import type { CameraJSON } from '../../web/core/types';

const CAM: CameraJSON = { eye: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0], projection: 'orthographic', height: 2 };

describe('rotateCamera', () => {
  test('a quarter turn about up moves the eye from +z to +x', () => {
    const e = rotateCamera(CAM, 90).eye;
    expect(e[0]).toBeCloseTo(5, 12);
    expect(e[1]).toBe(0);
    expect(e[2]).toBeCloseTo(0, 12);
  });

  test('1e308 degrees is its remainder modulo 360, a finite eye at the same distance', () => {
    const rem = 1e308 % 360;
    const a = rotateCamera(CAM, 1e308).eye;
    const b = rotateCamera(CAM, rem).eye;
    expect(a).toEqual(b);
    expect(a.every(Number.isFinite)).toBe(true);
    expect(Math.hypot(...a)).toBeCloseTo(5, 12);
  });

  test('a non-finite angle is an INVALID_ARGUMENT naming it', () => {
    for (const deg of [Infinity, -Infinity, NaN]) {
      let err: unknown;
      try {
        rotateCamera(CAM, deg);
      } catch (e) {
        err = e;
      }
      expect(err).toBeInstanceOf(ZSweepError);
      expect((err as ZSweepError).code).toBe('INVALID_ARGUMENT');
      expect((err as Error).message).toBe(`a rotation must be a finite number of degrees, got ${deg}`);
    }
  });
});
