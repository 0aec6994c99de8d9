#!/usr/bin/env bash
# Long jobs resume exactly (issue "Reliability", part 4): each job runs once uninterrupted, then again killed
# with SIGKILL (its whole process group) at a random point of its running time and re-run to the end; the two
# results must be identical — model tensors byte for byte, CSV rows equal except timing columns.
# Jobs, on tiny configurations: dataset generation, the dataset critic, actor and dynamics, SAC training,
# `stap_data evaluate` and `stap_eval run`.
#   test_resume_after_kill.sh ROOT        (STAP_KILL_SEED fixes the kill points; it is printed)
set -euo pipefail
root=$1
. "$root/test/system/workspace.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
RANDOM=${STAP_KILL_SEED:-$$}
echo "kill seed ${STAP_KILL_SEED:-$$}"
fail() { echo "FAILED: $*"; exit 1; }

# run_killed NAME SECONDS COMMAND...: starts COMMAND in its own process group, kills the group with SIGKILL
# after a random 20-80 % of SECONDS, then runs COMMAND again to the end.
run_killed() {
  local name=$1 seconds=$2; shift 2
  local delay
  delay=$(awk -v s="$seconds" -v r="$RANDOM" 'BEGIN { printf "%.2f", s * (0.2 + 0.6 * r / 32767) }')
  # The jobs are shell functions: export them (and what they read) to the new session's shell.
  export -f "$1"
  export work root
  setsid bash -c '"$@"' _ "$@" > "$work/$name.killed.log" 2>&1 &
  local pid=$!
  sleep "$delay"
  if kill -0 "$pid" 2> /dev/null; then
    kill -KILL -- "-$pid" 2> /dev/null || true
    echo "$name: killed after $delay s"
  else
    echo "$name: finished before the kill at $delay s (resume is then a re-run of a finished job)"
  fi
  wait "$pid" 2> /dev/null || true
  "$@" > "$work/$name.resumed.log" 2>&1 || { cat "$work/$name.resumed.log"; fail "$name: the re-run failed"; }
  if grep -qiE "resum|already|to run \(|of [0-9]+ episodes to run|shards to generate" "$work/$name.resumed.log"; then
    echo "$name: re-run: $(grep -iE "resum|already|to run|shards to generate" "$work/$name.resumed.log" | head -1)"
  fi
}

# timed NAME COMMAND...: runs COMMAND to the end and prints its wall time in seconds.
timed() {
  local name=$1; shift
  local start end
  start=$(date +%s.%N)
  "$@" > "$work/$name.log" 2>&1 || { cat "$work/$name.log"; fail "$name failed"; }
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }'
}

# same_csv A B DROP: equal rows once the columns named in DROP (comma-separated) are removed.
same_csv() {
  local a=$1 b=$2 drop=$3
  local strip='BEGIN { FS = OFS = "," } NR == 1 { n = split(drop, d, ","); for (i = 1; i <= NF; i++) { keep[i] = 1;
    for (j = 1; j <= n; j++) if ($i == d[j]) keep[i] = 0 } }
    { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line (line == "" ? "" : ",") $i; print line }'
  diff <(awk -v drop="$drop" "$strip" "$a" | sort) <(awk -v drop="$drop" "$strip" "$b" | sort) > /dev/null \
    || fail "$a and $b differ beyond the columns $drop"
}

same_bytes() { cmp "$1" "$2" > /dev/null || fail "$1 and $2 differ"; }

# 1. Dataset generation (two shards over two workers; a shard is written atomically when complete).
gen() { stap_data generate pick --out "$work/$1" --shards 0:2 --shard-size 300 --workers 2 --quiet; }
t=$(timed gen_ref gen data_ref)
run_killed gen "$t" gen data_kill
for k in 0 1; do same_bytes "$work/data_ref/pick/shard_0000$k.safetensors" "$work/data_kill/pick/shard_0000$k.safetensors"; done

# 2. The dataset critic, actor and dynamics on those shards.
critic() { stap_train critic pick --data "$work/data_ref" --out "$work/$1/critic" --models "$work/$1/models" \
  --time-budget 0 --steps 600 --batch 32 --eval-every 100 --threads 1 --quiet; }
t=$(timed critic_ref critic train_ref)
run_killed critic "$t" critic train_kill
same_bytes "$work/train_ref/critic/critic.safetensors" "$work/train_kill/critic/critic.safetensors"
same_csv "$work/train_ref/critic/critic.csv" "$work/train_kill/critic/critic.csv" elapsed_s
actor() { stap_train actor pick --data "$work/data_ref" --critic "$work/train_ref/critic/critic" \
  --out "$work/$1/actor" --models "$work/$1/models" --time-budget 0 --steps 3000 --batch 32 --eval-every 500 \
  --threads 1 --quiet; }
t=$(timed actor_ref actor train_ref)
run_killed actor "$t" actor train_kill
same_bytes "$work/train_ref/models/pick/sac.safetensors" "$work/train_kill/models/pick/sac.safetensors"
same_csv "$work/train_ref/actor/actor.csv" "$work/train_kill/actor/actor.csv" elapsed_s
dynamics() { stap_train dynamics pick --data "$work/data_ref" --steps 3000 --out "$work/$1/dynamics" \
  --models "$work/$1/models"; }
t=$(timed dynamics_ref dynamics train_ref)
run_killed dynamics "$t" dynamics train_kill
same_bytes "$work/train_ref/models/pick/dynamics.safetensors" "$work/train_kill/models/pick/dynamics.safetensors"

# 3. SAC training (checkpoints every 100 steps, replay buffer included).
sac() { stap_train skill pick --steps 400 --warmup 20 --batch 32 --eval-every 200 --eval-episodes 5 \
  --checkpoint-every 100 --test-episodes 10 --threads 1 --no-install --out "$work/$1" --quiet; }
t=$(timed sac_ref sac sac_ref)
run_killed sac "$t" sac sac_kill
same_bytes "$work/sac_ref/model.safetensors" "$work/sac_kill/model.safetensors"
same_csv "$work/sac_ref/train.csv" "$work/sac_kill/train.csv" ""
same_csv "$work/sac_ref/eval.csv" "$work/sac_kill/eval.csv" ""

# 4. Skills on held-out episodes (rows appended as episodes finish).
evaluate() { stap_data evaluate pick --library tiny="$work/train_ref/models" --episodes 12 --search-actions 10 \
  --workers 2 --out "$work/$1" --quiet; }
t=$(timed evaluate_ref evaluate eval_ref)
run_killed evaluate "$t" evaluate eval_kill
same_bytes "$work/eval_ref/pick_dataset.episodes.csv" "$work/eval_kill/pick_dataset.episodes.csv"

# 5. The planning evaluation (a row per episode; planning and wall times differ between runs).
plan_eval() { stap_eval run --out "$work/$1" --tasks hook_reach_1 --methods greedy --instances 6 --workers 2 \
  --models "$root/models" --quiet; }
t=$(timed plan_eval_ref plan_eval plan_ref)
run_killed plan_eval "$t" plan_eval plan_kill
cat "$work"/plan_ref/episodes*.csv > "$work/plan_ref.csv"
cat "$work"/plan_kill/episodes*.csv | awk 'NR == 1 || !/^task,/' > "$work/plan_kill.csv"
same_csv "$work/plan_ref.csv" "$work/plan_kill.csv" "first_plan_time_s,wall_time_s"
echo "resume after kill: ok"
