"""Image side of the peer benchmark, run in Blender's Python (it reads OpenEXR and has numpy):

  blender -b -P compare.py -- JOB.json OUT.json

JOB: {"scenes": [{"name", "images": {"cycles", "cycles_ref", "ptcr", "ptcr_ref", ...}, "png", "downsample"}]}.
For each scene: relMSE = mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01) of each
renderer's measurement against its own reference (the definition of `ptcr converge`), the same
between the two references (how far apart the renderers' converged images are), their mean
luminances, and a 2x2 PNG: the two 64-spp renders over the two references (Cycles left, PTCR
right), each box-filtered to 1/downsample of its size, one exposure for all four (the 97th
percentile of the references' luminance at 0.9), clipped, sRGB-encoded.
"""
import json
import sys

import numpy as np
import bpy

LUM = np.array([0.2126, 0.7152, 0.0722])


def load(path):
    img = bpy.data.images.load(path, check_existing=False)
    img.colorspace_settings.name = "Linear"
    w, h = img.size
    buf = np.empty(w * h * img.channels, dtype=np.float32)
    img.pixels.foreach_get(buf)
    rgb = buf.reshape(h, w, img.channels)[::-1, :, :3].astype(np.float64)  # rows top-down
    bpy.data.images.remove(img)
    bad = int((~np.isfinite(rgb)).sum())
    return np.nan_to_num(rgb, nan=0.0, posinf=0.0, neginf=0.0), bad


def rel_mse(x, ref):
    return float(np.mean((x - ref) ** 2 / (ref ** 2 + 0.01)))


def srgb(x):
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def save_png(path, rgb):
    h, w, _ = rgb.shape
    img = bpy.data.images.new("png", w, h, alpha=False, float_buffer=False)
    rgba = np.ones((h, w, 4), dtype=np.float32)
    rgba[:, :, :3] = np.round(srgb(rgb) * 255.0) / 255.0
    img.pixels.foreach_set(rgba[::-1].ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()
    bpy.data.images.remove(img)


def shrink(rgb, f):
    """Box-filtered to 1/f of the size (the page's images stay small: noise barely compresses)."""
    if f == 1:
        return rgb
    h, w, _ = rgb.shape
    h, w = h // f * f, w // f * f
    return rgb[:h, :w].reshape(h // f, f, w // f, f, 3).mean(axis=(1, 3))


def grid(panels, exposure, gap=2):
    """[[top-left, top-right], [bottom-left, bottom-right]] with a grey gap between."""
    h, w, _ = panels[0][0].shape
    out = np.full((2 * h + gap, 2 * w + gap, 3), 0.18)
    for r, row in enumerate(panels):
        for c, p in enumerate(row):
            out[r * (h + gap):r * (h + gap) + h, c * (w + gap):c * (w + gap) + w] = p * exposure
    return out


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    with open(argv[0]) as f:
        job = json.load(f)
    results = {}
    for sc in job["scenes"]:
        im, bad = {}, {}
        for k, path in sc["images"].items():
            im[k], bad[k] = load(path)
        r = {"nonfinite": bad}
        for k in im:
            if k.endswith("_ref"):
                continue
            ref = im.get(k.split("_")[0] + "_ref")
            if ref is not None:
                r["relmse_" + k] = rel_mse(im[k], ref)
        r["relmse_refs"] = rel_mse(im["ptcr_ref"], im["cycles_ref"])
        r["mean_lum"] = {k: float((v @ LUM).mean()) for k, v in im.items()}
        lum = np.concatenate([(im["cycles_ref"] @ LUM).ravel(), (im["ptcr_ref"] @ LUM).ravel()])
        p97 = float(np.percentile(lum, 97))
        exposure = 0.9 / p97 if p97 > 0 else 1.0
        r["png_exposure"] = exposure
        if sc.get("png"):
            f = max(1, sc.get("downsample", 1))
            p = {k: shrink(v, f) for k, v in im.items()}
            save_png(sc["png"], grid([[p["cycles"], p["ptcr"]], [p["cycles_ref"], p["ptcr_ref"]]], exposure))
        results[sc["name"]] = r
        print("compared %s: %s" % (sc["name"], json.dumps(r)), flush=True)
    with open(argv[1], "w") as f:
        json.dump(results, f, indent=1)


main()
