#!/usr/bin/env bash
# DDS Security for a STAP graph (Fast DDS builtin plugins: PKI-DH, Access-Permissions, AES-GCM-GMAC).
#
#   launch_scripts/security.sh create-keystore DIR [--component NAME TYPE[=CNAME][,TYPE[=CNAME]...]]...
#                                                  [--topics NAME FILE]... [--identity NAME SERVES CALLS]...
#
# Writes DIR/ca.cert.pem + ca.key.pem (one P-256 CA, identity CA and permissions CA at once),
# DIR/governance.xml + governance.p7s (every participant authenticates; discovery, liveliness, RTPS messages
# and every topic's metadata and data are encrypted; read and write access control on every topic) and, per
# identity, DIR/identities/NAME/{key.pem,cert.pem,permissions.xml,permissions.p7s} (subject CN=NAME), all
# signed by the CA with `openssl smime`. Start a secured graph with STAP_DDS_SECURITY=DIR: every participant
# then uses DIR/identities/<participant name>/ (a standalone component: its name; a container:
# stap_container; STAP_DDS_IDENTITY overrides).
#
# Permissions come from the components themselves: --component NAME TYPES grants identity NAME exactly the
# topics that `stapctl topics --component` reads from those components (the container's identity lists every
# component it hosts; STAP_SECURITY_PARAMS names their parameter file). --topics NAME FILE grants the topics
# of FILE, in that output's format ("publish TOPIC" / "subscribe TOPIC"). --identity NAME SERVES CALLS is for
# programs that are not components: SERVES and CALLS are comma-separated service prefixes ("-" for none,
# "*" for every service); a server of P may subscribe rq/stap/P* and publish rr/stap/P*, a caller the
# reverse, and it may publish and subscribe rt/stap/*. Every other topic is denied. Without options the
# keystore holds the demo graph's participants (below); with them, only those named.
set -euo pipefail

die() { printf '[security.sh] error: %s\n' "$*" >&2; exit 1; }
usage() { sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
bad_usage() { printf '[security.sh] error: %s\n' "$*" >&2; exit 2; }  # what was asked is malformed

# The demo graph's participants: kind (component | identity), name, and the component types or the
# serves/calls of a program (stapctl calls everything and echoes any topic).
default_identities() {
  cat <<'TABLE'
component sim sim_server::SimServer=sim
component skills skill_server::SkillServer=skills
component stap_container planner_server::PlannerServer=planner,task_planner_server::TaskPlannerServer=task_planner,executive::Executive=executive
component echo_server diagnostics::EchoServer=echo_server
component relay diagnostics::Relay=relay
identity stapctl - *
TABLE
}

# The granted topics of the identity being written: permissions_xml reads these.
publish=()
subscribe=()

grants_from_prefixes() {  # SERVES CALLS
  local serves=() calls=() prefix
  publish=("rt/stap/*"); subscribe=("rt/stap/*")
  [ "$1" = "-" ] || IFS=, read -ra serves <<<"$1"
  [ "$2" = "-" ] || IFS=, read -ra calls <<<"$2"
  for prefix in ${serves[@]+"${serves[@]}"}; do
    [ "$prefix" = "*" ] && prefix=""
    publish+=("rr/stap/$prefix*"); subscribe+=("rq/stap/$prefix*")
  done
  for prefix in ${calls[@]+"${calls[@]}"}; do
    [ "$prefix" = "*" ] && prefix=""
    publish+=("rq/stap/$prefix*"); subscribe+=("rr/stap/$prefix*")
  done
}

grants_from_file() {  # FILE (lines "publish TOPIC" / "subscribe TOPIC", as stapctl topics --component prints)
  local kind topic extra line=0
  publish=(); subscribe=()
  [ -r "$1" ] || die "topics file '$1' cannot be read"
  while read -r kind topic extra; do
    line=$((line + 1))
    [ -n "$kind" ] || continue
    [[ -z "$extra" && "$topic" =~ ^[A-Za-z0-9_/*]+$ ]] || die "$1:$line: expected 'publish TOPIC' or 'subscribe TOPIC'"
    case "$kind" in
      publish) publish+=("$topic") ;;
      subscribe) subscribe+=("$topic") ;;
      *) die "$1:$line: expected 'publish TOPIC' or 'subscribe TOPIC', got '$kind'" ;;
    esac
  done <"$1"
  [ "${#publish[@]}" -gt 0 ] || [ "${#subscribe[@]}" -gt 0 ] || die "$1 grants no topic"
}

# Asks the components for their topics: they are created and configured (not activated) on a domain of their
# own (STAP_TOPICS_DOMAIN, default 200), unsecured, so that no running graph sees them.
component_topics() {  # TYPES OUT
  local types=() args=() type
  IFS=, read -ra types <<<"$1"
  for type in "${types[@]}"; do args+=(--component "$type"); done
  if ! command -v stapctl >/dev/null && [ -f "$(dirname "$0")/../install/setup.bash" ]; then
    set +u; . "$(dirname "$0")/../install/setup.bash"; set -u  # the workspace's, as the other launch scripts do
  fi
  command -v stapctl >/dev/null || die "stapctl is not on PATH (source install/setup.bash)"
  env -u STAP_DDS_SECURITY -u STAP_DDS_IDENTITY stapctl --domain "${STAP_TOPICS_DOMAIN:-200}" topics "${args[@]}" \
    --params "$params" >"$2" 2>"$2.err" || die "stapctl topics ${args[*]}: $(cat "$2.err")"
  rm -f "$2.err"
}

topics_xml() {  # KIND(publish|subscribe) PATTERN...
  local kind="$1" pattern
  shift
  [ "$#" -gt 0 ] || return 0
  printf '        <%s><topics>\n' "$kind"
  for pattern in "$@"; do printf '          <topic>%s</topic>\n' "$pattern"; done
  printf '        </topics></%s>\n' "$kind"
}

permissions_xml() {  # NAME (grants in publish and subscribe)
  local name="$1"
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2040-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$(topics_xml publish ${publish[@]+"${publish[@]}"})
$(topics_xml subscribe ${subscribe[@]+"${subscribe[@]}"})
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
}

governance_xml() {
  cat <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
}

sign() {  # CA_DIR IN OUT
  openssl smime -sign -text -in "$2" -out "$3" -signer "$1/ca.cert.pem" -inkey "$1/ca.key.pem" 2>/dev/null ||
    die "could not sign $2"
}

create_identity() {  # DIR NAME (grants in publish and subscribe)
  local dir="$1" name="$2" id="$1/identities/$2"
  [[ "$name" =~ ^[A-Za-z0-9_.-]+$ ]] || die "identity '$name': use letters, digits, '_', '.', '-'"
  mkdir -p "$id"
  openssl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem" 2>/dev/null
  openssl req -new -key "$id/key.pem" -subj "/CN=$name" -out "$id/cert.csr" 2>/dev/null
  openssl x509 -req -in "$id/cert.csr" -CA "$dir/ca.cert.pem" -CAkey "$dir/ca.key.pem" -CAcreateserial \
    -days 3650 -sha256 -out "$id/cert.pem" 2>/dev/null || die "could not certify identity '$name'"
  rm -f "$id/cert.csr"
  permissions_xml "$name" >"$id/permissions.xml"
  sign "$dir" "$id/permissions.xml" "$id/permissions.p7s"
  chmod 600 "$id/key.pem"
}

create_keystore() {
  [ "$#" -ge 1 ] || usage
  local dir="$1"
  shift
  command -v openssl >/dev/null || die "openssl is not installed (launch_scripts/setup.sh installs it)"
  local identities=()
  while [ "$#" -gt 0 ]; do
    case "$1" in
      --identity) [ "$#" -ge 4 ] || bad_usage "expected --identity NAME SERVES CALLS, got '$*'"
                  identities+=("identity $2 $3 $4"); shift 4 ;;
      --component) [ "$#" -ge 3 ] || bad_usage "expected --component NAME TYPE[=NAME][,...], got '$*'"
                   identities+=("component $2 $3"); shift 3 ;;
      --topics) [ "$#" -ge 3 ] || bad_usage "expected --topics NAME FILE, got '$*'"
                identities+=("topics $2 $(cd "$(dirname "$3")" && pwd)/$(basename "$3")"); shift 3 ;;
      *) bad_usage "unknown option '$1' (--component, --topics, --identity)" ;;
    esac
  done
  [ "${#identities[@]}" -gt 0 ] || mapfile -t identities < <(default_identities)
  [ ! -e "$dir/ca.key.pem" ] || die "$dir already holds a keystore"
  [ -e "$dir" ] || created="$dir"
  mkdir -p "$dir"
  dir="$(cd "$dir" && pwd)"
  # A keystore is whole or absent: a failure (a component that does not configure) leaves none behind.
  trap '[ "${keystore_written:-}" = 1 ] || { [ -n "${created:-}" ] && rm -rf "$dir"; } || rm -f "$dir/ca.key.pem"' EXIT
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key.pem" 2>/dev/null
  openssl req -x509 -new -key "$dir/ca.key.pem" -subj "/CN=STAP DDS CA" -days 3650 -sha256 \
    -out "$dir/ca.cert.pem" 2>/dev/null || die "could not create the CA"
  chmod 600 "$dir/ca.key.pem"
  governance_xml >"$dir/governance.xml"
  sign "$dir" "$dir/governance.xml" "$dir/governance.p7s"
  # The components' parameters: the planning graph's (planning_graph.sh: the skill library of this checkout, the
  # planner on skills/), unless given.
  params="${STAP_SECURITY_PARAMS:-$dir/.component_params.yaml}"
  [ -n "${STAP_SECURITY_PARAMS:-}" ] ||
    cat >"$params" <<YAML
skills:
  parameters: {library_directory: "$(cd "$(dirname "$0")/.." && pwd)/models"}
planner:
  parameters: {skills: skill_server, skill_service: skills}
YAML
  local entry kind name a b
  for entry in "${identities[@]}"; do
    read -r kind name a b <<<"$entry"
    case "$kind" in
      identity) grants_from_prefixes "$a" "$b" ;;
      topics) grants_from_file "$a" ;;
      component) component_topics "$a" "$dir/.topics" && grants_from_file "$dir/.topics" && rm -f "$dir/.topics" ;;
    esac
    create_identity "$dir" "$name"
  done
  [ -n "${STAP_SECURITY_PARAMS:-}" ] || rm -f "$params"
  keystore_written=1
  printf '[security.sh] keystore %s: CA, governance, %d identities (%s)\n' "$dir" "${#identities[@]}" \
    "$(ls "$dir/identities" | tr '\n' ' ' | sed 's/ $//')"
}

case "${1:-}" in
  create-keystore) shift; create_keystore "$@" ;;
  -h|--help|"") usage ;;
  *) bad_usage "unknown command '$1' (create-keystore)" ;;
esac
