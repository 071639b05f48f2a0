/** One size rule for structured grids (grid.ts checkGridSize), in the legacy and the XML readers. */
import { describe, expect, it } from 'vitest';
import { checkGridSize, MAX_EMPTY_GRID_POINTS } from '../../web/loaders/grid';
import { loadMesh } from '../../web/loaders/index';
import { enc, expectZError } from './helpers';

const vti = (e: string) =>
  enc(`<?xml version="1.0"?>
<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian">
<ImageData WholeExtent="${e}" Origin="0 0 0" Spacing="1 1 1">
<Piece Extent="${e}"></Piece>
</ImageData>
</VTKFile>
`);

describe('structured grid size', () => {
  it('a .vti of a few hundred bytes claiming 251^3 points and no arrays is refused at once', () => {
    const bytes = vti('0 250 0 250 0 250');
    const t = performance.now();
    expectZError(
      () => loadMesh(bytes, { fileName: 'big.vti' }),
      'PARSE_ERROR',
      'big.vti',
      `make 15813251 points, more than the file's ${bytes.length} bytes hold data for`,
    );
    expect(performance.now() - t).toBeLessThan(500);
  });

  it('a .vti without arrays of up to 2^22 points loads (a shape with the constant scalar)', () => {
    const m = loadMesh(vti('0 15 0 15 0 15'), { fileName: 'ok.vti' });
    expect(m.report.points).toBe(16 ** 3);
  });

  it('the legacy reader applies the same rule', () => {
    const head = '# vtk DataFile Version 4.2\nx\nASCII\nDATASET STRUCTURED_POINTS\n';
    expectZError(
      () => loadMesh(enc(`${head}DIMENSIONS 251 251 251\n`), { fileName: 'big.vtk' }),
      'PARSE_ERROR',
      'DIMENSIONS 251 x 251 x 251 make 15813251 points',
    );
  });

  it('the rule: max(2^22 points, one per byte of the file)', () => {
    expect(checkGridSize([1024, 1024, 4], 0, 'g')).toBe(MAX_EMPTY_GRID_POINTS);
    expectZError(() => checkGridSize([1024, 1024, 5], 100, 'g'), 'PARSE_ERROR', 'g make 5242880 points');
    expect(checkGridSize([1024, 1024, 5], 5242880, 'g')).toBe(5242880);
  });
});

describe('compressed structured grids', () => {
  it('compressed data counts as what it may inflate to (a VTK-written zlib 256^3 uint8 mask is 108,214 bytes)', () => {
    expect(checkGridSize([256, 256, 256], 108214, 'g', undefined, 1032)).toBe(256 ** 3);
    expectZError(
      () => checkGridSize([256, 256, 256], 108214, 'g'),
      'PARSE_ERROR',
      "g make 16777216 points, more than the file's 108214 bytes hold data for",
    );
    // The ceiling: coordinates of 24 bytes a point in one 4 GiB array.
    expectZError(() => checkGridSize([1000, 1000, 1000], 1e9, 'g', undefined, 1032), 'PARSE_ERROR', 'g make 1000000000 points');
  });

  it('a compressed .vti without arrays gets no inflation: its points are implied by the header alone', () => {
    const bytes = enc(
      new TextDecoder().decode(vti('0 250 0 250 0 250')).replace('byte_order=', 'compressor="vtkZLibDataCompressor" byte_order='),
    );
    expectZError(
      () => loadMesh(bytes, { fileName: 'z.vti' }),
      'PARSE_ERROR',
      `make 15813251 points, more than the file's ${bytes.length} bytes hold data for`,
    );
  });
});
