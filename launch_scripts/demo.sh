#!/usr/bin/env bash
# The demo: launches a small component graph, calls a service through it, prints the answer, shuts down.
#
#   launch_scripts/demo.sh
#
# Graph: echo_server (a standalone process) and relay (inside a stap_container); the call goes
# stapctl -> relay -> echo_server and back. Uses STAP_DOMAIN_ID (default 0) and the loopback DDS profile.
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-0}"
work="$(mktemp -d)"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

wait_for_line() {  # file pattern seconds
  local deadline=$((SECONDS + $3))
  until grep -q "$2" "$1" 2>/dev/null; do
    [ "$SECONDS" -lt "$deadline" ] || { cat "$1" >&2; die "timed out waiting for '$2' in $1"; }
    sleep 0.1
  done
}

log "starting echo_server (standalone) and relay (in a container) on DDS domain $STAP_DOMAIN_ID"
echo_server_main --name echo_server >"$work/echo_server.log" 2>&1 &
pids+=($!)
stap_container diagnostics::Relay=relay >"$work/container.log" 2>&1 &
pids+=($!)
wait_for_line "$work/echo_server.log" "active: echo_server" 20
wait_for_line "$work/container.log" "active: relay" 20

log "components in the graph (stapctl list):"
stapctl list

log "calling relay/echo (stapctl call relay/echo '{text: hello from the demo, values: [1.5, 2.5]}'):"
stapctl --timeout 10 call relay/echo '{text: hello from the demo, values: [1.5, 2.5]}' | tee "$work/reply.yaml"
grep -q "served_by: relay -> echo_server" "$work/reply.yaml" || die "the reply did not come through the relay"
log "result: '$(sed -n 's/^text: //p' "$work/reply.yaml")' answered by $(sed -n 's/^served_by: //p' "$work/reply.yaml")"

log "shutting the graph down (SIGINT)"
status=0
for pid in "${pids[@]}"; do
  kill -INT "$pid"
  wait "$pid" || status=$?
done
pids=()
grep -h "shut down cleanly" "$work/echo_server.log" "$work/container.log" | sed 's/^/  /'
[ "$status" -eq 0 ] || die "a component exited with status $status"
log "demo finished"
