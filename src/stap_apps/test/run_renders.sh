#!/usr/bin/env bash
# stap_sim run on Hook Reach 1 with heuristic actions must print every step and write one PNG per executed step
# (plus the initial scene and the overview).
set -euo pipefail
stap_sim="$1"
out="$2"
rm -rf "$out"
log="$("$stap_sim" run --task hook_reach_1 --seed 3 --actions heuristic --render "$out")"
echo "$log"
steps=$(grep -c '^  [0-9]/4 ' <<<"$log")
[ "$steps" -ge 1 ] || { echo "FAILED: no step was printed"; exit 1; }
pngs=$(find "$out" -name 'hook_reach_1_seed3_[0-9]*.png' | wc -l)
[ "$pngs" -eq $((steps + 1)) ] || { echo "FAILED: $pngs step PNGs for $steps executed steps (+1 initial)"; exit 1; }
[ -s "$out/hook_reach_1_seed3_overview.png" ] || { echo "FAILED: no overview"; exit 1; }
grep -q '^task success: ' <<<"$log" || { echo "FAILED: no summary"; exit 1; }
echo "run renders test passed ($steps steps)"
