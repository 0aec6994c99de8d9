# Sourced by the sbatch templates of launch_scripts/slurm/. sbatch runs a copy of the script from its spool
# directory, so the workspace comes from STAP_ROOT, which submit.sh exports (sbatch passes the environment on).
# shellcheck shell=bash
set -euo pipefail
: "${STAP_ROOT:?STAP_ROOT must name the workspace (submit.sh exports it; or sbatch --export=ALL,STAP_ROOT=...)}"
job_log() { printf '[%s %s] %s\n' "${SLURM_JOB_NAME:-job}" "${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:-}}_${SLURM_ARRAY_TASK_ID:-}" "$*"; }
job_die() { job_log "error: $*" >&2; exit 1; }
set +u
# shellcheck disable=SC1091
. "$STAP_ROOT/install/setup.bash"
set -u

# DDS for a job that starts components: shared memory only (config/dds/shm_only.xml: no socket leaves the node)
# and a domain id no other job on this node holds. The id is taken under a per-node lock file that this shell and
# every process it starts keep open, so the id is free again only when the last of them has exited.
stap_dds_isolate() {
  local dir=${STAP_DDS_LOCK_DIR:-/tmp/stap_dds_domains} id fd
  mkdir -p "$dir"
  for id in $(seq "${STAP_DDS_FIRST_DOMAIN:-1}" 232); do
    exec {fd}>"$dir/domain_$id.lock"
    if flock -n "$fd"; then
      export STAP_DOMAIN_ID=$id STAP_DDS_LOCK_FD=$fd
      export STAP_DDS_PROFILES_FILE="$STAP_ROOT/config/dds/shm_only.xml" STAP_DDS_PROFILE=stap_shm_only
      job_log "DDS: domain $STAP_DOMAIN_ID, shared memory only"
      return 0
    fi
    exec {fd}>&-
  done
  job_die "no free DDS domain on $(hostname) (all of ${STAP_DDS_FIRST_DOMAIN:-1}-232 are held)"
}
