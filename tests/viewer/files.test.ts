// The viewer's handling of several files: relative paths, which file a drop or folder opens,
// the others keyed as the loaders look them up (resolveRelative of the naming file's path).
import { describe, expect, it } from 'vitest';
import { pickMainFile, relatedFiles, relativePath } from '../../web/viewer/files';
import { resolveRelative } from '../../web/loaders';

const f = (path: string) => ({ path, file: new Blob([path]) });

describe('relativePath', () => {
  it('is the path from the folder of the first file', () => {
    expect(relativePath('run/case.pvd', 'run/case/step_0.vtu')).toBe('case/step_0.vtu');
    expect(relativePath('case.pvd', 'step_0.vtu')).toBe('step_0.vtu');
    expect(relativePath('a/b/main.vtm', 'a/c/x.vtu')).toBe('../c/x.vtu');
    expect(relativePath('a/main.vtm', 'b/x.vtu')).toBe('../b/x.vtu');
    // A folder named like the file's own is not its folder.
    expect(relativePath('ab/main.vtm', 'a/x.vtu')).toBe('../a/x.vtu');
  });

  it('is what resolveRelative gives back for the reference as written', () => {
    const cases: [string, string][] = [
      ['run/case.pvd', 'run/case/step_0.vtu'],
      ['a/b/main.vtm', 'a/c/d/x.vtu'],
      ['main.pvtu', 'main/main_1.vtu'],
    ];
    for (const [main, file] of cases) {
      const rel = relativePath(main, file);
      expect(resolveRelative(main.split('/').pop()!, rel)).toBe(rel);
    }
  });
});

describe('pickMainFile', () => {
  it('opens the collection: .pvd, then .vtm, then a parallel file, then any mesh', () => {
    expect(pickMainFile([f('s/a_0.vtu'), f('s/a.pvd'), f('s/a.vtm')])?.path).toBe('s/a.pvd');
    expect(pickMainFile([f('b/x_0.vtu'), f('b.vtm'), f('p.pvtu')])?.path).toBe('b.vtm');
    expect(pickMainFile([f('p_0.vtu'), f('p.pvtu'), f('p_1.vtu')])?.path).toBe('p.pvtu');
    expect(pickMainFile([f('README.md'), f('m.msh')])?.path).toBe('m.msh');
  });

  it('takes the shallowest, then the first by name; none without a mesh file', () => {
    expect(pickMainFile([f('d/deep/x.pvd'), f('d/y.pvd'), f('d/b.pvd')])?.path).toBe('d/b.pvd');
    expect(pickMainFile([f('README.md'), f('data.h5')])).toBeUndefined();
    expect(pickMainFile([])).toBeUndefined();
  });
});

describe('relatedFiles', () => {
  it('keys the other files by path relative to the main file, leaving it out', () => {
    const files = [f('dir/c.vtm'), f('dir/c/b0.vtu'), f('dir/c/b1.vtu'), f('other/z.vtu')];
    const map = relatedFiles('dir/c.vtm', files);
    expect([...map.keys()].sort()).toEqual(['../other/z.vtu', 'c/b0.vtu', 'c/b1.vtu']);
    expect(map.get('c/b1.vtu')).toBe(files[2].file);
  });
});
