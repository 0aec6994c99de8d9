#!/usr/bin/env bash
# Runs launch_scripts/demo.sh and checks that it listed the graph, got the reply through the relay and shut
# every process down cleanly.
set -euo pipefail
root="$1"
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
"$root/launch_scripts/demo.sh" >"$out" 2>&1 || { cat "$out"; echo "demo.sh exited non-zero"; exit 1; }
cat "$out"
expect() { grep -Eq "$1" "$out" || { echo "FAILED: expected a line matching: $1"; exit 1; }; }
expect '^echo_server +diagnostics::EchoServer +active'
expect '^relay +diagnostics::Relay +active'
expect '^  code: STATUS_OK'
expect '^text: hello from the demo'
expect "result: 'hello from the demo' answered by relay -> echo_server"
[ "$(grep -c 'shut down cleanly' "$out")" -eq 2 ] || { echo "FAILED: both processes must shut down cleanly"; exit 1; }
echo "demo system test passed"
