#!/usr/bin/env bash
# Builds the given parts (default: all): wasm, ts, web (when package.json has a
# build:web script), native.
set -euo pipefail
cd "$(dirname "$0")/.."
parts=("$@")
if [ ${#parts[@]} -eq 0 ]; then parts=(wasm ts web native); fi
has_script() { node -e 'process.exit(require("./package.json").scripts?.[process.argv[1]] ? 0 : 1)' "$1"; }
for part in "${parts[@]}"; do
  case "$part" in
    wasm) echo "== build: WebAssembly module"; bash scripts/build-wasm.sh ;;
    ts) echo "== build: TypeScript library and CLI (dist/lib)"; npx vite build --config scripts/vite.lib.config.ts ;;
    web)
      if has_script build:web; then echo "== build: viewer"; npm run --silent build:web; fi ;;
    native) echo "== build: native core and tests"; bash scripts/build-native.sh ;;
    *) echo "build.sh: unknown part '$part' (wasm, ts, web, native)" >&2; exit 2 ;;
  esac
done
