#!/usr/bin/env bash
#SBATCH --job-name=stap_train
#SBATCH --cpus-per-task=2
#SBATCH --output=%x_%A_%a.out
# One training job per (primitive, stage): array task i trains PRIMITIVES[i] for STAGE (critic, actor or dynamics)
# from the dataset in DATA, with run directories RUNS/<primitive>/<stage> (resumable) and the result installed into
# MODELS, as launch_scripts/dataset_pipeline.sh does. The actor needs its primitive's critic (submit.sh makes
# the actor array depend on the critic array index by index: --dependency=aftercorr).
#
#   sbatch --array=0-3 train.sbatch STAGE DATA RUNS MODELS pick,place,pull,push [stap_train options]
. "$STAP_ROOT/launch_scripts/slurm/common.sh"
[ $# -ge 5 ] || job_die "usage: train.sbatch critic|actor|dynamics DATA RUNS MODELS PRIMITIVES [stap_train options]"
stage=$1 data=$2 runs=$3 models=$4; IFS=, read -r -a primitives <<< "$5"; shift 5
i=${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch --array=0-N)}
p=${primitives[$i]:?array task $i is past the ${#primitives[@]} primitives}
run="$runs/$p"
threads=${SLURM_CPUS_PER_TASK:-2}
job_log "$stage of $p: run directory $run/$stage, models $models"
mkdir -p "$models"
case "$stage" in
  critic) exec stap_train critic "$p" --data "$data" --out "$run/critic" --models "$models" --threads "$threads" "$@" ;;
  actor) exec stap_train actor "$p" --data "$data" --critic "$run/critic/critic" --out "$run/actor" \
           --models "$models" --threads "$threads" "$@" ;;
  dynamics) exec stap_train dynamics "$p" --data "$data" --out "$run/dynamics" --models "$models" \
              --threads "$threads" "$@" ;;
  *) job_die "unknown stage '$stage' (critic, actor, dynamics)" ;;
esac
