/** The CLI's outputs: checked before any work, written all or nothing. */
import { copyFile, link, lstat, realpath, rename, stat, unlink, writeFile } from 'node:fs/promises';
import { basename, dirname, join, resolve } from 'node:path';
import { CliError } from './input';

/** Checks before any work that `path` can become a file: not a directory, its folder exists. */
export async function checkOutput(flag: string, path: string): Promise<void> {
  const target = await stat(path).catch(() => undefined);
  if (target?.isDirectory()) throw new CliError(`${flag} ${JSON.stringify(path)} is a directory`, 2);
  const dir = dirname(resolve(path));
  const parent = await stat(dir).catch(() => undefined);
  if (!parent?.isDirectory())
    throw new CliError(`${flag} ${JSON.stringify(path)}: directory ${JSON.stringify(dir)} does not exist`, 2);
}

/** Where `path` lands: its folder's real path with its name (an existing file: its own real path). */
async function whereWritten(path: string): Promise<string> {
  const abs = resolve(path);
  return realpath(abs).catch(async () => join(await realpath(dirname(abs)), basename(abs)));
}

/**
 * Refuses two outputs that are one file however they are spelt (`a.png`, `./a.png`, a symbolic
 * link, a hard link): both would share one temporary file and the second write would undo the first.
 */
export async function checkDistinct(a: [flag: string, path: string], b: [flag: string, path: string]): Promise<void> {
  const [ra, rb] = await Promise.all([whereWritten(a[1]), whereWritten(b[1])]);
  const [sa, sb] = await Promise.all([stat(ra).catch(() => undefined), stat(rb).catch(() => undefined)]);
  if (ra === rb || (sa && sb && sa.dev === sb.dev && sa.ino === sb.ino)) {
    throw new CliError(`${a[0]} ${JSON.stringify(a[1])} and ${b[0]} ${JSON.stringify(b[1])} name the same file`, 2);
  }
}

/** Keeps a copy of an existing `path` at `backup` (a hard link, else a copy); false when there is none. */
async function keep(path: string, backup: string): Promise<boolean> {
  if (!(await lstat(path).catch(() => undefined))) return false;
  await link(path, backup).catch(() => copyFile(path, backup));
  return true;
}

/**
 * Writes every file or none: each to a temporary file beside it, then the renames. A file the
 * user had before is kept aside first, so a failed rename puts it back instead of losing it;
 * what was renamed in place of nothing is removed, and every temporary file.
 */
export async function writeAll(files: [path: string, data: Uint8Array | string][]): Promise<void> {
  const aside = (path: string, what: string): string =>
    resolve(dirname(resolve(path)), `.${basename(path)}.${process.pid}.${what}`);
  const tmp = files.map(([path]) => aside(path, 'tmp'));
  const backup = files.map(([path]) => aside(path, 'old'));
  const kept: boolean[] = [];
  const done: number[] = [];
  let current = files[0][0];
  try {
    for (let i = 0; i < files.length; i++) {
      current = files[i][0];
      await writeFile(tmp[i], files[i][1]);
    }
    for (let i = 0; i < files.length; i++) {
      current = files[i][0];
      kept[i] = await keep(current, backup[i]);
      await rename(tmp[i], current);
      done.push(i);
    }
  } catch (e) {
    for (const i of done) await (kept[i] ? rename(backup[i], files[i][0]) : unlink(files[i][0])).catch(() => {});
    await Promise.all([...tmp, ...backup].map((p) => unlink(p).catch(() => {})));
    // A failure the system reports (full disk, permissions, ...) is the output path's, not a bug.
    const status = (e as NodeJS.ErrnoException).code ? 2 : 1;
    throw new CliError(`cannot write ${JSON.stringify(current)}: ${(e as Error).message}`, status);
  }
  await Promise.all(backup.filter((_, i) => kept[i]).map((p) => unlink(p).catch(() => {})));
}
