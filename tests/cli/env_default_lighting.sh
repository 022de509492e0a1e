#!/usr/bin/env bash
# A model without lights gets the default daylight (a 3x sky and its sun). `--env MAP` replaces
# it: the map alone lights the scene at intensity 1 (no sun); `--env-intensity` still scales it.
set -euo pipefail
ptcr="$1"
d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
# A map: the furnace seen directly, as a PFM.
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
# Intensity 1: the same image as with an explicit --env-intensity 1, not the default sky's 3x.
cmp="$(dirname "$ptcr")/ptcr_image_compare"
"$ptcr" render "$d/plane.obj" --env "$d/white.pfm" --env-intensity 1 --spp 16 --width 16 --height 16 -q -o "$d/one.pfm"
"$ptcr" render "$d/plane.obj" --env "$d/white.pfm" --env-intensity 3 --spp 16 --width 16 --height 16 -q -o "$d/three.pfm"
"$cmp" "$d/one.pfm" "$d/a.pfm" | grep -q "relMSE (linear, unclamped) 0 " || { echo "--env is not at intensity 1"; exit 1; }
if "$cmp" "$d/three.pfm" "$d/a.pfm" | grep -q "relMSE (linear, unclamped) 0 "; then echo "--env kept the 3x sky intensity"; exit 1; fi
echo "ok"
