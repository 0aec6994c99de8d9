#!/usr/bin/env bash
# GNU parallel over evaluation shards (launch_scripts/parallel_eval.sh, through --sshlogin ":" = this machine):
# 3 shards merged equal `stap_eval run` on the same work (timing columns aside); a re-run resumes from the job
# log without running a shard again.
set -euo pipefail
stap_eval="$1"
out="$2"
models="$3"
root="$4"  # the workspace (launch_scripts/)
rm -rf "$out" && mkdir -p "$out" && cd "$out"
fail() { echo "FAILED: $*"; exit 1; }
command -v parallel >/dev/null || fail "GNU parallel is not installed (launch_scripts/setup.sh installs it)"
work=(--tasks hook_reach_1,rearrangement_push_1 --methods greedy --preset cpu --models "$models")
rows() { cut -d, -f1-9,11-15,17 "$1"; }

"$stap_eval" run --out local "${work[@]}" --instances 5 --workers 2 --quiet > local.log 2>&1 \
  || { cat local.log; fail "stap_eval run"; }
"$root/launch_scripts/parallel_eval.sh" peval 0 5 2 -j 2 --sshlogin 2/: -- "${work[@]}" > peval.log 2>&1 \
  || { cat peval.log; fail "parallel_eval.sh"; }
[ "$(tail -n +2 peval/joblog | wc -l)" -eq 3 ] || { cat peval/joblog; fail "the job log should list 3 shards"; }
diff <(rows local/episodes.csv) <(rows peval/merged/episodes.csv) || fail "parallel shards differ from stap_eval run"
diff <(cut -d, -f1-8,11- local/summary.csv) <(cut -d, -f1-8,11- peval/merged/summary.csv) || fail "summaries differ"
marker=$(stat -c %Y.%s peval/shards/shard_0001/shard.json)
"$root/launch_scripts/parallel_eval.sh" peval 0 5 2 -j 2 --sshlogin 2/: -- "${work[@]}" > again.log 2>&1 \
  || { cat again.log; fail "parallel_eval.sh re-run"; }
[ "$(tail -n +2 peval/joblog | wc -l)" -eq 3 ] || { cat peval/joblog; fail "--resume ran shards again"; }
[ "$(stat -c %Y.%s peval/shards/shard_0001/shard.json)" = "$marker" ] || fail "a complete shard was rewritten"
echo "GNU parallel evaluation test passed"
