#!/usr/bin/env bash
# Shows that a change left every image the same: renders each built-in scene with a fixed seed
# and spp (float PFM, so every bit of the film counts), plus the AOVs, the denoiser, adaptive
# sampling and the Sobol sampler on the Cornell box, with two ptcr binaries, and compares the
# files byte for byte.
#
#   scripts/same-images.sh OLD NEW      OLD, NEW: a ptcr binary, or a git revision to build
#   scripts/same-images.sh HEAD~3       the revision against this checkout's build/bin/ptcr
#
# A revision is built Release in build-rev/REV (a git worktree in .same-images/), once.
# Options from the environment: SPP (default 4), WIDTH (default 96), OUT (default
# /tmp/ptcr-same-images). Exit status 0 when every file is identical, 1 otherwise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
spp="${SPP:-4}"
width="${WIDTH:-96}"
out="${OUT:-/tmp/ptcr-same-images}"

binary_of() {  # a path to a ptcr binary, or a revision to build
    if [ -x "$1" ] && [ -f "$1" ]; then echo "$1"; return; fi
    local rev; rev="$(git -C "$root" rev-parse --verify "$1^{commit}")"
    local tree="$root/.same-images/$rev"
    if [ ! -x "$tree/build/bin/ptcr" ]; then
        [ -d "$tree" ] || git -C "$root" worktree add --detach "$tree" "$rev" >&2
        cmake -S "$tree" -B "$tree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
              -DPTCR_BUILD_TESTS=OFF -DPTCR_VIEWER=OFF >&2
        cmake --build "$tree/build" -j2 --target ptcr >&2
    fi
    echo "$tree/build/bin/ptcr"
}

if [ $# -eq 1 ]; then set -- "$1" "$root/build/bin/ptcr"; fi
[ $# -eq 2 ] || { echo "usage: $0 OLD NEW (binaries or revisions)" >&2; exit 2; }
old="$(binary_of "$1")"
new="$(binary_of "$2")"
rm -rf "$out"; mkdir -p "$out/old" "$out/new"

render_all() {  # BINARY DIR
    local bin="$1" dir="$2" name
    for name in $("$bin" scenes | awk '{print $1}' | sed 's/^builtin://'); do
        "$bin" render "builtin:$name" --spp "$spp" --width "$width" --seed 7 --threads 2 -q \
            -o "$dir/$name.pfm"
    done
    # Paths through the film that the plain renders do not take.
    "$bin" render builtin:cornell --spp "$spp" --width "$width" --seed 7 -q --aov -o "$dir/cornell-aov.exr"
    "$bin" render builtin:cornell --spp "$spp" --width "$width" --seed 7 -q --denoise -o "$dir/cornell-denoise.pfm"
    "$bin" render builtin:cornell --spp "$((spp * 4))" --width "$width" --seed 7 -q --adaptive -o "$dir/cornell-adaptive.pfm"
    "$bin" render builtin:cornell --spp "$spp" --width "$width" --seed 7 -q --sampler sobol -o "$dir/cornell-sobol.pfm"
    "$bin" render builtin:cornell --spp "$spp" --width "$width" --seed 7 -q -o "$dir/cornell.png"
}

render_all "$old" "$out/old"
render_all "$new" "$out/new"

status=0; n=0
for f in "$out/old"/*; do
    b="$(basename "$f")"; n=$((n + 1))
    if ! cmp -s "$f" "$out/new/$b"; then echo "DIFFERENT: $b"; status=1; fi
done
for f in "$out/new"/*; do
    [ -e "$out/old/$(basename "$f")" ] || { echo "ONLY IN NEW: $(basename "$f")"; status=1; }
done
if [ $status -eq 0 ]; then echo "same bytes: $n files ($spp spp, width $width, seed 7)"; fi
exit $status
