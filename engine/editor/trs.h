#pragma once
// Translation / rotation / scale decomposition of object transforms for the inspector: the
// inverse of compose_trs (engine/math.h: T * Rz * Ry * Rx * S, XYZ Euler angles in degrees).
#include "engine/math.h"

namespace ptcr {

struct Trs {
    Vec3d translation{0.0};
    Vec3d rotation_deg{0.0};  ///< XYZ Euler angles, each in (-180, 180]; y in [-90, 90]
    Vec3d scale{1.0};
};

/// Decomposes an affine transform. A mirroring (negative determinant) becomes a negative x
/// scale. Returns false when `m` is not exactly a TRS (shear, projective part, zero scale): the
/// result is then the nearest TRS in a simple sense (column lengths, orthonormalised rotation).
bool decompose_trs(const Mat4d& m, Trs* out);
inline Mat4d compose_trs(const Trs& t) { return compose_trs(t.translation, t.rotation_deg, t.scale); }

}  // namespace ptcr
