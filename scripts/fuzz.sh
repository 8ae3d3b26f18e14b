#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ in build-fuzz (clang, AddressSanitizer and
# UndefinedBehaviorSanitizer) and runs each one for a fixed number of inputs, one harness at a
# time. Exits non-zero if any harness crashed, leaked, hit a sanitizer report, threw something
# other than motron::Error, timed out on an input, or was stopped by the time limit before RUNS
# inputs (a pass that ran fewer inputs than asked is not the pass asked for). docs/FUZZING.md
# describes the harnesses.
# Usage: scripts/fuzz.sh [RUNS] [HARNESS...]   (default 2000 inputs each, every harness)
# Environment: FUZZ_MAX_TIME (seconds per harness, a safety net against a harness that slows to a
#              crawl; default RUNS/10 + 240: 440 s for CI's 2,000 inputs, ten times the slowest
#              harness's 43 s measured in docs/FUZZING.md, so a loaded machine does not trip it),
#              FUZZ_TIMEOUT (seconds per input, default 10).
# Needs the packages of scripts/setup.sh; installs clang's fuzzer runtime itself when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS="${1:-2000}"
shift || true
ALL=(bvh h36m clip checkpoint config_yaml scenario_yaml study_yaml)
HARNESSES=("${ALL[@]}")
if [ $# -gt 0 ]; then HARNESSES=("$@"); fi
for h in "${HARNESSES[@]}"; do
  case " ${ALL[*]} " in *" $h "*) ;; *) echo "fuzz: unknown harness '$h' (known: ${ALL[*]})" >&2; exit 2 ;; esac
done
MAX_TIME="${FUZZ_MAX_TIME:-$(( RUNS / 10 + 240 ))}"
TIMEOUT="${FUZZ_TIMEOUT:-10}"
B=build-fuzz

# clang, libFuzzer and the sanitizer runtimes (libclang-rt-*-dev), clang's OpenMP (libomp-dev).
PACKAGES=(clang libclang-rt-dev libomp-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "fuzz: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Only the chosen harnesses, the seed generator and the libraries they link; never two builds at
# once (the shared lock).
flock /tmp/motron-build.lock cmake -S . -B "$B" -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTRON_FUZZ=ON \
  -DMOTRON_BUILD_TESTS=OFF -DMOTRON_BUILD_BENCH=OFF > "$B.configure.log" 2>&1 ||
  { cat "$B.configure.log"; exit 1; }
targets=(fuzz_make_seeds)
for h in "${HARNESSES[@]}"; do targets+=("fuzz_$h"); done
flock /tmp/motron-build.lock cmake --build "$B" -j"$(nproc)" --target "${targets[@]}"

# Seeds: committed text files, the project's example YAML files, binary files written by the
# project's own writers (fuzz/make_seeds.cc). The working corpora grow in $B/corpus.
rm -rf "$B/seeds"
"$B/fuzz/fuzz_make_seeds" "$B/seeds"
mkdir -p "$B/seeds/config_yaml" "$B/seeds/scenario_yaml" "$B/seeds/study_yaml" "$B/artifacts" \
  "$B/logs"
cp configs/*.yaml "$B/seeds/config_yaml/"
cp scenarios/examples/crossing_walk.yaml scenarios/examples/handover_walk.yaml scenarios/examples/*_family.yaml \
  "$B/seeds/scenario_yaml/"
# Every committed study but the full benchmark (4,480 runs: seconds per input under the
# sanitizers, near the per-input timeout; study_demo.yaml has the same shape in 192 runs).
for f in scenarios/examples/study_*.yaml; do
  [ "$(basename "$f")" = study_benchmark_full.yaml ] || cp "$f" "$B/seeds/study_yaml/"
done
cp tests/data/study_tiny.yaml "$B/seeds/study_yaml/"

# Per harness: seed folders, dictionary, longest input.
args_for() {
  case "$1" in
    bvh) echo "fuzz/corpus/bvh -dict=fuzz/dict/bvh.dict -max_len=8192" ;;
    h36m) echo "fuzz/corpus/h36m -dict=fuzz/dict/h36m.dict -max_len=8192" ;;
    clip) echo "$B/seeds/clip -max_len=4096" ;;
    checkpoint) echo "$B/seeds/checkpoint -dict=fuzz/dict/checkpoint.dict -max_len=4096" ;;
    config_yaml) echo "$B/seeds/config_yaml -dict=fuzz/dict/config_yaml.dict -max_len=4096" ;;
    scenario_yaml)
      echo "$B/seeds/scenario_yaml -dict=fuzz/dict/scenario_yaml.dict -max_len=4096" ;;
    study_yaml)
      echo "$B/seeds/study_yaml fuzz/corpus/study_yaml -dict=fuzz/dict/scenario_yaml.dict -max_len=4096" ;;
    *) echo "fuzz: unknown harness '$1' (known: ${ALL[*]})" >&2; return 1 ;;
  esac
}

# assimp's BVH loader leaks its partial node tree when it throws (inside libassimp, .ci/lsan.supp).
export LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=0
summary=()
for h in "${HARNESSES[@]}"; do
  extra="$(args_for "$h")"
  mkdir -p "$B/corpus/$h"
  log="$B/logs/$h.log"
  start=$(date +%s)
  rc=0
  # shellcheck disable=SC2086  # $extra is a word list on purpose
  "$B/fuzz/fuzz_$h" -runs="$RUNS" -max_total_time="$MAX_TIME" -timeout="$TIMEOUT" \
    -rss_limit_mb=2048 -print_final_stats=1 -close_fd_mask=1 \
    -artifact_prefix="$B/artifacts/$h-" "$B/corpus/$h" $extra > "$log" 2>&1 || rc=$?
  secs=$(( $(date +%s) - start ))
  done_runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  corpus=$(find "$B/corpus/$h" -type f | wc -l)
  if [ "$rc" -ne 0 ]; then
    status="FAILED (exit $rc; see $log)"
    failed=1
    grep -m3 -E "ERROR: |SUMMARY: |runtime error|terminate called|Test unit written" "$log" || true
  elif [ -z "$done_runs" ]; then
    status="FAILED (no final statistics in $log)"
    failed=1
  elif [ "$done_runs" -lt "$RUNS" ]; then
    status="FAILED (stopped by the ${MAX_TIME} s time limit after $done_runs of $RUNS inputs)"
    failed=1
  else
    status="ok"
  fi
  summary+=("$(printf '%-14s %9s inputs %6s s  corpus %5s  %s' "$h" "${done_runs:-?}" "$secs" \
    "$corpus" "$status")")
  echo "fuzz: ${summary[-1]}"
done

echo "fuzz: summary ($RUNS inputs requested per harness)"
printf '  %s\n' "${summary[@]}"
exit "$failed"
