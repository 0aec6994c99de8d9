#!/usr/bin/env bash
# The planning evaluation of the shipped skill library (reference §7): the nine tasks, closed loop, cpu preset.
#
#   launch_scripts/eval.sh [-- stap_eval run options...]
#
# Stages (each `stap_eval run` into the same directory, so the report covers them all):
#   1. policy_cem and greedy, 100 instances per task
#   2. policy_shooting, random_cem, random_shooting, ensemble_policy_cem, lcb_policy_cem, 30 instances per task
#   3. oracle on hook_reach_1 and constrained_packing_1, 30 instances
# Resumable: episodes live in $STAP_EVAL_DIR (default out/eval) as CSV rows; re-running the same command after a
# kill runs only the missing ones. Then the report (summary.csv, summary.md, task_success.png,
# subgoal_completion.png) is copied to models/evaluation/ (set STAP_EVAL_PUBLISH=0 to keep it in the run
# directory only). STAP_EVAL_INSTANCES / STAP_EVAL_INSTANCES_OTHERS change the instance counts,
# STAP_EVAL_WORKERS the worker processes (default 2).
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

[ "${1:-}" = "--" ] && shift
out=${STAP_EVAL_DIR:-$STAP_ROOT/out/eval}
workers=${STAP_EVAL_WORKERS:-2}
main_instances=${STAP_EVAL_INSTANCES:-100}
other_instances=${STAP_EVAL_INSTANCES_OTHERS:-30}
command="launch_scripts/eval.sh"
cd "$STAP_ROOT"
start=$(date +%s)
run() { stap_eval run --out "$out" --workers "$workers" --command "$command" "$@" || die "stap_eval failed (re-run to resume)"; }

log "stage 1/3: policy_cem, greedy × 9 tasks × $main_instances instances -> $out"
run --methods policy_cem,greedy --instances "$main_instances" "$@"
log "stage 2/3: the other planners × 9 tasks × $other_instances instances"
run --methods policy_shooting,random_cem,random_shooting,ensemble_policy_cem,lcb_policy_cem --instances "$other_instances" "$@"
log "stage 3/3: oracle on hook_reach_1 and constrained_packing_1 × $other_instances instances"
run --methods oracle --tasks hook_reach_1,constrained_packing_1 --instances "$other_instances" "$@"

stap_eval report "$out" --command "$command"
if [ "${STAP_EVAL_PUBLISH:-1}" = 1 ]; then
  mkdir -p "$STAP_ROOT/models/evaluation"
  cp "$out"/summary.csv "$out"/summary.md "$out"/task_success.png "$out"/subgoal_completion.png \
    "$STAP_ROOT/models/evaluation/"
  log "report copied to models/evaluation/"
fi
log "done in $(( ($(date +%s) - start) / 60 )) min"
