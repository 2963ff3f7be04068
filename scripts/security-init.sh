#!/usr/bin/env bash
# DDS-Security material of a tadds network, made with openssl (nothing of it is committed):
#   - two certificate authorities (ECDSA P-256, self-signed): the identity CA signs one identity
#     certificate per role instance, the permissions CA signs (S/MIME) the governance document and
#     one permissions document per role;
#   - identities: mins, simu-<id> per SIMU station, align, monitor (and latency with --latency),
#     each a directory with cert.pem, key.pem, permissions.xml and the signed permissions.p7s;
#   - governance.xml / governance.p7s: only authenticated participants may join; discovery and
#     liveliness are encrypted; the data of the tadds topics is encrypted (AES-GCM) and every
#     submessage signed (GMAC); read and write access control on every topic.
#   - manifest.txt: what was made, for which topics and stations, valid from when until when.
# Least privilege (docs/security.md): mins publishes the navigation topic only; simu-<id> publishes
# the IMU topic only; align subscribes to navigation and IMU and publishes the alignment topic;
# monitor subscribes to the three topics and publishes nothing; latency publishes and subscribes
# the `tadds latency` topics only.
#
# Usage: scripts/security-init.sh DIR [options]
#   --stations 1,2       SIMU station ids (sensor_id), one identity each (default: 1, the built-in scenario's)
#   --imu-topic T        ImuSample topic name (default tadds/imu); likewise --nav-topic, --alignment-topic
#   --days N             validity of certificates and permissions from now (default 3650)
#   --org O              subject organisation (default tadds); --country CC (default ZZ)
#   --latency            also the latency identity and the governance rules of `tadds latency`'s
#                        secure cases (topics <prefix>/.../tadds.latency.participant.secure_{auth,sign,encrypt}/...)
#   --force              replace what DIR holds (without it, an existing DIR/manifest.txt is an error)
#
# Subjects are CN=<identity>,O=<org>,C=<country>; the permissions documents name them in that order,
# which is the order Fast DDS compares. The CA private keys are written to DIR/ca/: on real hosts
# they stay on the machine that signs, and each host gets the CA certificates, the governance and
# only its own identity directory.
set -euo pipefail
set -f  # no globbing: topic patterns such as */x/* are words, not file names

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; }
die() { echo "security-init: $*" >&2; exit 2; }

dir=""
stations="1"
imu_topic="tadds/imu"
nav_topic="tadds/nav"
alignment_topic="tadds/alignment"
days=3650
org="tadds"
country="ZZ"
latency=0
force=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --stations) stations=${2:?--stations needs a list}; shift 2 ;;
    --imu-topic) imu_topic=${2:?}; shift 2 ;;
    --nav-topic) nav_topic=${2:?}; shift 2 ;;
    --alignment-topic) alignment_topic=${2:?}; shift 2 ;;
    --days) days=${2:?}; shift 2 ;;
    --org) org=${2:?}; shift 2 ;;
    --country) country=${2:?}; shift 2 ;;
    --latency) latency=1; shift ;;
    --force) force=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [[ -z "$dir" ]] || die "one DIR only (got '$dir' and '$1')"; dir=$1; shift ;;
  esac
done
[[ -n "$dir" ]] || { usage >&2; die "give the output directory"; }
command -v openssl >/dev/null 2>&1 || die "openssl not found (Debian package openssl; scripts/install-deps.sh installs it)"
[[ "$days" =~ ^[0-9]+$ && "$days" -ge 1 ]] || die "--days must be a whole number >= 1 (got '$days')"
[[ "$stations" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--stations must be a comma-separated list of sensor ids (got '$stations')"
[[ "$country" =~ ^[A-Z]{2}$ ]] || die "--country must be two capital letters (got '$country')"
for t in "$imu_topic" "$nav_topic" "$alignment_topic"; do
  [[ "$t" =~ ^[A-Za-z0-9_/]+$ ]] || die "topic '$t': use letters, digits, '_' and '/' only (as tadds topics)"
done
[[ "$org" =~ ^[A-Za-z0-9_.\ -]+$ ]] || die "--org: letters, digits, space, '_', '.', '-' only (got '$org')"

if [[ -e "$dir/manifest.txt" && $force -eq 0 ]]; then
  die "$dir already holds security material ($dir/manifest.txt); give --force to replace it"
fi
if [[ -e "$dir" && ! -d "$dir" ]]; then die "$dir exists and is not a directory"; fi
if [[ $force -eq 1 && -d "$dir" ]]; then
  # Only what this script makes: never a directory it did not write.
  [[ -z "$(ls -A "$dir")" || -e "$dir/manifest.txt" ]] ||
    die "$dir is not empty and not made by security-init (no manifest.txt): not replacing it"
  find "$dir" -mindepth 1 -delete
fi
mkdir -p "$dir/ca"
chmod 700 "$dir/ca"
dir=$(cd "$dir" && pwd)

# Validity: from an hour ago (a little clock skew between hosts) for --days days.
not_before_epoch=$(( $(date -u +%s) - 3600 ))
not_after_epoch=$(( not_before_epoch + 3600 + days * 86400 ))
ossl_date() { date -u -d "@$1" +%Y%m%d%H%M%SZ; }
xml_date() { date -u -d "@$1" +%Y-%m-%dT%H:%M:%S; }
nb_ossl=$(ossl_date "$not_before_epoch"); na_ossl=$(ossl_date "$not_after_epoch")
nb_xml=$(xml_date "$not_before_epoch"); na_xml=$(xml_date "$not_after_epoch")

subject_args() { echo "/C=$country/O=$org/CN=$1"; }       # openssl -subj order (C first) ...
subject_name() { echo "CN=$1,O=$org,C=$country"; }         # ... is CN,O,C in RFC 2253, as Fast DDS compares

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/ext.cnf" <<'EOF'
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ identity_ext ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; chmod 600 "$1"; }

# A CA: its own key and a self-signed certificate with the stated validity (openssl ca -selfsign).
make_ca() {
  local name=$1 cn=$2
  local db="$tmp/db_$name"
  mkdir -p "$db"
  : > "$db/index.txt"
  openssl rand -hex 16 > "$db/serial"
  cat > "$db/ca.cnf" <<EOF
[ ca ]
default_ca = this_ca
[ this_ca ]
database = $db/index.txt
new_certs_dir = $db
serial = $db/serial
default_md = sha256
policy = any_policy
unique_subject = no
copy_extensions = none
[ any_policy ]
commonName = supplied
EOF
  new_key "$dir/ca/$name.key"
  openssl req -new -key "$dir/ca/$name.key" -subj "$(subject_args "$cn")" -out "$tmp/$name.csr"
  openssl ca -batch -notext -selfsign -config "$db/ca.cnf" -keyfile "$dir/ca/$name.key" -in "$tmp/$name.csr" \
    -out "$dir/$name.pem" -startdate "$nb_ossl" -enddate "$na_ossl" -extfile "$tmp/ext.cnf" -extensions ca_ext \
    -preserveDN 2>"$tmp/ca.log" || { cat "$tmp/ca.log" >&2; die "cannot make $name"; }
}

make_identity() {
  local name=$1
  local db="$tmp/db_identity_ca"
  mkdir -p "$dir/$name"
  new_key "$dir/$name/key.pem"
  openssl req -new -key "$dir/$name/key.pem" -subj "$(subject_args "$name")" -out "$tmp/$name.csr"
  openssl ca -batch -notext -config "$db/ca.cnf" -cert "$dir/identity_ca.pem" -keyfile "$dir/ca/identity_ca.key" \
    -in "$tmp/$name.csr" -out "$dir/$name/cert.pem" -startdate "$nb_ossl" -enddate "$na_ossl" \
    -extfile "$tmp/ext.cnf" -extensions identity_ext -preserveDN 2>"$tmp/ca.log" ||
    { cat "$tmp/ca.log" >&2; die "cannot sign the identity certificate of $name"; }
}

sign() {  # S/MIME (clear-signed, text) with the permissions CA, as DDS-Security expects
  openssl smime -sign -text -in "$1" -out "$2" -signer "$dir/permissions_ca.pem" -inkey "$dir/ca/permissions_ca.key" ||
    die "cannot sign $1"
}

topic_list() { local t; for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done; }

# One permissions document: grant for the identity's subject, publish / subscribe lists, deny the rest.
make_permissions() {
  local name=$1 pub=$2 sub=$3 rules=""
  # shellcheck disable=SC2086
  [[ -n "$pub" ]] && rules+="        <publish>
          <topics>
$(topic_list $pub)
          </topics>
        </publish>
"
  # shellcheck disable=SC2086
  [[ -n "$sub" ]] && rules+="        <subscribe>
          <topics>
$(topic_list $sub)
          </topics>
        </subscribe>
"
  cat > "$dir/$name/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- tadds permissions of identity '$name' (scripts/security-init.sh). Everything not allowed here is denied. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="tadds_$name">
      <subject_name>$(subject_name "$name")</subject_name>
      <validity>
        <not_before>$nb_xml</not_before>
        <not_after>$na_xml</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
$rules      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/$name/permissions.xml" "$dir/$name/permissions.p7s"
}

topic_rule() {  # expression metadata_protection data_protection
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$3</data_protection_kind>
        </topic_rule>
EOF
}

make_ca identity_ca "tadds identity CA"
make_ca permissions_ca "tadds permissions CA"

ids=(mins)
IFS=',' read -r -a station_ids <<< "$stations"
for s in "${station_ids[@]}"; do ids+=("simu-$s"); done
ids+=(align monitor)
[[ $latency -eq 1 ]] && ids+=(latency)

latency_topics="*/tadds.latency.participant.secure_*/*"
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- tadds governance (scripts/security-init.sh): authenticated participants only, discovery and
     liveliness encrypted, tadds data encrypted (AES-GCM) and its submessages signed (GMAC). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
  topic_rule "$nav_topic" SIGN ENCRYPT
  topic_rule "$imu_topic" SIGN ENCRYPT
  topic_rule "$alignment_topic" SIGN ENCRYPT
  if [[ $latency -eq 1 ]]; then
    # `tadds latency` cost ladder: authentication and access control only; + signed submessages;
    # + encrypted data (the tadds topics' own protection).
    topic_rule "*/tadds.latency.participant.secure_auth/*" NONE NONE
    topic_rule "*/tadds.latency.participant.secure_sign/*" SIGN NONE
    topic_rule "*/tadds.latency.participant.secure_encrypt/*" SIGN ENCRYPT
  fi
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} > "$dir/governance.xml"
sign "$dir/governance.xml" "$dir/governance.p7s"

for id in "${ids[@]}"; do
  make_identity "$id"
  case "$id" in
    mins) make_permissions "$id" "$nav_topic" "" ;;
    simu-*) make_permissions "$id" "$imu_topic" "" ;;
    align) make_permissions "$id" "$alignment_topic" "$nav_topic $imu_topic" ;;
    monitor) make_permissions "$id" "" "$nav_topic $imu_topic $alignment_topic" ;;
    latency) make_permissions "$id" "$latency_topics" "$latency_topics" ;;
  esac
done

{
  echo "# tadds DDS-Security material made by scripts/security-init.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "valid_from=$nb_xml"
  echo "valid_until=$na_xml"
  echo "imu_topic=$imu_topic"
  echo "nav_topic=$nav_topic"
  echo "alignment_topic=$alignment_topic"
  echo "stations=$stations"
  echo "identities=${ids[*]}"
  for id in "${ids[@]}"; do echo "subject.$id=$(subject_name "$id")"; done
} > "$dir/manifest.txt"

echo "security-init: $dir: identities ${ids[*]} (subjects CN=<identity>,O=$org,C=$country), valid $nb_xml .. $na_xml UTC"
echo "security-init: topics nav '$nav_topic', imu '$imu_topic', alignment '$alignment_topic'; CA keys in $dir/ca/ (keep them off the hosts)"
