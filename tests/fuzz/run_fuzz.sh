#!/usr/bin/env bash
# Runs the libFuzzer targets (tests/fuzz/fuzz_*.cpp).
#   tests/fuzz/run_fuzz.sh [--seconds N | --runs N] [--bin-dir DIR] [TARGET...]
# --seconds N (default 60): explores for N seconds per target, from a random seed; inputs
#   libFuzzer finds are kept in DIR/corpus/<target>/ for the next run. This is the soak.
# --runs N: a reproducible check (what ctest runs): the checked-in seeds, then N mutated inputs
#   from a fixed seed, address randomisation off (libFuzzer's comparison hints see pointer values)
#   and a scratch corpus, so every run on any machine executes the same inputs.
# Without --bin-dir, configures and builds them with clang into build-fuzz/ (at the repository
# root; -j2). Seeds: tests/fuzz/corpus/<target>/ (read only). Crashes, leaks and timeouts go to
# DIR/artifacts/, each target's whole output to DIR/artifacts/<target>.log. Reproduce with
# DIR/TARGET FILE; a fixed finding's input joins the seeds as corpus/<target>/regression_<what>.
# Exit status: 0 if no target found anything, 1 otherwise.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
seconds=60 runs="" bin_dir="" targets=()
while (($#)); do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
((${#targets[@]})) || targets=(fuzz_config fuzz_urdf fuzz_mcap fuzz_param_request fuzz_bridge fuzz_cdr)

if [[ -z $bin_dir ]]; then
  bin_dir=$repo/build-fuzz
  cmake -S "$here" -B "$bin_dir" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
  nice cmake --build "$bin_dir" -j2 --target "${targets[@]}"
fi

# Leaks count as findings; UBSan stops at the first report (also -fno-sanitize-recover).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp}  # third-party leaks, each explained
mkdir -p "$bin_dir/artifacts"
bin_dir=$(cd "$bin_dir" && pwd)  # libFuzzer reads and writes these paths while it runs: absolute
# setarch -R turns address randomisation off for the child. Where the kernel or a container's
# seccomp profile refuses it, the check still runs, only not bit-for-bit reproducible.
no_aslr=()
if [[ -n $runs ]]; then
  if setarch "$(uname -m)" -R true 2>/dev/null; then no_aslr=(setarch "$(uname -m)" -R)
  else echo "note: setarch -R refused here: address randomisation stays on, runs may differ"; fi
fi
failed=()
for target in "${targets[@]}"; do
  if [[ -n $runs ]]; then
    corpus=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_$target.XXXXXX")
    mode=(-seed=1 -runs="$runs" -reload=0)
    echo "== $target: $runs inputs from seed 1, seeds $here/corpus/$target"
  else
    corpus=$bin_dir/corpus/$target
    mkdir -p "$corpus"
    mode=(-max_total_time="$seconds")
    echo "== $target: ${seconds}s, seeds $here/corpus/$target"
  fi
  # -timeout: one input running > 10 s is a hang; -malloc_limit_mb: one allocation over 1 GiB
  # (a length field trusted before it is checked) is a finding, not an out-of-memory kill.
  if ! "${no_aslr[@]}" "$bin_dir/$target" "${mode[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
        -print_final_stats=1 -artifact_prefix="$bin_dir/artifacts/$target-" \
        "$corpus" "$here/corpus/$target" > "$bin_dir/artifacts/$target.log" 2>&1; then
    failed+=("$target")
  fi
  # The report's end here; the whole of it (a sanitizer's stack is long) stays in $target.log.
  grep -v -e '^#[0-9]' -e 'NEW_FUNC' "$bin_dir/artifacts/$target.log" | tail -n 60
  [[ -z $runs ]] || rm -rf "$corpus"
done
if ((${#failed[@]})); then
  echo "FINDINGS in ${failed[*]}: see $bin_dir/artifacts/"
  exit 1
fi
echo "no findings (${targets[*]}, ${runs:+$runs inputs}${runs:-${seconds}s} each)"
