// The BVH benchmark behind `ptcr bench [SCENE...]` (bench/bvh_bench.h): ray throughput of our
// wide SIMD BVH, its scalar path, the binary BVH, brute force and (when built with it) Intel
// Embree 3, all on the same ray sets, after checking that they agree on the hits.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>
#include <ctime>

#include "bench/bench_embree.h"
#include "bench/bvh_bench.h"
#include "renderer/integrator/camera.h"
#include "renderer/scene/render_scene.h"
#include "renderer/sampling/sampler.h"
#include "renderer/sampling/sampling.h"
#include "renderer/geometry/triangle.h"

namespace ptcr::bench {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct BenchRay {
    Ray ray;      // unit direction, skip_prim = kNoPrim: every backend sees the same query
    float t_max;
};
struct RaySets {
    std::vector<BenchRay> primary, diffuse, shadow;
};
struct HitRec {
    float t;
    uint32_t prim;  // kNoPrim: miss
};

// Primary rays from the camera (random film positions), diffuse = cosine bounces from their
// hits, shadow = from the hits towards random points on emissive triangles (or in the bounds).
RaySets make_rays(const RenderScene& scene, const Camera& cam, size_t n) {
    RaySets rs;
    IndependentSampler smp(7);
    std::vector<uint32_t> emitters;
    for (const Light& l : scene.lights())
        if (l.kind == LightKind::Triangle) emitters.push_back(l.prim);
    const Aabb b = scene.bounds();
    std::vector<SurfacePoint> hits;
    for (size_t i = 0; i < n; ++i) {
        smp.start(0, i);
        Ray r = cam.generate_ray(smp.get1d() * float(cam.width()), smp.get1d() * float(cam.height()), smp.get2d());
        rs.primary.push_back({{r.o, r.d}, kInfinity});
        if (auto si = scene.intersect(r)) hits.push_back(si->sp);
    }
    for (size_t i = 0; i < n && !hits.empty(); ++i) {
        smp.start(1, i);
        const SurfacePoint& sp = hits[i % hits.size()];
        Vec3 w = sample_cosine_hemisphere(smp.get2d());
        Vec3 d = glm::normalize(Frame::from_z(sp.ng).from_local(w));
        if (smp.get1d() < 0.5f) d = -d;  // either side (the hit may face away from the camera)
        rs.diffuse.push_back({{offset_ray_origin(sp, d), d}, kInfinity});
        Vec3 target;
        if (!emitters.empty()) {
            const TriangleVerts& t = scene.triangle(emitters[size_t(smp.get1d() * float(emitters.size())) % emitters.size()]);
            Vec2 u = smp.get2d();
            if (u.x + u.y > 1.0f) u = Vec2(1.0f) - u;
            target = t.p0 + u.x * (t.p1 - t.p0) + u.y * (t.p2 - t.p0);
        } else {
            Vec3 u(smp.get1d(), smp.get1d(), smp.get1d());
            target = b.lo + u * (b.hi - b.lo);
        }
        Vec3 o = offset_ray_origin(sp, target - sp.p);
        Vec3 dd = target - o;
        float len = glm::length(dd);
        if (!(len > 0.0f)) continue;
        rs.shadow.push_back({{o, dd / len}, len * 0.999f});  // stop short of the light itself
    }
    return rs;
}

struct Backend {
    std::string name;
    std::function<HitRec(const Ray&, float)> closest;
    std::function<bool(const Ray&, float)> any;
    double build_ms = 0.0;
    double build_cpu_ms = 0.0;  // CPU time of the build summed over its threads
    size_t max_prims = ~size_t(0);  // brute force: only on small scenes
};

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
// CPU time of all threads of the process (builds: robust on a loaded machine).
double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Rate {
    double wall = 0.0;  // Mrays/s of wall-clock time
    double cpu = 0.0;   // Mrays per CPU-second summed over the threads (robust on a loaded machine)
};

// Throughput over `rays` with `threads` threads (chunks handed out dynamically).
template <class Fn>
Rate run_rays(const std::vector<BenchRay>& rays, int threads, Fn&& fn) {
    std::atomic<size_t> next{0};
    std::atomic<uint64_t> sink{0};
    std::atomic<long long> cpu_ns{0};
    auto work = [&] {
        double c0 = thread_cpu_seconds();
        uint64_t local = 0;
        for (;;) {
            size_t b = next.fetch_add(1024);
            if (b >= rays.size()) break;
            size_t e = std::min(rays.size(), b + 1024);
            for (size_t i = b; i < e; ++i) local += fn(rays[i]);
        }
        sink += local;
        cpu_ns += static_cast<long long>((thread_cpu_seconds() - c0) * 1e9);
    };
    auto t0 = Clock::now();
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    double sec = seconds_since(t0);
    double cpu = double(cpu_ns.load()) * 1e-9;
    return {double(rays.size()) / sec * 1e-6, cpu > 0.0 ? double(rays.size()) / cpu * 1e-6 : 0.0};
}

struct Mismatch {
    size_t count = 0, checked = 0;
};
Mismatch compare(const std::vector<HitRec>& ref, const std::vector<HitRec>& got) {
    Mismatch m;
    for (size_t i = 0; i < std::min(ref.size(), got.size()); ++i) {
        ++m.checked;
        const HitRec &a = ref[i], &b = got[i];
        if (a.prim == kNoPrim && b.prim == kNoPrim) continue;
        bool same_t = a.prim != kNoPrim && b.prim != kNoPrim &&
                      std::fabs(a.t - b.t) <= 1e-4f * std::max(1.0f, std::fabs(a.t));
        if (a.prim == b.prim && same_t) continue;
        if (same_t) continue;  // a tie: another primitive at the same distance (shared edge)
        ++m.count;
    }
    return m;
}

// One flat BVH over the scene's world-space triangles, then spheres: what every backend traces
// (the renderer's own two-level structure is measured by whole renders, not here).
struct FlatScene {
    const RenderScene* scene = nullptr;
    std::vector<TriangleVerts> tris;
    Bvh bin;
    WideBvh wide;
};

HitRec scalar_prim(const FlatScene& f, uint32_t prim, const Ray& ray, float t_max) {
    const RenderScene& s = *f.scene;
    const auto ntri = static_cast<uint32_t>(f.tris.size());
    if (prim < ntri) {
        const TriangleVerts& t = f.tris[prim];
        auto h = intersect_triangle(ray, t_max, t.p0, t.p1, t.p2);
        return h ? HitRec{h->t, prim} : HitRec{kInfinity, kNoPrim};
    }
    auto h = intersect_sphere(s.sphere(prim - ntri), ray, t_max);
    return h ? HitRec{h->t, prim} : HitRec{kInfinity, kNoPrim};
}

float sphere_only(void* ctx, uint32_t prim, const Ray& ray, float t_max) {
    const auto& f = *static_cast<const FlatScene*>(ctx);
    return scalar_prim(f, prim, ray, t_max).t;
}

std::vector<Backend> make_backends(const FlatScene& s, const BenchOptions& opt, int threads, EmbreeScene* embree) {
    const WideBvh& w = s.wide;
    (void)threads;
    std::vector<Backend> out;
    if (embree && !opt.no_embree) {
        Backend b;
        b.name = "embree";
        b.build_ms = embree->build_ms();
        b.closest = [embree](const Ray& r, float tm) {
            uint32_t prim;
            float t = embree->intersect(r, tm, &prim);
            return t < tm ? HitRec{t, prim} : HitRec{kInfinity, kNoPrim};
        };
        b.any = [embree](const Ray& r, float tm) { return embree->occluded(r, tm); };
        out.push_back(std::move(b));
    }
    OtherPrimTest other{&sphere_only, const_cast<FlatScene*>(&s)};
    for (bool scalar : {false, true}) {
        Backend b;
        b.name = scalar ? "scalar" : "simd";
        b.closest = [&w, other, scalar](const Ray& r, float tm) {
            WideHit h;
            return w.intersect(r, tm, &h, other, scalar) ? HitRec{h.t, h.prim} : HitRec{kInfinity, kNoPrim};
        };
        b.any = [&w, other, scalar](const Ray& r, float tm) { return w.occluded(r, tm, other, scalar); };
        out.push_back(std::move(b));
    }
    {
        Backend b;
        b.name = "binary";
        b.closest = [&s](const Ray& r, float tm) {
            HitRec best{kInfinity, kNoPrim};
            s.bin.traverse(r, tm, [&](uint32_t p, float t_max) {
                HitRec h = scalar_prim(s, p, r, t_max);
                if (h.t < t_max) best = h;
                return h.t;
            });
            return best;
        };
        b.any = [&s](const Ray& r, float tm) {
            return s.bin.traverse_any(r, tm, [&](uint32_t p, float t_max) { return scalar_prim(s, p, r, t_max).t < t_max; });
        };
        out.push_back(std::move(b));
    }
    {
        Backend b;
        b.name = "brute";
        b.max_prims = 20000;
        const auto n = static_cast<uint32_t>(s.tris.size() + s.scene->sphere_count());
        b.closest = [&s, n](const Ray& r, float tm) {
            HitRec best{kInfinity, kNoPrim};
            for (uint32_t p = 0; p < n; ++p) {
                HitRec h = scalar_prim(s, p, r, tm);
                if (h.t < tm) { best = h; tm = h.t; }
            }
            return best;
        };
        b.any = [&s, n](const Ray& r, float tm) {
            for (uint32_t p = 0; p < n; ++p)
                if (scalar_prim(s, p, r, tm).t < tm) return true;
            return false;
        };
        out.push_back(std::move(b));
    }
    return out;
}

const Backend& find(const std::vector<Backend>& bes, const std::string& name) {
    for (const Backend& b : bes)
        if (b.name == name) return b;
    return bes.front();
}

// Build times of the binary SAH tree and of its collapse into the wide tree (both threaded).
struct BuildTimes {
    double bin_ms = 0, bin_cpu_ms = 0, wide_ms = 0, wide_cpu_ms = 0;
};
BuildTimes build_trees(const RenderScene& s, const BenchOptions& opt, int threads, FlatScene& flat) {
    flat.scene = &s;
    flat.tris = s.world_triangles();
    std::vector<Aabb> bounds;
    for (const TriangleVerts& t : flat.tris) {
        Aabb a;
        a.grow(t.p0); a.grow(t.p1); a.grow(t.p2);
        bounds.push_back(a);
    }
    for (size_t i = 0; i < s.sphere_count(); ++i) bounds.push_back(s.sphere(i).bounds());
    BvhBuildOptions bo;
    bo.threads = threads;
    if (opt.sah_bins > 0) bo.bins = opt.sah_bins;
    if (opt.sah_traversal_cost > 0.0) bo.traversal_cost = float(opt.sah_traversal_cost);
    if (opt.max_leaf > 0) bo.max_leaf_size = opt.max_leaf;
    if (opt.leaf_block > 0) bo.leaf_block = opt.leaf_block;
    bo.spatial_split_alpha = static_cast<float>(opt.spatial_split_alpha);
    bo.tri_verts = flat.tris.empty() ? nullptr : &flat.tris[0].p0;
    bo.ntri = static_cast<uint32_t>(flat.tris.size());
    BuildTimes bt;
    auto t0 = Clock::now();
    double c0 = process_cpu_seconds();
    flat.bin.build(bounds, bo);
    bt.bin_ms = seconds_since(t0) * 1e3;
    bt.bin_cpu_ms = (process_cpu_seconds() - c0) * 1e3;
    t0 = Clock::now();
    c0 = process_cpu_seconds();
    const WideWidth width = opt.wide_width == 4 ? WideWidth::Four : opt.wide_width == 8 ? WideWidth::Eight : WideWidth::Auto;
    flat.wide.build(flat.bin, flat.tris.empty() ? nullptr : &flat.tris[0].p0, static_cast<uint32_t>(flat.tris.size()),
                    width, threads);
    bt.wide_ms = bt.bin_ms + seconds_since(t0) * 1e3;
    bt.wide_cpu_ms = bt.bin_cpu_ms + (process_cpu_seconds() - c0) * 1e3;
    return bt;
}

struct RayKind {
    const char* name;
    const std::vector<BenchRay>* rays;
    bool shadow;
};

// Hits of `be` on (a prefix of) `rays` compared with a reference backend: brute force where
// it runs, else the binary BVH (the simd and scalar paths are also checked against each other
// bit for bit in the tests).
Mismatch check_hits(const std::vector<Backend>& backends, const Backend& be, const std::vector<BenchRay>& rays,
                    const RayKind& kind, size_t prims, bool no_check) {
    const Backend& ref = prims <= 20000 && be.name != "brute" ? find(backends, "brute")
                         : be.name == "binary"                ? find(backends, "simd")
                                                              : find(backends, "binary");
    Mismatch mm;
    const size_t ncheck = no_check ? 0
                          : ref.name == "brute" || be.name == "brute"
                              ? std::min(rays.size(), size_t(2e7 / double(prims)) + 100) : rays.size();
    const std::vector<BenchRay> check(rays.begin(), rays.begin() + std::ptrdiff_t(ncheck));
    if (kind.shadow) {
        for (const BenchRay& r : check) {
            ++mm.checked;
            if (be.any(r.ray, r.t_max) != ref.any(r.ray, r.t_max)) ++mm.count;
        }
        return mm;
    }
    std::vector<HitRec> a, g;
    for (const BenchRay& r : check) {
        a.push_back(ref.closest(r.ray, r.t_max));
        g.push_back(be.closest(r.ray, r.t_max));
    }
    return compare(a, g);
}

// What one scene's rows of the table and JSON records need to know besides the timings.
struct SceneFacts {
    const std::string& name;
    const RenderScene& s;
    const FlatScene& flat;
    size_t prims;
    WideBvhStats ws;
    size_t bin_bytes;
    const EmbreeScene* embree;
    double work[3];
};

// Times `be` on one ray set with 1 and `threads` threads (best of opt.repeat runs); appends the
// JSON records and returns both rates.
std::array<Rate, 2> time_backend(const SceneFacts& f, const Backend& be, const RayKind& kind, int k,
                                 const std::vector<BenchRay>& rays, const Mismatch& mm, const BenchOptions& opt,
                                 int threads, nlohmann::json& records) {
    std::array<Rate, 2> rate;
    const int tcounts[2] = {1, threads};
    for (int ti = 0; ti < 2; ++ti) {
        for (int rep = 0; rep < opt.repeat; ++rep) {  // the best run: load only ever slows one down
            Rate got = kind.shadow
                ? run_rays(rays, tcounts[ti], [&](const BenchRay& r) { return be.any(r.ray, r.t_max) ? 1 : 0; })
                : run_rays(rays, tcounts[ti], [&](const BenchRay& r) { return be.closest(r.ray, r.t_max).prim != kNoPrim ? 1 : 0; });
            rate[ti].wall = std::max(rate[ti].wall, got.wall);
            rate[ti].cpu = std::max(rate[ti].cpu, got.cpu);
        }
        const bool wide = be.name == "simd" || be.name == "scalar";
        records.push_back({{"scene", f.name}, {"triangles", f.s.triangle_count()}, {"spheres", f.s.sphere_count()},
                           {"backend", be.name}, {"rays", kind.name}, {"threads", tcounts[ti]},
                           {"mrays_per_s", rate[ti].wall}, {"mrays_per_cpu_s", rate[ti].cpu},
                           {"build_ms", be.build_ms}, {"build_cpu_ms", be.build_cpu_ms},
                           {"ray_count", rays.size()}, {"wide_width", f.ws.width},
                           {"work_per_ray", wide ? f.work[k] : 0.0},
                           {"hits_differ", mm.count}, {"hits_checked", mm.checked},
                           {"nodes", be.name == "embree" ? 0 : be.name == "binary" || be.name == "brute" ? f.flat.bin.nodes().size() : f.ws.nodes},
                           {"sah_cost", wide ? f.ws.sah_cost : 0.0},
                           {"bytes_per_prim", be.name == "embree" ? double(f.embree->bytes()) / double(f.prims)
                                              : be.name == "brute" ? 0.0
                                              : be.name == "binary" ? double(f.bin_bytes) / double(f.prims)
                                                                    : double(f.ws.bytes) / double(f.prims)}});
    }
    return rate;
}

void bench_scene(const std::string& name, const SceneDesc& desc, const BenchOptions& opt, int threads,
                 const CameraChooser& choose_camera, nlohmann::json& records) {
    Diagnostics diag;
    auto t_bake = Clock::now();
    auto scene = RenderScene::bake(desc, {}, diag);
    double bake_s = seconds_since(t_bake);
    const RenderScene& s = *scene;
    const size_t prims = s.triangle_count() + s.sphere_count();
    if (prims == 0) { std::printf("%s: no geometry\n", name.c_str()); return; }

    FlatScene flat;
    const BuildTimes bt = build_trees(s, opt, threads, flat);
    std::unique_ptr<EmbreeScene> embree;
    double embree_cpu_ms = 0.0;
    if (!opt.no_embree) {
        double c0 = process_cpu_seconds();
        embree = EmbreeScene::create(s, threads);
        embree_cpu_ms = (process_cpu_seconds() - c0) * 1e3;
    }

    const Aabb b = s.bounds();
    std::string cam_error;
    auto cd = choose_camera(desc, Vec3d(b.lo), Vec3d(b.hi), &cam_error);
    if (!cd) { std::printf("%s: %s\n", name.c_str(), cam_error.c_str()); return; }
    Camera cam(*cd, 960, 720);
    RaySets rs = make_rays(s, cam, static_cast<size_t>(opt.rays));
    auto backends = make_backends(flat, opt, threads, embree.get());
    for (Backend& be : backends) {
        if (be.name == "simd" || be.name == "scalar") { be.build_ms = bt.wide_ms; be.build_cpu_ms = bt.wide_cpu_ms; }
        if (be.name == "binary") { be.build_ms = bt.bin_ms; be.build_cpu_ms = bt.bin_cpu_ms; }
        if (be.name == "embree") be.build_cpu_ms = embree_cpu_ms;
    }

    const WideBvh& wide = flat.wide;
    SceneFacts f{name, s, flat, prims, wide.stats(), flat.bin.nodes().size() * sizeof(BvhNode) + flat.bin.prim_order().size() * 4,
                 embree.get(), {0.0, 0.0, 0.0}};
    const WideBvhStats& ws = f.ws;
    std::printf("\n%s: %zu triangles, %zu spheres (bake %.0f ms)\n", name.c_str(), s.triangle_count(),
                s.sphere_count(), bake_s * 1e3);
    std::printf("  wide BVH (%d-wide, %s): build %.1f ms, %.1f CPU-ms (binary %.1f / %.1f CPU-ms + collapse), %zu nodes, "
                "%zu packets (%.0f%% lanes used), SAH %.2f, %.1f bytes/prim\n", ws.width, wide.isa(), bt.wide_ms,
                bt.wide_cpu_ms, bt.bin_ms, bt.bin_cpu_ms, ws.nodes, ws.packets,
                100.0 * double(ws.lanes_used) / double(std::max<size_t>(1, 4 * ws.packets)), ws.sah_cost,
                double(ws.bytes) / double(prims));
    std::printf("  binary BVH: %zu nodes, %.1f bytes/prim\n", flat.bin.nodes().size(), double(f.bin_bytes) / double(prims));
    if (embree) std::printf("  embree: build %.1f ms, %.1f CPU-ms, %.1f bytes/prim\n", embree->build_ms(), embree_cpu_ms,
                            double(embree->bytes()) / double(prims));

    const RayKind kinds[] = {{"primary", &rs.primary, false}, {"diffuse", &rs.diffuse, false}, {"shadow", &rs.shadow, true}};
    // Work per ray of the wide BVH (deterministic, unlike the timings): nodes visited plus
    // primitives tested by a closest-hit query.
    {
        OtherPrimTest other{&sphere_only, const_cast<FlatScene*>(&flat)};
        for (int k = 0; k < 2; ++k) {
            const std::vector<BenchRay>& rays = *kinds[k].rays;
            double sum = 0.0;
            for (const BenchRay& r : rays) sum += wide.traversal_cost(r.ray, r.t_max, other);
            f.work[k] = rays.empty() ? 0.0 : sum / double(rays.size());
        }
        std::printf("  wide BVH work per ray (nodes visited + primitives tested): primary %.1f, diffuse %.1f\n", f.work[0],
                    f.work[1]);
    }
    std::printf("  Mrays/s per wall-clock second and per CPU-second (the latter is robust on a loaded machine), best of %d runs\n", opt.repeat);
    std::printf("  %-8s %-8s %10s %10s %10s %10s %9s  %s\n", "backend", "rays", "1T wall", "1T cpu", "NT wall", "NT cpu",
                "vs embree", "hits differ");
    std::vector<double> embree_1t(3, 0.0);  // embree runs first, so the others compare with it
    auto wanted = [](const std::vector<std::string>& list, const std::string& n) {
        return list.empty() || std::find(list.begin(), list.end(), n) != list.end();
    };
    for (const Backend& be : backends) {
        if (prims > be.max_prims || !wanted(opt.backends, be.name)) continue;
        for (int k = 0; k < 3; ++k) {
            const RayKind& kind = kinds[k];
            if (!wanted(opt.kinds, kind.name)) continue;
            std::vector<BenchRay> rays = *kind.rays;
            if (be.name == "brute") rays.resize(std::min(rays.size(), size_t(2e7 / double(prims)) + 100));
            const Mismatch mm = check_hits(backends, be, rays, kind, prims, opt.no_check);
            const std::array<Rate, 2> rate = time_backend(f, be, kind, k, rays, mm, opt, threads, records);
            if (be.name == "embree") embree_1t[size_t(k)] = rate[0].cpu;
            char vs[32] = "";
            if (embree_1t[size_t(k)] > 0.0) std::snprintf(vs, sizeof vs, "%.2fx", rate[0].cpu / embree_1t[size_t(k)]);
            std::printf("  %-8s %-8s %10.2f %10.2f %10.2f %10.2f %9s  %zu/%zu\n", be.name.c_str(), kind.name, rate[0].wall,
                        rate[0].cpu, rate[1].wall, rate[1].cpu, vs, mm.count, mm.checked);
        }
    }
}

// PTCR 2.0's BVH-against-brute-force experiment (docs/history.md#measurements): a square of
// 16..16384 triangles.
void sweep(const BenchOptions& opt, nlohmann::json& records) {
    std::printf("\nBVH vs brute force (square of k triangles, rays from above, one thread, Mrays per CPU-second)\n");
    std::printf("  %8s %12s %12s %12s %9s\n", "tris", "simd", "binary", "brute", "simd/brute");
    for (int k = 4; k <= 128; k *= 2) {
        SceneDesc sd;
        MeshDesc m;
        const int cols = k, rows = k / 2;  // k * k/2 cells, two triangles each: k^2 triangles
        for (int y = 0; y <= rows; ++y)
            for (int x = 0; x <= cols; ++x)
                m.positions.emplace_back(float(x) / float(cols) * 2.0f - 1.0f, float(y) / float(rows) * 2.0f - 1.0f, 0.0f);
        for (int y = 0; y < rows; ++y)
            for (int x = 0; x < cols; ++x) {
                uint32_t i0 = uint32_t(y * (cols + 1) + x), i1 = i0 + 1, i2 = i0 + uint32_t(cols + 1), i3 = i2 + 1;
                m.indices.insert(m.indices.end(), {i0, i1, i3, i0, i3, i2});
            }
        ObjectDesc o;
        o.mesh = sd.add_mesh(std::move(m));
        sd.add_object(o);
        Diagnostics d;
        auto s = RenderScene::bake(sd, {}, d);
        std::vector<BenchRay> rays;
        IndependentSampler smp(3);
        for (int i = 0; i < opt.rays; ++i) {
            smp.start(0, uint64_t(i));
            Vec3 org(4.0f * smp.get1d() - 2.0f, 4.0f * smp.get1d() - 2.0f, 3.0f);
            Vec3 tgt(2.0f * smp.get1d() - 1.0f, 2.0f * smp.get1d() - 1.0f, 0.0f);
            rays.push_back({{org, glm::normalize(tgt - org)}, kInfinity});
        }
        FlatScene flat;
        flat.scene = s.get();
        flat.tris = s->world_triangles();
        {
            std::vector<Aabb> boxes;
            for (const TriangleVerts& t : flat.tris) {
                Aabb a;
                a.grow(t.p0); a.grow(t.p1); a.grow(t.p2);
                boxes.push_back(a);
            }
            flat.bin.build(boxes);
            flat.wide.build(flat.bin, flat.tris.empty() ? nullptr : &flat.tris[0].p0, static_cast<uint32_t>(flat.tris.size()));
        }
        auto bes = make_backends(flat, opt, 1, nullptr);
        const size_t tris = s->triangle_count();
        double rate[3];
        const char* const pick[3] = {"simd", "binary", "brute"};
        for (int j = 0; j < 3; ++j) {
            const Backend& be = find(bes, pick[j]);
            std::vector<BenchRay> rr = rays;
            if (be.name == "brute") rr.resize(std::min(rr.size(), size_t(2e7 / double(tris)) + 100));
            Rate rt = run_rays(rr, 1, [&](const BenchRay& r) { return be.closest(r.ray, r.t_max).prim != kNoPrim ? 1 : 0; });
            rate[j] = rt.cpu;
            records.push_back({{"scene", "sweep"}, {"triangles", tris}, {"backend", be.name}, {"rays", "primary"},
                               {"threads", 1}, {"mrays_per_s", rt.wall}, {"mrays_per_cpu_s", rt.cpu}, {"build_ms", 0.0}});
        }
        std::printf("  %8zu %12.2f %12.2f %12.3f %8.1fx\n", tris, rate[0], rate[1], rate[2], rate[0] / rate[2]);
    }
}

}  // namespace

int run_bench(const BenchOptions& opt, const std::vector<NamedScene>& scenes, const CameraChooser& choose_camera) {
    int threads = opt.threads > 0 ? opt.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    nlohmann::json records = nlohmann::json::array();
    std::printf("ptcr bench: %d rays per set, 1 and %d threads, embree %s, wide BVH %s\n", opt.rays, threads,
                EmbreeScene::available() && !opt.no_embree ? "on" : "off",
                !WideBvh::has_simd() ? "scalar only" : WideBvh::cpu_has_avx2() ? "8-wide AVX2 (CPU has AVX2)" : "4-wide SSE2");
    if (!opt.sweep_only)
        for (const NamedScene& sc : scenes) bench_scene(sc.name, sc.desc, opt, threads, choose_camera, records);
    if (opt.sweep || opt.sweep_only) sweep(opt, records);
    if (!opt.json.empty()) {
        std::ofstream f(opt.json);
        f << records.dump(1) << "\n";
        if (!f) {
            std::fprintf(stderr, "error: cannot write %s\n", opt.json.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace ptcr::bench
