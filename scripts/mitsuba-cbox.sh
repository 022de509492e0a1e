#!/usr/bin/env bash
# Renders the Mitsuba 3 Cornell box (../shared/models/reference/mitsuba3-cbox, docs variant) with
# the same meshes, materials, light and camera, and compares it with Mitsuba's own 500x500,
# 256 spp render. Materials and emitter are the spectra converted to linear sRGB the way
# Mitsuba's RGB variant does (CIE 1931 with an equal-energy white, normalized by the integral of
# y-bar): the reflectances are Mitsuba's own (scenes/cbox/fragments/bsdfs-rgb.xml), which that
# conversion reproduces to four digits; the emitter, converted the same way, is
# (20.64, 10.89, 2.76) (cbox-rgb.xml's older (18.387, 10.9873, 2.75357) makes red 11% darker).
# max_depth 6 = 5 bounces.
#   scripts/mitsuba-cbox.sh [BUILD_DIR] [SPP]      writes out/mitsuba-cbox*.{json,exr,png}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
spp="${2:-256}"
ref="$root/../shared/models/reference/mitsuba3-cbox"
[ -d "$ref" ] || { echo "no Mitsuba reference at $ref"; exit 2; }
meshes="$(cd "$ref/common/meshes/cbox" && pwd)"
mkdir -p "$root/out"
scene="$root/out/mitsuba-cbox.json"
cat > "$scene" <<JSON
{
  "ptcr": 1,
  "name": "Mitsuba 3 Cornell box",
  "settings": {"spp": $spp, "max_bounces": 5, "width": 500, "height": 500},
  "background": {"color": [0, 0, 0]},
  "cameras": [{"name": "mitsuba", "position": [278, 273, -800], "target": [278, 273, -799],
               "up": [0, 1, 0], "vfov_deg": 39.3077, "aspect": 1}],
  "materials": [
    {"name": "white", "base_color": [0.885809, 0.698859, 0.666422]},
    {"name": "red", "base_color": [0.570068, 0.0430135, 0.0443706]},
    {"name": "green", "base_color": [0.105421, 0.37798, 0.076425]},
    {"name": "light", "base_color": [0.936461, 0.740433, 0.705267], "emission": [20.642, 10.894, 2.765]}
  ],
  "meshes": [
    {"file": "$meshes/luminaire.obj", "mesh": 0},
    {"file": "$meshes/floor.obj", "mesh": 0},
    {"file": "$meshes/ceiling.obj", "mesh": 0},
    {"file": "$meshes/back.obj", "mesh": 0},
    {"file": "$meshes/greenwall.obj", "mesh": 0},
    {"file": "$meshes/redwall.obj", "mesh": 0},
    {"file": "$meshes/smallbox.obj", "mesh": 0},
    {"file": "$meshes/largebox.obj", "mesh": 0}
  ],
  "objects": [
    {"name": "luminaire", "mesh": 0, "material": 3,
     "transform": {"translation": [0, -0.5, 0]}},
    {"name": "floor", "mesh": 1, "material": 0},
    {"name": "ceiling", "mesh": 2, "material": 0},
    {"name": "back", "mesh": 3, "material": 0},
    {"name": "green wall", "mesh": 4, "material": 2},
    {"name": "red wall", "mesh": 5, "material": 1},
    {"name": "small box", "mesh": 6, "material": 0},
    {"name": "large box", "mesh": 7, "material": 0}
  ]
}
JSON
"$build/bin/ptcr" render "$scene" -o "$root/out/mitsuba-cbox.exr" --stats "$root/out/mitsuba-cbox.stats.json"
"$build/bin/ptcr_image_compare" "$ref/docs/images/render/variants_cbox_rgb.jpg" "$root/out/mitsuba-cbox.exr" \
    --side-by-side "$root/out/mitsuba-cbox-side-by-side.png"
