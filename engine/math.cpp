#include "engine/math.h"

#include <glm/gtc/matrix_transform.hpp>

namespace ptcr {

Mat4d translation_matrix(const Vec3d& t) { return glm::translate(Mat4d(1.0), t); }

Mat4d scale_matrix(const Vec3d& s) { return glm::scale(Mat4d(1.0), s); }

Mat4d rotation_matrix(const Vec3d& axis, double degrees) {
    return glm::rotate(Mat4d(1.0), glm::radians(degrees), glm::normalize(axis));
}

Mat4d compose_trs(const Vec3d& translation, const Vec3d& rotation_deg, const Vec3d& scale) {
    Mat4d r = rotation_matrix({0, 0, 1}, rotation_deg.z) * rotation_matrix({0, 1, 0}, rotation_deg.y) *
              rotation_matrix({1, 0, 0}, rotation_deg.x);
    return translation_matrix(translation) * r * scale_matrix(scale);
}

}  // namespace ptcr
