// Plain C++17 tests of Source/Pickcube/Public/PickcubeConversions.h (no Unreal needed):
// round trips, handedness, scale, rotations, FTransform matrices, and end to end through the
// pickcube library: an Unreal-space cube converted to each preset world, picked there, and
// the hit converted back equals the hit in Unreal space (location, distance and normal).
//
//   g++ -std=c++17 -Wall -Wextra -Werror -I../Pickcube/Source/Pickcube/Public -IPREFIX/include
//       test_conversions.cpp -LPREFIX/lib -lpickcube
#include "PickcubeConversions.h"
#include "pickcube.h"

#include <cmath>
#include <cstdio>
#include <vector>

using namespace pickcube_ue;

namespace {
int checks = 0, failures = 0;

#define T_CHECK(cond)                                                                    \
    do {                                                                                 \
        ++checks;                                                                        \
        if (!(cond)) {                                                                   \
            ++failures;                                                                  \
            std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                                \
    } while (0)

bool near(double a, double b, double eps = 1e-9) { return std::fabs(a - b) <= eps; }
bool near(const Vec3 &a, const Vec3 &b, double eps = 1e-9) {
    return near(a.x, b.x, eps) && near(a.y, b.y, eps) && near(a.z, b.z, eps);
}
Vec3 sub(Vec3 a, Vec3 b) { return Vec3{a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 apply(const double m[16], Vec3 p) {
    return Vec3{m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12],
                m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
                m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}
Vec3 rotate(const Quat &q, Vec3 v) {
    double r[3][3];
    quat_to_matrix(q, r);
    return Vec3{r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
                r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
                r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
}

// An engine-like vector type, to exercise the adapters (FVector has X, Y, Z and a ctor).
struct FakeFVector {
    double X, Y, Z;
    FakeFVector(double x, double y, double z) : X(x), Y(y), Z(z) {}
};
struct FakeFVector3f {
    float X, Y, Z;
};
struct FakeFQuat {
    double X, Y, Z, W;
};

const Convention kPresets[] = {Convention::unreal(), Convention::left_handed_y_up_metres(),
                               Convention::right_handed_y_up_metres(),
                               Convention::right_handed_z_up_metres()};
const char *kNames[] = {"unreal", "left_handed_y_up_metres", "right_handed_y_up_metres",
                        "right_handed_z_up_metres"};

void test_presets() {
    // Handedness: Unreal and Unity are left-handed; glTF and Blender are right-handed.
    T_CHECK(!Convention::unreal().flips_handedness());
    T_CHECK(!Convention::left_handed_y_up_metres().flips_handedness());
    T_CHECK(Convention::right_handed_y_up_metres().flips_handedness());
    T_CHECK(Convention::right_handed_z_up_metres().flips_handedness());
    // Up is Unreal's Z in each.
    const Vec3 up{0, 0, 100};  // 1 m up
    T_CHECK(near(Convention::unreal().point_to_world(up), Vec3{0, 0, 100}));
    T_CHECK(near(Convention::left_handed_y_up_metres().point_to_world(up), Vec3{0, 1, 0}));
    T_CHECK(near(Convention::right_handed_y_up_metres().point_to_world(up), Vec3{0, 1, 0}));
    T_CHECK(near(Convention::right_handed_z_up_metres().point_to_world(up), Vec3{0, 0, 1}));
    // Unreal forward (X) in Unity is +Z, in glTF/OpenGL -Z; Unreal right (Y) is +X in both.
    T_CHECK(near(Convention::left_handed_y_up_metres().point_to_world(Vec3{100, 0, 0}), Vec3{0, 0, 1}));
    T_CHECK(near(Convention::right_handed_y_up_metres().point_to_world(Vec3{100, 0, 0}), Vec3{0, 0, -1}));
    T_CHECK(near(Convention::right_handed_y_up_metres().point_to_world(Vec3{0, 100, 0}), Vec3{1, 0, 0}));
    // Blender: y mirrored.
    T_CHECK(near(Convention::right_handed_z_up_metres().point_to_world(Vec3{0, 100, 0}), Vec3{0, -1, 0}));
    // Scale: centimetres to metres and back.
    T_CHECK(near(Convention::right_handed_y_up_metres().distance_to_world(250), 2.5));
    T_CHECK(near(Convention::right_handed_y_up_metres().distance_from_world(2.5), 250));
    T_CHECK(near(Convention::unreal().distance_to_world(250), 250));
    // A cross product in Unreal coordinates maps to minus the cross product of the mapped
    // vectors when the handedness flips: winding-derived normals must not be computed from
    // converted positions (the meshes are uploaded unconverted; see test_end_to_end).
    for (int k = 0; k < 4; k++) {
        const Convention &c = kPresets[k];
        Vec3 a{1, 2, 3}, b{-2, 0.5, 4};
        Vec3 n = c.direction_to_world(cross(a, b));
        Vec3 m = cross(c.direction_to_world(a), c.direction_to_world(b));
        double sign = c.flips_handedness() ? -1 : 1;
        T_CHECK(near(n, Vec3{sign * m.x, sign * m.y, sign * m.z}));
        T_CHECK(near(c.determinant(), sign));
    }
}

void test_round_trips() {
    const Vec3 pts[] = {{0, 0, 0}, {1, 2, 3}, {-150.25, 1e6, -7.5}, {12345.678, -0.001, 42}};
    for (int k = 0; k < 4; k++) {
        const Convention &c = kPresets[k];
        for (const Vec3 &p : pts) {
            T_CHECK(near(c.point_from_world(c.point_to_world(p)), p, 1e-9 * (1 + std::fabs(p.y))));
            T_CHECK(near(c.direction_from_world(c.direction_to_world(p)), p));
            T_CHECK(near(c.distance_from_world(c.distance_to_world(p.x)), p.x, 1e-9));
        }
    }
    // Adapters.
    FakeFVector v(1.5, -2, 3);
    Vec3 w = from_xyz(v);
    T_CHECK(w.x == 1.5 && w.y == -2 && w.z == 3);
    FakeFVector back = to_xyz<FakeFVector>(w);
    T_CHECK(back.X == 1.5 && back.Y == -2 && back.Z == 3);
    FakeFVector3f f{0.5f, 1.0f, 2.0f};
    T_CHECK(from_xyz(f).z == 2.0);
    Quat q = from_xyzw(FakeFQuat{0, 0, 0, 1});
    T_CHECK(q.w == 1 && q.x == 0);
}

void test_rotations_and_transforms() {
    // 90 degrees about Unreal's Z (yaw).
    const double h = std::sqrt(0.5);
    const Quat yaw{0, 0, h, h};
    const Quat odd = {0.1, -0.4, 0.3, 0.85};  // any rotation
    const Vec3 p{10, 20, 30};
    for (int k = 0; k < 4; k++) {
        const Convention &c = kPresets[k];
        for (const Quat &q : {yaw, odd}) {
            // R_world (C p) == C (R p)
            Quat wq = c.rotation_to_world(q);
            Vec3 lhs = rotate(wq, c.direction_to_world(p));
            Vec3 rhs = c.direction_to_world(rotate(q, p));
            T_CHECK(near(lhs, rhs, 1e-9));
            T_CHECK(near(wq.x * wq.x + wq.y * wq.y + wq.z * wq.z + wq.w * wq.w, 1, 1e-12));
        }
        // FTransform: world matrix applied to a local point == convert(R (S p) + T).
        const Vec3 t{100, -50, 25}, s{2, 2, -1};  // includes a mirror in the scale
        double m[16];
        c.transform_to_world(odd, t, s, m);
        Vec3 local{3, 4, 5};
        Vec3 ue = rotate(odd, Vec3{local.x * s.x, local.y * s.y, local.z * s.z});
        ue = Vec3{ue.x + t.x, ue.y + t.y, ue.z + t.z};
        T_CHECK(near(apply(m, local), c.point_to_world(ue), 1e-9));
        T_CHECK(m[3] == 0 && m[7] == 0 && m[11] == 0 && m[15] == 1);
    }
    // The identity convention gives the plain FTransform matrix: translation in m[12..14].
    double m[16];
    Convention::unreal().transform_to_world(Quat{0, 0, 0, 1}, Vec3{1, 2, 3}, Vec3{1, 1, 1}, m);
    T_CHECK(m[0] == 1 && m[5] == 1 && m[10] == 1 && m[12] == 1 && m[13] == 2 && m[14] == 3);
}

// End to end: a box in Unreal space (cm), as a static mesh at an actor transform, uploaded
// with each convention; the hit converted back must equal the Unreal-space answer.
void test_end_to_end() {
    // A 100 cm cube, local coordinates, triangles wound so that cross(b - a, c - a) points
    // outward in Unreal coordinates.
    const Vec3 corners[8] = {{0, 0, 0},     {100, 0, 0},   {100, 100, 0}, {0, 100, 0},
                             {0, 0, 100},   {100, 0, 100}, {100, 100, 100}, {0, 100, 100}};
    const unsigned tris[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                               3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
    for (int t = 0; t < 12; t++) {  // check the winding claim itself
        Vec3 a = corners[tris[3 * t]], b = corners[tris[3 * t + 1]], c = corners[tris[3 * t + 2]];
        Vec3 n = cross(sub(b, a), sub(c, a));
        Vec3 centre{50, 50, 50};
        T_CHECK(dot(n, sub(a, centre)) > 0);
    }
    const Quat rot{0, 0, std::sqrt(0.5), std::sqrt(0.5)};  // yaw 90
    const Vec3 pos{1000, 2000, 300}, scale{1, 1, 1};
    // In Unreal space: the actor maps local (x, y, z) to (1000 - y, 2000 + x, 300 + z). The
    // top face is z = 400; a hand 3 cm above local (50, 50) is at (950, 2050, 403).
    const Vec3 hand_ue{950, 2050, 403};
    const Vec3 expected_point{950, 2050, 400}, expected_normal{0, 0, 1};
    const double expected_distance_cm = 3;

    for (int k = 0; k < 4; k++) {
        const Convention &c = kPresets[k];
        std::vector<float> positions;  // uploaded in Unreal-local cm, unconverted
        for (const Vec3 &p : corners) {
            positions.push_back(static_cast<float>(p.x));
            positions.push_back(static_cast<float>(p.y));
            positions.push_back(static_cast<float>(p.z));
        }
        std::vector<uint32_t> indices;
        for (int t = 0; t < 12; t++)
            for (size_t corner = 0; corner < 3; corner++)
                indices.push_back(tris[3 * t + corner]);
        PickcubeScene *scene = nullptr;
        pickcube_scene_create(&scene);
        PickcubeMeshDesc md = pickcube_mesh_desc_default();
        md.positions_f32 = positions.data();
        md.position_count = 8;
        md.triangles = indices.data();
        md.triangle_index_count = indices.size();
        PickcubeMeshId mesh = 0;
        T_CHECK(pickcube_scene_add_mesh(scene, &md, &mesh) == PICKCUBE_OK);
        PickcubeTransform xf;
        c.transform_to_world(rot, pos, scale, xf.m);
        PickcubeObjectId object = 0;
        T_CHECK(pickcube_scene_add_object(scene, mesh, &xf, 1, &object) == PICKCUBE_OK);
        T_CHECK(pickcube_scene_commit(scene) == PICKCUBE_OK);
        PickcubeCursorDesc cd = pickcube_cursor_desc_default();
        cd.pick_distance = c.distance_to_world(10);  // 10 cm
        PickcubeCursor *cursor = nullptr;
        T_CHECK(pickcube_cursor_create(&cd, &cursor) == PICKCUBE_OK);
        Vec3 hw = c.point_to_world(hand_ue);
        PickcubeHit hit;
        T_CHECK(pickcube_cursor_pick(cursor, scene, PickcubeVec3d{hw.x, hw.y, hw.z}, &hit) ==
                PICKCUBE_OK);
        T_CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
        Vec3 point = c.point_from_world(Vec3{hit.point.x, hit.point.y, hit.point.z});
        Vec3 normal = c.normal_from_world(Vec3{hit.normal.x, hit.normal.y, hit.normal.z});
        const bool ok_point = near(point, expected_point, 1e-6);
        const bool ok_normal = near(normal, expected_normal, 1e-9);
        const bool ok_dist = near(c.distance_from_world(hit.distance), expected_distance_cm, 1e-6);
        T_CHECK(ok_point);
        T_CHECK(ok_normal);
        T_CHECK(ok_dist);
        if (!ok_point || !ok_normal || !ok_dist)
            std::fprintf(stderr, "  %s: point (%g %g %g) normal (%g %g %g) distance %g\n", kNames[k],
                         point.x, point.y, point.z, normal.x, normal.y, normal.z,
                         c.distance_from_world(hit.distance));
        // A ray straight down from 1 m above converts the same way.
        Vec3 o = c.point_to_world(Vec3{950, 2050, 500}), d = c.direction_to_world(Vec3{0, 0, -1});
        PickcubeRay r{{o.x, o.y, o.z}, {d.x, d.y, d.z}, INFINITY};
        T_CHECK(pickcube_cursor_pick_ray(cursor, scene, &r, &hit) == PICKCUBE_OK);
        T_CHECK(hit.kind == PICKCUBE_ENTITY_FACE &&
                near(c.point_from_world(Vec3{hit.point.x, hit.point.y, hit.point.z}),
                     expected_point, 1e-6));
        // The raycast meets the same point; its distance is along the ray, in world units.
        PickcubeHit cast;
        T_CHECK(pickcube_cursor_raycast(cursor, scene, &r, &cast) == PICKCUBE_OK);
        T_CHECK(cast.kind == PICKCUBE_ENTITY_FACE &&
                near(c.point_from_world(Vec3{cast.point.x, cast.point.y, cast.point.z}),
                     expected_point, 1e-6));
        T_CHECK(std::fabs(c.distance_from_world(cast.distance) - (500.0 - expected_point.z)) <
                1e-6);
        pickcube_cursor_release(cursor);
        pickcube_scene_release(scene);
    }
}
}  // namespace

int main() {
    test_presets();
    test_round_trips();
    test_rotations_and_transforms();
    test_end_to_end();
    std::printf("test_conversions: %d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
