// The demo app (web/demo) for `npm start` / `npm run dev`, `npm run build:web` (into
// dist/demo) and `npm run preview`. The page runs under a strict Content-Security-Policy
// (no eval; WebAssembly allowed by 'wasm-unsafe-eval'), sent as headers by the dev and
// preview servers (the worker gets its policy from its own response) and also written into
// the built index.html as a meta tag for static hosting. COOP/COEP make the page
// cross-origin isolated, ready for SharedArrayBuffer threads later.
import { fileURLToPath } from 'node:url';
import { defineConfig, type Plugin, type UserConfig } from 'vite';

const root = fileURLToPath(new URL('.', import.meta.url));

const strictDirectives = {
  'default-src': ["'self'"],
  'script-src': ["'self'", "'wasm-unsafe-eval'"],
  'worker-src': ["'self'"],
  'style-src': ["'self'"],
  'img-src': ["'self'", 'blob:', 'data:'],
  'connect-src': ["'self'"],
  'object-src': ["'none'"],
  'base-uri': ["'self'"],
  'form-action': ["'none'"],
};

function csp(dev: boolean): string {
  const d: Record<string, string[]> = structuredClone(strictDirectives);
  // Only the dev server injects CSS as <style> elements (HMR); scripts stay strict.
  if (dev) d['style-src'].push("'unsafe-inline'");
  return Object.entries(d)
    .map(([k, v]) => `${k} ${v.join(' ')}`)
    .join('; ');
}

function headers(dev: boolean): Record<string, string> {
  return {
    'Content-Security-Policy': csp(dev),
    'Cross-Origin-Opener-Policy': 'same-origin',
    'Cross-Origin-Embedder-Policy': 'require-corp',
    'Cross-Origin-Resource-Policy': 'same-origin',
  };
}

/** Fills the CSP meta tag of index.html with the policy of this mode. */
function cspMeta(dev: boolean): Plugin {
  return {
    name: 'zsweep-csp-meta',
    transformIndexHtml: (html) => html.replaceAll('%ZSWEEP_CSP%', csp(dev)),
  };
}

/**
 * Library build: Vite writes relative asset URLs as `new URL(new URL('x', import.meta.url).href,
 * '' + import.meta.url)`. A consumer's bundler recognises only the plain form: it then bundles
 * `new Worker(new URL('./w.js', import.meta.url))` as a worker (with the .wasm and chunks that
 * worker names) instead of copying the script alone. Same URL at run time.
 */
function plainAssetUrls(): Plugin {
  const nested =
    /new URL\(\s*(?:\/\* @vite-ignore \*\/\s*)?new URL\(`([^`$]+)`,\s*import\.meta\.url\)\.href,\s*``\s*\+\s*import\.meta\.url\)/g;
  const plain = (code: string) =>
    code.replace(
      nested,
      (_, file: string) => `new URL(${JSON.stringify(file.startsWith('.') ? file : `./${file}`)}, import.meta.url)`,
    );
  return {
    name: 'zsweep-plain-asset-urls',
    apply: 'build',
    generateBundle(_, bundle) {
      for (const out of Object.values(bundle)) {
        if (out.type === 'chunk') out.code = plain(out.code);
        else if (out.fileName.endsWith('.js'))
          out.source = plain(typeof out.source === 'string' ? out.source : new TextDecoder().decode(out.source));
      }
    },
  };
}

export default defineConfig(({ command, mode }): UserConfig => {
  const dev = command === 'serve' && !process.argv.includes('preview');
  if (mode === 'lib') {
    // `vite build --mode lib`: the browser library (dist/browser), one module per entry so a
    // page that only renders loads viewer.js and never widgets.js. An app build rather than
    // Vite's library mode, which would inline the worker and the .wasm as base64: here they
    // stay files next to the modules, found through import.meta.url (CSP-friendly).
    return {
      root,
      // Asset URLs relative to the importing module, wherever the library is served from.
      base: './',
      publicDir: false,
      plugins: [plainAssetUrls()],
      worker: { format: 'es' },
      build: {
        outDir: `${root}dist/browser`,
        emptyOutDir: true,
        target: 'es2022',
        assetsInlineLimit: 0,
        modulePreload: false,
        rolldownOptions: {
          input: { viewer: `${root}web/viewer/index.ts`, widgets: `${root}web/widgets/index.ts` },
          preserveEntrySignatures: 'strict',
          output: { format: 'es', entryFileNames: '[name].js', chunkFileNames: 'chunks/[name]-[hash].js' },
        },
      },
    };
  }
  return {
    root: `${root}web/demo`,
    publicDir: `${root}public`,
    base: './',
    plugins: [cspMeta(dev)],
    worker: { format: 'es' },
    build: {
      outDir: `${root}dist/demo`,
      emptyOutDir: true,
      target: 'es2022',
      // The .wasm must stay a file (CSP: no data: URLs for scripts or wasm).
      assetsInlineLimit: 0,
      rolldownOptions: {
        // The demo, and a page with the viewer alone (shows what a render-only page ships).
        input: { main: `${root}web/demo/index.html`, viewerOnly: `${root}web/demo/viewer-only.html` },
      },
    },
    server: {
      headers: headers(true),
      // The demo imports web/core, web/viewer, web/widgets and dist/wasm outside its root.
      fs: { allow: [root] },
    },
    preview: { headers: headers(false) },
  };
});
