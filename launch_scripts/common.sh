# Shared by the launch scripts: locate the workspace and load its environment.
# shellcheck shell=bash
STAP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export STAP_ROOT

log() { printf '[%s] %s\n' "$(basename "$0")" "$*"; }
die() { printf '[%s] error: %s\n' "$(basename "$0")" "$*" >&2; exit 1; }

# Loads install/setup.bash, building the workspace first when it has not been built.
stap_source_workspace() {
  if [ ! -f "$STAP_ROOT/install/setup.bash" ]; then
    log "no build found; running setup.sh first"
    "$STAP_ROOT/launch_scripts/setup.sh" || die "setup failed"
  fi
  # setup.bash reads unset variables; relax -u while sourcing it.
  set +u
  # shellcheck disable=SC1091
  . "$STAP_ROOT/install/setup.bash"
  set -u
}
