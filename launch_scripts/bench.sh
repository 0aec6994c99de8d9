#!/usr/bin/env bash
# Runs the benchmarks (Google Benchmark, not part of the tests) and writes their results to bench_results/.
#
#   launch_scripts/bench.sh [FILTER]      FILTER: a substring of the benchmark binary names, e.g. service
#                                         (planning: bench_planning, the time of the first full plan)
#                                         (symbolic: bench_symbolic, PDDL parse + ground + enumerate of the
#                                         TAMP problems, target <= 10 ms; A* on a logistics problem)
#                                         (perception: bench_perception, the camera pipeline on one core
#                                         on 640x480 synthetic images, target >= 15 frames/s at decimate 1,
#                                         >= 30 at decimate 2)
#                                         (faults, only when named: launch_scripts/fault_run.sh, 100 solves
#                                         with a random process of the graph killed during 20; none may be
#                                         lost or unanswered; bench_results/faults/faults.csv)
#                                         (load, only when named: launch_scripts/bench_load.sh, 10 clients x
#                                         10 concurrent solves, plan only and executed, 1000 skills/rollout
#                                         calls from 4 clients; exactly one reply each; bench_results/load/)
#
# Each binary prints its table and writes bench_results/<name>.json.
#
# bench_rollout (launch_scripts/bench.sh rollout) also exports its weights, inputs and log success to
# bench_results/rollout_check.safetensors and, in the same run, runs the PyTorch peer
# (../shared/bench/torch_rollout.py, or $STAP_TORCH_ROLLOUT) on them: it checks the agreement and times
# PyTorch on the same weights. PyTorch (Debian's python3-torch, with OpenBLAS as the system BLAS) is
# installed here for the benchmark only; it is never a dependency of the project.
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

filter="${1:-}"
out="$STAP_ROOT/bench_results"
mkdir -p "$out"
export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-150}"
export STAP_MODELS_DIR="${STAP_MODELS_DIR:-$STAP_ROOT/models}"  # bench_planning plans with the shipped library

# Debian's PyTorch uses whichever libblas.so.3 the alternatives system selects; without OpenBLAS that is the
# reference BLAS, which would make the comparison meaningless.
ensure_torch() {
  if /usr/bin/python3 -c 'import torch, numpy' 2>/dev/null && [ -e /usr/lib/x86_64-linux-gnu/openblas-pthread ]; then
    return 0
  fi
  log "installing python3-torch and OpenBLAS for the PyTorch comparison (benchmark only)"
  apt-get install -y --no-install-recommends python3-torch python3-numpy libopenblas0-pthread >/dev/null
}

torch_rollout_check() {
  local check="$1" script="${STAP_TORCH_ROLLOUT:-$STAP_ROOT/../shared/bench/torch_rollout.py}"
  [ -f "$script" ] || { log "no $script: skipping the PyTorch comparison"; return 0; }
  ensure_torch || { log "could not install PyTorch: skipping the comparison"; return 0; }
  log "PyTorch on the same weights ($script)"
  # Unset only here, so that OpenBLAS picks the processor's own kernels.
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$script" --weights "$check" --threads 2 \
    | tee "$out/torch_rollout.txt"
}

# The first full plan through DDS: planner_server with its rollouts through skill_server (the demo's graph),
# `stapctl solve TASK --seed S --no-execute` for 8 seeds of a 4-step and an 8-step task; prints the median and
# p90 of the planning time the planner reports and writes bench_results/planning_dds.txt.
bench_planning_dds() {
  . "$STAP_ROOT/launch_scripts/planning_graph.sh"
  local task seed
  bench_work="$(mktemp -d)"
  trap 'planning_graph_kill; rm -rf "$bench_work"' EXIT
  planning_graph_start "$bench_work"
  : >"$out/planning_dds.txt"
  for task in hook_reach_1 constrained_packing_3; do
    for seed in 0 1 2 3 4 5 6 7; do
      stapctl solve "$task" --seed "$seed" --no-execute | sed -n 's/^plan: .* solved in \([0-9.]*\) s.*/\1/p'
    done | sort -g | awk -v task="$task" '{ t[NR] = $1 } END {
        printf "%s through skill_server: first plan median %.2f s, p90 %.2f s (%d plans)\n", task,
               (t[int((NR + 1) / 2)] + t[int(NR / 2) + 1]) / 2, t[int(0.9 * (NR - 1)) + 1], NR }' \
      | tee -a "$out/planning_dds.txt"
  done
  planning_graph_stop >/dev/null
}

found=0
for binary in "$STAP_ROOT"/install/*/lib/*/bench_*; do
  [ -x "$binary" ] || continue
  name="$(basename "$binary")"
  case "$name" in *"$filter"*) ;; *) continue ;; esac
  found=1
  log "$name"
  if [ "$name" = bench_rollout ]; then
    "$binary" --export "$out/rollout_check.safetensors" --benchmark_out="$out/$name.json" --benchmark_out_format=json
    torch_rollout_check "$out/rollout_check.safetensors"
  else
    "$binary" --benchmark_out="$out/$name.json" --benchmark_out_format=json
  fi
done
case planning_dds in *"$filter"*) found=1; log "planning_dds"; bench_planning_dds ;; esac
if [ "$filter" = faults ]; then
  found=1
  log "faults"
  "$STAP_ROOT/launch_scripts/fault_run.sh" --solves 100 --kills 20 --out "$out/faults"
fi
if [ "$filter" = load ]; then  # by name only, like faults: it starts a graph of its own
  found=1
  log "load"
  "$STAP_ROOT/launch_scripts/bench_load.sh" --out "$out/load"
fi
[ "$found" -eq 1 ] || die "no benchmark matches '$filter'"
log "results in $out/"
