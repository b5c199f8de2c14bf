#!/bin/bash
# The merge of an EHSS Lab study: OUTDIR/shard-0.json .. shard-<N-1>.json -> OUTDIR/study.json
# (the `ehss-cli merge --json` document, points and Pareto summary of the whole study) and
# OUTDIR/study.csv, each written whole. Fails (exit 1) naming the missing shard files.
# submit-study.sh submits it after the array job (--dependency=afterok); by hand:
#   sbatch --dependency=afterok:<array job id> ehss-merge.sbatch CLI OUTDIR N
# or, outside Slurm: bash ehss-merge.sbatch CLI OUTDIR N
#SBATCH --job-name=ehss-merge
set -euo pipefail

if [ $# -ne 3 ]; then
  echo "ehss-merge.sbatch: usage: sbatch ehss-merge.sbatch CLI OUTDIR N" >&2
  exit 2
fi
cli=$1 outdir=$2 tasks=$3
if ! command -v "$cli" >/dev/null; then
  echo "ehss-merge.sbatch: ehss-cli '$cli' not found on $(hostname -s) (submit-study.sh --cli PATH)" >&2
  exit 2
fi

files=()
missing=()
for ((i = 0; i < tasks; i++)); do
  f="$outdir/shard-$i.json"
  if [ -f "$f" ]; then files+=("$f"); else missing+=("$f"); fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "ehss-merge.sbatch: ${#missing[@]} of $tasks shard files missing: ${missing[*]}" >&2
  echo "ehss-merge.sbatch: re-run those shards: submit-study.sh --resubmit --outdir $outdir" >&2
  exit 1
fi

tmp="$outdir/.study.json.${SLURM_JOB_ID:-$$}.tmp"
trap 'rm -f "$tmp"' EXIT
"$cli" merge "${files[@]}" --json --csv "$outdir/study.csv" > "$tmp"
mv -f "$tmp" "$outdir/study.json"
echo "ehss-merge.sbatch: $tasks shards merged into $outdir/study.json"
