"""The peer benchmark against Blender Cycles: renders scenes.py's set with PTCR and with Cycles,
each against its own reference, and writes the table and images into docs/performance.md.
Started by scripts/peer-cycles.sh (which checks for Blender); see that script for the options.
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ beside the scripts
import report  # noqa: E402


def log(msg):
    print("[peer] " + msg, flush=True)


def clean_env():
    """The environment without a Python version manager's directories: Blender's embedded Python
    finds its standard library (and the system's numpy) from PATH's python3, and pyenv's shims put
    another interpreter first."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYENV") and k not in ("PYTHONHOME", "PYTHONPATH")}
    env["PATH"] = os.pathsep.join(d for d in env.get("PATH", "").split(os.pathsep)
                                  if "/.pyenv/" not in d + "/" and "/pyenv/" not in d)
    return env


def run(cmd, **kw):
    """Runs cmd at the lowest priority; returns the completed process (raises on failure)."""
    cmd = ["nice", "-n", "19"] + [str(c) for c in cmd]
    p = subprocess.run(cmd, capture_output=True, text=True, env=clean_env(), **kw)
    if p.returncode != 0:
        sys.stderr.write(p.stdout[-4000:] + p.stderr[-4000:])
        raise SystemExit("error: command failed (%d): %s" % (p.returncode, " ".join(cmd)))
    return p


class Bench:
    def __init__(self, a):
        self.a = a
        self.out = os.path.abspath(a.out)
        os.makedirs(self.out, exist_ok=True)
        st = os.stat(a.ptcr)
        self.ptcr_id = "%s:%d:%d" % (os.path.realpath(a.ptcr), st.st_size, int(st.st_mtime))
        self.blender_version = run([a.blender, "--version"]).stdout.splitlines()[0].strip()
        # PTCR's default sampler (from its --help), and the other one, measured as well.
        help_text = run([a.ptcr, "render", "--help"]).stdout
        m = re.search(r"(independent|sobol) \([^)]*the default\)", help_text) or \
            re.search(r"default: the scene's, else (independent|sobol)", help_text)
        self.default_sampler = m.group(1) if m else "independent"
        self.alt_sampler = "independent" if self.default_sampler == "sobol" else "sobol"
        with open(os.path.join(HERE, "cycles_render.py"), "rb") as f:
            self.script_hash = hashlib.sha1(f.read()).hexdigest()[:12]

    # ---- caching: a reference is kept while everything that made it is unchanged ----
    def cached(self, path, key):
        side = path + ".key"
        if self.a.fresh or not os.path.exists(path) or not os.path.exists(side):
            return False
        with open(side) as f:
            return f.read() == key

    def remember(self, path, key):
        with open(path + ".key", "w") as f:
            f.write(key)

    @staticmethod
    def file_key(path):
        """The scene file by content: regenerating it unchanged keeps its references."""
        h = hashlib.sha1()
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        return "%s:%s" % (os.path.basename(path), h.hexdigest())

    # ---- lighting ----
    def bake_sky(self, sky):
        w, h = (512, 256) if self.a.quick else (1024, 512)
        job = {"threads": self.a.threads, "width": w, "height": h, "sky": sky}
        key = json.dumps(job, sort_keys=True) + self.blender_version
        path = os.path.join(self.out, "sky-%s.exr" % hashlib.sha1(key.encode()).hexdigest()[:10])
        if not self.cached(path, key):
            log("baking the Nishita sky into %s (%dx%d)" % (os.path.basename(path), w, h))
            jf = path + ".job.json"
            with open(jf, "w") as f:
                json.dump(job, f)
            run([self.a.blender, "-b", "--python-exit-code", "1", "-P", os.path.join(HERE, "cycles_render.py"),
                 "--", "bake-sky", path, jf])
            self.remember(path, key)
        return path

    def world_of(self, sc, sky_map):
        w = sc["world"]
        if w["kind"] == "sky":
            return {"kind": "env", "path": sky_map}
        return w

    @staticmethod
    def ptcr_world_args(world):
        if world["kind"] == "color":
            return ["--background", ",".join("%g" % c for c in world["rgb"])]
        # --env-intensity 1: on a model without lights, --env would keep the intensity (3) of
        # PTCR's default daylight, which it replaces.
        return ["--env", world["path"], "--env-intensity", "1"]

    # ---- the renderers ----
    def ptcr(self, sc, world, spp, seed, out, sampler=None):
        stats = out + ".stats.json"
        cmd = [self.a.ptcr, "render", sc["file"], "--width", sc["width"], "--height", sc["height"],
               "--spp", spp, "--seed", seed, "--threads", self.a.threads,
               "--max-bounces", self.a.bounces + 1, "-q", "-o", out, "--stats", stats] + self.ptcr_world_args(world)
        if sampler:
            cmd += ["--sampler", sampler]
        t = time.time()
        run(cmd)
        wall = time.time() - t
        with open(stats) as f:
            s = json.load(f)
        return {"seconds": s["seconds"], "wall": wall, "bake_seconds": s.get("bake_seconds"),
                "spp": s["spp"], "invalid_samples": s.get("invalid_samples", 0), "triangles": s.get("triangles")}

    def cycles(self, sc, world, spp, seed, out, repeat):
        job = {"spp": spp, "seed": seed, "threads": self.a.threads, "width": sc["width"],
               "height": sc["height"], "bounces": self.a.bounces, "world": world, "repeat": repeat}
        jf = out + ".job.json"
        with open(jf, "w") as f:
            json.dump(job, f)
        t = time.time()
        p = run([self.a.blender, "-b", "--python-exit-code", "1", "--debug-cycles", "-P",
                 os.path.join(HERE, "cycles_render.py"), "--", "render", sc["file"], out, jf])
        wall = time.time() - t
        res = {}
        for line in p.stdout.splitlines():
            if line.startswith("PEER-RESULT "):
                res = json.loads(line[len("PEER-RESULT "):])
        text = p.stdout + p.stderr
        times = [float(x) for x in re.findall(r"Render time \(without synchronization\): ([0-9.eE+-]+)", text)]
        with open(out + ".log", "w") as f:
            f.write(text)
        if times:
            res["seconds_all"], res["seconds"], res["timer"] = times, min(times), "cycles"
        else:  # no Cycles log (a build without it): the render operator's wall time, sync included
            res["seconds_all"] = res.get("render_op_seconds", [wall])
            res["seconds"], res["timer"] = min(res["seconds_all"]), "wall"
        res["process_wall"] = wall
        return res

    # ---- one scene ----
    def reference(self, sc, who, path, key, render):
        """A reference image's result: the cached one when `key` matches, else render() it."""
        if self.cached(path, key):
            log("%s: %s reference (cached)" % (sc["name"], who))
            with open(path + ".result.json") as f:
                return json.load(f)
        log("%s: %s reference, %d spp" % (sc["name"], who, self.a.ref_spp))
        result = render()
        with open(path + ".result.json", "w") as f:
            json.dump(result, f)
        self.remember(path, key)
        return result

    def scene(self, sc, sky_map):
        a, d = self.a, os.path.join(self.out, sc["name"])
        os.makedirs(d, exist_ok=True)
        world = self.world_of(sc, sky_map)
        base = json.dumps({"file": self.file_key(sc["file"]), "w": sc["width"], "h": sc["height"],
                           "world": world, "bounces": a.bounces, "threads": a.threads}, sort_keys=True)
        r = {"name": sc["name"]}
        path = os.path.join(d, "ptcr_ref.exr")
        key = base + self.ptcr_id + ":%d:%s" % (a.ref_spp, self.ptcr_world_args(world))
        r["ptcr_ref"] = self.reference(sc, "PTCR", path, key, lambda: self.ptcr(sc, world, a.ref_spp, 1, path))
        path = os.path.join(d, "cycles_ref.exr")
        key = base + self.blender_version + ":%d:%s" % (a.ref_spp, self.script_hash)
        r["cycles_ref"] = self.reference(sc, "Cycles", path, key,
                                         lambda: self.cycles(sc, world, a.ref_spp, 1, path, 1))
        log("%s: %d spp, best of %d: PTCR, PTCR --sampler %s, Cycles" % (sc["name"], a.spp, a.repeat, self.alt_sampler))
        for k, sampler in (("ptcr", None), ("ptcr_alt", self.alt_sampler)):
            runs = [self.ptcr(sc, world, a.spp, 0, os.path.join(d, k + ".exr"), sampler) for _ in range(a.repeat)]
            best = min(runs, key=lambda x: x["seconds"])
            r[k] = dict(best, seconds_all=[x["seconds"] for x in runs])
        r["cycles"] = self.cycles(sc, world, a.spp, 0, os.path.join(d, "cycles.exr"), a.repeat)
        r["images"] = {k: os.path.join(d, k + ".exr") for k in ("cycles", "cycles_ref", "ptcr", "ptcr_ref", "ptcr_alt")}
        log("%s: PTCR %.2f s, Cycles %.2f s" % (sc["name"], r["ptcr"]["seconds"], r["cycles"]["seconds"]))
        return r


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ptcr", default=os.path.join(ROOT, "build/bin/ptcr"))
    p.add_argument("--blender", default="blender")
    p.add_argument("--models", default=os.path.join(os.path.dirname(ROOT), "shared/models"))
    p.add_argument("--out", default=os.path.join(ROOT, "out/peer-cycles"))
    p.add_argument("--threads", type=int, default=os.cpu_count())
    p.add_argument("--quick", action="store_true")
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--ref-spp", type=int)
    p.add_argument("--bounces", type=int, default=16, help="Cycles' max bounces (PTCR gets one more scattering event)")
    p.add_argument("--repeat", type=int)
    p.add_argument("--scenes", help="comma-separated subset")
    p.add_argument("--fresh", action="store_true", help="re-render the cached references")
    p.add_argument("--docs", default=os.path.join(ROOT, "docs/performance.md"))
    p.add_argument("--no-docs", action="store_true")
    p.add_argument("--command", default="scripts/peer-cycles.sh")
    a = p.parse_args()
    a.ref_spp = a.ref_spp or (256 if a.quick else 1024)
    a.repeat = a.repeat or (1 if a.quick else 3)
    a.out = os.path.join(a.out, "quick" if a.quick else "full")
    t0 = time.time()
    load0 = os.getloadavg()
    b = Bench(a)
    log("%s; PTCR %s; %d threads; %d spp against %d-spp references" % (
        b.blender_version, a.ptcr, a.threads, a.spp, a.ref_spp))
    run([sys.executable, os.path.join(HERE, "scenes.py"), a.ptcr, a.models, b.out] + (["--quick"] if a.quick else []))
    with open(os.path.join(b.out, "scenes.json")) as f:
        manifest = json.load(f)
    scenes = manifest["scenes"]
    if a.scenes:
        want = a.scenes.split(",")
        scenes = [s for s in scenes if s["name"] in want]
    sky_map = b.bake_sky(manifest["sky"]) if any(s["world"]["kind"] == "sky" for s in scenes) else None
    results = [b.scene(sc, sky_map) for sc in scenes]

    images = os.path.join(os.path.dirname(os.path.abspath(a.docs)), "images/peer")
    png_dir = os.path.join(b.out, "png")
    os.makedirs(png_dir, exist_ok=True)
    job = {"scenes": [{"name": r["name"], "images": r["images"], "png": os.path.join(png_dir, r["name"] + ".png"),
                       "downsample": 1 if a.quick else 2} for r in results]}
    jf = os.path.join(b.out, "compare.json")
    with open(jf, "w") as f:
        json.dump(job, f)
    metrics_file = os.path.join(b.out, "metrics.json")
    run([a.blender, "-b", "--python-exit-code", "1", "-P", os.path.join(HERE, "compare.py"), "--", jf, metrics_file])
    with open(metrics_file) as f:
        metrics = json.load(f)
    meta = report.metadata(a, b, ROOT, load0, time.time() - t0)
    meta["default_sampler"], meta["alt_sampler"] = b.default_sampler, b.alt_sampler
    with open(os.path.join(b.out, "results.json"), "w") as f:
        json.dump({"meta": meta, "scenes": scenes, "results": results, "metrics": metrics}, f, indent=1)
    section = report.markdown(meta, scenes, results, metrics, a)
    with open(os.path.join(b.out, "peer-cycles.md"), "w") as f:
        f.write(section)
    print(section)
    if a.scenes and not a.no_docs:
        log("--scenes: a subset, so %s is left as it is (the section is in %s)" % (a.docs, b.out))
    elif not a.no_docs:
        os.makedirs(images, exist_ok=True)
        for r in results:
            shutil.copy(os.path.join(png_dir, r["name"] + ".png"), os.path.join(images, r["name"] + ".png"))
        report.insert(a.docs, section)
        log("wrote %s and %s/" % (a.docs, images))
    log("done in %.0f s" % (time.time() - t0))


if __name__ == "__main__":
    main()
