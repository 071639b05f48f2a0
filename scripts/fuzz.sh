#!/usr/bin/env bash
# Fuzzing and sanitizers (fuzz/README.md).
#   bash scripts/fuzz.sh [SECONDS]  each C++ fuzzer for SECONDS (default 600), one after the
#                                   other, then the TS property fuzzers with many runs
#   bash scripts/fuzz.sh ci         the bounded CI run: 20 s per C++ fuzzer (ZSWEEP_FUZZ_SECONDS)
#   bash scripts/fuzz.sh asan       the native ctest suite built with ASan + UBSan (build/native-asan)
#   bash scripts/fuzz.sh build      only build the fuzzers (build/fuzz, clang++-14)
# ZSWEEP_FUZZ_TARGETS="mesh camera" runs only those C++ fuzzers.
# The fuzzers start from fuzz/corpus/<target> (committed seeds) and keep what they add in
# build/fuzz/corpus/<target>; an input that breaks an invariant or trips a sanitizer is
# written to build/fuzz/artifacts/<target>/ and makes the script exit non-zero. Copy it to
# fuzz/regressions/<target>/ and tests/cpp/test_fuzz_regressions.cpp replays it.
set -uo pipefail
cd "$(dirname "$0")/.."
jobs="${ZSWEEP_JOBS:-2}"
fuzz_dir="${ZSWEEP_FUZZ_BUILD_DIR:-build/fuzz}"
asan_dir="${ZSWEEP_ASAN_BUILD_DIR:-build/native-asan}"
mode="${1:-600}"

build_fuzzers() {
  local cxx="${ZSWEEP_FUZZ_CXX:-clang++-14}"
  command -v "$cxx" >/dev/null || { echo "fuzz: $cxx not found (apt-get install -y clang-14 libclang-rt-14-dev)"; return 1; }
  mkdir -p "$fuzz_dir"
  if [ ! -f "$fuzz_dir/build.ninja" ]; then
    cmake -G Ninja -S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
      -DZSWEEP_FUZZ=ON -DZSWEEP_TESTS=OFF >"$fuzz_dir.configure.log" 2>&1 ||
      { cat "$fuzz_dir.configure.log"; return 1; }
  fi
  ninja -C "$fuzz_dir" -j"$jobs" fuzz_mesh fuzz_tf fuzz_camera
}

# Largest input per target: a mesh of a few hundred cells, a TF of 40 points, one camera.
max_len() { case "$1" in mesh) echo 16384 ;; tf) echo 2048 ;; camera) echo 512 ;; esac; }

run_fuzzer() {
  local t="$1" seconds="$2"
  local corpus="$fuzz_dir/corpus/$t" artifacts="$fuzz_dir/artifacts/$t" log="$fuzz_dir/fuzz_$t.log"
  mkdir -p "$corpus" "$artifacts"
  echo "== fuzz: fuzz_$t for ${seconds}s"
  # Any UBSan report aborts (halt_on_error); ASan leaks count too. ZSWEEP_FUZZ_KNOWN=suppress
  # silences the open bugs listed in fuzz/known-issues.supp, to look for others.
  local supp=""
  if [ "${ZSWEEP_FUZZ_KNOWN:-}" = suppress ]; then supp=":suppressions=$PWD/fuzz/known-issues.supp"; fi
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}" \
    UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1$supp}" \
    "$fuzz_dir/fuzz/cpp/fuzz_$t" "$corpus" "fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$(max_len "$t")" -print_final_stats=1 -artifact_prefix="$artifacts/" \
    >"$log" 2>&1
  local rc=$?
  local execs
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')"
  local cov
  cov="$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*' || true)"
  local secs
  secs="$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 | grep -oE '[0-9]+ second' | grep -oE '[0-9]+')"
  if [ $rc -eq 0 ]; then
    echo "fuzz: fuzz_$t: ${execs:-?} inputs in ${secs:-$seconds}s, ${cov:-no coverage line}"
  else
    echo "fuzz: fuzz_$t: FAILED (exit $rc) after ${execs:-?} inputs, ${cov:-no coverage line}"
  fi
  if [ $rc -ne 0 ]; then
    grep -E 'ERROR: |invariant violated|runtime error|Test unit written|SUMMARY' "$log" | head -20
    echo "fuzz: full log in $log"
  fi
  return $rc
}

case "$mode" in
  build)
    build_fuzzers
    exit $?
    ;;
  asan)
    mkdir -p "$asan_dir"
    if [ ! -f "$asan_dir/build.ninja" ]; then
      # clang when present: its -fsanitize=undefined includes float-cast-overflow, gcc's does not.
      cxx=()
      if command -v "${ZSWEEP_FUZZ_CXX:-clang++-14}" >/dev/null; then cxx=(-DCMAKE_CXX_COMPILER="${ZSWEEP_FUZZ_CXX:-clang++-14}"); fi
      cmake -G Ninja -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZSWEEP_SANITIZE=ON "${cxx[@]}" \
        >"$asan_dir.configure.log" 2>&1 || { cat "$asan_dir.configure.log"; exit 1; }
    fi
    ninja -C "$asan_dir" -j"$jobs" || exit 1
    ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}" \
      UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
      ctest --test-dir "$asan_dir" --output-on-failure -j"$jobs" ${ZSWEEP_ASAN_JUNIT:+--output-junit "$ZSWEEP_ASAN_JUNIT"}
    exit $?
    ;;
  ci) seconds="${ZSWEEP_FUZZ_SECONDS:-20}" ;;
  *[!0-9]*) echo "usage: bash scripts/fuzz.sh [SECONDS | ci | asan | build]"; exit 2 ;;
  *) seconds="$mode" ;;
esac

build_fuzzers || exit 1
failed=()
for t in ${ZSWEEP_FUZZ_TARGETS:-mesh tf camera}; do
  run_fuzzer "$t" "$seconds" || failed+=("fuzz_$t")
done
if [ "$mode" != ci ]; then
  # The TS property fuzzers with many more runs than in the unit tests (ZSWEEP_FUZZ_RUNS).
  echo "== fuzz: TS property fuzzers, ZSWEEP_FUZZ_RUNS=${ZSWEEP_FUZZ_RUNS:=$((seconds * 20))}"
  ZSWEEP_FUZZ_RUNS="$ZSWEEP_FUZZ_RUNS" npx vitest run tests/fuzz || failed+=("ts-fuzz")
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "fuzz: no failures"
