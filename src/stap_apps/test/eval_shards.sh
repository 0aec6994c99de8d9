#!/usr/bin/env bash
# Evaluation shards: 2 shards + merge give the rows and summary of `stap_eval run` on the same work (timing
# columns aside); a finished shard is not redone; two runs of one shard at once leave one complete shard; merge
# names a corrupt, an incomplete, a missing shard and a gap in the grid.
set -euo pipefail
stap_eval="$1"
out="$2"
export STAP_MODELS_DIR="$3"  # the shipped library
rm -rf "$out" && mkdir -p "$out" && cd "$out"
fail() { echo "FAILED: $*"; exit 1; }
work=(--tasks hook_reach_1,rearrangement_push_1 --methods greedy --preset cpu --quiet)
# Rows without first_plan_time_s (10) and wall_time_s (16); summaries without the plan times (9, 10).
rows() { cut -d, -f1-9,11-15,17 "$1"; }
summary() { cut -d, -f1-8,11- "$1"; }

"$stap_eval" run --out run "${work[@]}" --instances 4 --workers 2 --shard-size 2 > run.log 2>&1 \
  || { cat run.log; fail "stap_eval run exited non-zero"; }
"$stap_eval" shard --out s0 "${work[@]}" --instances 2 --first-instance 0 > s0.log 2>&1 || { cat s0.log; fail "shard 0"; }
"$stap_eval" shard --out s1 "${work[@]}" --instances 2 --first-instance 2 > s1.log 2>&1 || { cat s1.log; fail "shard 1"; }
"$stap_eval" merge s0 s1 --out merged > merge.log 2>&1 || { cat merge.log; fail "merge of two good shards"; }
[ "$(grep -vc '^task,' merged/episodes.csv)" -eq 8 ] || fail "merged/episodes.csv should hold 8 rows"
diff <(rows run/episodes.csv) <(rows merged/episodes.csv) || fail "merged rows differ from stap_eval run's"
diff <(summary run/summary.csv) <(summary merged/summary.csv) || fail "merged summary differs from stap_eval run's"
for f in summary.md task_success.png subgoal_completion.png; do [ -s "merged/$f" ] || fail "merge wrote no $f"; done
# Canonical order: sorted by task, method, instance.
diff <(tail -n +2 merged/episodes.csv | cut -d, -f1-3) <(tail -n +2 merged/episodes.csv | cut -d, -f1-3 | sort -t, -k1,1 -k2,2 -k3,3n) \
  || fail "merged rows are not sorted by (task, method, instance)"

# Idempotent: a complete shard is not redone (its files are untouched).
before=$(stat -c %Y.%s s0/episodes.csv s0/shard.json)
"$stap_eval" shard --out s0 "${work[@]}" --instances 2 | tee again.log
grep -q "is complete (4 rows): nothing to do" again.log || fail "a complete shard was run again"
[ "$(stat -c %Y.%s s0/episodes.csv s0/shard.json)" = "$before" ] || fail "a complete shard's files changed"
# The same directory with other work is refused.
if "$stap_eval" shard --out s0 "${work[@]}" --instances 3 > other.log 2>&1; then fail "other work into s0 accepted"; fi
grep -q "already holds other work" other.log || { cat other.log; fail "other work: wrong message"; }

# Two runs of one shard at once: both succeed, one complete shard remains, no staging directory is left.
"$stap_eval" shard --out twice "${work[@]}" --instances 2 --first-instance 2 > twice1.log 2>&1 & p1=$!
"$stap_eval" shard --out twice "${work[@]}" --instances 2 --first-instance 2 > twice2.log 2>&1 & p2=$!
wait "$p1" || { cat twice1.log; fail "first concurrent run failed"; }
wait "$p2" || { cat twice2.log; fail "second concurrent run failed"; }
diff <(rows twice/episodes.csv) <(rows s1/episodes.csv) || fail "the concurrently run shard differs from s1"
[ -z "$(ls -A | grep '^\.twice' || true)" ] || fail "a staging directory was left: $(ls -A)"
"$stap_eval" merge s0 twice --out merged_twice > /dev/null || fail "the concurrently run shard does not merge"

# Bad shards are named, and nothing is merged.
cp -r s1 corrupt && sed -i '2s/,greedy,/,greedy ,/' corrupt/episodes.csv
mkdir incomplete && cp s1/episodes.csv incomplete/
expect_refusal() {  # expect_refusal PATTERN SHARD...
  local pattern="$1"; shift
  if "$stap_eval" merge "$@" --out refused > refused.log 2>&1; then cat refused.log; fail "merge of $* accepted"; fi
  grep -q -- "$pattern" refused.log || { cat refused.log; fail "merge of $*: expected '$pattern'"; }
  [ ! -e refused/episodes.csv ] || fail "a refused merge wrote episodes.csv"
}
expect_refusal "shard corrupt is corrupt: episodes.csv has" s0 corrupt
expect_refusal "shard incomplete is incomplete: no shard.json" s0 incomplete
expect_refusal "shard gone is missing" s0 gone
expect_refusal "in two shards: s1 and twice" s0 s1 twice
"$stap_eval" shard --out s2/ "${work[@]}" --instances 2 --first-instance 4 > s2.log 2>&1 || { cat s2.log; fail "shard 2"; }
expect_refusal "no shard holds hook_reach_1/greedy instances 2-3 (a shard is missing)" s0 s2
"$stap_eval" merge s0 s2 --out gaps --allow-gaps > /dev/null || fail "--allow-gaps refused a gap"

# stap_eval run resumes over its shards.
"$stap_eval" run --out run "${work[@]}" --instances 4 --workers 2 --shard-size 2 | tee resume.log
grep -q '^stap_eval: 0 episodes to run (8 already' resume.log || fail "run did not resume from its shards"
echo "stap_eval shards test passed"
