#!/usr/bin/env bash
# Trains the shipped skill library: SAC policies and Q-functions for pick, place, pull and push, one after the
# other, each tested on held-out episodes and installed into models/<skill>/ with its manifest.
#
#   launch_scripts/train.sh [SKILL...] [-- stap_train options...]
#
# Examples: launch_scripts/train.sh                        (all four skills, the shipped configuration)
#           launch_scripts/train.sh pull push              (only these)
#           launch_scripts/train.sh -- --threads 1         (options passed to every `stap_train skill`)
#           nohup launch_scripts/train.sh > train.log 2>&1 &
# Resumable: run directories live in $STAP_TRAIN_DIR (default out/train/<skill>); re-running the same command
# after a kill continues every skill from its last checkpoint, and a finished skill is only re-tested.
# Steps per skill (the reference picked its checkpoints at pick 100k, place 200k, pull 150k, push 150k) can be
# changed with STAP_TRAIN_STEPS_<SKILL>, e.g. STAP_TRAIN_STEPS_PLACE=120000; changing them continues a run.
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

skills=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do skills+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
[ ${#skills[@]} -eq 0 ] && skills=(pick place pull push)

# The reference's checkpoint selection (scripts/debug/select_checkpoints.py, reference §5.1).
declare -A default_steps=([pick]=100000 [place]=200000 [pull]=150000 [push]=150000)
out_root=${STAP_TRAIN_DIR:-$STAP_ROOT/out/train}
start=$(date +%s)
for skill in "${skills[@]}"; do
  [ -n "${default_steps[$skill]:-}" ] || die "unknown skill '$skill' (pick, place, pull, push)"
  var="STAP_TRAIN_STEPS_${skill^^}"
  steps=${!var:-${default_steps[$skill]}}
  log "training $skill: $steps steps, run directory $out_root/$skill"
  stap_train skill "$skill" --steps "$steps" --out "$out_root/$skill" --models "$STAP_ROOT/models" "$@" \
    || die "stap_train skill $skill failed (re-run this script to resume)"
done
log "done: ${skills[*]} in $(( ($(date +%s) - start) / 60 )) min; models in $STAP_ROOT/models"
