#!/usr/bin/env bash
# The dataset pipeline on a tiny configuration: stap_data generates two small shards of Pick over two worker
# processes, a second run resumes (nothing to do), other settings over complete shards are refused, the summary names a corrupt shard and a missing directory,
# then the critic, the actor and the dynamics model train on the shards for a few steps and install a model,
# which `stap_data evaluate` measures on held-out episodes (and resumes).
#   dataset_pipeline_tiny.sh STAP_DATA STAP_TRAIN OUTDIR
set -euo pipefail
stap_data=$1
stap_train=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAILED: $*"; for f in "$out"/*.txt "$out"/*.err; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done; exit 1; }

"$stap_data" generate pick --out "$out/data" --shards 0:2 --shard-size 24 --workers 2 --quiet > "$out/gen.txt" 2> "$out/gen.err" \
  || fail "generate"
grep -q "2 of 2 shards to generate" "$out/gen.txt" || fail "generate did not plan 2 shards"
grep -q "pick: 2 shards, 48 samples" "$out/gen.txt" || fail "summary after generate"
for f in shard_00000.safetensors shard_00000.json shard_00000.calls.json shard_00001.json summary.json; do
  [ -s "$out/data/pick/$f" ] || fail "missing $f"
done
# Determinism: the same shard again, into another directory, has the same tensor bytes.
"$stap_data" generate pick --out "$out/again" --shards 1:2 --shard-size 24 --workers 1 --quiet > /dev/null 2>&1 || fail "again"
cmp "$out/data/pick/shard_00001.safetensors" "$out/again/pick/shard_00001.safetensors" || fail "shard 1 differs"
# Resume: complete shards are not generated again.
"$stap_data" generate pick --out "$out/data" --shards 0:2 --shard-size 24 --quiet > "$out/resume.txt" 2>&1 || fail "resume"
grep -q "0 of 2 shards to generate" "$out/resume.txt" || fail "resume regenerated shards"
# Other settings over complete shards are refused, naming the shard and the setting; the shard is kept.
if "$stap_data" generate pick --out "$out/data" --shards 0:1 --shard-size 24 --set heuristic_noise=0.1 --quiet \
  > "$out/other.txt" 2>&1; then fail "other settings over a complete shard passed"; fi
grep -q "shard_00000.json was generated with other settings (generator.heuristic_noise" "$out/other.txt" \
  || fail "the shard and the setting are not named"
cmp "$out/data/pick/shard_00001.safetensors" "$out/again/pick/shard_00001.safetensors" || fail "a refused run changed a shard"

# Bad input: a missing directory and a corrupt shard are named.
if "$stap_data" summary pick --data "$out/nowhere" > "$out/missing.txt" 2>&1; then fail "a missing directory passed"; fi
grep -q "nowhere" "$out/missing.txt" || fail "the missing directory is not named"
cp -r "$out/again" "$out/corrupt"
printf 'garbage' | dd of="$out/corrupt/pick/shard_00001.safetensors" bs=1 seek=200 conv=notrunc 2> /dev/null
if "$stap_data" summary pick --data "$out/corrupt" --verify > "$out/corrupt.txt" 2>&1; then fail "a corrupt shard passed"; fi
grep -q "shard_00001" "$out/corrupt.txt" || fail "the corrupt shard is not named"

# Training from the shards: a few steps of each stage, installed into a models directory.
"$stap_train" critic pick --data "$out/data" --out "$out/run/critic" --models "$out/models" --time-budget 0 \
  --steps 40 --batch 16 --eval-every 20 --threads 1 --quiet > "$out/critic.txt" 2> "$out/critic.err" || fail "critic"
"$stap_train" actor pick --data "$out/data" --critic "$out/run/critic/critic" --out "$out/run/actor" \
  --models "$out/models" --time-budget 0 --steps 40 --batch 16 --eval-every 20 --threads 1 --quiet \
  > "$out/actor.txt" 2> "$out/actor.err" || fail "actor"
"$stap_train" dynamics pick --data "$out/data" --steps 40 --out "$out/run/dynamics" --models "$out/models" \
  > "$out/dynamics.txt" 2> "$out/dynamics.err" || fail "dynamics"
for f in pick/sac.safetensors pick/sac.json; do [ -s "$out/models/$f" ] || fail "missing model $f"; done

# The trained skill on held-out episodes of the dataset distribution; a second run resumes with nothing to do
# and reports the same figures; a library that does not exist is named.
"$stap_data" evaluate pick --library tiny="$out/models" --episodes 4 --search-actions 3 --workers 2 \
  --out "$out/eval" --quiet > "$out/eval.txt" 2> "$out/eval.err" || fail "evaluate"
grep -q "pick, dataset distribution: 4 held-out episodes" "$out/eval.txt" || fail "evaluate summary"
[ "$(wc -l < "$out/eval/pick_dataset.episodes.csv")" -eq 5 ] || fail "evaluate did not write 4 episode rows"
cp "$out/eval/pick_dataset.episodes.csv" "$out/eval/first.csv"
"$stap_data" evaluate pick --library tiny="$out/models" --episodes 4 --search-actions 3 --out "$out/eval" \
  > "$out/eval2.txt" 2>&1 || fail "evaluate resume"
grep -q "0 of 4 episodes to run" "$out/eval2.txt" || fail "evaluate resume ran episodes again"
cmp "$out/eval/first.csv" "$out/eval/pick_dataset.episodes.csv" || fail "evaluate resume changed the rows"
"$stap_data" evaluation-report "$out/eval" > "$out/report.txt" 2>&1 || fail "evaluation-report"
grep -q "| pick | dataset | 4 |" "$out/eval/skills.md" || fail "evaluation-report has no pick row"
if "$stap_data" evaluate pick --library x="$out/none" --episodes 1 > "$out/eval3.txt" 2>&1; then fail "no library passed"; fi
grep -q "none" "$out/eval3.txt" || fail "the missing library is not named"
echo "dataset pipeline tiny: ok"
