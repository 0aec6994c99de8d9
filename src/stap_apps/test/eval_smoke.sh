#!/usr/bin/env bash
# stap_eval on a tiny evaluation: runs, writes one row per episode and the report, resumes without re-running,
# and refuses bad usage.
set -euo pipefail
stap_eval="$1"
out="$2"
export STAP_MODELS_DIR="$3"  # the shipped library
rm -rf "$out"
fail() { echo "FAILED: $*"; exit 1; }

"$stap_eval" run --out "$out" --tasks hook_reach_1 --methods greedy,policy_cem --instances 2 --workers 2 --quiet \
  > "$out.log" 2>&1 || { cat "$out.log"; fail "stap_eval run exited non-zero"; }
cat "$out.log"
rows=$(cat "$out"/episodes*.csv | grep -vc '^task,')
[ "$rows" -eq 4 ] || fail "expected 4 episode rows, got $rows"
grep -q '^hook_reach_1,policy_cem,1,1,4,' "$out"/episodes*.csv || fail "no row for instance 1 of policy_cem"
for f in summary.csv summary.md task_success.png subgoal_completion.png; do
  [ -s "$out/$f" ] || fail "missing $f"
done
grep -q '| hook_reach_1 | greedy | 2 |' "$out/summary.md" || fail "summary.md lacks the greedy row"

# Resume: nothing left to run; one more instance runs only that one.
"$stap_eval" run --out "$out" --tasks hook_reach_1 --methods greedy,policy_cem --instances 2 --quiet | tee "$out.log"
grep -q '^stap_eval: 0 episodes to run (4 already' "$out.log" || fail "the second run did not resume"
"$stap_eval" run --out "$out" --tasks hook_reach_1 --methods greedy --instances 3 --workers 1 --quiet | tee "$out.log"
grep -q '^stap_eval: 1 episodes to run' "$out.log" || fail "the third run should add exactly one episode"

# Bad usage is refused before anything runs (status 2).
set +e
"$stap_eval" run --out "$out" --methods teleport > "$out.log" 2>&1; status=$?
set -e
[ "$status" -eq 2 ] || fail "an unknown method must give status 2, got $status"
grep -q -- "--methods: .*teleport" "$out.log" || { cat "$out.log"; fail "the message must name the option and the method"; }
echo "stap_eval smoke test passed"
