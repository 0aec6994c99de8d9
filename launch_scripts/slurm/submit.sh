#!/usr/bin/env bash
# Submits the batch work of the project to SLURM as array jobs chained with --dependency: dataset generation
# (one task per (primitive, shard)), training (one task per primitive for each of critic, actor, dynamics),
# the evaluation (one task per shard of instances) and its merge.
#
#   launch_scripts/slurm/submit.sh --work DIR [options] [-- stap_eval shard options (--tasks, --methods, --preset)]
#
#   --work DIR            everything goes below DIR: data/, runs/, models/, eval/ (shards/, merged/), logs/
#   --stages LIST         of generate,critic,actor,dynamics,eval (default: all five)
#   --primitives LIST     default pick,place,pull,push
#   --shards K            dataset shards per primitive (default 6), from --first-shard S (default 0)
#   --instances N         evaluation instances (default 100), from --first-instance F (default 0),
#   --per-shard P         P instances per evaluation shard (default 10): ceil(N/P) array tasks
#   --models DIR          library to evaluate (default: DIR/models when a training stage runs, else $STAP_MODELS_DIR
#                         or the workspace's models/)
#   --generate-args, --train-args, --dynamics-args "..."  extra options (word-split) of stap_data generate, of
#                         stap_train critic and actor, of stap_train dynamics
#   --sbatch-args "..."   extra sbatch options for every job (--partition, --account, --time, ...)
#   --dry-run             print the sbatch commands instead of submitting (job ids shown as <stage>)
#
# Every job is resumable and idempotent (complete shards are not redone), so after a failure re-submit the same
# command. The job ids go to DIR/jobs.txt; the merged evaluation is DIR/eval/merged/.
set -euo pipefail
STAP_ROOT=${STAP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
export STAP_ROOT
here="$STAP_ROOT/launch_scripts/slurm"
die() { echo "[submit.sh] error: $*" >&2; exit 2; }

work="" stages="generate,critic,actor,dynamics,eval" primitives="pick,place,pull,push" shards=6 first_shard=0
instances=100 first_instance=0 per_shard=10 models="" generate_args="" train_args="" dynamics_args="" sbatch_args="" dry=0
while [ $# -gt 0 ]; do
  case "$1" in
    --work) work=$2; shift 2 ;;
    --stages) stages=$2; shift 2 ;;
    --primitives) primitives=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --first-shard) first_shard=$2; shift 2 ;;
    --instances) instances=$2; shift 2 ;;
    --first-instance) first_instance=$2; shift 2 ;;
    --per-shard) per_shard=$2; shift 2 ;;
    --models) models=$2; shift 2 ;;
    --generate-args) generate_args=$2; shift 2 ;;
    --train-args) train_args=$2; shift 2 ;;
    --dynamics-args) dynamics_args=$2; shift 2 ;;
    --sbatch-args) sbatch_args=$2; shift 2 ;;
    --dry-run) dry=1; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
eval_args=("$@")
[ -n "$work" ] || die "--work DIR is required"
for n in "$shards" "$first_shard" "$instances" "$first_instance" "$per_shard"; do
  [[ $n =~ ^[0-9]+$ ]] || die "'$n' is not a non-negative integer"
done
[ "$per_shard" -gt 0 ] && [ "$instances" -gt 0 ] || die "--instances and --per-shard must be positive"
IFS=, read -r -a stage_list <<< "$stages"
for s in "${stage_list[@]}"; do
  case "$s" in generate|critic|actor|dynamics|eval) ;; *) die "unknown stage '$s' (generate, critic, actor, dynamics, eval)" ;; esac
done
has() { [[ ",$stages," == *",$1,"* ]]; }
IFS=, read -r -a prims <<< "$primitives"
n_prims=${#prims[@]}
mkdir -p "$work/logs"
work=$(cd "$work" && pwd)
if [ -z "$models" ]; then
  if has critic || has actor || has dynamics; then models="$work/models"; else models=${STAP_MODELS_DIR:-$STAP_ROOT/models}; fi
fi

# sbatch_job NAME DEPENDENCY ARGS...: submits (or prints) one job; sets $job to its id.
job=""
sbatch_job() {
  local name=$1 dependency=$2; shift 2
  # shellcheck disable=SC2206
  local cmd=(sbatch --parsable --job-name="stap_$name" --chdir="$work/logs" --export=ALL,STAP_ROOT="$STAP_ROOT" $sbatch_args)
  [ -n "$dependency" ] && cmd+=(--dependency="$dependency" --kill-on-invalid-dep=yes)
  cmd+=("$@")
  if [ "$dry" -eq 1 ]; then
    printf '%q ' "${cmd[@]}"; echo
    job="<$name>"
  else
    job=$("${cmd[@]}")
    job=${job%%;*}
    echo "$name $job" >> "$work/jobs.txt"
    echo "[submit.sh] $name: job $job${dependency:+ (after $dependency)}"
  fi
}
[ "$dry" -eq 1 ] || : > "$work/jobs.txt"

gen="" critic="" actor="" dynamics="" evaluation=""
# shellcheck disable=SC2086
if has generate; then
  sbatch_job generate "" --array=0-$(( n_prims * shards - 1 )) "$here/generate.sbatch" \
    "$work/data" "$first_shard" "$shards" "$primitives" $generate_args
  gen=$job
fi
after_gen=${gen:+afterok:$gen}
# shellcheck disable=SC2086
if has critic; then
  sbatch_job critic "$after_gen" --array=0-$(( n_prims - 1 )) "$here/train.sbatch" critic \
    "$work/data" "$work/runs" "$models" "$primitives" $train_args
  critic=$job
fi
# shellcheck disable=SC2086
if has actor; then
  # Index by index: the actor of primitive i starts when the critic of primitive i is done.
  after_critic=$after_gen
  [ -n "$critic" ] && after_critic="aftercorr:$critic"
  sbatch_job actor "$after_critic" --array=0-$(( n_prims - 1 )) \
    "$here/train.sbatch" actor "$work/data" "$work/runs" "$models" "$primitives" $train_args
  actor=$job
fi
# shellcheck disable=SC2086
if has dynamics; then
  sbatch_job dynamics "$after_gen" --array=0-$(( n_prims - 1 )) "$here/train.sbatch" dynamics \
    "$work/data" "$work/runs" "$models" "$primitives" $dynamics_args
  dynamics=$job
fi
if has eval; then
  trained=""
  [ -n "$actor" ] && trained="$actor"
  [ -n "$dynamics" ] && trained="${trained:+$trained:}$dynamics"
  [ -z "$trained" ] && [ -n "$critic" ] && trained="$critic"
  count=$(( (instances + per_shard - 1) / per_shard ))
  sbatch_job eval_shard "${trained:+afterok:$trained}" --array=0-$(( count - 1 )) "$here/eval_shard.sbatch" \
    "$work/eval" "$first_instance" "$instances" "$per_shard" --models "$models" "${eval_args[@]}"
  evaluation=$job
  sbatch_job eval_merge "afterok:$evaluation" "$here/eval_merge.sbatch" "$work/eval" "$count"
fi
[ "$dry" -eq 1 ] || echo "[submit.sh] submitted; job ids in $work/jobs.txt${evaluation:+; the merged evaluation will be $work/eval/merged/}"
