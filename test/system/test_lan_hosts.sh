#!/usr/bin/env bash
# The live graph across three "hosts": network namespaces joined by veth pairs in a triangle, with addresses that
# exist only inside them, all on config/dds/lan.xml (UDP only: shared memory would cross namespaces). sim_server on
# host 1, skill_server on host 2, planner_server and the executive on host 3; stapctl on host 1 solves Hook Reach 1
# and prints the same plan as the same graph on one host (loopback profile); the veth counters show the packets.
#   test_lan_hosts.sh ROOT [OUT]
set -euo pipefail
root="$1"
out="${2:-$(mktemp -d /tmp/stap_lan_hosts.XXXXXX)}"
rm -rf "$out"
. "$(dirname "$0")/workspace.sh"
fail() { echo "FAILED: $*"; for f in "$out"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }; done; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "creating network namespaces needs root"
mkdir -p "$out"
export STAP_DOMAIN_ID=${STAP_DOMAIN_ID:-98}
seed=0
pids=()
# SIGTERM: background jobs of a non-interactive shell ignore SIGINT.
cleanup() { local p; for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; sleep 1;
            for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

cat > "$out/params.yaml" <<YAML
skills:
  parameters: {library_directory: "$root/models"}
planner:
  parameters: {skills: skill_server, skill_service: skills}
executive:
  parameters: {sim_service: sim, planner_service: planner}
YAML
wait_for() {  # file pattern
  for _ in $(seq 300); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  fail "timed out waiting for '$2' in $1"
}
# on HOST CMD...: runs CMD in the network namespace of host HOST (1, 2, 3; 0 = the one-host namespace).
declare -A host_pid
on() { local h=$1; shift; nsenter -t "${host_pid[$h]}" -n "$@"; }
start() {  # HOST LOG CMD...
  local h=$1 log=$2; shift 2
  # nsenter itself in the background (not the function `on`): it execs CMD, so $! is the component and the
  # cleanup's signals reach it (through a function, $! was a subshell and the component outlived the test).
  nsenter -t "${host_pid[$h]}" -n "$@" > "$out/$log" 2>&1 &
  pids+=($!)
}
# The plan and its execution, every action and Q, without the times.
plan_of() { grep -E '^(solve |plan:|executed:|  [0-9]+/[0-9]+ |task success)' "$1" | sed -E 's/[0-9.]+ (s|ms)\b/T/g'; }

start_graph() {  # SIM_HOST SKILLS_HOST PLANNER_HOST LOG_PREFIX: the graph, waiting until every component is active
  start "$1" "$4sim.log" sim_server_main --name sim
  start "$2" "$4skills.log" skill_server_main --name skills --params "$out/params.yaml"
  start "$3" "$4container.log" stap_container planner_server::PlannerServer=planner executive::Executive=executive \
    --params "$out/params.yaml"
  wait_for "$out/$4sim.log" "active: sim"; wait_for "$out/$4skills.log" "active: skills"
  wait_for "$out/$4container.log" "active: planner executive"
}

# The reference: the same graph on one host (its own namespace, loopback profile).
unshare -n sleep 600 & host_pid[0]=$!; pids+=($!)
for h in 1 2 3; do unshare -n sleep 600 & host_pid[$h]=$!; pids+=($!); done
sleep 0.3
on 0 ip link set lo up
start_graph 0 0 0 one_
# A first solve warms the graph (discovery of the services, the first rollouts); the second is timed and compared.
on 0 stapctl solve hook_reach_1 --seed "$seed" > "$out/one_warm.log" 2>&1 || fail "the one-host solve"
t0=$(date +%s.%N)
on 0 stapctl solve hook_reach_1 --seed "$seed" > "$out/one_solve.log" 2>&1 || fail "the one-host solve"
t1=$(date +%s.%N)
for p in "${pids[@]:4}"; do kill -TERM "$p"; wait "$p" || true; done
pids=("${pids[@]:0:4}")

# Three hosts: 1-2 on 10.77.12.0/24, 1-3 on 10.77.13.0/24, 2-3 on 10.77.23.0/24 (the names say which hosts; not
# /30 nets, whose .3 is the broadcast address).
link() {  # A B: a veth pair between hosts A and B, veAB on A and veBA on B, addresses 10.77.AB.A and .B
  local a=$1 b=$2
  on "$a" ip link add "ve$a$b" type veth peer name "ve$b$a" netns "${host_pid[$b]}"
  on "$a" ip addr add "10.77.$a$b.$a/24" dev "ve$a$b"; on "$a" ip link set "ve$a$b" up
  on "$b" ip addr add "10.77.$a$b.$b/24" dev "ve$b$a"; on "$b" ip link set "ve$b$a" up
}
for h in 1 2 3; do on "$h" ip link set lo up; done
link 1 2; link 1 3; link 2 3
# A veth end gets its carrier a moment after both ends are up (the kernel's link watch, slower on a loaded
# machine), and Fast DDS lists the usable interfaces once, when a participant is created: a component started
# before then never uses that link. So every end must report carrier first.
links_up() { local v; for v in "1 12" "1 13" "2 21" "2 23" "3 31" "3 32"; do set -- $v
               on "$1" ip -o link show dev "ve$2" | grep -q 'state UP' || return 1; done; }
for _ in $(seq 100); do links_up && break; sleep 0.1; done
links_up || fail "the veth links did not come up within 10 s"
export STAP_DDS_PROFILES_FILE="$root/config/dds/lan.xml" STAP_DDS_PROFILE=stap_lan
start_graph 1 2 3 ""
packets() { on "$1" ip -s link show "$2" | awk '/RX:/ {getline; rx = $2} /TX:/ {getline; tx = $2} END {print rx + tx}'; }
on 1 stapctl list > "$out/list.log" 2>&1 || fail "stapctl list on host 1"
on 1 stapctl solve hook_reach_1 --seed "$seed" > "$out/warm.log" 2>&1 || fail "the three-host solve"
declare -A before
for v in "1 12" "1 13" "2 21" "2 23" "3 31" "3 32"; do set -- $v; before[$2]=$(packets "$1" "ve$2"); done
t2=$(date +%s.%N)
on 1 stapctl solve hook_reach_1 --seed "$seed" > "$out/solve.log" 2>&1 || fail "the three-host solve"
t3=$(date +%s.%N)

diff <(plan_of "$out/one_solve.log") <(plan_of "$out/solve.log") || fail "the plan across hosts differs from one host's"
[ "$(plan_of "$out/solve.log" | grep -c '^  [0-9]/4 ')" -eq 8 ] || fail "no 4-step plan and execution in the solve's output"
for v in "1 12" "1 13" "2 21" "2 23" "3 31" "3 32"; do
  set -- $v
  crossed=$(( $(packets "$1" "ve$2") - ${before[$2]} ))
  [ "$crossed" -gt 0 ] || fail "no packets crossed ve$2 of host $1 during the solve"
  echo "ve$2 (host $1): $crossed packets during the solve"
done
# Nothing but UDP on the hosts' own addresses: no shared memory segment is needed, no multicast socket is open.
if on 3 ss -uanp | grep -E '239\.255|0\.0\.0\.0:7400' > "$out/multicast.log"; then fail "a multicast socket is open"; fi
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" \
  'BEGIN { printf "solve hook_reach_1 seed 0 (the second of two): one host %.2f s, three hosts %.2f s\n", b - a, d - c }'
echo "three-host graph test passed"
