// Evaluating a material at a hit: normal maps of the base and of the clear coat
// (KHR_materials_clearcoat: the coat has its own normal map and ignores the base's).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "engine/image.h"
#include "renderer/scene/render_scene.h"

using namespace ptcr;

namespace {

// A 1x1 normal map holding tangent-space normal n.
Image normal_image(const Vec3& n) {
    Image img;
    img.name = "normal.png";
    img.width = img.height = 1;
    img.channels = 3;
    for (int c = 0; c < 3; ++c) img.u8.push_back(static_cast<uint8_t>(std::lround((n[c] * 0.5f + 0.5f) * 255.0f)));
    return img;
}

// The material point where a ray from above meets a quad (normal +Y) with material `m`, whose
// normal maps (if any) hold the tilted normal.
MaterialPoint shade(MaterialDesc m, bool base_map, bool coat_map, SurfaceInteraction* si_out) {
    SceneDesc s;
    const Vec3 tilt = glm::normalize(Vec3(0.5f, 0.0f, 0.866f));
    s.add_image(normal_image(tilt));
    TextureDesc t;
    t.name = "n";
    t.image = 0;
    t.filter = FilterMode::Nearest;
    s.add_texture(t);
    if (base_map) m.normal_texture.texture = 0;
    if (coat_map) m.clearcoat_normal_texture.texture = 0;
    const MaterialId mid = s.add_material(m);
    ObjectDesc q;
    q.shape = ShapeKind::Quad;
    q.material = mid;
    s.add_object(q);
    Diagnostics d;
    auto scene = RenderScene::bake(s, {}, d);
    REQUIRE_FALSE(d.has_errors());
    auto si = scene->intersect(Ray{Vec3(0.1f, 1.0f, 0.2f), Vec3(0.0f, -1.0f, 0.0f)});
    REQUIRE(si);
    *si_out = *si;
    return scene->eval_material(*si);
}

}  // namespace

TEST_CASE("The clear coat has its own normal map, and without one ignores the base's", "[material][coat]") {
    MaterialDesc m;
    m.name = "coated";
    m.base_color = Vec3(0.8f);
    m.clearcoat = 1.0f;
    SurfaceInteraction si;
    const float tilted = 0.866f;  // cos of the map's tilt
    {  // only the coat is mapped: the base keeps the mesh normal, the coat tilts
        MaterialPoint mp = shade(m, false, true, &si);
        CHECK(glm::dot(mp.ns, si.ns) == Approx(1.0f).margin(1e-5));
        REQUIRE(mp.coat_ns != Vec3(0.0f));
        CHECK(glm::dot(mp.coat_ns, si.ns) == Approx(tilted).margin(0.01));
    }
    {  // only the base is mapped: the coat stays on the mesh normal
        MaterialPoint mp = shade(m, true, false, &si);
        CHECK(glm::dot(mp.ns, si.ns) == Approx(tilted).margin(0.01));
        CHECK(glm::dot(mp.coat_ns, si.ns) == Approx(1.0f).margin(1e-5));
    }
    {  // neither: one normal for both
        MaterialPoint mp = shade(m, false, false, &si);
        CHECK(mp.coat_ns == Vec3(0.0f));
    }
    {  // no clear coat: its map is ignored
        MaterialDesc plain = m;
        plain.clearcoat = 0.0f;
        MaterialPoint mp = shade(plain, false, true, &si);
        CHECK(mp.coat_ns == Vec3(0.0f));
    }
}
