#include "engine/scene_desc.h"

#include <cmath>

namespace ptcr {

MeshId SceneDesc::add_mesh(MeshDesc m) {
    meshes.push_back(std::move(m));
    return static_cast<MeshId>(meshes.size() - 1);
}
MaterialId SceneDesc::add_material(MaterialDesc m) {
    materials.push_back(std::move(m));
    return static_cast<MaterialId>(materials.size() - 1);
}
int SceneDesc::add_object(ObjectDesc o) {
    objects.push_back(std::move(o));
    return static_cast<int>(objects.size() - 1);
}
CameraId SceneDesc::add_camera(CameraDesc c) {
    cameras.push_back(std::move(c));
    return static_cast<CameraId>(cameras.size() - 1);
}

ImageId SceneDesc::add_image(Image i) {
    images.push_back(std::move(i));
    return static_cast<ImageId>(images.size() - 1);
}
TextureId SceneDesc::add_texture(TextureDesc t) {
    textures.push_back(std::move(t));
    return static_cast<TextureId>(textures.size() - 1);
}

MaterialDesc diffuse_material(std::string name, Vec3 base_color, Vec3 emission, bool two_sided) {
    MaterialDesc m;
    m.name = std::move(name);
    m.base_color = base_color;
    m.emission = emission;
    m.two_sided_emission = two_sided;
    return m;
}

double focal_length_for_vfov(double vfov_deg) {
    constexpr double kSensorHeight = 0.024;
    return 0.5 * kSensorHeight / std::tan(0.5 * vfov_deg * 3.14159265358979323846 / 180.0);
}

double effective_aperture_radius(const CameraDesc& c) {
    if (c.fstop > 0.0) return focal_length_for_vfov(c.vfov_deg) / (2.0 * c.fstop);
    return c.aperture_radius > 0.0 ? c.aperture_radius : 0.0;
}

Vec3 sun_direction(const SunDesc& sun) {
    const double el = glm::radians(static_cast<double>(sun.elevation_deg));
    const double az = glm::radians(static_cast<double>(sun.azimuth_deg));
    return Vec3(static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)),
                static_cast<float>(std::cos(el) * std::cos(az)));
}

}  // namespace ptcr
