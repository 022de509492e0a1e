"""Blender side of the peer benchmark (run by run.py; Blender 3.4, background mode).

  blender -b --debug-cycles -P cycles_render.py -- render SCENE.glb OUT.exr JOB.json
  blender -b -P cycles_render.py -- bake-sky OUT.exr JOB.json

render: imports the glTF file into an empty scene and renders it with Cycles on the CPU, the
settings of the method (JOB: spp, seed, threads, width, height, bounces, world, repeat): no
adaptive sampling, denoising, clamping or glossy filter, the default pixel filter
(Blackman-Harris, 1.5 px), sun lamps made points of light (angle 0) as PTCR's directional lights
are. It renders `repeat` times (each a full render: sync, then path tracing) and saves the last
as linear float EXR. Cycles' own timing ("Render time (without synchronization)") is in its
log, which --debug-cycles sends to stderr; run.py reads it from there.

bake-sky: Cycles' Nishita sky (no sun disk) seen by an equirectangular camera oriented so that
the image is in the environment-map layout of both renderers (centre facing +X), as a map.
"""
import json
import math
import sys
import time

import warnings

import numpy

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    if not hasattr(numpy, "bool"):
        numpy.bool = bool  # Blender 3.4's glTF importer uses numpy.bool, gone from numpy 1.24 (Debian 12)

import bpy


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def cycles_settings(s, job):
    s.render.engine = "CYCLES"
    c = s.cycles
    c.device = "CPU"
    c.samples = job["spp"]
    c.seed = job["seed"]
    c.use_animated_seed = False
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0            # "filter glossy" (default 1) blurs glossy paths: biased
    c.light_sampling_threshold = 0.0
    c.time_limit = 0.0
    b = job["bounces"]
    c.max_bounces = b
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = c.volume_bounces = b
    c.transparent_max_bounces = b
    c.min_light_bounces = 0
    c.min_transparent_bounces = 0
    if hasattr(c, "use_guiding"):
        c.use_guiding = False      # path guiding (3.4, CPU only) is off by default; keep it so
    s.render.threads_mode = "FIXED"
    s.render.threads = job["threads"]
    s.render.resolution_x = job["width"]
    s.render.resolution_y = job["height"]
    s.render.resolution_percentage = 100
    s.render.film_transparent = False
    s.render.use_motion_blur = False
    s.view_settings.view_transform = "Standard"
    s.view_settings.look = "None"
    s.view_settings.exposure = 0.0
    s.view_settings.gamma = 1.0
    f = s.render.image_settings
    f.file_format = "OPEN_EXR"
    f.color_mode = "RGB"
    f.color_depth = "32"
    f.exr_codec = "ZIP"


def world(s, desc):
    w = bpy.data.worlds.new("peer")
    s.world = w
    w.use_nodes = True
    nt = w.node_tree
    bg = nt.nodes["Background"]
    bg.inputs["Strength"].default_value = desc.get("strength", 1.0)
    if desc["kind"] == "color":
        bg.inputs["Color"].default_value = list(desc["rgb"]) + [1.0]
    elif desc["kind"] == "env":
        tex = nt.nodes.new("ShaderNodeTexEnvironment")
        tex.image = bpy.data.images.load(desc["path"])
        tex.image.colorspace_settings.name = "Linear"
        tex.interpolation = "Linear"
        nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
    elif desc["kind"] == "nishita":
        tex = nt.nodes.new("ShaderNodeTexSky")
        tex.sky_type = "NISHITA"
        tex.sun_disc = False
        tex.sun_elevation = math.radians(desc["elevation"])
        tex.sun_rotation = math.radians(desc["rotation"])
        nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
    else:
        raise ValueError("unknown world " + desc["kind"])


def render(scene_file, out, job):
    s = reset()
    t0 = time.time()
    bpy.ops.import_scene.gltf(filepath=scene_file, convert_lighting_mode="COMPAT")
    import_seconds = time.time() - t0
    s = bpy.context.scene
    cams = sorted((o for o in s.objects if o.type == "CAMERA"), key=lambda o: o.name)
    if not cams:
        raise SystemExit("error: %s has no camera" % scene_file)
    s.camera = cams[0]
    for o in s.objects:
        if o.type == "LIGHT":
            if o.data.type == "SUN":
                o.data.angle = 0.0
            else:
                o.data.shadow_soft_size = 0.0
    cycles_settings(s, job)
    world(s, job["world"])
    walls = []
    for _ in range(job.get("repeat", 1)):
        t = time.time()
        bpy.ops.render.render()
        walls.append(time.time() - t)
    bpy.data.images["Render Result"].save_render(out, scene=s)
    cam = s.camera.data
    print("PEER-RESULT " + json.dumps({
        "import_seconds": import_seconds, "render_op_seconds": walls, "camera": s.camera.name,
        "vfov_deg": math.degrees(cam.angle_y), "sensor_fit": cam.sensor_fit,
        "pixel_filter": "%s %.2f px" % (s.cycles.pixel_filter_type, s.cycles.filter_width),
        "objects": len(s.objects)}), flush=True)


def bake_sky(out, job):
    s = reset()
    cycles_settings(s, dict(job, spp=16, seed=0, bounces=0))
    s.cycles.pixel_filter_type = "BOX"
    s.cycles.filter_width = 1.0
    world(s, dict(job["sky"], kind="nishita"))
    cam = bpy.data.cameras.new("pano")
    cam.type = "PANO"
    cam.cycles.panorama_type = "EQUIRECTANGULAR"
    o = bpy.data.objects.new("pano", cam)
    s.collection.objects.link(o)
    s.camera = o
    o.rotation_euler = (math.radians(90), 0.0, math.radians(-90))  # looks at +X, up +Z
    bpy.ops.render.render()
    bpy.data.images["Render Result"].save_render(out, scene=s)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    with open(argv[-1]) as f:
        job = json.load(f)
    if argv[0] == "render":
        render(argv[1], argv[2], job)
    elif argv[0] == "bake-sky":
        bake_sky(argv[1], job)
    else:
        raise SystemExit("usage: render SCENE OUT JOB | bake-sky OUT JOB")


main()
