#!/usr/bin/env bash
# Drives perception_server from stapctl with an image directory: a rendered view of Hook Reach 1 perceived
# (its objects and the overlay), then a broken file, a wrong size and a view without the table's tags answered
# with their cause, a camera file with a non-positive focal length refused, and the server still serving; the
# latched world_state; the same component composed in stap_container.
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
work="$(mktemp -d)"
server=""
cleanup() { [ -n "$server" ] && kill -INT "$server" 2>/dev/null; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAILED: $*"; [ -f "$work/server.log" ] && tail -20 "$work/server.log"; exit 1; }
# The names in result.world_state.objects (not those of result.objects, which follows it).
objects() {
  awk '/^  world_state:/ {f = 1; next} f && /^  [a-z]/ {f = 0} f && /^ +- name: / {sub(/^ *- name: /, ""); print}' "$1" |
    sort | tr '\n' ' '
}
start() {  # start LOG COMMAND...: run a graph process and wait until perception is active
  local log="$1"; shift
  "$@" >"$log" 2>&1 &
  server=$!
  for _ in $(seq 300); do grep -q "active: perception" "$log" && return 0; sleep 0.1; done
  cat "$log"; fail "$* did not start"
}

camera="$root/config/perception/camera.yaml"
frames="$work/frames"
mkdir -p "$frames"
stap_perception render hook_reach_1 --seed 1 --out "$work/view" >"$work/render.log" || fail "render"
cp "$work/view/hook_reach_1_seed1.png" "$frames/1_scene.png"
printf 'not an image' >"$frames/2_broken.png"
sed -e 's/^image_width: .*/image_width: 320/' -e 's/^image_height: .*/image_height: 240/' "$camera" >"$work/small.yaml"
stap_perception render hook_reach_1 --seed 1 --camera "$work/small.yaml" --out "$work/small" >/dev/null || fail "small render"
cp "$work/small/hook_reach_1_seed1.png" "$frames/3_small.png"
cp "$work/view/hook_reach_1_seed1_labels.png" "$frames/4_no_tags.png"  # the label image: right size, no tag
sed 's/data: \[600.0,/data: [-600.0,/' "$camera" >"$work/bad_camera.yaml"
cat >"$work/params.yaml" <<YAML
perception:
  parameters: {source: directory, image_directory: $frames}
YAML

start "$work/server.log" perception_server_main --params "$work/params.yaml"
stapctl list | grep -Eq '^perception +perception_server::PerceptionServer +active .*perception/perceive' ||
  fail "list: $(stapctl list)"

stapctl --timeout 30 call perception/perceive "{overlay_file: $work/overlay.png}" >"$work/ok.yaml" ||
  { cat "$work/ok.yaml"; fail "perceive the scene"; }
[ "$(objects "$work/ok.yaml")" = "blue_box hook rack table " ] || fail "objects: $(objects "$work/ok.yaml")"
grep -q 'perception_status: PERCEPTION_STATUS_OK' "$work/ok.yaml" || fail "perception status"
[ -s "$work/overlay.png" ] || fail "no overlay written"

expect_error() {  # expect_error CODE WORDS: the next frame is answered CODE with WORDS in the message
  if stapctl --timeout 30 call perception/perceive >"$work/bad.yaml"; then fail "accepted a frame meant to fail: $2"; fi
  grep -q "code: $1" "$work/bad.yaml" || { cat "$work/bad.yaml"; fail "not $1: $2"; }
  grep -q "message: .*$2" "$work/bad.yaml" || { cat "$work/bad.yaml"; fail "message does not name '$2'"; }
}
expect_error STATUS_INVALID_ARGUMENT "cannot read image.*2_broken.png"
expect_error STATUS_INVALID_ARGUMENT "320x240"
expect_error STATUS_FAILED_PRECONDITION "no table tag"

if stapctl param set perception camera_file "$work/bad_camera.yaml" 2>"$work/param.txt"; then
  fail "a camera file with fx -600 was accepted"
fi
grep -q "focal length" "$work/param.txt" || { cat "$work/param.txt"; fail "bad camera not named"; }
stapctl --timeout 30 call perception/perceive >"$work/again.yaml" || { cat "$work/again.yaml"; fail "not serving after bad input"; }
[ "$(objects "$work/again.yaml")" = "blue_box hook rack table " ] || fail "second pass: $(objects "$work/again.yaml")"
stapctl echo perception/world_state --count 1 >"$work/latched.yaml" || fail "echo world_state"
grep -q 'name: blue_box' "$work/latched.yaml" || { cat "$work/latched.yaml"; fail "latched world_state"; }
grep -q 'sequence_number: 2' "$work/latched.yaml" || fail "latched world_state is not the second OK perception"

kill -INT "$server"
wait "$server" || fail "perception_server exit status"
server=""
grep -q "shut down cleanly" "$work/server.log" || fail "no clean shutdown"

start "$work/container.log" stap_container --params "$work/params.yaml" perception_server::PerceptionServer=perception
stapctl --timeout 30 call perception/perceive >"$work/composed.yaml" || { cat "$work/composed.yaml"; fail "composed"; }
[ "$(objects "$work/composed.yaml")" = "blue_box hook rack table " ] || fail "composed: $(objects "$work/composed.yaml")"
echo "perception_server system test passed"
