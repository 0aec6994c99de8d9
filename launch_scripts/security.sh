#!/usr/bin/env bash
# DDS Security for a STAP graph (Fast DDS builtin plugins: PKI-DH, Access-Permissions, AES-GCM-GMAC).
#
#   launch_scripts/security.sh create-keystore DIR [--identity NAME SERVES CALLS]...
#
# Writes DIR/ca.cert.pem + ca.key.pem (one P-256 CA, identity CA and permissions CA at once),
# DIR/governance.xml + governance.p7s (every participant authenticates; discovery, liveliness, RTPS messages
# and every topic's metadata and data are encrypted; read and write access control on every topic) and, per
# identity, DIR/identities/NAME/{key.pem,cert.pem,permissions.xml,permissions.p7s} (subject CN=NAME), all
# signed by the CA with `openssl smime`. Start a secured graph with STAP_DDS_SECURITY=DIR: every participant
# then uses DIR/identities/<participant name>/ (a standalone component: its name; a container:
# stap_container; STAP_DDS_IDENTITY overrides).
#
# Permissions follow what each identity declares: SERVES and CALLS are comma-separated service prefixes
# ("-" for none, "*" for every service). A server of prefix P may subscribe rq/stap/P* and publish rr/stap/P*; a caller the reverse;
# everyone may publish and subscribe rt/stap/* (component status, latched state). Every other topic is
# denied. Without --identity the keystore holds the demo graph's participants (below); with it, only those named.
set -euo pipefail

die() { printf '[security.sh] error: %s\n' "$*" >&2; exit 1; }
usage() { sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

# name | serves | calls  (the demo graph: components and their own services; the container hosts planner,
# executive and task_planner and calls sim, skills and its own components; stapctl calls everything)
default_identities() {
  cat <<'TABLE'
sim sim/ -
skills skills/ -
stap_container planner/,executive/,task_planner/ sim/,skills/,planner/,task_planner/
echo_server echo_server/ -
relay relay/ echo_server/
stapctl - *
TABLE
}

topics_xml() {  # KIND(publish|subscribe) PATTERN...
  local kind="$1" pattern
  shift
  [ "$#" -gt 0 ] || return 0
  printf '        <%s><topics>\n' "$kind"
  for pattern in "$@"; do printf '          <topic>%s</topic>\n' "$pattern"; done
  printf '        </topics></%s>\n' "$kind"
}

permissions_xml() {  # NAME SERVES CALLS
  local name="$1" serves=() calls=() prefix
  local publish=("rt/stap/*") subscribe=("rt/stap/*")
  [ "$2" = "-" ] || IFS=, read -ra serves <<<"$2"
  [ "$3" = "-" ] || IFS=, read -ra calls <<<"$3"
  if [ "${#serves[@]}" -gt 0 ]; then
    for prefix in "${serves[@]}"; do
      [ "$prefix" = "*" ] && prefix=""
      publish+=("rr/stap/$prefix*"); subscribe+=("rq/stap/$prefix*")
    done
  fi
  if [ "${#calls[@]}" -gt 0 ]; then
    for prefix in "${calls[@]}"; do
      [ "$prefix" = "*" ] && prefix=""
      publish+=("rq/stap/$prefix*"); subscribe+=("rr/stap/$prefix*")
    done
  fi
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
$(topics_xml publish "${publish[@]}")
$(topics_xml subscribe "${subscribe[@]}")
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

create_identity() {  # DIR NAME SERVES CALLS
  local dir="$1" name="$2" id="$1/identities/$2"
  [[ "$name" =~ ^[A-Za-z0-9_.-]+$ ]] || die "identity '$name': use letters, digits, '_', '.', '-'"
  mkdir -p "$id"
  openssl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem" 2>/dev/null
  openssl req -new -key "$id/key.pem" -subj "/CN=$name" -out "$id/cert.csr" 2>/dev/null
  openssl x509 -req -in "$id/cert.csr" -CA "$dir/ca.cert.pem" -CAkey "$dir/ca.key.pem" -CAcreateserial \
    -days 3650 -sha256 -out "$id/cert.pem" 2>/dev/null || die "could not certify identity '$name'"
  rm -f "$id/cert.csr"
  permissions_xml "$name" "$3" "$4" >"$id/permissions.xml"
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
    [ "$1" = "--identity" ] && [ "$#" -ge 4 ] || die "expected --identity NAME SERVES CALLS, got '$*'"
    identities+=("$2 $3 $4")
    shift 4
  done
  [ "${#identities[@]}" -gt 0 ] || mapfile -t identities < <(default_identities)
  [ ! -e "$dir/ca.key.pem" ] || die "$dir already holds a keystore"
  mkdir -p "$dir"
  dir="$(cd "$dir" && pwd)"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key.pem" 2>/dev/null
  openssl req -x509 -new -key "$dir/ca.key.pem" -subj "/CN=STAP DDS CA" -days 3650 -sha256 \
    -out "$dir/ca.cert.pem" 2>/dev/null || die "could not create the CA"
  chmod 600 "$dir/ca.key.pem"
  governance_xml >"$dir/governance.xml"
  sign "$dir" "$dir/governance.xml" "$dir/governance.p7s"
  local entry name serves calls
  for entry in "${identities[@]}"; do
    read -r name serves calls <<<"$entry"
    create_identity "$dir" "$name" "$serves" "$calls"
  done
  printf '[security.sh] keystore %s: CA, governance, %d identities (%s)\n' "$dir" "${#identities[@]}" \
    "$(ls "$dir/identities" | tr '\n' ' ' | sed 's/ $//')"
}

case "${1:-}" in
  create-keystore) shift; create_keystore "$@" ;;
  -h|--help|"") usage ;;
  *) die "unknown command '$1' (create-keystore)" ;;
esac
