#!/usr/bin/env bash
# Runs launch_scripts/demo.sh and checks that the planning graph came up, that a plan came back with the
# predicted and the executed outcome of every step, that the frames were written, and that every process shut
# down cleanly.
set -euo pipefail
root="$1"
out="$(mktemp)"
frames="$(mktemp -d)"
trap 'rm -rf "$out" "$frames"' EXIT
"$root/launch_scripts/demo.sh" --seed 0 --out "$frames" >"$out" 2>&1 || { cat "$out"; echo "demo.sh exited non-zero"; exit 1; }
cat "$out"
expect() { grep -Eq "$1" "$out" || { echo "FAILED: expected a line matching: $1"; exit 1; }; }
expect '^sim +sim_server::SimServer +active'
expect '^skills +skill_server::SkillServer +active'
expect '^planner +planner_server::PlannerServer +active .*planner/plan'
expect '^executive +executive::Executive +active .*executive/solve'
expect '^solve hook_reach_1 seed 0: policy_cem \(cpu preset\), closed loop'
expect '^plan: predicted success [0-9.]+, '
expect '^  1/4 pick\(hook, table\) +a=\[.*\]  Q=[0-9.]+'
expect '^  4/4 pick\(blue_box, table\) '
expect '^executed:'
expect '^  1/4 pick\(hook, table\) +a=\[.*\]  predicted Q=[0-9.]+  actual: (success|FAILED)'
expect '^task success: (yes|no) \(sub-goals [0-4]/4\)'
expect '^frames: [0-9]+ PNG files'
[ "$(find "$frames" -name 'hook_reach_1_seed0_*.png' | wc -l)" -ge 3 ] || { echo "FAILED: fewer than 3 frames in $frames"; exit 1; }
[ "$(grep -c 'shut down cleanly' "$out")" -eq 3 ] || { echo "FAILED: all three processes must shut down cleanly"; exit 1; }
expect 'demo finished in [0-9]+ s'
echo "demo system test passed"
