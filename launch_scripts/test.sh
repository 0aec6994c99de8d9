#!/usr/bin/env bash
# Sets up (installs what is missing, builds), then runs the whole test suite with colcon and prints the results.
#
#   launch_scripts/test.sh [--no-setup] [--setup-only] [colcon test arguments...]
#
# --no-setup skips installing and building (e.g. for a test phase inside a network namespace, as .ci/run does).
# Exits non-zero when anything fails. Tests use the loopback DDS profile and a DDS domain each.
set -euo pipefail
. "$(dirname "$0")/common.sh"

setup=1
test=1
case "${1:-}" in
  --no-setup) setup=0; shift ;;
  --setup-only) test=0; shift ;;
esac

cd "$STAP_ROOT"
if [ "$setup" -eq 1 ]; then
  "$STAP_ROOT/launch_scripts/setup.sh"
fi
[ "$test" -eq 1 ] || exit 0

# Shared-memory segments of DDS processes that died (a killed component, an aborted test run) stay in /dev/shm
# until removed; this removes only those whose owner is gone.
if command -v fastdds >/dev/null; then
  log "removing shared-memory segments of dead DDS processes (fastdds shm clean)"
  fastdds shm clean >/dev/null 2>&1 || log "fastdds shm clean failed; going on"
fi

log "running the tests (ctest -j2 per package)"
status=0
colcon test --return-code-on-test-failure --event-handlers console_cohesion+ --ctest-args -j2 "$@" || status=$?
colcon test-result --verbose || status=1
if [ "$status" -ne 0 ]; then
  log "FAILED"
  exit 1
fi
log "all tests passed"
