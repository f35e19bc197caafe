/* A tiny assertion framework and shared scenes for the pickcube C conformance tests.
 *
 * Each test executable includes this header once, defines test functions, and ends main()
 * with `return pc_finish("name");`, which prints the counts and returns the exit status.
 * Compiles as C99, C11 and C++17 with -Wall -Wextra -Werror -pedantic. */
#ifndef PC_TEST_H
#define PC_TEST_H

#include "pickcube.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int pc_checks = 0;
static int pc_failures = 0;

#define PC_FAIL_AT(file, line, ...)                                                        \
    do {                                                                                   \
        pc_failures++;                                                                     \
        fprintf(stderr, "%s:%d: ", file, line);                                            \
        fprintf(stderr, __VA_ARGS__);                                                      \
        fputc('\n', stderr);                                                               \
    } while (0)

/* A boolean check. */
#define CHECK(cond)                                                                        \
    do {                                                                                   \
        pc_checks++;                                                                       \
        if (!(cond)) PC_FAIL_AT(__FILE__, __LINE__, "CHECK failed: %s", #cond);            \
    } while (0)

/* A call returns exactly the expected status. */
#define CHECK_STATUS(expected, call)                                                       \
    do {                                                                                   \
        PickcubeStatus pc_s_ = (call);                                                     \
        pc_checks++;                                                                       \
        if (pc_s_ != (expected))                                                           \
            PC_FAIL_AT(__FILE__, __LINE__, "%s returned %s, expected %s; message: \"%s\"", \
                       #call, pickcube_status_string(pc_s_), #expected,                    \
                       pickcube_last_error_message());                                     \
    } while (0)

#define CHECK_OK(call) CHECK_STATUS(PICKCUBE_OK, call)

/* The thread's last error message contains `needle`. */
#define CHECK_MESSAGE(needle)                                                              \
    do {                                                                                   \
        const char *pc_m_ = pickcube_last_error_message();                                 \
        pc_checks++;                                                                       \
        if (pc_m_ == NULL || strstr(pc_m_, (needle)) == NULL)                              \
            PC_FAIL_AT(__FILE__, __LINE__, "last error message \"%s\" lacks \"%s\"",       \
                       pc_m_ ? pc_m_ : "(null)", (needle));                                \
    } while (0)

/* A call fails with `expected` and a message containing `needle`. */
#define CHECK_FAILS(expected, needle, call)                                                \
    do {                                                                                   \
        CHECK_STATUS(expected, call);                                                      \
        CHECK_MESSAGE(needle);                                                             \
    } while (0)

#define CHECK_NEAR(actual, expected, eps)                                                  \
    do {                                                                                   \
        double pc_a_ = (actual), pc_e_ = (expected);                                       \
        pc_checks++;                                                                       \
        if (!(fabs(pc_a_ - pc_e_) <= (eps)))                                               \
            PC_FAIL_AT(__FILE__, __LINE__, "%s = %.17g, expected %.17g (+- %g)", #actual,  \
                       pc_a_, pc_e_, (double)(eps));                                       \
    } while (0)

#define CHECK_EQ_U64(actual, expected)                                                     \
    do {                                                                                   \
        unsigned long long pc_a_ = (unsigned long long)(actual);                           \
        unsigned long long pc_e_ = (unsigned long long)(expected);                         \
        pc_checks++;                                                                       \
        if (pc_a_ != pc_e_)                                                                \
            PC_FAIL_AT(__FILE__, __LINE__, "%s = %llu, expected %llu", #actual, pc_a_,     \
                       pc_e_);                                                             \
    } while (0)

#define CHECK_VEC(v, ex, ey, ez, eps)                                                      \
    do {                                                                                   \
        CHECK_NEAR((v).x, (ex), (eps));                                                    \
        CHECK_NEAR((v).y, (ey), (eps));                                                    \
        CHECK_NEAR((v).z, (ez), (eps));                                                    \
    } while (0)

/* Runs one test function and reports it. */
#define RUN(test)                                                                          \
    do {                                                                                   \
        int pc_before_ = pc_failures;                                                      \
        test();                                                                            \
        printf("  %-48s %s\n", #test, pc_failures == pc_before_ ? "ok" : "FAILED");       \
    } while (0)

static inline int pc_finish(const char *name) {
    printf("%s: %d checks, %d failed\n", name, pc_checks, pc_failures);
    return pc_failures == 0 ? 0 : 1;
}

static inline PickcubeVec3d pc_vec(double x, double y, double z) {
    PickcubeVec3d v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static inline PickcubeTransform pc_translation(double x, double y, double z) {
    PickcubeTransform t = pickcube_transform_identity();
    t.m[12] = x;
    t.m[13] = y;
    t.m[14] = z;
    return t;
}

/* Unit square [0,1]^2 in the plane z = 0: one face, four boundary edges, four corners.
 * Position i: 0 (0,0,0), 1 (1,0,0), 2 (1,1,0), 3 (0,1,0). */
static const float PC_QUAD_POSITIONS[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
static const uint32_t PC_QUAD_TRIANGLES[6] = {0, 1, 2, 0, 2, 3};

static inline PickcubeMeshDesc pc_quad_desc(void) {
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    d.positions_f32 = PC_QUAD_POSITIONS;
    d.position_count = 4;
    d.triangles = PC_QUAD_TRIANGLES;
    d.triangle_index_count = 6;
    return d;
}

/* Unit cube [0,1]^3, outward winding. Position index = x + 2y + 4z. */
static const float PC_CUBE_POSITIONS[24] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0,
                                            0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
static const uint32_t PC_CUBE_TRIANGLES[36] = {
    0, 2, 3, 0, 3, 1, /* z = 0, normal -z */
    4, 5, 7, 4, 7, 6, /* z = 1, normal +z */
    0, 1, 5, 0, 5, 4, /* y = 0, normal -y */
    2, 6, 7, 2, 7, 3, /* y = 1, normal +y */
    0, 4, 6, 0, 6, 2, /* x = 0, normal -x */
    1, 3, 7, 1, 7, 5, /* x = 1, normal +x */
};

static inline PickcubeMeshDesc pc_cube_desc(void) {
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    d.positions_f32 = PC_CUBE_POSITIONS;
    d.position_count = 8;
    d.triangles = PC_CUBE_TRIANGLES;
    d.triangle_index_count = 36;
    return d;
}

static inline PickcubeCursor *pc_cursor(double pick_distance) {
    PickcubeCursorDesc d = pickcube_cursor_desc_default();
    PickcubeCursor *cursor = NULL;
    d.pick_distance = pick_distance;
    if (pickcube_cursor_create(&d, &cursor) != PICKCUBE_OK) {
        fprintf(stderr, "pickcube_cursor_create failed: %s\n", pickcube_last_error_message());
        exit(2);
    }
    return cursor;
}

/* A scene with one quad object (user data 7), committed. */
static inline PickcubeScene *pc_quad_scene(PickcubeMeshId *mesh, PickcubeObjectId *object) {
    PickcubeScene *scene = NULL;
    PickcubeMeshDesc d = pc_quad_desc();
    PickcubeMeshId m = 0;
    PickcubeObjectId o = 0;
    if (pickcube_scene_create(&scene) != PICKCUBE_OK ||
        pickcube_scene_add_mesh(scene, &d, &m) != PICKCUBE_OK ||
        pickcube_scene_add_object(scene, m, NULL, 7, &o) != PICKCUBE_OK ||
        pickcube_scene_commit(scene) != PICKCUBE_OK) {
        fprintf(stderr, "building the quad scene failed: %s\n", pickcube_last_error_message());
        exit(2);
    }
    if (mesh) *mesh = m;
    if (object) *object = o;
    return scene;
}

static inline int pc_same_hit(const PickcubeHit *a, const PickcubeHit *b) {
    return a->kind == b->kind && a->element == b->element && a->object_id == b->object_id &&
           a->user_data == b->user_data && a->mesh_id == b->mesh_id &&
           a->triangle == b->triangle && a->point.x == b->point.x &&
           a->point.y == b->point.y && a->point.z == b->point.z &&
           a->normal.x == b->normal.x && a->normal.y == b->normal.y &&
           a->normal.z == b->normal.z && a->distance == b->distance &&
           a->edge_parameter == b->edge_parameter;
}

#endif /* PC_TEST_H */
