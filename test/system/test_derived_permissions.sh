#!/usr/bin/env bash
# DDS Security permissions derived from the components (launch_scripts/security.sh --component, from
# `stapctl topics --component`): what a component declares is exactly what it creates, a graph secured with
# the derived permissions works, and a component whose declared topics miss one it uses is denied it.
#   1. The relay's derived topics: its own service, the echo service it calls, the status heartbeat.
#   2. Unsecured, the live graph of echo_server and relay has exactly the topics derived for the two.
#   3. Secured with the derived permissions, stapctl's call through the relay reaches the echo server.
#   4. Secured with the relay's topics less its echo request topic, the same call fails: the relay may not
#      write the request, the echo server never sees it.
set -euo pipefail
root="$1"
. "$(dirname "$0")/workspace.sh"
work="$(mktemp -d)"
pids=()
cleanup() { for p in ${pids[@]+"${pids[@]}"}; do kill -INT "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }
export STAP_TOPICS_DOMAIN="${STAP_TOPICS_DOMAIN:-199}"

stapctl --domain "$STAP_TOPICS_DOMAIN" topics --component diagnostics::Relay=relay >"$work/relay.topics"
stapctl --domain "$STAP_TOPICS_DOMAIN" topics --component diagnostics::EchoServer=echo_server >"$work/echo.topics"
cat "$work/relay.topics"
for line in "subscribe rq/stap/relay/echoRequest" "publish rr/stap/relay/echoReply" \
            "publish rq/stap/echo_server/echoRequest" "subscribe rr/stap/echo_server/echoReply" \
            "publish rt/stap/component_status"; do
  grep -qx "$line" "$work/relay.topics" || fail "the relay's derived topics lack '$line'"
done
grep -q 'rq/stap/sim' "$work/relay.topics" && fail "the relay's derived topics name a service it does not call"

start_pair() {  # LOG_PREFIX [KEYSTORE]
  local env=()
  [ -z "${2:-}" ] || env=(STAP_DDS_SECURITY="$2")
  env ${env[@]+"${env[@]}"} echo_server_main --name echo_server >"$work/$1.echo.log" 2>&1 &
  pids+=($!)
  env ${env[@]+"${env[@]}"} relay_main --name relay >"$work/$1.relay.log" 2>&1 &
  pids+=($!)
  for f in "$work/$1.echo.log" "$work/$1.relay.log"; do
    for _ in $(seq 100); do grep -q "active:" "$f" && break; sleep 0.1; done
    grep -q "active:" "$f" || { cat "$f"; fail "$f: the component did not become active"; }
  done
}
stop_pair() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; wait "$p" || true; done; pids=(); }

# 2. What the live graph has equals what was derived (the derived patterns are for lazily created clients).
start_pair plain
stapctl --timeout 2 topics | awk '{print $1}' | sort >"$work/live"
stop_pair
cat "$work/relay.topics" "$work/echo.topics" | awk '$2 !~ /\*/ {print $2}' | sort -u >"$work/derived"
diff "$work/derived" "$work/live" || fail "the live graph's topics differ from the derived ones (< derived, > live)"

# 3. Secured with the derived permissions: the call goes through.
"$root/launch_scripts/security.sh" create-keystore "$work/keys" --component echo_server diagnostics::EchoServer=echo_server \
  --component relay diagnostics::Relay=relay --identity stapctl - '*' >/dev/null
grep -q '<topic>rq/stap/echo_server/echoRequest</topic>' "$work/keys/identities/relay/permissions.xml" ||
  fail "the relay's permissions lack its echo request topic"
start_pair secured "$work/keys"
STAP_DDS_SECURITY="$work/keys" stapctl --timeout 10 call relay/echo '{text: derived}' >"$work/call" ||
  { cat "$work/call"; fail "the call through the secured relay failed"; }
grep -q 'relay -> echo_server' "$work/call" || { cat "$work/call"; fail "the reply did not come through the relay"; }
stop_pair

# 4. The relay's declared topics less one it uses: denied.
grep -vx 'publish rq/stap/echo_server/echoRequest' "$work/relay.topics" >"$work/relay.missing"
"$root/launch_scripts/security.sh" create-keystore "$work/keys2" --component echo_server diagnostics::EchoServer=echo_server \
  --topics relay "$work/relay.missing" --identity stapctl - '*' >/dev/null
STAP_DDS_SECURITY="$work/keys2" echo_server_main --name echo_server >"$work/denied.echo.log" 2>&1 &
pids+=($!)
STAP_DDS_SECURITY="$work/keys2" relay_main --name relay >"$work/denied.relay.log" 2>&1 &
relay=$!
pids+=($relay)
for _ in $(seq 100); do grep -q "active:" "$work/denied.relay.log" && break; kill -0 "$relay" 2>/dev/null || break; sleep 0.1; done
if grep -q "active:" "$work/denied.relay.log"; then
  # Fast DDS let it create the writer: then the request must not get through.
  if STAP_DDS_SECURITY="$work/keys2" stapctl --timeout 10 call relay/echo '{text: denied}' >"$work/call2" 2>&1; then
    grep -q 'relay -> echo_server' "$work/call2" && { cat "$work/call2"; fail "the relay wrote a request its permissions deny"; }
  fi
  cat "$work/call2"
else
  # Access control refused the writer: the relay does not start, and says which topic.
  cat "$work/denied.relay.log"
  grep -q 'echo_server/echo' "$work/denied.relay.log" || fail "the denied relay's error does not name the topic"
fi
stop_pair
echo "derived permissions system test passed"
