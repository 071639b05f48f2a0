/**
 * The zsweep package entry: the WASM renderer, the mesh loaders and the error type.
 *
 *   const mesh = loadMesh(bytes, { fileName: 'spx.off' });
 *   const r = await ZSweepRenderer.create();
 *   r.setMesh(mesh); r.setTransferFunction(tf); r.setCamera(camera);
 *   r.setOptions({ width: 512, height: 512 });
 *   const stats = r.render(); const rgba = r.readPixels();
 *   r.dispose();
 */
export { ZSweepRenderer, parseCamera, parseTransferFunction, preloadModule } from './core/renderer';
export type { ModuleOptions } from './core/renderer';
export { ZSweepError, STATUS_CODES } from './core/errors';
export { rotateCamera } from './core/camera';
export type { ZSweepErrorCode } from './core/errors';
export type * from './core/types';
export { loadMesh, openMesh, referencedFiles, resolveRelative, detectFormat, FORMATS, MESH_FILE_ACCEPT } from './loaders';
export type { LoadMeshOptions, MeshFormat, ReadRelated } from './loaders';
