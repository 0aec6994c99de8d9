#!/usr/bin/env bash
# 10 solves with 2 random kills (launch_scripts/fault_run.sh, supervised graph): every request accounted for —
# each answered with a result or UNAVAILABLE, none unanswered or failed otherwise; the solves without a kill
# are served.
#   test_faults.sh ROOT
set -euo pipefail
root="$1"
# shellcheck source=workspace.sh
. "$(dirname "$0")/workspace.sh"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

# A lost request leaves the components' logs in $work: their ends go to the test's output, where CI keeps them.
lost() {
  cat "$work/faults.csv"
  for f in "$work"/*.log; do [ -e "$f" ] && { echo "--- last lines of $(basename "$f")"; tail -n 40 "$f"; }; done
  fail "a request was lost"
}
"$root/launch_scripts/fault_run.sh" --solves 10 --kills 2 --out "$work" || lost
csv="$work/faults.csv"
[ "$(tail -n +2 "$csv" | wc -l)" -eq 10 ] || { cat "$csv"; fail "not 10 solves"; }
[ "$(tail -n +2 "$csv" | awk -F, '$3 != ""' | wc -l)" -eq 2 ] || { cat "$csv"; fail "not 2 kills"; }
# A solve without a kill is served (one right after a kill starts once the component is back).
unserved="$(tail -n +2 "$csv" | awk -F, '$3 == "" && $4 != "served"')"
[ -z "$unserved" ] || { cat "$csv"; fail "solves without a kill not served: $unserved"; }
awk -F, 'NR > 1 && $3 != "" { print "killed " $3 " during solve " $1 ": " $4 " in " $5 " s" }' "$csv"
echo "faults system test passed"
