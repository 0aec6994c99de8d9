#!/usr/bin/env bash
#SBATCH --job-name=stap_eval_shard
#SBATCH --cpus-per-task=1
#SBATCH --output=%x_%A_%a.out
# One evaluation shard per array task: task i runs instances FIRST + i*PER ... (at most PER, none past TOTAL) of
# every task and method, into WORK/shards/shard_<i> (stap_eval shard: idempotent, installed atomically).
#
#   sbatch --array=0-3 eval_shard.sbatch WORK FIRST TOTAL PER [stap_eval shard options: --tasks, --methods, ...]
. "$STAP_ROOT/launch_scripts/slurm/common.sh"
[ $# -ge 4 ] || job_die "usage: eval_shard.sbatch WORK FIRST TOTAL PER [stap_eval shard options]"
work=$1 first=$2 total=$3 per=$4; shift 4
i=${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch --array=0-N)}
offset=$(( i * per ))
[ "$offset" -lt "$total" ] || { job_log "shard $i is past the $total instances: nothing to do"; exit 0; }
count=$(( total - offset < per ? total - offset : per ))
shard=$(printf '%s/shards/shard_%04d' "$work" "$i")
job_log "shard $i: instances $(( first + offset ))-$(( first + offset + count - 1 )) into $shard"
exec stap_eval shard --out "$shard" --first-instance $(( first + offset )) --instances "$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet "$@"
