#!/usr/bin/env bash
# Runs the libFuzzer targets (tests/fuzz/fuzz_*.cpp) for a fixed time each.
#   tests/fuzz/run_fuzz.sh [--seconds N] [--bin-dir DIR] [TARGET...]
# Without --bin-dir, configures and builds them with clang into build-fuzz/ (at the repository
# root; -j2). Seeds: tests/fuzz/corpus/<target>/ (read only); inputs libFuzzer finds go to
# DIR/corpus/<target>/ and crashes/leaks/timeouts to DIR/artifacts/ (reproduce: DIR/TARGET FILE).
# Exit status: 0 if no target found anything, 1 otherwise.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
seconds=60 bin_dir="" targets=()
while (($#)); do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
((${#targets[@]})) || targets=(fuzz_config fuzz_urdf fuzz_mcap fuzz_param_request)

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
failed=()
for target in "${targets[@]}"; do
  corpus=$bin_dir/corpus/$target
  mkdir -p "$corpus"
  echo "== $target: ${seconds}s, seeds $here/corpus/$target"
  # -timeout: one input running > 10 s is a hang; -malloc_limit_mb: one allocation over 1 GiB
  # (a length field trusted before it is checked) is a finding, not an out-of-memory kill.
  if ! "$bin_dir/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
        -print_final_stats=1 -artifact_prefix="$bin_dir/artifacts/$target-" \
        "$corpus" "$here/corpus/$target" 2>&1 | tail -n 40; then
    failed+=("$target")
  fi
done
if ((${#failed[@]})); then
  echo "FINDINGS in ${failed[*]}: see $bin_dir/artifacts/"
  exit 1
fi
echo "no findings (${targets[*]}, ${seconds}s each)"
