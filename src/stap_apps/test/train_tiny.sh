#!/usr/bin/env bash
# stap_train on a tiny configuration (small networks, a few hundred steps): it trains, tests on held-out
# episodes, installs the model with its manifest, and a second run of the same command resumes instead of
# starting over. Then the rest of the library on a tiny run with the library's network sizes: the dynamics
# model, the critic ensemble and its OOD figure in the ensemble manifest (also alone, --evaluate-only).
#   train_tiny.sh STAP_TRAIN OUTDIR
set -euo pipefail
stap_train=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
args=(skill pick --out "$out/run" --models "$out/models" --steps 300 --warmup 100 --batch 32 --eval-every 100
      --eval-episodes 10 --checkpoint-every 100 --test-episodes 20 --threads 1
      --set "sac.actor_hidden_sizes=[32, 32]" --set "sac.critic_hidden_sizes=[32, 32]" --set sac.log_every=50)

"$stap_train" "${args[@]}" --steps 200 > "$out/first.txt" 2> "$out/first.err"
grep -q "skill pick: 200 steps, 300 episodes" "$out/first.txt" || { cat "$out/first.txt" "$out/first.err"; exit 1; }

# The same command with more steps continues the run from its last checkpoint.
"$stap_train" "${args[@]}" > "$out/second.txt" 2> "$out/second.err"
grep -q "resuming $out/run at step 200" "$out/second.err" || { cat "$out/second.err"; exit 1; }
grep -q "skill pick: 300 steps, 400 episodes" "$out/second.txt" || { cat "$out/second.txt"; exit 1; }
grep -q "test (20 held-out episodes): deterministic success" "$out/second.txt" || { cat "$out/second.txt"; exit 1; }

for f in run/checkpoint.safetensors run/train.csv run/eval.csv run/curves.png run/replay.safetensors \
         models/pick/sac.safetensors models/pick/sac.json models/pick/curves.png models/pick/config.yaml; do
  [ -s "$out/$f" ] || { echo "missing $f"; exit 1; }
done
# The manifest records the held-out figures, the deviations from the reference and the wall time.
for key in '"planner_like"' '"auroc"' '"ece"' '"deviations_from_reference"' '"wall_seconds"' '"batch_size"'; do
  grep -q "$key" "$out/models/pick/sac.json" || { echo "manifest lacks $key"; exit 1; }
done
# A changed configuration is refused rather than silently mixed into the run.
if "$stap_train" "${args[@]}" --batch 16 > /dev/null 2> "$out/refused.err"; then
  echo "a different batch size resumed"; exit 1
fi
grep -q "'batch_size' is 32 in the checkpoint, 16 now" "$out/refused.err" || { cat "$out/refused.err"; exit 1; }

# The skill library (nn::SkillLibrary, which the OOD figure loads) expects its 256 x 256 networks.
lib="$out/lib"
"$stap_train" skill pick --out "$lib/run" --models "$lib/models" --steps 200 --warmup 100 --batch 32 --eval-every 100 \
  --eval-episodes 10 --checkpoint-every 100 --test-episodes 10 --threads 1 --quiet > "$lib.skill.txt" 2>&1 \
  || { cat "$lib.skill.txt"; exit 1; }
"$stap_train" dynamics pick --replay "$lib/run/replay.safetensors" --out "$lib/run/dynamics" --models "$lib/models" \
  --steps 100 --threads 1 --quiet > "$lib.dynamics.txt" 2>&1 || { cat "$lib.dynamics.txt"; exit 1; }
ensemble=(uncertainty pick --method ensemble --replay "$lib/run/replay.safetensors" --out "$lib/run/ensemble"
          --models "$lib/models" --steps 100 --members 2 --samples 2000 --threads 1 --quiet)
"$stap_train" "${ensemble[@]}" --ood-episodes 30 > "$lib.ensemble.txt" 2>&1 || { cat "$lib.ensemble.txt"; exit 1; }
grep -q "ensemble pick: 2 members installed" "$lib.ensemble.txt" || { cat "$lib.ensemble.txt"; exit 1; }
grep -q "ensemble pick: OOD AUROC .* over 30 scenes, OOD .* over 30 scenes" "$lib.ensemble.txt" \
  || { cat "$lib.ensemble.txt"; exit 1; }
manifest="$lib/models/pick/ensemble.json"
for key in '"ood_auroc"' '"in_distribution_std_median"' '"ood_std_median"' '"in_distribution_episodes": 30' \
           '"ood_episodes": 30' '"ood_task": "ood_pick"' '"pick a tipped box"'; do
  grep -q "$key" "$manifest" || { echo "ensemble manifest lacks $key"; cat "$manifest"; exit 1; }
done
# --evaluate-only measures the installed ensemble again without touching its weights.
cp "$lib/models/pick/ensemble.safetensors" "$lib.weights"
"$stap_train" uncertainty pick --method ensemble --models "$lib/models" --evaluate-only --ood-episodes 20 --quiet \
  > "$lib.evaluate.txt" 2>&1 || { cat "$lib.evaluate.txt"; exit 1; }
cmp -s "$lib.weights" "$lib/models/pick/ensemble.safetensors" || { echo "--evaluate-only changed the weights"; exit 1; }
grep -q '"ood_episodes": 20' "$manifest" || { echo "--evaluate-only did not record its figure"; exit 1; }
# SCOD: the calibration subset is drawn into the library, the factors fitted into the cache (outside it), then
# read back from the cache by the next run.
scod=(uncertainty pick --method scod --models "$lib/models" --cache "$lib/scod_cache" --samples 400 --ood-episodes 20
      --quiet)
"$stap_train" "${scod[@]}" > "$lib.scod.txt" 2>&1 || { cat "$lib.scod.txt"; exit 1; }
for line in "calibration subset of 400 rows written to $lib/models/pick/scod_calibration.safetensors" \
            "2 heads' factors fitted into $lib/scod_cache/pick-" "scod pick: OOD AUROC .* over 20 scenes"; do
  grep -q "$line" "$lib.scod.txt" || { echo "scod output lacks: $line"; cat "$lib.scod.txt"; exit 1; }
done
"$stap_train" "${scod[@]}" --no-ood > "$lib.scod2.txt" 2>&1 || { cat "$lib.scod2.txt"; exit 1; }
grep -q "2 heads' factors read from $lib/scod_cache/pick-" "$lib.scod2.txt" || { cat "$lib.scod2.txt"; exit 1; }
if grep -q "calibration subset" "$lib.scod2.txt"; then echo "the second scod run redrew the subset"; exit 1; fi
echo "ok"
