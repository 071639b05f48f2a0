#!/usr/bin/env bash
# npm start: set up, build, then serve the viewer with Vite; until the viewer
# exists, render the default dataset to a PNG with the command line instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh wasm wasm-mt ts web
if [ -f vite.config.ts ] || [ -f vite.config.js ]; then
  echo "start: serving the viewer (Ctrl-C stops it)"
  exec npx vite
fi
mesh=public/data/spx.off
tf=public/data/spx.tf.json
camera=public/data/spx.camera.json
[ -f "$tf" ] || tf=scripts/default-scene/spx.tf.json
[ -f "$camera" ] || camera=scripts/default-scene/spx.camera.json
mkdir -p out
node bin/zsweep.js render "$mesh" --tf "$tf" --camera "$camera" --size 512 512 --out out/spx.png
echo "start: rendered $(pwd)/out/spx.png"
