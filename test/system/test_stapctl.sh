#!/usr/bin/env bash
# Drives a running graph with stapctl: list, topics, echo, call (good and bad requests), param get/set with a
# rejected value, lifecycle changes, and a call to a component that is gone.
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
work="$(mktemp -d)"
cleanup() { kill -INT "$container" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }

stap_container diagnostics::EchoServer=echo diagnostics::Relay=relay >"$work/container.log" 2>&1 &
container=$!
for _ in $(seq 100); do grep -q "active: echo relay" "$work/container.log" && break; sleep 0.1; done
grep -q "active: echo relay" "$work/container.log" || { cat "$work/container.log"; fail "container did not start"; }
# The relay forwards to echo/echo here.
stapctl param set relay target_service echo/echo >/dev/null || fail "param set target_service"
stapctl lifecycle set relay deactivate | grep -qx inactive || fail "deactivate"
stapctl lifecycle set relay cleanup | grep -qx unconfigured || fail "cleanup"
stapctl lifecycle set relay configure | grep -qx inactive || fail "configure"
stapctl lifecycle set relay activate | grep -qx active || fail "activate"

stapctl list >"$work/list.txt"
grep -Eq '^echo +diagnostics::EchoServer +active .*echo/echo' "$work/list.txt" || { cat "$work/list.txt"; fail "list"; }
stapctl topics | grep -q '^rq/stap/relay/echoRequest .*stap::msg::EchoRequest' || fail "topics"
stapctl echo component_status --count 1 | grep -q '^type: diagnostics::' || fail "echo"

stapctl call relay/echo '{text: ping}' >"$work/reply.yaml" || { cat "$work/reply.yaml"; fail "call"; }
grep -q 'served_by: relay -> echo' "$work/reply.yaml" || fail "reply did not pass the relay"
if stapctl call echo/echo '{text: bad, values: [.nan]}' >"$work/bad.yaml"; then fail "NaN accepted"; fi
grep -q 'STATUS_INVALID_ARGUMENT' "$work/bad.yaml" || fail "NaN not answered INVALID_ARGUMENT"
if stapctl call echo/echo '{txt: 1}' 2>"$work/err.txt"; then fail "unknown field accepted"; fi
grep -q "'txt': unknown field" "$work/err.txt" || fail "unknown field not named"

if stapctl param set echo max_values lots 2>"$work/param.txt"; then fail "wrong type accepted"; fi
grep -q "'max_values': expected an integer" "$work/param.txt" || { cat "$work/param.txt"; fail "wrong type not named"; }
stapctl param set echo max_values 8 | grep -qx 'max_values: 8' || fail "param set"
stapctl param get echo max_values | grep -q '^max_values: 8' || fail "param get"

stapctl lifecycle set echo deactivate >/dev/null
if stapctl call relay/echo '{text: ping}' >"$work/inactive.yaml"; then fail "inactive echo answered"; fi
grep -q 'not active' "$work/inactive.yaml" || { cat "$work/inactive.yaml"; fail "inactive not reported"; }

kill -INT "$container"
wait "$container" || fail "container exit status"
grep -q "shut down cleanly" "$work/container.log" || fail "no clean shutdown"
if stapctl --timeout 1 call echo/echo '{text: gone}' 2>/dev/null; then fail "a stopped component answered"; fi
echo "stapctl system test passed"
