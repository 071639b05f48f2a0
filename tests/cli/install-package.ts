// The npm package as a user gets it: `npm pack` of the repository, unpacked into an empty
// project's node_modules/zsweep. Dependencies (and tools such as vite) are linked from the
// repository's node_modules, so no network is needed. Shared by tests/cli/package.test.ts
// (Node) and tests/browser/package.spec.ts (pages).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO = fileURLToPath(new URL('../../', import.meta.url));

export interface InstalledPackage {
  /** The empty project (has package.json and node_modules/). */
  app: string;
  /** node_modules/zsweep inside it. */
  pkg: string;
  tarball: string;
}

/** Every file the package's exports, main, types and bin point at, relative to its root. */
export function exportTargets(pkgJson: {
  main?: string;
  types?: string;
  bin?: Record<string, string>;
  exports: Record<string, unknown>;
}): string[] {
  const out = new Set<string>();
  const walk = (v: unknown) => {
    if (typeof v === 'string') out.add(v.replace(/^\.\//, ''));
    else if (v && typeof v === 'object') Object.values(v).forEach(walk);
  };
  walk(pkgJson.exports);
  walk(pkgJson.main);
  walk(pkgJson.types);
  walk(pkgJson.bin);
  return [...out];
}

/** Packs the repository and installs the tarball into a new temporary project. Fails early,
 *  naming what is missing, when the build outputs the package ships do not exist. */
export function packAndInstall(opts: { link?: string[]; prefix?: string } = {}): InstalledPackage {
  const pkgJson = JSON.parse(readFileSync(join(REPO, 'package.json'), 'utf8'));
  const missing = exportTargets(pkgJson).filter((f) => !existsSync(join(REPO, f)));
  if (missing.length) throw new Error(`the package is not built (missing ${missing.join(', ')}): run "npm run build"`);
  const app = mkdtempSync(join(tmpdir(), opts.prefix ?? 'zsweep-pack-'));
  const out = execFileSync('npm', ['pack', '--silent', '--pack-destination', app], { cwd: REPO, encoding: 'utf8' });
  const tarball = join(app, out.trim().split('\n').pop()!);
  const pkg = join(app, 'node_modules', 'zsweep');
  mkdirSync(pkg, { recursive: true });
  execFileSync('tar', ['-xzf', tarball, '-C', pkg, '--strip-components=1']);
  for (const dep of [...Object.keys(pkgJson.dependencies ?? {}), ...(opts.link ?? [])]) {
    symlinkSync(join(REPO, 'node_modules', dep), join(app, 'node_modules', dep));
  }
  writeFileSync(join(app, 'package.json'), JSON.stringify({ name: 'app', type: 'module', private: true }));
  return { app, pkg, tarball };
}

/** The fenced code block after the README line `<!-- example: NAME ... -->`, as a user would
 *  copy it, so the tests run exactly what the README shows. */
export function readmeExample(name: string): string {
  const readme = readFileSync(join(REPO, 'README.md'), 'utf8');
  const marker = `<!-- example: ${name}`;
  const at = readme.indexOf(marker);
  if (at < 0) throw new Error(`README.md has no example "${name}"`);
  const m = /```[a-z]*\n([\s\S]*?)\n```/.exec(readme.slice(at));
  if (!m) throw new Error(`README.md example "${name}" has no code block`);
  return m[1] + '\n';
}
