#!/usr/bin/env bash
#SBATCH --job-name=stap_eval_merge
#SBATCH --cpus-per-task=1
#SBATCH --output=%x_%j.out
# Merges the SHARDS shards of eval_shard.sbatch (WORK/shards/shard_0000 ...) into WORK/merged: every shard is named
# on the command line, so one that is missing, incomplete or corrupt is named by stap_eval merge (exit 1).
#
#   sbatch --dependency=afterok:<array job> eval_merge.sbatch WORK SHARDS [stap_eval merge options]
. "$STAP_ROOT/launch_scripts/slurm/common.sh"
[ $# -ge 2 ] || job_die "usage: eval_merge.sbatch WORK SHARDS [stap_eval merge options]"
work=$1 count=$2; shift 2
shards=()
for (( i = 0; i < count; ++i )); do shards+=("$(printf '%s/shards/shard_%04d' "$work" "$i")"); done
exec stap_eval merge "${shards[@]}" --out "$work/merged" "$@"
