/** `zsweep info`: a mesh's load report, as text for people or as JSON. */
import type { MeshData } from '../core/types';

/** What `info --json` prints: the load report as loadMesh gives it, with bounds and scalar range. */
export function infoJson(file: string, mesh: MeshData) {
  return { file, report: mesh.report, bounds: mesh.bounds, scalarRange: mesh.scalarRange };
}

/** "tetra 10, hexahedron 2" of the nonzero counts. */
function counts(c: Record<string, number>): string {
  return Object.entries(c)
    .filter(([, n]) => n > 0)
    .map(([name, n]) => `${name} ${n}`)
    .join(', ');
}

function range(r: readonly [number, number] | undefined): string {
  return r ? `${r[0]} .. ${r[1]}` : 'not computed';
}

export function formatInfo(file: string, mesh: MeshData): string {
  const r = mesh.report;
  const b = mesh.bounds;
  const lines = [
    `file: ${file}`,
    `format: ${r.format}`,
    `cells in the file: ${r.fileCells ?? r.cells}${r.fileCellCounts ? ` (${counts(r.fileCellCounts)})` : ''}`,
    `cells rendered: ${r.cells} (${counts(r.cellCounts)})`,
    `points rendered: ${r.points}`,
    `bounds: x ${b[0]} .. ${b[1]}, y ${b[2]} .. ${b[3]}, z ${b[4]} .. ${b[5]}`,
    `scalar rendered: ${r.scalarName === '' ? 'none (constant 0)' : `${r.scalarName}, range ${range(mesh.scalarRange)}`}`,
  ];
  const arrays = r.arrays ?? [];
  lines.push(`arrays: ${arrays.length === 0 ? 'none' : ''}`);
  for (const a of arrays) {
    const of = a.components > 1 ? `${a.components} components, magnitude` : '1 component,';
    lines.push(`  ${a.association} ${a.name}: ${of} range ${range(a.range)}`);
  }
  if (r.availableScalars.length > 0)
    lines.push(`scalars offered (--scalar): ${r.availableScalars.map((s) => JSON.stringify(s)).join(', ')}`);
  if (r.blocks?.length) lines.push(`blocks: ${r.blocks.length} (${r.blocks.join(', ')})`);
  if (r.timeSteps?.length) {
    lines.push(`time steps (--time-step): ${r.timeSteps.length}, read: ${r.timeStep ?? 0}`);
    for (const t of r.timeSteps) lines.push(`  ${t.index}: time ${t.time}${t.file ? ` (${t.file})` : ''}`);
  }
  for (const [title, list] of [
    ['conversions', r.conversions],
    ['warnings', r.warnings],
  ] as const) {
    lines.push(`${title}: ${list.length === 0 ? 'none' : ''}`);
    for (const c of list) lines.push(`  ${c}`);
  }
  return lines.map((l) => l.trimEnd()).join('\n');
}
