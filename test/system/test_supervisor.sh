#!/usr/bin/env bash
# launch_scripts/supervise.sh: a supervised sim_server killed with SIGKILL comes back after the back-off and
# `stapctl list` shows RESTARTS 1, then 2 (the back-off doubled); the restarted one serves calls; SIGTERM to the
# supervisor shuts the component down cleanly and for good. Supervised, it maps no shared memory (the
# restartable profile), unless the user named a profile.
#   test_supervisor.sh ROOT
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
work="$(mktemp -d)"
supervisor=""
cleanup() { [ -z "$supervisor" ] || kill -TERM "$supervisor" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }

# Waits until the log holds N "active: sim" lines (N starts of the component).
wait_for_starts() {  # N SECONDS
  local deadline=$((SECONDS + $2))
  until [ "$(grep -c 'active: sim' "$work/sim.log")" -ge "$1" ]; do
    [ "$SECONDS" -lt "$deadline" ] || { cat "$work/sim.log"; fail "no start $1 within $2 s"; }
    sleep 0.1
  done
}
# The sim line of stapctl list: NAME TYPE STATE PID UPTIME SERVED RESTARTS SERVICES...
sim_line() { stapctl list | awk '$1 == "sim"'; }

"$root/launch_scripts/supervise.sh" --backoff 0.5 -- sim_server_main --name sim >"$work/sim.log" 2>&1 &
supervisor=$!
wait_for_starts 1 30
line="$(sim_line)"
[ "$(echo "$line" | awk '{print $7}')" = 0 ] || fail "restarts of a first start: $line"

for round in 1 2; do
  pid="$(echo "$line" | awk '{print $4}')"
  kill -0 "$pid" 2>/dev/null || fail "stapctl list shows pid $pid, which is not running"
  killed=$SECONDS
  kill -KILL "$pid"
  wait_for_starts $((round + 1)) 30
  sleep 1.5  # the new heartbeat, with its restart count
  line="$(sim_line)"
  [ "$(echo "$line" | awk '{print $7}')" = "$round" ] || { stapctl list; fail "RESTARTS after kill $round: $line"; }
  [ "$(echo "$line" | awk '{print $4}')" != "$pid" ] || fail "the same pid after the restart"
  echo "kill $round: back in $((SECONDS - killed)) s; $(grep "restart $round in" "$work/sim.log")"
done
# Supervised, it runs without shared memory (stap_loopback_restartable): no Fast DDS segment is mapped.
pid="$(echo "$line" | awk '{print $4}')"
! grep -q "/dev/shm/fastrtps" "/proc/$pid/maps" || fail "the supervised sim_server maps Fast DDS shared memory"
[ "$(STAP_DDS_PROFILE=stap_loopback "$root/launch_scripts/supervise.sh" -- sh -c 'echo "$STAP_DDS_PROFILE"')" = \
  stap_loopback ] || fail "supervise.sh replaced a profile the user named"
grep -q "restart 2 in 1 s" "$work/sim.log" || { cat "$work/sim.log"; fail "the back-off did not double"; }
stapctl call sim/reset "{task: hook_reach_1}" >"$work/state.yaml" 2>&1 || { head -5 "$work/state.yaml"; fail "the restarted sim_server does not serve"; }
echo "$line"

kill -TERM "$supervisor"
status=0
wait "$supervisor" || status=$?
supervisor=""
[ "$status" -eq 0 ] || fail "supervisor exit status $status after SIGTERM"
grep -q "shut down cleanly" "$work/sim.log" || fail "no clean shutdown"
[ "$(grep -c 'active: sim' "$work/sim.log")" -eq 3 ] || fail "restarted after SIGTERM"
echo "supervisor system test passed"
