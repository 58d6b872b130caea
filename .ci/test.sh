#!/usr/bin/env bash
# README command 2: install what is missing, build, and run the whole test suite with CTest;
# then the loader and parser tests under ASan + UBSan (.ci/sanitize.sh; GRASPCHECK_WITH_SANITIZE=0
# skips them) and every fuzzer (or those in GRASPCHECK_FUZZ_TARGETS) for GRASPCHECK_FUZZ_SECONDS
# (default 60) each (GRASPCHECK_WITH_FUZZ=0 skips them). docs/fuzzing.md, "What CI runs".
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
bash .ci/build.sh
cd build
# The pytest suite runs as the ctest test python_module; a build without it would skip it silently.
ctest -N | grep -q 'python_module' || { echo "graspcheck test: ctest has no python_module test (pytest)"; exit 1; }
ctest --output-on-failure -j "$(nproc)" --timeout 1200
cd ..
if [ "${GRASPCHECK_WITH_SANITIZE:-1}" = 1 ]; then bash .ci/sanitize.sh; fi
fuzz_targets=${GRASPCHECK_FUZZ_TARGETS:-all}
if [ "${GRASPCHECK_WITH_FUZZ:-1}" = 1 ]; then bash .ci/fuzz.sh "$fuzz_targets" "${GRASPCHECK_FUZZ_SECONDS:-60}"; fi
