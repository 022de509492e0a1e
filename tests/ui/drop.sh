#!/usr/bin/env bash
# Drag and drop without a person: `ptcr view --drop FILE` puts files through the window's drop
# handler once the first scene is loaded (--drop-answer answers the "add or replace" dialog).
# Checks, under Xvfb:
#   1. dropping a .glb and adding it grows the scene by its object, sized to the scene (a 1.8 m
#      model in the 0.56 m Cornell box: scaled by 0.5 x 0.56 / 1.8);
#   2. dropping a malformed .glb shows the error in the window and keeps the scene;
#   3. dropping a .glb and replacing the scene with it, then an EXR environment map dropped with
#      it, gives the model under that map alone (the default sun goes); a model without lights
#      alone gets the daylight sky and sun;
#   4. the selected object is outlined (orange pixels), and nothing is without a selection.
# usage: drop.sh PTCR PNG_CHECK DATA_DIR. Exit 77 (ctest SKIP) without xvfb-run.
set -u
ptcr=$1 check=$2 data=$3
command -v xvfb-run >/dev/null || { echo "SKIP: xvfb-run missing (apt-get install xvfb xauth)"; exit 77; }
out=$(mktemp -d /tmp/ptcr-viewer-drop.XXXXXX)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

view() {  # view NAME ARGS...: runs the viewer, stdout in $out/NAME.out, stderr in $out/NAME.err
    local name=$1; shift
    timeout 90 xvfb-run -a -s "-screen 0 1600x900x24" "$ptcr" view "$@" --width 800 --height 600 --threads 1 \
        >"$out/$name.out" 2>"$out/$name.err"
    local rc=$?
    [ $rc -eq 0 ] || { cat "$out/$name.out" "$out/$name.err"; fail "$name: ptcr view exited with $rc"; }
}
expect() {  # expect NAME FILE(out|err) REGEX
    grep -Eq -- "$3" "$out/$1.$2" || { cat "$out/$1.out" "$out/$1.err"; fail "$1: expected /$3/ in std$2"; }
}

n=$("$ptcr" info builtin:cornell | awk '/^objects/ {print $2}')
[ -n "$n" ] || fail "ptcr info builtin:cornell gave no object count"

# 1. Add a model to the scene.
view add builtin:cornell --drop "$data/tetrahedron.glb" --drop-answer add --exit-after 4
expect add err "imported 1 objects from .*tetrahedron.glb, scaled by 0.15[0-9]* to fit the scene"
expect add out "^scene: $((n + 1)) objects"

# 2. A malformed file: the loader's message, in the window too (the messages panel's red text).
view bad builtin:cornell --drop "$data/truncated.glb" --drop-answer add --exit-after 4 --screenshot "$out/bad.png"
expect bad err "truncated.glb: truncated GLB"
expect bad err "not loaded; the current scene is unchanged"
expect bad out "^scene: $n objects"
"$check" "$out/bad.png" 800 600 color 255 115 115 12 30 1000000 || fail "bad: no error text in the window"

# 3. Replace the scene with the model, its environment map dropped along.
"$ptcr" render builtin:furnace -o "$out/env.exr" --width 32 --height 16 --spp 1 >/dev/null 2>&1 || fail "cannot make env.exr"
view replace builtin:cornell --drop "$data/tetrahedron.glb" "$out/env.exr" --drop-answer replace --exit-after 4 \
    --screenshot "$out/plain.png"
expect replace out "^scene: 1 objects, .* map background, sun off; selected: none"
expect replace err "the default sun is off"
"$check" "$out/plain.png" 800 600 color 255 158 31 30 0 20 || fail "replace: orange pixels without a selection"
view model "$data/tetrahedron.glb" --exit-after 3
expect model err "no lights: using a daylight sky and sun"
expect model out "^scene: 1 objects, .* sky background, sun on"

# 4. The selection outline.
view outline "$data/tetrahedron.glb" --select tetrahedron --exit-after 10 --screenshot "$out/outline.png"
expect outline out "selected: tetrahedron \(outlined\)"
"$check" "$out/outline.png" 800 600 color 255 158 31 30 300 1000000 || fail "outline: too few orange pixels"
echo "PASS"
