#!/usr/bin/env bash
# The dataset pipeline (`launch_scripts/train.sh --pipeline dataset`), primitive after primitive, in four stages:
#   1. generate: `stap_data generate P` — balanced shards of labelled executions in $STAP_DATA_DIR/P/;
#   2. critic:   `stap_train critic P --data DIR` — the 8-head critic, within a wall-clock budget;
#   3. actor:    `stap_train actor P --data DIR` — the actor against the frozen critic, installed with the critic
#                as $STAP_MODELS_DIR/P/sac.{safetensors,json};
#   4. dynamics: `stap_train dynamics P --data DIR` — the dynamics model on the successful transitions.
#
#   launch_scripts/train.sh --pipeline dataset [PRIMITIVE...]
#
# Resumable: every stage continues from what it has (complete shards are not generated again, the trainers resume
# from their checkpoints). Settings (environment): STAP_DATA_DIR (default out/data), STAP_DATA_SHARDS (shard
# indices A:B, default 0:6: 300k samples of 50k), STAP_DATA_SHARD_SIZE (50000), STAP_DATA_WORKERS (2),
# STAP_DATA_SEED (0), STAP_DATASET_RUNS (run directories, default out/dataset), STAP_MODELS_DIR (default
# models/dataset), STAP_CRITIC_BUDGET (s, 1800), STAP_ACTOR_BUDGET (s, 900), STAP_DYNAMICS_STEPS (100000),
# STAP_STAGES (default "generate critic actor dynamics"), STAP_TRAIN_THREADS (2).
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

primitives=("$@")
[ ${#primitives[@]} -eq 0 ] && primitives=(pick place pull push)
data=${STAP_DATA_DIR:-$STAP_ROOT/out/data}
runs=${STAP_DATASET_RUNS:-$STAP_ROOT/out/dataset}
models=${STAP_MODELS_DIR:-$STAP_ROOT/models/dataset}
shards=${STAP_DATA_SHARDS:-0:6}
shard_size=${STAP_DATA_SHARD_SIZE:-50000}
workers=${STAP_DATA_WORKERS:-2}
seed=${STAP_DATA_SEED:-0}
threads=${STAP_TRAIN_THREADS:-2}
stage_list=${STAP_STAGES:-generate critic actor dynamics}
stages=" $stage_list "
for stage in $stages; do
  case "$stage" in generate|critic|actor|dynamics) ;; *) die "unknown stage '$stage' (generate, critic, actor, dynamics)";; esac
done
start=$(date +%s)
mkdir -p "$models"
for p in "${primitives[@]}"; do
  case "$p" in pick|place|pull|push) ;; *) die "unknown primitive '$p' (pick, place, pull, push)";; esac
  run="$runs/$p"
  if [[ $stages == *" generate "* ]]; then
    log "generating $p: shards $shards of $shard_size samples in $data/$p"
    stap_data generate "$p" --out "$data" --shards "$shards" --shard-size "$shard_size" --workers "$workers" \
      --seed "$seed" || die "stap_data generate $p failed (re-run this script to resume)"
  fi
  if [[ $stages == *" critic "* ]]; then
    log "critic of $p: budget ${STAP_CRITIC_BUDGET:-1800} s, run directory $run/critic"
    stap_train critic "$p" --data "$data" --out "$run/critic" --models "$models" \
      --time-budget "${STAP_CRITIC_BUDGET:-1800}" --threads "$threads" \
      || die "stap_train critic $p failed (re-run this script to resume)"
  fi
  if [[ $stages == *" actor "* ]]; then
    log "actor of $p: budget ${STAP_ACTOR_BUDGET:-900} s, run directory $run/actor"
    stap_train actor "$p" --data "$data" --critic "$run/critic/critic" --out "$run/actor" --models "$models" \
      --time-budget "${STAP_ACTOR_BUDGET:-900}" --threads "$threads" \
      || die "stap_train actor $p failed (re-run this script to resume)"
  fi
  if [[ $stages == *" dynamics "* ]]; then
    log "dynamics of $p: ${STAP_DYNAMICS_STEPS:-100000} steps on the successful transitions, run directory $run/dynamics"
    stap_train dynamics "$p" --data "$data" --steps "${STAP_DYNAMICS_STEPS:-100000}" --out "$run/dynamics" \
      --models "$models" || die "stap_train dynamics $p failed (re-run this script to resume)"
  fi
done
log "done: ${primitives[*]} ($stage_list) in $(( ($(date +%s) - start) / 60 )) min; models in $models"
