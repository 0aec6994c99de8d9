#!/usr/bin/env bash
# Runs the benchmarks (Google Benchmark, not part of the tests) and writes their results to bench_results/.
#
#   launch_scripts/bench.sh [FILTER]      FILTER: a substring of the benchmark binary names, e.g. service
#
# Each binary prints its table and writes bench_results/<name>.json.
set -euo pipefail
. "$(dirname "$0")/common.sh"
stap_source_workspace

filter="${1:-}"
out="$STAP_ROOT/bench_results"
mkdir -p "$out"
export STAP_DOMAIN_ID="${STAP_DOMAIN_ID:-150}"
found=0
for binary in "$STAP_ROOT"/install/*/lib/*/bench_*; do
  [ -x "$binary" ] || continue
  name="$(basename "$binary")"
  case "$name" in *"$filter"*) ;; *) continue ;; esac
  found=1
  log "$name"
  "$binary" --benchmark_out="$out/$name.json" --benchmark_out_format=json
done
[ "$found" -eq 1 ] || die "no benchmark matches '$filter'"
log "results in $out/"
