#!/usr/bin/env bash
# Mean ratios of our SIMD traversal to Embree and to our scalar path over several `ptcr bench`
# runs (one thread, Mrays per CPU-second, each timing the best of 3). On a shared machine whose
# speed drifts, one run's ratios move by about ±10%; the mean of a few runs moves less.
# Usage: scripts/bench-ratios.sh [-n RUNS] [-b BUILD_DIR] SCENE...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs=4
build="$root/build"
while getopts "n:b:" o; do
  case "$o" in n) runs="$OPTARG" ;; b) build="$OPTARG" ;; *) exit 2 ;; esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "usage: $0 [-n RUNS] [-b BUILD_DIR] SCENE..." >&2; exit 2; }
for scene in "$@"; do
  echo "$scene ($runs runs)"
  for i in $(seq "$runs"); do
    "$build/bin/ptcr" bench "$scene" --rays 100000 --threads 1 --backend simd scalar embree --repeat 3 --no-check |
      awk -v r="$i" '/^  (simd|scalar|embree) +(primary|diffuse|shadow) /{print r, $1, $2, $4}'
  done | awk '
    { v[$1" "$2" "$3] = $4; runs[$1] = 1; kinds[$3] = 1 }
    END {
      split("primary diffuse shadow", order, " ")
      for (o = 1; o <= 3; ++o) {
        k = order[o]; if (!(k in kinds)) continue
        se = ss = n = 0; mn = 1e9; mx = 0
        for (r in runs) {
          e = v[r" embree "k]; s = v[r" simd "k]; c = v[r" scalar "k]
          if (e == "" || e == 0 || c == 0) continue
          se += s / e; ss += s / c; ++n
          if (s / e < mn) mn = s / e
          if (s / e > mx) mx = s / e
        }
        if (n) printf "  %-8s simd/embree %.2f (%.2f-%.2f)  simd/scalar %.2f\n", k, se / n, mn, mx, ss / n
        else printf "  %-8s no embree rows (built without Embree?)\n", k
      }
    }'
done
