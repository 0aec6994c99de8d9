#!/usr/bin/env bash
# The demo: launches the planning graph, solves Hook Reach 1 through it, prints the plan with the predicted and
# the actual outcome of every step, writes PNG frames of the executed plan, and shuts the graph down.
#
#   launch_scripts/demo.sh [--seed N] [--out DIR] [--method M] [--preset P]
#
# Graph (loopback DDS profile, STAP_DOMAIN_ID, default 0):
#   sim_server_main --name sim         the ODE cell                               (own process)
#   skill_server_main --name skills    the shipped models of models/, batched     (own process)
#   stap_container planner_server::PlannerServer=planner executive::Executive=executive
#                                      planning through skills/rollout; solve requests (one process, composed)
# then `stapctl solve hook_reach_1 --seed N --render DIR` calls executive/solve. Frames: DIR (default
# out/demo) gets hook_reach_1_seed<N>_00.png (the scene), one PNG per executed step and an overview.
set -euo pipefail
. "$(dirname "$0")/common.sh"

seed=0
out="out/demo"
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) seed="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --method|--preset) extra+=("$1" "$2"); shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (--seed N, --out DIR, --method M, --preset P)" ;;
  esac
done
stap_source_workspace

. "$(dirname "$0")/planning_graph.sh"

export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-0}"
work="$(mktemp -d)"
trap 'planning_graph_kill; rm -rf "$work"' EXIT

started=$SECONDS
log "starting sim_server, skill_server (standalone) and planner_server + executive (in a container) on DDS domain $STAP_DOMAIN_ID"
planning_graph_start "$work"

log "components in the graph (stapctl list):"
stapctl list

log "solving Hook Reach 1, seed $seed (stapctl solve hook_reach_1 --seed $seed --render $out${extra[*]:+ ${extra[*]}}):"
stapctl solve hook_reach_1 --seed "$seed" --render "$out" "${extra[@]}" | tee "$work/solve.txt" ||
  die "the solve request failed"
grep -q "^task success: " "$work/solve.txt" || die "no executed outcome came back"
log "result: $(sed -n 's/^task success: \([a-z]*\).*/task success \1/p' "$work/solve.txt"), frames in $out"

log "shutting the graph down (SIGINT)"
status=0
planning_graph_stop || status=$?
[ "$status" -eq 0 ] || die "a component exited with status $status"
log "demo finished in $((SECONDS - started)) s"
