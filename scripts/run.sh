#!/usr/bin/env bash
# Installs what is missing, builds Release and shows the default scene: in the interactive
# viewer when there is a display ($DISPLAY or $WAYLAND_DISPLAY), otherwise (or when the viewer
# could not be built or opened) it renders the default scene to out/default.png and says so.
# Arguments go to `ptcr view` (with a display) or `ptcr render` (without).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
ptcr="$root/build/bin/ptcr"
mkdir -p "$root/out"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  if "$ptcr" view "$@"; then exit 0; fi
  echo "the viewer could not run (see above): rendering the default scene instead"
  "$ptcr" render builtin:cornell -o "$root/out/default.png"
else
  echo "no display: rendering the default scene instead of opening the viewer"
  "$ptcr" render builtin:cornell -o "$root/out/default.png" "$@"
fi
echo "rendered the default scene (builtin:cornell) to out/default.png"
