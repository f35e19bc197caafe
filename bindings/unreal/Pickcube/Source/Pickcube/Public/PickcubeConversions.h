// PickcubeConversions.h: explicit conversions between Unreal's conventions and the world the
// pickcube scene is kept in. Pure C++17 with no Unreal types (so it is tested with plain g++
// in bindings/unreal/tests); the Unreal module uses it through the FVector / FQuat adapters
// at the bottom (templated on any type with X, Y, Z (, W) members).
//
// Unreal: centimetres, X forward, Y right, Z up, left-handed. FVector is double in UE5
// (FVector3d); render-data positions are FVector3f (float).
//
// pickcube itself has no convention: it is exact math in double, in whatever units and axes
// the caller uses. A Convention says how the scene's world relates to Unreal's:
//
//   world = units_per_cm * A * unreal          (A: a signed axis permutation, rows = world axes)
//   unreal = A^T * world / units_per_cm
//
// Presets (exactly):
//   unreal()                    A = I, 1 unit = 1 cm. No conversion at all: the default, and
//                               the cheapest (FVector passes straight through).
//   left_handed_y_up_metres()   Unity's world: x = Y, y = Z, z = X, metres.
//   right_handed_y_up_metres()  glTF / OpenGL: x = Y, y = Z, z = -X, metres (flips handedness).
//   right_handed_z_up_metres()  Blender / most CAD: x = X, y = -Y, z = Z, metres (flips).
//
// What converts how:
//   points        scale and axes (point_to_world / point_from_world)
//   directions    axes only (a ray direction may have any length)
//   distances     scale only (pick distance, tolerance, hit distance)
//   normals       axes only, unit length preserved
//   rotations     R_world = A R A^T (proper rotation even when A mirrors)
//   FTransform    world matrix = C * [R * S | T] with C = units_per_cm * A, column-major
//
// Handedness: when A mirrors (det A = -1), the world is right-handed and Unreal's is not.
// Meshes are uploaded in their Unreal-local coordinates, unconverted, and the conversion is
// part of each object's transform (transform_to_world). pickcube orients a face normal by the
// triangle's winding in mesh coordinates and maps it to the world with the inverse transpose
// of the object's transform, so a mirroring transform keeps the normal on the same side of
// the surface: normal_from_world(hit normal) is the Unreal-space normal cross(b - a, c - a)
// of the triangle as uploaded, with no change of winding. The tests check this end to end
// against the library for every preset.
#ifndef PICKCUBE_CONVERSIONS_H
#define PICKCUBE_CONVERSIONS_H

#include <cmath>
#include <cstddef>

namespace pickcube_ue {

struct Vec3 {
    double x, y, z;
};

struct Quat {  // x i + y j + z k + w, as FQuat and PickcubeQuatd
    double x, y, z, w;
};

inline Vec3 cross(const Vec3 &a, const Vec3 &b) {
    return Vec3{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

inline double dot(const Vec3 &a, const Vec3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Rotation matrix (row-major 3x3) of a quaternion (normalized first), standard formula as
/// FQuat::RotateVector.
inline void quat_to_matrix(Quat q, double r[3][3]) {
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (n > 0) {
        q.x /= n;
        q.y /= n;
        q.z /= n;
        q.w /= n;
    } else {
        q = Quat{0, 0, 0, 1};
    }
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    r[0][0] = 1 - 2 * (y * y + z * z);
    r[0][1] = 2 * (x * y - z * w);
    r[0][2] = 2 * (x * z + y * w);
    r[1][0] = 2 * (x * y + z * w);
    r[1][1] = 1 - 2 * (x * x + z * z);
    r[1][2] = 2 * (y * z - x * w);
    r[2][0] = 2 * (x * z - y * w);
    r[2][1] = 2 * (y * z + x * w);
    r[2][2] = 1 - 2 * (x * x + y * y);
}

/// Quaternion of a proper rotation matrix (Shepperd's method), w >= 0.
inline Quat matrix_to_quat(const double r[3][3]) {
    Quat q;
    const double trace = r[0][0] + r[1][1] + r[2][2];
    if (trace > 0) {
        const double s = 2 * std::sqrt(1 + trace);
        q = Quat{(r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, s / 4};
    } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
        const double s = 2 * std::sqrt(1 + r[0][0] - r[1][1] - r[2][2]);
        q = Quat{s / 4, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s, (r[2][1] - r[1][2]) / s};
    } else if (r[1][1] > r[2][2]) {
        const double s = 2 * std::sqrt(1 + r[1][1] - r[0][0] - r[2][2]);
        q = Quat{(r[0][1] + r[1][0]) / s, s / 4, (r[1][2] + r[2][1]) / s, (r[0][2] - r[2][0]) / s};
    } else {
        const double s = 2 * std::sqrt(1 + r[2][2] - r[0][0] - r[1][1]);
        q = Quat{(r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, s / 4, (r[1][0] - r[0][1]) / s};
    }
    if (q.w < 0) q = Quat{-q.x, -q.y, -q.z, -q.w};
    return q;
}

/// How the pickcube world relates to Unreal's (see the file comment).
struct Convention {
    double axes[3][3];    // world axis i = sum_j axes[i][j] * unreal axis j (a signed permutation)
    double units_per_cm;  // world units per Unreal centimetre (0.01: metres)

    static constexpr Convention unreal() { return Convention{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 1.0}; }
    static constexpr Convention left_handed_y_up_metres() {
        return Convention{{{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, 0.01};
    }
    static constexpr Convention right_handed_y_up_metres() {
        return Convention{{{0, 1, 0}, {0, 0, 1}, {-1, 0, 0}}, 0.01};
    }
    static constexpr Convention right_handed_z_up_metres() {
        return Convention{{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}, 0.01};
    }

    double determinant() const {
        const auto &a = axes;
        return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
               a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    }
    /// True when the world's handedness differs from Unreal's (det A = -1).
    bool flips_handedness() const { return determinant() < 0; }

    Vec3 direction_to_world(const Vec3 &v) const {
        return Vec3{axes[0][0] * v.x + axes[0][1] * v.y + axes[0][2] * v.z,
                    axes[1][0] * v.x + axes[1][1] * v.y + axes[1][2] * v.z,
                    axes[2][0] * v.x + axes[2][1] * v.y + axes[2][2] * v.z};
    }
    Vec3 direction_from_world(const Vec3 &v) const {  // A^T (A is orthogonal)
        return Vec3{axes[0][0] * v.x + axes[1][0] * v.y + axes[2][0] * v.z,
                    axes[0][1] * v.x + axes[1][1] * v.y + axes[2][1] * v.z,
                    axes[0][2] * v.x + axes[1][2] * v.y + axes[2][2] * v.z};
    }
    Vec3 point_to_world(const Vec3 &p) const {
        Vec3 d = direction_to_world(p);
        return Vec3{d.x * units_per_cm, d.y * units_per_cm, d.z * units_per_cm};
    }
    Vec3 point_from_world(const Vec3 &p) const {
        Vec3 d = direction_from_world(p);
        return Vec3{d.x / units_per_cm, d.y / units_per_cm, d.z / units_per_cm};
    }
    /// A pickcube hit normal in Unreal coordinates (unit length preserved).
    Vec3 normal_from_world(const Vec3 &n) const { return direction_from_world(n); }
    double distance_to_world(double cm) const { return cm * units_per_cm; }
    double distance_from_world(double d) const { return d / units_per_cm; }

    /// A rotation in Unreal coordinates (an FQuat, a hand's orientation) in world coordinates.
    Quat rotation_to_world(const Quat &q) const {
        double r[3][3], t[3][3], w[3][3];
        quat_to_matrix(q, r);
        for (int i = 0; i < 3; i++)  // t = A R
            for (int j = 0; j < 3; j++)
                t[i][j] = axes[i][0] * r[0][j] + axes[i][1] * r[1][j] + axes[i][2] * r[2][j];
        for (int i = 0; i < 3; i++)  // w = A R A^T
            for (int j = 0; j < 3; j++)
                w[i][j] = t[i][0] * axes[j][0] + t[i][1] * axes[j][1] + t[i][2] * axes[j][2];
        return matrix_to_quat(w);
    }

    /// An FTransform (rotation, translation in cm, 3D scale) as the column-major world matrix
    /// (PickcubeTransform::m) that maps the mesh's Unreal-local coordinates (as uploaded,
    /// unconverted) to the world: C * [R * S | T], C = units_per_cm * A.
    void transform_to_world(const Quat &rotation, const Vec3 &translation, const Vec3 &scale,
                            double m[16]) const {
        double r[3][3];
        quat_to_matrix(rotation, r);
        const double s[3] = {scale.x, scale.y, scale.z};
        const double t[3] = {translation.x, translation.y, translation.z};
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                double v = 0;
                for (int k = 0; k < 3; k++) v += axes[i][k] * r[k][j];
                m[4 * j + i] = units_per_cm * v * s[j];
            }
            double v = 0;
            for (int k = 0; k < 3; k++) v += axes[i][k] * t[k];
            m[12 + i] = units_per_cm * v;
        }
        m[3] = m[7] = m[11] = 0;
        m[15] = 1;
    }
};

/// Adapters for engine vector types (FVector, FVector3f, FQuat): any type with X, Y, Z (W).
template <class V>
inline Vec3 from_xyz(const V &v) {
    return Vec3{static_cast<double>(v.X), static_cast<double>(v.Y), static_cast<double>(v.Z)};
}
template <class V>
inline V to_xyz(const Vec3 &v) {
    return V(v.x, v.y, v.z);
}
template <class Q>
inline Quat from_xyzw(const Q &q) {
    return Quat{static_cast<double>(q.X), static_cast<double>(q.Y), static_cast<double>(q.Z),
                static_cast<double>(q.W)};
}

}  // namespace pickcube_ue

#endif  // PICKCUBE_CONVERSIONS_H
