#!/usr/bin/env bash
# The whole test suite: setup, build, native ctest, the gtest suite as WASM under
# Node, type check, vitest (unit, then
# the WASM-under-Node and CLI tests), Playwright. Every test step runs even when an
# earlier one fails; the exit status is non-zero if any failed. The last line
# totals the tests of all runners.
set -uo pipefail
cd "$(dirname "$0")/.."
results=build/test-results
rm -rf "$results" && mkdir -p "$results"

bash scripts/setup.sh || exit 1
bash scripts/build.sh || { echo "test: build failed"; exit 1; }

failed_steps=()
step() {
  local name="$1"; shift
  echo
  echo "== test: $name"
  if ! "$@"; then failed_steps+=("$name"); fi
}

step "native ctest" ctest --test-dir build/native --output-on-failure -j2 --output-junit "$PWD/$results/ctest.xml"
# The same suite built with clang, ASan + UBSan (build/native-asan), and each C++ fuzzer for
# 20 s from its seeds (fuzz/README.md).
step "native ctest under ASan + UBSan" env ZSWEEP_ASAN_JUNIT="$PWD/$results/ctest-asan.xml" bash scripts/fuzz.sh asan
step "C++ fuzzers (bounded)" bash scripts/fuzz.sh ci
# The threaded cases of the suite built with ThreadSanitizer (build/native-tsan).
step "native ctest under ThreadSanitizer" env ZSWEEP_TSAN_JUNIT="$PWD/$results/ctest-tsan.xml" bash scripts/tsan.sh
# clang-format of cpp/ and tests/cpp/ (.clang-format); the core's -Werror warning set is part of the build.
step "C++ format" bash scripts/lint-cpp.sh
# The same gtest suite compiled to WebAssembly (single-threaded), under Node.
step "gtest as WASM under Node" node build/wasm-tests/cpp/bindings/zsweep_tests_wasm.cjs \
  --gtest_output="json:$PWD/$results/gtest-wasm.json"
step "type check" npm run typecheck
# eslint (typescript-eslint) and prettier --check (eslint.config.js, .prettierrc).
step "lint" npm run lint
step "vitest unit" npx vitest run --exclude 'tests/wasm/**' --exclude 'tests/cli/**' \
  --reporter=default --reporter=json --outputFile.json="$results/vitest-unit.json"
step "vitest WASM under Node + CLI" npx vitest run tests/wasm tests/cli \
  --reporter=default --reporter=json --outputFile.json="$results/vitest-wasm.json"
if [ -f playwright.config.ts ] || [ -f playwright.config.js ]; then
  step "playwright" env PLAYWRIGHT_JSON_OUTPUT_NAME="$results/playwright.json" \
    npx playwright test --reporter=list,json
else
  echo
  echo "== test: playwright skipped: no playwright.config.ts in the repository yet"
fi

echo
node scripts/test-summary.mjs "$results"
if [ ${#failed_steps[@]} -gt 0 ]; then
  echo "test: FAILED steps: ${failed_steps[*]}"
  exit 1
fi
echo "test: all steps passed"
