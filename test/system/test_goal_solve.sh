#!/usr/bin/env bash
# Task and motion planning through the planning graph (launch_scripts/planning_graph.sh) from stapctl: a TAMP
# problem solved with every candidate skeleton listed and one chosen, a PDDL goal over the current scene, the
# enumeration by name through task_planner/enumerate, bad PDDL (INVALID_ARGUMENT with the parser's message)
# and an unsolvable goal (NOT_FOUND), after which the graph still serves.
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
# shellcheck source=../../launch_scripts/common.sh
. "$root/launch_scripts/common.sh"
# shellcheck source=../../launch_scripts/planning_graph.sh
. "$root/launch_scripts/planning_graph.sh"
work="$(mktemp -d)"
trap 'planning_graph_kill; wait 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
expect() { grep -Eq "$2" "$1" || { cat "$1"; fail "expected a line matching: $2"; }; }

planning_graph_start "$work"
stapctl list | grep -Eq '^task_planner +task_planner_server::TaskPlannerServer +active .*task_planner/enumerate' \
  || fail "task_planner in stapctl list"

# The enumeration alone, by name.
stapctl call task_planner/enumerate '{problem: hook_reach_tamp}' >"$work/enumerate.yaml" || { cat "$work/enumerate.yaml"; fail "enumerate"; }
expect "$work/enumerate.yaml" '^enumeration_status: exhausted'
[ "$(grep -c '^  - steps:' "$work/enumerate.yaml")" -eq 2 ] || { cat "$work/enumerate.yaml"; fail "two skeletons"; }

# A TAMP problem, solved and executed (seed 1 puts the box out of reach: two candidates).
stapctl solve --problem hook_reach_tamp --seed 1 >"$work/problem.txt" || { cat "$work/problem.txt"; fail "solve --problem"; }
cat "$work/problem.txt"
expect "$work/problem.txt" '^solve goal \(inhand red_box\) over hook_reach_tamp seed 1: policy_cem \(cpu preset\), closed loop'
expect "$work/problem.txt" '^task planning: 2 candidate skeleton\(s\) planned \(domain hook_reach\)'
expect "$work/problem.txt" '^[* ] candidate 1: predicted success [0-9.]+, uncertainty [0-9.]+, [a-z_]+ in [0-9.]+ s: pick\(red_box, table\)$'
expect "$work/problem.txt" '^[* ] candidate 2: .*: pick\(hook, table\) -> pull\(red_box, hook\) -> place\(hook, table\) -> pick\(red_box, table\)$'
[ "$(grep -c '^\* candidate' "$work/problem.txt")" -eq 1 ] || fail "exactly one candidate chosen"
expect "$work/problem.txt" '^chosen: candidate [12]$'
expect "$work/problem.txt" '^executed:'
expect "$work/problem.txt" '^task success: (yes|no) '
expect "$work/problem.txt" '^solve status: (succeeded|failed)$'

# A goal over the scene sim_server holds now.
stapctl --timeout 30 call sim/reset '{task: constrained_packing_1, seed: 0}' >/dev/null || fail "reset"
stapctl solve --goal '(on red_box rack)' --max-skeletons 2 --no-execute >"$work/goal.txt" || { cat "$work/goal.txt"; fail "solve --goal"; }
expect "$work/goal.txt" '^solve goal \(on red_box rack\) over the current scene seed 0: policy_cem \(cpu preset\), plan only'
expect "$work/goal.txt" '^task planning: 2 candidate skeleton\(s\) planned \(domain table\)'
expect "$work/goal.txt" 'candidate 1: .*: pick\(red_box, table\) -> place\(red_box, rack\)$'
expect "$work/goal.txt" '^solve status: planned$'

# Bad PDDL: the parser's message; an unsolvable goal: NOT_FOUND. Both exit 1.
if stapctl solve --goal '(on red_box' 2>"$work/bad.txt"; then fail "bad PDDL accepted"; fi
expect "$work/bad.txt" "^stapctl: STATUS_INVALID_ARGUMENT: task_planner/enumerate: goal '\(on red_box': <goal over the scene>:[0-9]+:[0-9]+: "
if stapctl solve --goal '(and (inhand red_box) (inhand yellow_box))' 2>"$work/none.txt"; then fail "unsolvable goal accepted"; fi
expect "$work/none.txt" '^stapctl: STATUS_NOT_FOUND: task_planner/enumerate: no skeleton of at most 4 actions reaches the goal'
if stapctl solve --problem no_such_problem 2>"$work/unknown.txt"; then fail "unknown problem accepted"; fi
expect "$work/unknown.txt" 'STATUS_INVALID_ARGUMENT: .*hook_reach_tamp'
if stapctl solve 2>"$work/usage.txt"; then fail "solve without a task or goal accepted"; else [ $? -eq 2 ] || fail "usage exit status"; fi

# Still serving, and the first solve pair still works.
stapctl solve hook_reach_1 --seed 0 --no-execute >"$work/v1.txt" || { cat "$work/v1.txt"; fail "solve TASK"; }
expect "$work/v1.txt" '^solve hook_reach_1 seed 0: policy_cem \(cpu preset\), plan only'
planning_graph_stop
echo "goal solve system test passed"
