#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (built by scripts/sanitize.sh's clang build in build-asan/)
# for SECONDS each (default 60), one after the other, and prints each target's executions and
# crashes. New inputs go to build-asan/fuzz-corpus/<target>/ (the seeds in fuzz/corpus/ are only
# read); a crash is saved in build-asan/fuzz-artifacts/<target>/: keep it as a regression in
# fuzz/regressions/<target>/ once fixed. Exits non-zero when any target crashed.
#   bash scripts/fuzz.sh            # every target, 60 s each
#   bash scripts/fuzz.sh 600 cache  # one target, 10 minutes
#   DRLF_FUZZ_RUNS=10000000 bash scripts/fuzz.sh 1800   # stop each at 10M executions or 30 min
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds=${1:-60}
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(manifest view_file camera_file print_info hci_cfg file_names grid_pattern pfm
           aperture_image cache)
fi
if [[ ! -x build-asan/fuzz/manifest_fuzz ]] || ! grep -q "DRLF_BUILD_FUZZERS:BOOL=ON" build-asan/CMakeCache.txt; then
  echo "fuzz.sh: building the fuzz targets (scripts/sanitize.sh's build, build-asan/)" >&2
  bash scripts/setup.sh clang libfuzzer-14-dev
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS_RELEASE="-O2 -g1 -DNDEBUG" \
    -DDRLF_BUILD_FUZZERS=ON -DDRLF_BUILD_TESTS=ON -DDRLF_BUILD_BENCH=OFF -DDRLF_BUILD_VIEWER=OFF >/dev/null
fi
cmake --build build-asan -j "${DRLF_JOBS:-$(nproc)}" --target $(printf '%s_fuzz ' "${targets[@]}")

export ASAN_OPTIONS="detect_leaks=1:intercept_tls_get_addr=0"  # why: scripts/sanitize.sh
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=0
printf '%-16s %12s %10s %8s\n' target executions exec/s crashes
for t in "${targets[@]}"; do
  corpus=build-asan/fuzz-corpus/$t artifacts=build-asan/fuzz-artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  log=build-asan/fuzz-artifacts/$t.log
  dicts=()
  [[ -f fuzz/dict/$t.dict ]] && dicts=(-dict=fuzz/dict/$t.dict)
  regressions=()
  [[ -d fuzz/regressions/$t ]] && regressions=(fuzz/regressions/$t)
  status=0
  # -timeout is wall-clock per input: a loaded machine (or nice) stretches the slowest inputs
  # (a manifest with views to decode takes ~1 s under ASan), so only a minute counts as a hang.
  build-asan/fuzz/${t}_fuzz "$corpus" fuzz/corpus/$t "${regressions[@]}" "${dicts[@]}" \
    -max_total_time="$seconds" -runs="${DRLF_FUZZ_RUNS:--1}" -timeout=60 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || status=$?
  runs=$(grep -oE '^stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)
  rate=$(grep -oE '^stat::average_exec_per_sec: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)
  # libFuzzer stops at the first crash (or leak, or timeout) and exits non-zero.
  crashes=0
  ((status == 0)) || crashes=1
  printf '%-16s %12s %10s %8s\n' "$t" "$runs" "$rate" "$crashes"
  if ((crashes > 0)); then
    failed=1
    grep -m3 -E 'ERROR|SUMMARY|terminate|uncaught|Test unit written' "$log" | sed 's/^/    /' >&2 || true
    echo "    log: $log" >&2
  fi
done
exit $failed
