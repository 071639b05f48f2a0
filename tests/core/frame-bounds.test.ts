// frameBounds, the default camera of the viewer and the CLI: it must be one the core accepts
// (eye within +-LIMITS.maxCoordinate) for every mesh the core accepts, and still fit the mesh.
import { describe, expect, test } from 'vitest';
import { LIMITS } from '../../web/core/abi';
import { frameBounds } from '../../web/core/camera';
import type { Bounds } from '../../web/core/camera';
import { parseCamera } from '../../web/core/validate';

const M = LIMITS.maxCoordinate;

describe("frameBounds keeps the eye within the core's limits", () => {
  test.each<[string, Bounds]>([
    ['coordinates 0..5e99', [0, 5e99, 0, 5e99, 0, 5e99]],
    ['-5e99..5e99', [-5e99, 5e99, -5e99, 5e99, -5e99, 5e99]],
    ['off centre, 9e99..1e100', [9e99, 1e100, 9e99, 1e100, -1e100, -9e99]],
  ])('%s: orthographic, eye outside the bounding sphere, accepted by parseCamera', (_name, b) => {
    for (const aspect of [1, 3, 0.25]) {
      const cam = frameBounds(b, { aspect });
      expect(() => parseCamera(cam)).not.toThrow();
      for (const x of cam.eye) expect(Math.abs(x)).toBeLessThanOrEqual(M);
      if (cam.projection !== 'orthographic') throw new Error(`expected orthographic, got ${cam.projection}`);
      const radius = 0.5 * Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
      const d = Math.hypot(cam.eye[0] - cam.target[0], cam.eye[1] - cam.target[1], cam.eye[2] - cam.target[2]);
      expect(d).toBeGreaterThan(1.01 * radius);
      expect(cam.height).toBeGreaterThan(0);
    }
  });

  test('a box filling the whole +-1e100 cube: the eye is clamped to the limit, never beyond', () => {
    const cam = frameBounds([-M, M, -M, M, -M, M]);
    expect(() => parseCamera(cam)).not.toThrow();
    expect(Math.max(...cam.eye.map(Math.abs))).toBeGreaterThan(0.99 * M);
  });

  test('an asked-for orthographic camera is clamped too', () => {
    const cam = frameBounds([-M, M, -M, M, -M, M], { projection: 'orthographic' });
    expect(() => parseCamera(cam)).not.toThrow();
  });

  test('an ordinary mesh keeps its perspective camera, with the eye where the frustum fit puts it', () => {
    const cam = frameBounds([0, 1, 0, 2, 0, 3]);
    if (cam.projection !== 'perspective') throw new Error(`expected perspective, got ${cam.projection}`);
    expect(cam.fovy).toBe(30);
    const d = Math.hypot(cam.eye[0] - 0.5, cam.eye[1] - 1, cam.eye[2] - 1.5);
    expect(d).toBeGreaterThan(((0.5 * Math.hypot(1, 2, 3)) / Math.tan((15 * Math.PI) / 180)) * 0.9);
  });
});
