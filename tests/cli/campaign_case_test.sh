#!/usr/bin/env bash
# `adaptarm campaign FILE -o DIR` and `--case ARM/LEVEL/DRAW/PLANT --controller C` (README, "Arms
# nobody here chose"): a one-case re-run reports the same worst-joint RMS e as the campaign's row,
# writes its series with --series, also with a nominal_friction_error; a case or controller that does not exist, and --series without
# --case, are errors naming the value (exit 1).
# usage: campaign_case_test.sh ADAPTARM CONFIG_DIR
set -euo pipefail
exe=$1 config=$2
source "$(dirname "$0")/../../tools/lib/script_support.sh"
start_work_dir adaptarm_campaign_case

cat >"$WORK/small.yaml" <<YAML
description: two draws of the three-link arm at uniform friction, short runs
seed: 19
cases_per_arm: 2
duration: 1.5
window_start: 0.5
control_period: 0.001
plants: [rk4]
arms: [$config/robots/three_link.yaml]
controllers: [$config/controllers/rbf_smc.yaml, $config/controllers/wavelet.yaml]
friction:
  - { name: uniform, coulomb: [0.2, 0.3], viscous: [0.1, 0.5] }
trajectory:
  amplitude: [0.1, 0.3]
  omega: [0.5, 1.5]
  velocity_fraction: 0.25
  offset_fraction: 0.3
  start_error: [0.01, 0.05]
  start_error_time: 0.016
pass: { worst_rms: 0.05 }
YAML

"$exe" campaign "$WORK/small.yaml" -j 2 -o "$WORK/all" >"$WORK/all.out" 2>&1 || { cat "$WORK/all.out"; fail "campaign exited non-zero"; }
[[ $(wc -l <"$WORK/all/campaign.csv") -eq 5 ]] || fail "campaign.csv: expected 4 rows: $(cat "$WORK/all/campaign.csv")"
for controller in rbf_smc wavelet; do
  row=$(awk -F, -v c=$controller '$1 == c && $4 == 2' "$WORK/all/campaign.csv")
  [[ -n $row ]] || fail "no campaign.csv row for $controller draw 2"
  expected=$(cut -d, -f6 <<<"$row")
  "$exe" campaign "$WORK/small.yaml" --case three_link/uniform/2/rk4 --controller $controller -o "$WORK/$controller" --series \
    >"$WORK/$controller.out" 2>&1 || { cat "$WORK/$controller.out"; fail "--case $controller exited non-zero"; }
  grep -q "^campaign case three_link/uniform/02/rk4 (draw 2)" "$WORK/$controller.out" || fail "--case header: $(head -1 "$WORK/$controller.out")"
  # The worst joint's RMS e after the window, from the one-case run's metrics.csv (column 8).
  worst=$(awk -F, 'NR > 1 && $8 > w { w = $8 } END { printf "%.10g", w }' "$WORK/$controller/metrics.csv")
  # campaign.csv prints 4 significant digits: equal to within its rounding.
  awk -v a="$expected" -v b="$worst" 'BEGIN { exit !(a > 0 && (a - b) * (a - b) <= (5e-4 * a) * (5e-4 * a)) }' ||
    fail "$controller draw 2: --case worst RMS e $worst, campaign.csv $expected"
  [[ $(wc -l <"$WORK/$controller/series.csv") -eq 1501 ]] || fail "$controller series.csv: $(wc -l <"$WORK/$controller/series.csv") lines, expected 1 + 1500 steps"
done

# With nominal_friction_error the controllers are told a friction off the plant's: a row still re-runs
# from --case alone, and differs from the same case with the exact nominal (computed torque, which
# feeds its nominal friction forward; RBF-SMC only sizes its weight bounds from it).
sed -e 's/^pass:/nominal_friction_error: [-0.5, 0.5]\npass:/' \
    -e "s|^controllers: .*|controllers: [$config/controllers/computed_torque.yaml]|" "$WORK/small.yaml" >"$WORK/error.yaml"
grep -q '^nominal_friction_error: \[-0.5, 0.5\]$' "$WORK/error.yaml" || fail "error.yaml: $(cat "$WORK/error.yaml")"
"$exe" campaign "$WORK/error.yaml" -j 2 -o "$WORK/error" >"$WORK/error.out" 2>&1 || { cat "$WORK/error.out"; fail "campaign with nominal_friction_error exited non-zero"; }
grep -q "nominal friction = the plant's x (1 + u), u in \[-0.5, 0.5\]" "$WORK/error/campaign.md" || fail "campaign.md does not state the error: $(head -5 "$WORK/error/campaign.md")"
expected=$(awk -F, '$1 == "computed_torque" && $4 == 2 { print $6 }' "$WORK/error/campaign.csv")
worst_of() {  # worst_of DIR: the worst joint's RMS e after the window of a --case run's metrics.csv (column 8)
  awk -F, 'NR > 1 && $8 > w { w = $8 } END { printf "%.10g", w }' "$1/metrics.csv"
}
for file in small error; do
  "$exe" campaign "$WORK/$file.yaml" --case three_link/uniform/2/rk4 --controller "$config/controllers/computed_torque.yaml" \
    -o "$WORK/ct_$file" >"$WORK/ct_$file.out" 2>&1 || { cat "$WORK/ct_$file.out"; fail "--case computed_torque on $file.yaml exited non-zero"; }
done
awk -v a="$expected" -v b="$(worst_of "$WORK/ct_error")" 'BEGIN { exit !(a > 0 && (a - b) * (a - b) <= (5e-4 * a) * (5e-4 * a)) }' ||
  fail "computed_torque draw 2 with nominal_friction_error: --case worst RMS e $(worst_of "$WORK/ct_error"), campaign.csv $expected"
[[ $(worst_of "$WORK/ct_error") != "$(worst_of "$WORK/ct_small")" ]] ||
  fail "computed_torque draw 2: the same worst RMS e with and without nominal_friction_error ($(worst_of "$WORK/ct_small"))"

expect_error() {  # expect_error MESSAGE ARGS...: exit 1 and MESSAGE on stderr
  local message=$1; shift
  set +e; "$exe" campaign "$WORK/small.yaml" "$@" >"$WORK/err.out" 2>&1; local rc=$?; set -e
  [[ $rc -eq 1 ]] || fail "campaign $*: exit $rc, expected 1: $(cat "$WORK/err.out")"
  grep -qF -- "$message" "$WORK/err.out" || fail "campaign $*: expected '$message' in: $(cat "$WORK/err.out")"
}
expect_error "--case 'three_link/uniform/3/rk4': no such case" --case three_link/uniform/3/rk4 --controller rbf_smc -o "$WORK/x"
expect_error "--case 'three_link': expected ARM/LEVEL/DRAW/PLANT" --case three_link --controller rbf_smc -o "$WORK/x"
expect_error "--controller 'nope': neither a controller of" --case three_link/uniform/1/rk4 --controller nope -o "$WORK/x"
expect_error "--controller and --series need --case" --series -o "$WORK/x"
echo "PASS: campaign --case equals its campaign row for rbf_smc and wavelet, and with nominal_friction_error; bad cases refused"
