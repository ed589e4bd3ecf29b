#!/usr/bin/env bash
# Builds drlf with AddressSanitizer and UndefinedBehaviorSanitizer (clang, in build-asan/) and runs
# the whole C++ test suite under them; exits non-zero on any sanitizer report or failing test. The
# same build links the fuzz/ targets with libFuzzer, for scripts/fuzz.sh. Not in it: the Python
# module (a sanitized extension cannot load into Debian's interpreter) and the viewer drlf-view
# (its window tests need GLFW and Xvfb, whose own leaks would need suppressing; the library code
# it drives is tested here).
#   bash scripts/sanitize.sh            # build + every test
#   bash scripts/sanitize.sh -R Image   # build + the tests matching a ctest regex
# DRLF_JOBS (build) and DRLF_TEST_JOBS (ctest) default to the number of cores and 2.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh clang libfuzzer-14-dev
jobs=${DRLF_JOBS:-$(nproc)}
# -O2: at -O1 clang leaves Eigen's expression templates as calls, and the ray-tracer tests ran 50-150x
# slower than in the Release build (minutes each); -g1 gives reports file:line.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS_RELEASE="-O2 -g1 -DNDEBUG" \
  -DDRLF_BUILD_FUZZERS=ON -DDRLF_BUILD_TESTS=ON -DDRLF_BUILD_BENCH=OFF -DDRLF_BUILD_VIEWER=OFF \
  >/dev/null
cmake --build build-asan -j "$jobs"

# Leaks in the system's libraries (Mesa's llvmpipe, fontconfig under Cairo) are theirs, not ours:
# scripts/lsan.supp lists them by library. Every report in drlf code fails the run.
# intercept_tls_get_addr=0: up to LLVM 16 the runtime's __tls_get_addr interceptor takes a dynamic
# TLS block that malloc happens to place at offset 16 of a page for a pre-2.25 glibc header and
# reads the two words before it; LeakSanitizer's tracer then dies at exit ("Tracer caught signal
# 11", no leak reported). Mesa's dlopen'd driver has such blocks: CI lost a run to it, and about 1
# in 30 `drlf bench --renderer gl-accum` runs on a loaded machine. Upstream: google/sanitizers#1322.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:intercept_tls_get_addr=0"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j "${DRLF_TEST_JOBS:-2}" --timeout 1800 "$@" </dev/null
