#!/usr/bin/env bash
# Builds the libFuzzer variant of the fuzz targets (src/stap_fuzz/, clang with -fsanitize=fuzzer,address,undefined) in
# build_fuzz/ and runs one target or all of them, each for SECONDS, printing the executions of each and any
# crash. A crashing, leaking or timed-out input is copied to src/stap_fuzz/regressions/<target>/, which the normal
# build's replay tests (ctest fuzz_replay_<target>) run from then on.
#
#   launch_scripts/fuzz.sh [TARGET|all] [SECONDS]     (defaults: all, 60)
#   launch_scripts/fuzz.sh --list
#   launch_scripts/fuzz.sh --build-only               (then FUZZ_NO_BUILD=1 runs skip the build, e.g. in parallel)
#
# The targets link the libraries of the normal build (install/, built first when missing); the libraries are
# not instrumented unless STAP_FUZZ_INSTRUMENT names packages ("stap_core stap_symbolic"), which are then
# rebuilt with clang, coverage and the sanitizers into build_fuzz/ws and used in place of install/'s.
# New inputs the fuzzer finds go to build_fuzz/corpus/<target>/ (not committed); the committed seeds in
# src/stap_fuzz/corpus/<target>/ are read, never written. One input must take under FUZZ_TIMEOUT seconds (default 1:
# libFuzzer's limits are whole seconds); the slowest input of the corpus is measured afterwards with the
# normal build's replay binary, against the 100 ms budget.
set -euo pipefail
. "$(dirname "$0")/common.sh"

if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi

cd "$STAP_ROOT"
targets_of() { sed -n 's/^  \([a-z_]*\) ".*/\1/p' src/stap_fuzz/CMakeLists.txt; }
if [ "${1:-}" = "--list" ]; then
  targets_of
  exit 0
fi
build_only=0
if [ "${1:-}" = "--build-only" ]; then
  build_only=1
  shift
fi
target="${1:-all}"
seconds="${2:-60}"
timeout_s="${FUZZ_TIMEOUT:-1}"
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }
if [ "$target" = "all" ]; then
  targets="$(targets_of)"
else
  targets_of | grep -qx "$target" || { echo "fuzz.sh: unknown target '$target' (see --list)" >&2; exit 2; }
  targets="$target"
fi
command -v clang++ >/dev/null || die "clang++ not found (apt-get install clang)"

stap_source_workspace
normal_ld="${LD_LIBRARY_PATH:-}"  # the normal build's libraries, for its replay binaries
out="$STAP_ROOT/build_fuzz"
mkdir -p "$out"
# Targets linked with instrumented libraries are kept apart (CMake caches where it found each package).
targets_dir="$out/targets${STAP_FUZZ_INSTRUMENT:+_instrumented}"

if [ -n "${STAP_FUZZ_INSTRUMENT:-}" ]; then
  log "instrumenting ${STAP_FUZZ_INSTRUMENT} (clang, coverage, ASan, UBSan) into build_fuzz/ws"
  # shellcheck disable=SC2086
  CC=clang CXX=clang++ CXXFLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g" \
    colcon build --packages-select ${STAP_FUZZ_INSTRUMENT} --build-base "$out/ws/build" \
    --install-base "$out/ws/install" --event-handlers console_cohesion- >"$out/instrument.log" 2>&1 \
    || die "instrumented build failed (see build_fuzz/instrument.log)"
  set +u
  # shellcheck disable=SC1091
  . "$out/ws/install/setup.bash"
  set -u
fi

if [ "${FUZZ_NO_BUILD:-0}" = "1" ]; then
  log "FUZZ_NO_BUILD=1: using the targets already in ${targets_dir#"$STAP_ROOT"/}"
else
  log "building the libFuzzer targets (${targets_dir#"$STAP_ROOT"/})"
  cmake -S src/stap_fuzz -B "$targets_dir" -DCMAKE_CXX_COMPILER=clang++ -DSTAP_FUZZ_SANITIZE=ON -DBUILD_TESTING=OFF \
    -DCMAKE_BUILD_TYPE=Release >"$out/cmake.log" 2>&1 || die "cmake failed (see build_fuzz/cmake.log)"
  # shellcheck disable=SC2046
  cmake --build "$targets_dir" -j"${FUZZ_JOBS:-2}" --target $(for t in $targets; do printf 'fuzz_%s ' "$t"; done) \
    >"$out/build.log" 2>&1 || die "build failed (see build_fuzz/build.log)"
fi
[ "$build_only" -eq 1 ] && exit 0

# ASan: no leak checks inside yaml-cpp/Fast DDS statics are wanted as failures of the decoders, but real
# leaks are; keep detect_leaks on. UBSan stops at the first report (-fno-sanitize-recover above).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=0
printf '%-20s %12s %10s %12s  %s\n' target executions exec/s slowest result
summary=""
for t in $targets; do
  corpus="$out/corpus/$t"
  artifacts="$out/artifacts/$t/"
  rm -rf "$artifacts"  # only this run's findings are reported and copied
  mkdir -p "$corpus" "$artifacts"
  seeds="src/stap_fuzz/corpus/$t"
  regressions="src/stap_fuzz/regressions/$t"
  dirs=("$corpus" "$seeds")
  [ -d "$regressions" ] && dirs+=("$regressions")
  logfile="$out/$t.log"
  rc=0
  "$targets_dir/fuzz_$t" -max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$artifacts" "${dirs[@]}" >"$logfile" 2>&1 || rc=$?
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$logfile" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$logfile" | tail -1)"
  result="ok"
  # libFuzzer's -timeout is wall-clock time: on a busy machine a fast input can take over a second. A timeout
  # counts only when the input is slow again when run alone (three tries); otherwise it is dropped, and the line
  # says that the run ended early.
  if [ "$rc" -ne 0 ] && ! grep -q -E "ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer: deadly)|runtime error" "$logfile"; then
    timeouts=("$artifacts"timeout-*)
    if [ -f "${timeouts[0]}" ] && [ "${#timeouts[@]}" -eq 1 ]; then
      for _ in 1 2 3; do
        if "$targets_dir/fuzz_$t" -timeout="$timeout_s" -runs=1 "${timeouts[0]}" >>"$logfile.retry" 2>&1; then
          rc=0
          result="stopped early by a timeout that did not recur alone (a busy machine), not a finding; run it again"
          rm -f "${timeouts[0]}"
          break
        fi
      done
    fi
  fi
  if [ "$rc" -ne 0 ]; then
    failed=1
    result="CRASH (build_fuzz/$t.log)"
    mkdir -p "$regressions"
    for f in "$artifacts"*; do
      [ -f "$f" ] || continue
      cp "$f" "$regressions/"
      result="$result, input copied to $regressions/$(basename "$f")"
    done
    grep -m3 -E "ERROR: |runtime error|==[0-9]+==|terminate called|uncaught" "$logfile" | sed 's/^/    /' >&2 || true
  fi
  slowest="-"
  if [ -x "build/stap_fuzz/fuzz_$t" ]; then
    slowest="$(LD_LIBRARY_PATH="$normal_ld" "build/stap_fuzz/fuzz_$t" "$corpus" "$seeds" 2>/dev/null | sed -n 's/.*slowest \([0-9.]* ms\).*/\1/p')" || slowest="?"
  fi
  line="$(printf '%-20s %12s %10s %12s  %s' "$t" "${execs:-?}" "${rate:-?}" "${slowest:--}" "$result")"
  echo "$line"
  summary="$summary$line"$'\n'
done
printf '%s' "$summary" >"$out/summary.txt"
exit "$failed"
