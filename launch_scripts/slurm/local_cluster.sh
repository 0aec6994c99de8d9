#!/usr/bin/env bash
# A single-node SLURM cluster on 127.0.0.1, configured and run entirely inside one directory: for the tests and to
# try the templates of this directory without a cluster. Debian's slurm-wlm 22.05 and munge (launch_scripts/setup.sh).
#
#   launch_scripts/slurm/local_cluster.sh start DIR [CPUS]   # writes DIR/slurm.conf, starts munged, slurmctld, slurmd
#   export SLURM_CONF=DIR/slurm.conf                         # then sbatch, squeue, sacct-less scontrol work
#   launch_scripts/slurm/local_cluster.sh stop DIR           # stops the three daemons it started (by their pids)
#
# Nothing outside DIR is read or written: its own munge key and socket (AuthInfo names the socket), its own state
# and spool, ports picked free on 127.0.0.1, the node called by this host's name with address 127.0.0.1
# (SlurmctldHost=<host>(127.0.0.1)), no cgroups (proctrack/linuxproc, task/none), no accounting.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR [CPUS]" >&2; exit 2; }
[ $# -ge 2 ] || usage
action=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)
cpus=${3:-$(nproc)}
say() { printf '[local_cluster] %s\n' "$*"; }

stop_daemons() {
  local name pid
  for name in slurmd slurmctld munged; do
    [ -s "$dir/$name.pid" ] || continue
    pid=$(cat "$dir/$name.pid")
    if kill "$pid" 2>/dev/null; then
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$dir/$name.pid"
  done
}

# A TCP port on 127.0.0.1 that nothing listens on now.
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

case "$action" in
  stop) stop_daemons; say "stopped (logs in $dir)"; exit 0 ;;
  start) ;;
  *) usage ;;
esac

for tool in munged slurmctld slurmd sbatch; do
  command -v "$tool" >/dev/null || { echo "[local_cluster] error: $tool not found (launch_scripts/setup.sh installs slurm-wlm and munge)" >&2; exit 1; }
done
stop_daemons
host=$(hostname -s)
user=$(id -un)
mkdir -p "$dir/state" "$dir/spool/$host" "$dir/munge"
chmod 700 "$dir/munge"
[ -s "$dir/munge/munge.key" ] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none; chmod 600 "$dir/munge/munge.key"; }
socket="$dir/munge/munge.socket"
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done

cat > "$dir/slurm.conf" <<EOF
# Written by launch_scripts/slurm/local_cluster.sh: one node, this host, on 127.0.0.1.
ClusterName=stap_local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1
MpiDefault=none
# IPv6 enabled makes Slurm resolve with AF_UNSPEC: in a network namespace with only loopback, glibc answers AF_INET
# lookups with AI_ADDRCONFIG by "Name or service not known". NoInAddrAny/NoCtldInAddrAny bind the daemons to the
# address of this host's name (127.0.0.1 here) instead of every address.
CommunicationParameters=EnableIPv6,NoInAddrAny,NoCtldInAddrAny
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
Waittime=0
MaxArraySize=10001
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"

munged --force --socket="$socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munge/munged.seed"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$host"

# Ready when the node is idle and takes jobs.
for _ in $(seq 100); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  [ "$state" = "idle" ] && { say "up: SLURM_CONF=$SLURM_CONF, node $host ($cpus CPUs), ports $ctld_port/$slurmd_port"; exit 0; }
  sleep 0.2
done
echo "[local_cluster] error: the node did not become idle (state '${state:-none}'); logs in $dir" >&2
tail -n 20 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
stop_daemons
exit 1
