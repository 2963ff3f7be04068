#!/usr/bin/env bash
# Intruder material for the security tests, made from a genuine DIR of scripts/security-init.sh
# (which it reads, never changes) into OUT, one directory per intruder, each laid out like DIR:
#   selfsigned/  identity simu-1 with a self-signed certificate (its own CA) and the genuine documents
#   expired/     identity simu-1 whose certificate (genuine CA, same key) expired in 2021
#   tampered/    identity simu-1 whose signed permissions document has one byte changed after signing
#   otherkey/    identity simu-1 whose key.pem is the monitor's key
#   lenient/     the genuine identities with a governance without write access control on the nav
#                and IMU topics, signed by the genuine permissions CA: what the rest of the network
#                sees of a participant that skips its own access-control checks (a modified
#                library), since a participant applies only its own governance to itself.
# Usage: tests/security/make_intruders.sh DIR OUT
set -euo pipefail
dir=${1:?genuine DIR}
out=${2:?OUT}
rm -rf "$out"
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

copy_genuine() {  # NAME: the genuine layout, all identities
  mkdir -p "$out/$1"
  cp "$dir"/identity_ca.pem "$dir"/permissions_ca.pem "$dir"/governance.p7s "$dir"/governance.xml "$out/$1/"
  local id
  for id in "$dir"/*/; do
    id=$(basename "$id")
    [[ "$id" == ca ]] && continue
    cp -r "$dir/$id" "$out/$1/$id"
  done
}

# selfsigned: own key and self-signed certificate, which is also its identity CA.
mkdir -p "$out/selfsigned/simu-1"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/selfsigned/simu-1/key.pem" 2>/dev/null
openssl req -x509 -new -key "$out/selfsigned/simu-1/key.pem" -subj "/C=ZZ/O=tadds/CN=simu-1" -days 3650 \
  -out "$out/selfsigned/simu-1/cert.pem"
cp "$out/selfsigned/simu-1/cert.pem" "$out/selfsigned/identity_ca.pem"
cp "$dir"/permissions_ca.pem "$dir"/governance.p7s "$out/selfsigned/"
cp "$dir"/simu-1/permissions.p7s "$out/selfsigned/simu-1/"

# expired: re-issued by the genuine identity CA, valid 2020-01-01 .. 2021-01-01.
copy_genuine expired
mkdir -p "$tmp/db"
: > "$tmp/db/index.txt"
echo 1000 > "$tmp/db/serial"
cat > "$tmp/ca.cnf" <<CNF
[ ca ]
default_ca = c
[ c ]
database = $tmp/db/index.txt
new_certs_dir = $tmp/db
serial = $tmp/db/serial
default_md = sha256
policy = p
unique_subject = no
[ p ]
commonName = supplied
CNF
openssl req -new -key "$dir/simu-1/key.pem" -subj "/C=ZZ/O=tadds/CN=simu-1" -out "$tmp/expired.csr"
openssl ca -batch -notext -config "$tmp/ca.cnf" -cert "$dir/identity_ca.pem" -keyfile "$dir/ca/identity_ca.key" \
  -in "$tmp/expired.csr" -out "$out/expired/simu-1/cert.pem" -startdate 20200101000000Z -enddate 20210101000000Z \
  -preserveDN 2>/dev/null

# tampered: one byte of the signed content changed (DENY -> DENX).
copy_genuine tampered
sed -i '0,/<default>DENY</s//<default>DENX</' "$out/tampered/simu-1/permissions.p7s"
cmp -s "$dir/simu-1/permissions.p7s" "$out/tampered/simu-1/permissions.p7s" && { echo "tamper failed" >&2; exit 1; }

# otherkey: simu-1's certificate with the monitor's private key.
copy_genuine otherkey
cp "$dir/monitor/key.pem" "$out/otherkey/simu-1/key.pem"

# lenient: no write access control on the nav and IMU topics in this participant's own governance.
copy_genuine lenient
nav=$(sed -n 's/^nav_topic=//p' "$dir/manifest.txt")
imu=$(sed -n 's/^imu_topic=//p' "$dir/manifest.txt")
awk -v nav="$nav" -v imu="$imu" '
  /<topic_expression>/ { t = $0; gsub(/.*<topic_expression>|<\/topic_expression>.*/, "", t) }
  /<enable_write_access_control>/ && (t == nav || t == imu) { sub(/true/, "false") }
  { print }' "$dir/governance.xml" > "$out/lenient/governance.xml"
openssl smime -sign -text -in "$out/lenient/governance.xml" -out "$out/lenient/governance.p7s" \
  -signer "$dir/permissions_ca.pem" -inkey "$dir/ca/permissions_ca.key"
echo "make_intruders: $out: selfsigned expired tampered otherkey lenient"
