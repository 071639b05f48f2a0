// The paired A/B loop of bench/speed/ab.mjs, shared by its Node side and the
// benchmark page (zsBench.pair): every renderer gets the scene and two frames
// first (the engine's optimizing tier compiles the hot functions), then the
// renderers take turns frame by frame, so a burst of load falls on all alike.
// Renderer k renders on threads[k] threads (1 unless given). Returns each
// renderer's frame times (RenderStats.renderMs) and the threads its last frame
// used; between() runs after every frame (the page lets itself breathe there).
export async function pairedFrames(renderers, mesh, job, frames, between = async () => {}, threads = []) {
  for (const [k, r] of renderers.entries()) {
    r.setMesh(mesh);
    r.setTransferFunction(job.tf);
    r.setOptions({ width: job.size[0], height: job.size[1], integrator: 'exact', threads: threads[k] ?? 1 });
    for (let i = 0; i < 2; i++) {
      r.setCamera(job.cameras[i % job.cameras.length]);
      r.render();
    }
  }
  const out = renderers.map(() => ({ ms: [], threadsUsed: 0 }));
  for (let i = 0; i < frames; i++)
    for (let k = 0; k < renderers.length; k++) {
      renderers[k].setCamera(job.cameras[1 + (i % (job.cameras.length - 1))]);
      const stats = renderers[k].render();
      out[k].ms.push(stats.renderMs);
      out[k].threadsUsed = stats.threadsUsed ?? 1;
      await between();
    }
  return out;
}
