#!/usr/bin/env bash
# Throw-away DDS Security material for adaptarm's secure mode (docs/security.md):
#   tools/security/make_identities.sh OUTDIR [PEER...]
# writes into OUTDIR (absolute paths are baked into the per-identity vendor configs):
#   identity_ca.pem, permissions_ca.pem      the two CAs (their keys stay in OUTDIR/private/)
#   governance.p7s                           config/security/governance.xml, S/MIME signed
#   <role>/cert.pem key.pem                  identity: EC P-256 key, cert signed by the identity CA
#   <role>/permissions.xml .p7s              grant from config/security/roles.txt, signed
#   <role>/fastdds.xml cyclonedds.xml        --vendor-config files for either vendor
# for every role of roles.txt (plant, controller, supervisor, recorder, operator, rogue).
# PEER: an IPv4 address of a host the stack's Fast DDS participants run on (default 127.0.0.1,
# one host). The secure Fast DDS profile discovers by unicast to these peers only, no multicast
# (config/security/fastdds_secure.xml.in says why); Cyclone's configs keep their multicast discovery.
# Keys are unencrypted and CAs self-signed: for tests and demos, not for a real deployment.
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 OUTDIR [PEER...]" >&2
  exit 2
fi
peers=("${@:2}")
[[ ${#peers[@]} -gt 0 ]] || peers=(127.0.0.1)
PEER_LOCATORS=""
for peer in "${peers[@]}"; do
  [[ $peer =~ ^[0-9]{1,3}(\.[0-9]{1,3}){3}$ ]] || { echo "make_identities: PEER '$peer' is not an IPv4 address" >&2; exit 2; }
  PEER_LOCATORS+="${PEER_LOCATORS:+\n}          <locator><udpv4><address>$peer</address></udpv4></locator>"
done
command -v openssl >/dev/null || { echo "make_identities: openssl is not installed" >&2; exit 1; }
TEMPLATES="$(cd "$(dirname "$0")/../../config/security" && pwd)"
mkdir -p "$1/private"
OUT="$(cd "$1" && pwd)"
DAYS=3650

# Debian installs Cyclone's security plugins outside the loader path (libddsc0debian/).
PLUGIN_DIR=""
for lib in $(dpkg -L libddsc0debian 2>/dev/null | grep '/libdds_security_auth.so$') \
           /usr/lib/*/libddsc0debian/libdds_security_auth.so /usr/local/lib/libdds_security_auth.so; do
  if [[ -f $lib ]]; then PLUGIN_DIR="$(dirname "$lib")"; break; fi
done

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

make_ca() {  # NAME SUBJECT
  new_key "$OUT/private/$1.key"
  openssl req -x509 -new -key "$OUT/private/$1.key" -subj "$2" -days $DAYS -sha256 \
    -out "$OUT/$1.pem"
}
make_ca identity_ca "/O=adaptarm/CN=adaptarm identity CA"
make_ca permissions_ca "/O=adaptarm/CN=adaptarm permissions CA"

# DDS Security requires governance and permissions documents signed by the permissions CA as
# S/MIME text (OMG DDS Security 1.1 §9.4.1.2.3).
smime_sign() {  # IN OUT
  openssl smime -sign -text -in "$1" -out "$2" \
    -signer "$OUT/permissions_ca.pem" -inkey "$OUT/private/permissions_ca.key"
}
cp "$TEMPLATES/governance.xml" "$OUT/governance.xml"
smime_sign "$OUT/governance.xml" "$OUT/governance.p7s"

NOT_BEFORE="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
NOT_AFTER="$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)"

topic_block() {  # publish|subscribe TOPIC...
  local kind=$1; shift
  printf '        <%s>\n          <topics>\n' "$kind"
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
  printf '          </topics>\n        </%s>\n' "$kind"
}

roles=$(grep -v '^\s*#' "$TEMPLATES/roles.txt" | awk 'NF {print $1}' | sort -u)
for role in $roles; do
  dir="$OUT/$role"
  mkdir -p "$dir"
  new_key "$dir/key.pem"
  # One RDN: both vendors then compare the grant's subject with the certificate's trivially.
  openssl req -new -key "$dir/key.pem" -subj "/CN=$role" -out "$OUT/private/$role.csr"
  openssl x509 -req -in "$OUT/private/$role.csr" -CA "$OUT/identity_ca.pem" \
    -CAkey "$OUT/private/identity_ca.key" -CAcreateserial -CAserial "$OUT/private/identity_ca.srl" \
    -days $DAYS -sha256 -out "$dir/cert.pem" 2>/dev/null

  rules=""
  for kind in publish subscribe; do  # the XSD wants every publish before any subscribe
    topics=$(awk -v r="$role" -v k="$kind" '!/^\s*#/ && $1 == r && $2 == k {for (i = 3; i <= NF; ++i) print $i}' \
             "$TEMPLATES/roles.txt")
    # shellcheck disable=SC2086  # topic names have no spaces
    [[ -n $topics ]] && rules+="$(topic_block "$kind" $topics)"$'\n'
  done
  awk -v rules="${rules%$'\n'}" '{ if ($0 == "@RULES@") print rules; else print }' \
      "$TEMPLATES/permissions.xml.in" |
    sed -e "s|@NAME@|$role|g" -e "s|@SUBJECT@|CN=$role|g" \
        -e "s|@NOT_BEFORE@|$NOT_BEFORE|g" -e "s|@NOT_AFTER@|$NOT_AFTER|g" > "$dir/permissions.xml"
  smime_sign "$dir/permissions.xml" "$dir/permissions.p7s"

  sed -e "s|@DIR@|$OUT|g" -e "s|@NAME@|$role|g" -e "s|^@PEERS@\$|$PEER_LOCATORS|" \
    "$TEMPLATES/fastdds_secure.xml.in" > "$dir/fastdds.xml"
  if [[ -n $PLUGIN_DIR ]]; then
    sed -e "s|@DIR@|$OUT|g" -e "s|@NAME@|$role|g" -e "s|@PLUGIN_DIR@|$PLUGIN_DIR|g" \
      "$TEMPLATES/cyclonedds_secure.xml.in" > "$dir/cyclonedds.xml"
  fi
done
[[ -n $PLUGIN_DIR ]] || echo "make_identities: Cyclone DDS security plugins not found: no cyclonedds.xml written" >&2
echo "make_identities: CAs, governance and identities ($(echo $roles)) in $OUT"
