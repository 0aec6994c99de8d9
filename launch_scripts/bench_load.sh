#!/usr/bin/env bash
# Load on the planning graph (issue 18, part 3): starts the graph (launch_scripts/planning_graph.sh), then with
# stap_load
#   N clients x M concurrent executive/solve calls, plan only;      (default 10 x 10)
#   the same with execution on sim_server (closed loop);
#   K skills/rollout calls from C clients;                           (default 1000 from 4)
# and checks for each run: every request got exactly one reply (a result, or UNAVAILABLE because the server's
# queue was full); the server executed exactly the requests it did not refuse (its SERVED count in `stapctl
# list` grew by that much: nothing executed twice); every component still active and, at the end, shut down
# cleanly; the resident memory (VmRSS) of every process after the last rollout within 10 % of after the first 100.
# One plan-only solve warms the graph up first (not counted). Prints a table and writes DIR/results.txt, DIR/<run>.json and DIR/<run>.txt.
#
#   launch_scripts/bench_load.sh [--out DIR] [--clients N] [--concurrent M] [--rollouts K] [--rollout-clients C]
#                                [--no-execute]
#
# DDS traffic stays on loopback (the project's profile); run it in a private network namespace as the tests do:
#   unshare -n bash -c 'ip link set lo up && launch_scripts/bench_load.sh --out bench_results/load'
# Exit status: 0 all checks passed, 1 a check failed, 2 bad usage.
set -euo pipefail
. "$(dirname "$0")/common.sh"

out="$STAP_ROOT/bench_results/load"
clients=10 concurrent=10 rollouts=1000 rollout_clients=4 execute=1
usage() { printf '%s\n' "$1" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --clients) clients="$2"; shift 2 ;;
    --concurrent) concurrent="$2"; shift 2 ;;
    --rollouts) rollouts="$2"; shift 2 ;;
    --rollout-clients) rollout_clients="$2"; shift 2 ;;
    --no-execute) execute=0; shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) usage "bench_load.sh: unknown option '$1' (--out DIR, --clients N, --concurrent M, --rollouts K, --rollout-clients C, --no-execute)" ;;
  esac
done
for n in "$clients" "$concurrent" "$rollouts" "$rollout_clients"; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || usage "bench_load.sh: counts must be positive integers, not '$n'"
done
stap_source_workspace
. "$STAP_ROOT/launch_scripts/planning_graph.sh"
export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-151}"
mkdir -p "$out"
work="$(mktemp -d)"
trap 'planning_graph_kill; wait 2>/dev/null || true; rm -rf "$work"' EXIT
failures=0
check() {  # STATUS MESSAGE: counts a failure unless STATUS is 0
  if [ "$1" -eq 0 ]; then log "ok: $2"; else log "FAILED: $2"; failures=$((failures + 1)); fi
}

# A column of `stapctl list` for component NAME (columns found by the header, so added columns do not matter).
list_column() {  # LISTING NAME COLUMN
  awk -v name="$2" -v column="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == column) c = i; next }
    $1 == name { print $c }' "$1"
}
listing() {  # FILE: a listing after the heartbeats (1 s) have caught up
  sleep 1.5
  stapctl list >"$1"
}

planning_graph_start "$work"
listing "$work/list0.txt"
pids=()
for component in sim skills executive; do
  pid="$(list_column "$work/list0.txt" "$component" PID)"
  [ -n "$pid" ] || { cat "$work/list0.txt"; die "no PID of $component in stapctl list"; }
  pids+=(--pid "$( [ "$component" = executive ] && echo container || echo "$component" )=$pid")
done
log "processes: ${pids[*]}"

# LABEL SERVER ARGS...: stap_load with the PIDs; then SERVER's SERVED count must have grown by exactly the replies
# that were not queue-full refusals (those are answered without executing).
run_load() {
  local label="$1" server="$2"; shift 2
  local before after status=0
  listing "$work/before_$label.txt"
  before="$(list_column "$work/before_$label.txt" "$server" SERVED)"
  stap_load "$@" --label "$label" "${pids[@]}" --json "$out/$label.json" >"$out/$label.txt" 2>&1 || status=$?
  sed 's/^/  /' "$out/$label.txt" | grep -v '^  row:'
  check "$status" "$label: every request got exactly one reply (a result or UNAVAILABLE: queue full)"
  listing "$work/after_$label.txt"
  after="$(list_column "$work/after_$label.txt" "$server" SERVED)"
  local executed
  executed="$(jq '.replies - (.by_status["STATUS_UNAVAILABLE (queue full)"] // 0)' "$out/$label.json" 2>/dev/null || echo -1)"
  status=0
  [ "$((after - before))" -eq "$executed" ] || status=1
  check "$status" "$label: $server executed $((after - before)) requests, the $executed not refused (none twice)"
  local dead
  dead="$(awk 'NR > 1 && $3 != "active"' "$work/after_$label.txt" | wc -l)"
  status=0
  { [ "$(awk 'NR > 1' "$work/after_$label.txt" | wc -l)" -eq 5 ] && [ "$dead" -eq 0 ]; } || status=1
  check "$status" "$label: all 5 components still listed and active"
}

# One solve before the measured ones: the first plan of a fresh graph also pays for warming the planner up.
stapctl solve hook_reach_1 --seed 0 --no-execute >"$work/warm_up.txt" 2>&1 || { cat "$work/warm_up.txt"; die "the warm-up solve failed"; }
log "solve, plan only: $clients clients x $concurrent concurrent"
run_load solve_plan executive solve --clients "$clients" --concurrent "$concurrent"
if [ "$execute" -eq 1 ]; then
  log "solve with execution: $clients clients x $concurrent concurrent"
  run_load solve_execute executive solve --execute --clients "$clients" --concurrent "$concurrent"
fi
log "skills/rollout: $rollouts calls from $rollout_clients clients"
run_load rollout skills rollout --clients "$rollout_clients" --requests "$rollouts" --rss-after 100

# Memory: after the last rollout against after the first 100 rollouts, and against after the first 100 requests
# of the whole run (the plan-only solves) when there were more than 100 solves or rollouts since.
memory_check() {  # WHAT JSON-FIRST INDEX-FIRST JSON-LAST
  local name first last pct status
  while read -r name first last; do
    pct="$(awk -v a="$first" -v b="$last" 'BEGIN { printf "%+.1f", 100 * (b - a) / a }')"
    status=0
    awk -v p="$pct" 'BEGIN { exit !(p <= 10 && p >= -10) }' || status=1
    check "$status" "VmRSS of $name $1: $((first / 1024)) -> $((last / 1024)) MiB ($pct %, within 10 %)"
  done < <(jq -rn --slurpfile a "$2" --slurpfile b "$4" --argjson i "$3" '$a[0].memory[$i].resident_kib as $f |
    $b[0].memory[-1].resident_kib as $l | $f | keys[] | "\(.) \($f[.]) \($l[.])"')
}
[ "$rollouts" -le 100 ] || memory_check "after $rollouts rollouts against after the first 100" \
  "$out/rollout.json" 0 "$out/rollout.json"
total=$((clients * concurrent * (1 + execute) + rollouts))
[ "$((clients * concurrent))" -ne 100 ] || memory_check "after all $total requests against after the first 100 (the plan-only solves)" \
  "$out/solve_plan.json" -1 "$out/rollout.json"

status=0
planning_graph_stop >"$work/stop.txt" || status=$?
{ [ "$status" -eq 0 ] && [ "$(grep -c 'shut down cleanly' "$work/stop.txt")" -eq 3 ]; } || status=1
check "$status" "every process shut down cleanly"

{
  printf '%-14s %8s %8s %8s %8s %6s %9s %9s %9s %9s %10s %10s\n' run requests replies results refused other \
    median_s p99_s res_med_s res_p99_s replies/s results/s
  for label in solve_plan solve_execute rollout; do
    [ -f "$out/$label.txt" ] || continue
    sed -n 's/^row: //p' "$out/$label.txt" | awk '{ printf "%-14s %8d %8d %8d %8d %6d %9.3f %9.3f %9.3f %9.3f %10.2f %10.2f\n",
      $1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12 }'
  done
  grep -h 'VmRSS after' "$out/rollout.txt" | sed 's/^ */rollout /'
} | tee "$out/results.txt"
printf 'command: %s\n' "$0 --out $out --clients $clients --concurrent $concurrent --rollouts $rollouts --rollout-clients $rollout_clients$([ "$execute" -eq 1 ] || echo ' --no-execute')" >>"$out/results.txt"
log "results in $out/ ($failures check(s) failed)"
[ "$failures" -eq 0 ]
