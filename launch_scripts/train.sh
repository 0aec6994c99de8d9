#!/usr/bin/env bash
# Trains the shipped skill library, skill after skill, in three stages per skill:
#   1. skill:       `stap_train skill SKILL` — the SAC policy and Q-functions, tested on held-out episodes and
#                   installed into models/<skill>/sac.* with the manifest, curves and config;
#   2. dynamics:    `stap_train dynamics SKILL` — the dynamics model, trained on the successful transitions of
#                   the skill's replay buffer, installed as models/<skill>/dynamics.*;
#   3. uncertainty: `stap_train uncertainty SKILL --method ensemble` — the critic ensemble, installed as
#                   models/<skill>/ensemble.*, with its OOD figure (AUROC of the ensemble's Q std between
#                   held-out and config/tasks/ood/ood_<skill>.yaml scenes) in the manifest's metrics.
#
#   launch_scripts/train.sh [SKILL...] [-- stap_train skill options...]
#   launch_scripts/train.sh --pipeline dataset [PRIMITIVE...]   (the dataset pipeline: dataset_pipeline.sh)
#
# Examples: launch_scripts/train.sh                        (all four skills, the shipped configuration)
#           launch_scripts/train.sh pull push              (only these)
#           launch_scripts/train.sh -- --threads 1         (options passed to every `stap_train skill`)
#           nohup launch_scripts/train.sh > train.log 2>&1 &
# Resumable: run directories live in $STAP_TRAIN_DIR (default out/train): <skill>/ (SAC and its replay buffer),
# <skill>/dynamics/ and <skill>/ensemble/. Re-running the same command after a kill continues every stage from
# its last checkpoint; a finished stage is not trained again (the skill is only re-tested, the dynamics model
# and the ensemble are re-evaluated and re-installed).
# Steps: STAP_TRAIN_STEPS_<SKILL> for the SAC stage (the reference picked its checkpoints at pick 100k,
# place 200k, pull 150k, push 150k), e.g. STAP_TRAIN_STEPS_PLACE=120000; STAP_DYNAMICS_STEPS (default 20000)
# and STAP_ENSEMBLE_STEPS (default 10000, per member) for the other stages, as the shipped models were trained;
# changing them continues a run. STAP_STAGES (default "skill dynamics uncertainty") selects stages;
# STAP_MODELS_DIR (default models/) is where the library is installed; STAP_DYNAMICS_ARGS and
# STAP_ENSEMBLE_ARGS add options to those stages (e.g. STAP_ENSEMBLE_ARGS="--members 2 --ood-episodes 100").
set -euo pipefail
if [ "${1:-}" = "--pipeline" ]; then
  case "${2:-}" in
    dataset) shift 2; exec "$(dirname "$0")/dataset_pipeline.sh" "$@" ;;
    sac) shift 2 ;;
    *) echo "[train.sh] error: --pipeline takes 'sac' (default) or 'dataset'" >&2; exit 2 ;;
  esac
fi
. "$(dirname "$0")/common.sh"
stap_source_workspace

skills=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do skills+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
[ ${#skills[@]} -eq 0 ] && skills=(pick place pull push)

# The reference's checkpoint selection (scripts/debug/select_checkpoints.py, reference §5.1).
declare -A default_steps=([pick]=100000 [place]=200000 [pull]=150000 [push]=150000)
out_root=${STAP_TRAIN_DIR:-$STAP_ROOT/out/train}
models=${STAP_MODELS_DIR:-$STAP_ROOT/models}
stage_list=${STAP_STAGES:-skill dynamics uncertainty}
stages=" $stage_list "
dynamics_steps=${STAP_DYNAMICS_STEPS:-20000}
ensemble_steps=${STAP_ENSEMBLE_STEPS:-10000}
read -r -a dynamics_args <<< "${STAP_DYNAMICS_ARGS:-}"
read -r -a ensemble_args <<< "${STAP_ENSEMBLE_ARGS:-}"
for stage in $stages; do
  case "$stage" in skill|dynamics|uncertainty) ;; *) die "unknown stage '$stage' (skill, dynamics, uncertainty)";; esac
done
start=$(date +%s)
for skill in "${skills[@]}"; do
  [ -n "${default_steps[$skill]:-}" ] || die "unknown skill '$skill' (pick, place, pull, push)"
  run="$out_root/$skill"
  if [[ $stages == *" skill "* ]]; then
    var="STAP_TRAIN_STEPS_${skill^^}"
    steps=${!var:-${default_steps[$skill]}}
    log "training $skill: $steps steps, run directory $run"
    stap_train skill "$skill" --steps "$steps" --out "$run" --models "$models" "$@" \
      || die "stap_train skill $skill failed (re-run this script to resume)"
  fi
  if [[ $stages == *" dynamics "* ]]; then
    log "dynamics of $skill: $dynamics_steps steps, run directory $run/dynamics"
    stap_train dynamics "$skill" --steps "$dynamics_steps" --replay "$run/replay.safetensors" --out "$run/dynamics" \
      --models "$models" "${dynamics_args[@]}" \
      || die "stap_train dynamics $skill failed (re-run this script to resume)"
  fi
  if [[ $stages == *" uncertainty "* ]]; then
    log "critic ensemble of $skill: $ensemble_steps steps per member, run directory $run/ensemble"
    stap_train uncertainty "$skill" --method ensemble --steps "$ensemble_steps" --replay "$run/replay.safetensors" \
      --out "$run/ensemble" --models "$models" "${ensemble_args[@]}" \
      || die "stap_train uncertainty $skill failed (re-run this script to resume)"
  fi
done
log "done: ${skills[*]} ($stage_list) in $(( ($(date +%s) - start) / 60 )) min; models in $models"
