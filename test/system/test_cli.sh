#!/usr/bin/env bash
# The command lines of every program the README shows: --help (exit 0, every option the README uses), unknown
# options (exit 2, named), --version; and the README commands that finish in under 30 s, run for real.
set -euo pipefail
root="$1"
. "$(dirname "$0")/workspace.sh"
exec python3 "$(dirname "$0")/cli_check.py" "$root"
