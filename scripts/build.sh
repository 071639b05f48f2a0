#!/usr/bin/env bash
# Builds the given parts (default: all): wasm, wasm-mt (the pthread module), ts,
# web (when package.json has a build:web script), native, wasm-tests (the gtest
# suite compiled to WASM).
set -euo pipefail
cd "$(dirname "$0")/.."
parts=("$@")
if [ ${#parts[@]} -eq 0 ]; then parts=(wasm wasm-mt ts web native wasm-tests); fi
has_script() { node -e 'process.exit(require("./package.json").scripts?.[process.argv[1]] ? 0 : 1)' "$1"; }
for part in "${parts[@]}"; do
  case "$part" in
    wasm) echo "== build: WebAssembly module"; bash scripts/build-wasm.sh ;;
    wasm-mt) echo "== build: WebAssembly pthread module"; bash scripts/build-wasm-mt.sh ;;
    ts)
      echo "== build: TypeScript library and CLI (dist/lib, declarations in dist/types)"
      npx vite build --config scripts/vite.lib.config.ts
      rm -rf dist/types && npx tsc -p scripts/tsconfig.types.json ;;
    web)
      if has_script build:web; then echo "== build: viewer"; npm run --silent build:web; fi ;;
    native) echo "== build: native core and tests"; bash scripts/build-native.sh ;;
    wasm-tests) echo "== build: gtest suite as WebAssembly"; bash scripts/build-wasm-tests.sh ;;
    *) echo "build.sh: unknown part '$part' (wasm, wasm-mt, ts, web, native, wasm-tests)" >&2; exit 2 ;;
  esac
done
