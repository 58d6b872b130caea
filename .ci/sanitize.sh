#!/usr/bin/env bash
# The AddressSanitizer + UndefinedBehaviorSanitizer test run (docs/fuzzing.md): configures
# build-asan/ with clang (GRASPCHECK_FUZZ=ON, which implies GRASPCHECK_SANITIZE=ON, so the same
# build also holds the fuzzers), builds the loader and parser tests, the graspcheck tool they
# call and the fuzzers, and runs that CTest suite. Any ASan or UBSan report fails it.
# Idempotent and incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${GRASPCHECK_SANITIZE_BUILD:-build-asan}
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRASPCHECK_FUZZ=ON > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)"
# Halt on the first report; leaks are reported too (LeakSanitizer is part of ASan).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(pwd)/tests/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
ctest --output-on-failure -j "$(nproc)" --timeout 1200
