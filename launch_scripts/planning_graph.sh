# The planning graph, shared by demo.sh and bench.sh (source it after common.sh):
#   sim_server_main --name sim, skill_server_main --name skills (the shipped models), and
#   stap_container planner_server::PlannerServer=planner task_planner_server::TaskPlannerServer=task_planner
#   executive::Executive=executive,
# on the loopback profile and STAP_DOMAIN_ID. The planner's rollouts go through skills/rollout; the
# executive's goals (solve_v2) go through task_planner/enumerate.
# shellcheck shell=bash

planning_graph_pids=()
planning_graph_dir=""
planning_graph_signal=INT  # TERM when supervised: a supervisor started in the background ignores SIGINT

planning_graph_wait_for_line() {  # file pattern seconds
  local deadline=$((SECONDS + $3))
  until grep -q "$2" "$1" 2>/dev/null; do
    [ "$SECONDS" -lt "$deadline" ] || { cat "$1" >&2; die "timed out waiting for '$2' in $1"; }
    sleep 0.1
  done
}

# Starts the graph with its logs in DIR and waits until every component is active. --supervised: every process
# under launch_scripts/supervise.sh (restarted with back-off when it dies; planning_graph_pids are then the
# supervisors', which pass SIGINT on).
planning_graph_start() {  # DIR [--supervised]
  planning_graph_dir="$1"
  local run=()
  planning_graph_signal=INT
  if [ "${2-}" = "--supervised" ]; then
    run=("$STAP_ROOT/launch_scripts/supervise.sh" --)
    planning_graph_signal=TERM
  fi
  cat >"$planning_graph_dir/params.yaml" <<YAML
skills:
  parameters: {library_directory: "$STAP_ROOT/models"}
planner:
  parameters: {skills: skill_server, skill_service: skills}
executive:
  parameters: {sim_service: sim, planner_service: planner}
YAML
  "${run[@]}" sim_server_main --name sim >"$planning_graph_dir/sim.log" 2>&1 &
  planning_graph_pids+=($!)
  "${run[@]}" skill_server_main --name skills --params "$planning_graph_dir/params.yaml" \
    >"$planning_graph_dir/skills.log" 2>&1 &
  planning_graph_pids+=($!)
  "${run[@]}" stap_container planner_server::PlannerServer=planner task_planner_server::TaskPlannerServer=task_planner \
    executive::Executive=executive \
    --params "$planning_graph_dir/params.yaml" >"$planning_graph_dir/container.log" 2>&1 &
  planning_graph_pids+=($!)
  planning_graph_wait_for_line "$planning_graph_dir/sim.log" "active: sim" 30
  planning_graph_wait_for_line "$planning_graph_dir/skills.log" "active: skills" 30
  planning_graph_wait_for_line "$planning_graph_dir/container.log" "active: planner task_planner executive" 30
}

# SIGINT (supervised: SIGTERM) to every process and wait; prints their "shut down cleanly" lines; returns the
# first non-zero status.
planning_graph_stop() {
  local status=0 pid
  for pid in "${planning_graph_pids[@]}"; do
    kill "-$planning_graph_signal" "$pid" 2>/dev/null || true
    wait "$pid" || status=$?
  done
  planning_graph_pids=()
  grep -h "shut down cleanly" "$planning_graph_dir"/{sim,skills,container}.log | sed 's/^/  /'
  return "$status"
}

# For an EXIT trap: stop whatever is still running, without waiting.
planning_graph_kill() {
  local pid
  for pid in "${planning_graph_pids[@]}"; do kill "-$planning_graph_signal" "$pid" 2>/dev/null || true; done
}
