#!/usr/bin/env bash
# Lockstep over DDS vs a bare ping-pong, on this machine's loopback, in one run (SPEC §10).
#   bench/lockstep/run_lockstep_bench.sh [BUILD_DIR] [SECONDS] [--realtime SECONDS]
#     BUILD_DIR  default build (needs cli/adaptarm and bench/transport/bench_pingpong)
#     SECONDS    wall time of each lockstep stepping phase and of each ping-pong (default 15)
#     --realtime realtime 1 kHz Cyclone/Cyclone run length (default 60; 0 skips it)
#     --repeat N lockstep + ping-pong alternated N times per pairing, best rate of each kept
#                (a loaded machine slows one phase more than the other; default 1)
#     --pairings "fast-fast cyclone-cyclone ..." the pairings to run (default: all four)
#     --placement P where the lockstep processes, the ping-pongs and ddsperf run (default free):
#                free        wherever the scheduler puts them
#                one:LIST    every process on the CPUs LIST (adaptarm --cpus, taskset -c), e.g. one:0
#                split:A,B   plant process on CPU A, controller process on CPU B; ping on A, pong on B
#                crossed:A,B plant --cpus A --loop-cpu B, controller --cpus B --loop-cpu A: each
#                            process's middleware threads on the other's loop CPU; ping on A, pong on B
#                With a placement the ping-pong and ddsperf also run free, and every ratio is
#                against the faster of the two (a placement never lowers the denominator).
# Env: ADAPTARM_BENCH_DOMAIN first domain id (default 10; one fresh domain per run: 18 for the four
#      pairings and the realtime run, 23 with a --placement, 3 (4) more per pairing and --repeat);
#      REALTIME_PLANT_ARGS extra plant flags for (d), e.g. "--spin-us 200" or "--rt-priority 80".
#
# For every pairing plant/controller = fast/fast, cyclone/cyclone, fast/cyclone, cyclone/fast:
#  (a) lockstep: `adaptarm controller` + `adaptarm plant --mode lockstep --wait-for-readers 1
#      --stats`; a 2 s calibration run sizes --duration so the stepping lasts ~SECONDS of wall.
#      rate = stats.steps / (end - plant log "starting at t = 0"), end = the earlier of the plant's
#      and the controller's "stopped" lines (ms timestamps); discovery and start-up excluded;
#  (b) bench_pingpong, ping = the plant's vendor, pong = the controller's, same message types
#      (JointState -> JointCommand, 2 joints like the paper arm), lockstep QoS, same wall time,
#      both sides answering in their middleware callback as the lockstep plant and controller do
#      (the ratio's denominator; with a --placement also run free, the faster counts); and, for
#      reference, a ping waiting on its own thread;
#  (c) once (and once free with a --placement): Cyclone's ddsperf ping/pong (size 136), rate =
#      mean per-second "cnt";
#  (d) realtime 1 kHz Cyclone/Cyclone: deadline misses, state->command latency, period jitter.
set -uo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
BUILD=build
RUN_SECONDS=15
REALTIME_SECONDS=60
REPEAT=1
PAIRINGS="fast-fast cyclone-cyclone fast-cyclone cyclone-fast"  # --pairings "" = none (realtime only)
PLACEMENT=free
parse_options 2,34 --placement=PLACEMENT --realtime=REALTIME_SECONDS --repeat=REPEAT --pairings=PAIRINGS @BUILD @RUN_SECONDS -- "$@"
set_placement run_lockstep_bench "$PLACEMENT"
PINGPONG="$BUILD/bench/transport/bench_pingpong"
RUN_FILE="$REPO/config/runs/paper_nominal.yaml"
start_bench run_lockstep_bench 10 "$PINGPONG"

short() { [[ $1 == fastdds ]] && echo fast || echo cyclone; }

# lockstep PLANT_VENDOR CONTROLLER_VENDOR DURATION TAG -> "steps wall_s rate misses" (or "fail")
lockstep() {
  local pv=$1 cv=$2 dur=$3 tag=$4 dom=$DOMAIN
  DOMAIN=$(next_domain "$DOMAIN")
  local plog="$WORK/$tag.plant.log" clog="$WORK/$tag.controller.log" stats="$WORK/$tag.json"
  timeout $((RUN_SECONDS * 4 + 60)) "$ADAPTARM" controller --run "$RUN_FILE" --mode lockstep --dds "$cv" \
    --domain "$dom" --log-level info "${CONTROLLER_PLACE[@]}" >"$clog" 2>&1 &
  local cpid=$!
  BG+=("$cpid")
  timeout $((RUN_SECONDS * 4 + 60)) "$ADAPTARM" plant --run "$RUN_FILE" --mode lockstep --dds "$pv" --domain "$dom" \
    --duration "$dur" --wait-for-readers 1 --stats "$stats" --log-level info "${PLANT_PLACE[@]}" >"$plog" 2>&1
  local prc=$?
  wait "$cpid" 2>/dev/null
  BG=()
  local t0 t1 steps misses
  t0=$(log_ms "$plog" "starting at t = 0")
  # End of stepping: the plant's "stopped" line, or the controller's (it stops on the plant's
  # run_end, published right after the last step) when that is earlier: the plant's line comes
  # after its run_end flush, which can wait up to 5 s (Fast plant -> Cyclone controller).
  t1=$(log_ms "$plog" "stopped at step")
  local tc
  tc=$(log_ms "$clog" "\] stopped:")
  [[ -n "$tc" && -n "$t1" && "$tc" -lt "$t1" && "$tc" -gt "${t0:-0}" ]] && t1=$tc
  steps=$(json_num "$stats" steps 2>/dev/null)
  misses=$(json_num "$stats" deadline_misses 2>/dev/null)
  if [[ $prc -ne 0 || -z "$t0" || -z "$t1" || -z "$steps" ]]; then
    echo "lockstep $tag failed (plant rc $prc); plant log:" >&2
    tail -n 5 "$plog" >&2
    echo fail
    return
  fi
  awk -v s="$steps" -v a="$t0" -v b="$t1" -v m="$misses" \
    'BEGIN {d = b - a; if (d < 0) d += 86400000; if (d < 1) d = 1; printf "%d %.3f %.0f %s\n", s, d / 1000, s / (d / 1000), m}'
}

# pingpong PING_VENDOR PONG_VENDOR SECONDS WAIT(callback|thread) WHERE(placed|free)
#   -> "rate median_us p99_us" (or "fail")
# The pong ends by itself once the ping's endpoints are gone (their lease: up to ~20 s): it is
# not waited for here, only at the end (PONGS), so each ping-pong costs its own SECONDS.
PONGS=()
pingpong() {
  local ping=$1 pong=$2 secs=$3 wait=$4 where=$5 dom=$DOMAIN
  DOMAIN=$(next_domain "$DOMAIN")
  local ping_place=() pong_place=()
  [[ $where == placed ]] && ping_place=("${PING_PLACE[@]}") pong_place=("${PONG_PLACE[@]}")
  "${pong_place[@]}" "$PINGPONG" --role pong --dds "$pong" --domain "$dom" --joints 2 \
    --seconds "$(awk -v s="$secs" 'BEGIN{print s + 30}')" >/dev/null 2>&1 &
  PONGS+=("$!")
  BG+=("$!")
  local out
  out=$("${ping_place[@]}" "$PINGPONG" --role ping --dds "$ping" --domain "$dom" --joints 2 --seconds "$secs" --wait "$wait" 2>&1)
  local rate med p99
  rate=$(sed -n 's/.*rate=\([0-9.]*\)\/s.*/\1/p' <<<"$out")
  med=$(sed -n 's/.*median_us=\([0-9.]*\).*/\1/p' <<<"$out")
  p99=$(sed -n 's/.*p99_us=\([0-9.]*\).*/\1/p' <<<"$out")
  if [[ -z "$rate" ]]; then echo "pingpong $ping->$pong ($where) failed: $out" >&2; echo fail; return; fi
  echo "$rate $med $p99"
}

# ddsperf WHERE(placed|free) -> "rate half_rtt_us" (or "n/a")
ddsperf_rate() {
  local where=$1 dom=$DOMAIN
  DOMAIN=$(next_domain "$DOMAIN")
  local ping_place=() pong_place=()
  [[ $where == placed ]] && ping_place=("${PING_PLACE[@]}") pong_place=("${PONG_PLACE[@]}")
  "${pong_place[@]}" ddsperf -i "$dom" -D $((RUN_SECONDS + 5)) pong >/dev/null 2>&1 &
  local pid=$!
  BG+=("$pid")
  "${ping_place[@]}" ddsperf -i "$dom" -D "$RUN_SECONDS" ping size 136 >"$WORK/ddsperf.$where.log" 2>&1
  wait "$pid" 2>/dev/null
  # Per-second lines "... size 136 mean 21.0us min ... 50% 20.2us ... cnt 23621"; skip the first.
  awk '/ size [0-9]+ mean / {n++; c1 = 0; h1 = 0; for (i = 1; i < NF; i++) {
        if ($i == "cnt") c1 = $(i + 1); if ($i == "50%") { v = $(i + 1); sub("us", "", v); h1 = v } }
        if (n == 1) { fc = c1; fh = h1; next } c += c1; h += h1; k++ }
        END { if (k) printf "%.0f %.1f\n", c / k, h / k; else if (n) printf "%.0f %.1f\n", fc, fh; else print "n/a" }' \
    "$WORK/ddsperf.$where.log"
}

placed() { [[ $PLACEMENT != free ]]; }
echo "# adaptarm lockstep bench: $(date -u '+%Y-%m-%d %H:%M:%S UTC'), $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# ${RUN_SECONDS} s per phase; run file $(basename "$RUN_FILE"); placement $PLACEMENT" \
     "(plant ${PLANT_PLACE[*]:-free}, controller ${CONTROLLER_PLACE[*]:-free})"
rows=()
long() { [[ $1 == fast ]] && echo fastdds || echo cyclonedds; }
for name in $PAIRINGS; do
  pv=$(long "${name%-*}") cv=$(long "${name#*-}")
  [[ "$(short "$pv")-$(short "$cv")" == "$name" ]] || { echo "run_lockstep_bench: unknown pairing '$name'" >&2; exit 1; }
  # Calibration: 2000 steps give the rate that sizes the measured run.
  read -r _ _ cal_rate _ <<<"$(lockstep "$pv" "$cv" 2 "$name.cal")"
  [[ "$cal_rate" =~ ^[0-9]+$ ]] || cal_rate=5000
  duration=$(awk -v r="$cal_rate" -v s="$RUN_SECONDS" 'BEGIN {d = r * s / 1000; if (d < 2) d = 2; printf "%.0f\n", d}')
  best_ls=0 best_pp=0 best_free=0 best_th=0 steps=fail pp_med=- pp_p99=-
  for ((rep = 0; rep < REPEAT; rep++)); do
    read -r r_steps r_wall r_ls r_misses <<<"$(lockstep "$pv" "$cv" "$duration" "$name.$rep")"
    [[ "$r_steps" == fail ]] && continue
    read -r r_pp r_med r_p99 <<<"$(pingpong "$pv" "$cv" "$r_wall" callback placed)"
    read -r r_th _ _ <<<"$(pingpong "$pv" "$cv" "$r_wall" thread placed)"
    r_free=-
    if placed; then read -r r_free _ _ <<<"$(pingpong "$pv" "$cv" "$r_wall" callback free)"; fi
    echo "# $name: lockstep $r_steps steps in $r_wall s = $r_ls/s ($r_misses deadline misses);" \
         "ping-pong $r_pp/s, RTT median $r_med us, p99 $r_p99 us; ping waiting on a thread $r_th/s;" \
         "$(placed && echo "ping-pong free $r_free/s; ")load $(cut -d' ' -f1 /proc/loadavg)" >&2
    if [[ "$r_th" =~ ^[0-9]+$ ]] && ((r_th > best_th)); then best_th=$r_th; fi
    if [[ "$r_free" =~ ^[0-9]+$ ]] && ((r_free > best_free)); then best_free=$r_free; fi
    if ((r_ls > best_ls)); then best_ls=$r_ls steps=$r_steps wall=$r_wall misses=$r_misses; fi
    if [[ "$r_pp" =~ ^[0-9]+$ ]] && ((r_pp > best_pp)); then best_pp=$r_pp pp_med=$r_med pp_p99=$r_p99; fi
  done
  if [[ "$steps" == fail ]]; then
    rows+=("$name fail - - - - - - - -"); continue
  fi
  rows+=("$name $best_ls $best_pp $steps $wall $misses $pp_med $pp_p99 $best_th $best_free")
done

# (c) ddsperf (Cyclone both sides, its own types; prints RTT/2 and a per-second count): once, and
# with a placement once free as well; the faster is the anchor.
dd_rate="n/a" dd_half="" dd_note=""
if command -v ddsperf >/dev/null; then
  read -r dd_rate dd_half <<<"$(ddsperf_rate placed)"
  if placed; then
    read -r dd_free dd_free_half <<<"$(ddsperf_rate free)"
    dd_note="ddsperf placed $dd_rate rt/s, free ${dd_free:-n/a} rt/s"
    if [[ "$dd_free" =~ ^[0-9]+$ ]] && { ! [[ "$dd_rate" =~ ^[0-9]+$ ]] || ((dd_free > dd_rate)); }; then
      dd_rate=$dd_free dd_half=$dd_free_half
    fi
  fi
else
  echo "# ddsperf not installed (apt-get install cyclonedds-tools)" >&2
fi

# The denominator: the ping-pong at the bench's placement, or free when that is faster.
better() { awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 > a + 0) print b; else print a }'; }
echo
printf '| %-15s | %13s | %14s | %14s | %5s | %22s | %12s | %9s |\n' "plant-ctrl" "lockstep rt/s" "ping-pong rt/s" \
  "ping-pong free" "ratio" "ping-pong, thread wait" "ddsperf rt/s" "/ ddsperf"
printf '|%s|%s|%s|%s|%s|%s|%s|%s|\n' "-----------------" "--------------:" "---------------:" "---------------:" \
  "------:" "-----------------------:" "-------------:" "----------:"
for row in "${rows[@]}"; do
  read -r name ls pp _ _ _ _ _ th free <<<"$row"
  placed || free=-
  denominator=$(better "$pp" "$free")
  ratio=$(awk -v a="$ls" -v b="$denominator" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.0f %%", 100 * a / b; else print "-" }')
  of_dd=$(awk -v a="$ls" -v b="$dd_rate" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.0f %%", 100 * a / b; else print "-" }')
  printf '| %-15s | %13s | %14s | %14s | %5s | %22s | %12s | %9s |\n' "$name" "$ls" "$pp" "$free" "$ratio" "$th" "$dd_rate" "$of_dd"
done
echo "ratio = lockstep / the faster of the placed and the free callback ping-pong"
[[ -n "$dd_note" ]] && echo "$dd_note"
[[ -n "$dd_half" ]] && echo "ddsperf (Cyclone/Cyclone, size 136): median printed latency $dd_half us = RTT/2"
echo "details (steps, stepping wall s, deadline misses, placed ping-pong median/p99 RTT us):"
for row in "${rows[@]}"; do
  read -r name _ _ steps wall misses med p99 _ _ <<<"$row"
  echo "  $name: $steps steps, $wall s, $misses misses; ping-pong RTT median $med us, p99 $p99 us"
done

# (d) realtime 1 kHz, Cyclone/Cyclone.
if ((REALTIME_SECONDS > 0)); then
  dom=$DOMAIN; DOMAIN=$(next_domain "$DOMAIN")
  stats="$WORK/realtime.json"
  timeout $((REALTIME_SECONDS + 60)) "$ADAPTARM" controller --run "$RUN_FILE" --mode realtime --period 0.001 \
    --dds cyclonedds --domain "$dom" >"$WORK/rt.controller.log" 2>&1 &
  cpid=$!; BG+=("$cpid")
  timeout $((REALTIME_SECONDS + 60)) "$ADAPTARM" plant --run "$RUN_FILE" --mode realtime --period 0.001 \
    --dds cyclonedds --domain "$dom" --duration "$REALTIME_SECONDS" --wait-for-readers 1 --stats "$stats" \
    ${REALTIME_PLANT_ARGS:-} >"$WORK/rt.plant.log" 2>&1
  prc=$?
  wait "$cpid" 2>/dev/null; BG=()
  echo
  if [[ $prc -ne 0 || ! -s "$stats" ]]; then
    echo "realtime run failed (plant rc $prc):"; tail -n 5 "$WORK/rt.plant.log"
  else
    read -r lmed lp99 lmax <<<"$(json_obj "$stats" latency_us)"
    read -r jmed jp99 jmax <<<"$(json_obj "$stats" period_jitter_us)"
    echo "realtime 1 kHz cyclone-cyclone, ${REALTIME_SECONDS} s${REALTIME_PLANT_ARGS:+ (plant $REALTIME_PLANT_ARGS)}: steps $(json_num "$stats" steps)," \
         "deadline misses $(json_num "$stats" deadline_misses), safe-mode entries $(json_num "$stats" safe_mode_entries)"
    echo "  state->command latency us: median $lmed, p99 $lp99, max $lmax"
    echo "  period jitter us:          median $jmed, p99 $jp99, max $jmax"
  fi
fi
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
# The pongs end once their pings' endpoints are gone (a killed Fast DDS process leaves /dev/shm files).
for p in "${PONGS[@]}"; do wait "$p" 2>/dev/null; done
