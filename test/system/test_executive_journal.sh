#!/usr/bin/env bash
# The executive killed mid-solve loses nothing: with journal_dir set, the requests it had accepted (a solve
# running, a solve_v2 waiting behind it) are on disk; the executive started again on the same journal_dir
# reports them aborted (and a corrupt file in the journal by name, moved aside, without failing), and the
# clients that resend them (stapctl solve --resend-after-restart) get STATUS_UNAVAILABLE "aborted: ..." (solve_v2:
# SOLVE_STATUS_ABORTED) — not a timeout, not silence. The restarted executive serves the next solve and
# journals it as done.
#   test_executive_journal.sh ROOT
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
# shellcheck source=../../launch_scripts/common.sh
. "$root/launch_scripts/common.sh"
# shellcheck source=../../launch_scripts/planning_graph.sh
. "$root/launch_scripts/planning_graph.sh"
work="$(mktemp -d)"
journal="$work/journal"
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }
now() { date +%s.%N; }

# The planning graph with the executive in a process of its own, so that it alone can be killed and restarted.
cat >"$work/params.yaml" <<YAML
skills:
  parameters: {library_directory: "$root/models"}
planner:
  parameters: {skills: skill_server, skill_service: skills}
executive:
  parameters: {sim_service: sim, planner_service: planner, journal_dir: "$journal"}
YAML
sim_server_main --name sim >"$work/sim.log" 2>&1 &
pids+=($!)
skill_server_main --name skills --params "$work/params.yaml" >"$work/skills.log" 2>&1 &
pids+=($!)
stap_container planner_server::PlannerServer=planner task_planner_server::TaskPlannerServer=task_planner \
  --params "$work/params.yaml" >"$work/container.log" 2>&1 &
pids+=($!)
executive_main --name executive --params "$work/params.yaml" >"$work/executive1.log" 2>&1 &
executive=$!
pids+=("$executive")
planning_graph_wait_for_line "$work/sim.log" "active: sim" 30
planning_graph_wait_for_line "$work/skills.log" "active: skills" 30
planning_graph_wait_for_line "$work/container.log" "active: planner task_planner" 30
planning_graph_wait_for_line "$work/executive1.log" "active: executive" 30
grep -q "journal $journal: 0 aborted" "$work/executive1.log" || { cat "$work/executive1.log"; fail "no journal opened"; }

# A solve whose plans take 4 s each (the paper preset with a 4 s limit), and a solve_v2 of a TAMP problem
# waiting behind it, killed once the journal holds both as accepted. (The limit bounds the plan the planner
# goes on with for the dead executive: the restarted one's next solve waits for it.)
wait_for_accepted() {  # GLOB WHAT
  local deadline=$((SECONDS + 20))
  # shellcheck disable=SC2086  # $1 is a glob
  until grep -qs "^state accepted" $1; do
    [ "$SECONDS" -lt "$deadline" ] || { cat "$work"/*.err "$work/executive1.log"; fail "$2 was not journalled"; }
    sleep 0.1
  done
}
stapctl solve hook_reach_1 --seed 0 --preset paper --timeout 4 --resend-after-restart 30 >"$work/solve.out" 2>"$work/solve.err" &
solve=$!
wait_for_accepted "$journal/solve_[0-9a-f]*.entry" "the solve"  # (client ids are hex: not solve_v2_)
entry="$(basename "$(grep -ls "^state accepted" "$journal"/solve_[0-9a-f]*.entry)")"
stapctl solve --problem hook_reach_tamp --seed 1 --resend-after-restart 30 >"$work/solve_v2.out" 2>"$work/solve_v2.err" &
solve_v2=$!
wait_for_accepted "$journal/solve_v2_*.entry" "the solve_v2"
sleep 1  # well into planning
kill -0 "$solve" 2>/dev/null || { cat "$work/solve.out" "$work/solve.err"; fail "the solve ended before the kill"; }
kill -0 "$solve_v2" 2>/dev/null || { cat "$work/solve_v2.out" "$work/solve_v2.err"; fail "the solve_v2 ended before the kill"; }
killed="$(now)"
kill -KILL "$executive"
{ wait "$executive"; } 2>/dev/null || true  # (without bash's "Killed" line)
echo "executive killed mid-solve; journal entries $entry and $(basename "$journal"/solve_v2_*.entry)"

# Garbage in the journal (a foreign file, a truncated entry): reported by name, moved aside, no crash.
printf 'not an entry\n' >"$journal/garbage.entry"
head -c 40 "$journal/$entry" >"$journal/solve_truncated.entry"

executive_main --name executive --params "$work/params.yaml" >"$work/executive2.log" 2>&1 &
pids+=($!)
planning_graph_wait_for_line "$work/executive2.log" "active: executive" 30
grep -q "journal $journal: 2 aborted, 0 finished, 2 rejected" "$work/executive2.log" ||
  { cat "$work/executive2.log"; fail "the restarted executive did not recover the journal"; }
for name in garbage.entry solve_truncated.entry; do
  grep -q "journal entry '$name' rejected" "$work/executive2.log" || { cat "$work/executive2.log"; fail "$name not reported"; }
  [ -f "$journal/rejected/$name" ] || fail "$name not moved to rejected/"
done
echo "restarted: $(grep -o "journal $journal: .*" "$work/executive2.log")"

status=0
wait "$solve" || status=$?
answered="$(now)"
took="$(echo "$answered - $killed" | bc)"
[ "$status" -eq 1 ] || { cat "$work/solve.out" "$work/solve.err"; fail "stapctl exited $status, not 1"; }
grep -q "resending request" "$work/solve.err" || { cat "$work/solve.err"; fail "stapctl did not resend"; }
grep -q "STATUS_UNAVAILABLE: aborted: the executive stopped" "$work/solve.err" ||
  { cat "$work/solve.err"; fail "the resend was not answered aborted"; }
grep -q "^state aborted" "$journal/$entry" || fail "the entry is not marked aborted on disk"
echo "resend answered after ${took} s: $(tail -n 1 "$work/solve.err")"
status=0
wait "$solve_v2" || status=$?
[ "$status" -eq 1 ] || { cat "$work/solve_v2.out" "$work/solve_v2.err"; fail "stapctl (solve_v2) exited $status, not 1"; }
grep -q "^solve status: aborted" "$work/solve_v2.out" || { cat "$work/solve_v2.out"; fail "solve_v2 not SOLVE_STATUS_ABORTED"; }
grep -q "STATUS_UNAVAILABLE: aborted:" "$work/solve_v2.err" || { cat "$work/solve_v2.err"; fail "solve_v2 not answered aborted"; }
echo "solve_v2 resend: $(cat "$work/solve_v2.out")"

# The restarted executive serves the next request and journals it as done.
stapctl solve hook_reach_1 --seed 0 --no-execute >"$work/next.out" 2>&1 || { cat "$work/next.out"; fail "no solve after the restart"; }
grep -lqs "^state done" "$journal"/solve_[0-9a-f]*.entry || fail "the served solve is not journalled as done"
echo "the next solve is served: $(grep '^plan:' "$work/next.out")"
echo "executive journal system test passed"
