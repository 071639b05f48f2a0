// The lint tools, re-exported for the root eslint.config.js so that they resolve from this
// workspace. typescript-eslint parses with TypeScript's JavaScript API, which TypeScript 7
// (the project's tsc, at the root) no longer has: npm keeps typescript 6 here, but hoists
// some of typescript-eslint's helpers (ts-api-utils) to the root, where `require('typescript')`
// would find 7. So, in the lint process only, 'typescript' means this workspace's copy.
import { createRequire } from 'node:module';
import Module from 'node:module';

const typescript6 = createRequire(import.meta.url).resolve('typescript');
const resolve = Module._resolveFilename;
Module._resolveFilename = function (request, ...rest) {
  return resolve.call(this, request === 'typescript' ? typescript6 : request, ...rest);
};

const { default: js } = await import('@eslint/js');
const { default: globals } = await import('globals');
const { default: tseslint } = await import('typescript-eslint');
export { globals, js, tseslint };
