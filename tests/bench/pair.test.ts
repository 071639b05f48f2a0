// bench/speed/lib/pair.mjs, the loop behind the paired A/B (ab.mjs) and the
// benchmark's paired thread scaling: warm-up, turns, views and thread counts.
import { describe, expect, it } from 'vitest';
import { pairedFrames, type PairedRenderer } from '../../bench/speed/lib/pair.mjs';

type Call = [string, unknown];
function fake(name: string, log: [string, Call][], msOf: (frame: number) => number, threadsUsed: number): PairedRenderer {
  let frame = 0;
  const rec = (c: Call) => log.push([name, c]);
  return {
    setMesh: (m) => rec(['mesh', m]),
    setTransferFunction: (t) => rec(['tf', t]),
    setOptions: (o) => rec(['options', o]),
    setCamera: (c) => rec(['camera', c]),
    render: () => {
      rec(['render', frame]);
      return { renderMs: msOf(frame++), threadsUsed };
    },
  };
}

describe('pairedFrames', () => {
  const job = { tf: 'TF', cameras: ['c0', 'c1', 'c2', 'c3'], size: [64, 32] };

  it('warms every renderer up, then renders the same view on each in turn', async () => {
    const log: [string, Call][] = [];
    const a = fake('a', log, (f) => 100 + f, 1);
    const b = fake('b', log, (f) => 50 + f, 2);
    let breaths = 0;
    const out = await pairedFrames([a, b], 'MESH', job, 5, async () => void breaths++, [1, 2]);

    expect(log.filter(([n, c]) => n === 'a' && c[0] === 'options').map(([, c]) => c[1])).toEqual([
      { width: 64, height: 32, integrator: 'exact', threads: 1 },
    ]);
    expect(log.filter(([n, c]) => n === 'b' && c[0] === 'options').map(([, c]) => c[1])).toEqual([
      { width: 64, height: 32, integrator: 'exact', threads: 2 },
    ]);
    // Two warm-up frames each, a's before b's; then the turns a, b, a, b, ...
    const renders = log.filter(([, c]) => c[0] === 'render').map(([n]) => n);
    expect(renders).toEqual(['a', 'a', 'b', 'b', 'a', 'b', 'a', 'b', 'a', 'b', 'a', 'b', 'a', 'b']);
    // Each turn's two renderers see the same view, cycling over the views after the first.
    const cams = log.filter(([, c]) => c[0] === 'camera').map(([n, c]) => `${n}:${c[1]}`);
    expect(cams.slice(4)).toEqual(['a:c1', 'b:c1', 'a:c2', 'b:c2', 'a:c3', 'b:c3', 'a:c1', 'b:c1', 'a:c2', 'b:c2']);
    // Only the timed frames are returned, with the threads the last one used.
    expect(out).toEqual([
      { ms: [102, 103, 104, 105, 106], threadsUsed: 1 },
      { ms: [52, 53, 54, 55, 56], threadsUsed: 2 },
    ]);
    expect(breaths).toBe(10);
  });

  it('renders on one thread where no thread count is given', async () => {
    const log: [string, Call][] = [];
    await pairedFrames([fake('a', log, () => 1, 1)], 'MESH', job, 1);
    expect(log.find(([, c]) => c[0] === 'options')?.[1][1]).toMatchObject({ threads: 1 });
  });
});
