#!/usr/bin/env bash
# Runs one component process and starts it again whenever it dies, with exponential back-off.
#
#   supervise.sh [--backoff S] [--max-backoff S] [--stable-after S] [--max-restarts N] -- COMMAND [ARGS...]
#
# A process that ends by a signal or with a non-zero status is restarted after the back-off (--backoff, default
# 1 s, doubled after every restart up to --max-backoff, default 30 s; back to --backoff once a run lasted
# --stable-after seconds, default 60). A process that exits 0 (a clean shutdown) is not restarted: the supervisor
# exits 0 too. SIGTERM to the supervisor (and SIGINT, unless the shell that started it in the background made
# it ignore SIGINT, as non-interactive shells do) goes to the process, which is not restarted then; the
# supervisor exits with its status. Every start gets STAP_RESTARTS=N (0 first), which the component reports in its
# heartbeat (stapctl list, RESTARTS). --max-restarts N gives up after N restarts (default: never). Unless
# STAP_DDS_PROFILE or STAP_DDS_PROFILES_FILE names a profile, the process runs on stap_loopback_restartable
# (config/dds/loopback.xml: the default profile without shared memory, whose ports Fast DDS 2.9.1 does not
# always recover after a crash).
# Lines "[supervise.sh] ..." on stderr say what happened (exit status or signal, run time, next start).
set -euo pipefail

usage() {
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
  exit "${1:-0}"
}
say() { printf '[supervise.sh] %s\n' "$*" >&2; }

backoff=1 max_backoff=30 stable_after=60 max_restarts=-1
number() { [[ "$2" =~ ^[0-9]+([.][0-9]+)?$ ]] || { say "error: $1 needs a non-negative number, not '$2'"; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --backoff) number "$1" "${2-}"; backoff="$2"; shift 2 ;;
    --max-backoff) number "$1" "${2-}"; max_backoff="$2"; shift 2 ;;
    --stable-after) number "$1" "${2-}"; stable_after="$2"; shift 2 ;;
    --max-restarts) [[ "${2-}" =~ ^[0-9]+$ ]] || { say "error: --max-restarts needs an integer"; exit 2; }
      max_restarts="$2"; shift 2 ;;
    -h|--help) usage 0 ;;
    --) shift; break ;;
    *) say "error: unknown option '$1' (the command comes after --)"; usage 2 >&2 ;;
  esac
done
[ $# -gt 0 ] || { say "error: no command to supervise (give it after --)"; exit 2; }

# Job control: the process gets a process group of its own and its default SIGINT (a non-interactive shell
# would start it with SIGINT ignored); a terminal's Ctrl-C reaches the supervisor, which passes it on once.
set -m
child=""
stopping=0
forward() {  # the supervisor's SIGINT/SIGTERM: stop the process for good
  stopping=1
  [ -n "$child" ] && kill "-$1" "$child" 2>/dev/null || true
}
trap 'forward INT' INT
trap 'forward TERM' TERM

# A crashed process must come back able to hear its peers (see loopback.xml); clients keep their profile and
# reach it over UDP.
[ -n "${STAP_DDS_PROFILE-}${STAP_DDS_PROFILES_FILE-}" ] || export STAP_DDS_PROFILE=stap_loopback_restartable
restarts=0
delay="$backoff"
name="$(basename "$1")"
while :; do
  started=$SECONDS
  STAP_RESTARTS="$restarts" "$@" &
  child=$!
  status=0
  # `wait` returns early when a trapped signal arrives; wait again until the process is really gone.
  while :; do
    wait "$child" && status=0 || status=$?
    kill -0 "$child" 2>/dev/null || break
  done
  ran=$((SECONDS - started))
  [ "$stopping" -eq 0 ] || exit "$status"
  if [ "$status" -eq 0 ]; then
    say "$name exited cleanly after ${ran} s; not restarting"
    exit 0
  fi
  how="status $status"
  [ "$status" -gt 128 ] && how="signal $(kill -l $((status - 128)) 2>/dev/null || echo $((status - 128)))"
  if [ "$max_restarts" -ge 0 ] && [ "$restarts" -ge "$max_restarts" ]; then
    say "$name died ($how) after ${ran} s; $restarts restarts already, giving up"
    exit "$status"
  fi
  [ "$ran" -lt "${stable_after%.*}" ] || delay="$backoff"
  restarts=$((restarts + 1))
  say "$name died ($how) after ${ran} s; restart $restarts in ${delay} s"
  sleep "$delay" &
  wait $! || true
  [ "$stopping" -eq 0 ] || exit "$status"
  delay="$(awk -v d="$delay" -v m="$max_backoff" 'BEGIN { d *= 2; print (d > m ? m : d) }')"
done
