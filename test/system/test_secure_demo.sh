#!/usr/bin/env bash
# The demo through a secured graph: a keystore from launch_scripts/security.sh (the default identities of the demo's
# participants), then launch_scripts/demo.sh with STAP_DDS_SECURITY set: every participant authenticates (PKI-DH),
# its access follows its permissions and every topic is encrypted; the solve must come back and every process
# must shut down cleanly.
set -euo pipefail
root="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$root/launch_scripts/security.sh" create-keystore "$work/keys"
STAP_DDS_SECURITY="$work/keys" "$root/launch_scripts/demo.sh" --seed 0 --out "$work/frames" >"$work/out" 2>&1 ||
  { cat "$work/out"; echo "FAILED: the secured demo exited non-zero"; exit 1; }
cat "$work/out"
expect() { grep -Eq "$1" "$work/out" || { echo "FAILED: expected a line matching: $1"; exit 1; }; }
expect '^executive +executive::Executive +active'
expect '^plan: predicted success [0-9.]+, '
expect '^task success: (yes|no) \(sub-goals [0-4]/4\)'
[ "$(grep -c 'shut down cleanly' "$work/out")" -eq 3 ] || { echo "FAILED: all three processes must shut down cleanly"; exit 1; }
echo "secured demo system test passed"
