#!/usr/bin/env bash
# A solve that reaches an executive still starting (configured, not yet active) is answered STATUS_UNAVAILABLE
# "component 'executive' is starting", not FAILED_PRECONDITION; that refusal is not cached, so stapctl solve
# --resend-after-restart waits for the executive to be active and its resend (the same header) is planned.
#   test_resend_while_starting.sh ROOT
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
# shellcheck source=../../launch_scripts/common.sh
. "$root/launch_scripts/common.sh"
# shellcheck source=../../launch_scripts/planning_graph.sh
. "$root/launch_scripts/planning_graph.sh"
work="$(mktemp -d)"
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }

cat >"$work/params.yaml" <<YAML
skills:
  parameters: {library_directory: "$root/models"}
planner:
  parameters: {skills: skill_server, skill_service: skills}
executive:
  parameters: {sim_service: sim, planner_service: planner}
YAML
sim_server_main --name sim >"$work/sim.log" 2>&1 &
pids+=($!)
skill_server_main --name skills --params "$work/params.yaml" >"$work/skills.log" 2>&1 &
pids+=($!)
stap_container planner_server::PlannerServer=planner task_planner_server::TaskPlannerServer=task_planner \
  --params "$work/params.yaml" >"$work/container.log" 2>&1 &
pids+=($!)
# The executive creates its services when configured; held there, it is "starting" until activated.
executive_main --name executive --params "$work/params.yaml" --no-activate >"$work/executive.log" 2>&1 &
pids+=($!)
planning_graph_wait_for_line "$work/sim.log" "active: sim" 30
planning_graph_wait_for_line "$work/skills.log" "active: skills" 30
planning_graph_wait_for_line "$work/container.log" "active: planner task_planner" 30
planning_graph_wait_for_line "$work/executive.log" "unconfigured: executive" 30
stapctl lifecycle set executive configure >/dev/null

if stapctl solve hook_reach_1 --seed 0 --no-execute >"$work/plain.out" 2>"$work/plain.err"; then
  fail "an inactive executive served a solve"
fi
grep -q "STATUS_UNAVAILABLE: component 'executive' is starting (state: inactive); retry when it is active" \
  "$work/plain.err" || { cat "$work/plain.err"; fail "not answered UNAVAILABLE 'is starting'"; }

stapctl solve hook_reach_1 --seed 0 --no-execute --resend-after-restart 30 >"$work/solve.out" 2>"$work/solve.err" &
solve=$!
sleep 2
stapctl lifecycle set executive activate >/dev/null
status=0
wait "$solve" || status=$?
[ "$status" -eq 0 ] || { cat "$work/solve.out" "$work/solve.err"; fail "stapctl exited $status"; }
grep -q "is starting (state: inactive)" "$work/solve.err" || { cat "$work/solve.err"; fail "the first call was not refused"; }
grep -q "resending request" "$work/solve.err" || { cat "$work/solve.err"; fail "stapctl did not resend"; }
grep -q "the resend was answered" "$work/solve.err" || { cat "$work/solve.err"; fail "the resend was not answered"; }
grep -q "^plan: " "$work/solve.out" || { cat "$work/solve.out"; fail "the resend was not planned"; }
echo "resent once active: $(grep '^plan: ' "$work/solve.out")"
echo "resend_while_starting system test passed"
