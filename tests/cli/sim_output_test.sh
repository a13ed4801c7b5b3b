#!/usr/bin/env bash
# `adaptarm sim RUN -o DIR --series` as the README runs it: the metrics table on stdout, and in DIR
# metrics.csv, metrics.md (the same table) and series.csv with one row per step of the run, its
# first row the scenario's start state; --series without -o is an error naming the flag.
# usage: sim_output_test.sh ADAPTARM CONFIG_DIR
set -euo pipefail
exe=$1 config=$2
source "$(dirname "$0")/../../tools/lib/script_support.sh"
start_work_dir adaptarm_sim_output

cat >"$WORK/short.yaml" <<YAML
name: short_sine
duration: 1.5
initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }
metrics: { window_start: 0.5 }
YAML
printf 'robot: %s\ncontroller: %s\nscenario: %s\ncontrol_period: 0.001\n' "$config/robots/two_link_paper.yaml" \
  "$config/controllers/rbf_smc.yaml" "$WORK/short.yaml" >"$WORK/run.yaml"

"$exe" sim "$WORK/run.yaml" -o "$WORK/out" --series >"$WORK/stdout" 2>"$WORK/stderr" ||
  { cat "$WORK/stdout" "$WORK/stderr"; fail "sim -o --series exited non-zero"; }
for f in metrics.csv metrics.md series.csv; do [[ -s "$WORK/out/$f" ]] || fail "no $f in -o DIR"; done

# metrics.csv: a header and one row per joint, for this controller and scenario, finite numbers.
[[ $(head -1 "$WORK/out/metrics.csv") == controller,scenario,joint,* ]] || fail "metrics.csv header: $(head -1 "$WORK/out/metrics.csv")"
[[ $(wc -l <"$WORK/out/metrics.csv") -eq 3 ]] || fail "metrics.csv: expected 2 joint rows"
awk -F, 'NR > 1 && ($1 != "rbf_smc" || $2 != "short_sine" || $3 != NR - 1 || $8 !~ /^[0-9.e+-]+$/) { bad = 1 } END { exit bad }' \
  "$WORK/out/metrics.csv" || fail "metrics.csv rows: $(cat "$WORK/out/metrics.csv")"
# metrics.md is the table printed on stdout.
while read -r row; do
  grep -qxF -- "$row" "$WORK/stdout" || fail "metrics.md row not printed by sim: $row"
done < <(grep '^| short_sine' "$WORK/out/metrics.md")
[[ $(grep -c '^| short_sine | rbf_smc |' "$WORK/out/metrics.md") -eq 2 ]] || fail "metrics.md: expected 2 joint rows"
# The printed RMS e after the window is metrics.csv's, rounded.
csv_rms=$(awk -F, 'NR == 2 { print $8 }' "$WORK/out/metrics.csv")
md_rms=$(grep '^| short_sine | rbf_smc | 1 |' "$WORK/out/metrics.md" | awk -F'|' '{ gsub(/ /, "", $5); print $5 }')
awk -v a="$csv_rms" -v b="$md_rms" 'BEGIN { exit !(a > 0 && (a - b) * (a - b) <= (1e-3 * a) * (1e-3 * a)) }' ||
  fail "metrics.md RMS e $md_rms is not metrics.csv's $csv_rms"

# series.csv: a header naming t and the joints' columns, then one row per step (1.5 s at 1 ms).
header=$(head -1 "$WORK/out/series.csv")
[[ $header == t,* && $header == *q1* && $header == *q2* ]] || fail "series.csv header: $header"
rows=$(( $(wc -l <"$WORK/out/series.csv") - 1 ))
(( rows == 1500 || rows == 1501 )) || fail "series.csv: $rows rows for a 1500-step run"
# First row: t = 0 at the scenario's start state q = [0.1, -0.1].
q1=$(awk -F, -v h="$header" 'BEGIN { n = split(h, c, ","); for (i = 1; i <= n; ++i) if (c[i] == "q1") k = i } NR == 2 { print $1, $k }' "$WORK/out/series.csv")
read -r t0 q10 <<<"$q1"
awk -v t="$t0" -v q="$q10" 'BEGIN { exit !(t == 0 && q == 0.1) }' || fail "series.csv first row: t = $t0, q1 = $q10 (expected 0, 0.1)"
# Time advances one period a row.
awk -F, 'NR > 2 { d = $1 - prev; if (d < 0.00099 || d > 0.00101) bad = NR } NR > 1 { prev = $1 } END { if (bad) { print "row " bad; exit 1 } }' \
  "$WORK/out/series.csv" || fail "series.csv: t does not advance by the 1 ms period"

# --series without -o: an error naming the flag, nothing run.
rc=0; "$exe" sim "$WORK/run.yaml" --series >"$WORK/no_dir" 2>&1 || rc=$?
[[ $rc -ne 0 ]] && grep -q -- "--series needs --output DIR" "$WORK/no_dir" || { cat "$WORK/no_dir"; fail "--series without -o: rc $rc"; }
echo "sim -o DIR --series: metrics.csv, metrics.md, series.csv ($rows rows): OK"
