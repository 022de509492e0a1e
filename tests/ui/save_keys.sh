#!/usr/bin/env bash
# Save from the viewer with the keyboard, as a user would: open a copy of a native scene, select
# an object (--select), press Ctrl+D (duplicate) and Ctrl+S (save in place), then Ctrl+Z and
# Ctrl+S again; the file on disk must follow each save (one more object, then the original
# count), and a reload must give the saved scene. Keys are sent with xdotool to the window.
# usage: save_keys.sh PTCR SCENE.json OBJECT. Exit 77 (ctest SKIP) without xvfb-run or xdotool.
set -u
ptcr=$1 scene=$2 object=$3
command -v xvfb-run >/dev/null || { echo "SKIP: xvfb-run missing"; exit 77; }
command -v xdotool >/dev/null || { echo "SKIP: xdotool missing"; exit 77; }
out=$(mktemp -d /tmp/ptcr-viewer-save.XXXXXX)
trap 'rm -rf "$out"' EXIT
cp "$scene" "$out/scene.json"
count() { "$ptcr" info "$out/scene.json" | awk '/^objects/ {print $2}'; }
n=$(count)
[ -n "$n" ] || { echo "FAIL: ptcr info cannot read the copy"; exit 1; }

cat >"$out/session.sh" <<INNER
set -u
"$ptcr" view "$out/scene.json" --select "$object" --width 800 --height 600 --threads 1 --exit-after 60 \
    >"$out/view.out" 2>"$out/view.err" &
pid=\$!
wid=\$(xdotool search --sync --name "PTCR - " | head -1)
[ -n "\$wid" ] || { echo "FAIL: no viewer window"; kill \$pid; exit 1; }
xdotool windowfocus --sync "\$wid" 2>/dev/null || true
# Waits until the saved file has \$1 objects (a save is synchronous; the key arrives next frame).
wait_count() {
    for i in \$(seq 1 100); do
        [ "\$("$ptcr" info "$out/scene.json" 2>/dev/null | awk '/^objects/ {print \$2}')" = "\$1" ] && return 0
        sleep 0.2
    done
    echo "FAIL: the saved scene never had \$1 objects"; return 1
}
# --select applies the frame after the scene is loaded ("opened" on stderr).
for i in \$(seq 1 150); do grep -q "^opened" "$out/view.err" && break; sleep 0.2; done
sleep 0.5
xdotool mousemove --window "\$wid" 400 300
xdotool key --window "\$wid" ctrl+d && sleep 0.5 && xdotool key --window "\$wid" ctrl+s
wait_count $((n + 1)) || { kill \$pid; exit 1; }
xdotool key --window "\$wid" ctrl+z && sleep 0.5 && xdotool key --window "\$wid" ctrl+s
wait_count $n || { kill \$pid; exit 1; }
xdotool key --window "\$wid" Escape && sleep 0.3 && xdotool key --window "\$wid" Escape
for i in \$(seq 1 50); do kill -0 \$pid 2>/dev/null || break; sleep 0.2; done
if kill -0 \$pid 2>/dev/null; then echo "FAIL: Esc did not quit a saved scene"; kill \$pid; exit 1; fi
wait \$pid
INNER
timeout 120 xvfb-run -a -s "-screen 0 1600x900x24" bash "$out/session.sh"
rc=$?
cat "$out/view.err" 2>/dev/null | grep -E "saved|error" || true
[ $rc -eq 0 ] || { echo "FAIL: session exited with $rc"; exit 1; }
grep -q "saved $out/scene.json" "$out/view.err" || { echo "FAIL: no 'saved' message"; exit 1; }
[ "$(count)" = "$n" ] || { echo "FAIL: the reloaded scene has $(count) objects, expected $n"; exit 1; }
echo "PASS"
