#!/usr/bin/env bash
# Installs the Debian/Ubuntu packages PTCR builds and tests with, only those that are missing.
# Uses sudo when not root. Set PTCR_NO_INSTALL=1 to skip.
set -euo pipefail
[ "${PTCR_NO_INSTALL:-0}" = "1" ] && exit 0

packages=(
  build-essential cmake ninja-build pkg-config
  libglm-dev nlohmann-json3-dev libcli11-dev libstb-dev libtinyexr-dev catch2
  libglfw3-dev libepoxy-dev libimgui-dev libtinygltf-dev libtinyobjloader-dev
  xvfb xauth xdotool universal-ctags
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Optional: Intel Embree 3, the reference backend of `ptcr bench` (everything builds without it).
optional=(libembree-dev)
opt_missing=()
for p in "${optional[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    opt_missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && [ ${#opt_missing[@]} -eq 0 ] && exit 0

# shellcheck source=scripts/apt-prepare.sh
. "$(dirname "${BASH_SOURCE[0]}")/apt-prepare.sh"
apt_prepare "missing packages (${missing[*]}) and no apt-get; install them by hand" "${missing[@]}"
echo "installing: ${missing[*]} ${opt_missing[*]}"
$SUDO apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if [ ${#opt_missing[@]} -gt 0 ]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${opt_missing[@]}" ||
    echo "note: optional ${opt_missing[*]} not installed (ptcr bench runs without Embree)"
fi
