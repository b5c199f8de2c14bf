#!/bin/bash
# One array task of an EHSS Lab study: shard SLURM_ARRAY_TASK_ID + 1 of N of `ehss-cli sweep`,
# written to OUTDIR/shard-$SLURM_ARRAY_TASK_ID.json whole or not at all (a temporary file renamed
# once the sweep succeeded, so a failed task leaves no shard behind and is found missing).
# submit-study.sh submits it; by hand, for a study of N shards:
#   sbatch --array=0-$((N-1)) ehss-sweep.sbatch CLI OUTDIR N EXPERIMENT SWEEP-ARGS...
#   sbatch --array=2,5 ehss-sweep.sbatch CLI OUTDIR N EXPERIMENT SWEEP-ARGS...   (re-run shards 3 and 6)
# CLI is the path of ehss-cli on the compute nodes; SWEEP-ARGS are those of `ehss-cli sweep`
# (--param, --samples, --seed, --set, --profile, ...) without --shard, --json, --out, --csv.
# Points run in parallel on the task's CPUs (sbatch --cpus-per-task, default 1) unless
# SWEEP-ARGS give --jobs.
#SBATCH --job-name=ehss-sweep
set -euo pipefail

if [ $# -lt 4 ]; then
  echo "ehss-sweep.sbatch: usage: sbatch --array=0-<N-1> ehss-sweep.sbatch CLI OUTDIR N EXPERIMENT SWEEP-ARGS..." >&2
  exit 2
fi
cli=$1 outdir=$2 tasks=$3 experiment=$4
shift 4
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "ehss-sweep.sbatch: SLURM_ARRAY_TASK_ID is not set (submit it as an array job: sbatch --array=0-$((tasks - 1)))" >&2
  exit 2
fi
if ! command -v "$cli" >/dev/null; then
  echo "ehss-sweep.sbatch: ehss-cli '$cli' not found on $(hostname -s) (submit-study.sh --cli PATH)" >&2
  exit 2
fi
if [ ! -d "$outdir" ]; then
  echo "ehss-sweep.sbatch: output directory '$outdir' does not exist on $(hostname -s)" >&2
  exit 2
fi

final="$outdir/shard-$SLURM_ARRAY_TASK_ID.json"
tmp="$outdir/.shard-$SLURM_ARRAY_TASK_ID.json.${SLURM_JOB_ID:-$$}.tmp"
trap 'rm -f "$tmp"' EXIT
echo "ehss-sweep.sbatch: $(hostname -s): array task $SLURM_ARRAY_TASK_ID of job ${SLURM_ARRAY_JOB_ID:-?} -> $final"
"$cli" sweep "$experiment" --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@" --shard "slurm/$tasks" --json > "$tmp"
mv -f "$tmp" "$final"
