#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/, `fuzz` CMake preset) and run each one for a short time on a copy of its seed
# corpus. Exits non-zero when any target reports a crash, sanitizer error, uncaught exception, leak, timeout or
# out-of-memory (libFuzzer's reproducer is kept and its path printed), or when a target does not build.
#
#   bash scripts/run-fuzzers.sh [SECONDS_PER_TARGET] [BUILD_DIR]
#
#   SECONDS_PER_TARGET  fuzzing time per target, default 5
#   BUILD_DIR           default <repo>/build-fuzz; configured with `cmake --preset fuzz` when it has no CMakeCache.txt
#
# Environment:
#   PICKOPT_FUZZ_TARGETS="tsplib urdf"  run only these readers (default: every fuzz/fuzz_*.cpp)
#   PICKOPT_FUZZ_JOBS=2                 build parallelism (default 2)
#   PICKOPT_FUZZ_KEEP=1                 keep the temporary directory (grown corpora, logs) even when all pass
#   PICKOPT_FUZZ_SEED=1                 libFuzzer's random seed (default 1, so a CI run is repeatable up to the
#                                       machine's speed; 0 lets libFuzzer pick one per run, for campaigns)
#   PICKOPT_FUZZ_SKIP_KNOWN=1           let the targets step over the known findings listed in fuzz/README.md
#                                       (TEMPORARY; off by default, so CI fails until they are fixed)
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-5}
build=${2:-$root/build-fuzz}
jobs=${PICKOPT_FUZZ_JOBS:-2}
seed=${PICKOPT_FUZZ_SEED:-1}
if ! [[ $seed =~ ^[0-9]+$ ]]; then
  echo "run-fuzzers: PICKOPT_FUZZ_SEED must be a whole number >= 0 (got '$seed')" >&2
  exit 2
fi
if ! [[ $seconds =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "run-fuzzers: SECONDS_PER_TARGET must be a whole number >= 1 (got '$seconds')" >&2
  exit 2
fi
case $build in /*) ;; *) build=$PWD/$build ;; esac

# Largest input per format (bytes): big enough for real files' structure and for nesting attacks, small enough
# to keep executions fast.
max_len_of() {
  case $1 in
    moveit_json | urdf) echo 65536 ;;
    camodocal_yaml | robot_yaml | descriptor | plan_json | wear_ledger | allocation_json) echo 16384 ;;
    tsplib | intrinsics_yaml | transform_yaml | pick_scene | layout) echo 8192 ;;
    *) echo 4096 ;;
  esac
}

if [ -n "${PICKOPT_FUZZ_TARGETS:-}" ]; then
  read -r -a targets <<<"$PICKOPT_FUZZ_TARGETS"
else
  targets=()
  for f in "$root"/fuzz/fuzz_*.cpp; do
    n=$(basename "$f" .cpp)
    targets+=("${n#fuzz_}")
  done
fi

start_build=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "run-fuzzers: configuring $build with the fuzz preset"
  (cd "$root" && cmake --preset fuzz -B "$build") || { echo "run-fuzzers: configure failed" >&2; exit 1; }
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=(--target "fuzz_$t"); done
echo "run-fuzzers: building ${#targets[@]} fuzz targets in $build (-j$jobs)"
if ! cmake --build "$build" "${build_targets[@]}" -j "$jobs" >"$build/run-fuzzers-build.log" 2>&1; then
  tail -n 40 "$build/run-fuzzers-build.log" >&2
  echo "run-fuzzers: build failed (full log: $build/run-fuzzers-build.log)" >&2
  exit 1
fi
echo "run-fuzzers: build took $(( $(date +%s) - start_build )) s"

work=$(mktemp -d "${TMPDIR:-/tmp}/pickopt-fuzz.XXXXXX")
failed=0
printf '%-22s %-6s %10s %8s %7s %7s %7s %7s %6s\n' target result execs exec/s cov ft corpus rss_mb time_s
for t in "${targets[@]}"; do
  exe=$build/fuzz/fuzz_$t
  seeds=$root/fuzz/corpus/$t
  dict=$root/fuzz/dict/$t.dict
  log=$work/$t.log
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
  [ -d "$seeds" ] && cp -R "$seeds"/. "$work/corpus/$t/"
  # real instances as extra seeds, read from ../shared (never copied into the repository), when they are small enough
  if [ "$t" = tsplib ] && [ -d "$root/../shared/data/tsplib" ]; then
    find "$root/../shared/data/tsplib" -name '*.tsp' -size -8k -exec cp {} "$work/corpus/$t/" \;
  fi
  args=("$work/corpus/$t" -max_total_time="$seconds" -max_len="$(max_len_of "$t")" -rss_limit_mb=2048 -timeout=10 -seed="$seed"
        -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/")
  [ -f "$dict" ] && args+=(-dict="$dict")
  t0=$(date +%s)
  "$exe" "${args[@]}" >"$log" 2>&1
  rc=$?
  elapsed=$(( $(date +%s) - t0 ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n 1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  artifacts=$(find "$work/artifacts/$t" -type f | head -n 5)
  result=OK
  if [ $rc -ne 0 ] || [ -n "$artifacts" ]; then result=FAIL; failed=1; fi
  printf '%-22s %-6s %10s %8s %7s %7s %7s %7s %6s\n' "fuzz_$t" "$result" "${execs:-?}" "${speed:-?}" "${cov:-?}" \
    "${ft:-?}" "${corp:-?}" "${rss:-?}" "$elapsed"
  if [ $result = FAIL ]; then
    echo "  exit code $rc; log: $log"
    grep -E '==pickopt-fuzz==|ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|SUMMARY:|runtime error:|Test unit written' "$log" |
      head -n 8 | sed 's/^/  | /'
    if [ -n "$artifacts" ]; then
      echo "  reproducer(s) (the directory is lost with a CI machine, so the first 1 KiB of each is printed):"
      while IFS= read -r a; do
        echo "    $a ($(stat -c %s "$a") bytes)"
        head -c 1024 "$a" | od -An -c | sed 's/^/      /'
      done <<<"$artifacts"
    fi
  fi
done

if [ $failed -ne 0 ]; then
  echo "run-fuzzers: FAILED (logs, corpora and reproducers kept in $work)"
  exit 1
fi
if [ -n "${PICKOPT_FUZZ_KEEP:-}" ]; then
  echo "run-fuzzers: all ${#targets[@]} targets passed (kept $work)"
else
  rm -rf "$work"
  echo "run-fuzzers: all ${#targets[@]} targets passed"
fi
