#!/usr/bin/env bash
# A component killed with SIGKILL during a solve: the solve is answered STATUS_UNAVAILABLE naming the dead
# component and the step the solve reached, within 10 s of the kill (never the call timeout); once the
# component is started again, the next solve is served. Two deaths: sim_server (the executive's own
# dependency) and skill_server (the planner's: executive -> planner -> skills).
#   test_kill_during_solve.sh ROOT
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
# shellcheck source=../../launch_scripts/common.sh
. "$root/launch_scripts/common.sh"
# shellcheck source=../../launch_scripts/planning_graph.sh
. "$root/launch_scripts/planning_graph.sh"
work="$(mktemp -d)"
restarted=()
cleanup() {
  planning_graph_kill
  local pid
  for pid in "${restarted[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }
now() { date +%s.%N; }

planning_graph_start "$work"
sim_pid="${planning_graph_pids[0]}"
skills_pid="${planning_graph_pids[1]}"
# A graph that has served a solve: the executive's sim_server clients have heard its liveliness.
stapctl solve hook_reach_1 --seed 0 >"$work/warm.out" 2>&1 || { cat "$work/warm.out"; fail "the first solve"; }

# A solve whose first plan takes minutes (the paper preset), killed 3 s into its planning.
# Checks: UNAVAILABLE, the component and "at step" in the message, within 10 s of the kill.
kill_during_solve() {  # LABEL PID WHO
  local label="$1" pid="$2" who="$3" out="$work/$1.out" err="$work/$1.err"
  stapctl solve hook_reach_1 --seed 0 --preset paper >"$out" 2>"$err" &
  local solve=$!
  sleep 3  # the clients of the solve have heard the liveliness of the servers (asserted every second)
  kill -0 "$solve" 2>/dev/null || { cat "$out" "$err"; fail "$label: the solve ended before the kill"; }
  local killed status=0
  killed="$(now)"
  kill -KILL "$pid"
  wait "$solve" || status=$?
  local answered
  answered="$(now)"
  local took
  took="$(echo "$answered - $killed" | bc)"
  [ "$status" -ne 0 ] || { cat "$out"; fail "$label: the solve succeeded without its $who"; }
  grep -q "STATUS_UNAVAILABLE" "$err" || { cat "$err"; fail "$label: not answered UNAVAILABLE"; }
  grep -q "$who" "$err" || { cat "$err"; fail "$label: the answer does not name $who"; }
  grep -q "the solve stopped at step" "$err" || { cat "$err"; fail "$label: the answer does not say the step reached"; }
  [ "$(echo "$took < 10" | bc)" -eq 1 ] || { cat "$err"; fail "$label: answered $took s after the kill"; }
  echo "$label: killed, answered UNAVAILABLE after ${took} s: $(cat "$err")"
}

# Starts the killed component again and waits until it is active; then a solve is served again.
solve_after_restart() {  # LABEL
  local label="$1"
  sleep 1  # discovery of the new participant
  stapctl solve hook_reach_1 --seed 0 >"$work/$label.again" 2>&1 || { cat "$work/$label.again"; fail "$label: no solve after the restart"; }
  grep -q "^task success:" "$work/$label.again" || { cat "$work/$label.again"; fail "$label: no result after the restart"; }
  echo "$label: restarted, the next solve is served ($(grep '^task success:' "$work/$label.again"))"
}

kill_during_solve sim "$sim_pid" "sim_server 'sim'"
sim_server_main --name sim >"$work/sim2.log" 2>&1 &
restarted+=($!)
planning_graph_wait_for_line "$work/sim2.log" "active: sim" 30
solve_after_restart sim

kill_during_solve skills "$skills_pid" "skills/rollout"
skill_server_main --name skills --params "$work/params.yaml" >"$work/skills2.log" 2>&1 &
restarted+=($!)
planning_graph_wait_for_line "$work/skills2.log" "active: skills" 30
solve_after_restart skills

echo "kill during solve system test passed"
