#!/usr/bin/env bash
# Renders the default scene small through the CLI to PNG, EXR and PFM, with --stats, and checks
# that the files exist with the right headers and the statistics name the required fields.
set -euo pipefail
ptcr="$1"
d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
"$ptcr" render builtin:cornell --spp 2 --width 32 --height 24 -q -o "$d/a.png" --stats "$d/s.json"
"$ptcr" render builtin:cornell --spp 2 --width 32 --height 24 -q -o "$d/a.exr"
"$ptcr" render builtin:cornell --spp 2 --width 32 --height 24 -q -o "$d/a.pfm"
head -c 8 "$d/a.png" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "not a PNG"; exit 1; }
head -c 4 "$d/a.exr" | od -An -tx1 | grep -q "76 2f 31 01" || { echo "not an EXR"; exit 1; }
head -c 3 "$d/a.pfm" | grep -q "PF" || { echo "not a PFM"; exit 1; }
# 32 x 24 RGB floats plus the header.
size=$(stat -c %s "$d/a.pfm"); [ "$size" -ge $((32*24*12)) ] || { echo "PFM too small: $size"; exit 1; }
for k in spp seconds rays mrays_per_s invalid_samples effects; do
  grep -q "\"$k\"" "$d/s.json" || { echo "stats lack $k"; cat "$d/s.json"; exit 1; }
done
grep -q '"spp": 2' "$d/s.json" || { echo "stats spp wrong"; cat "$d/s.json"; exit 1; }
# Piped output has no progress bar (no carriage returns).
out=$("$ptcr" render builtin:cornell --spp 2 --width 16 -o "$d/b.png" 2>&1)
if printf '%s' "$out" | grep -q $'\r'; then echo "progress bar drawn into a pipe"; exit 1; fi
echo "ok"
