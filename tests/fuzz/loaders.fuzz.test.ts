/**
 * Property-based fuzzing of the mesh loaders (TOFF, legacy VTK, VTK XML .vtu/.vti/.vts/.vtr,
 * the collections .pvtu/.pvti/.pvts/.pvtr/.vtm/.pvd with the files they name, Gmsh .msh, and
 * the files of higher-order cells and polyhedra), seeded from the real files
 * (tests/fuzz/seeds.ts): bytes set, cut, deleted, duplicated, spliced from another seed,
 * format tokens inserted, header numbers replaced by hostile ones or scaled; for a
 * collection, the mutations hit the main file or one of the files it names, or a named file
 * goes missing. Whatever the bytes, loadMesh either returns MeshData whose arrays are
 * consistent (and that the renderer's own argument check accepts) or throws a ZSweepError
 * with a loader code and a message; never another exception, never a slow parse, never an
 * allocation out of proportion to the bytes (a count the bytes cannot hold must be refused
 * first).
 *
 * Runs: ZSWEEP_FUZZ_RUNS (default a few hundred per group); seed: ZSWEEP_FUZZ_SEED
 * (a number, or "random").
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { FORMATS, type LoadMeshOptions, type MeshFormat } from '../../web/loaders/index';
import { checkLoad } from './invariants';
import { fcParams, meshSeeds, mutate, mutationArb, type Seed, type SeedGroup } from './seeds';

// Mostly the default scalar; sometimes a name (which the file may not have), a time step.
const optionsArb: fc.Arbitrary<LoadMeshOptions> = fc.record({
  scalar: fc.oneof(
    { weight: 9, arbitrary: fc.constant(undefined) },
    {
      weight: 1,
      arbitrary: fc.constantFrom('scalar', 'Pressure', 'Temp', 'x', 'x (cell)', 'x (point)', '', 'StressNorm', 'RTData', 'U (X)'),
    },
  ),
  higherOrder: fc.constantFrom(undefined, 'subdivide' as const, 'corners' as const),
  timeStep: fc.oneof(
    { weight: 9, arbitrary: fc.constant(undefined) },
    { weight: 1, arbitrary: fc.constantFrom(0, 1, 2, -1, 1e9) },
  ),
});

/** The VTK XML formats may hold zlib data, which inflates up to 1032:1. */
const XML_FORMATS = new Set<MeshFormat>(['vtu', 'vti', 'vts', 'vtr', 'pvtu', 'pvti', 'pvts', 'pvtr', 'vtm', 'pvd']);
const inflates = (s: Seed) => XML_FORMATS.has(s.format) || s.related !== undefined;

/** Which file of a seed the mutations hit (0: the main one), and whether a named file is dropped. */
interface Target {
  file: number;
  drop: boolean;
}
const targetArb: fc.Arbitrary<Target> = fc.record({ file: fc.nat(), drop: fc.boolean() });

/** The mutated input: the main bytes and the named files, one of them mutated or missing. */
function mutated(seed: Seed, muts: Parameters<typeof mutate>[1], t: Target, all: Seed[]) {
  const related = seed.related && new Map(seed.related);
  const keys = related ? [...related.keys()] : [];
  const k = t.file % (keys.length + 1);
  if (k === 0) return { bytes: mutate(seed.bytes, muts, all), related };
  const key = keys[k - 1];
  // One in eight: the named file goes missing (MISSING_FILE) instead of being changed.
  if (t.drop && (t.file & 7) === 0) related!.delete(key);
  else related!.set(key, mutate(related!.get(key)!, muts, all));
  return { bytes: seed.bytes, related };
}

function fuzzGroup(name: string, seeds: Seed[], all: Seed[], withFormat: boolean, runs: number) {
  it(`${name}: ${seeds.length} seeds, mutated`, () => {
    expect(seeds.length, `no seeds for ${name}`).toBeGreaterThan(0);
    const outcomes = new Map<string, number>();
    fc.assert(
      fc.property(
        fc.nat({ max: seeds.length - 1 }),
        fc.array(mutationArb, { minLength: 1, maxLength: 4 }),
        targetArb,
        optionsArb,
        (i, muts, target, opts) => {
          const seed = seeds[i];
          const { bytes, related } = mutated(seed, muts, target, all);
          const o: LoadMeshOptions = {
            ...opts,
            related,
            ...(withFormat ? { format: seed.format } : { fileName: seed.fileName }),
          };
          const r = checkLoad(bytes, o, inflates(seed));
          outcomes.set(r, (outcomes.get(r) ?? 0) + 1);
        },
      ),
      fcParams(runs),
    );
    if (process.env.ZSWEEP_FUZZ_RUNS) console.log(`${name}: outcomes ${JSON.stringify(Object.fromEntries(outcomes))}`);
    // Mutations must not all be rejected in the same way: some inputs still load.
    expect(outcomes.get('ok') ?? 0, JSON.stringify([...outcomes])).toBeGreaterThan(0);
    expect(outcomes.size, JSON.stringify([...outcomes])).toBeGreaterThan(1);
  }, 300_000);
}

const GROUPS: [SeedGroup, string, number][] = [
  ['toff', 'TOFF', 600],
  ['vtk', 'legacy VTK (unstructured and structured datasets, polyhedra)', 800],
  ['vtu', 'VTU', 800],
  ['structured', 'VTK XML .vti/.vts/.vtr', 600],
  ['collection', 'collections .pvtu/.pvti/.pvts/.pvtr/.vtm/.pvd with their files', 500],
  ['msh', 'Gmsh .msh 2.2/4.1 ascii/binary', 600],
  ['cells', 'quadratic, Lagrange and polyhedron cells (.vtu)', 500],
];

describe('loader fuzzing', () => {
  const seeds = meshSeeds();
  const all = Object.values(seeds).flat();

  it('the seeds themselves load or fail cleanly', () => {
    let ok = 0;
    for (const s of all) if (checkLoad(s.bytes, { fileName: s.fileName, related: s.related }, inflates(s)) === 'ok') ok++;
    // Most seeds are valid files (some fixtures are refused on purpose; heads of real files are cut).
    expect(ok).toBeGreaterThan(all.length * 0.8);
    for (const [g] of GROUPS) expect(seeds[g].length, g).toBeGreaterThan(0);
  });

  for (const [g, name, runs] of GROUPS) fuzzGroup(name, seeds[g], all, true, runs);
  // Any seed through any reader, and sniffing.
  fuzzGroup('cross-format, by file name', all, all, false, 600);
  for (const f of Object.keys(FORMATS) as MeshFormat[]) {
    it(`every seed read as ${f}`, () => {
      for (const s of all) checkLoad(s.bytes, { format: f, related: s.related }, true);
    });
  }
});
