#!/usr/bin/env bash
# Sets up VTK's mapper harness (../shared/tools/vtk-anchor, read-only) in
# .cache/vtk-anchor: a copy, a venv with vtk 9.7.1, numpy, pillow, and Mesa's
# EGL/OSMesa for offscreen rendering; then generates the 200K and 1M tet
# spheres of its README into .cache/meshes. Idempotent: does only what is missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
src="${ZSWEEP_VTK_ANCHOR_SRC:-$root/../shared/tools/vtk-anchor}"
dst="$root/.cache/vtk-anchor"
meshes="$root/.cache/meshes"
[ -f "$src/render.py" ] || { echo "setup-vtk: no vtk-anchor at $src" >&2; exit 1; }

# The harness files are copied (and refreshed when they change); .venv and out/ stay.
mkdir -p "$dst"
for f in render.py make_mesh.py render_common.py run_bench.sh summarize.py README.md; do
  cmp -s "$src/$f" "$dst/$f" 2>/dev/null || install -m 0755 "$src/$f" "$dst/$f"
done
mkdir -p "$dst/examples"
cp -u "$src"/examples/*.json "$dst/examples/"

need_apt=()
for p in libgl1-mesa-dri libglx-mesa0 libosmesa6 libegl1 libegl-mesa0; do
  dpkg -s "$p" >/dev/null 2>&1 || need_apt+=("$p")
done
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "setup-vtk: apt-get install ${need_apt[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}"
fi

py="$dst/.venv/bin/python"
if ! "$py" -c 'import vtk, numpy, PIL; assert vtk.vtkVersion.GetVTKVersion() == "9.7.1"' 2>/dev/null; then
  echo "setup-vtk: venv + pip install vtk==9.7.1 numpy pillow"
  python3 -m venv "$dst/.venv"
  "$dst/.venv/bin/pip" install -q vtk==9.7.1 numpy pillow
fi

# Deterministic meshes (make_mesh.py has a fixed default seed); regenerated when missing.
mkdir -p "$meshes"
gen() { # cells name
  [ -s "$meshes/$2.vtk" ] && return 0
  echo "setup-vtk: make_mesh.py --kind tet --shape sphere --cells $1 -> .cache/meshes/$2.vtk"
  "$py" "$dst/make_mesh.py" --kind tet --shape sphere --cells "$1" --out "$meshes/$2.tmp.vtk" \
    --info-json "$meshes/$2.json" >"$meshes/$2.log" 2>&1 || { cat "$meshes/$2.log"; exit 1; }
  mv "$meshes/$2.tmp.vtk" "$meshes/$2.vtk"
}
gen 200e3 tet200k_sphere
gen 1e6 tet1m_sphere
echo "setup-vtk: ready ($("$py" -c 'import vtk; print("vtk", vtk.vtkVersion.GetVTKVersion())'), meshes in .cache/meshes)"
