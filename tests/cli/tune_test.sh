#!/usr/bin/env bash
# `adaptarm tune` as the README runs it, on a 3-point grid of a short run with a grid held-out
# case and a --held-out run: the progress on stderr, OUT/<controller>.yaml (the winner, a
# controller file that `sim` runs), OUT/tune.csv and OUT/tune.md (every point ranked, the held-out
# scores beside), OUT/points/ (one file per point). The ranking is checked independently: `sim` of
# each point file gives the worst-joint RMS e that tune.csv reports, the winner has the lowest,
# and -j 1 gives the same tune.csv as -j 2. A grid key the controller lacks is an error naming it.
# usage: tune_test.sh ADAPTARM CONFIG_DIR
set -euo pipefail
exe=$1 config=$2
source "$(dirname "$0")/../../tools/lib/script_support.sh"
start_work_dir adaptarm_tune

scenario() {  # name amplitude
  cat <<YAML
name: $1
duration: 2.0
initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: $2, omega: 1.0 }
metrics: { window_start: 1.0 }
YAML
}
scenario short_sine 0.5 >"$WORK/short.yaml"
scenario wide_sine 0.8 >"$WORK/wide.yaml"
for r in short wide; do
  printf 'robot: %s\ncontroller: %s\nscenario: %s\ncontrol_period: 0.001\n' "$config/robots/two_link_paper.yaml" \
    "$config/controllers/wavelet.yaml" "$WORK/$r.yaml" >"$WORK/${r}_run.yaml"
done
cat >"$WORK/grid.yaml" <<YAML
params:
  wavelet.gain: [2, 20, 200]
held_out:
  - { name: start_off, initial: { q: [0.3, -0.4] } }
YAML

tune() {  # jobs output
  "$exe" tune "$WORK/short_run.yaml" --grid "$WORK/grid.yaml" --held-out "$WORK/wide_run.yaml" -j "$1" -o "$2" \
    >"$2.stdout" 2>"$2.stderr" || { cat "$2.stdout" "$2.stderr"; fail "tune -j $1 exited non-zero"; }
}
out=$WORK/out
tune 2 "$out"

# Progress: what runs where, then the bar up to 9 of 9 runs (3 points x 3 cases).
grep -qF "[tune] wavelet (" "$out.stderr" && grep -qF ": 3 points x 3 case(s) = 9 runs on 2 threads" "$out.stderr" ||
  { cat "$out.stderr"; fail "no '[tune] ... 3 points x 3 case(s) = 9 runs on 2 threads' on stderr"; }
grep -qE '^\[tune\] \[#+\] 9/9 100%' "$out.stderr" || { cat "$out.stderr"; fail "the progress bar never reached 9/9"; }

# Files.
for f in wavelet.yaml tune.csv tune.md points/point_0001.yaml points/point_0002.yaml points/point_0003.yaml; do
  [[ -s "$out/$f" ]] || fail "no $f in OUT"
done
[[ ! -e "$out/points/point_0004.yaml" ]] || fail "more point files than grid points"
for p in 1 2 3; do
  gain=$(grep -o 'gain: *[0-9.e+-]*' "$out/points/point_000$p.yaml" | head -1)
  [[ -n $gain ]] || fail "points/point_000$p.yaml names no wavelet gain"
done

# tune.csv: header, 3 ranked rows, held-out columns for both held-out cases.
header=$(head -1 "$out/tune.csv")
[[ $header == rank,point,wavelet.gain,worst_rms_e_after_rad,* ]] || fail "tune.csv header: $header"
[[ $header == *held_out_start_off_rad* && $header == *held_out_* ]] || fail "tune.csv has no held-out columns: $header"
[[ $(tr ',' '\n' <<<"$header" | grep -c '^held_out_') -eq 2 ]] || fail "tune.csv: expected 2 held-out columns: $header"
[[ $(wc -l <"$out/tune.csv") -eq 4 ]] || fail "tune.csv: expected 3 rows"
awk -F, 'NR > 1 && $1 != NR - 1 { exit 1 }' "$out/tune.csv" || fail "tune.csv rows not ranked 1..3"
# tune.md: the summary and a row per point.
grep -q '^- winner: point [123]: wavelet.gain = ' "$out/tune.md" || fail "tune.md names no winner: $(head -20 "$out/tune.md")"
grep -q '^- held out start_off: ' "$out/tune.md" || fail "tune.md: no held-out start_off line"
grep -q '^- held out wide_run: ' "$out/tune.md" || fail "tune.md: no line for the --held-out run"

# Independently: sim of each point file on the tuning run gives tune.csv's worst-joint RMS e.
best_point="" best_rms=""
while IFS=, read -r rank point gain rms _; do
  [[ $rank == rank ]] && continue
  "$exe" sim "$WORK/short_run.yaml" --controller "$out/points/point_000$point.yaml" -o "$WORK/sim_$point" >/dev/null 2>&1 ||
    fail "sim of points/point_000$point.yaml failed"
  # (tune.csv prints 4 significant digits)
  sim_rms=$(awk -F, 'NR > 1 && $8 > m { m = $8 } END { printf "%.4g\n", m }' "$WORK/sim_$point/metrics.csv")
  [[ $rms == "$sim_rms" ]] || fail "point $point (gain $gain): tune.csv says worst RMS e $rms, sim of its file $sim_rms"
  if [[ -z $best_rms ]] || awk -v a="$sim_rms" -v b="$best_rms" 'BEGIN { exit !(a < b) }'; then best_point=$point best_rms=$sim_rms; fi
done <"$out/tune.csv"
winner=$(awk -F, 'NR == 2 { print $2 }' "$out/tune.csv")
[[ $winner == "$best_point" ]] || fail "tune ranked point $winner first; sim says point $best_point tracks best ($best_rms rad)"
# The winner file is that point's controller file (plus its header) and runs.
diff <(grep -v '^#' "$out/wavelet.yaml") <(grep -v '^#' "$out/points/point_000$winner.yaml") >/dev/null ||
  fail "wavelet.yaml is not points/point_000$winner.yaml"
head -1 "$out/wavelet.yaml" | grep -q "^# adaptarm tune winner: point $winner of 3" || fail "winner header: $(head -1 "$out/wavelet.yaml")"
"$exe" sim "$WORK/short_run.yaml" --controller "$out/wavelet.yaml" >/dev/null 2>&1 || fail "sim of the winner file failed"

# The result does not depend on -j.
tune 1 "$WORK/out1"
diff "$out/tune.csv" "$WORK/out1/tune.csv" || fail "tune.csv of -j 1 differs from -j 2"

# A key the controller file does not have: an error naming it, exit 1 (no table written).
printf 'params:\n  wavelet.no_such_gain: [1, 2]\n' >"$WORK/bad_grid.yaml"
rc=0; "$exe" tune "$WORK/short_run.yaml" --grid "$WORK/bad_grid.yaml" -o "$WORK/bad" >"$WORK/bad.log" 2>&1 || rc=$?
[[ $rc -eq 1 ]] && grep -q "no_such_gain" "$WORK/bad.log" || { cat "$WORK/bad.log"; fail "an unknown grid key: rc $rc"; }
echo "adaptarm tune: progress, winner, tune.csv/md, points/, held-out, ranking = sim, -j independent: OK"
