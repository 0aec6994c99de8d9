#!/usr/bin/env bash
# Planning from perception: the planning graph plus perception_server, and a task solved from what the camera
# sees (executive/solve_v2 with initial_state_source INITIAL_STATE_PERCEPTION). sim_server's true world is
# rendered by the synthetic camera (noise model on) before planning and after every executed step,
# perception_server reads it back, the planner plans from that, sim_server executes.
#
#   launch_scripts/perception_demo.sh [--task T] [--seed N] [--out DIR] [--compare]
#   launch_scripts/perception_demo.sh --task T --instances K [--seed N] [--no-noise]
#
# Prints the initial scene as perceived against the true one, every executed step and the outcome; --compare
# also solves the same task and seed from the simulator's true state. DIR (default out/perception_demo) gets the
# camera views T_seedN_camera_view<k>.png, their overlays T_seedN_camera_overlay<k>.png and the frames of the
# executed plan (those of the --compare solve in DIR/from_truth). --instances K: seeds N..N+K-1, each solved
# from perception and from the true state (no images written); prints both task success rates. --no-noise: the
# synthetic camera without its noise model and miscalibration (executive parameter perception_noise false).
set -euo pipefail
. "$(dirname "$0")/common.sh"

task=hook_reach_1
seed=0
out="out/perception_demo"
compare=0
instances=0
noise=true
while [ $# -gt 0 ]; do
  case "$1" in
    --task) task="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --compare) compare=1; shift ;;
    --instances) instances="$2"; shift 2 ;;
    --no-noise) noise=false; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "perception_demo.sh: unknown option '$1' (--task T, --seed N, --out DIR, --compare, --instances K, --no-noise)" >&2; exit 2 ;;
  esac
done
[[ "$instances" =~ ^[0-9]+$ ]] || { echo "perception_demo.sh: --instances wants a count, got '$instances'" >&2; exit 2; }
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "perception_demo.sh: --seed wants a non-negative integer, got '$seed'" >&2; exit 2; }
stap_source_workspace
. "$(dirname "$0")/planning_graph.sh"

export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-0}"
work="$(mktemp -d)"
perception=""
trap '[ -n "$perception" ] && kill -INT "$perception" 2>/dev/null; planning_graph_kill; rm -rf "$work"' EXIT
mkdir -p "$out"
out="$(cd "$out" && pwd)"  # the executive and perception_server write there: an absolute path

started=$SECONDS
log "starting the planning graph and perception_server on DDS domain $STAP_DOMAIN_ID"
planning_graph_start "$work"
perception_server_main --name perception >"$work/perception.log" 2>&1 &
perception=$!
planning_graph_wait_for_line "$work/perception.log" "active: perception" 30
stapctl param set executive perception_noise "$noise" >/dev/null || die "param set executive perception_noise"

solve() {  # solve SOURCE FILE DIR
  stapctl --timeout 600 call executive/solve_v2 \
    "{task: $task, seed: $seed, initial_state_source: $1, render_directory: '$3'}" >"$2" ||
    { grep -A2 '^status:' "$2" >&2; die "solve_v2 ($1) failed"; }
}

one_solve() {
  log "solving $task seed $seed from perception"
  solve INITIAL_STATE_PERCEPTION "$work/perceived.yaml" "$out"
  local summary=("$work/perceived.yaml" "$work/truth.yaml")
  if [ "$compare" = 1 ]; then
    log "solving $task seed $seed from the true state"
    solve INITIAL_STATE_SIMULATOR "$work/from_truth.yaml" "$out/from_truth"
    summary+=("$work/from_truth.yaml")
  fi
  stapctl --timeout 60 call sim/reset "{task: $task, seed: $seed}" >"$work/truth.yaml" || die "sim/reset for the true scene"
  "$STAP_ROOT/launch_scripts/perception_summary.py" "${summary[@]}"
  log "camera views: $(find "$out" -name "${task}_seed${seed}_camera_view*.png" | wc -l)," \
    "overlays: $(find "$out" -name "${task}_seed${seed}_camera_overlay*.png" | wc -l), in $out"
}

# The same seeds and library, planned from perception and from the true state; a refused solve counts as a
# failure and is listed with its cause.
paired_instances() {
  local s source perceived=0 truth=0
  for ((s = seed; s < seed + instances; ++s)); do
    for source in INITIAL_STATE_PERCEPTION INITIAL_STATE_SIMULATOR; do
      stapctl --timeout 600 call executive/solve_v2 "{task: $task, seed: $s, initial_state_source: $source}" \
        >"$work/reply.yaml" || true
      if grep -q '^success: true' "$work/reply.yaml"; then
        if [ "$source" = INITIAL_STATE_PERCEPTION ]; then perceived=$((perceived + 1)); else truth=$((truth + 1)); fi
      fi
      grep -q '^  code: STATUS_OK' "$work/reply.yaml" ||
        echo "  seed $s from ${source#INITIAL_STATE_}: $(grep -A2 '^status:' "$work/reply.yaml" | sed -n 's/^  message: //p')"
    done
    echo "  seeds $seed..$s: task successes from perception $perceived, from the true state $truth"
  done
  log "$task, $instances paired instances: task success from perception" \
    "$(awk -v a="$perceived" -v n="$instances" 'BEGIN { printf "%.2f", a / n }'), from the true state" \
    "$(awk -v a="$truth" -v n="$instances" 'BEGIN { printf "%.2f", a / n }')"
}

if [ "$instances" -gt 0 ]; then paired_instances; else one_solve; fi

log "shutting the graph down (SIGINT)"
kill -INT "$perception"
wait "$perception" || die "perception_server exited with an error"
perception=""
status=0
planning_graph_stop || status=$?
[ "$status" -eq 0 ] || die "a component exited with status $status"
log "perception demo finished in $((SECONDS - started)) s"
