#!/usr/bin/env bash
# Drives sim_server from stapctl: reset a task, read the world, execute a primitive, reject bad calls without
# changing the world, and read the latched world_state topic.
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
work="$(mktemp -d)"
cleanup() { kill -INT "$server" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }
objects() { grep -A1000 '^snapshot:' "$1" | grep -E '^ +- name: ' | sed 's/^ *- name: //' | tr '\n' ' '; }

sim_server_main --name sim >"$work/server.log" 2>&1 &
server=$!
for _ in $(seq 200); do grep -q "active: sim" "$work/server.log" && break; sleep 0.1; done
grep -q "active: sim" "$work/server.log" || { cat "$work/server.log"; fail "sim_server did not start"; }

stapctl list | grep -Eq '^sim +sim_server::SimServer +active .*sim/execute_primitive' || fail "list"

stapctl --timeout 30 call sim/reset '{task: hook_reach_1, seed: 3}' >"$work/reset.yaml" || { cat "$work/reset.yaml"; fail "reset"; }
[ "$(objects "$work/reset.yaml")" = "table rack hook blue_box " ] || fail "reset objects: $(objects "$work/reset.yaml")"

if stapctl call sim/reset '{task: no_such_task}' >"$work/bad_task.yaml"; then fail "unknown task accepted"; fi
grep -q 'STATUS_INVALID_ARGUMENT' "$work/bad_task.yaml" || fail "unknown task not INVALID_ARGUMENT"
for call in '{skill: fly, arguments: [hook, table], action: [0, 0, 0, 0]}' \
            '{skill: pick, arguments: [hook], action: [0, 0, 0, 0]}' \
            '{skill: pick, arguments: [unicorn, table], action: [0, 0, 0, 0]}' \
            '{skill: pick, arguments: [hook, table], action: [1.5, 0, 0, 0]}' \
            '{skill: pick, arguments: [hook, table], action: [.nan, 0, 0, 0]}'; do
  if stapctl call sim/execute_primitive "{call: $call}" >"$work/bad.yaml"; then fail "accepted $call"; fi
  grep -q 'STATUS_INVALID_ARGUMENT' "$work/bad.yaml" || { cat "$work/bad.yaml"; fail "not INVALID_ARGUMENT: $call"; }
done
stapctl call sim/get_world_state >"$work/after_bad.yaml" || fail "get_world_state"
diff <(grep -A1000 '^snapshot:' "$work/reset.yaml" | grep -v stamp_ns) \
     <(grep -A1000 '^snapshot:' "$work/after_bad.yaml" | grep -v stamp_ns) >/dev/null || fail "rejected calls changed the world"

stapctl --timeout 30 call sim/execute_primitive '{call: {skill: pick, arguments: [hook, table], action: [0, 0, 0, 0]}}' \
  >"$work/pick.yaml" || true
grep -q '^  code: STATUS_OK' "$work/pick.yaml" || { cat "$work/pick.yaml"; fail "execute_primitive"; }
grep -Eq '^reward: (0|1)' "$work/pick.yaml" || fail "no reward"
grep -Eq '^simulated_time_s: [0-9.]+' "$work/pick.yaml" || fail "no simulated time"
stapctl echo sim/world_state --count 1 | grep -q 'blue_box' || fail "world_state topic"

kill -INT "$server"
wait "$server" || fail "sim_server exit status"
grep -q "shut down cleanly" "$work/server.log" || fail "no clean shutdown"
echo "sim_server system test passed"
