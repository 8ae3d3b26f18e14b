#!/usr/bin/env bash
# scripts/slurm_study.sh on a real Slurm cluster (CTest `slurm_study`, labels slurm and
# no_sanitize; tests/CMakeLists.txt). Usage: test_slurm_study.sh SOURCE_DIR BINARY_DIR
#
# The cluster: SLURM_CONF when set, else the one-node cluster of `bash scripts/slurm_local.sh
# start` (MOTRON_SLURM_DIR, default /tmp/motron-slurm). Without one the test skips (exit 77,
# CTest SKIP_RETURN_CODE); under CI (CI or MOTRON_REQUIRE_DATA set, as .ci/run does) it fails,
# as tests/test_util.h's MOTRON_SKIP_OR_FAIL does for the other prerequisites.
#
# 1. The study tests/data/study_slurm.yaml (6 runs) as 3 array tasks plus the merge job: the
#    merged results.csv is byte-identical (cmp) to the unsharded `motron-sim study`.
# 2. The same, with array task 1 cancelled (scancel JOBID_1) during its second run: the merge
#    after the array reports the missing run; the task resubmitted as the script's header says
#    (sbatch --array=1 ... --task STUDY OUT 1 3) continues the shard, a second merge job gives
#    the same bytes.
# Waiting is polling `scontrol show job` until the job has ended, with a timeout
# (MOTRON_SLURM_TEST_TIMEOUT seconds per wait, default 300).
set -euo pipefail
trap 'echo "FAIL: unexpected error (exit $?) at line $LINENO: $BASH_COMMAND"' ERR

SRC="${1:?usage: test_slurm_study.sh SOURCE_DIR BINARY_DIR}"
BIN="${2:?usage: test_slurm_study.sh SOURCE_DIR BINARY_DIR}"
TIMEOUT="${MOTRON_SLURM_TEST_TIMEOUT:-300}"
T0=$(date +%s)

flag_set() {  # tests/test_util.h env_flag_set
  local v="${!1:-}"
  case "$v" in ""|0|false|FALSE|False|no) return 1 ;; *) return 0 ;; esac
}
missing() {
  if flag_set MOTRON_REQUIRE_DATA || flag_set CI; then
    echo "FAIL: missing prerequisite (required under CI / MOTRON_REQUIRE_DATA=1): $*"
    exit 1
  fi
  echo "SKIP: missing prerequisite: $*"
  exit 77
}
fail() {
  echo "FAIL: $*"
  exit 1
}
say() { echo "[$(( $(date +%s) - T0 )) s] $*"; }

export MOTRON_SIM="${MOTRON_SIM:-$BIN/motron-sim}"
[ -x "$MOTRON_SIM" ] || missing "the built $MOTRON_SIM"
if [ -z "${SLURM_CONF:-}" ]; then
  LOCAL_CONF="${MOTRON_SLURM_DIR:-/tmp/motron-slurm}/slurm.conf"
  [ -f "$LOCAL_CONF" ] ||
    missing "a Slurm cluster: SLURM_CONF is not set and there is no $LOCAL_CONF (start one with: bash scripts/slurm_local.sh start)"
  export SLURM_CONF="$LOCAL_CONF"
fi
for c in sbatch scontrol scancel sinfo; do
  command -v "$c" >/dev/null || missing "the Slurm command $c (Debian: slurm-wlm; bash scripts/slurm_local.sh start installs it)"
done
NODES="$(timeout 20 sinfo -h -o %T 2>&1 || true)"
echo "$NODES" | grep -Eq '^(idle|mixed|allocated|completing)' ||
  missing "a Slurm cluster with a node up at SLURM_CONF=$SLURM_CONF (sinfo: ${NODES:-no answer}; start one with: bash scripts/slurm_local.sh start)"
say "Slurm at SLURM_CONF=$SLURM_CONF, node states: $(echo "$NODES" | tr '\n' ' ')"

W="$BIN/test_scratch/slurm_study"
# Jobs of an earlier run of this test that was killed (CTest's timeout) would write into $W:
# cancel those (the jobs whose output goes under $W), and only those.
active_stale() {
  scontrol -o show job 2>/dev/null | grep -F "StdOut=$W/" |
    grep -E 'JobState=(PENDING|RUNNING|COMPLETING|SUSPENDED|CONFIGURING|REQUEUED)' || true
}
STALE="$(active_stale | grep -o '^JobId=[0-9]*' | cut -d= -f2 | sort -u | tr '\n' ' ' || true)"
if [ -n "${STALE// /}" ]; then
  say "cancelling jobs of an earlier run of this test: $STALE"
  scancel $STALE || true
  for _ in $(seq 100); do
    [ -n "$(active_stale)" ] || break
    sleep 0.2
  done
fi
rm -rf "$W"
mkdir -p "$W"
# The jobs run a private copy: each task and worker executes the program anew, and a rebuild of
# build/motron-sim meanwhile would fail them ("Permission denied" while the linker writes it) or
# mix two versions (docs/studies.md).
cp "$MOTRON_SIM" "$W/motron-sim"
export MOTRON_SIM="$W/motron-sim"
STUDY=tests/data/study_slurm.yaml
cd "$SRC"  # scripts/slurm_study.sh is run from the repository root, as documented

# Every job this test submitted; cancelled if the test ends early.
SUBMITTED=()
OK=0
on_exit() {
  if [ "$OK" != 1 ]; then
    local j
    for j in "${SUBMITTED[@]}"; do scancel "$j" 2>/dev/null || true; done
    for f in "$W"/*/logs/*.out; do
      [ -f "$f" ] && { echo "--- $f (last lines)"; tail -15 "$f"; }
    done
  fi
}
trap on_exit EXIT
trap 'exit 1' INT TERM HUP

# job_states JOB: the JobState of each of the job's records (one per array task), one a line;
# "gone" when Slurm no longer knows the job (ended more than MinJobAge ago).
job_states() {
  local out
  if ! out="$(scontrol -o show job "$1" 2>&1)"; then
    if echo "$out" | grep -qi "invalid job id"; then echo gone; return 0; fi
    echo "scontrol: $out" >&2
    echo unknown
    return 0
  fi
  echo "$out" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2
}
ended() {
  case "$1" in
    COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|PREEMPTED|BOOT_FAIL|DEADLINE|OUT_OF_MEMORY|gone) return 0 ;;
    *) return 1 ;;
  esac
}
# wait_job JOB: until every record of JOB has ended; prints the final states.
wait_job() {
  local deadline=$(( $(date +%s) + TIMEOUT )) states s all
  while :; do
    states="$(job_states "$1")"
    all=1
    for s in $states; do ended "$s" || all=0; done
    if [ $all = 1 ] && [ -n "$states" ]; then echo "$states" | tr '\n' ' '; return 0; fi
    if [ "$(date +%s)" -ge "$deadline" ]; then
      squeue 2>&1 | head -20
      fail "job $1 has not ended after $TIMEOUT s (states: $(echo "$states" | tr '\n' ' '))"
    fi
    sleep 0.2
  done
}
# wait_for DESCRIPTION COMMAND...: until COMMAND succeeds, with the timeout.
wait_for() {
  local what="$1" deadline=$(( $(date +%s) + TIMEOUT ))
  shift
  until "$@"; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "timed out after $TIMEOUT s waiting for $what"
    sleep 0.05
  done
}
# submit_study OUT: scripts/slurm_study.sh with 3 shards of 1 worker; sets ARRAY and MERGE.
submit_study() {
  local out
  out="$(bash scripts/slurm_study.sh "$STUDY" "$1" 3 1)" || fail "scripts/slurm_study.sh failed: $out"
  echo "$out"
  ARRAY="$(echo "$out" | sed -n 's/.*array job \([0-9]*\), merge job \([0-9]*\).*/\1/p')"
  MERGE="$(echo "$out" | sed -n 's/.*array job \([0-9]*\), merge job \([0-9]*\).*/\2/p')"
  [ -n "$ARRAY" ] && [ -n "$MERGE" ] || fail "no job ids in the output of scripts/slurm_study.sh"
  SUBMITTED+=("$ARRAY" "$MERGE")
}

say "reference: the unsharded study"
"$MOTRON_SIM" study "$STUDY" --out "$W/ref" --jobs 2 --no-report > "$W/ref.log" 2>&1 ||
  { cat "$W/ref.log"; fail "the unsharded study failed"; }
[ "$(grep -c '' "$W/ref/results.csv")" -gt 1 ] || fail "the reference results.csv is empty"

say "case 1: 3 array tasks and the merge job"
submit_study "$W/a"
states="$(wait_job "$MERGE")"
say "merge job $MERGE: $states; array job $ARRAY: $(job_states "$ARRAY" | tr '\n' ' ')"
[ "$states" = "COMPLETED " ] || fail "merge job $MERGE ended $states"
for k in 0 1 2; do
  [ -f "$W/a/shard-$k/results.csv" ] || fail "array task $k wrote no $W/a/shard-$k/results.csv"
done
cmp "$W/ref/results.csv" "$W/a/merged/results.csv" ||
  fail "the merged results.csv differs from the unsharded study's"
[ -f "$W/a/merged/report.html" ] || fail "the merge job wrote no report.html"
grep -q "6 runs, 0 missing or failed" "$W/a/logs/merge.out" || fail "merge.out: $(cat "$W/a/logs/merge.out")"
say "case 1: merged results.csv is byte-identical to the unsharded study's"

say "case 2: array task 1 cancelled during its second run, then resubmitted"
submit_study "$W/b"
RUNS="$W/b/shard-1/runs"
# Task 1 (shard 2/3) runs r0001 (zero velocity, ~0.5 s) and then r0004 (Motron, ~2 s): cancel
# once the first has finished and the second has started.
in_second_run() { [ -f "$RUNS/r0001-zero-velocity_2/results.csv" ] && [ -e "$RUNS/r0004-motron_2/log.txt" ]; }
wait_for "array task ${ARRAY}_1 to start its second run" in_second_run
scancel "${ARRAY}_1"
say "scancel ${ARRAY}_1"
states="$(wait_job "$MERGE")"
task_state="$(job_states "${ARRAY}_1" | tr '\n' ' ')"
say "merge job $MERGE: $states; task ${ARRAY}_1: $task_state"
[ "$states" = "COMPLETED " ] || fail "merge job $MERGE ended $states"
case "$task_state" in CANCELLED*|gone*) ;; *) fail "task ${ARRAY}_1 ended $task_state, not CANCELLED" ;; esac
[ ! -f "$RUNS/r0004-motron_2/results.csv" ] ||
  fail "task ${ARRAY}_1 finished r0004 before the scancel took effect: nothing was cut short"
grep -q "6 runs, 1 missing or failed" "$W/b/logs/merge.out" ||
  fail "the merge after the cancelled task should report 1 missing run: $(cat "$W/b/logs/merge.out")"
if cmp -s "$W/ref/results.csv" "$W/b/merged/results.csv"; then
  fail "the merge without task 1's second run already equals the unsharded study"
fi

# The resubmission of docs/studies.md / the script's header: task 1 of 3 shards, 1 worker.
RESUB="$(sbatch --parsable --array=1 --cpus-per-task=1 --output="$W/b/logs/shard-1-resubmitted.out" \
  scripts/slurm_study.sh --task "$STUDY" "$W/b" 1 3)" || fail "sbatch of the resubmission failed"
SUBMITTED+=("$RESUB")
MERGE2="$(sbatch --parsable --dependency=afterany:"$RESUB" --output="$W/b/logs/merge-2.out" \
  scripts/slurm_study.sh --merge "$W/b")" || fail "sbatch of the second merge failed"
SUBMITTED+=("$MERGE2")
say "resubmitted task 1 as job $RESUB, merge again as job $MERGE2"
states="$(wait_job "$MERGE2")"
say "merge job $MERGE2: $states; resubmitted task $RESUB: $(job_states "$RESUB" | tr '\n' ' ')"
[ "$states" = "COMPLETED " ] || fail "merge job $MERGE2 ended $states"
grep -q "1 already finished" "$W/b/logs/shard-1-resubmitted.out" ||
  fail "the resubmitted task did not continue the shard: $(cat "$W/b/logs/shard-1-resubmitted.out")"
cmp "$W/ref/results.csv" "$W/b/merged/results.csv" ||
  fail "after the resubmission the merged results.csv differs from the unsharded study's"
grep -q "6 runs, 0 missing or failed" "$W/b/logs/merge-2.out" || fail "merge-2.out: $(cat "$W/b/logs/merge-2.out")"
say "case 2: after the resubmission the merged results.csv is byte-identical to the unsharded study's"

OK=1
say "PASS"
