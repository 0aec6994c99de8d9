#!/usr/bin/env bash
# SLURM end to end on a single-node cluster on 127.0.0.1 that this test configures in its own directory, starts and
# stops (launch_scripts/slurm/local_cluster.sh): launch_scripts/slurm/submit.sh submits a small evaluation as an
# array of 4 shards and its merge (--dependency=afterok); the merged rows and summary equal `stap_eval run` on the
# same work (timing columns aside). A tiny dataset chain (generate -> critic -> actor, dynamics) runs through it
# too. Then two DDS jobs at once on the node: each gets its own domain with the
# shared-memory-only profile, sees its own component and not the other's, and opens no UDP socket.
# Never skipped: without slurm-wlm, munge or root it fails and says why.
set -euo pipefail
stap_eval="$1"
out="$2"
models="$3"
root="$4"  # the workspace (launch_scripts/, install/)
fail() { echo "FAILED: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "slurmd must run as root here (the test starts a whole cluster)"
for tool in sbatch slurmctld slurmd munged; do
  command -v "$tool" >/dev/null || fail "$tool is missing: launch_scripts/setup.sh installs slurm-wlm and munge"
done
rm -rf "$out" && mkdir -p "$out" && cd "$out"
cluster="$out/cluster"
stop_cluster() { "$root/launch_scripts/slurm/local_cluster.sh" stop "$cluster" > /dev/null || true; }
trap stop_cluster EXIT
"$root/launch_scripts/slurm/local_cluster.sh" start "$cluster" 2 || fail "the local cluster did not start"
export SLURM_CONF="$cluster/slurm.conf"
export STAP_ROOT="$root"
set +u; . "$root/install/setup.bash"; set -u  # stap_data, echo_server_main, stapctl

# wait_jobs ID...: until none of them is pending or running; fails when one did not complete.
wait_jobs() {
  local id state
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ] && break
    sleep 0.2
  done
  for id in "$@"; do
    for state in $(scontrol -o show job "$id" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2); do
      [ "$state" = COMPLETED ] || { scontrol -o show job "$id"; cat "$out"/*/logs/*.out 2>/dev/null || true; fail "job $id: $state"; }
    done
  done
}

work=(--tasks hook_reach_1,rearrangement_push_1 --methods greedy --preset cpu)
rows() { cut -d, -f1-9,11-15,17 "$1"; }
"$stap_eval" run --out local "${work[@]}" --models "$models" --instances 8 --workers 2 --quiet > local.log 2>&1 \
  || { cat local.log; fail "stap_eval run"; }

started=$(date +%s.%N)
"$root/launch_scripts/slurm/submit.sh" --work "$out/slurm" --stages eval --instances 8 --per-shard 2 \
  --models "$models" -- "${work[@]}" | tee submit.log
array=$(awk '$1 == "eval_shard" {print $2}' slurm/jobs.txt)
merge=$(awk '$1 == "eval_merge" {print $2}' slurm/jobs.txt)
[ -n "$array" ] && [ -n "$merge" ] || fail "submit.sh recorded no eval_shard/eval_merge jobs"
scontrol -o show job "$merge" | grep -q "Dependency=afterok:${array}_\*" || {
  scontrol -o show job "$merge"; fail "the merge does not depend on the whole array (afterok)"; }
wait_jobs "$array" "$merge"
finished=$(date +%s.%N)
awk -v a="$started" -v b="$finished" 'BEGIN { printf "SLURM: 4 shards of 2 instances x 2 tasks (greedy), submit to merged in %.1f s\n", b - a }'
[ "$(ls -d slurm/eval/shards/shard_* | wc -l)" -eq 4 ] || fail "expected 4 shard directories"
diff <(rows local/episodes.csv) <(rows slurm/eval/merged/episodes.csv) || fail "SLURM shards differ from stap_eval run"
diff <(cut -d, -f1-8,11- local/summary.csv) <(cut -d, -f1-8,11- slurm/eval/merged/summary.csv) || fail "summaries differ"

# The dataset chain on a tiny configuration: generate (one array task per shard) -> critic -> actor (index by
# index) and dynamics; the installed model is there, and a shard equals the same shard generated here.
"$root/launch_scripts/slurm/submit.sh" --work "$out/chain" --stages generate,critic,actor,dynamics --primitives pick \
  --shards 2 --generate-args "--shard-size 24" --train-args "--time-budget 0 --steps 40 --batch 16 --eval-every 20 --quiet" \
  --dynamics-args "--steps 40 --quiet" | tee chain.log
wait_jobs $(awk '{print $2}' chain/jobs.txt)
for f in sac.safetensors sac.json dynamics.safetensors; do [ -s "chain/models/pick/$f" ] || fail "the chain installed no pick/$f"; done
stap_data generate pick --out here --shards 1:2 --shard-size 24 --workers 1 --quiet > /dev/null 2>&1 || fail "stap_data here"
cmp chain/data/pick/shard_00001.safetensors here/pick/shard_00001.safetensors || fail "a SLURM dataset shard differs"
echo "SLURM dataset chain: generate x2 -> critic -> actor, dynamics: done"

# Two DDS jobs on the node at once: each waits for the other to be up before looking at the graph.
mkdir -p dds
cat > dds/job.sh <<'EOF'
#!/usr/bin/env bash
. "$STAP_ROOT/launch_scripts/slurm/common.sh"
stap_dds_isolate
me=$1 other=$2 dir=$3
echo_server_main --name "echo_$me" > "$dir/$me.server.log" 2>&1 & server=$!
for _ in $(seq 100); do stapctl list 2>/dev/null | grep -q "echo_$me" && break; sleep 0.2; done
echo "$STAP_DOMAIN_ID" > "$dir/$me.up"
for _ in $(seq 150); do [ -e "$dir/$other.up" ] && break; sleep 0.2; done
[ -e "$dir/$other.up" ] || { echo "the other job never came up"; kill "$server"; exit 1; }
sleep 2  # the other's participant has had time to announce itself, were it reachable
stapctl list > "$dir/$me.list"
ss -uanp 2>/dev/null | grep "pid=$server," > "$dir/$me.udp" || true
kill "$server"; wait "$server" || true
echo "$STAP_DOMAIN_ID" > "$dir/$me.done"
EOF
chmod +x dds/job.sh
a=$(sbatch --parsable --chdir="$out/dds" --output=a.out dds/job.sh a b "$out/dds")
b=$(sbatch --parsable --chdir="$out/dds" --output=b.out dds/job.sh b a "$out/dds")
wait_jobs "$a" "$b"
[ -e dds/a.done ] && [ -e dds/b.done ] || { cat dds/*.out; fail "a DDS job did not finish"; }
[ "$(cat dds/a.up)" != "$(cat dds/b.up)" ] || fail "both DDS jobs got domain $(cat dds/a.up)"
for pair in "a b" "b a"; do
  set -- $pair
  grep -q "echo_$1" "dds/$1.list" || { cat "dds/$1.list"; fail "job $1 does not see its own component"; }
  ! grep -q "echo_$2" "dds/$1.list" || { cat "dds/$1.list"; fail "job $1 sees job $2's component"; }
  [ ! -s "dds/$1.udp" ] || { cat "dds/$1.udp"; fail "job $1's component opened UDP sockets"; }
done
echo "DDS jobs: domains $(cat dds/a.up) and $(cat dds/b.up), shared memory only, isolated"
echo "SLURM evaluation array test passed"
