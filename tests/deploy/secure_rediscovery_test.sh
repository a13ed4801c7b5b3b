#!/usr/bin/env bash
# secure_rediscovery_test.sh REPO ADAPTARM DOMAIN
# A secure process whose stack's peers have not all matched after --rediscover-after recreates its
# participant (a new GUID: every peer would authenticate it afresh) and says so, at most 3 times;
# then --start-timeout ends the start as before (exit 4, naming who is missing). A secure plant
# alone on its domain never sees its roster, so every bound is certain to pass, whatever the load.
# An insecure plant never recreates: nothing of its discovery can stall that way.
set -euo pipefail
repo=$1 adaptarm=$2 domain=$3
source "$repo/tools/lib/script_support.sh"
require_domains secure_rediscovery_test.sh "$domain" 1
start_work_dir adaptarm_secure_rediscovery
ids=$WORK/identities
"$repo/tools/security/make_identities.sh" "$ids" > /dev/null

failed=0
plant_alone() {  # LOG VENDOR [ARGS...]: exit code of a plant alone on DOMAIN
  local log=$1 vendor=$2; shift 2
  local rc=0
  ADAPTARM_ROSTER=recorder,supervisor,plant,controller \
    timeout 120 "$adaptarm" plant --run "$repo/config/runs/paper_nominal.yaml" --dds "$vendor" --domain "$domain" \
      --wait-for-supervisor --rediscover-after 1 --start-timeout 8 "$@" > "$log" 2>&1 || rc=$?
  echo "$rc"
}

for vendor in fastdds cyclonedds; do
  [[ -f $ids/plant/$vendor.xml ]] || { echo "FAIL: no $ids/plant/$vendor.xml (security plugins missing?)"; exit 1; }
  log=$WORK/$vendor.log
  rc=$(plant_alone "$log" "$vendor" --vendor-config "$ids/plant/$vendor.xml")
  recreated=$(grep -c 'recreating participant' "$log" || true)
  guids=$(sed -n 's/.*new participant \([^ ]*\) (attempt.*/\1/p; s/.*recreating participant \([^ ]*\) (new GUID.*/\1/p' "$log" | sort -u | wc -l)
  if (( rc != 4 || recreated != 3 || guids != 4 )) || ! grep -q 'the stack did not assemble within' "$log"; then
    echo "FAIL: secure $vendor plant alone: exit $rc (expected 4), $recreated recreations (expected 3), $guids distinct GUIDs (expected 4)"
    cat "$log"
    failed=1
  else
    echo "secure $vendor: 3 participants recreated (4 GUIDs), then exit 4: $(grep -m1 'did not assemble' "$log" | sed 's/.*\] //')"
  fi
  # The same without security: no recreation, the start timeout alone.
  log=$WORK/${vendor}_insecure.log
  rc=$(plant_alone "$log" "$vendor")
  if (( rc != 4 )) || grep -q 'recreating participant' "$log"; then
    echo "FAIL: insecure $vendor plant alone: exit $rc (expected 4) or it recreated its participant"
    cat "$log"
    failed=1
  fi
done
exit $failed
