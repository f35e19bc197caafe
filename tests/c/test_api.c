/* Conformance: version, status strings, struct layouts (compile time and run time),
 * defaults, NULL handling of every function, thread-local error messages. */
#include "pc_test.h"

#include <pthread.h>

/* The ABI layout table. The Rust side asserts the same numbers at compile time. */
#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define PC_STATIC_ASSERT(cond, msg) _Static_assert(cond, #msg)
#else
#define PC_STATIC_ASSERT(cond, msg) typedef char pc_static_assert_##msg[(cond) ? 1 : -1]
#endif

PC_STATIC_ASSERT(sizeof(PickcubeStatus) == 4, status_is_32_bit);
PC_STATIC_ASSERT(sizeof(PickcubeMeshId) == 8, mesh_id_is_64_bit);
PC_STATIC_ASSERT(sizeof(PickcubeObjectId) == 8, object_id_is_64_bit);
PC_STATIC_ASSERT(sizeof(PickcubeVec3d) == 24, vec3d_size);
PC_STATIC_ASSERT(sizeof(PickcubeQuatd) == 32, quatd_size);
PC_STATIC_ASSERT(sizeof(PickcubeTransform) == 128, transform_size);
PC_STATIC_ASSERT(sizeof(PickcubeRay) == 56, ray_size);
PC_STATIC_ASSERT(offsetof(PickcubeRay, max_distance) == 48, ray_max_distance);
PC_STATIC_ASSERT(sizeof(PickcubeCursorDesc) == 80, cursor_desc_size);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, pick_distance) == 8, cursor_desc_distance);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, orientation) == 16, cursor_desc_orientation);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, filter) == 48, cursor_desc_filter);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, object_mask) == 56, cursor_desc_mask);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, coherence) == 64, cursor_desc_coherence);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, stickiness) == 72, cursor_desc_stickiness);
PC_STATIC_ASSERT(sizeof(PickcubeCursorStats) == 32, cursor_stats_size);
PC_STATIC_ASSERT(sizeof(PickcubeHit) == 104, hit_size);
PC_STATIC_ASSERT(offsetof(PickcubeHit, object_id) == 8, hit_object);
PC_STATIC_ASSERT(offsetof(PickcubeHit, user_data) == 16, hit_user_data);
PC_STATIC_ASSERT(offsetof(PickcubeHit, mesh_id) == 24, hit_mesh);
PC_STATIC_ASSERT(offsetof(PickcubeHit, triangle) == 32, hit_triangle);
PC_STATIC_ASSERT(offsetof(PickcubeHit, point) == 40, hit_point);
PC_STATIC_ASSERT(offsetof(PickcubeHit, normal) == 64, hit_normal);
PC_STATIC_ASSERT(offsetof(PickcubeHit, distance) == 88, hit_distance);
PC_STATIC_ASSERT(offsetof(PickcubeHit, edge_parameter) == 96, hit_edge_parameter);
#if UINTPTR_MAX == 0xFFFFFFFFFFFFFFFFu
PC_STATIC_ASSERT(sizeof(PickcubeMeshDesc) == 128, mesh_desc_size);
PC_STATIC_ASSERT(offsetof(PickcubeMeshDesc, positions_f32) == 8, mesh_desc_f32);
PC_STATIC_ASSERT(offsetof(PickcubeMeshDesc, triangles) == 40, mesh_desc_triangles);
PC_STATIC_ASSERT(offsetof(PickcubeMeshDesc, feature_angle_degrees) == 112, mesh_desc_angle);
#endif

static void test_version(void) {
    uint32_t v = pickcube_version();
    CHECK(v == PICKCUBE_VERSION);
    CHECK((v >> 22) == PICKCUBE_VERSION_MAJOR);
    CHECK(((v >> 12) & 0x3FF) == PICKCUBE_VERSION_MINOR);
    CHECK((v & 0xFFF) == PICKCUBE_VERSION_PATCH);
}

static void test_status_strings(void) {
    static const struct {
        PickcubeStatus status;
        const char *name;
    } table[] = {
        {PICKCUBE_OK, "PICKCUBE_OK"},
        {PICKCUBE_ERROR_NULL_ARGUMENT, "PICKCUBE_ERROR_NULL_ARGUMENT"},
        {PICKCUBE_ERROR_INVALID_ARGUMENT, "PICKCUBE_ERROR_INVALID_ARGUMENT"},
        {PICKCUBE_ERROR_INVALID_HANDLE, "PICKCUBE_ERROR_INVALID_HANDLE"},
        {PICKCUBE_ERROR_BUFFER_TOO_SMALL, "PICKCUBE_ERROR_BUFFER_TOO_SMALL"},
        {PICKCUBE_ERROR_OUT_OF_MEMORY, "PICKCUBE_ERROR_OUT_OF_MEMORY"},
        {PICKCUBE_ERROR_BUSY, "PICKCUBE_ERROR_BUSY"},
        {PICKCUBE_ERROR_UNSUPPORTED, "PICKCUBE_ERROR_UNSUPPORTED"},
        {PICKCUBE_ERROR_INTERNAL, "PICKCUBE_ERROR_INTERNAL"},
    };
    size_t i;
    /* The numeric values are part of the ABI. */
    CHECK(PICKCUBE_OK == 0 && PICKCUBE_ERROR_NULL_ARGUMENT == 1 &&
          PICKCUBE_ERROR_INVALID_ARGUMENT == 2 && PICKCUBE_ERROR_INVALID_HANDLE == 3 &&
          PICKCUBE_ERROR_BUFFER_TOO_SMALL == 4 && PICKCUBE_ERROR_OUT_OF_MEMORY == 5 &&
          PICKCUBE_ERROR_BUSY == 6 && PICKCUBE_ERROR_UNSUPPORTED == 7 &&
          PICKCUBE_ERROR_INTERNAL == 8);
    for (i = 0; i < sizeof table / sizeof table[0]; i++) {
        const char *s = pickcube_status_string(table[i].status);
        CHECK(s != NULL && strcmp(s, table[i].name) == 0);
    }
    CHECK(strcmp(pickcube_status_string(9), "PICKCUBE_UNKNOWN_STATUS") == 0);
    CHECK(strcmp(pickcube_status_string(-1), "PICKCUBE_UNKNOWN_STATUS") == 0);
}

static void test_constants(void) {
    CHECK(PICKCUBE_ENTITY_NONE == 0 && PICKCUBE_ENTITY_VERTEX == 1 && PICKCUBE_ENTITY_EDGE == 2 &&
          PICKCUBE_ENTITY_FACE == 3 && PICKCUBE_ENTITY_INTERIOR == 4);
    CHECK(PICKCUBE_FILTER_VERTEX == 1 && PICKCUBE_FILTER_EDGE == 2 && PICKCUBE_FILTER_FACE == 4 &&
          PICKCUBE_FILTER_INTERIOR == 8 && PICKCUBE_FILTER_ALL == 15);
    CHECK(PICKCUBE_NO_INDEX == 0xFFFFFFFFu);
    CHECK(PICKCUBE_SHAPE_CUBE == 0 && PICKCUBE_SHAPE_SPHERE == 1);
    CHECK(PICKCUBE_PRIORITY_TOPOLOGY == 0 && PICKCUBE_PRIORITY_NEAREST == 1);
    CHECK(PICKCUBE_CLOSED_MODE_AUTO == 0 && PICKCUBE_CLOSED_MODE_CLOSED == 1 &&
          PICKCUBE_CLOSED_MODE_OPEN == 2);
}

#define LAYOUT_FIELD(id, type, index, field)                                                 \
    CHECK_EQ_U64(pickcube_struct_field_offset(id, index), offsetof(type, field))

static void test_layout_query(void) {
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_VEC3D), sizeof(PickcubeVec3d));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_QUATD), sizeof(PickcubeQuatd));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_TRANSFORM), sizeof(PickcubeTransform));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_RAY), sizeof(PickcubeRay));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_MESH_DESC), sizeof(PickcubeMeshDesc));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_CURSOR_DESC), sizeof(PickcubeCursorDesc));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_CURSOR_STATS), sizeof(PickcubeCursorStats));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_HIT), sizeof(PickcubeHit));
    CHECK_EQ_U64(pickcube_struct_size(0), 0);
    CHECK_EQ_U64(pickcube_struct_size(99), 0);

    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_VEC3D), 3);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_QUATD), 4);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_TRANSFORM), 1);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_RAY), 3);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_MESH_DESC), 17);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_CURSOR_DESC), 11);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_CURSOR_STATS), 4);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_HIT), 11);
    CHECK_EQ_U64(pickcube_struct_field_count(1234), 0);

    LAYOUT_FIELD(PICKCUBE_STRUCT_VEC3D, PickcubeVec3d, 2, z);
    LAYOUT_FIELD(PICKCUBE_STRUCT_QUATD, PickcubeQuatd, 3, w);
    LAYOUT_FIELD(PICKCUBE_STRUCT_TRANSFORM, PickcubeTransform, 0, m);
    LAYOUT_FIELD(PICKCUBE_STRUCT_RAY, PickcubeRay, 0, origin);
    LAYOUT_FIELD(PICKCUBE_STRUCT_RAY, PickcubeRay, 1, direction);
    LAYOUT_FIELD(PICKCUBE_STRUCT_RAY, PickcubeRay, 2, max_distance);

    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 0, struct_size);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 1, closed_mode);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 2, positions_f32);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 3, positions_f64);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 4, position_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 5, position_stride_bytes);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 6, triangles);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 7, triangle_index_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 8, face_ids);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 9, edge_offsets);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 10, edge_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 11, edge_indices);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 12, edge_index_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 13, vertices);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 14, vertex_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 15, feature_angle_degrees);
    LAYOUT_FIELD(PICKCUBE_STRUCT_MESH_DESC, PickcubeMeshDesc, 16, coplanar_angle_degrees);

    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 0, struct_size);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 1, shape);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 2, pick_distance);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 3, orientation);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 4, filter);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 5, priority);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 6, object_mask);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 7, reserved);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 8, coherence);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 9, reserved2);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_DESC, PickcubeCursorDesc, 10, stickiness);

    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_STATS, PickcubeCursorStats, 0, picks);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_STATS, PickcubeCursorStats, 1, cache_hits);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_STATS, PickcubeCursorStats, 2, exact_computations);
    LAYOUT_FIELD(PICKCUBE_STRUCT_CURSOR_STATS, PickcubeCursorStats, 3, nodes_visited);

    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 0, kind);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 1, element);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 2, object_id);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 3, user_data);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 4, mesh_id);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 5, triangle);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 6, reserved);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 7, point);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 8, normal);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 9, distance);
    LAYOUT_FIELD(PICKCUBE_STRUCT_HIT, PickcubeHit, 10, edge_parameter);

    CHECK(pickcube_struct_field_offset(PICKCUBE_STRUCT_HIT, 11) == SIZE_MAX);
    CHECK(pickcube_struct_field_offset(0, 0) == SIZE_MAX);
}

static void test_defaults(void) {
    PickcubeMeshDesc m = pickcube_mesh_desc_default();
    PickcubeCursorDesc c = pickcube_cursor_desc_default();
    PickcubeTransform t = pickcube_transform_identity();
    int i;
    CHECK(m.struct_size == sizeof(PickcubeMeshDesc));
    CHECK(m.closed_mode == PICKCUBE_CLOSED_MODE_AUTO);
    CHECK(m.positions_f32 == NULL && m.positions_f64 == NULL && m.position_count == 0);
    CHECK(m.position_stride_bytes == 0 && m.triangles == NULL && m.triangle_index_count == 0);
    CHECK(m.face_ids == NULL && m.edge_offsets == NULL && m.edge_count == 0);
    CHECK(m.edge_indices == NULL && m.edge_index_count == 0);
    CHECK(m.vertices == NULL && m.vertex_count == 0);
    CHECK(m.feature_angle_degrees == 30.0 && m.coplanar_angle_degrees == 0.05);

    CHECK(c.struct_size == sizeof(PickcubeCursorDesc));
    CHECK(c.shape == PICKCUBE_SHAPE_CUBE && c.pick_distance == 0.01);
    CHECK(c.orientation.x == 0 && c.orientation.y == 0 && c.orientation.z == 0 &&
          c.orientation.w == 1);
    CHECK(c.filter == PICKCUBE_FILTER_ALL && c.priority == PICKCUBE_PRIORITY_TOPOLOGY);
    CHECK(c.object_mask == 0xFFFFFFFFu && c.reserved == 0);

    for (i = 0; i < 16; i++) CHECK(t.m[i] == ((i % 5 == 0) ? 1.0 : 0.0));
}

static void test_transform_from_row_major(void) {
    /* Row-major: translation in the last column of each row. */
    const double rows[16] = {1, 0, 0, 10, 0, 2, 0, 20, 0, 0, 3, 30, 0, 0, 0, 1};
    PickcubeTransform t = pickcube_transform_from_row_major(rows);
    PickcubeTransform zero = pickcube_transform_from_row_major(NULL);
    int i;
    CHECK(t.m[0] == 1 && t.m[5] == 2 && t.m[10] == 3 && t.m[15] == 1);
    CHECK(t.m[12] == 10 && t.m[13] == 20 && t.m[14] == 30);
    CHECK(t.m[3] == 0 && t.m[7] == 0 && t.m[11] == 0);
    for (i = 0; i < 16; i++) CHECK(zero.m[i] == 0.0);
}

/* Every function with every pointer argument NULL in turn. */
static void test_null_arguments(void) {
    PickcubeMeshId mesh = 0;
    PickcubeObjectId object = 0;
    PickcubeScene *scene = pc_quad_scene(&mesh, &object);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeMeshDesc md = pc_quad_desc();
    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    PickcubeTransform t = pickcube_transform_identity();
    PickcubeRay ray;
    PickcubeHit hit;
    PickcubeCursorStats stats;
    size_t count = 0;
    PickcubeMeshId mesh_out = 0;
    PickcubeObjectId object_out = 0;
    PickcubeVec3d p = pc_vec(0.5, 0.5, 0.05);
    ray.origin = pc_vec(0.5, 0.5, 1);
    ray.direction = pc_vec(0, 0, -1);
    ray.max_distance = INFINITY;

    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_scene_create: out is NULL",
                pickcube_scene_create(NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_scene_commit: scene is NULL",
                pickcube_scene_commit(NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_scene_add_mesh(NULL, &md, &mesh_out));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "desc is NULL",
                pickcube_scene_add_mesh(scene, NULL, &mesh_out));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "out is NULL",
                pickcube_scene_add_mesh(scene, &md, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_scene_remove_mesh(NULL, mesh));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_scene_add_object(NULL, mesh, &t, 0, &object_out));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_scene_add_object: out is NULL",
                pickcube_scene_add_object(scene, mesh, &t, 0, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_object_set_transform(NULL, object, &t));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "transform is NULL",
                pickcube_object_set_transform(scene, object, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_object_set_mask(NULL, object, 1));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_object_set_user_data(NULL, object, 1));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_scene_remove_object(NULL, object));

    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "desc is NULL",
                pickcube_cursor_create(NULL, &cursor));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_create: out is NULL",
                pickcube_cursor_create(&cd, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "cursor is NULL",
                pickcube_cursor_set_desc(NULL, &cd));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "desc is NULL",
                pickcube_cursor_set_desc(cursor, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "cursor is NULL", pickcube_cursor_reset(NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "cursor is NULL",
                pickcube_cursor_stats(NULL, &stats));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "out is NULL", pickcube_cursor_stats(cursor, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "cursor is NULL",
                pickcube_cursor_pick(NULL, scene, p, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_cursor_pick(cursor, NULL, p, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_pick: out is NULL",
                pickcube_cursor_pick(cursor, scene, p, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "cursor is NULL",
                pickcube_cursor_pick_ray(NULL, scene, &ray, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_cursor_pick_ray(cursor, NULL, &ray, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "ray is NULL",
                pickcube_cursor_pick_ray(cursor, scene, NULL, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "out is NULL",
                pickcube_cursor_pick_ray(cursor, scene, &ray, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_raycast: cursor is NULL",
                pickcube_cursor_raycast(NULL, scene, &ray, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_cursor_raycast(cursor, NULL, &ray, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "ray is NULL",
                pickcube_cursor_raycast(cursor, scene, NULL, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "out is NULL",
                pickcube_cursor_raycast(cursor, scene, &ray, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "cursor is NULL",
                pickcube_cursor_pick_all(NULL, scene, p, &hit, 1, &count));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "scene is NULL",
                pickcube_cursor_pick_all(cursor, NULL, p, &hit, 1, &count));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "hits is NULL but capacity = 3",
                pickcube_cursor_pick_all(cursor, scene, p, NULL, 3, &count));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "count is NULL",
                pickcube_cursor_pick_all(cursor, scene, p, &hit, 1, NULL));

    /* Nothing was added by the rejected calls; the release functions accept NULL. */
    CHECK(mesh_out == 0 && object_out == 0);
    pickcube_scene_release(NULL);
    pickcube_cursor_release(NULL);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* A scene pointer passed as a cursor (as a C# IntPtr might be) is detected. */
static void test_wrong_handle_type(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit;
    PickcubeVec3d p = pc_vec(0.5, 0.5, 0.05);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is not a live PickcubeCursor",
                pickcube_cursor_pick((PickcubeCursor *)(void *)scene, scene, p, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is not a live PickcubeScene",
                pickcube_cursor_pick(cursor, (const PickcubeScene *)(void *)cursor, p, &hit));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is not a live PickcubeScene",
                pickcube_scene_commit((PickcubeScene *)(void *)cursor));
    CHECK_OK(pickcube_cursor_pick(cursor, scene, p, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static char other_thread_message[256];

static void *fail_on_other_thread(void *arg) {
    (void)arg;
    if (pickcube_scene_commit(NULL) == PICKCUBE_ERROR_NULL_ARGUMENT) {
        strncpy(other_thread_message, pickcube_last_error_message(),
                sizeof other_thread_message - 1);
    }
    return NULL;
}

static void test_error_message_is_thread_local(void) {
    pthread_t thread;
    const char *mine;
    CHECK_STATUS(PICKCUBE_ERROR_NULL_ARGUMENT, pickcube_cursor_reset(NULL));
    CHECK(pthread_create(&thread, NULL, fail_on_other_thread, NULL) == 0);
    CHECK(pthread_join(thread, NULL) == 0);
    mine = pickcube_last_error_message();
    CHECK(strstr(mine, "pickcube_cursor_reset") != NULL);
    CHECK(strstr(other_thread_message, "pickcube_scene_commit: scene is NULL") != NULL);
    /* Successful calls leave the message alone; it never becomes NULL. */
    CHECK(pickcube_version() == PICKCUBE_VERSION);
    CHECK(strstr(pickcube_last_error_message(), "pickcube_cursor_reset") != NULL);
}

static void *fresh_thread_message(void *arg) {
    const char *m = pickcube_last_error_message();
    *(int *)arg = (m != NULL && m[0] == '\0');
    return NULL;
}

static void test_error_message_empty_on_fresh_thread(void) {
    pthread_t thread;
    int empty = 0;
    CHECK(pthread_create(&thread, NULL, fresh_thread_message, &empty) == 0);
    CHECK(pthread_join(thread, NULL) == 0);
    CHECK(empty);
}

int main(void) {
    printf("test_api\n");
    RUN(test_version);
    RUN(test_status_strings);
    RUN(test_constants);
    RUN(test_layout_query);
    RUN(test_defaults);
    RUN(test_transform_from_row_major);
    RUN(test_null_arguments);
    RUN(test_wrong_handle_type);
    RUN(test_error_message_is_thread_local);
    RUN(test_error_message_empty_on_fresh_thread);
    return pc_finish("test_api");
}
