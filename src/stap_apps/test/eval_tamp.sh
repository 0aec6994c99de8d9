#!/usr/bin/env bash
# stap_eval tamp on one Hook Reach TAMP instance with greedy: a row with the candidates, the winner and the
# paired run of the correct skeleton, the report; a re-run resumes without running it again; a second shard
# adds only its instance; bad usage is refused.
set -euo pipefail
stap_eval="$1"
out="$2"
export STAP_MODELS_DIR="$3"  # the shipped library
rm -rf "$out"
fail() { echo "FAILED: $*"; exit 1; }

"$stap_eval" tamp --out "$out" --problems hook_reach_tamp --methods greedy --instances 1 >"$out.log" 2>&1 ||
  { cat "$out.log"; fail "stap_eval tamp exited non-zero"; }
cat "$out.log"
rows=$(grep -vc '^problem,' "$out/episodes.csv")
[ "$rows" -eq 1 ] || fail "expected 1 row, got $rows"
# problem, method, instance 0, seed 0, at least 2 candidates, the first one chosen (greedy), its skeleton,
# direct, in_reach, touches_ood, ..., given_success 0 or 1.
grep -Eq '^hook_reach_tamp,greedy,0,0,([2-9]|[1-9][0-9]+),0,pick\(' "$out/episodes.csv" || fail "unexpected row"
grep -Eq ',(0|1),[0-9.]+,[^,]+,\.$' "$out/episodes.csv" || fail "the correct skeleton given did not run"
for f in summary.csv summary.md task_success.png; do [ -s "$out/$f" ] || fail "missing $f"; done
grep -q '| hook_reach_tamp | greedy | ' "$out/summary.md" || fail "summary.md lacks the greedy row"

"$stap_eval" tamp --out "$out" --problems hook_reach_tamp --methods greedy --instances 1 | tee "$out.log"
grep -q '0 episodes run, 1 were done' "$out.log" || fail "the re-run did not resume"
"$stap_eval" tamp --out "$out" --problems hook_reach_tamp --methods greedy --instances 2 --shard 1/2 --no-given | tee "$out.log"
grep -q '1 episodes run, 1 were done' "$out.log" || fail "shard 1/2 should run instance 1 only"
[ "$(grep -vc '^problem,' "$out/episodes.1-of-2.csv")" -eq 1 ] || fail "shard 1/2 wrote no row of its own"
grep -q '^hook_reach_tamp,greedy,1,.*,-1,[0-9.]*,[^,]*,\.$' "$out/episodes.1-of-2.csv" || fail "--no-given ran the given skeleton"
"$stap_eval" tamp --out "$out" --report-only | tee "$out.log"
grep -q 'report of 2 episodes' "$out.log" || fail "the report does not hold both shards"

set +e
"$stap_eval" tamp --out "$out" --shard 2/2 >"$out.log" 2>&1; status=$?
[ "$status" -eq 2 ] || { cat "$out.log"; fail "--shard 2/2 should exit 2, got $status"; }
"$stap_eval" tamp --out "$out" --problems no_such_problem >"$out.log" 2>&1; status=$?
[ "$status" -ne 0 ] && grep -q 'no_such_problem' "$out.log" || { cat "$out.log"; fail "an unknown problem was not named"; }
echo "stap_eval tamp smoke test passed"
