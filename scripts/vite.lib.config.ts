// Builds the package entry (web/index.ts) and the command line (web/cli/main.ts)
// for Node into dist/lib/ (an SSR build keeps node: built-ins and dependencies
// external). The WASM glue stays external as '#zsweep-core', which package.json
// "imports" maps to dist/wasm/zsweep_core.js, so one copy of the module serves
// the source tree, the build and an installed package.
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const root = fileURLToPath(new URL('..', import.meta.url));

export default defineConfig({
  root,
  publicDir: false,
  logLevel: 'warn',
  build: {
    ssr: true,
    outDir: 'dist/lib',
    emptyOutDir: true,
    target: 'node20',
    sourcemap: true,
    minify: false,
    rolldownOptions: {
      input: { index: 'web/index.ts', cli: 'web/cli/main.ts' },
      external: [/^node:/, 'pngjs', 'fflate', '#zsweep-core', '#zsweep-core-mt'],
      output: { format: 'es', entryFileNames: '[name].js', chunkFileNames: '[name]-[hash].js' },
    },
  },
});
