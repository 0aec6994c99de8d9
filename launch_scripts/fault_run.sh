#!/usr/bin/env bash
# Solves with components killed: every request must be answered (a result, or UNAVAILABLE naming the dead
# component), none lost or left waiting.
#
#   fault_run.sh [--solves N] [--kills K] [--seed S] [--out DIR]
#
# Starts the planning graph supervised (launch_scripts/supervise.sh restarts what dies), then runs N solves of
# Hook Reach 1 (seeds 0..N-1, one at a time, through stapctl solve). During K of them, drawn at random
# (--seed, default the shell's PID; printed), a random process of the graph (sim_server, skill_server or the
# container of planner, task_planner and executive) is killed with SIGKILL 0.1-0.8 s into the solve; the next
# solve starts once the supervisor has it back. Each solve is classified: served (a result), starting
# (STATUS_UNAVAILABLE "component 'NAME' is starting": a restarted component, the executive itself or one it
# called, answered before it was active), unavailable (another STATUS_UNAVAILABLE), error (another status) or
# unanswered (no answer within 60 s). Writes DIR/faults.csv
# (solve,seed,killed,outcome,seconds,message) and prints the totals; exit status 1 when a request was unanswered
# or answered with another error, and then the components' logs are copied into DIR too. Defaults: 10 solves,
# 2 kills, DIR a temporary directory.
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace
. "$STAP_ROOT/launch_scripts/planning_graph.sh"

solves=10 kills=2 seed=$$ out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --solves) solves="${2-}"; shift 2 ;;
    --kills) kills="${2-}"; shift 2 ;;
    --seed) seed="${2-}"; shift 2 ;;
    --out) out="${2-}"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fault_run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$solves" "$kills" "$seed"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "fault_run.sh: --solves, --kills and --seed take integers" >&2; exit 2; }
done
[ "$kills" -le "$solves" ] || { echo "fault_run.sh: more kills than solves" >&2; exit 2; }
work="$(mktemp -d)"
[ -n "$out" ] || out="$work"
mkdir -p "$out"
trap 'planning_graph_kill; wait 2>/dev/null || true; rm -rf "$work"' EXIT

RANDOM="$seed"
log "seed $seed: $solves solves, $kills of them with a kill"
# The solves that get a kill: K distinct indices.
declare -A kill_at=()
while [ "${#kill_at[@]}" -lt "$kills" ]; do kill_at[$((RANDOM % solves))]=1; done

planning_graph_start "$work" --supervised
logs=(sim skills container)
# The pid of the process a supervisor runs now.
child_of() { pgrep -P "$1" | head -1; }
starts() { grep -c "active: " "$work/$1.log" || true; }

echo "solve,seed,killed,outcome,seconds,message" >"$out/faults.csv"
declare -A totals=([served]=0 [unavailable]=0 [starting]=0 [error]=0 [unanswered]=0)
for ((i = 0; i < solves; i++)); do
  killed=""
  start=$(date +%s.%N)
  timeout 60 stapctl solve hook_reach_1 --seed "$i" >"$work/solve.out" 2>"$work/solve.err" &
  solve=$!
  if [ -n "${kill_at[$i]+x}" ]; then
    which=$((RANDOM % 3))
    before="$(starts "${logs[$which]}")"
    sleep "0.$((RANDOM % 8 + 1))"
    victim="$(child_of "${planning_graph_pids[$which]}")"
    killed="${logs[$which]}"
    [ -z "$victim" ] || kill -KILL "$victim" 2>/dev/null || true
  fi
  status=0
  wait "$solve" || status=$?
  took=$(echo "$(date +%s.%N) - $start" | bc)
  message="$(head -c 300 "$work/solve.err" | tr '\n,' '  ')"
  if [ "$status" -eq 0 ] && grep -q '^task success:' "$work/solve.out"; then
    outcome=served message="$(grep '^task success:' "$work/solve.out" | tr ',' ' ')"
  elif [ "$status" -eq 124 ] || grep -q STATUS_TIMEOUT "$work/solve.err"; then
    outcome=unanswered
  elif grep -q "STATUS_UNAVAILABLE: .*component '[^']*' is starting" "$work/solve.err"; then
    outcome=starting  # a restarted component answered before it was active (relayed: "sim/reset: component ...")
  elif grep -q STATUS_UNAVAILABLE "$work/solve.err"; then
    outcome=unavailable
  else
    outcome=error
  fi
  totals[$outcome]=$((totals[$outcome] + 1))
  printf '%d,%d,%s,%s,%.2f,%s\n' "$i" "$i" "${killed:-}" "$outcome" "$took" "$message" >>"$out/faults.csv"
  log "solve $i${killed:+ (killed $killed)}: $outcome in $(printf '%.1f' "$took") s"
  if [ -n "$killed" ]; then
    # The supervisor brings it back (the log shows one more start), then discovery.
    deadline=$((SECONDS + 60))
    until [ "$(starts "$killed")" -gt "$before" ]; do
      [ "$SECONDS" -lt "$deadline" ] || die "$killed did not come back"
      sleep 0.2
    done
    sleep 1
  fi
done
planning_graph_stop >/dev/null || true
lost=$((totals[unanswered] + totals[error]))
# A lost request is a bug to chase: keep the components' logs beside the CSV.
[ "$lost" -eq 0 ] || cp "$work"/*.log "$out"/ 2>/dev/null || true
log "$solves solves, $kills kills: ${totals[served]} served, ${totals[unavailable]} unavailable, ${totals[starting]} refused while starting, ${totals[error]} other errors, ${totals[unanswered]} unanswered (lost or unanswered: $lost); $out/faults.csv"
[ "$lost" -eq 0 ]
