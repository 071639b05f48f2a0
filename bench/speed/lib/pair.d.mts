// Types of pair.mjs for the TypeScript that imports it (the page, the tests).
export interface PairedRenderer {
  setMesh(mesh: unknown): unknown;
  setTransferFunction(tf: unknown): unknown;
  setOptions(o: { width: number; height: number; integrator: 'exact'; threads: number }): unknown;
  setCamera(c: unknown): unknown;
  render(): { renderMs: number; threadsUsed?: number };
}
export interface PairedJob {
  tf: unknown;
  cameras: unknown[];
  size: [number, number] | number[];
}
export function pairedFrames(
  renderers: PairedRenderer[],
  mesh: unknown,
  job: PairedJob,
  frames: number,
  between?: () => Promise<unknown>,
  threads?: number[],
): Promise<{ ms: number[]; threadsUsed: number }[]>;
