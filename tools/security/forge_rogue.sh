#!/usr/bin/env bash
# The forged rogue of the secure-mode tests (docs/security.md):
#   tools/security/forge_rogue.sh IDS
# IDS is a tools/security/make_identities.sh output. Writes IDS/rogue_forged/: the "rogue"
# certificate's grant widened to every topic and signed, with the governance, by a permissions
# CA of its own, and fastdds.xml / cyclonedds.xml naming them. Locally consistent, so its
# participant starts; every legitimate peer checks grants against the real permissions CA.
set -euo pipefail
[[ $# -eq 1 ]] || { echo "usage: $0 IDS" >&2; exit 2; }
ids=$(cd "$1" && pwd)
forged=$ids/rogue_forged
mkdir -p "$forged"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$forged/ca.key" 2>/dev/null
openssl req -x509 -new -key "$forged/ca.key" -subj "/O=adaptarm/CN=adaptarm permissions CA" -days 30 \
  -out "$forged/permissions_ca.pem"
sed -e '/<publish>/,/<\/subscribe>/d' "$ids/rogue/permissions.xml" |
  sed -e 's|</domains>|</domains>\n        <publish><topics><topic>*</topic></topics></publish>\n        <subscribe><topics><topic>*</topic></topics></subscribe>|' \
  > "$forged/permissions.xml"
for doc in permissions:"$forged/permissions.xml" governance:"$ids/governance.xml"; do
  openssl smime -sign -text -in "${doc#*:}" -out "$forged/${doc%%:*}.p7s" \
    -signer "$forged/permissions_ca.pem" -inkey "$forged/ca.key"
done
for vendor in fastdds cyclonedds; do
  [[ -f $ids/rogue/$vendor.xml ]] || continue
  sed -e "s|$ids/permissions_ca.pem|$forged/permissions_ca.pem|" \
      -e "s|$ids/governance.p7s|$forged/governance.p7s|" \
      -e "s|$ids/rogue/permissions.p7s|$forged/permissions.p7s|" \
      "$ids/rogue/$vendor.xml" > "$forged/$vendor.xml"
done
