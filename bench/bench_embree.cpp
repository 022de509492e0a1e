#include "bench/bench_embree.h"

#ifdef PTCR_HAVE_EMBREE
#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <string>

namespace ptcr::bench {

namespace {

struct SphereGeom {
    const RenderScene* scene;
    uint32_t ntri;
};

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* g = static_cast<const SphereGeom*>(args->geometryUserPtr);
    Aabb b = g->scene->sphere(args->primID).bounds();
    args->bounds_o->lower_x = b.lo.x; args->bounds_o->lower_y = b.lo.y; args->bounds_o->lower_z = b.lo.z;
    args->bounds_o->upper_x = b.hi.x; args->bounds_o->upper_y = b.hi.y; args->bounds_o->upper_z = b.hi.z;
}

Ray to_ray(const RTCRay& r) {
    return {Vec3(r.org_x, r.org_y, r.org_z), Vec3(r.dir_x, r.dir_y, r.dir_z)};
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
    if (args->N != 1 || args->valid[0] != -1) return;
    const auto* g = static_cast<const SphereGeom*>(args->geometryUserPtr);
    auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
    auto h = intersect_sphere(g->scene->sphere(args->primID), to_ray(rh->ray), rh->ray.tfar);
    if (!h || !(h->t < rh->ray.tfar)) return;
    rh->ray.tfar = h->t;
    rh->hit.geomID = args->geomID;
    rh->hit.primID = args->primID;
    rh->hit.u = rh->hit.v = 0.0f;
    rh->hit.Ng_x = rh->hit.Ng_y = 0.0f; rh->hit.Ng_z = 1.0f;
    rh->hit.instID[0] = args->context->instID[0];
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
    if (args->N != 1 || args->valid[0] != -1) return;
    const auto* g = static_cast<const SphereGeom*>(args->geometryUserPtr);
    auto* r = reinterpret_cast<RTCRay*>(args->ray);
    auto h = intersect_sphere(g->scene->sphere(args->primID), to_ray(*r), r->tfar);
    if (h && h->t < r->tfar) r->tfar = -kInfinity;
}

std::atomic<long long> g_embree_bytes{0};  // Embree's memory monitor has no user pointer per scene
bool monitor(void*, ssize_t bytes, bool) {
    g_embree_bytes += bytes;
    return true;
}

class EmbreeImpl final : public EmbreeScene {
public:
    EmbreeImpl(const RenderScene& s, int threads) : sphere_geom_{&s, uint32_t(s.triangle_count())} {
        std::string cfg = "threads=" + std::to_string(threads);
        device_ = rtcNewDevice(cfg.c_str());
        rtcSetDeviceMemoryMonitorFunction(device_, monitor, nullptr);
        long long before = g_embree_bytes;
        const std::vector<TriangleVerts> tris = s.world_triangles();  // before timing the build
        auto t0 = std::chrono::steady_clock::now();
        scene_ = rtcNewScene(device_);
        const size_t nt = s.triangle_count();
        if (nt > 0) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  3 * sizeof(float), 3 * nt));
            auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(unsigned), nt));
            for (size_t i = 0; i < nt; ++i) {
                const TriangleVerts& t = tris[i];
                const Vec3* p = &t.p0;
                for (int k = 0; k < 3; ++k) {
                    v[9 * i + 3 * size_t(k) + 0] = p[k].x;
                    v[9 * i + 3 * size_t(k) + 1] = p[k].y;
                    v[9 * i + 3 * size_t(k) + 2] = p[k].z;
                    idx[3 * i + size_t(k)] = unsigned(3 * i + size_t(k));
                }
            }
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene_, g, 0);
            rtcReleaseGeometry(g);
        }
        if (s.sphere_count() > 0) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
            rtcSetGeometryUserPrimitiveCount(g, unsigned(s.sphere_count()));
            rtcSetGeometryUserData(g, &sphere_geom_);
            rtcSetGeometryBoundsFunction(g, sphere_bounds, &sphere_geom_);
            rtcSetGeometryIntersectFunction(g, sphere_intersect);
            rtcSetGeometryOccludedFunction(g, sphere_occluded);
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene_, g, 1);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(scene_);
        build_ms_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3;
        bytes_ = size_t(std::max(0LL, g_embree_bytes - before));
    }
    ~EmbreeImpl() override {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    float intersect(const Ray& ray, float t_max, uint32_t* prim) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        fill(rh.ray, ray, t_max);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return kInfinity;
        *prim = rh.hit.geomID == 0 ? rh.hit.primID : sphere_geom_.ntri + rh.hit.primID;
        return rh.ray.tfar;
    }
    bool occluded(const Ray& ray, float t_max) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r;
        fill(r, ray, t_max);
        rtcOccluded1(scene_, &ctx, &r);
        return r.tfar < 0.0f;
    }
    double build_ms() const override { return build_ms_; }
    size_t bytes() const override { return bytes_; }

private:
    static void fill(RTCRay& r, const Ray& ray, float t_max) {
        r.org_x = ray.o.x; r.org_y = ray.o.y; r.org_z = ray.o.z;
        r.dir_x = ray.d.x; r.dir_y = ray.d.y; r.dir_z = ray.d.z;
        r.tnear = 0.0f;
        r.tfar = t_max;
        r.time = 0.0f;
        r.mask = ~0u;
        r.id = 0;
        r.flags = 0;
    }
    SphereGeom sphere_geom_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    double build_ms_ = 0.0;
    size_t bytes_ = 0;
};

}  // namespace

bool EmbreeScene::available() { return true; }
std::unique_ptr<EmbreeScene> EmbreeScene::create(const RenderScene& scene, int threads) {
    return std::make_unique<EmbreeImpl>(scene, threads);
}

}  // namespace ptcr::bench

#else

namespace ptcr::bench {
bool EmbreeScene::available() { return false; }
std::unique_ptr<EmbreeScene> EmbreeScene::create(const RenderScene&, int) { return nullptr; }
}  // namespace ptcr::bench

#endif
