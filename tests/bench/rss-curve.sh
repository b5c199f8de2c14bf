#!/usr/bin/env bash
# Resident memory of a command over its run: starts it, prints its VmRSS and VmHWM (MB) every
# PERIOD seconds of wall time, and at its end its peak, wall time and exit code. For long
# runs of ehss-cli (run time is not printed by the CLI: a batch run's simulated time grows
# linearly with wall time, so the row at wall w of W in total is at about w / W of the run).
#   bash tests/bench/rss-curve.sh PERIOD_S COMMAND [ARGS...]
# e.g. bash tests/bench/rss-curve.sh 10 build/ci/app/cli/ehss-cli run /tmp/harmonic-8h.json --json
set -euo pipefail
period=${1:-}
if ! [[ "$period" =~ ^[0-9]+$ ]] || ((period < 1 || period > 3600)); then
    echo "rss-curve: PERIOD_S = '$period' s; allowed 1..3600 s" >&2; exit 2
fi
shift
(($# > 0)) || { echo "usage: rss-curve.sh PERIOD_S COMMAND [ARGS...]" >&2; exit 2; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
start=$(date +%s.%N)
"$@" >"$out" &
pid=$!
hwm=0
printf '%10s %10s %10s\n' wall_s VmRSS_MB VmHWM_MB
while kill -0 "$pid" 2>/dev/null; do
    if status=$(cat "/proc/$pid/status" 2>/dev/null); then
        rss=$(awk '/^VmRSS:/ {print $2}' <<<"$status")
        hwm=$(awk '/^VmHWM:/ {print $2}' <<<"$status")
        [[ -n "$rss" && -n "$hwm" ]] &&
            printf '%10.0f %10.1f %10.1f\n' "$(echo "$(date +%s.%N) - $start" | bc)" "$(echo "$rss / 1024" | bc -l)" \
                "$(echo "$hwm / 1024" | bc -l)"
    fi
    sleep "$period"
done
rc=0
wait "$pid" || rc=$?
printf 'exit %d after %.0f s; last VmHWM seen %.1f MB; output:\n' "$rc" "$(echo "$(date +%s.%N) - $start" | bc)" \
    "$(echo "${hwm:-0} / 1024" | bc -l)"
head -c 2000 "$out"
echo
