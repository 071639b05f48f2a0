/**
 * Property-based fuzzing of the mesh loaders (TOFF, legacy VTK, VTU), seeded from the real
 * files (tests/fuzz/seeds.ts): bytes set, cut, deleted, duplicated, spliced from another
 * seed, format tokens inserted, header numbers replaced by hostile ones or scaled.
 * Whatever the bytes, loadMesh either returns MeshData whose arrays are consistent (and
 * that the renderer's own argument check accepts) or throws a ZSweepError with a loader
 * code and a message; never another exception, never a slow parse, never an allocation
 * out of proportion to the bytes (a count the bytes cannot hold must be refused first).
 *
 * Runs: ZSWEEP_FUZZ_RUNS (default a few hundred per format); seed: ZSWEEP_FUZZ_SEED
 * (a number, or "random").
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import type { LoadMeshOptions } from '../../web/loaders/index';
import { checkLoad } from './invariants';
import { fcParams, meshSeeds, mutate, mutationArb, type Seed } from './seeds';

// Mostly the default scalar; sometimes a name (which the file may not have).
const optionsArb: fc.Arbitrary<LoadMeshOptions> = fc.record({
  scalar: fc.oneof(
    { weight: 9, arbitrary: fc.constant(undefined) },
    { weight: 1, arbitrary: fc.constantFrom('scalar', 'Pressure', 'Temp', 'x', 'x (cell)', 'x (point)', '', 'StressNorm') },
  ),
  linearizeQuadratic: fc.boolean(),
});

function fuzzFormat(name: string, seeds: Seed[], all: Seed[], format: LoadMeshOptions['format'] | undefined, runs: number) {
  it(`${name}: ${seeds.length} seeds, mutated`, () => {
    const outcomes = new Map<string, number>();
    fc.assert(
      fc.property(
        fc.nat({ max: seeds.length - 1 }),
        fc.array(mutationArb, { minLength: 1, maxLength: 4 }),
        optionsArb,
        (i, muts, opts) => {
          const bytes = mutate(seeds[i].bytes, muts, all);
          const o = format ? { ...opts, format } : { ...opts, fileName: seeds[i].name.split(' ').pop() };
          const r = checkLoad(bytes, o, format === 'vtu' || /vtu/i.test(seeds[i].name));
          outcomes.set(r, (outcomes.get(r) ?? 0) + 1);
        },
      ),
      fcParams(runs),
    );
    if (process.env.ZSWEEP_FUZZ_RUNS) console.log(`${name}: outcomes ${JSON.stringify(Object.fromEntries(outcomes))}`);
    // Mutations must not all be rejected in the same way: some inputs still load.
    expect(outcomes.size, JSON.stringify([...outcomes])).toBeGreaterThan(1);
  }, 120_000);
}

describe('loader fuzzing', () => {
  const seeds = meshSeeds();
  const all = [...seeds.toff, ...seeds.vtk, ...seeds.vtu];

  it('the seeds themselves load or fail cleanly', () => {
    for (const s of all) checkLoad(s.bytes, {}, /vtu/i.test(s.name));
    expect(all.length).toBeGreaterThan(30);
  });

  fuzzFormat('TOFF', seeds.toff, all, 'toff', 1000);
  fuzzFormat('legacy VTK', seeds.vtk, all, 'vtk', 1000);
  fuzzFormat('VTU', seeds.vtu, all, 'vtu', 1000);
  // Any seed through any reader, and sniffing.
  fuzzFormat('cross-format', all, all, undefined, 600);
  for (const f of ['toff', 'vtk', 'vtu'] as const) {
    it(`every seed read as ${f}`, () => {
      for (const s of all) checkLoad(s.bytes, { format: f }, true);
    });
  }
});
