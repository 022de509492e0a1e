#!/usr/bin/env bash
# A model without lights gets the default daylight (a 3x sky and its sun). `--env MAP` replaces
# it: the map alone lights the scene at intensity 1 (no sun), so a white diffuse plane under a
# constant white map renders at most 1; `--env-intensity` still scales it.
set -euo pipefail
ptcr="$1"
d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
# A constant map of radiance 1: the furnace's background as a PFM.
"$ptcr" render builtin:furnace --max-bounces 0 --spp 1 --width 8 --height 4 -q -o "$d/white.pfm"
# A white plane facing the camera, no lights.
cat > "$d/plane.obj" <<'OBJ'
mtllib plane.mtl
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
usemtl white
f 1 2 3 4
OBJ
printf 'newmtl white\nKd 0.8 0.8 0.8\n' > "$d/plane.mtl"
"$ptcr" render "$d/plane.obj" --env "$d/white.pfm" --spp 16 --width 16 --height 16 -q -o "$d/a.pfm" --stats "$d/s.json"
if grep -q '"sun"' "$d/s.json"; then echo "the default sun stayed on under --env"; cat "$d/s.json"; exit 1; fi
grep -q '"environment_map"' "$d/s.json" || { echo "no environment map"; cat "$d/s.json"; exit 1; }
# Intensity 1: the background pixels are 1 and the plane below, so the image mean is at most 1
# (at the default sky's 3x it would be near 3).
mean=$("$(dirname "$ptcr")/ptcr_image_compare" "$d/a.pfm" "$d/a.pfm" | awk '$1 == "red" {print $2}')
awk -v m="$mean" 'BEGIN { exit !(m > 0.5 && m <= 1.001) }' || { echo "image mean $mean: not lit at intensity 1"; exit 1; }
echo "ok"
