/* Conformance: every bad-input class of DESIGN.md section 4. Each rejected call must return
 * its exact status, leave a message naming the argument, index and value, write no output,
 * and leave the scene unchanged (the same picks return the same hits afterwards). */
#include "pc_test.h"

#include <float.h>

#define MAX_SIG 32

/* What the scene looks like to a big cursor: every hit around the quad, in order. */
typedef struct {
    size_t count;
    PickcubeHit hits[MAX_SIG];
} Signature;

static PickcubeScene *scene;
static PickcubeMeshId quad_mesh;
static PickcubeObjectId quad_object;
static Signature baseline;

static Signature signature(void) {
    Signature sig;
    PickcubeCursor *big = pc_cursor(3.0);
    memset(&sig, 0, sizeof sig);
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK_OK(pickcube_cursor_pick_all(big, scene, pc_vec(0.3, 0.6, 0.2), sig.hits, MAX_SIG,
                                      &sig.count));
    pickcube_cursor_release(big);
    return sig;
}

static int same_signature(const Signature *a, const Signature *b) {
    size_t i;
    if (a->count != b->count) return 0;
    for (i = 0; i < a->count && i < MAX_SIG; i++)
        if (!pc_same_hit(&a->hits[i], &b->hits[i])) return 0;
    return 1;
}

#define CHECK_UNCHANGED()                                                                  \
    do {                                                                                   \
        Signature now_ = signature();                                                      \
        CHECK(same_signature(&now_, &baseline));                                           \
    } while (0)

/* add_mesh must fail with `status` and `needle`, write nothing, change nothing. */
#define CHECK_MESH_REJECTED(status, needle, desc)                                          \
    do {                                                                                   \
        PickcubeMeshId out_ = 0xDEADBEEFu;                                                 \
        CHECK_FAILS(status, needle, pickcube_scene_add_mesh(scene, &(desc), &out_));       \
        CHECK_MESSAGE("pickcube_scene_add_mesh: ");                                        \
        CHECK(out_ == 0xDEADBEEFu);                                                        \
        CHECK_UNCHANGED();                                                                 \
    } while (0)

static void setup(void) {
    scene = pc_quad_scene(&quad_mesh, &quad_object);
    baseline = signature();
    CHECK(baseline.count >= 5);
}

static void test_null_with_count(void) {
    PickcubeMeshDesc d = pc_quad_desc();
    d.positions_f32 = NULL;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_NULL_ARGUMENT,
                        "desc->positions_f32 and desc->positions_f64 are both NULL but "
                        "desc->position_count = 4",
                        d);
    d = pc_quad_desc();
    d.triangles = NULL;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_NULL_ARGUMENT,
                        "desc->triangles is NULL but desc->triangle_index_count = 6", d);
    d = pc_quad_desc();
    d.edge_count = 2;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_NULL_ARGUMENT, "desc->edge_offsets is NULL but desc->edge_count = 2", d);
    {
        static const uint32_t offsets[2] = {0, 2};
        d = pc_quad_desc();
        d.edge_offsets = offsets;
        d.edge_count = 1;
        d.edge_index_count = 2;
        CHECK_MESH_REJECTED(PICKCUBE_ERROR_NULL_ARGUMENT,
                            "desc->edge_indices is NULL but desc->edge_index_count = 2", d);
    }
    d = pc_quad_desc();
    d.vertex_count = 3;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_NULL_ARGUMENT, "desc->vertices is NULL but desc->vertex_count = 3", d);
}

static void test_null_with_zero_count_is_empty(void) {
    PickcubeMeshDesc d = pc_quad_desc();
    PickcubeMeshId id = 0;
    d.triangles = NULL;
    d.triangle_index_count = 0; /* a point cloud of the four corners */
    CHECK_OK(pickcube_scene_add_mesh(scene, &d, &id));
    CHECK(id != 0);
    CHECK_OK(pickcube_scene_remove_mesh(scene, id));
    d = pickcube_mesh_desc_default(); /* everything empty */
    CHECK_OK(pickcube_scene_add_mesh(scene, &d, &id));
    CHECK_OK(pickcube_scene_remove_mesh(scene, id));
    CHECK_UNCHANGED();
}

static void test_index_count_not_multiple_of_three(void) {
    PickcubeMeshDesc d = pc_quad_desc();
    d.triangle_index_count = 5;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "triangle index count = 5 is not a multiple of 3", d);
}

static void test_index_out_of_range(void) {
    static const uint32_t bad_triangles[6] = {0, 1, 2, 0, 2, 9};
    static const uint32_t offsets[2] = {0, 2};
    static const uint32_t bad_edge[2] = {1, 7};
    static const uint32_t bad_vertices[2] = {3, 4};
    PickcubeMeshDesc d = pc_quad_desc();
    d.triangles = bad_triangles;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "triangles[5] = 9 (triangle 1, corner 2) >= vertex count 4", d);
    d = pc_quad_desc();
    d.edge_offsets = offsets;
    d.edge_count = 1;
    d.edge_indices = bad_edge;
    d.edge_index_count = 2;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "edge_indices[1] = 7 >= vertex count 4", d);
    d = pc_quad_desc();
    d.vertices = bad_vertices;
    d.vertex_count = 2;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "vertices[1] = 4 >= vertex count 4", d);
}

static void test_non_finite_and_huge_coordinates(void) {
    float p[12];
    double q[12];
    PickcubeMeshDesc d = pc_quad_desc();
    int i;
    memcpy(p, PC_QUAD_POSITIONS, sizeof p);
    p[7] = (float)NAN; /* positions[2], y */
    d.positions_f32 = p;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[2] component 1 = NaN is not finite", d);
    p[7] = 1;
    p[11] = (float)INFINITY; /* positions[3], z */
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[3] component 2 = inf is not finite", d);
    p[11] = -(float)INFINITY;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[3] component 2 = -inf", d);
    p[11] = 0;
    p[3] = 1e16f; /* positions[1], x: beyond the 1e15 limit */
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[1] component 0 = 1", d);
    CHECK_MESSAGE("exceeds the coordinate limit 1e15");
    p[3] = FLT_MAX;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[1] component 0", d);
    /* The same in double. */
    for (i = 0; i < 12; i++) q[i] = PC_QUAD_POSITIONS[i];
    d = pc_quad_desc();
    d.positions_f32 = NULL;
    d.positions_f64 = q;
    q[4] = NAN;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[1] component 1 = NaN", d);
    q[4] = 2e15;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "positions[1] component 1 = 2e15", d);
    q[4] = 0;
    {
        PickcubeMeshId fine = 0; /* the same array without the bad value is accepted */
        CHECK_OK(pickcube_scene_add_mesh(scene, &d, &fine));
        CHECK_OK(pickcube_scene_remove_mesh(scene, fine));
    }
    CHECK_UNCHANGED();
}

static void test_bad_stride(void) {
    double packed[12];
    PickcubeMeshDesc d = pc_quad_desc();
    int i;
    d.position_stride_bytes = 8; /* two floats: smaller than a position */
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->position_stride_bytes = 8 is smaller than one position (3 x float = 12 bytes)", d);
    d.position_stride_bytes = 14;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->position_stride_bytes = 14 is not a multiple of sizeof(float) = 4", d);
    for (i = 0; i < 12; i++) packed[i] = PC_QUAD_POSITIONS[i];
    d = pc_quad_desc();
    d.positions_f32 = NULL;
    d.positions_f64 = packed;
    d.position_stride_bytes = 20;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->position_stride_bytes = 20 is not a multiple of sizeof(double) = 8", d);
    d.position_stride_bytes = 16;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "smaller than one position (3 x double = 24 bytes)", d);
    /* Both arrays set. */
    d = pc_quad_desc();
    d.positions_f64 = packed;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->positions_f32 and desc->positions_f64 are both set", d);
}

static void test_misaligned_pointers(void) {
    static uint32_t storage[16];
    PickcubeMeshDesc d = pc_quad_desc();
    const unsigned char *bytes = (const unsigned char *)storage;
    d.positions_f32 = (const float *)(const void *)(bytes + 2);
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->positions_f32 = 0x", d);
    CHECK_MESSAGE("is not aligned to 4 bytes");
    d = pc_quad_desc();
    d.triangles = (const uint32_t *)(const void *)(bytes + 1);
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->triangles = 0x", d);
    d = pc_quad_desc();
    d.positions_f32 = NULL;
    d.positions_f64 = (const double *)(const void *)(bytes + 4);
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "is not aligned to 8 bytes", d);
}

static void test_size_overflow(void) {
    PickcubeMeshDesc d = pc_quad_desc();
    d.position_count = SIZE_MAX / 2;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_OUT_OF_MEMORY, "overflows", d);
    d = pc_quad_desc();
    d.position_count = SIZE_MAX;
    d.position_stride_bytes = 24;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_OUT_OF_MEMORY, "desc->position_count = ", d);
    d = pc_quad_desc();
    d.triangle_index_count = (SIZE_MAX / 12) * 3;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_OUT_OF_MEMORY, "desc->triangle_index_count = ", d);
}

static void test_malformed_edges_and_options(void) {
    static const uint32_t offsets_bad_start[2] = {1, 3};
    static const uint32_t offsets_short[2] = {0, 1};
    static const uint32_t offsets_ok[2] = {0, 2};
    static const uint32_t edge[3] = {0, 1, 2};
    PickcubeMeshDesc d = pc_quad_desc();
    d.edge_offsets = offsets_bad_start;
    d.edge_count = 1;
    d.edge_indices = edge;
    d.edge_index_count = 3;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "edge_offsets[0] = 1 must be 0", d);
    d.edge_offsets = offsets_short;
    d.edge_index_count = 1;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "a polyline needs at least 2 points", d);
    d.edge_offsets = offsets_ok;
    d.edge_index_count = 3;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "edge_offsets[1] = 2 differs from the edge index count 3", d);

    d = pc_quad_desc();
    d.feature_angle_degrees = 200;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "feature_angle_degrees = 200 is outside [0, 180]", d);
    d.feature_angle_degrees = NAN;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "feature_angle_degrees = NaN", d);
    d = pc_quad_desc();
    d.coplanar_angle_degrees = -1;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "coplanar_angle_degrees = -1 is outside [0, 90]", d);
    d = pc_quad_desc();
    d.closed_mode = 3;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->closed_mode = 3 is not a PICKCUBE_CLOSED_MODE_* value", d);
}

static void test_mesh_struct_size(void) {
    struct {
        PickcubeMeshDesc desc;
        uint64_t newer_fields[4];
    } big;
    PickcubeMeshDesc d = pc_quad_desc();
    d.struct_size = 0;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->struct_size = 0: the struct is not initialised", d);
    d.struct_size = 64;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->struct_size = 64 is not a published size of PickcubeMeshDesc", d);
    memset(&big, 0, sizeof big);
    big.desc = pc_quad_desc();
    big.desc.struct_size = (uint32_t)sizeof big;
    CHECK_MESH_REJECTED(PICKCUBE_ERROR_UNSUPPORTED, "is larger than the PickcubeMeshDesc this library knows", big.desc);
}

/* add_object and set_transform must both reject bad transforms with the element named. */
#define CHECK_TRANSFORM_REJECTED(needle, t)                                                \
    do {                                                                                   \
        PickcubeObjectId out_ = 77;                                                        \
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, needle,                               \
                    pickcube_scene_add_object(scene, quad_mesh, &(t), 1, &out_));          \
        CHECK_MESSAGE("pickcube_scene_add_object: ");                                      \
        CHECK(out_ == 77);                                                                 \
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, needle,                               \
                    pickcube_object_set_transform(scene, quad_object, &(t)));              \
        CHECK_MESSAGE("pickcube_object_set_transform: ");                                  \
        CHECK_UNCHANGED();                                                                 \
    } while (0)

static void test_bad_transforms(void) {
    PickcubeTransform t = pickcube_transform_identity();
    t.m[13] = NAN;
    CHECK_TRANSFORM_REJECTED("transform->m[13] (column 3, row 1) = NaN is not finite", t);
    t.m[13] = INFINITY;
    CHECK_TRANSFORM_REJECTED("transform->m[13] (column 3, row 1) = inf is not finite", t);
    t = pickcube_transform_identity();
    t.m[3] = 0.5;
    CHECK_TRANSFORM_REJECTED("transform->m[3] (column 0, row 3) = 0.5 but the bottom row must be 0 0 0 1", t);
    t = pickcube_transform_identity();
    t.m[15] = 2;
    CHECK_TRANSFORM_REJECTED("transform->m[15] (column 3, row 3) = 2", t);
    t = pickcube_transform_identity();
    t.m[10] = 0; /* flattens z: singular */
    CHECK_TRANSFORM_REJECTED("transform: the 3x3 part is singular", t);
    t = pickcube_transform_identity();
    t.m[0] = 0; /* column 0 = column 1 */
    t.m[1] = 1;
    CHECK_TRANSFORM_REJECTED("singular", t);
    t = pc_translation(1e16, 0, 0);
    CHECK_TRANSFORM_REJECTED("translation (10000000000000000, 0, 0) exceeds 1e15", t);
    t = pickcube_transform_from_row_major(NULL); /* all zero */
    CHECK_TRANSFORM_REJECTED("bottom row must be 0 0 0 1", t);
    {
        /* Within the 1e-12 tolerance and mirrored: accepted. */
        PickcubeObjectId id = 0;
        t = pickcube_transform_identity();
        t.m[15] = 1 + 1e-13;
        t.m[0] = -1;
        CHECK_OK(pickcube_scene_add_object(scene, quad_mesh, &t, 1, &id));
        CHECK_OK(pickcube_scene_remove_object(scene, id));
        CHECK_UNCHANGED();
    }
}

static void test_stale_foreign_and_released_ids(void) {
    PickcubeScene *other = NULL, *gone = NULL;
    PickcubeMeshId other_mesh = 0, gone_mesh = 0, m = 0;
    PickcubeObjectId other_object = 0, gone_object = 0, temp = 0, again = 0;
    PickcubeTransform t = pc_translation(5, 0, 0);
    PickcubeMeshDesc d = pc_quad_desc();

    /* 0 is never valid. */
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "object id 0x0 is 0", pickcube_object_set_mask(scene, 0, 1));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "mesh id 0x0 is 0",
                pickcube_scene_add_object(scene, 0, NULL, 1, &temp));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is 0", pickcube_scene_remove_mesh(scene, 0));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is 0", pickcube_scene_remove_object(scene, 0));
    /* Garbage. */
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_object_set_mask(scene, UINT64_MAX, 1));
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_scene_remove_object(scene, quad_object + 1000));
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE,
                 pickcube_scene_remove_object(scene, quad_object & ~(uint64_t)0xFFFFFFFFu));
    /* Wrong kind. */
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is a mesh id, not an object id",
                pickcube_object_set_transform(scene, quad_mesh, &t));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is an object id, not a mesh id",
                pickcube_scene_add_object(scene, quad_object, NULL, 1, &temp));
    CHECK(temp == 0);

    /* Stale: removed objects and meshes, also after their slot is reused. */
    CHECK_OK(pickcube_scene_add_object(scene, quad_mesh, &t, 1, &temp));
    CHECK_OK(pickcube_scene_remove_object(scene, temp));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is stale (removed)", pickcube_object_set_mask(scene, temp, 1));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "pickcube_scene_remove_object: object id 0x",
                pickcube_scene_remove_object(scene, temp));
    CHECK_OK(pickcube_scene_add_object(scene, quad_mesh, &t, 1, &again));
    CHECK(again != temp);
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_object_set_transform(scene, temp, &t));
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_object_set_user_data(scene, temp, 5));
    CHECK_OK(pickcube_scene_remove_object(scene, again));
    CHECK_OK(pickcube_scene_add_mesh(scene, &d, &m));
    CHECK_OK(pickcube_scene_remove_mesh(scene, m));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is stale", pickcube_scene_add_object(scene, m, NULL, 1, &temp));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "pickcube_scene_remove_mesh: mesh id 0x",
                pickcube_scene_remove_mesh(scene, m));

    /* Foreign: ids of another scene. */
    other = pc_quad_scene(&other_mesh, &other_object);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "belongs to another scene",
                pickcube_object_set_mask(scene, other_object, 1));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "belongs to another scene",
                pickcube_scene_add_object(scene, other_mesh, NULL, 1, &temp));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "belongs to another scene",
                pickcube_scene_remove_object(other, quad_object));
    pickcube_scene_release(other);

    /* Released: ids of a scene that no longer exists. */
    gone = pc_quad_scene(&gone_mesh, &gone_object);
    pickcube_scene_release(gone);
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_scene_remove_object(scene, gone_object));
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_scene_remove_mesh(scene, gone_mesh));
    CHECK_UNCHANGED();
}

static void test_ids_going_stale_in_hits(void) {
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit;
    PickcubeObjectId temp = 0;
    PickcubeTransform t = pc_translation(10, 0, 0);
    CHECK_OK(pickcube_scene_add_object(scene, quad_mesh, &t, 42, &temp));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(10.5, 0.5, 0.05), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE && hit.object_id == temp && hit.user_data == 42);
    CHECK_OK(pickcube_scene_remove_object(scene, hit.object_id));
    /* Until the commit picks still see the object; its id is already stale for edits. */
    CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(10.5, 0.5, 0.05), &hit));
    CHECK(hit.object_id == temp);
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_HANDLE, pickcube_object_set_mask(scene, hit.object_id, 1));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(10.5, 0.5, 0.05), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(cursor);
    CHECK_UNCHANGED();
}

/* pickcube_cursor_create must fail with `status` and `needle` and write nothing. */
#define CHECK_CURSOR_REJECTED(status, needle, desc)                                        \
    do {                                                                                   \
        PickcubeCursor *out_ = (PickcubeCursor *)(void *)&baseline;                        \
        CHECK_FAILS(status, needle, pickcube_cursor_create(&(desc), &out_));               \
        CHECK(out_ == (PickcubeCursor *)(void *)&baseline);                                \
        CHECK_FAILS(status, needle, pickcube_cursor_set_desc(keeper, &(desc)));            \
        CHECK_MESSAGE("pickcube_cursor_set_desc: ");                                       \
        CHECK_OK(pickcube_cursor_pick(keeper, scene, pc_vec(0.95, 0.93, 0.02), &hit));     \
        CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX); /* old settings kept */                 \
    } while (0)

static void test_bad_cursor_desc(void) {
    PickcubeCursor *keeper = pc_cursor(0.1);
    PickcubeCursorDesc d;
    PickcubeHit hit;
    struct {
        PickcubeCursorDesc desc;
        uint64_t newer_fields[2];
    } big;

    d = pickcube_cursor_desc_default();
    d.shape = 2;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->shape = 2 is not a PICKCUBE_SHAPE_* value", d);
    d = pickcube_cursor_desc_default();
    d.priority = 7;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->priority = 7 is not a PICKCUBE_PRIORITY_* value", d);
    d = pickcube_cursor_desc_default();
    d.filter = PICKCUBE_FILTER_ALL | 0x10;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->filter = 0x1f has unknown bits 0x10", d);
    d.filter = 0x80000000u;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "unknown bits 0x80000000", d);
    d = pickcube_cursor_desc_default();
    d.reserved = 1;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->reserved = 1 must be 0", d);
    d = pickcube_cursor_desc_default();
    d.pick_distance = -0.5;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->pick_distance = -0.5 must be finite and >= 0", d);
    d.pick_distance = NAN;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->pick_distance = NaN", d);
    d.pick_distance = INFINITY;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->pick_distance = inf", d);
    d = pickcube_cursor_desc_default();
    d.orientation.w = 0;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->orientation = (0, 0, 0, 0)", d);
    d.orientation.x = NAN;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->orientation = (NaN", d);
    d = pickcube_cursor_desc_default();
    d.struct_size = 0;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->struct_size = 0", d);
    d.struct_size = 40;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                          "desc->struct_size = 40 is not a published size of PickcubeCursorDesc", d);
    memset(&big, 0, sizeof big);
    big.desc = pickcube_cursor_desc_default();
    big.desc.struct_size = (uint32_t)sizeof big;
    CHECK_CURSOR_REJECTED(PICKCUBE_ERROR_UNSUPPORTED, "desc->struct_size = 96 is larger", big.desc);

    /* Pick distance 0 and a rotated cube are valid. */
    d = pickcube_cursor_desc_default();
    d.pick_distance = 0;
    d.orientation.z = 0.3826834323650898; /* 45 degrees about z */
    d.orientation.w = 0.9238795325112867;
    CHECK_OK(pickcube_cursor_set_desc(keeper, &d));
    pickcube_cursor_release(keeper);
}

static void test_bad_pick_arguments(void) {
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit, untouched;
    PickcubeRay ray;
    size_t count = 99;
    PickcubeHit buffer[2];
    memset(&untouched, 0x3C, sizeof untouched);
    hit = untouched;

    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_pick: position = (NaN, 0.5, 0) is not finite",
                pickcube_cursor_pick(cursor, scene, pc_vec(NAN, 0.5, 0), &hit));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "position = (0, inf, 0) is not finite",
                pickcube_cursor_pick(cursor, scene, pc_vec(0, INFINITY, 0), &hit));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "exceeds the coordinate limit",
                pickcube_cursor_pick(cursor, scene, pc_vec(0, 0, 1e16), &hit));
    CHECK(memcmp(&hit, &untouched, sizeof hit) == 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_pick_all: position = (NaN",
                pickcube_cursor_pick_all(cursor, scene, pc_vec(NAN, 0, 0), buffer, 2, &count));
    CHECK(count == 99);

    ray.origin = pc_vec(0.5, 0.5, 1);
    ray.direction = pc_vec(0, 0, 0);
    ray.max_distance = INFINITY;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT,
                "pickcube_cursor_pick_ray: ray direction = (0, 0, 0) must be finite and non-zero",
                pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    ray.direction = pc_vec(0, NAN, -1);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray direction = (0, NaN, -1)",
                pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    ray.direction = pc_vec(0, 0, 1e-320); /* denormal: its length is not a normal number */
    CHECK_STATUS(PICKCUBE_ERROR_INVALID_ARGUMENT, pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    ray.direction = pc_vec(0, 0, -1);
    ray.origin = pc_vec(INFINITY, 0, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray origin = (inf, 0, 0) is not finite",
                pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    ray.origin = pc_vec(0.5, 0.5, 1);
    ray.max_distance = 0;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray max_distance = 0 must be > 0",
                pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    ray.max_distance = -1;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray max_distance = -1",
                pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    ray.max_distance = NAN;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray max_distance = NaN",
                pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_raycast: ray max_distance = NaN",
                pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    ray.max_distance = INFINITY;
    ray.direction = pc_vec(0, 0, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_raycast: ray direction = (0, 0, 0)",
                pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    ray.direction = pc_vec(0, 0, -1);
    ray.origin = pc_vec(NAN, 0, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_raycast: ray origin = (NaN, 0, 0) is not finite",
                pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    ray.origin = pc_vec(0.5, 0.5, 1);
    CHECK(memcmp(&hit, &untouched, sizeof hit) == 0);

    /* Misaligned and overflowing output buffers. */
    {
        static double storage[32];
        PickcubeHit *misaligned = (PickcubeHit *)(void *)((unsigned char *)storage + 4);
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "out = 0x",
                    pickcube_cursor_pick(cursor, scene, pc_vec(0.5, 0.5, 0), misaligned));
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "hits = 0x",
                    pickcube_cursor_pick_all(cursor, scene, pc_vec(0.5, 0.5, 0), misaligned, 1, &count));
        CHECK_FAILS(PICKCUBE_ERROR_OUT_OF_MEMORY, "capacity = ",
                    pickcube_cursor_pick_all(cursor, scene, pc_vec(0.5, 0.5, 0), buffer, SIZE_MAX / 8, &count));
        CHECK(count == 99);
    }
    pickcube_cursor_release(cursor);
    CHECK_UNCHANGED();
}

int main(void) {
    printf("test_bad_input\n");
    setup();
    RUN(test_null_with_count);
    RUN(test_null_with_zero_count_is_empty);
    RUN(test_index_count_not_multiple_of_three);
    RUN(test_index_out_of_range);
    RUN(test_non_finite_and_huge_coordinates);
    RUN(test_bad_stride);
    RUN(test_misaligned_pointers);
    RUN(test_size_overflow);
    RUN(test_malformed_edges_and_options);
    RUN(test_mesh_struct_size);
    RUN(test_bad_transforms);
    RUN(test_stale_foreign_and_released_ids);
    RUN(test_ids_going_stale_in_hits);
    RUN(test_bad_cursor_desc);
    RUN(test_bad_pick_arguments);
    pickcube_scene_release(scene);
    return pc_finish("test_bad_input");
}
