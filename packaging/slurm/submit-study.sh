#!/bin/bash
# Submits an EHSS Lab study to Slurm: an array job of N tasks, each running one shard of
# `ehss-cli sweep` (ehss-sweep.sbatch, --shard slurm/N), and a merge job (ehss-merge.sbatch)
# that runs once every task succeeded (--dependency=afterok; cancelled if one fails). With
# --resubmit it finds the shard files a study is missing and re-submits only those array
# indices, plus a new merge job after them.
#
#   submit-study.sh --outdir DIR [--tasks N] [--cli PATH] [--sbatch-opt OPT]... EXPERIMENT SWEEP-ARGS...
#   submit-study.sh --resubmit --outdir DIR [--sbatch-opt OPT]...
#
# DIR (created; on a file system the compute nodes share) receives shard-<i>.json (i = 0..N-1),
# study.json and study.csv (the merged study), logs/ (one file per job and task) and the
# study's definition (study.args, study.sbatch-opts: what --resubmit reuses) and job ids
# (study.jobs). On stdout: sweep_job=<id> and merge_job=<id> (--resubmit: of the new jobs).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
prog=submit-study.sh

usage() {
  cat <<USAGE
usage: $prog --outdir DIR [--tasks N] [--cli PATH] [--sbatch-opt OPT]... EXPERIMENT SWEEP-ARGS...
       $prog --resubmit --outdir DIR [--sbatch-opt OPT]...
  --outdir DIR       the study's directory (shards, study.json, logs), shared with the compute nodes
  --tasks N          array tasks = shards of the study, 1..10000 (default 4)
  --cli PATH         ehss-cli on the compute nodes (default: ehss-cli on PATH here)
  --sbatch-opt OPT   an sbatch option for both jobs, e.g. --sbatch-opt=--partition=long,
                     --sbatch-opt=--cpus-per-task=8 (the sweep then runs 8 points at a time)
  --resubmit         re-submit the array indices whose shard file is missing, and the merge
  SWEEP-ARGS         those of ehss-cli sweep (--param, --samples, --seed, --set, --profile, ...)
                     without --shard, --json, --out, --csv (the scripts set them)
USAGE
}
die() {  # exit code 2: bad usage
  echo "$prog: $*" >&2
  exit 2
}

outdir="" tasks=4 cli="ehss-cli" resubmit=0 given=()
sbatch_opts=()
while [ $# -gt 0 ]; do
  case $1 in
    --outdir) [ $# -ge 2 ] || die "--outdir needs a directory"; outdir=$2; shift 2 ;;
    --outdir=*) outdir=${1#*=}; shift ;;
    --tasks) [ $# -ge 2 ] || die "--tasks needs a number"; tasks=$2; given+=(--tasks); shift 2 ;;
    --tasks=*) tasks=${1#*=}; given+=(--tasks); shift ;;
    --cli) [ $# -ge 2 ] || die "--cli needs a path"; cli=$2; given+=(--cli); shift 2 ;;
    --cli=*) cli=${1#*=}; given+=(--cli); shift ;;
    --sbatch-opt) [ $# -ge 2 ] || die "--sbatch-opt needs an sbatch option"; sbatch_opts+=("$2"); shift 2 ;;
    --sbatch-opt=*) sbatch_opts+=("${1#*=}"); shift ;;
    --resubmit) resubmit=1; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see $prog --help)" ;;
    *) break ;;
  esac
done
[ -n "$outdir" ] || die "--outdir DIR is required (see $prog --help)"
command -v sbatch >/dev/null || die "sbatch not found on PATH (Debian package slurm-client)"

# Job ids from sbatch --parsable: "<id>" or "<id>;<cluster>".
submit() {
  local out
  out=$(sbatch --parsable "$@") || die "sbatch failed: sbatch $*"
  echo "${out%%;*}"
}

# Submits the array job for the indices $1 (e.g. 0-3 or 2,5) and the merge after it.
submit_jobs() {
  local array=$1 sweep_job merge_job
  mkdir -p "$outdir/logs"
  sweep_job=$(submit --job-name=ehss-sweep --array="$array" --output="$outdir/logs/sweep-%A_%a.out" \
    "${saved_opts[@]}" "${sbatch_opts[@]}" \
    "$here/ehss-sweep.sbatch" "$cli" "$outdir" "$tasks" "$experiment" "${sweep_args[@]}")
  merge_job=$(submit --job-name=ehss-merge --dependency="afterok:$sweep_job" --kill-on-invalid-dep=yes \
    --output="$outdir/logs/merge-%j.out" "${saved_opts[@]}" "${sbatch_opts[@]}" \
    "$here/ehss-merge.sbatch" "$cli" "$outdir" "$tasks")
  printf 'sweep %s %s\nmerge %s\n' "$sweep_job" "$array" "$merge_job" >> "$outdir/study.jobs"
  echo "$prog: array job $sweep_job (indices $array of 0-$((tasks - 1))), merge job $merge_job after it;" \
    "the study: $outdir/study.json" >&2
  echo "sweep_job=$sweep_job"
  echo "merge_job=$merge_job"
}

saved_opts=()
if [ "$resubmit" -eq 0 ]; then
  [ $# -ge 1 ] || die "EXPERIMENT is required (see $prog --help)"
  experiment=$1
  shift
  sweep_args=("$@")
  for a in "${sweep_args[@]}"; do
    case $a in
      --shard | --shard=* | --json | --out | --out=* | --csv | --csv=*)
        die "sweep option '$a' is set by the scripts (shards and outputs go to --outdir)" ;;
    esac
  done
  if ! [[ $tasks =~ ^[0-9]+$ ]] || [ "$tasks" -lt 1 ] || [ "$tasks" -gt 10000 ]; then
    die "--tasks '$tasks' is not a whole number in [1, 10000]"
  fi
  resolved=$(command -v "$cli") || die "--cli '$cli': ehss-cli not found (give its path)"
  cli=$(readlink -f "$resolved")
  mkdir -p "$outdir"
  outdir=$(cd "$outdir" && pwd)
  [ ! -e "$outdir/study.args" ] ||
    die "--outdir '$outdir' already holds a study (study.args): use --resubmit, or a new directory"
  printf '%s\0' "$cli" "$tasks" "$experiment" "${sweep_args[@]}" > "$outdir/study.args"
  : > "$outdir/study.sbatch-opts"
  [ ${#sbatch_opts[@]} -eq 0 ] || printf '%s\0' "${sbatch_opts[@]}" > "$outdir/study.sbatch-opts"
  sbatch_opts=()
  mapfile -d '' saved_opts < "$outdir/study.sbatch-opts"
  submit_jobs "0-$((tasks - 1))"
  exit 0
fi

# --resubmit: the study's definition as first submitted.
[ $# -eq 0 ] || die "--resubmit takes the study from --outdir; unexpected argument '$1'"
[ ${#given[@]} -eq 0 ] || die "--resubmit takes the study from --outdir; ${given[0]} is not allowed with it"
[ -d "$outdir" ] || die "--outdir '$outdir' does not exist"
outdir=$(cd "$outdir" && pwd)
[ -f "$outdir/study.args" ] || die "--outdir '$outdir' holds no study (no study.args; submit one first)"
mapfile -d '' args < "$outdir/study.args"
[ ${#args[@]} -ge 3 ] || die "$outdir/study.args is damaged (${#args[@]} fields, expected at least 3)"
cli=${args[0]} tasks=${args[1]} experiment=${args[2]}
[[ $tasks =~ ^[0-9]+$ ]] || die "$outdir/study.args is damaged (task count '$tasks')"
sweep_args=("${args[@]:3}")
if [ -f "$outdir/study.sbatch-opts" ]; then mapfile -d '' saved_opts < "$outdir/study.sbatch-opts"; fi

# Refuse while a job of the study is still queued or running: its shards would be run twice.
if [ -f "$outdir/study.jobs" ]; then
  ids=$(awk '{print $2}' "$outdir/study.jobs" | paste -sd, -)
  active=$(squeue -h -j "$ids" -t PENDING,RUNNING,CONFIGURING,COMPLETING,SUSPENDED,REQUEUED -o '%i %T' 2>/dev/null || true)
  [ -z "$active" ] || die "jobs of this study are still queued or running (wait, or scancel them):
$active"
fi

missing=()
for ((i = 0; i < tasks; i++)); do
  [ -f "$outdir/shard-$i.json" ] || missing+=("$i")
done
if [ ${#missing[@]} -eq 0 ]; then
  if [ -f "$outdir/study.json" ]; then
    echo "$prog: all $tasks shard files and study.json are present: nothing to re-submit" >&2
    exit 0
  fi
  mkdir -p "$outdir/logs"
  merge_job=$(submit --job-name=ehss-merge --output="$outdir/logs/merge-%j.out" "${saved_opts[@]}" \
    "${sbatch_opts[@]}" "$here/ehss-merge.sbatch" "$cli" "$outdir" "$tasks")
  printf 'merge %s\n' "$merge_job" >> "$outdir/study.jobs"
  echo "$prog: all $tasks shard files present; merge job $merge_job" >&2
  echo "merge_job=$merge_job"
  exit 0
fi
echo "$prog: ${#missing[@]} of $tasks shard files missing (array indices $(IFS=,; echo "${missing[*]}"))" >&2
submit_jobs "$(IFS=,; echo "${missing[*]}")"
