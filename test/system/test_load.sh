#!/usr/bin/env bash
# Load on the planning graph, bounded for CI: launch_scripts/bench_load.sh with 4 clients x 4 concurrent
# plan-only solves and 100 skills/rollout calls from 4 clients. Every request gets exactly one reply (a result,
# or UNAVAILABLE because the executive's queue of 4 is full), the servers execute exactly the requests they did
# not refuse, every component stays active and shuts down cleanly.
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
"$root/launch_scripts/bench_load.sh" --out "$out" --clients 4 --concurrent 4 --rollouts 100 --rollout-clients 4 \
  --no-execute >"$out/log.txt" 2>&1 || { cat "$out/log.txt"; fail "bench_load.sh exited non-zero"; }
cat "$out/log.txt"
grep -q 'FAILED' "$out/log.txt" && fail "a check failed"
for run in solve_plan rollout; do
  [ "$(jq .exactly_one_reply_each "$out/$run.json")" = true ] || fail "$run: not exactly one reply each"
done
[ "$(jq .sent "$out/solve_plan.json")" -eq 16 ] || fail "16 solves sent"
[ "$(jq .replies "$out/solve_plan.json")" -eq 16 ] || fail "16 solves answered"
# The executive's queue holds 4 (queue_capacity): at least 4 results, 5 when the first request was taken for
# execution before the others arrived (a race the DDS listener decides: the clean-clone CI run once got 4); the
# rest refused, none lost (checked above: every admitted request executed, exactly one reply each).
[ "$(jq .results "$out/solve_plan.json")" -ge 4 ] || fail "at least 4 solve results"
[ "$(jq '.results + .refusals' "$out/solve_plan.json")" -eq 16 ] || fail "results + refusals = 16"
[ "$(jq .results "$out/rollout.json")" -eq 100 ] || fail "100 rollout results (skill_server's queue of 16 > 4 clients)"
grep -q 'ok: every process shut down cleanly' "$out/log.txt" || fail "clean shutdown"
echo "load system test passed"
