#!/usr/bin/env bash
# Sanitizer runs (docs/robustness.md), not part of CI (each is a full build: ~15 min on 2 cores):
#   scripts/sanitize.sh asan   the whole default test suite under AddressSanitizer +
#                              UndefinedBehaviorSanitizer (leaks included), in build-asan/
#   scripts/sanitize.sh tsan   the render session, controller and viewer tests under
#                              ThreadSanitizer, in build-tsan/
#   scripts/sanitize.sh        both
# Leak reports from the GL driver (Mesa) are suppressed by module (scripts/lsan-suppressions.txt),
# and the viewer tests, whose driver is unloaded before the leak check, run without leak
# detection; nothing of PTCR's is suppressed. Exits non-zero on any report.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${JOBS:-2}"
modes=("$@")
[ ${#modes[@]} -eq 0 ] && modes=(asan tsan)
status=0
for m in "${modes[@]}"; do
  case "$m" in
    asan) dir="$root/build-asan"; flags=(-DPTCR_ASAN=ON -DPTCR_UBSAN=ON); filter=(-LE slow) ;;
    tsan) dir="$root/build-tsan"; flags=(-DPTCR_TSAN=ON); filter=(-R "session|controller|viewer|ui\.|denoise|Render|cancel") ;;
    *) echo "unknown mode $m (asan or tsan)"; exit 2 ;;
  esac
  echo "== $m: configure and build in $dir"
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${flags[@]}" >/dev/null
  cmake --build "$dir" -j "$jobs"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$root/scripts/lsan-suppressions.txt:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/scripts/tsan-suppressions.txt"
  echo "== $m: tests"
  ok=1
  if [ "$m" = asan ]; then
    # The viewer tests' GL driver (Mesa) is dlclose'd before LeakSanitizer runs, so its two
    # 56-byte allocations point into an unloaded module that no suppression can name: those
    # tests run with AddressSanitizer and UBSan but without leak detection. Everything else
    # runs with leak detection on.
    (cd "$dir" && ctest -j "$jobs" "${filter[@]}" -E '^viewer\.' --output-on-failure) || ok=0
    (cd "$dir" && ASAN_OPTIONS="detect_leaks=0:halt_on_error=1" ctest -j "$jobs" -R '^viewer\.' --output-on-failure) || ok=0
  else
    (cd "$dir" && ctest -j "$jobs" "${filter[@]}" --output-on-failure) || ok=0
  fi
  if [ $ok -eq 0 ]; then
    echo "== $m: FAILED"
    status=1
  else
    echo "== $m: clean"
  fi
done
exit $status
