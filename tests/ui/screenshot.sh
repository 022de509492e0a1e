#!/usr/bin/env bash
# Runs the viewer under Xvfb with --exit-after and --screenshot and checks the PNG: it exists,
# has the window's size and is not uniform. Exit 77 (ctest SKIP) without xvfb-run.
# usage: screenshot.sh PTCR PNG_CHECK SCENE
set -u
ptcr=$1 check=$2 scene=${3:-builtin:cornell}
command -v xvfb-run >/dev/null || { echo "SKIP: xvfb-run missing (apt-get install xvfb xauth)"; exit 77; }
out=$(mktemp -d /tmp/ptcr-viewer-test.XXXXXX)
trap 'rm -rf "$out"' EXIT
timeout 60 xvfb-run -a -s "-screen 0 1600x900x24" "$ptcr" view "$scene" --width 800 --height 600 \
  --exit-after 2.5 --screenshot "$out/shot.png" --threads 1
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: ptcr view exited with $rc"; exit 1; }
"$check" "$out/shot.png" 800 600
