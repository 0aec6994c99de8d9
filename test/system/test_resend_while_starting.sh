#!/usr/bin/env bash
# A solve that reaches an executive still starting (configured, not yet active) is answered STATUS_UNAVAILABLE
# "component 'NAME' is starting", not FAILED_PRECONDITION; that refusal is not cached, so stapctl solve
# --resend-after-restart waits for the executive to be active and its resend (the same header) is planned.
# The graph of planning_graph.sh, and beside it a second executive started --no-activate.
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
held=""
trap 'kill -INT $held 2>/dev/null; planning_graph_kill; wait 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

planning_graph_start "$work"
# A second executive, held after configure (it creates its services there): "starting" until activated.
executive_main --name held_executive --no-activate >"$work/held.log" 2>&1 &
held=$!
planning_graph_wait_for_line "$work/held.log" "unconfigured: held_executive" 30
stapctl lifecycle set held_executive configure >/dev/null

if stapctl solve hook_reach_1 --seed 0 --no-execute --executive held_executive >"$work/plain.out" 2>"$work/plain.err"; then
  fail "an inactive executive served a solve"
fi
grep -q "STATUS_UNAVAILABLE: component 'held_executive' is starting (state: inactive); retry when it is active" \
  "$work/plain.err" || { cat "$work/plain.err"; fail "not answered UNAVAILABLE 'is starting'"; }

stapctl solve hook_reach_1 --seed 0 --no-execute --executive held_executive --resend-after-restart 30 \
  >"$work/solve.out" 2>"$work/solve.err" &
solve=$!
sleep 2
stapctl lifecycle set held_executive activate >/dev/null
status=0
wait "$solve" || status=$?
[ "$status" -eq 0 ] || { cat "$work/solve.out" "$work/solve.err"; fail "stapctl exited $status"; }
grep -q "is starting (state: inactive)" "$work/solve.err" || { cat "$work/solve.err"; fail "the first call was not refused"; }
grep -q "resending request" "$work/solve.err" || { cat "$work/solve.err"; fail "stapctl did not resend"; }
grep -q "the resend was answered" "$work/solve.err" || { cat "$work/solve.err"; fail "the resend was not answered"; }
grep -q "^plan: " "$work/solve.out" || { cat "$work/solve.out"; fail "the resend was not planned"; }
echo "resent once active: $(grep '^plan: ' "$work/solve.out")"
echo "resend_while_starting system test passed"
