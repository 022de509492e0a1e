#!/usr/bin/env bash
# Regenerates renderer/materials/bsdf_tables_data.cpp, the BSDF albedo tables shipped as
# constants, from BsdfTables::compute(). Run it after changing a lobe the tables integrate
# (GGX, Schlick Fresnel, Charlie sheen); the test "The shipped BSDF tables match the
# quadrature" fails until then.
#   scripts/gen-bsdf-tables.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target ptcr_gen_bsdf_tables -j2
"$build/bin/ptcr_gen_bsdf_tables" renderer/materials/bsdf_tables_data.cpp
echo "wrote renderer/materials/bsdf_tables_data.cpp; rebuild to use it"
