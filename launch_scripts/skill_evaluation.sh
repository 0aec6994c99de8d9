#!/usr/bin/env bash
# Both skill libraries on the same held-out episodes (`stap_data evaluate`): every primitive on the dataset
# distribution and on the SAC training distribution, then the table (`stap_data evaluation-report`).
#
#   launch_scripts/skill_evaluation.sh [PRIMITIVE...]
#
# Settings (environment): STAP_SKILL_EVAL_DIR (default out/skill_evaluation: episode rows and results), then
# the table and the per-run JSON summaries are copied to models/evaluation/skills/ (STAP_SKILL_EVAL_PUBLISH=0
# keeps them in the run directory only), STAP_SKILL_EVAL_EPISODES (1000), STAP_SKILL_EVAL_SEARCH (100 searched
# actions), STAP_SKILL_EVAL_WORKERS (2), STAP_SAC_MODELS (models), STAP_DATASET_MODELS (models/dataset).
# Resumable: re-running continues every (primitive, distribution) from its episode rows.
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

primitives=("$@")
[ ${#primitives[@]} -eq 0 ] && primitives=(pick place pull push)
out=${STAP_SKILL_EVAL_DIR:-$STAP_ROOT/out/skill_evaluation}
episodes=${STAP_SKILL_EVAL_EPISODES:-1000}
search=${STAP_SKILL_EVAL_SEARCH:-100}
workers=${STAP_SKILL_EVAL_WORKERS:-2}
sac=${STAP_SAC_MODELS:-$STAP_ROOT/models}
dataset=${STAP_DATASET_MODELS:-$STAP_ROOT/models/dataset}
start=$(date +%s)
for p in "${primitives[@]}"; do
  for distribution in dataset training; do
    log "$p on the $distribution distribution: $episodes episodes, up to $search searched actions -> $out"
    stap_data evaluate "$p" --library sac="$sac" --library dataset="$dataset" --distribution "$distribution" \
      --episodes "$episodes" --search-actions "$search" --workers "$workers" --out "$out" \
      || die "stap_data evaluate $p --distribution $distribution failed (re-run to resume)"
  done
done
stap_data evaluation-report "$out" --command "launch_scripts/skill_evaluation.sh"
if [ "${STAP_SKILL_EVAL_PUBLISH:-1}" = 1 ]; then
  mkdir -p "$STAP_ROOT/models/evaluation/skills"
  cp "$out"/*.json "$out"/skills.md "$STAP_ROOT/models/evaluation/skills/"
fi
log "done in $(( ($(date +%s) - start) / 60 )) min: $out/skills.md"
