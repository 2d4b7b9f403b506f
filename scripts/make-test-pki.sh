#!/usr/bin/env bash
# A test PKI for DDS Security (docs/security.md): an identity CA and a permissions CA, one
# identity per robot, one for the simulator and one for the launcher (the operator's tools),
# the governance document and one permissions document per participant, both S/MIME-signed
# by the permissions CA.
#
#   scripts/make-test-pki.sh OUT_DIR [AGENT_IDS...]        (default ids: 1 2 3 4 5)
#
# Layout (what config/cyclonedds-secure.xml reads through ${DFCOV_PKI_DIR} and ${DFCOV_IDENTITY}):
#   OUT_DIR/identity_ca.pem, permissions_ca.pem, governance.xml, governance.p7s
#   OUT_DIR/<name>/cert.pem, key.pem, permissions.xml, permissions.p7s
#     <name> = agent-<id> | sim | launcher
#   OUT_DIR/ca/  the CAs' private keys (keep them off the robots)
# Private keys are not encrypted: this is a test PKI. A fleet's real one is made the same way
# on a machine that keeps the CA keys offline.
set -euo pipefail

if [[ $# -lt 1 || "$1" == -h || "$1" == --help ]]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
out=$1
shift
ids=("$@")
[[ ${#ids[@]} -gt 0 ]] || ids=(1 2 3 4 5)
for id in "${ids[@]}"; do
  if ! [[ "$id" =~ ^[1-9][0-9]{0,4}$ ]] || (( id > 65535 )); then
    echo "make-test-pki.sh: agent id '$id' is not an integer in 1..65535" >&2
    exit 2
  fi
done
command -v openssl >/dev/null || { echo "make-test-pki.sh: openssl not found" >&2; exit 1; }

mkdir -p "$out/ca"
out=$(cd "$out" && pwd)
days=3650
# Permissions validity in the documents' own format (UTC).
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+${days} days" +%Y-%m-%dT%H:%M:%S)
# Every domain id the permissions parser accepts (0..230): launchers pick one from the pid.
domain_min=0
domain_max=230

quiet() { "$@" >/dev/null 2>&1 || { echo "make-test-pki.sh: failed: $*" >&2; "$@"; exit 1; }; }

make_ca() {  # name subject
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/$1_key.pem"
  quiet openssl req -x509 -new -key "$out/ca/$1_key.pem" -sha256 -days "$days" -subj "$2" \
    -out "$out/$1.pem"
}

# Identity certificates: the subject binds the participant's name (the agent id for a robot);
# the permissions grant below names the same subject.
subject_of() { echo "/O=dfcov/CN=dfcov-$1"; }
grant_subject_of() { echo "CN=dfcov-$1,O=dfcov"; }

make_identity() {  # name
  local dir="$out/$1"
  mkdir -p "$dir"
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  quiet openssl req -new -key "$dir/key.pem" -subj "$(subject_of "$1")" -out "$dir/cert.csr"
  quiet openssl x509 -req -in "$dir/cert.csr" -CA "$out/identity_ca.pem" -CAkey "$out/ca/identity_ca_key.pem" \
    -CAcreateserial -CAserial "$out/ca/identity_ca.srl" -days "$days" -sha256 -out "$dir/cert.pem"
  rm -f "$dir/cert.csr"
}

sign() {  # xml p7s
  quiet openssl smime -sign -in "$1" -text -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/ca/permissions_ca_key.pem"
}

make_ca identity_ca "/O=dfcov/CN=dfcov identity CA"
make_ca permissions_ca "/O=dfcov/CN=dfcov permissions CA"

# Governance: only authenticated participants join; discovery and liveliness encrypted; every
# dfcov topic encrypted (payload and submessage), read and write access controlled.
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>${domain_min}</min><max>${domain_max}</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>dfcov/*</topic_expression>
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
sign "$out/governance.xml" "$out/governance.p7s"

# Topic groups (firmware/dds topics.hpp, partitions.hpp). Agent-keyed topics travel in the
# writer's partition dfcov.agent.<id>, sensor data in its robot's dfcov.sensor.<id>, the rest in
# the default partition ("").
agent_keyed=(AgentPose AgentDescriptor AgentStatus CoverageSample CoverageTile WaypointClaim StepDone ConnectivityState)
sensor_topics=(MocapPose ProximityScan)
launcher_topics=(Mission DensityTile EStop)
sim_topics=(Mission DensityTile EStop SimClock)
default_partition_topics=(Mission DensityTile EStop SimClock)

topics_xml() { local t; for t in "$@"; do printf '<topic>dfcov/%s</topic>' "$t"; done; }
rule() {  # publish|subscribe partition topics...
  local kind=$1 partition=$2
  shift 2
  printf '        <%s><topics>%s</topics><partitions><partition>%s</partition></partitions></%s>\n' \
    "$kind" "$(topics_xml "$@")" "$partition" "$kind"
}

# Everybody reads everything (the partitions each topic travels in); publishing differs.
read_all() {
  rule subscribe 'dfcov.agent.*' "${agent_keyed[@]}"
  rule subscribe '' "${default_partition_topics[@]}"
  rule subscribe 'dfcov.sensor.*' "${sensor_topics[@]}"
}

write_permissions() {  # name publish-rules
  local name=$1 rules=$2 dir="$out/$1"
  cat > "$dir/permissions.xml" <<XML
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="dfcov-${name}">
      <subject_name>$(grant_subject_of "$name")</subject_name>
      <validity><not_before>${not_before}</not_before><not_after>${not_after}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>${domain_min}</min><max>${domain_max}</max></id_range></domains>
${rules}
$(read_all)
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
}

for id in "${ids[@]}"; do
  make_identity "agent-$id"
  # A robot publishes its own agent-keyed topics, in its own partition only.
  write_permissions "agent-$id" "$(rule publish "dfcov.agent.$id" "${agent_keyed[@]}")"
done
make_identity sim
write_permissions sim "$(rule publish '' "${sim_topics[@]}")
$(rule publish 'dfcov.sensor.*' "${sensor_topics[@]}")"
make_identity launcher
write_permissions launcher "$(rule publish '' "${launcher_topics[@]}")"

echo "make-test-pki.sh: PKI for agents ${ids[*]}, sim and launcher in $out"
