// Light leaks (docs/robustness.md): closed shells lit only from outside must render exactly
// black inside, at any distance from the origin, any scale, as meshes, as instances and as
// spheres, through rotated and non-uniformly scaled transforms, at any bounce count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include "engine/mesh_shapes.h"
#include "render_util.h"

using namespace ptcr;

namespace {

enum class Shell {
    BoxShape,      ///< ShapeKind::Box (flat world-space triangles)
    BoxMesh,       ///< a box mesh object
    SphereMesh,    ///< a closed, jittered sphere mesh
    Sphere,        ///< an analytic sphere
    FarMesh,       ///< a box mesh whose vertices sit far from its own origin (identity transform)
};

const char* shell_name(Shell s) {
    switch (s) {
        case Shell::BoxShape: return "box shape";
        case Shell::BoxMesh: return "box mesh";
        case Shell::SphereMesh: return "sphere mesh";
        case Shell::Sphere: return "analytic sphere";
        case Shell::FarMesh: return "mesh far from its origin";
    }
    return "?";
}

struct LeakCase {
    Shell shell;
    double offset;      ///< distance of the shell's centre from the origin (along (1, 1, 1))
    double scale;       ///< the shell's size
    bool nested;        ///< a second shell 1e-4 (relative) outside the first, glowing in the gap
    bool instanced;     ///< meshes as instances (flattening off) instead of flat geometry
};

// World from the shell's unit frame: rotated, non-uniformly scaled, moved.
Mat4d shell_frame(const LeakCase& c) {
    const Vec3d o(c.offset / 1.7320508075688772);
    return translation_matrix(o) * rotation_matrix(Vec3d(1, 2, 3), 37.0) *
           scale_matrix(c.scale * Vec3d(1.0, 0.7, 1.3));
}

// One shell of the unit size (times `grow`) in the frame of `c`.
void add_shell(SceneDesc& s, const LeakCase& c, double grow, MaterialId mat) {
    const Mat4d frame = shell_frame(c) * scale_matrix(Vec3d(grow));
    ObjectDesc o;
    o.material = mat;
    switch (c.shell) {
        case Shell::BoxShape:
            o.shape = ShapeKind::Box;
            o.transform = frame;
            break;
        case Shell::BoxMesh:
            o.shape = ShapeKind::Mesh;
            o.mesh = s.add_mesh(make_box_mesh());
            o.transform = frame;
            break;
        case Shell::SphereMesh: {
            o.shape = ShapeKind::Mesh;
            MeshDesc m = make_sphere_mesh(0.95f, 16, 32, 0.05f);  // within the unit sphere
            m.normals.clear();
            o.mesh = s.add_mesh(std::move(m));
            o.transform = frame;
            break;
        }
        case Shell::Sphere:
            o.shape = ShapeKind::Sphere;
            o.transform = frame;
            break;
        case Shell::FarMesh: {
            // The frame baked into the vertices (float), the object transform the identity.
            MeshDesc m = make_box_mesh();
            for (Vec3& p : m.positions) p = Vec3(transform_point(frame, Vec3d(p)));
            m.normals.clear();
            o.shape = ShapeKind::Mesh;
            o.mesh = s.add_mesh(std::move(m));
            break;
        }
    }
    s.add_object(o);
}

SceneDesc leak_scene(const LeakCase& c) {
    SceneDesc s;
    const MaterialId white = s.add_material(diffuse_material("white", Vec3(0.9f)));
    const MaterialId lamp = s.add_material(diffuse_material("lamp", Vec3(0.5f), Vec3(50.0f), true));
    const Mat4d frame = shell_frame(c);
    if (c.nested) {
        // The inner shell glows outwards only (its front faces face out): light can only reach
        // the camera inside it through a leak into the gap and back.
        const MaterialId glow_out = s.add_material(diffuse_material("glow out", Vec3(0.9f), Vec3(50.0f), false));
        add_shell(s, c, 1.0, glow_out);
        add_shell(s, c, 1.0001, white);
    } else {
        add_shell(s, c, 1.0, white);
    }
    // Emitters hugging the outside, and a bright environment.
    ObjectDesc quad;
    quad.shape = ShapeKind::Quad;
    quad.material = lamp;
    quad.transform = frame * translation_matrix(Vec3d(0, 1.0002, 0)) * scale_matrix(Vec3d(1.5));
    s.add_object(quad);
    ObjectDesc ball;
    ball.shape = ShapeKind::Sphere;
    ball.material = lamp;
    ball.transform = frame * translation_matrix(Vec3d(1.3, 0, 0)) * scale_matrix(Vec3d(0.29));
    s.add_object(ball);
    s.background.color = Vec3(10.0f);
    CameraDesc cam;
    cam.position = transform_point(frame, Vec3d(0.1, -0.2, 0.4));
    cam.target = transform_point(frame, Vec3d(0.3, 0.4, -1.0));
    cam.up = transform_vector(frame, Vec3d(0, 1, 0));
    cam.vfov_deg = 120;
    s.add_camera(cam);
    return s;
}

// Pixels that saw any light, of a render with `max_bounces` (-1: the renderer's default).
int leaked_pixels(const LeakCase& c, int max_bounces, double* sum) {
    const SceneDesc s = leak_scene(c);
    BakeOptions bake;
    if (c.instanced) bake.flatten_triangles = 0;
    RenderSettings rs;
    rs.width = 24;
    rs.height = 24;
    rs.spp = 16;
    if (max_bounces >= 0) rs.integrator.max_bounces = max_bounces;
    const FilmSnapshot img = test::render_film(test::bake_clean(s, bake), s.cameras.at(0), rs);
    int n = 0;
    *sum = 0.0;
    for (size_t i = 0; i < img.rgb.size(); i += 3) {
        const float m = std::max({img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]});
        if (m != 0.0f) ++n;
        *sum += double(img.rgb[i]) + double(img.rgb[i + 1]) + double(img.rgb[i + 2]);
    }
    return n;
}

}  // namespace

TEST_CASE("Light leaks: closed shells lit from outside are exactly black inside, at every offset and scale", "[render][leak]") {
    const double offsets[] = {0.0, 1e3, 1e4, 1e5, 1e6};
    const double scales[] = {1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6};
    const Shell shells[] = {Shell::BoxShape, Shell::BoxMesh, Shell::SphereMesh, Shell::Sphere, Shell::FarMesh};
    int failures = 0;
    for (Shell sh : shells)
        for (bool nested : {false, true})
            for (bool instanced : {false, true}) {
                if (instanced && (sh == Shell::BoxShape || sh == Shell::Sphere)) continue;  // never instances
                for (double off : offsets)
                    for (double sc : scales) {
                        // A mesh whose float vertices sit at `off` resolves only about 1e-7 of
                        // `off`: the 1e-4 gaps of this scene need sc >= 1e-2 off there
                        // (docs/robustness.md).
                        if (sh == Shell::FarMesh && sc < off * 1e-2) continue;
                        const LeakCase c{sh, off, sc, nested, instanced};
                        double sum = 0.0;
                        const int n = leaked_pixels(c, -1, &sum);
                        if (n != 0) {
                            ++failures;
                            std::printf("leak: %s%s%s, offset %g, scale %g: %d pixels lit, sum %g\n", shell_name(sh),
                                        nested ? " nested" : "", instanced ? " instanced" : "", off, sc, n, sum);
                        }
                    }
            }
    CHECK(failures == 0);
}

TEST_CASE("Light leaks: long paths in a closed box far from the origin stay black", "[render][leak]") {
    // The case: a box of half-size 1 at 1e4 and 1e5 from the origin, 64 bounces.
    for (double off : {1e4, 1e5}) {
        double sum = 0.0;
        INFO("offset " << off);
        CHECK(leaked_pixels(LeakCase{Shell::BoxShape, off, 1.0, false, false}, 64, &sum) == 0);
        CHECK(leaked_pixels(LeakCase{Shell::BoxMesh, off, 1.0, false, true}, 64, &sum) == 0);
    }
}
