#!/usr/bin/env bash
# A client written with Eclipse Cyclone DDS (install/stap_dds/lib/stap_dds/cyclone_service_client) solves Hook
# Reach 1 through executive/solve of the planning graph: one SolveRequest, sent once right after discovery, no
# resend. The graph and the client run in a private network namespace with only loopback, and Cyclone uses
# config/dds/cyclone_loopback.xml: it never sees a real interface.
set -euo pipefail
root="$1"
if [ "${STAP_IN_LOOPBACK_NAMESPACE:-}" != 1 ]; then
  exec unshare -n env STAP_IN_LOOPBACK_NAMESPACE=1 bash -c 'ip link set lo up && exec "$0" "$@"' "$0" "$@"
fi
. "$root/launch_scripts/common.sh"
. "$root/test/system/workspace.sh"
. "$root/launch_scripts/planning_graph.sh"
work="$(mktemp -d)"
trap 'planning_graph_kill; rm -rf "$work"' EXIT
planning_graph_start "$work"
export CYCLONEDDS_URI="file://$root/install/stap_dds/share/stap_dds/dds/cyclone_loopback.xml"
"$root/install/stap_dds/lib/stap_dds/cyclone_service_client" solve executive/solve --task hook_reach_1 --seed 0 \
  --timeout-ms 120000 | tee "$work/out" || { echo "FAILED: the Cyclone client got no OK reply"; exit 1; }
expect() { grep -Eq "$1" "$work/out" || { echo "FAILED: expected a line matching: $1"; exit 1; }; }
expect '^solve hook_reach_1 seed 0: status 0$'
expect '^first plan: predicted success [0-9.]+, 4 steps; executed [1-4] steps; task success: (yes|no)'
expect '^one request, sent once after [0-9]+ ms of discovery; reply after [0-9]+ ms$'
planning_graph_stop
echo "Cyclone DDS client of executive/solve passed"
