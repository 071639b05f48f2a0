#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks for building and testing zsweep.
# Idempotent and fast when everything is present (dpkg-query and an mtime check).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(emscripten node-acorn libglm-dev chromium cmake ninja-build g++ libgtest-dev)
# clang with its sanitizer and libFuzzer runtimes: the fuzzers, the ASan/UBSan test build (scripts/fuzz.sh)
# and the ThreadSanitizer one (scripts/tsan.sh).
packages+=(clang-14 libclang-rt-14-dev)
# clang-format (14): scripts/lint-cpp.sh checks cpp/ and tests/cpp/ against .clang-format.
packages+=(clang-format)
missing=()
for p in "${packages[@]}"; do
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm ci when node_modules is missing or older than the lock file it was installed from.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "setup: npm ci"
  npm ci --no-audit --no-fund
fi
echo "setup: ok"
