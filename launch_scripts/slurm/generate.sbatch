#!/usr/bin/env bash
#SBATCH --job-name=stap_data_generate
#SBATCH --cpus-per-task=1
#SBATCH --output=%x_%A_%a.out
# One dataset shard per array task: task i is shard FIRST + (i mod K) of primitive PRIMITIVES[i / K]
# (`stap_data generate P --shards s:s+1`, resumable and atomic per shard).
#
#   sbatch --array=0-$((4*K-1)) generate.sbatch DATA FIRST K pick,place,pull,push [stap_data generate options]
. "$STAP_ROOT/launch_scripts/slurm/common.sh"
[ $# -ge 4 ] || job_die "usage: generate.sbatch DATA FIRST K PRIMITIVES [stap_data generate options]"
data=$1 first=$2 k=$3; IFS=, read -r -a primitives <<< "$4"; shift 4
i=${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch --array=0-N)}
p=${primitives[$(( i / k ))]:?array task $i is past ${#primitives[@]} primitives x $k shards}
s=$(( first + i % k ))
job_log "generate $p shard $s into $data/$p"
exec stap_data generate "$p" --out "$data" --shards "$s:$(( s + 1 ))" --workers 1 --quiet "$@"
