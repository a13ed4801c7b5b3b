#!/bin/sh
# `adaptarm demo` prints the first arm's table (the paper's, by default) before the other arms'
# runs start, and its runs side by side (-j2) give the same table as one at a time (-j1): a
# lockstep run's results do not depend on its timing.
# usage: first_table_test.sh ADAPTARM CONFIG_DIR DOMAIN_BASE
set -eu
exe=$1 config=$2 domain=$3
dir=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$dir"' EXIT
cd "$dir"

# Two cases on the paper arm, one on a second robot file (the same arm under another name).
cp "$config/robots/two_link_paper.yaml" other_arm.yaml
sed -i 's/^name: two_link_paper/name: other_arm/' other_arm.yaml
cat > short.yaml <<YAML
name: short_sine
duration: 1.0
initial: { q: [0.0, 0.0], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }
metrics: { window_start: 0.5 }
YAML
for case in first second; do
  printf 'robot: %s\ncontroller: %s\nscenario: %s\n' "$config/robots/two_link_paper.yaml" \
    "$config/controllers/pd_robust.yaml" "$dir/short.yaml" > "$case.yaml"
done
printf 'robot: %s\ncontroller: %s\nscenario: %s\n' "$dir/other_arm.yaml" \
  "$config/controllers/pd_robust.yaml" "$dir/short.yaml" > third.yaml

for jobs in 1 2; do
  rc=0
  "$exe" demo -j "$jobs" --runs "$dir/first.yaml" "$dir/second.yaml" "$dir/third.yaml" \
    --controllers pd_robust computed_torque --domain-base "$domain" -o "results$jobs" > "demo$jobs.out" 2>&1 || rc=$?
  if [ "$rc" != 0 ]; then echo "FAIL: demo -j $jobs exited $rc:"; cat "demo$jobs.out"; exit 1; fi
  # The first table's line comes after the first arm's four runs and before the third case's two.
  order=$(grep -E '^\[demo( [0-9]/6\]|\] first table)' "demo$jobs.out" | sed -E 's/^\[demo ([0-9])\/6\].*/\1/; s/^\[demo\] first table.*/T/' | tr -d '\n')
  case $order in
    [1-4][1-4][1-4][1-4]T[56][56]) ;;
    *) echo "FAIL: demo -j $jobs: runs and first table in the order '$order' (expected runs 1-4, T, runs 5-6):"
       cat "demo$jobs.out"; exit 1 ;;
  esac
  # The first table has the first arm's runs (short_sine × 2 controllers × 2 cases) and no other.
  first=$(sed -n '/^\[demo\] first table/,/^\[demo [0-9]/p' "demo$jobs.out" | grep -c '^| short_sine |' || true)
  if [ "$first" != 8 ]; then
    echo "FAIL: demo -j $jobs: the first table has $first joint rows, expected 8 (4 runs × 2 joints):"
    cat "demo$jobs.out"; exit 1
  fi
done
if ! cmp -s results1/metrics.csv results2/metrics.csv; then
  echo "FAIL: the demo's metrics differ between -j 1 and -j 2:"
  diff results1/metrics.csv results2/metrics.csv || true
  exit 1
fi
echo "first_table_test: ok ($(($(wc -l < results1/metrics.csv) - 1)) rows, the same with -j 1 and -j 2)"
