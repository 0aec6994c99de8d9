#!/usr/bin/env bash
# Runs launch_scripts/perception_demo.sh: a task planned from what the camera sees (the synthetic camera renders
# sim_server's world, perception_server reads it back) and executed in sim_server. Checks that every object of
# the scene was perceived within 10 mm (the box within 10° of the simulator's yaw), that steps were executed with
# their outcomes, that the camera views and overlays were written, and that every process shut down cleanly.
set -euo pipefail
root="$1"
out="$(mktemp)"
views="$(mktemp -d)"
trap 'rm -rf "$out" "$views"' EXIT
"$root/launch_scripts/perception_demo.sh" --task hook_reach_1 --seed 1 --out "$views" >"$out" 2>&1 ||
  { cat "$out"; echo "FAILED: perception_demo.sh exited non-zero"; exit 1; }
cat "$out"
fail() { echo "FAILED: $*"; exit 1; }
expect() { grep -Eq "$1" "$out" || fail "expected a line matching: $1"; }
expect '^initial scene, perceived against true'
for object in table rack hook blue_box; do
  line="$(grep -E "^  $object " "$out")" || fail "$object missing from the summary"
  error="$(sed -n 's/.*error *\([0-9.]*\) mm.*/\1/p' <<<"$line")"
  [ -n "$error" ] || fail "$object not seen: $line"
  awk -v e="$error" 'BEGIN { exit !(e < 10) }' || fail "$object perceived $error mm off"
done
# The box's yaw as the robot has it (perception picks the robot's representative of what the camera sees: a
# square box a quarter turn off looks the same to the camera but not to a grasp).
yaw="$(grep -E "^  blue_box " "$out" | sed -n 's/.*yaw *\([0-9.]*\) deg.*/\1/p')"
awk -v y="$yaw" 'BEGIN { exit !(y != "" && y < 10) }' || fail "blue_box perceived ${yaw:-?} deg off its yaw"
expect '^from perception: solve status SOLVE_STATUS_(SUCCEEDED|FAILED), status STATUS_OK'
expect '^  1\. pick\(hook, table\)  predicted Q=[0-9.]+  actual: (success|FAILED [a-z_]+)'
expect '^  task success: (yes|no)'
views_written="$(find "$views" -name 'hook_reach_1_seed1_camera_view*.png' | wc -l)"
overlays="$(find "$views" -name 'hook_reach_1_seed1_camera_overlay*.png' | wc -l)"
[ "$views_written" -ge 2 ] && [ "$overlays" -eq "$views_written" ] ||
  fail "$views_written camera views and $overlays overlays (want 2 or more, one overlay each)"
[ "$(grep -c 'shut down cleanly' "$out")" -eq 3 ] || fail "the graph's three processes must shut down cleanly"
expect 'perception demo finished in [0-9]+ s'
echo "perception demo system test passed"
