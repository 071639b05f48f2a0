/** The files of a multi-file drop or a folder: their paths, which one to open, and the
 *  others keyed as the loaders look them up (relative to the opened file's folder). */
import { COLLECTION_FORMATS, FORMATS, detectFormat } from '../loaders';

/** Why a fetched response is no mesh file, or null: a failed status, or an HTML page (what a
 *  server with a fallback page, such as Vite's, answers for a file it does not have). */
export function responseProblem(res: Response): string | null {
  if (!res.ok) return `HTTP ${res.status}`;
  if (/^text\/html\b/i.test(res.headers.get('content-type') ?? ''))
    return 'the server sent an HTML page, not a mesh file (is the path right?)';
  return null;
}

/** A file with its path inside what the user gave ('/'-separated, no leading '/'). */
export interface PathFile {
  path: string;
  file: Blob;
}

/** `path` relative to the folder of `fromFile` (both relative to the same root). */
export function relativePath(fromFile: string, path: string): string {
  const from = fromFile.split('/').slice(0, -1);
  const to = path.split('/');
  let common = 0;
  while (common < from.length && common < to.length - 1 && from[common] === to[common]) common++;
  return [...Array<string>(from.length - common).fill('..'), ...to.slice(common)].join('/');
}

/** The other files keyed by their path relative to the main file's folder. */
export function relatedFiles(mainPath: string, files: readonly PathFile[]): Map<string, Blob> {
  const map = new Map<string, Blob>();
  for (const f of files) if (f.path !== mainPath) map.set(relativePath(mainPath, f.path), f.file);
  return map;
}

/** A File's path inside a chosen folder (webkitdirectory), else its name. */
export function pathOfFile(file: File): string {
  return file.webkitRelativePath || file.name;
}

const EXTENSIONS: ReadonlySet<string> = new Set(Object.values(FORMATS).flat());

/** Rank of a file as the one to open: collections first (.pvd, which names .vtm or pieces,
 *  before them), then any mesh; -1 for files that are no mesh (READMEs, .h5 next to .xdmf). */
function rank(path: string): number {
  const ext = /\.([^./]+)$/.exec(path)?.[1]?.toLowerCase() ?? '';
  if (!EXTENSIONS.has(ext)) return -1;
  const format = detectFormat(new Uint8Array(0), path);
  if (format === 'pvd') return 3;
  if (format === 'vtm') return 2;
  return COLLECTION_FORMATS.has(format) ? 1 : 0;
}

/** The file to open among several: the highest-ranked, then the shallowest, then by name. */
export function pickMainFile<T extends { path: string }>(files: readonly T[]): T | undefined {
  let best: T | undefined;
  const depth = (p: string) => p.split('/').length;
  for (const f of files) {
    const r = rank(f.path);
    if (r < 0) continue;
    if (
      !best ||
      r > rank(best.path) ||
      (r === rank(best.path) && (depth(f.path) < depth(best.path) || (depth(f.path) === depth(best.path) && f.path < best.path)))
    ) {
      best = f;
    }
  }
  return best;
}

/** Bounds the walk of a dropped folder. */
export const MAX_DROPPED_FILES = 10000;

/** Every file of a drop, folders walked (DataTransferItem.webkitGetAsEntry), with paths. */
export async function droppedFiles(data: DataTransfer): Promise<PathFile[]> {
  const entries = [...data.items].map((item) => item.webkitGetAsEntry?.() ?? null);
  // Without entries (or for plain files) the drop's FileList is all there is.
  if (entries.every((e) => !e || e.isFile)) return [...data.files].map((f) => ({ path: f.name, file: f }));
  const out: PathFile[] = [];
  const walk = async (entry: FileSystemEntry): Promise<void> => {
    if (out.length >= MAX_DROPPED_FILES) return;
    if (entry.isFile) {
      const file = await new Promise<File>((resolve, reject) => (entry as FileSystemFileEntry).file(resolve, reject));
      out.push({ path: entry.fullPath.replace(/^\/+/, ''), file });
      return;
    }
    const reader = (entry as FileSystemDirectoryEntry).createReader();
    // readEntries gives a batch at a time, an empty one at the end.
    for (;;) {
      const batch = await new Promise<FileSystemEntry[]>((resolve, reject) => reader.readEntries(resolve, reject));
      if (batch.length === 0) return;
      for (const e of batch) await walk(e);
    }
  };
  for (const e of entries) if (e) await walk(e);
  return out;
}
