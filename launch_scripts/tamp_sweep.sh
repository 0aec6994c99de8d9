#!/usr/bin/env bash
# Hook Reach TAMP through the planning graph, instance by instance (scene seed = instance): the TAMP decision
# (stapctl solve --problem hook_reach_tamp: every candidate skeleton planned, the best executed) and, on the same
# scene, the hook skeleton given (paired). Prints one CSV row per instance and a summary.
#
#   launch_scripts/tamp_sweep.sh [--instances N] [--method M]       (defaults 100, policy_cem)
#
# Columns: seed, in_reach (the box in the workspace: one candidate), chosen (1 = pick directly, 2 = the hook
# skeleton), tamp_success, given_success (the hook skeleton given; empty when the box is in reach), the
# planning time of all candidates.
set -euo pipefail
. "$(dirname "$0")/common.sh"
instances=100
method=policy_cem
while [ $# -gt 0 ]; do
  case "$1" in
    --instances) instances="$2"; shift 2 ;;
    --method) method="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (--instances N, --method M)" ;;
  esac
done
stap_source_workspace
. "$(dirname "$0")/planning_graph.sh"
export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-0}"
work="$(mktemp -d)"
trap 'planning_graph_kill; rm -rf "$work"' EXIT
planning_graph_start "$work"
hook='[{skill: pick, arguments: [hook, table]}, {skill: pull, arguments: [red_box, hook]},
       {skill: place, arguments: [hook, table]}, {skill: pick, arguments: [red_box, table]}]'
echo "seed,in_reach,chosen,tamp_success,given_success,candidate_planning_s"
for seed in $(seq 0 $((instances - 1))); do
  stapctl solve --problem hook_reach_tamp --seed "$seed" --method "$method" >"$work/tamp.txt" || { cat "$work/tamp.txt" >&2; continue; }
  n=$(grep -c '^[* ] candidate [0-9]*:' "$work/tamp.txt")
  chosen=$(sed -n 's/^chosen: candidate \([0-9]*\)$/\1/p' "$work/tamp.txt")
  ok=$(grep -q '^task success: yes' "$work/tamp.txt" && echo 1 || echo 0)
  t=$(awk '/^[* ] candidate [0-9]+:/ {for (i = 1; i <= NF; i++) if ($i == "in") s += $(i + 1)} END {printf "%.2f", s}' "$work/tamp.txt")
  given=""
  if [ "$n" -eq 2 ]; then
    stapctl --timeout 300 call executive/solve_v2 "{problem: hook_reach_tamp, seed: $seed, method: $method, skeleton: $hook}" \
      >"$work/given.yaml" || true
    given=$(grep -q '^success: true' "$work/given.yaml" && echo 1 || echo 0)
  fi
  echo "$seed,$((n == 1)),$chosen,$ok,$given,$t"
done | tee "$work/rows.csv"
awk -F, '{
  if ($2 == 1) { r++; rs += $4 } else { o++; direct += ($3 == 1); ts += $4; gs += $5 }
} END {
  printf "in reach: %d instances, TAMP success %d\n", r, rs
  printf "out of reach: %d instances, direct pick chosen %d (%.0f %%), TAMP success %d, hook skeleton given %d\n", o, direct, o ? 100 * direct / o : 0, ts, gs
}' "$work/rows.csv"
planning_graph_stop >/dev/null
