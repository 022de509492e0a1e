"""The peer benchmark's scene set, as glTF files both PTCR and Blender's importer read.

    python3 scenes.py PTCR_BINARY MODELS_DIR OUT_DIR [--quick]   writes OUT_DIR/scenes.json

Existing models are used as they are when they have a camera (2CylinderEngine); a model without
one gets PTCR's own framing (`choose_camera` in apps/ptcr/cli_common.cpp: the bounds seen from
+Z at a 40 degree vertical field of view) written into a copy, so both renderers use the same
camera. The Cornell box, the glass vase, the interior and the dragon's stage are generated here.
Lighting is described in the manifest: a constant colour, an HDR map, or a daylight sky that
run.py bakes once with Cycles' Nishita model into an equirectangular map both renderers use,
its sun a KHR_lights_punctual directional light written into the scene.
"""
import json
import math
import os
import subprocess
import sys

from array import array

sys.dont_write_bytecode = True  # no __pycache__ beside the scripts
from gltf import Gltf, Mesh, read_glb, write_glb, look_at_quaternion, smooth_normals, normalize  # noqa: E402


def sun_direction(elevation_deg, rotation_deg):
    """Direction towards the sun of Cycles' sky texture (sun_elevation, sun_rotation) in glTF's
    Y-up frame (Blender's (x, y, z) is glTF's (x, z, -y); the Nishita sun sits at longitude
    rotation + 90 degrees)."""
    e, r = math.radians(elevation_deg), math.radians(rotation_deg)
    return (-math.cos(e) * math.sin(r), math.sin(e), -math.cos(e) * math.cos(r))


# ---- generated scenes ----------------------------------------------------------------------

def cornell(path, aspect):
    """The Cornell box's measured geometry (cornell.edu, in metres) with Mitsuba's RGB
    reflectances and pbrt's light (17, 12, 4)."""
    g = Gltf()
    white = g.material("white", (0.725, 0.71, 0.68))
    red = g.material("red", (0.63, 0.065, 0.05))
    green = g.material("green", (0.14, 0.45, 0.091))
    light = g.material("light", (0.78, 0.78, 0.78), emission=(17.0, 12.0, 4.0))
    s = 0.01
    P = lambda *v: tuple(c * s for c in v)
    walls, left, right, lamp, blocks = Mesh(), Mesh(), Mesh(), Mesh(), Mesh()
    walls.quad(P(552.8, 0, 0), P(0, 0, 0), P(0, 0, 559.2), P(549.6, 0, 559.2))
    walls.quad(P(556, 548.8, 0), P(556, 548.8, 559.2), P(0, 548.8, 559.2), P(0, 548.8, 0))
    walls.quad(P(549.6, 0, 559.2), P(0, 0, 559.2), P(0, 548.8, 559.2), P(556, 548.8, 559.2))
    right.quad(P(0, 0, 559.2), P(0, 0, 0), P(0, 548.8, 0), P(0, 548.8, 559.2))
    left.quad(P(552.8, 0, 0), P(549.6, 0, 559.2), P(556, 548.8, 559.2), P(556, 548.8, 0))
    lamp.quad(P(343, 548.7, 227), P(343, 548.7, 332), P(213, 548.7, 332), P(213, 548.7, 227))
    for top, h in (([(130, 65), (82, 225), (240, 272), (290, 114)], 165),
                   ([(423, 247), (265, 296), (314, 456), (472, 406)], 330)):
        blocks.quad(*[P(x, h, z) for x, z in top])
        for i in range(4):
            (x0, z0), (x1, z1) = top[i], top[(i + 1) % 4]
            blocks.quad(P(x0, 0, z0), P(x0, h, z0), P(x1, h, z1), P(x1, 0, z1))
    m = g.mesh("cornell", [(walls, white), (blocks, white), (left, red), (right, green), (lamp, light)])
    g.node("cornell", mesh=m)
    g.camera(P(278, 273, -800), P(278, 273, 0), 39.3077, aspect)
    g.save(path)


def glass(path, aspect):
    """A glass vase (a solid of revolution, 4 mm walls, ior 1.5) holding three flowers, on a
    table under an HDR map: the caustics-and-refraction case of Khronos' GlassVaseFlowers."""
    g = Gltf()
    glass_m = g.material("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0, ior=1.5, thickness=0.004)
    table_m = g.material("table", (0.55, 0.42, 0.3), roughness=0.5)
    wall_m = g.material("backdrop", (0.8, 0.8, 0.78), roughness=0.9)
    stem_m = g.material("stem", (0.12, 0.35, 0.08), roughness=0.6)
    petals = [g.material("petal-%d" % i, c, roughness=0.7)
              for i, c in enumerate(((0.8, 0.1, 0.12), (0.9, 0.75, 0.1), (0.85, 0.4, 0.6)))]
    n, h, t, lift = 48, 0.28, 0.004, 0.001  # lifted 1 mm: no face coplanar with the table
    outer = [(0.045 + 0.035 * math.sin(math.pi * min(1.0, 1.15 * k / n)) - 0.015 * k / n, lift + h * k / n)
             for k in range(n + 1)]
    inner = [(r - t, y) for r, y in outer if y >= 1.5 * t]
    vase = Mesh()
    vase.lathe([(0.0, lift), outer[0]])                               # outer bottom
    vase.lathe(outer)                                                 # outer wall
    vase.lathe([(0.0, inner[0][1]), inner[0]], inward=True)           # inner bottom
    vase.lathe(inner, inward=True)                                    # inner wall
    vase.lathe([outer[-1], inner[-1]])                                # the rim
    flowers = []
    for i, (dx, dz, top) in enumerate(((0.045, 0.015, 0.47), (-0.035, 0.03, 0.43), (0.0, -0.045, 0.50))):
        stem, bloom = Mesh(), Mesh()
        tip = (dx, top, dz)
        stem.tube((-0.5 * dx, 0.02, -0.5 * dz), tip, 0.003)  # through the neck, clear of the glass
        bloom.sphere(tip, 0.032, rows=16, cols=32)
        flowers += [(stem, stem_m), (bloom, petals[i])]
    table, back = Mesh(), Mesh()
    table.quad((-1.5, 0, 1.5), (1.5, 0, 1.5), (1.5, 0, -1.5), (-1.5, 0, -1.5))
    back.quad((-1.5, 0, -0.6), (1.5, 0, -0.6), (1.5, 1.5, -0.6), (-1.5, 1.5, -0.6))
    g.node("vase", mesh=g.mesh("vase", [(vase, glass_m)]))
    g.node("flowers", mesh=g.mesh("flowers", flowers))
    g.node("stage", mesh=g.mesh("stage", [(table, table_m), (back, wall_m)]))
    g.camera((0.0, 0.3, 0.7), (0.0, 0.24, 0.0), 40.0, aspect)
    g.save(path)


def interior(path, aspect, sky):
    """A closed room, 5 x 2.7 x 4 m, lit only through a window in its +X wall by the sun and
    the sky outside (and the ground they light)."""
    g = Gltf()
    wall_m = g.material("plaster", (0.75, 0.74, 0.7), roughness=0.9)
    floor_m = g.material("floor", (0.45, 0.3, 0.18), roughness=0.4)
    ground_m = g.material("ground", (0.3, 0.32, 0.25), roughness=1.0)
    wood_m = g.material("table", (0.35, 0.22, 0.12), roughness=0.5)
    sofa_m = g.material("sofa", (0.15, 0.25, 0.5), roughness=0.9)
    metal_m = g.material("chrome", (0.9, 0.9, 0.9), roughness=0.1, metallic=1.0)
    X, Y, Z = 2.5, 2.7, 2.0
    wy0, wy1, wz0, wz1 = 0.8, 2.2, -0.8, 0.8
    room, floor = Mesh(), Mesh()
    floor.quad((-X, 0, Z), (X, 0, Z), (X, 0, -Z), (-X, 0, -Z))
    room.quad((-X, Y, -Z), (X, Y, -Z), (X, Y, Z), (-X, Y, Z))            # ceiling
    room.quad((-X, 0, -Z), (X, 0, -Z), (X, Y, -Z), (-X, Y, -Z))          # back (-Z)
    room.quad((X, 0, Z), (-X, 0, Z), (-X, Y, Z), (X, Y, Z))              # front (+Z)
    room.quad((-X, 0, Z), (-X, 0, -Z), (-X, Y, -Z), (-X, Y, Z))          # -X
    for (z0, z1, y0, y1) in ((-Z, Z, 0, wy0), (-Z, Z, wy1, Y), (-Z, wz0, wy0, wy1), (wz1, Z, wy0, wy1)):
        room.quad((X, y0, z1), (X, y0, z0), (X, y1, z0), (X, y1, z1))    # +X, around the window
    table, sofa, ball = Mesh(), Mesh(), Mesh()
    table.box((-0.2, 0.72, -1.0), (1.0, 0.76, -0.2))
    for lx, lz in ((-0.15, -0.95), (0.95, -0.95), (-0.15, -0.25), (0.95, -0.25)):
        table.box((lx - 0.03, 0.0, lz - 0.03), (lx + 0.03, 0.72, lz + 0.03))
    sofa.box((-2.3, 0.0, 0.6), (-0.6, 0.45, 1.6))
    sofa.box((-2.3, 0.45, 1.35), (-0.6, 0.9, 1.6))
    ball.sphere((0.4, 0.88, -0.6), 0.12)
    ground = Mesh()
    ground.quad((-60, -0.02, 60), (60, -0.02, 60), (60, -0.02, -60), (-60, -0.02, -60))
    g.node("room", mesh=g.mesh("room", [(room, wall_m), (floor, floor_m), (table, wood_m),
                                         (sofa, sofa_m), (ball, metal_m)]))
    g.node("ground", mesh=g.mesh("ground", [(ground, ground_m)]))
    g.sun(sun_direction(sky["elevation"], sky["rotation"]), sky["sun"], sky["sun_color"])
    g.camera((-2.3, 1.45, 1.5), (1.2, 0.7, -0.4), 58.0, aspect)
    g.save(path)


def load_obj(path):
    """Positions and triangles (fan-triangulated polygons) of an OBJ file."""
    pos, idx = array('f'), array('I')
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                pos.extend(float(x) for x in line.split()[1:4])
            elif line.startswith("f "):
                nv = len(pos) // 3
                vs = [int(w.split("/")[0]) for w in line.split()[1:]]
                vs = [v - 1 if v > 0 else nv + v for v in vs]
                for k in range(1, len(vs) - 1):
                    idx.extend((vs[0], vs[k], vs[k + 1]))
    return pos, idx


def dragon(path, obj, aspect, sky):
    """The Stanford dragon (red plastic) on a grey ground under the sky and its sun."""
    pos, idx = load_obj(obj)
    m = Mesh()
    m.pos, m.idx, m.nrm = pos, idx, smooth_normals(pos, idx)
    lo = [min(pos[c::3]) for c in range(3)]
    hi = [max(pos[c::3]) for c in range(3)]
    g = Gltf()
    red = g.material("plastic", (0.6, 0.08, 0.05), roughness=0.3)
    grey = g.material("ground", (0.5, 0.5, 0.5), roughness=0.8)
    ground = Mesh()
    y = lo[1]
    ground.quad((-3, y, 3), (3, y, 3), (3, y, -3), (-3, y, -3))
    g.node("dragon", mesh=g.mesh("dragon", [(m, red)]))
    g.node("ground", mesh=g.mesh("ground", [(ground, grey)]))
    c = [(a + b) / 2 for a, b in zip(lo, hi)]
    d = normalize((0.35, 0.32, 1.0))
    g.camera(tuple(c[i] + 0.4 * d[i] for i in range(3)), (c[0], c[1] - 0.01, c[2]), 34.0, aspect)
    g.sun(sun_direction(sky["elevation"], sky["rotation"]), sky["sun"], sky["sun_color"])
    g.save(path)


# ---- existing models, framed as PTCR frames them ------------------------------------------------

def ptcr_framing(ptcr, model):
    """Eye, target and vertical field of view of PTCR's camera for a model without one."""
    out = subprocess.run([ptcr, "info", "--json", model], check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["bounds"]
    lo, hi = b["min"], b["max"]
    c = [(a + z) / 2 for a, z in zip(lo, hi)]
    ext = [z - a for a, z in zip(lo, hi)]
    radius = 0.5 * math.sqrt(sum(e * e for e in ext)) or 1.0
    vfov = 40.0
    dist = radius / math.sin(math.radians(vfov / 2))
    offset = (0.0, 0.0, dist)
    if ext[1] <= 0.05 * max(ext[0], ext[2]):
        offset = (0.0, dist * math.sin(math.radians(50)), dist * math.cos(math.radians(50)))
    return tuple(c[i] + offset[i] for i in range(3)), tuple(c), vfov


def with_camera(ptcr, model, out_dir, name, aspect):
    """A copy of model (.glb, or .gltf with its resources linked beside it) with PTCR's framing
    as its camera; returns the copy's path."""
    eye, target, vfov = ptcr_framing(ptcr, model)
    if model.endswith(".glb"):
        doc, binary = read_glb(model)
    else:
        with open(model) as f:
            doc, binary = json.load(f), None
    doc.setdefault("cameras", []).append({"type": "perspective", "perspective": {
        "yfov": math.radians(vfov), "aspectRatio": aspect, "znear": 0.001}})
    doc.setdefault("nodes", []).append({"name": "ptcr-framing", "camera": len(doc["cameras"]) - 1,
                                        "translation": list(eye), "rotation": look_at_quaternion(eye, target)})
    scene = doc.get("scene", 0)
    doc["scenes"][scene].setdefault("nodes", []).append(len(doc["nodes"]) - 1)
    if binary is not None:
        path = os.path.join(out_dir, name + ".glb")
        write_glb(path, doc, binary)
        return path
    folder = os.path.join(out_dir, name)
    os.makedirs(folder, exist_ok=True)
    for item in doc.get("buffers", []) + doc.get("images", []):
        uri = item.get("uri", "")
        if uri and not uri.startswith("data:"):
            link = os.path.join(folder, uri)
            if not os.path.lexists(link):
                os.symlink(os.path.join(os.path.dirname(os.path.abspath(model)), uri), link)
    path = os.path.join(folder, os.path.basename(model))
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


# ---- the set --------------------------------------------------------------------------------

def main():
    ptcr, models, out = sys.argv[1:4]
    quick = "--quick" in sys.argv[4:]
    os.makedirs(out, exist_ok=True)
    scale = 2 if quick else 1
    W, H = 320 // scale, 240 // scale
    aspect = W / H
    hdr = os.path.join(models, "hdr")
    # One daylight for the dragon and the interior: Nishita sky (elevation, rotation in degrees,
    # times `strength`) and a white-yellow sun of `sun` W/m^2, as a directional light.
    sky = {"elevation": 35.0, "rotation": 250.0, "strength": 0.1, "sun": 3.0, "sun_color": [1.0, 0.9, 0.75]}
    sky_world = {"kind": "sky", "sky": sky}
    scenes = []

    def add(name, title, path, world, width=W, height=H, note=""):
        scenes.append({"name": name, "title": title, "file": path, "world": world,
                       "width": width, "height": height, "note": note})

    def fresh(path):  # generated files are kept between runs unless the generator changed
        return os.path.exists(path) and os.path.getmtime(path) > max(
            os.path.getmtime(os.path.join(os.path.dirname(__file__), f)) for f in ("scenes.py", "gltf.py"))

    p = os.path.join(out, "cornell.glb")
    side = 280 // scale
    fresh(p) or cornell(p, 1.0)
    add("cornell", "Cornell box", p, {"kind": "color", "rgb": [0, 0, 0]}, side, side,
        "generated: the measured Cornell box, one emissive quad")
    engine = os.path.join(models, "gltf/2CylinderEngine/glTF-Binary/2CylinderEngine.glb")
    if os.path.exists(engine):
        add("2CylinderEngine", "2CylinderEngine", engine, {"kind": "color", "rgb": [1, 1, 1]},
            note="121k triangles in 82 nodes, its own camera, white world")
    for name, rel, env in (("DamagedHelmet", "gltf/DamagedHelmet/glTF-Binary/DamagedHelmet.glb", "courtyard.hdr"),
                           ("SheenCloth", "gltf/SheenCloth/glTF/SheenCloth.gltf", "interior.hdr")):
        model = os.path.join(models, rel)
        if os.path.exists(model) and os.path.exists(os.path.join(hdr, env)):
            add(name, name, with_camera(ptcr, model, out, name, aspect),
                {"kind": "env", "path": os.path.join(hdr, env)},
                note="PTCR's framing written into a copy; HDR map %s" % env)
    obj = os.path.join(models, "obj/stanford-dragon", "dragon_vrip_res2.obj" if quick else "dragon_vrip.obj")
    if os.path.exists(obj):
        p = os.path.join(out, "dragon-%s.glb" % ("res2" if quick else "full"))
        fresh(p) or dragon(p, obj, aspect, sky)
        add("dragon", "Stanford dragon", p, sky_world,
            note="%s triangles on a ground plane; sky and sun" % ("202k" if quick else "871k"))
    courtyard = os.path.join(hdr, "courtyard.hdr")
    if os.path.exists(courtyard):
        p = os.path.join(out, "glass.glb")
        fresh(p) or glass(p, aspect)
        add("glass", "Glass vase and flowers", p, {"kind": "env", "path": courtyard},
            note="generated: a 4 mm glass vase (ior 1.5) with three flowers on a table; HDR map courtyard.hdr")
    p = os.path.join(out, "interior.glb")
    fresh(p) or interior(p, aspect, sky)
    add("interior", "Interior through a window", p, sky_world,
        note="generated: a closed room lit only through one window by the sun and sky")
    with open(os.path.join(out, "scenes.json"), "w") as f:
        json.dump({"scenes": scenes, "sky": sky}, f, indent=1)
    print("scenes: " + ", ".join(s["name"] for s in scenes))


if __name__ == "__main__":
    main()
