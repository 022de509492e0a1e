#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang + ASan + UBSan in build-fuzz/ and runs each one
# for a fixed time on a scratch copy of its seed corpus (fuzz/corpus/<target>/).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET=60] [TARGET...]
#        FUZZ_RUNS=10000000 scripts/fuzz.sh 0 [TARGET...]   # a number of executions instead of
#                                                           # a time (SECONDS 0: no time limit)
# The corpus each target grows is kept in build-fuzz/corpus/<target>/ (FUZZ_CORPUS_DIR), seeded
# from fuzz/corpus/<target>/ and reused by the next run, so long runs build on each other.
# Crashing inputs are copied to fuzz/crashes/<target>/; exits 1 if any target crashed.
# Not part of the default test suite (PTCR_FUZZ is OFF by default).
#
# Manual configure (what this script does): the sanitizers must cover PTCR's libraries too, so
# configure with PTCR_ASAN/PTCR_UBSAN on (fuzz/CMakeLists.txt adds the same flags plus coverage):
#   CC=clang-16 CXX=clang++-16 cmake -S . -B build-fuzz -G Ninja -DPTCR_FUZZ=ON -DPTCR_BUILD_TESTS=OFF \
#     -DPTCR_ASAN=ON -DPTCR_UBSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz -j1 --target fuzz_gltf fuzz_obj fuzz_native fuzz_scn fuzz_image
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build-fuzz}"
secs="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_gltf fuzz_obj fuzz_native fuzz_scn fuzz_image)
jobs="${JOBS:-1}"

# --- packages: clang >= 16 (clang 14, Debian 12's default, rejects C++20 lambda captures of
# structured bindings in renderer/scene/render_scene.cpp), its compiler-rt (libFuzzer + sanitizer
# runtimes) and OpenMP runtime. Override the version with CLANG_VERSION=NN.
ver="${CLANG_VERSION:-}"
if [ -z "$ver" ]; then
  for v in 19 18 17 16; do command -v "clang++-$v" >/dev/null && { ver=$v; break; }; done
  ver="${ver:-16}"
fi
need=()
command -v "clang++-$ver" >/dev/null || need+=("clang-$ver")
dpkg -l "libclang-rt-$ver-dev" 2>/dev/null | grep -q '^ii' || need+=("libclang-rt-$ver-dev")
dpkg -l "libomp-$ver-dev" 2>/dev/null | grep -q '^ii' || need+=("libomp-$ver-dev")
command -v ninja >/dev/null || need+=(ninja-build)
if [ ${#need[@]} -gt 0 ]; then
  echo "== installing: ${need[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  { $sudo apt-get update && $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y "${need[@]}"; } ||
    { echo "package install failed"; exit 2; }
fi

# --- configure + build --------------------------------------------------------------------
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC="clang-$ver" CXX="clang++-$ver" cmake -S "$root" -B "$build" -G Ninja -DPTCR_FUZZ=ON -DPTCR_BUILD_TESTS=OFF \
    -DPTCR_ASAN=ON -DPTCR_UBSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo || exit 2
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]}" || exit 2

# --- run ------------------------------------------------------------------------------------
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
work="$(mktemp -d "${TMPDIR:-/tmp}/ptcr-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
crashed=0
summary=()
for t in "${targets[@]}"; do
  exe="$build/fuzz/$t"
  [ -x "$exe" ] || exe="$(find "$build" -type f -name "$t" -perm -u+x | head -1)"
  corpus="${FUZZ_CORPUS_DIR:-$build/corpus}/$t"; art="$work/$t/artifacts"
  mkdir -p "$corpus" "$art" "$work/$t"
  cp -rn "$root/fuzz/corpus/$t/." "$corpus/" 2>/dev/null || true
  log="$work/$t/log.txt"
  limits=(-max_total_time="$secs")
  [ -n "${FUZZ_RUNS:-}" ] && limits=(-runs="$FUZZ_RUNS" -max_total_time="$secs")
  echo "== $t: ${secs}s${FUZZ_RUNS:+, $FUZZ_RUNS runs}"
  (cd "$work/$t" && "$exe" "${limits[@]}" -rss_limit_mb=4096 -timeout=20 \
     -print_final_stats=1 -artifact_prefix="$art/" "$corpus" >"$log" 2>&1)
  rc=$?
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')"
  found=$(find "$art" -type f | wc -l)
  if [ "$rc" -ne 0 ] || [ "$found" -gt 0 ]; then
    crashed=1
    dest="$root/fuzz/crashes/$t"; mkdir -p "$dest"
    cp "$art"/* "$dest/" 2>/dev/null || true
    cp "$log" "$dest/log-$(date +%Y%m%d-%H%M%S).txt"
    status="CRASH (rc=$rc, $found artifact(s) -> fuzz/crashes/$t/)"
    echo "-- first lines of the report:"
    grep -m1 -A15 -E '==[0-9]+==ERROR|runtime error|deadly signal|ALARM|out-of-memory|uncaught' "$log" || tail -20 "$log"
  else
    status="no crash"
  fi
  line="$(printf '%-12s executions=%-10s corpus=%-5s %s' "$t" "${execs:-?}" "$(ls "$corpus" | wc -l)" "$status")"
  echo "$line"; summary+=("$line")
done
echo; echo "== summary (${secs}s per target)"; printf '%s\n' "${summary[@]}"
exit $crashed
