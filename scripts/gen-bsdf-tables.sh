#!/usr/bin/env bash
# Regenerates renderer/materials/bsdf_tables_data.cpp and dielectric_tables_data.cpp, the
# albedo tables shipped as constants, from BsdfTables::compute() and
# DielectricTables::compute(). Run it after changing a lobe the tables integrate (GGX,
# Schlick Fresnel, Charlie sheen, the rough dielectric); the tests "The shipped ... tables
# match the quadrature" fail until then.
#   scripts/gen-bsdf-tables.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target ptcr_gen_bsdf_tables -j2
"$build/bin/ptcr_gen_bsdf_tables" renderer/materials/bsdf_tables_data.cpp renderer/materials/dielectric_tables_data.cpp
echo "wrote renderer/materials/bsdf_tables_data.cpp and dielectric_tables_data.cpp; rebuild to use them"
