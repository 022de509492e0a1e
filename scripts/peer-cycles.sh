#!/usr/bin/env bash
# Peer benchmark against Blender Cycles: renders a scene set (the Cornell box, 2CylinderEngine
# under a white world, DamagedHelmet and SheenCloth under HDR maps, the Stanford dragon under a
# sky and sun, a glass vase with flowers, and an interior lit through a window) with PTCR and
# with Cycles (Blender 3.4, CPU), each at 64 spp against its own 1024-spp reference, and writes
# the table (seconds, relMSE, efficiency ratio, time per sample) and the images side by side
# into docs/performance.md (between <!-- peer-cycles:begin --> and <!-- peer-cycles:end -->)
# and docs/images/peer/. Models come from ../shared/models; the missing ones are skipped.
#
#   scripts/peer-cycles.sh [--install] [--quick] [--threads N] [--out DIR] [--build DIR] [RUN OPTIONS]
#
#   --install     install Debian's blender (and python3-numpy, which its glTF importer needs)
#                 when missing, with sudo when not root; without it a missing Blender only
#                 prints how to install it (like Embree, Blender is optional)
#   --quick       half resolution, 256-spp references, one timing each: a few minutes, to test
#   --threads N   threads for both renderers (default: all cores)
#   --out DIR     working directory (default out/peer-cycles): scenes, renders, logs, results.json;
#                 references are cached there and reused while scene, settings and binary match
#   --build DIR   where bin/ptcr is (default build)
#   RUN OPTIONS   passed to scripts/peer/run.py: --scenes a,b  --fresh  --no-docs  --repeat N
#                 --spp N  --ref-spp N  --models DIR  --blender PATH
# Every render runs at nice -n 19. The full run takes about an hour on 2 cores (most of it the
# 1024-spp references, cached for later runs); --quick about 5 minutes.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
install=0
build="$root/build"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --install) install=1 ;;
    --quick) args+=(--quick) ;;
    --threads|--out) [ $# -ge 2 ] || { echo "error: $1 needs a value" >&2; exit 2; }; args+=("$1" "$2"); shift ;;
    --build) [ $# -ge 2 ] || { echo "error: --build needs a value" >&2; exit 2; }; build="$2"; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed -e '/^set -euo/d' -e 's/^# \{0,1\}//'; exit 0 ;;
    *) args+=("$1") ;;
  esac
  shift
done

packages=(blender python3-numpy)
blender_ready() {
  command -v blender >/dev/null 2>&1 &&
    blender -b --python-exit-code 1 --python-expr "import numpy" >/dev/null 2>&1
}
if ! blender_ready; then
  if [ "$install" != 1 ]; then
    echo "peer-cycles: Blender (with numpy for its glTF importer) is not installed; nothing to do."
    echo "  install it with:  scripts/peer-cycles.sh --install ...   (or: sudo apt-get install ${packages[*]})"
    exit 0
  fi
  # shellcheck source=scripts/apt-prepare.sh
  . "$root/scripts/apt-prepare.sh"
  apt_prepare "no apt-get; install Blender 3.4 and numpy for its Python by hand" "${packages[@]}"
  echo "installing: ${packages[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
  blender_ready || { echo "error: Blender still cannot run with numpy" >&2; exit 1; }
fi
version="$(blender --version 2>/dev/null | head -n 1)"
case "$version" in
  "Blender 3.4"*) ;;
  *) echo "note: written for Blender 3.4 (Debian 12); found '$version'" ;;
esac
ptcr="$build/bin/ptcr"
[ -x "$ptcr" ] || { echo "error: no $ptcr (build first: scripts/build.sh)" >&2; exit 1; }
exec python3 "$root/scripts/peer/run.py" --ptcr "$ptcr" "${args[@]}"
