/** The CLI's outputs: checked before any work, written all or nothing. */
import { rename, stat, unlink, writeFile } from 'node:fs/promises';
import { basename, dirname, resolve } from 'node:path';
import { CliError } from './input';

/** Checks before any work that `path` can become a file: not a directory, its folder exists. */
export async function checkOutput(flag: string, path: string): Promise<void> {
  const target = await stat(path).catch(() => undefined);
  if (target?.isDirectory()) throw new CliError(`${flag} ${JSON.stringify(path)} is a directory`, 2);
  const dir = dirname(resolve(path));
  const parent = await stat(dir).catch(() => undefined);
  if (!parent?.isDirectory()) throw new CliError(`${flag} ${JSON.stringify(path)}: directory ${JSON.stringify(dir)} does not exist`, 2);
}

/**
 * Writes every file or none: each to a temporary file beside it, then the renames; a failed
 * rename removes what was already renamed and every temporary file.
 */
export async function writeAll(files: [path: string, data: Uint8Array | string][]): Promise<void> {
  const tmp = files.map(([path]) => resolve(dirname(resolve(path)), `.${basename(path)}.${process.pid}.tmp`));
  const done: string[] = [];
  let current = files[0][0];
  try {
    for (let i = 0; i < files.length; i++) {
      current = files[i][0];
      await writeFile(tmp[i], files[i][1]);
    }
    for (let i = 0; i < files.length; i++) {
      current = files[i][0];
      await rename(tmp[i], current);
      done.push(current);
    }
  } catch (e) {
    await Promise.all([...tmp, ...done].map((p) => unlink(p).catch(() => {})));
    // A failure the system reports (full disk, permissions, ...) is the output path's, not a bug.
    const status = (e as NodeJS.ErrnoException).code ? 2 : 1;
    throw new CliError(`cannot write ${JSON.stringify(current)}: ${(e as Error).message}`, status);
  }
}
