#!/usr/bin/env bash
# expect.sh CODE PATTERN CMD...: runs CMD, passes if it exits with CODE and its output
# (stdout + stderr) matches the extended regex PATTERN.
code="$1"; pattern="$2"; shift 2
out="$("$@" 2>&1 </dev/null)"
rc=$?
if [ "$rc" != "$code" ]; then
  echo "expected exit $code, got $rc from: $*"; echo "$out" | head -20; exit 1
fi
if ! grep -Eq -e "$pattern" <<<"$out"; then
  echo "output of '$*' does not match /$pattern/:"; echo "$out" | head -20; exit 1
fi
exit 0
