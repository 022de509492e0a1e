#!/usr/bin/env bash
# Regenerates the measured part of docs/performance.md (table) and docs/images/bench.svg (plot)
# from one `ptcr bench` run. Usage: scripts/bench-docs.sh [BUILD_DIR] [-- extra ptcr bench args]
# Environment: PTCR_BENCH_JSON=FILE reuses an existing JSON instead of running the benchmark.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
[ $# -gt 0 ] && shift
[ "${1:-}" = "--" ] && shift
json="${PTCR_BENCH_JSON:-}"
if [ -z "$json" ]; then
  json="$(mktemp /tmp/ptcr-bench.XXXXXX.json)"
  models=/work/shared/models
  scenes=(builtin:cornell)
  [ -f "$models/obj/stanford-dragon/dragon_vrip.obj" ] && scenes+=("$models/obj/stanford-dragon/dragon_vrip.obj")
  [ -f "$models/gltf/SheenCloth/glTF/SheenCloth.gltf" ] && scenes+=("$models/gltf/SheenCloth/glTF/SheenCloth.gltf")
  "$build/bin/ptcr" bench "${scenes[@]}" --sweep --json "$json" "$@"
fi
python3 - "$json" "$root/docs/performance.md" "$root/docs/images/bench.svg" <<'EOF'
import json, sys, html, os, re
records = json.load(open(sys.argv[1]))
doc_path, svg_path = sys.argv[2], sys.argv[3]
scenes = []
for r in records:
    if r["scene"] != "sweep" and r["scene"] not in scenes:
        scenes.append(r["scene"])
kinds = ["primary", "diffuse", "shadow"]
order = ["simd", "scalar", "binary", "brute", "embree"]
def rec(scene, backend, kind, threads):
    for r in records:
        if r["scene"] == scene and r["backend"] == backend and r["rays"] == kind and r["threads"] == threads:
            return r
    return None
nt = max([r["threads"] for r in records] + [1])
# Single-thread figures per CPU-second (robust on a shared machine); all-thread ones per
# wall-clock second (they show the scaling, and the load).
def rate(r):
    return r.get("mrays_per_cpu_s") or r["mrays_per_s"] if r["threads"] == 1 else r["mrays_per_s"]
short = lambda s: os.path.basename(s).replace("builtin:", "")

lines = []
for sc in scenes:
    any_r = next(r for r in records if r["scene"] == sc)
    lines.append(f"**{short(sc)}** ({any_r['triangles']} triangles, {any_r.get('spheres', 0)} spheres)\n")
    lines.append(f"| backend | build ms (wall / CPU) | bytes/prim | " + " | ".join(f"{k} 1T (per CPU-s) | {k} {nt}T (wall)" for k in kinds) +
                 " | vs Embree (1T: primary / diffuse / shadow) |")
    lines.append("|" + "---|" * (3 + 2 * len(kinds) + 1))
    for be in order:
        row = [rec(sc, be, k, t) for k in kinds for t in (1, nt)]
        if not any(row):
            continue
        first = next(r for r in row if r)
        cells = [f"{rate(r):.2f}" if r else "–" for r in row]
        ratio = []
        for k in kinds:
            a, e = rec(sc, be, k, 1), rec(sc, "embree", k, 1)
            ratio.append(f"{rate(a) / rate(e):.2f}" if a and e and be != "embree" else "–")
        lines.append(f"| {be} | {first['build_ms']:.0f} / {first.get('build_cpu_ms', 0):.0f} | {first.get('bytes_per_prim', 0):.0f} | " + " | ".join(cells) +
                     " | " + " / ".join(ratio) + " |")
    lines.append("")
sweep = [r for r in records if r["scene"] == "sweep"]
if sweep:
    lines.append("**BVH against brute force** (PTCR 2.0's sweep, [history](history.md#measurements): a square of k triangles, one thread, Mrays/s)\n")
    lines.append("| triangles | wide SIMD | binary | brute | SIMD / brute |")
    lines.append("|---|---|---|---|---|")
    for tris in sorted({r["triangles"] for r in sweep}):
        g = {r["backend"]: rate(r) for r in sweep if r["triangles"] == tris}
        lines.append(f"| {tris} | {g.get('simd', 0):.2f} | {g.get('binary', 0):.2f} | {g.get('brute', 0):.3f} | "
                     f"{g.get('simd', 0) / max(g.get('brute', 1e-9), 1e-9):.0f}× |")
    lines.append("")
table = "\n".join(lines)

# Plot: single-thread Mrays/s per scene and ray kind, one bar per backend.
colors = {"simd": "#1f77b4", "scalar": "#aec7e8", "binary": "#ff7f0e", "brute": "#bbbbbb", "embree": "#2ca02c"}
groups = [(sc, k) for sc in scenes for k in kinds]
bes = [b for b in order if b != "brute" and any(r["backend"] == b for r in records)]
gw, bw, h, top, left = 26 + 18 * len(bes), 18, 260, 30, 50
width = left + gw * len(groups) + 160
vmax = max([rate(r) for r in records if r["threads"] == 1 and r["backend"] in bes and r["scene"] != "sweep"] + [1])
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h + top + 70}" font-family="sans-serif" font-size="11">',
       f'<rect width="100%" height="100%" fill="white"/>',
       f'<text x="{left}" y="18" font-size="13">Single-thread throughput (Mrays per CPU-second), same rays for every backend</text>']
for i in range(6):
    v = vmax * i / 5
    y = top + h - h * i / 5
    svg.append(f'<line x1="{left}" x2="{left + gw * len(groups)}" y1="{y:.1f}" y2="{y:.1f}" stroke="#ddd"/>')
    svg.append(f'<text x="{left - 4}" y="{y + 4:.1f}" text-anchor="end">{v:.1f}</text>')
for gi, (sc, k) in enumerate(groups):
    x0 = left + gi * gw + 8
    for bi, be in enumerate(bes):
        r = rec(sc, be, k, 1)
        if not r:
            continue
        bh = h * rate(r) / vmax
        svg.append(f'<rect x="{x0 + bi * bw}" y="{top + h - bh:.1f}" width="{bw - 2}" height="{bh:.1f}" fill="{colors[be]}"/>')
    svg.append(f'<text x="{x0 + len(bes) * bw / 2:.0f}" y="{top + h + 14}" text-anchor="middle">{k}</text>')
    if k == kinds[1]:
        svg.append(f'<text x="{x0 + len(bes) * bw / 2:.0f}" y="{top + h + 30}" text-anchor="middle" font-weight="bold">{html.escape(short(sc))}</text>')
for bi, be in enumerate(bes):
    y = top + 10 + bi * 16
    x = left + gw * len(groups) + 20
    svg.append(f'<rect x="{x}" y="{y - 9}" width="12" height="12" fill="{colors[be]}"/><text x="{x + 18}" y="{y + 1}">{be}</text>')
svg.append("</svg>")
os.makedirs(os.path.dirname(svg_path), exist_ok=True)
open(svg_path, "w").write("\n".join(svg) + "\n")

doc = open(doc_path).read()
begin, end = "<!-- bench:begin -->", "<!-- bench:end -->"
doc = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda m: begin + "\n" + table + "\n" + end, doc, flags=re.S)
open(doc_path, "w").write(doc)
print(f"wrote {doc_path} and {svg_path}")
EOF
