#!/usr/bin/env bash
# A study as a Slurm array job: every array task runs one deterministic shard of the study
# (motron-sim study --shard slurm reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT), each into
# its own folder; a last job, started when the whole array has ended (afterany: failed runs are
# recorded, not fatal), merges the shards and writes the report. docs/studies.md.
#
#   scripts/slurm_study.sh STUDY.yaml OUT_DIR [SHARDS] [JOBS_PER_TASK]
#     e.g. scripts/slurm_study.sh scenarios/examples/study_occlusion.yaml /scratch/me/occ 8 4
#
# Submitted from the repository root of a built tree. A shard that was cut short (time limit,
# preemption, node failure) continues where it stopped when resubmitted; give the shard count then
# (a one-task array has SLURM_ARRAY_TASK_COUNT=1), e.g. task 3 of 8 shards with 4 workers:
#   sbatch --array=3 --cpus-per-task=4 scripts/slurm_study.sh --task STUDY.yaml OUT_DIR 4 8
# Extra sbatch options (partition, account, time limit) go into SBATCH_OPTS. The program is
# MOTRON_SIM (default ./build/motron-sim); the submission passes it to the jobs as an absolute
# path. To try it without a cluster: bash scripts/slurm_local.sh start (a one-node cluster here).
set -euo pipefail
MOTRON_SIM="${MOTRON_SIM:-./build/motron-sim}"

if [ "${1:-}" = "--task" ]; then
  # Inside one array task.
  STUDY="$2"; OUT="$3"; JOBS="${4:-${SLURM_CPUS_PER_TASK:-1}}"
  TASK="${SLURM_ARRAY_TASK_ID:?not inside a Slurm array job}"
  SHARD=slurm  # shard SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1 of SLURM_ARRAY_TASK_COUNT
  if [ -n "${5:-}" ]; then SHARD="$((TASK + 1))/$5"; fi
  exec "$MOTRON_SIM" study "$STUDY" --out "$OUT/shard-$TASK" --shard "$SHARD" --jobs "$JOBS"
fi
if [ "${1:-}" = "--merge" ]; then
  OUT="$2"
  exec "$MOTRON_SIM" merge "$OUT"/shard-* --out "$OUT/merged" --report
fi

STUDY="${1:?usage: scripts/slurm_study.sh STUDY.yaml OUT_DIR [SHARDS] [JOBS_PER_TASK]}"
OUT="${2:?usage: scripts/slurm_study.sh STUDY.yaml OUT_DIR [SHARDS] [JOBS_PER_TASK]}"
SHARDS="${3:-4}"
JOBS="${4:-2}"
case "$SHARDS$JOBS" in *[!0-9]*|"") echo "slurm_study: SHARDS ($SHARDS) and JOBS_PER_TASK ($JOBS) must be positive integers" >&2; exit 2 ;; esac
[ "$SHARDS" -ge 1 ] && [ "$JOBS" -ge 1 ] || { echo "slurm_study: SHARDS and JOBS_PER_TASK must be at least 1" >&2; exit 2; }
[ -x "$MOTRON_SIM" ] || { echo "slurm_study: $MOTRON_SIM is not an executable (run from the root of a built tree, or set MOTRON_SIM)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "slurm_study: sbatch not found (no Slurm here; bash scripts/slurm_local.sh start makes a one-node cluster)" >&2; exit 2; }
# The jobs inherit the environment (sbatch --export=ALL): give them the program's absolute path.
MOTRON_SIM="$(cd "$(dirname "$MOTRON_SIM")" && pwd)/$(basename "$MOTRON_SIM")"
export MOTRON_SIM
mkdir -p "$OUT/logs"
# Refuse a bad study before queueing anything.
"$MOTRON_SIM" study "$STUDY" --list > "$OUT/logs/runs.txt"
echo "slurm_study: $(head -1 "$OUT/logs/runs.txt"), $SHARDS shards of $JOBS workers"

ARRAY=$(sbatch --parsable ${SBATCH_OPTS:-} --job-name=motron-study --array=0-$((SHARDS - 1)) \
  --cpus-per-task="$JOBS" --output="$OUT/logs/shard-%a.out" \
  "$0" --task "$STUDY" "$OUT" "$JOBS")
MERGE=$(sbatch --parsable ${SBATCH_OPTS:-} --job-name=motron-merge --dependency=afterany:"$ARRAY" \
  --output="$OUT/logs/merge.out" "$0" --merge "$OUT")
echo "slurm_study: array job $ARRAY, merge job $MERGE; result: $OUT/merged/report.html"
echo "slurm_study: to finish a task K that was cut short: sbatch --array=K --cpus-per-task=$JOBS $0 --task $STUDY $OUT $JOBS $SHARDS; then $0 --merge $OUT"
