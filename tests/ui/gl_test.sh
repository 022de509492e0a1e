#!/usr/bin/env bash
# Runs a GL test binary under Xvfb; exit 77 (ctest SKIP) without xvfb-run.
set -u
command -v xvfb-run >/dev/null || { echo "SKIP: xvfb-run missing"; exit 77; }
timeout 60 xvfb-run -a -s "-screen 0 640x480x24" "$@"
