#!/usr/bin/env bash
# Runs libFuzzer targets for a fixed time (docs/fuzzing.md):
#   bash .ci/fuzz.sh TARGET SECONDS     one target (mesh, urdf, profile, scene, suite, grasps, trials, results, contacts)
#   bash .ci/fuzz.sh all SECONDS        every target, SECONDS each, GRASPCHECK_FUZZ_JOBS (default: nproc) at once
#   bash .ci/fuzz.sh urdf,scene SECONDS  the listed targets
# Builds the fuzzers (clang, ASan + UBSan + libFuzzer) into build-asan/ if needed, seeds each from
# tests/fuzz/seeds/TARGET and the repository's own assets and baseline (written into a temporary
# corpus folder), and prints executions per second. A finding (crash, sanitizer report, escaping
# exception, timeout, out of memory) is kept in build-asan/fuzz-findings/TARGET/ and makes the
# script fail; reproduce it with build-asan/fuzz/TARGET_fuzzer FILE, and after the fix commit it
# to tests/fuzz/regressions/TARGET/ (replayed by CTest in every build).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
targets=(mesh urdf profile scene suite grasps trials results contacts)
if [ $# -ne 2 ] || ! [[ "$2" =~ ^[0-9]+$ ]]; then
  echo "usage: bash .ci/fuzz.sh TARGET|all SECONDS   (targets: ${targets[*]})" >&2
  exit 2
fi
want=$1 seconds=$2
if [ "$want" = all ]; then run=("${targets[@]}"); else IFS=, read -r -a run <<< "$want"; fi
for t in "${run[@]}"; do
  [[ " ${targets[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (targets: ${targets[*]})" >&2; exit 2; }
done
build=${GRASPCHECK_SANITIZE_BUILD:-build-asan}
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRASPCHECK_FUZZ=ON > "$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
fi
if [ "${GRASPCHECK_FUZZ_NO_BUILD:-0}" != 1 ]; then
  built=(); for t in "${run[@]}"; do built+=("${t}_fuzzer"); done
  cmake --build "$build" -j "$(nproc)" --target "${built[@]}" > "$build/fuzz-build.log" 2>&1 ||
    { tail -50 "$build/fuzz-build.log"; exit 1; }
fi

scratch=$(mktemp -d "${TMPDIR:-/tmp}/graspcheck-fuzz.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

# seed TARGET NAME PREFIX_BYTE FILE: FILE as a seed, after one selector byte (octal, "" for none).
seed() {
  local dir="$scratch/corpus/$1"
  mkdir -p "$dir"
  { [ -n "$3" ] && printf "\\$3"; cat "$4"; } > "$dir/$2"
}
make_corpus() {
  local t=$1 f
  mkdir -p "$scratch/corpus/$t"
  if [ -d "tests/fuzz/seeds/$t" ]; then cp tests/fuzz/seeds/"$t"/* "$scratch/corpus/$t/"; fi
  if [ -d "tests/fuzz/regressions/$t" ]; then cp tests/fuzz/regressions/"$t"/* "$scratch/corpus/$t/" 2>/dev/null || true; fi
  case $t in
    mesh)  # the small bundled objects (OBJ, selector 0)
      for f in assets/objects/*.obj; do
        if [ "$(stat -c %s "$f")" -le 8192 ]; then seed mesh "$(basename "$f")" 000 "$f"; fi
      done ;;
    urdf)  # selector 0: parallel_jaw's profile, 1: three_contact's
      seed urdf parallel_jaw.urdf 000 assets/grippers/parallel_jaw.urdf
      seed urdf three_contact.urdf 001 assets/grippers/three_contact.urdf ;;
    profile) for f in assets/grippers/*.profile.json; do seed profile "$(basename "$f")" "" "$f"; done ;;
    scene) for f in assets/scenes/*.json; do seed scene "$(basename "$f")" "" "$f"; done ;;
    suite) for f in assets/suites/*.json; do seed suite "$(basename "$f")" "" "$f"; done ;;
    grasps)  # a grasps.json planned now (selector 0: .json)
      tool=build/graspcheck; [ -x "$tool" ] || tool=$build/graspcheck  # the ordinary build's, if there is one
      if [ -x "$tool" ] &&
         "$tool" plan assets/objects/box.obj --candidates 40 --seed 1 --out "$scratch/plan" > /dev/null 2>&1; then
        seed grasps planned.json 000 "$scratch/plan/grasps.json"
      fi ;;
    trials)  # whole records, and a torn last line
      head -n 2 results/baseline/trials.jsonl > "$scratch/corpus/trials/two.jsonl"
      head -n 1 results/baseline/trials.jsonl | head -c 3000 > "$scratch/corpus/trials/torn.jsonl" ;;
    results)  # run.json NUL units/unit.json NUL trials.jsonl NUL timing.json, one unit of the baseline
      local unit=box__parallel_jaw
      { cat results/baseline/run.json; printf '\0'; cat "results/baseline/units/$unit.json"; printf '\0'
        # awk, not grep | head: head's early exit would be a SIGPIPE failure under pipefail
        awk '/"object":"box"/ && /"gripper":"parallel_jaw"/ && n < 2 { print; n++ }' results/baseline/trials.jsonl; printf '\0'
        cat results/baseline/timing.json; } > "$scratch/corpus/results/$unit" ;;
  esac
}

fuzz_one() {
  local t=$1 findings="$root/$build/fuzz-findings/$t" log="$scratch/$t.log" status=0
  mkdir -p "$findings"
  local kept_before; kept_before=$(ls -A "$findings" | wc -l)
  make_corpus "$t"
  local extra=()
  [ "$t" = contacts ] && extra=(-close_fd_mask=1)  # the quality command prints its JSON result
  (cd "$scratch" && "$root/$build/fuzz/${t}_fuzzer" "corpus/$t" "${extra[@]}" -max_total_time="$seconds" -timeout=25 -seed="$fuzz_seed" \
     -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$findings/" > "$log" 2>&1) || status=$?
  local execs secs
  # The last figures: a child process (the mesh reader's) may have printed its own before.
  execs=$(awk '/stat::number_of_executed_units/ {n = $2} END {print n}' "$log")
  secs=$(awk '/Done [0-9]+ runs in/ {s = $(NF-1)} END {print s}' "$log")
  # A finding kept by any process of the run counts, whatever the fuzzer's exit status.
  if [ $status -eq 0 ] && [ "$(ls -A "$findings" | wc -l)" -gt "$kept_before" ]; then status=1; fi
  [ -n "$secs" ] || secs=$seconds
  if [ $status -eq 0 ]; then
    echo "fuzz $t: ${execs:-0} executions in ${secs} s ($(( ${execs:-0} / (secs > 0 ? secs : 1) )) exec/s), no finding"
  else
    echo "fuzz $t: FINDING after ${execs:-?} executions (exit $status); input kept in $build/fuzz-findings/$t/"
    grep -E "ERROR|finding|SUMMARY|runtime error|==[0-9]+==" "$log" | head -20 || true
    tail -40 "$log"
    return 1
  fi
}

# Leaks inside third-party parsers (assimp, urdfdom) on malformed input are suppressed by
# library; any other leak is a finding (tests/fuzz/lsan.supp).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0}
# A fixed seed by default, so a CI run repeats the same mutations and a finding reproduces;
# GRASPCHECK_FUZZ_SEED=0 lets libFuzzer pick one (to explore further by hand).
fuzz_seed=${GRASPCHECK_FUZZ_SEED:-1}
jobs=${GRASPCHECK_FUZZ_JOBS:-$(nproc)}
failed=0
for t in "${run[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || failed=1; done
  fuzz_one "$t" &
done
while [ "$(jobs -rp | wc -l)" -gt 0 ]; do wait -n || failed=1; done
exit $failed
