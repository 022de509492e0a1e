"""A small glTF 2.0 writer (binary .glb) and the geometry the generated peer scenes are made of.

Standard library only: the peer benchmark runs it with any python3, before Blender is involved.
Y is up, units are metres, every material is double-sided (PTCR and Cycles then agree on which
faces emit and reflect).
"""
import json
import math
import struct
from array import array


# ---- vectors -------------------------------------------------------------------------------

def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def add(a, b): return (a[0] + b[0], a[1] + b[1], a[2] + b[2])
def mul(a, s): return (a[0] * s, a[1] * s, a[2] * s)
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    n = math.sqrt(dot(a, a))
    return (a[0] / n, a[1] / n, a[2] / n) if n > 0 else (0.0, 1.0, 0.0)


def look_at_quaternion(eye, target, up=(0.0, 1.0, 0.0)):
    """Rotation (x, y, z, w) that turns a glTF camera or light (looking down -Z, +Y up) from eye
    towards target."""
    back = normalize(sub(eye, target))
    right = cross(up, back)
    if dot(right, right) < 1e-12:
        right = cross((0.0, 0.0, 1.0), back)
    right = normalize(right)
    upv = cross(back, right)
    m = [[right[0], upv[0], back[0]], [right[1], upv[1], back[1]], [right[2], upv[2], back[2]]]
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = (0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s)
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = ((m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = ((m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s)
    n = math.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


# ---- meshes --------------------------------------------------------------------------------

class Mesh:
    """Triangles with per-vertex normals (flat where added as quads, smooth on surfaces)."""

    def __init__(self):
        self.pos = array('f')
        self.nrm = array('f')
        self.idx = array('I')

    def vertex(self, p, n):
        self.pos.extend(p)
        self.nrm.extend(n)
        return len(self.pos) // 3 - 1

    def quad(self, a, b, c, d):
        """A planar quad a, b, c, d (counter-clockwise seen from its front), flat shaded."""
        n = normalize(cross(sub(b, a), sub(c, a)))
        i = [self.vertex(p, n) for p in (a, b, c, d)]
        self.idx.extend((i[0], i[1], i[2], i[0], i[2], i[3]))

    def box(self, lo, hi):
        """An axis-aligned box, faces outwards."""
        x0, y0, z0 = lo
        x1, y1, z1 = hi
        self.quad((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1))  # +z
        self.quad((x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0))  # -z
        self.quad((x1, y0, z1), (x1, y0, z0), (x1, y1, z0), (x1, y1, z1))  # +x
        self.quad((x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0))  # -x
        self.quad((x0, y1, z1), (x1, y1, z1), (x1, y1, z0), (x0, y1, z0))  # +y
        self.quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1))  # -y

    def grid(self, rows, cols, point, normal):
        """A smooth (rows+1) x (cols+1) vertex grid: point(u, v) and normal(u, v), u, v in [0, 1]."""
        base = len(self.pos) // 3
        for r in range(rows + 1):
            for c in range(cols + 1):
                u, v = c / cols, r / rows
                self.vertex(point(u, v), normal(u, v))
        w = cols + 1
        for r in range(rows):
            for c in range(cols):
                a = base + r * w + c
                for tri in ((a, a + 1, a + w + 1), (a, a + w + 1, a + w)):
                    self.triangle(*tri)

    def triangle(self, i, j, k):
        """Indices i, j, k, wound so that the geometric normal agrees with the vertex normals
        (renderers tell entering from leaving glass by the winding)."""
        p = [tuple(self.pos[3 * v:3 * v + 3]) for v in (i, j, k)]
        n = [tuple(self.nrm[3 * v:3 * v + 3]) for v in (i, j, k)]
        g = cross(sub(p[1], p[0]), sub(p[2], p[0]))
        self.idx.extend((i, j, k) if dot(g, add(add(n[0], n[1]), n[2])) >= 0 else (i, k, j))

    def sphere(self, center, radius, rows=24, cols=48):
        def d(u, v):
            th, ph = math.pi * (1.0 - v), 2.0 * math.pi * u
            return (math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph))
        self.grid(rows, cols, lambda u, v: add(center, mul(d(u, v), radius)), d)

    def lathe(self, profile, segments=64, inward=False):
        """A surface of revolution about +Y through the (radius, y) profile, smooth normals
        (outwards, or inwards for an inner wall)."""
        def ring_normal(i):
            a, b = profile[max(i - 1, 0)], profile[min(i + 1, len(profile) - 1)]
            dr, dy = b[0] - a[0], b[1] - a[1]
            n = normalize((dy, -dr, 0.0))
            return (-n[0], -n[1]) if inward else (n[0], n[1])
        rows = len(profile) - 1

        def point(u, v):
            r, y = profile[round(v * rows)]
            ph = 2.0 * math.pi * u * (-1 if inward else 1)
            return (r * math.cos(ph), y, -r * math.sin(ph))

        def normal(u, v):
            nr, ny = ring_normal(round(v * rows))
            ph = 2.0 * math.pi * u * (-1 if inward else 1)
            return (nr * math.cos(ph), ny, -nr * math.sin(ph))
        self.grid(rows, segments, point, normal)

    def tube(self, a, b, radius, segments=12):
        """An open cylinder from a to b."""
        axis = normalize(sub(b, a))
        e1 = normalize(cross(axis, (1.0, 0.0, 0.0) if abs(axis[0]) < 0.9 else (0.0, 0.0, 1.0)))
        e2 = cross(axis, e1)

        def radial(u):
            ph = 2.0 * math.pi * u
            return add(mul(e1, math.cos(ph)), mul(e2, math.sin(ph)))
        self.grid(1, segments, lambda u, v: add(add(a, mul(sub(b, a), v)), mul(radial(u), radius)),
                  lambda u, v: radial(u))


def smooth_normals(pos, idx):
    """Area-weighted vertex normals of an indexed triangle mesh (arrays of floats and ints)."""
    nrm = array('f', bytes(4 * len(pos)))
    acc = [0.0] * len(pos)
    for t in range(0, len(idx), 3):
        i, j, k = 3 * idx[t], 3 * idx[t + 1], 3 * idx[t + 2]
        ax, ay, az = pos[i], pos[i + 1], pos[i + 2]
        ux, uy, uz = pos[j] - ax, pos[j + 1] - ay, pos[j + 2] - az
        vx, vy, vz = pos[k] - ax, pos[k + 1] - ay, pos[k + 2] - az
        nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
        for o in (i, j, k):
            acc[o] += nx
            acc[o + 1] += ny
            acc[o + 2] += nz
    for o in range(0, len(pos), 3):
        x, y, z = acc[o], acc[o + 1], acc[o + 2]
        n = math.sqrt(x * x + y * y + z * z) or 1.0
        nrm[o], nrm[o + 1], nrm[o + 2] = x / n, y / n, z / n
    return nrm


# ---- the document --------------------------------------------------------------------------

class Gltf:
    def __init__(self):
        self.bin = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "PTCR scripts/peer/gltf.py"},
                    "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [],
                    "materials": [], "accessors": [], "bufferViews": [], "buffers": []}
        self.extensions = set()

    def _accessor(self, data, component, kind, count, target, bounds=False):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.bin),
                                        "byteLength": len(data) * data.itemsize, "target": target})
        self.bin += data.tobytes()
        acc = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": component,
               "count": count, "type": kind}
        if bounds:
            acc["min"] = [min(data[c::3]) for c in range(3)]
            acc["max"] = [max(data[c::3]) for c in range(3)]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def material(self, name, base=(0.8, 0.8, 0.8), roughness=1.0, metallic=0.0, emission=None,
                 transmission=None, ior=None, thickness=None):
        """thickness (KHR_materials_volume): a closed refracting solid; without it glTF's
        transmission is a thin wall that bends no light (PTCR follows that; Cycles' Principled
        BSDF always refracts)."""
        m = {"name": name, "doubleSided": True,
             "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0],
                                      "metallicFactor": metallic, "roughnessFactor": roughness}}
        ext = {}
        if emission:
            peak = max(emission)
            m["emissiveFactor"] = [c / peak for c in emission]
            if peak != 1.0:
                ext["KHR_materials_emissive_strength"] = {"emissiveStrength": peak}
        if transmission is not None:
            ext["KHR_materials_transmission"] = {"transmissionFactor": transmission}
        if ior is not None:
            ext["KHR_materials_ior"] = {"ior": ior}
        if thickness is not None:
            ext["KHR_materials_volume"] = {"thicknessFactor": thickness}
        if ext:
            m["extensions"] = ext
            self.extensions.update(ext)
        self.doc["materials"].append(m)
        return len(self.doc["materials"]) - 1

    def mesh(self, name, parts):
        """parts: [(Mesh, material index)] as the primitives of one mesh."""
        prims = []
        for m, mat in parts:
            n = len(m.pos) // 3
            p = self._accessor(m.pos, 5126, "VEC3", n, 34962, bounds=True)
            q = self._accessor(m.nrm, 5126, "VEC3", n, 34962)
            i = self._accessor(m.idx, 5125, "SCALAR", len(m.idx), 34963)
            prims.append({"attributes": {"POSITION": p, "NORMAL": q}, "indices": i, "material": mat})
        self.doc["meshes"].append({"name": name, "primitives": prims})
        return len(self.doc["meshes"]) - 1

    def node(self, name, **fields):
        self.doc["nodes"].append(dict(name=name, **fields))
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)
        return len(self.doc["nodes"]) - 1

    def camera(self, eye, target, vfov_deg, aspect):
        self.doc.setdefault("cameras", []).append(
            {"type": "perspective", "perspective": {"yfov": math.radians(vfov_deg), "aspectRatio": aspect,
                                                    "znear": 0.01}})
        self.node("camera", camera=len(self.doc["cameras"]) - 1, translation=list(eye),
                  rotation=look_at_quaternion(eye, target))

    def sun(self, direction_to_sun, irradiance, color=(1.0, 1.0, 1.0)):
        """A KHR_lights_punctual directional light shining from direction_to_sun, of this
        irradiance (PTCR: lux taken as W/m^2; Blender's importer in its COMPAT mode: sun strength
        in W/m^2)."""
        self.extensions.add("KHR_lights_punctual")
        ext = self.doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {"lights": []})
        ext["lights"].append({"type": "directional", "name": "sun", "color": list(color),
                              "intensity": irradiance})
        eye = tuple(direction_to_sun)
        self.node("sun", translation=list(eye), rotation=look_at_quaternion(eye, (0.0, 0.0, 0.0)),
                  extensions={"KHR_lights_punctual": {"light": len(ext["lights"]) - 1}})

    def save(self, path):
        doc = dict(self.doc)
        if self.extensions:
            doc["extensionsUsed"] = sorted(self.extensions)
        while len(self.bin) % 4:
            self.bin.append(0)
        doc["buffers"] = [{"byteLength": len(self.bin)}]
        write_glb(path, doc, bytes(self.bin))


def write_glb(path, doc, binary):
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(js), 0x4E4F534A) + js
    if binary:
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks)


def read_glb(path):
    """(json document, binary chunk) of a .glb file."""
    with open(path, "rb") as f:
        data = f.read()
    magic, _, _ = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67:
        raise ValueError(path + ": not a .glb file")
    off, doc, binary = 12, None, b""
    while off < len(data):
        length, kind = struct.unpack_from("<II", data, off)
        body = data[off + 8:off + 8 + length]
        if kind == 0x4E4F534A:
            doc = json.loads(body)
        elif kind == 0x004E4942:
            binary = body
        off += 8 + length
    return doc, binary
