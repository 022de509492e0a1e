#!/usr/bin/env bash
# ptcr converge on a tiny image: CSV rows double in spp and take longer, the summary and plots
# exist; ptcr render --denoise keeps the raw image; --noise-target stops at the target.
set -euo pipefail
ptcr="$1"
d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
"$ptcr" converge builtin:cornell --out "$d/c" --budget 2 --reference-spp 128 --width 40 --cpu-time \
  --configs mis,nee-only,bounces-1,denoise,adaptive -q
for f in converge.csv converge.md converge-strategy.png converge-bounces.png converge-denoise.png converge-adaptive.png; do
  [ -s "$d/c/$f" ] || { echo "missing $f"; ls "$d/c"; exit 1; }
done
ls "$d/c"/reference-*-40x40-128spp-seed0.exr > /dev/null || { echo "no cached reference"; exit 1; }
head -1 "$d/c/converge.csv" | grep -q "^config,group,spp,mean_spp,seconds,rmse,relmse,mrae,ssim" || { echo "bad header"; exit 1; }
# Per configuration: spp doubles from 1, every render has a positive time (how the times grow is
# measured by converge itself, not asserted: a timed test would fail on a busy machine), the
# errors are finite and positive, SSIM in (0, 1].
awk -F, 'NR > 1 {
  if ($1 != cfg) { cfg = $1; want = 1; rows[cfg] = 0 }
  if (!($5 > 0)) { print cfg ": no time recorded"; bad = 1 }
  if ($3 != want) { print cfg ": spp " $3 " where " want " expected"; bad = 1 }
  want *= 2; rows[cfg]++
  if (!($7 > 0) || !($9 > 0 && $9 <= 1)) { print "bad metrics: " $0; bad = 1 }
} END { n = 0; for (c in rows) { n++; if (rows[c] < 2) { print c ": fewer than 2 renders"; bad = 1 } }
        if (n != 5) { print "configurations: " n; bad = 1 }
        exit bad }' "$d/c/converge.csv" || { cat "$d/c/converge.csv"; exit 1; }
grep -q "| nee-only |" "$d/c/converge.md" || { echo "summary lacks nee-only"; exit 1; }
grep -q "to relMSE 1e-2" "$d/c/converge.md" || { echo "summary lacks the time to 1e-2"; exit 1; }
head -c 8 "$d/c/converge-strategy.png" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "plot is not a PNG"; exit 1; }
# The second run reuses the cached reference.
"$ptcr" converge builtin:cornell --out "$d/c" --budget 0.2 --reference-spp 128 --width 40 --configs mis -q
grep -q "cached in" "$d/c/converge.md" || { echo "reference not reused"; exit 1; }
# Unknown configurations are usage errors.
set +e
"$ptcr" converge builtin:cornell --out "$d/c" --configs frob -q 2> "$d/err"; code=$?
set -e
[ "$code" = 2 ] && grep -q "unknown configuration 'frob'" "$d/err" || { echo "bad --configs accepted ($code)"; exit 1; }

# --denoise: the raw image next to the denoised one.
"$ptcr" render builtin:cornell --spp 4 --width 32 -q --denoise -o "$d/dn.png"
[ -s "$d/dn.png" ] && [ -s "$d/dn.raw.exr" ] || { echo "denoise outputs missing"; ls "$d"; exit 1; }
# --noise-target: the statistics report an estimate at or below the target.
"$ptcr" render builtin:cornell --noise-target 0.05 --width 32 -q -o "$d/nt.exr" --stats "$d/nt.json"
python3 - "$d/nt.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["estimated_rel_noise"] <= 0.05, j
assert j["spp"] >= 4, j
PY
echo ok
