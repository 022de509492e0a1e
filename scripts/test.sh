#!/usr/bin/env bash
# Installs what is missing, builds (Release, warnings as errors in CI) and runs the default
# test suite with ctest. Slow suites (label "slow") run only with PTCR_SLOW_TESTS=1.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${PTCR_BUILD_DIR:-$root/build}"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
"$root/scripts/build.sh" "$build" -DPTCR_WERROR=$werror -DPTCR_BUILD_TESTS=ON
cd "$build"
if [ "${PTCR_SLOW_TESTS:-0}" = "1" ]; then
  ctest --output-on-failure -j 2
else
  ctest --output-on-failure -j 2 -LE slow
fi
