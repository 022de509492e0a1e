#!/usr/bin/env bash
# Installs what is missing, builds Release and shows the default scene. The interactive viewer
# is not part of this build yet, so (and whenever there is no display) it renders the default
# scene to out/default.png instead and says so.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
ptcr="$root/build/bin/ptcr"
mkdir -p "$root/out"
if [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  echo "no display: rendering the default scene instead of opening the viewer"
else
  echo "the viewer is not built yet: rendering the default scene instead"
fi
"$ptcr" render builtin:cornell -o "$root/out/default.png" "$@"
echo "rendered the default scene (builtin:cornell) to out/default.png"
