#!/usr/bin/env bash
# The evaluation as shards over GNU parallel, on this machine or over ssh on a few (ad-hoc runs without a
# scheduler); the shards are those of launch_scripts/slurm/eval_shard.sbatch, then `stap_eval merge`.
#
#   launch_scripts/parallel_eval.sh WORK FIRST TOTAL PER [parallel options] -- [stap_eval shard options]
#   e.g. launch_scripts/parallel_eval.sh out/peval 0 100 10 --sshlogin 2/:,2/lab-node1 -- --tasks all --methods greedy
#
# Shard i (instances FIRST + i*PER ..., at most PER) goes to WORK/shards/shard_<i>; the job log is WORK/joblog and
# --resume skips the shards it records as done (and stap_eval shard skips complete shards anyway), so re-running
# the same command resumes. With --sshlogin the hosts need the same workspace path and a shared WORK (NFS).
# Options before `--` go to parallel (default -j of the CPU count, --sshlogin ":" = this machine).
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace
[ $# -ge 4 ] || die "usage: parallel_eval.sh WORK FIRST TOTAL PER [parallel options] -- [stap_eval shard options]"
work=$1 first=$2 total=$3 per=$4; shift 4
parallel_args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do parallel_args+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
command -v parallel >/dev/null || die "GNU parallel is not installed (launch_scripts/setup.sh installs it)"
mkdir -p "$work/shards"
work=$(cd "$work" && pwd)
count=$(( (total + per - 1) / per ))
# One line per shard: index, first instance, instance count.
for (( i = 0; i < count; ++i )); do
  n=$(( total - i * per < per ? total - i * per : per ))
  printf '%04d %d %d\n' "$i" $(( first + i * per )) "$n"
done > "$work/shards.txt"
log "$count shards of up to $per instances into $work/shards (job log $work/joblog)"
# shellcheck disable=SC2016
parallel --colsep ' ' --joblog "$work/joblog" --resume --halt never "${parallel_args[@]}" \
  "source $(printf '%q' "$STAP_ROOT")/install/setup.bash && stap_eval shard --out $(printf '%q' "$work")/shards/shard_{1} \
  --first-instance {2} --instances {3} --quiet $(printf '%q ' "$@")" :::: "$work/shards.txt" \
  || die "some shards failed (see $work/joblog); re-run the same command to resume"
shards=()
for (( i = 0; i < count; ++i )); do shards+=("$(printf '%s/shards/shard_%04d' "$work" "$i")"); done
stap_eval merge "${shards[@]}" --out "$work/merged"
