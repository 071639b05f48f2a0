/**
 * Collections: .pvtu/.pvti/.pvts/.pvtr (pieces), .vtm (blocks), .pvd (time steps). They name
 * other files, which `open` parses (the caller has read them; see index.ts).
 * TODO(collections): not written yet.
 */
import { ZSweepError } from '../core/errors';
import type { ParsedMesh } from './mesh';

export type CollectionFormat = 'pvtu' | 'pvti' | 'pvts' | 'pvtr' | 'vtm' | 'pvd';

export interface CollectionOptions {
  timeStep?: number;
  /** Parses a file the collection names, by its path relative to the main file's folder. */
  open: (path: string) => ParsedMesh;
}

/** The files the collection names directly, as written in it (for the time step chosen). */
export function collectionReferences(_bytes: Uint8Array, key: string, format: CollectionFormat, _opts: { timeStep?: number }): string[] {
  throw new ZSweepError('UNSUPPORTED_FORMAT', `${key}: .${format} files are not read yet`);
}

export function parseCollection(_bytes: Uint8Array, key: string, format: CollectionFormat, _opts: CollectionOptions): ParsedMesh {
  throw new ZSweepError('UNSUPPORTED_FORMAT', `${key}: .${format} files are not read yet`);
}
