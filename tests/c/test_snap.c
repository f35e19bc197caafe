/* Conformance: snapping through the C ABI (pickcube_snap_desc_default, pickcube_cursor_snap,
 * pickcube_cursor_snap_ray, pickcube_cursor_snap_candidates, special points, exact circles)
 * and the cursor options of PickcubeCursorDesc (coherence, stickiness), with hand-computed
 * results on small scenes and every class of bad input. */
#include "pc_test.h"

#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define PC_STATIC_ASSERT(cond, msg) _Static_assert(cond, #msg)
#else
#define PC_STATIC_ASSERT(cond, msg) typedef char pc_static_assert_##msg[(cond) ? 1 : -1]
#endif

/* The ABI layout table of the snapping structs (the Rust side asserts the same numbers). */
PC_STATIC_ASSERT(sizeof(PickcubeSnapDesc) == 376, snap_desc_size);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, modes) == 4, snap_desc_modes);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, priority) == 8, snap_desc_priority);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, tolerance) == 64, snap_desc_tolerance);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, tolerance_unit) == 72, snap_desc_unit);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, view_projection) == 80, snap_desc_vp);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, viewport) == 208, snap_desc_viewport);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, reference) == 232, snap_desc_reference);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, plane_origin) == 256, snap_desc_plane);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, grid_spacing) == 328, snap_desc_grid);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, polar_step_degrees) == 344, snap_desc_polar);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, hysteresis) == 352, snap_desc_hysteresis);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, object_mask) == 364, snap_desc_mask);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, constrain) == 368, snap_desc_constrain);
PC_STATIC_ASSERT(offsetof(PickcubeSnapDesc, reserved) == 372, snap_desc_reserved);
PC_STATIC_ASSERT(sizeof(PickcubeSnap) == 480, snap_size);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, point) == 8, snap_point);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, hits) == 48, snap_hits);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, guide_kind) == 256, snap_guide_kind);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, guide_radius) == 360, snap_guide_radius);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, tolerance) == 392, snap_tolerance);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, constraint) == 400, snap_constraint);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, unconstrained_point) == 408, snap_unconstrained);
PC_STATIC_ASSERT(offsetof(PickcubeSnap, constraint_to) == 456, snap_constraint_to);
PC_STATIC_ASSERT(sizeof(PickcubeSnapCandidate) == 376, candidate_size);
PC_STATIC_ASSERT(offsetof(PickcubeSnapCandidate, winner) == 260, candidate_winner);
PC_STATIC_ASSERT(offsetof(PickcubeSnapCandidate, sticky) == 264, candidate_sticky);
PC_STATIC_ASSERT(offsetof(PickcubeSnapCandidate, guide_radius) == 368, candidate_radius);
PC_STATIC_ASSERT(sizeof(PickcubeEdgeCircle) == 64, edge_circle_size);
PC_STATIC_ASSERT(offsetof(PickcubeEdgeCircle, radius) == 56, edge_circle_radius);
PC_STATIC_ASSERT(sizeof(PickcubeCursorDesc) == 80, cursor_desc_size);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, coherence) == 64, cursor_desc_coherence);
PC_STATIC_ASSERT(offsetof(PickcubeCursorDesc, stickiness) == 72, cursor_desc_stickiness);

#define EPS 1e-9

/* ------------------------------------------------------------------ helpers */

static PickcubeScene *scene_with(const PickcubeMeshDesc *desc, uint64_t user_data,
                                 PickcubeMeshId *mesh_out, PickcubeObjectId *object_out) {
    PickcubeScene *scene = NULL;
    PickcubeMeshId mesh = 0;
    PickcubeObjectId object = 0;
    CHECK_OK(pickcube_scene_create(&scene));
    CHECK_OK(pickcube_scene_add_mesh(scene, desc, &mesh));
    CHECK_OK(pickcube_scene_add_object(scene, mesh, NULL, user_data, &object));
    CHECK_OK(pickcube_scene_commit(scene));
    if (mesh_out) *mesh_out = mesh;
    if (object_out) *object_out = object;
    return scene;
}

/* A wire mesh: `edge_count` two-point polylines over `positions` (pairs 0-1, 2-3, ...). */
static PickcubeScene *wire_scene(const float *positions, size_t position_count,
                                 const uint32_t *offsets, const uint32_t *indices,
                                 size_t edge_count, PickcubeMeshId *mesh, PickcubeObjectId *object) {
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    d.positions_f32 = positions;
    d.position_count = position_count;
    d.edge_offsets = offsets;
    d.edge_count = edge_count;
    d.edge_indices = indices;
    d.edge_index_count = offsets[edge_count];
    return scene_with(&d, 9, mesh, object);
}

static PickcubeSnapDesc snap_desc(double tolerance) {
    PickcubeSnapDesc d = pickcube_snap_desc_default();
    d.tolerance = tolerance;
    return d;
}

static PickcubeSnap snap_at(PickcubeCursor *cursor, const PickcubeScene *scene, double x,
                            double y, double z, const PickcubeSnapDesc *desc) {
    PickcubeSnap s;
    memset(&s, 0xAB, sizeof s);
    CHECK_OK(pickcube_cursor_snap(cursor, scene, pc_vec(x, y, z), desc, &s));
    return s;
}

static int all_zero(const void *p, size_t n) {
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++)
        if (b[i] != 0) return 0;
    return 1;
}

static PickcubeCursor *cursor_with(double pick_distance, uint32_t coherence, double stickiness) {
    PickcubeCursorDesc d = pickcube_cursor_desc_default();
    PickcubeCursor *cursor = NULL;
    d.pick_distance = pick_distance;
    d.coherence = coherence;
    d.stickiness = stickiness;
    CHECK_OK(pickcube_cursor_create(&d, &cursor));
    return cursor;
}

/* ------------------------------------------------------------------ layout and defaults */

#define LAYOUT_FIELD(id, type, index, field)                                                 \
    CHECK_EQ_U64(pickcube_struct_field_offset(id, index), offsetof(type, field))

static void test_layout_query(void) {
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_SNAP_DESC), sizeof(PickcubeSnapDesc));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_SNAP), sizeof(PickcubeSnap));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_SNAP_CANDIDATE),
                 sizeof(PickcubeSnapCandidate));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_EDGE_CIRCLE), sizeof(PickcubeEdgeCircle));
    CHECK_EQ_U64(pickcube_struct_size(PICKCUBE_STRUCT_CURSOR_DESC), sizeof(PickcubeCursorDesc));
    CHECK_EQ_U64(pickcube_struct_size(13), 0);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_SNAP_DESC), 21);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_SNAP), 21);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_SNAP_CANDIDATE), 16);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_EDGE_CIRCLE), 5);
    CHECK_EQ_U64(pickcube_struct_field_count(PICKCUBE_STRUCT_CURSOR_DESC), 11);

    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 0, struct_size);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 1, modes);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 2, priority);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 3, tolerance);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 4, tolerance_unit);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 5, has_camera);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 6, view_projection);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 7, viewport);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 8, has_reference);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 9, has_working_plane);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 10, reference);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 11, plane_origin);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 12, plane_normal);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 13, plane_u_axis);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 14, grid_spacing);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 15, polar_step_degrees);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 16, hysteresis);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 17, apparent_intersections);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 18, object_mask);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 19, constrain);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_DESC, PickcubeSnapDesc, 20, reserved);

    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 0, mode);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 1, index);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 2, point);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 3, distance);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 4, rule);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 5, hit_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 6, hits);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 7, guide_kind);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 8, candidate_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 9, guide_from);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 10, guide_to);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 11, guide_centre);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 12, guide_normal);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 13, guide_radius);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 14, cursor);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 15, tolerance);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 16, constraint);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 17, constraint_index);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 18, unconstrained_point);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 19, constraint_from);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP, PickcubeSnap, 20, constraint_to);

    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 0, mode);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 1, index);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 2, point);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 3, distance);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 4, rule);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 5, hit_count);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 6, hits);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 7, guide_kind);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 8, winner);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 9, sticky);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 10, reserved);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 11, guide_from);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 12, guide_to);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 13, guide_centre);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 14, guide_normal);
    LAYOUT_FIELD(PICKCUBE_STRUCT_SNAP_CANDIDATE, PickcubeSnapCandidate, 15, guide_radius);

    LAYOUT_FIELD(PICKCUBE_STRUCT_EDGE_CIRCLE, PickcubeEdgeCircle, 0, edge);
    LAYOUT_FIELD(PICKCUBE_STRUCT_EDGE_CIRCLE, PickcubeEdgeCircle, 1, reserved);
    LAYOUT_FIELD(PICKCUBE_STRUCT_EDGE_CIRCLE, PickcubeEdgeCircle, 2, centre);
    LAYOUT_FIELD(PICKCUBE_STRUCT_EDGE_CIRCLE, PickcubeEdgeCircle, 3, normal);
    LAYOUT_FIELD(PICKCUBE_STRUCT_EDGE_CIRCLE, PickcubeEdgeCircle, 4, radius);

    CHECK(pickcube_struct_field_offset(PICKCUBE_STRUCT_SNAP_DESC, 21) == SIZE_MAX);
    CHECK(pickcube_struct_field_offset(PICKCUBE_STRUCT_SNAP, 21) == SIZE_MAX);
    CHECK(pickcube_struct_field_offset(PICKCUBE_STRUCT_EDGE_CIRCLE, 5) == SIZE_MAX);
}

static void test_constants_and_defaults(void) {
    PickcubeSnapDesc d = pickcube_snap_desc_default();
    PickcubeCursorDesc c = pickcube_cursor_desc_default();
    int i;
    CHECK(PICKCUBE_SNAP_NONE == 0 && PICKCUBE_SNAP_ENDPOINT == 1 && PICKCUBE_SNAP_MIDPOINT == 2 &&
          PICKCUBE_SNAP_CENTER == 4 && PICKCUBE_SNAP_ANGLE == 8 &&
          PICKCUBE_SNAP_INTERSECTION == 16 && PICKCUBE_SNAP_PERPENDICULAR == 32 &&
          PICKCUBE_SNAP_EXTENSION == 64 && PICKCUBE_SNAP_PARALLEL == 128 &&
          PICKCUBE_SNAP_NEAR_EDGE == 256 && PICKCUBE_SNAP_NEAR_FACE == 512 &&
          PICKCUBE_SNAP_GRID == 1024 && PICKCUBE_SNAP_SPECIAL == 2048 &&
          PICKCUBE_SNAP_ORTHO == 4096 && PICKCUBE_SNAP_POLAR == 8192 &&
          PICKCUBE_SNAP_ALL == 0x3FFF && PICKCUBE_SNAP_MODE_COUNT == 14);
    CHECK(PICKCUBE_TOLERANCE_WORLD == 0 && PICKCUBE_TOLERANCE_PIXELS == 1);
    CHECK(PICKCUBE_SNAP_GUIDE_NONE == 0 && PICKCUBE_SNAP_GUIDE_LINE == 1 &&
          PICKCUBE_SNAP_GUIDE_CIRCLE == 2);
    CHECK(PICKCUBE_SNAP_RULE_ONLY_CANDIDATE == 0 && PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR == 1 &&
          PICKCUBE_SNAP_RULE_PRIORITY == 2 && PICKCUBE_SNAP_RULE_DISTANCE == 3 &&
          PICKCUBE_SNAP_RULE_HYSTERESIS == 4 && PICKCUBE_SNAP_RULE_TIE_BREAK == 5);

    CHECK(d.struct_size == sizeof(PickcubeSnapDesc));
    CHECK(d.modes == PICKCUBE_SNAP_ALL);
    for (i = 0; i < PICKCUBE_SNAP_MODE_COUNT; i++) CHECK(d.priority[i] == 0);
    CHECK(d.tolerance == 0.01);
    CHECK(d.tolerance_unit == PICKCUBE_TOLERANCE_WORLD);
    CHECK(d.has_camera == 0 && d.has_reference == 0 && d.has_working_plane == 0);
    for (i = 0; i < 16; i++) CHECK(d.view_projection[i] == (i % 5 == 0 ? 1.0 : 0.0));
    CHECK(d.plane_normal.z == 1 && d.plane_u_axis.x == 1);
    CHECK(d.grid_spacing[0] == 0 && d.grid_spacing[1] == 0);
    CHECK(d.polar_step_degrees == 45);
    CHECK(d.hysteresis == 0);
    CHECK(d.apparent_intersections == 1);
    CHECK(d.object_mask == 0xFFFFFFFFu);
    CHECK(d.constrain == 0 && d.reserved == 0);

    CHECK(c.struct_size == sizeof(PickcubeCursorDesc));
    CHECK(c.coherence == 1);
    CHECK(c.reserved2 == 0);
    CHECK(c.stickiness == 0);
}

/* ------------------------------------------------------------------ hand-computed snaps */

/* The unit square [0,1]^2 at z = 0 (one face, four boundary edges, four corners), tolerance
 * 0.1, every mode, no reference: endpoint at a corner, midpoint over the nearer edge point,
 * centre of the face. */
static void test_square(void) {
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeScene *scene = pc_quad_scene(&mesh, &object);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnap s;

    /* Corner (1,1,0): the vertex wins over the nearer edge and face points. */
    s = snap_at(cursor, scene, 0.97, 0.96, 0.02, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_VEC(s.point, 1, 1, 0, EPS);
    CHECK_NEAR(s.distance, sqrt(0.03 * 0.03 + 0.04 * 0.04 + 0.02 * 0.02), EPS);
    CHECK(s.hit_count == 1);
    CHECK(s.hits[0].kind == PICKCUBE_ENTITY_VERTEX);
    CHECK(s.hits[0].element == 2);
    CHECK(s.hits[0].object_id == object && s.hits[0].mesh_id == mesh);
    CHECK(s.hits[0].user_data == 7);
    CHECK(all_zero(&s.hits[1], sizeof s.hits[1]));
    CHECK(s.index == PICKCUBE_NO_INDEX);
    CHECK(s.guide_kind == PICKCUBE_SNAP_GUIDE_NONE);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR || s.rule == PICKCUBE_SNAP_RULE_PRIORITY);
    CHECK(s.candidate_count >= 3);
    CHECK_VEC(s.cursor, 0.97, 0.96, 0.02, EPS);
    CHECK_NEAR(s.tolerance, 0.1, EPS);

    /* Bottom edge: the midpoint (0.5,0,0) at 0.042 wins over the edge point (0.53,0,0) at 0.03
     * and the face point at 0 (FreeCAD: "midpoint must win over near"). */
    s = snap_at(cursor, scene, 0.53, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_MIDPOINT);
    CHECK_VEC(s.point, 0.5, 0, 0, EPS);
    CHECK_NEAR(s.distance, sqrt(0.03 * 0.03 * 2), EPS);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR);
    CHECK(s.hit_count == 1 && s.hits[0].kind == PICKCUBE_ENTITY_EDGE);
    CHECK_VEC(s.hits[0].point, 0.5, 0, 0, EPS);

    /* Near-edge alone when the precise modes are off. */
    d.modes = PICKCUBE_SNAP_NEAR_EDGE | PICKCUBE_SNAP_NEAR_FACE;
    s = snap_at(cursor, scene, 0.53, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_EDGE);
    CHECK_VEC(s.point, 0.53, 0, 0, EPS);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_PRIORITY);
    d.modes = PICKCUBE_SNAP_NEAR_FACE;
    s = snap_at(cursor, scene, 0.53, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_FACE);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_ONLY_CANDIDATE && s.candidate_count == 1);
    CHECK(s.hits[0].kind == PICKCUBE_ENTITY_FACE);
    CHECK_VEC(s.point, 0.53, 0.03, 0, EPS);
    d.modes = PICKCUBE_SNAP_ALL;

    /* Priority order: near-edge listed first still loses to the midpoint (precise over near);
     * midpoint after center changes nothing here. */
    d.priority[0] = PICKCUBE_SNAP_NEAR_EDGE;
    s = snap_at(cursor, scene, 0.53, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_MIDPOINT);
    memset(d.priority, 0, sizeof d.priority);

    /* Centre of the face: its centroid. */
    s = snap_at(cursor, scene, 0.52, 0.47, 0.03, &d);
    CHECK(s.mode == PICKCUBE_SNAP_CENTER);
    CHECK_VEC(s.point, 0.5, 0.5, 0, EPS);
    CHECK(s.hit_count == 1 && s.hits[0].kind == PICKCUBE_ENTITY_FACE);

    /* Nothing within the tolerance: OK with mode NONE and every field zero. */
    s = snap_at(cursor, scene, 3, 3, 3, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    CHECK(all_zero(&s, sizeof s));

    /* The object mask excludes the object; modes 0 snaps nothing. */
    d.object_mask = 0;
    s = snap_at(cursor, scene, 0.97, 0.96, 0.02, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    d.object_mask = 0xFFFFFFFFu;
    d.modes = PICKCUBE_SNAP_NONE;
    s = snap_at(cursor, scene, 0.97, 0.96, 0.02, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);

    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Two crossing wire segments: (0,0,0)-(3,3,0) and (0,2,0)-(3,-1,0) cross at (1,1,0); their
 * midpoints (1.5,1.5,0) and (1.5,0.5,0) are out of range. */
static void test_intersection(void) {
    static const float pos[12] = {0, 0, 0, 3, 3, 0, 0, 2, 0, 3, -1, 0};
    static const uint32_t offsets[3] = {0, 2, 4};
    static const uint32_t indices[4] = {0, 1, 2, 3};
    PickcubeScene *scene = wire_scene(pos, 4, offsets, indices, 2, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnap s = snap_at(cursor, scene, 1.03, 0.98, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_INTERSECTION);
    CHECK_VEC(s.point, 1, 1, 0, 1e-12);
    CHECK(s.index == 0); /* in 3D */
    CHECK(s.hit_count == 2);
    CHECK(s.hits[0].kind == PICKCUBE_ENTITY_EDGE && s.hits[1].kind == PICKCUBE_ENTITY_EDGE);
    CHECK(s.hits[0].element != s.hits[1].element);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR);

    /* Without the intersection mode the nearer edge point is what remains. */
    d.modes = PICKCUBE_SNAP_ALL & ~(uint32_t)PICKCUBE_SNAP_INTERSECTION;
    s = snap_at(cursor, scene, 1.03, 0.98, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_EDGE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* One wire segment (0,0,0)-(1,0,0). */
static const float SEGMENT[6] = {0, 0, 0, 1, 0, 0};
static const uint32_t SEGMENT_OFFSETS[2] = {0, 2};
static const uint32_t SEGMENT_INDICES[2] = {0, 1};

/* The foot of the perpendicular from the reference point (0.3,1,0) onto the segment is
 * (0.3,0,0); it beats the nearer edge point (precise over near) and the nearer ortho line
 * x = 0.3 through the reference (priority). */
static void test_perpendicular(void) {
    PickcubeScene *scene = wire_scene(SEGMENT, 2, SEGMENT_OFFSETS, SEGMENT_INDICES, 1, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.05);
    PickcubeSnap s;
    d.has_reference = 1;
    d.reference = pc_vec(0.3, 1, 0);
    s = snap_at(cursor, scene, 0.32, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_PERPENDICULAR);
    CHECK_VEC(s.point, 0.3, 0, 0, EPS);
    CHECK_NEAR(s.distance, sqrt(0.02 * 0.02 + 0.03 * 0.03), EPS);
    CHECK(s.guide_kind == PICKCUBE_SNAP_GUIDE_LINE);
    CHECK_VEC(s.guide_from, 0.3, 1, 0, EPS);
    CHECK_VEC(s.guide_to, 0.3, 0, 0, EPS);
    CHECK(s.hit_count == 1 && s.hits[0].kind == PICKCUBE_ENTITY_EDGE);
    CHECK_NEAR(s.hits[0].edge_parameter, 0.3, EPS);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_PRIORITY); /* ahead of ortho, also precise */

    /* Without perpendicular: ortho on the reference's y line, at (0.3, 0.03, 0). */
    d.modes = PICKCUBE_SNAP_ALL & ~(uint32_t)PICKCUBE_SNAP_PERPENDICULAR;
    s = snap_at(cursor, scene, 0.32, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ORTHO);
    CHECK_VEC(s.point, 0.3, 0.03, 0, EPS);
    CHECK(s.index == 1);
    CHECK(s.hit_count == 0);
    CHECK(s.guide_kind == PICKCUBE_SNAP_GUIDE_LINE);
    CHECK_VEC(s.guide_from, 0.3, 1, 0, EPS);

    /* Without a reference point none of these exist: the edge point remains. */
    d.modes = PICKCUBE_SNAP_ALL;
    d.has_reference = 0;
    s = snap_at(cursor, scene, 0.32, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_EDGE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Extension: after hovering the segment, a cursor beyond its end (1,0,0) snaps onto the
 * extended line; a cursor that never hovered it (or after a reset) does not. */
static void test_extension(void) {
    PickcubeScene *scene = wire_scene(SEGMENT, 2, SEGMENT_OFFSETS, SEGMENT_INDICES, 1, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnap s;

    s = snap_at(cursor, scene, 1.5, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE); /* not hovered yet */

    s = snap_at(cursor, scene, 0.5, 0.02, 0.0, &d); /* hover: the midpoint */
    CHECK(s.mode == PICKCUBE_SNAP_MIDPOINT);
    s = snap_at(cursor, scene, 1.5, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_EXTENSION);
    CHECK_VEC(s.point, 1.5, 0, 0, EPS);
    CHECK_NEAR(s.distance, 0.03, EPS);
    CHECK(s.index == 1); /* beyond the last point */
    CHECK(s.guide_kind == PICKCUBE_SNAP_GUIDE_LINE);
    CHECK_VEC(s.guide_from, 1, 0, 0, EPS);
    CHECK_VEC(s.guide_to, 1.5, 0, 0, EPS);
    CHECK(s.hit_count == 1 && s.hits[0].kind == PICKCUBE_ENTITY_EDGE);

    s = snap_at(cursor, scene, -0.4, -0.02, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_EXTENSION);
    CHECK_VEC(s.point, -0.4, 0, 0, EPS);
    CHECK(s.index == 0); /* before the first point */

    /* pickcube_cursor_reset forgets the hover history. */
    CHECK_OK(pickcube_cursor_reset(cursor));
    s = snap_at(cursor, scene, 1.5, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Grid on a working plane, reached by a ray that misses every object. */
static void test_ray_and_grid(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeRay ray;
    PickcubeSnap s;

    /* A ray down onto the square near its corner: placed on the face, snaps to the corner. */
    ray.origin = pc_vec(0.97, 0.97, 5);
    ray.direction = pc_vec(0, 0, -2);
    ray.max_distance = INFINITY;
    memset(&s, 0xAB, sizeof s);
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_VEC(s.point, 1, 1, 0, EPS);
    CHECK_VEC(s.cursor, 0.97, 0.97, 0, EPS);

    /* A ray that misses everything, no working plane: nothing. */
    ray.origin = pc_vec(3.04, 2.97, 5);
    memset(&s, 0xAB, sizeof s);
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_NONE && all_zero(&s, sizeof s));

    /* With the xy working plane and a 0.5 grid: placed on the plane, snaps to node (3,3,0). */
    d.has_working_plane = 1;
    d.grid_spacing[0] = 0.5;
    d.grid_spacing[1] = 0.5;
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_GRID);
    CHECK_VEC(s.point, 3, 3, 0, EPS);
    CHECK_VEC(s.cursor, 3.04, 2.97, 0, EPS);
    CHECK(s.hit_count == 0);

    /* A grid of spacing 0 is off. */
    d.grid_spacing[0] = 0;
    d.grid_spacing[1] = 0;
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_NONE);

    /* max_distance short of the surface: the ray places nothing. */
    d.has_working_plane = 0;
    ray.origin = pc_vec(0.97, 0.97, 5);
    ray.max_distance = 1;
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* A ray over a hole seen at 45 degrees: a flat annulus (inner radius 1, outer 2, 16
 * segments) at z = 1 over a floor square at z = 0. The ray passes through the hole's centre
 * and meets the floor 1.41 units behind it; the centre is under the mouse. */
static void test_ray_over_hole(void) {
    enum { N = 16 };
    float ring[4 * N * 3];
    uint32_t ring_tris[2 * N * 3];
    const float floor_xyz[] = {-5, -5, 0, 5, -5, 0, 5, 5, 0, -5, 5, 0};
    const uint32_t floor_tris[] = {0, 1, 2, 0, 2, 3};
    PickcubeScene *scene = NULL;
    PickcubeMeshDesc m;
    PickcubeMeshId ring_mesh = 0, floor_mesh = 0;
    PickcubeObjectId ring_object = 0, floor_object = 0;
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeRay ray;
    PickcubeSnap s;
    int i;
    for (i = 0; i < N; i++) {
        double a = 6.283185307179586 * i / N;
        ring[6 * i + 0] = (float)cos(a);
        ring[6 * i + 1] = (float)sin(a);
        ring[6 * i + 2] = 1;
        ring[6 * i + 3] = (float)(2 * cos(a));
        ring[6 * i + 4] = (float)(2 * sin(a));
        ring[6 * i + 5] = 1;
    }
    for (i = 0; i < N; i++) {
        uint32_t in_i = (uint32_t)(2 * i), out_i = in_i + 1;
        uint32_t in_j = (uint32_t)(2 * ((i + 1) % N)), out_j = in_j + 1;
        uint32_t *t = ring_tris + 6 * i;
        t[0] = in_i, t[1] = out_i, t[2] = out_j;
        t[3] = in_i, t[4] = out_j, t[5] = in_j;
    }
    CHECK_OK(pickcube_scene_create(&scene));
    m = pickcube_mesh_desc_default();
    m.positions_f32 = ring;
    m.position_count = 2 * N;
    m.triangles = ring_tris;
    m.triangle_index_count = 6 * N;
    CHECK_OK(pickcube_scene_add_mesh(scene, &m, &ring_mesh));
    m = pickcube_mesh_desc_default();
    m.positions_f32 = floor_xyz;
    m.position_count = 4;
    m.triangles = floor_tris;
    m.triangle_index_count = 6;
    CHECK_OK(pickcube_scene_add_mesh(scene, &m, &floor_mesh));
    CHECK_OK(pickcube_scene_add_object(scene, ring_mesh, NULL, 1, &ring_object));
    CHECK_OK(pickcube_scene_add_object(scene, floor_mesh, NULL, 2, &floor_object));
    CHECK_OK(pickcube_scene_commit(scene));

    /* Through the centre (0, 0, 1) onto the floor at (1, 0, 0): CENTER, on the ray. */
    ray.origin = pc_vec(-3, 0, 4);
    ray.direction = pc_vec(1, 0, -1);
    ray.max_distance = INFINITY;
    memset(&s, 0xAB, sizeof s);
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_CENTER);
    CHECK_VEC(s.point, 0, 0, 1, 1e-6);
    CHECK(s.distance < 1e-6);
    CHECK(s.hit_count == 1 && s.hits[0].object_id == ring_object && s.hits[0].user_data == 1);
    CHECK_VEC(s.cursor, 1, 0, 0, EPS);
    /* A point snap where the ray meets the floor sees only the floor. */
    s = snap_at(cursor, scene, 1, 0, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_FACE && s.hits[0].object_id == floor_object);

    /* CENTER off, the ray 0.03 inside the rim point (1, 0, 1): that rim point (0 degrees, or
     * the rim's end vertex if the loop starts there), 0.0212 from the ray. */
    d.modes = PICKCUBE_SNAP_ALL & ~(uint32_t)PICKCUBE_SNAP_CENTER;
    ray.origin = pc_vec(3.97, 0, 4);
    ray.direction = pc_vec(-1, 0, -1);
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_ANGLE || s.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_VEC(s.point, 1, 0, 1, 1e-6);
    CHECK_NEAR(s.distance, 0.03 / sqrt(2.0), 1e-6);
    CHECK_VEC(s.cursor, -0.03, 0, 0, 1e-9);
    /* Only the near modes: the rim edge, nearer the ray than the floor is (never). */
    d.modes = PICKCUBE_SNAP_NEAR_EDGE;
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_EDGE && s.hits[0].object_id == ring_object);
    CHECK(s.distance < 0.0213);
    CHECK_NEAR(s.point.z, 1, 1e-6);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* ORTHO and POLAR as constraints: the end (4, 2, 0) of an edge from (4, 0, 0) wins and is
 * projected onto the nearest ortho or polar line through the reference (2, 0.1, 0). */
static void test_constrain(void) {
    const float xyz[] = {4, 0, 0, 4, 2, 0};
    const uint32_t offsets[] = {0, 2}, indices[] = {0, 1};
    PickcubeScene *scene = wire_scene(xyz, 2, offsets, indices, 1, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnap s;
    unsigned char bytes[sizeof(PickcubeSnap)];
    size_t i;
    d.modes = PICKCUBE_SNAP_ENDPOINT | PICKCUBE_SNAP_ORTHO | PICKCUBE_SNAP_POLAR;
    d.has_reference = 1;
    d.reference = pc_vec(2, 0.1, 0);
    /* Off (the default): the end itself. */
    s = snap_at(cursor, scene, 4.03, 2.02, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.constraint == PICKCUBE_SNAP_NONE);
    CHECK_VEC(s.point, 4, 2, 0, 0);
    CHECK(s.constraint_index == 0);
    CHECK_VEC(s.unconstrained_point, 0, 0, 0, 0);
    CHECK_VEC(s.constraint_to, 0, 0, 0, 0);
    /* On: the 45 degree polar line (0.07 away) beats the x axis line (1.9 away). */
    d.constrain = 1;
    s = snap_at(cursor, scene, 4.03, 2.02, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.hit_count == 1);
    CHECK(s.constraint == PICKCUBE_SNAP_POLAR && s.constraint_index == 1);
    CHECK_VEC(s.point, 3.95, 2.05, 0, EPS);
    CHECK_VEC(s.unconstrained_point, 4, 2, 0, 0);
    CHECK_VEC(s.constraint_from, 2, 0.1, 0, 0);
    CHECK_VEC(s.constraint_to, 3.95, 2.05, 0, EPS);
    CHECK_NEAR(s.distance, sqrt(0.08 * 0.08 + 0.03 * 0.03), EPS);
    /* Ortho only: the x axis line through the reference. */
    d.modes = PICKCUBE_SNAP_ENDPOINT | PICKCUBE_SNAP_ORTHO;
    s = snap_at(cursor, scene, 4.03, 2.02, 0, &d);
    CHECK(s.constraint == PICKCUBE_SNAP_ORTHO && s.constraint_index == 0);
    CHECK_VEC(s.point, 4, 0.1, 0, EPS);
    /* The same through a ray onto the end. */
    {
        PickcubeRay ray;
        ray.origin = pc_vec(4.03, 2.02, 3);
        ray.direction = pc_vec(0, 0, -1);
        ray.max_distance = INFINITY;
        d.has_working_plane = 1;
        CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
        CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.constraint == PICKCUBE_SNAP_ORTHO);
        CHECK_VEC(s.point, 4, 0.1, 0, EPS);
        d.has_working_plane = 0;
    }
    /* No reference: nothing to constrain to. */
    d.has_reference = 0;
    s = snap_at(cursor, scene, 4.03, 2.02, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.constraint == PICKCUBE_SNAP_NONE);
    CHECK_VEC(s.point, 4, 2, 0, 0);

    /* A caller compiled with the older header (PickcubeSnapDesc of 368 bytes, PickcubeSnap of
     * 400): constrain lies past its desc and is ignored, and only 400 bytes of *out are
     * written. */
    d.has_reference = 1;
    d.struct_size = 368;
    memset(bytes, 0xAB, sizeof bytes);
    CHECK_OK(pickcube_cursor_snap(cursor, scene, pc_vec(4.03, 2.02, 0), &d,
                                  (PickcubeSnap *)(void *)bytes));
    memcpy(&s, bytes, 400);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_VEC(s.point, 4, 2, 0, 0);
    for (i = 400; i < sizeof bytes; i++) CHECK(bytes[i] == 0xAB);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Apparent intersections in the camera view: line A in z = 0 along x, line B one unit above
 * along y, seen from above (orthographic, looking down -z: 1 pixel = 0.02 world units). */
static void test_camera_apparent_intersection(void) {
    const float xyz[] = {0, 5, 0, 5, 5, 0, 2, 3, 1, 2, 6, 1};
    const uint32_t offsets[] = {0, 2, 4}, indices[] = {0, 1, 2, 3};
    PickcubeScene *scene = wire_scene(xyz, 4, offsets, indices, 2, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnap s;
    PickcubeRay ray;
    /* Without a camera: the nearest point of B. */
    s = snap_at(cursor, scene, 2.02, 5.03, 1.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_EDGE && s.hits[0].element == 1);
    /* With it: B hides A at (2, 5); the point is on B, the edge nearer the eye. */
    d.has_camera = 1;
    d.view_projection[0] = 0.1;
    d.view_projection[5] = 0.1;
    d.view_projection[10] = -0.1;
    d.viewport[0] = 1000;
    d.viewport[1] = 1000;
    s = snap_at(cursor, scene, 2.02, 5.03, 1.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_INTERSECTION && s.index == 3);
    CHECK_VEC(s.point, 2, 5, 1, EPS);
    CHECK(s.hit_count == 2 && s.hits[0].element == 1 && s.hits[1].element == 0);
    CHECK_VEC(s.hits[1].point, 2, 5, 0, EPS);
    /* The same in pixels (5 px = 0.1 world units). */
    d.tolerance = 5;
    d.tolerance_unit = PICKCUBE_TOLERANCE_PIXELS;
    s = snap_at(cursor, scene, 2.02, 5.03, 1.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_INTERSECTION && s.index == 3);
    CHECK_NEAR(s.tolerance, 0.1, 1e-12);
    /* A view ray straight down at the crossing. */
    ray.origin = pc_vec(2.01, 5.01, 10);
    ray.direction = pc_vec(0, 0, -1);
    ray.max_distance = INFINITY;
    CHECK_OK(pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    CHECK(s.mode == PICKCUBE_SNAP_INTERSECTION && s.index == 3);
    CHECK_VEC(s.point, 2, 5, 1, EPS);
    /* Apparent intersections off: only the edge. */
    d.apparent_intersections = 0;
    s = snap_at(cursor, scene, 2.02, 5.03, 1.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_EDGE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Snapping reuses the cursor's coherence cache: a path hovering above the square (grid snaps
 * only) and down to its corner gives identical snaps with coherence on and off; the cursor
 * with coherence on counts cache hits. */
static void test_snap_neutral_zone(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *on = cursor_with(0.05, 1, 0);
    PickcubeCursor *off = cursor_with(0.05, 0, 0);
    PickcubeCursorStats son, soff;
    PickcubeSnapDesc d = snap_desc(0.05);
    PickcubeSnap a, b;
    int i, same = 1;
    d.has_working_plane = 1;
    d.plane_origin = pc_vec(0, 0, 0.5);
    d.grid_spacing[0] = 0.25;
    d.grid_spacing[1] = 0.25;
    for (i = 0; i < 200; i++) {
        double t = i / 199.0;
        double z = 0.5 * (1 - t * t * t * t);
        a = snap_at(on, scene, 0.2 + 0.78 * t, 0.3 + 0.68 * t, z, &d);
        b = snap_at(off, scene, 0.2 + 0.78 * t, 0.3 + 0.68 * t, z, &d);
        if (memcmp(&a, &b, sizeof a) != 0) same = 0;
    }
    CHECK(same);
    CHECK(a.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_VEC(a.point, 1, 1, 0, EPS);
    CHECK_OK(pickcube_cursor_stats(on, &son));
    CHECK_OK(pickcube_cursor_stats(off, &soff));
    CHECK_EQ_U64(son.picks, 200);
    CHECK(son.cache_hits > 50);
    CHECK(soff.cache_hits == 0);
    pickcube_cursor_release(on);
    pickcube_cursor_release(off);
    pickcube_scene_release(scene);
}

/* Pixel tolerance: with the identity view-projection and a 200 x 200 viewport a pixel is
 * 0.01 world units at any depth. */
static void test_pixel_tolerance(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(5);
    PickcubeSnap s;
    PickcubeStatus status;
    d.tolerance_unit = PICKCUBE_TOLERANCE_PIXELS;
    d.has_camera = 1;
    d.viewport[0] = 200;
    d.viewport[1] = 200;
    s = snap_at(cursor, scene, 0.975, 0.975, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_NEAR(s.tolerance, 0.05, 1e-12);
    d.tolerance = 2;
    s = snap_at(cursor, scene, 0.975, 0.975, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_FACE);
    CHECK_NEAR(s.tolerance, 0.02, 1e-12);

    /* Behind the camera (clip w = -1): the snap fails, out untouched. */
    d.view_projection[15] = -1;
    memset(&s, 0xAB, sizeof s);
    status = pickcube_cursor_snap(cursor, scene, pc_vec(0.5, 0.5, 0), &d, &s);
    CHECK(status == PICKCUBE_ERROR_INVALID_ARGUMENT);
    CHECK_MESSAGE("pickcube_cursor_snap: ");
    CHECK_MESSAGE("behind the camera");
    CHECK(s.mode == 0xABABABABu);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Hysteresis: two points 0.1 apart, tolerance 0.08, hysteresis 0.5 (margin 0.04). */
static void test_hysteresis(void) {
    static const float pts[6] = {0, 0, 0, 0.1f, 0, 0};
    PickcubeMeshDesc md = pickcube_mesh_desc_default();
    PickcubeScene *scene;
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeCursor *plain = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.08);
    PickcubeSnap s;
    PickcubeSnapCandidate c[8];
    size_t count = 0;
    md.positions_f32 = pts;
    md.position_count = 2;
    scene = scene_with(&md, 1, NULL, NULL);
    d.hysteresis = 0.5;

    s = snap_at(cursor, scene, 0.04, 0, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.hits[0].element == 0);
    /* Nearer to point 1 now, but point 0 keeps the snap: 0.06 - 0.04 < 0.04. */
    s = snap_at(cursor, scene, 0.06, 0, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.hits[0].element == 0);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_HYSTERESIS);
    /* The candidate list explains it: the winner is the sticky one. */
    CHECK_OK(pickcube_cursor_snap_candidates(cursor, scene, pc_vec(0.06, 0, 0), &d, c, 8,
                                             &count));
    CHECK(count == 2);
    CHECK(c[0].winner == 1 && c[0].sticky == 1 && c[0].hits[0].element == 0);
    CHECK(c[0].rule == PICKCUBE_SNAP_RULE_HYSTERESIS);
    CHECK(c[1].winner == 0 && c[1].sticky == 0 && c[1].hits[0].element == 1);
    CHECK(c[1].rule == PICKCUBE_SNAP_RULE_HYSTERESIS);
    /* A cursor without the history snaps to the nearer point. */
    s = snap_at(plain, scene, 0.06, 0, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.hits[0].element == 1);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_DISTANCE);
    /* Far enough: 0.09 - 0.04 = 0.05 > 0.01. */
    s = snap_at(cursor, scene, 0.09, 0, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT && s.hits[0].element == 1);
    CHECK(s.rule == PICKCUBE_SNAP_RULE_DISTANCE);
    /* Hysteresis 0: plain distance. */
    d.hysteresis = 0;
    s = snap_at(cursor, scene, 0.04, 0, 0, &d);
    s = snap_at(cursor, scene, 0.06, 0, 0, &d);
    CHECK(s.hits[0].element == 1);
    pickcube_cursor_release(plain);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* The candidate list of the midpoint case, the two-call idiom and a buffer too small. */
static void test_candidates(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnapCandidate c[16];
    PickcubeSnap s;
    size_t count = 12345, needed, i;
    int near_seen = 0;

    CHECK_OK(pickcube_cursor_snap_candidates(cursor, scene, pc_vec(0.53, 0.03, 0), &d, NULL, 0,
                                             &count));
    needed = count;
    CHECK(needed >= 3 && needed <= 16);

    memset(c, 0xAB, sizeof c);
    count = 0;
    CHECK_FAILS(PICKCUBE_ERROR_BUFFER_TOO_SMALL, "capacity = 1",
                pickcube_cursor_snap_candidates(cursor, scene, pc_vec(0.53, 0.03, 0), &d, c, 1,
                                                &count));
    CHECK(count == needed);
    CHECK(c[0].mode == PICKCUBE_SNAP_MIDPOINT && c[0].winner == 1);
    CHECK(c[1].mode == 0xABABABABu); /* nothing past the capacity */

    memset(c, 0xAB, sizeof c);
    CHECK_OK(pickcube_cursor_snap_candidates(cursor, scene, pc_vec(0.53, 0.03, 0), &d, c, 16,
                                             &count));
    CHECK(count == needed);
    CHECK(c[0].mode == PICKCUBE_SNAP_MIDPOINT);
    CHECK_VEC(c[0].point, 0.5, 0, 0, EPS);
    CHECK(c[0].winner == 1 && c[0].sticky == 0 && c[0].reserved == 0);
    CHECK(c[0].rule == PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR);
    for (i = 1; i < count; i++) {
        CHECK(c[i].winner == 0);
        CHECK(c[i].distance <= 0.1 + EPS);
        if (c[i].mode == PICKCUBE_SNAP_NEAR_EDGE || c[i].mode == PICKCUBE_SNAP_NEAR_FACE) {
            near_seen = 1;
            CHECK(c[i].rule == PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR);
        } else {
            /* A precise candidate behind the winner: it can only follow the near ones. */
            CHECK(!near_seen);
        }
    }
    CHECK(near_seen);
    CHECK(c[needed - 1].mode == PICKCUBE_SNAP_NEAR_FACE);
    CHECK_NEAR(c[needed - 1].distance, 0, EPS);
    CHECK(c[needed - 1].mode != 0xABABABABu && (needed == 16 || c[needed].mode == 0xABABABABu));

    /* The snap at the same place is the first candidate and reports the same count. */
    s = snap_at(cursor, scene, 0.53, 0.03, 0, &d);
    CHECK(s.mode == c[0].mode && s.candidate_count == needed);
    CHECK(s.point.x == c[0].point.x && s.point.y == c[0].point.y && s.point.z == c[0].point.z);

    /* No candidate: count 0, OK. */
    CHECK_OK(pickcube_cursor_snap_candidates(cursor, scene, pc_vec(5, 5, 5), &d, c, 16, &count));
    CHECK(count == 0);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Special points per object, moving with the object's transform. */
static void test_special_points(void) {
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeScene *scene = pc_quad_scene(&mesh, &object);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.05);
    PickcubeVec3d points[2];
    PickcubeTransform t = pc_translation(10, 0, 0);
    PickcubeSnap s;
    points[0] = pc_vec(0.25, 0.25, 0);
    points[1] = pc_vec(0.75, 0.25, 0);

    s = snap_at(cursor, scene, 0.27, 0.26, 0.01, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_FACE);
    CHECK_OK(pickcube_cursor_set_special_points(cursor, object, points, 2));
    s = snap_at(cursor, scene, 0.27, 0.26, 0.01, &d);
    CHECK(s.mode == PICKCUBE_SNAP_SPECIAL);
    CHECK_VEC(s.point, 0.25, 0.25, 0, EPS);
    CHECK(s.index == 0);
    CHECK(s.hit_count == 1 && s.hits[0].kind == PICKCUBE_ENTITY_VERTEX);
    CHECK(s.hits[0].element == PICKCUBE_NO_INDEX && s.hits[0].object_id == object);
    s = snap_at(cursor, scene, 0.74, 0.24, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_SPECIAL && s.index == 1);

    /* The points move with the object. */
    CHECK_OK(pickcube_object_set_transform(scene, object, &t));
    CHECK_OK(pickcube_scene_commit(scene));
    s = snap_at(cursor, scene, 10.27, 0.26, 0.01, &d);
    CHECK(s.mode == PICKCUBE_SNAP_SPECIAL);
    CHECK_VEC(s.point, 10.25, 0.25, 0, EPS);

    /* A rejected call keeps the old points; reset keeps them; count 0 removes them. */
    points[1].y = NAN;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_set_special_points: points[1]",
                pickcube_cursor_set_special_points(cursor, object, points, 2));
    CHECK_OK(pickcube_cursor_reset(cursor));
    s = snap_at(cursor, scene, 10.27, 0.26, 0.01, &d);
    CHECK(s.mode == PICKCUBE_SNAP_SPECIAL);
    CHECK_OK(pickcube_cursor_set_special_points(cursor, object, NULL, 0));
    s = snap_at(cursor, scene, 10.27, 0.26, 0.01, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NEAR_FACE);

    /* An id that is no object of the scene is never met. */
    CHECK_OK(pickcube_cursor_set_special_points(cursor, mesh, points, 1));
    s = snap_at(cursor, scene, 0.27, 0.26, 0.01, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Exact circle data: a straight two-point wire (1,0,0)-(0,1,0) declared a quarter circle of
 * radius 1 about the origin gets a centre snap at the origin. */
static void test_edge_circles(void) {
    static const float pos[6] = {1, 0, 0, 0, 1, 0};
    PickcubeMeshId mesh;
    PickcubeScene *scene = wire_scene(pos, 2, SEGMENT_OFFSETS, SEGMENT_INDICES, 1, &mesh, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeEdgeCircle circle;
    PickcubeSnap s;
    memset(&circle, 0, sizeof circle);
    circle.edge = 0;
    circle.centre = pc_vec(0, 0, 0);
    circle.normal = pc_vec(0, 0, 3);
    circle.radius = 1;

    s = snap_at(cursor, scene, 0.02, 0.01, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    CHECK_OK(pickcube_cursor_set_edge_circles(cursor, mesh, &circle, 1));
    s = snap_at(cursor, scene, 0.02, 0.01, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_CENTER);
    CHECK_VEC(s.point, 0, 0, 0, EPS);
    CHECK(s.guide_kind == PICKCUBE_SNAP_GUIDE_CIRCLE);
    CHECK_VEC(s.guide_centre, 0, 0, 0, EPS);
    CHECK_VEC(s.guide_normal, 0, 0, 1, EPS);
    CHECK_NEAR(s.guide_radius, 1, EPS);
    CHECK(s.hit_count == 1 && s.hits[0].kind == PICKCUBE_ENTITY_EDGE);

    /* Rejected data changes nothing; count 0 removes it. */
    circle.radius = 0;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_set_edge_circles: circles[0]",
                pickcube_cursor_set_edge_circles(cursor, mesh, &circle, 1));
    s = snap_at(cursor, scene, 0.02, 0.01, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_CENTER);
    CHECK_OK(pickcube_cursor_set_edge_circles(cursor, mesh, NULL, 0));
    s = snap_at(cursor, scene, 0.02, 0.01, 0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* ------------------------------------------------------------------ cursor options */

/* Two parallel wires y = 0 (edge 0) and y = 0.1 (edge 1), x in [0, 1]; pick distance 0.08,
 * stickiness 1.5 (reach 0.12). */
static void test_stickiness_rule(void) {
    static const float pos[12] = {0, 0, 0, 1, 0, 0, 0, 0.1f, 0, 1, 0.1f, 0};
    static const uint32_t offsets[3] = {0, 2, 4};
    static const uint32_t indices[4] = {0, 1, 2, 3};
    PickcubeScene *scene = wire_scene(pos, 4, offsets, indices, 2, NULL, NULL);
    PickcubeCursor *sticky = cursor_with(0.08, 1, 1.5);
    PickcubeCursor *plain = cursor_with(0.08, 1, 0);
    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    PickcubeHit hit;
    const double y1 = (double)0.1f;

    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.03, 0), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE && hit.element == 0);
    /* Nearer to edge 1, but edge 0 is within 1.5 * 0.08: kept, recomputed. */
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.06, 0), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE && hit.element == 0);
    CHECK_VEC(hit.point, 0.5, 0, 0, EPS);
    CHECK_NEAR(hit.distance, 0.06, EPS);
    CHECK_OK(pickcube_cursor_pick(plain, scene, pc_vec(0.5, 0.06, 0), &hit));
    CHECK(hit.element == 1);
    /* Outside the pick region (0.095 > 0.08) but within the sticky reach (0.12). */
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.095, 0), &hit));
    CHECK(hit.element == 0);
    CHECK_NEAR(hit.distance, 0.095, EPS);
    /* Beyond the reach: the winner. */
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.13, 0), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE && hit.element == 1);
    CHECK_NEAR(hit.distance, 0.13 - y1, 1e-7);
    /* A vertex (higher priority) replaces the sticky edge at once. */
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.97, 0.08, 0), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 3);
    /* Back to edge 1, then toward edge 0: edge 1 sticks. */
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.08, 0), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE && hit.element == 1);
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.04, 0), &hit));
    CHECK(hit.element == 1);
    /* Reset clears the sticky hit. */
    CHECK_OK(pickcube_cursor_reset(sticky));
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.04, 0), &hit));
    CHECK(hit.element == 0);
    /* set_desc with stickiness 0 turns it off. */
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.03, 0), &hit));
    cd.pick_distance = 0.08;
    cd.stickiness = 0;
    CHECK_OK(pickcube_cursor_set_desc(sticky, &cd));
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.06, 0), &hit));
    CHECK(hit.element == 1);
    /* ... and back on. */
    cd.stickiness = 1.5;
    CHECK_OK(pickcube_cursor_set_desc(sticky, &cd));
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.03, 0), &hit));
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.06, 0), &hit));
    CHECK(hit.element == 0);
    /* Stickiness exactly 1: reach = pick distance. */
    cd.stickiness = 1;
    CHECK_OK(pickcube_cursor_set_desc(sticky, &cd));
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.03, 0), &hit));
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.07, 0), &hit));
    CHECK(hit.element == 0);
    CHECK_OK(pickcube_cursor_pick(sticky, scene, pc_vec(0.5, 0.09, 0), &hit));
    CHECK(hit.element == 1);
    pickcube_cursor_release(plain);
    pickcube_cursor_release(sticky);
    pickcube_scene_release(scene);
}

/* Coherence on and off give identical picks along a path over the cube; the statistics
 * show the cache at work; reset zeroes them. */
static void test_coherence_and_stats(void) {
    PickcubeScene *scene = NULL;
    PickcubeMeshDesc md = pc_cube_desc();
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeCursor *on = cursor_with(0.05, 1, 0);
    PickcubeCursor *off = cursor_with(0.05, 0, 0);
    PickcubeCursorStats son, soff;
    PickcubeHit a, b;
    PickcubeSnapDesc d = snap_desc(0.05);
    PickcubeSnap sa, sb;
    int i, same = 1;
    CHECK_OK(pickcube_scene_create(&scene));
    CHECK_OK(pickcube_scene_add_mesh(scene, &md, &mesh));
    CHECK_OK(pickcube_scene_add_object(scene, mesh, NULL, 3, &object));
    CHECK_OK(pickcube_scene_commit(scene));

    for (i = 0; i < 400; i++) {
        double t = i / 399.0;
        PickcubeVec3d p = pc_vec(-0.1 + 1.2 * t, 0.3 + 0.5 * t * t, 1.0 + 0.04 * sin(20 * t));
        CHECK_OK(pickcube_cursor_pick(on, scene, p, &a));
        CHECK_OK(pickcube_cursor_pick(off, scene, p, &b));
        if (!pc_same_hit(&a, &b)) same = 0;
    }
    CHECK(same);
    CHECK_OK(pickcube_cursor_stats(on, &son));
    CHECK_OK(pickcube_cursor_stats(off, &soff));
    CHECK_EQ_U64(son.picks, 400);
    CHECK_EQ_U64(soff.picks, 400);
    CHECK(soff.cache_hits == 0);
    CHECK(son.cache_hits > 0);
    CHECK(soff.exact_computations > 0 && soff.nodes_visited > 0);
    CHECK(son.exact_computations < soff.exact_computations);

    /* Snaps count in the statistics and agree between the two cursors. */
    sa = snap_at(on, scene, 0.98, 0.97, 1.01, &d);
    sb = snap_at(off, scene, 0.98, 0.97, 1.01, &d);
    CHECK(sa.mode == PICKCUBE_SNAP_ENDPOINT && sb.mode == PICKCUBE_SNAP_ENDPOINT);
    CHECK_VEC(sa.point, 1, 1, 1, EPS);
    CHECK(memcmp(&sa, &sb, sizeof sa) == 0);
    CHECK_OK(pickcube_cursor_stats(on, &son));
    CHECK_EQ_U64(son.picks, 401);

    /* Switching coherence off on the fly keeps the picks the same. */
    {
        PickcubeCursorDesc cd = pickcube_cursor_desc_default();
        cd.pick_distance = 0.05;
        cd.coherence = 0;
        CHECK_OK(pickcube_cursor_set_desc(on, &cd));
        CHECK_OK(pickcube_cursor_pick(on, scene, pc_vec(0.5, 0.5, 1.02), &a));
        CHECK_OK(pickcube_cursor_pick(off, scene, pc_vec(0.5, 0.5, 1.02), &b));
        CHECK(pc_same_hit(&a, &b));
        CHECK(a.kind == PICKCUBE_ENTITY_FACE);
    }

    CHECK_OK(pickcube_cursor_reset(on));
    CHECK_OK(pickcube_cursor_stats(on, &son));
    CHECK(son.picks == 0 && son.cache_hits == 0 && son.exact_computations == 0 &&
          son.nodes_visited == 0);
    pickcube_cursor_release(on);
    pickcube_cursor_release(off);
    pickcube_scene_release(scene);
}

/* The 64-byte PickcubeCursorDesc (before the cursor options) is still accepted; whatever
 * lies past its end is not read, and the options take their defaults. */
static void test_old_cursor_desc_size(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursorDesc d = pickcube_cursor_desc_default();
    PickcubeCursor *cursor = NULL;
    PickcubeHit hit;
    PickcubeCursorStats stats;
    d.struct_size = 64;
    d.pick_distance = 0.1;
    d.coherence = 77; /* past the old end: ignored */
    d.stickiness = -5;
    CHECK_OK(pickcube_cursor_create(&d, &cursor));
    CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(0.95, 0.93, 0.02), &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX);
    CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(0.951, 0.93, 0.02), &hit));
    CHECK_OK(pickcube_cursor_stats(cursor, &stats));
    CHECK(stats.picks == 2);
    CHECK_OK(pickcube_cursor_set_desc(cursor, &d));
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* ------------------------------------------------------------------ bad input */

static void test_bad_cursor_options(void) {
    PickcubeCursorDesc d;
    PickcubeCursor *cursor = NULL;
    PickcubeCursor *keeper = pc_cursor(0.1);
    static const struct {
        uint32_t coherence;
        uint32_t reserved2;
        double stickiness;
        const char *needle;
    } cases[] = {
        {2, 0, 0, "desc->coherence = 2 must be 0 (off) or 1 (on)"},
        {0xFFFFFFFFu, 0, 0, "desc->coherence = 4294967295"},
        {1, 1, 0, "desc->reserved2 = 1 must be 0"},
        {1, 0, 0.5, "desc->stickiness = 0.5 must be 0 (off) or a finite factor >= 1"},
        {1, 0, -1, "desc->stickiness = -1"},
        {1, 0, 0.999999, "desc->stickiness = 0.999999"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        d = pickcube_cursor_desc_default();
        d.coherence = cases[i].coherence;
        d.reserved2 = cases[i].reserved2;
        d.stickiness = cases[i].stickiness;
        cursor = NULL;
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, cases[i].needle,
                    pickcube_cursor_create(&d, &cursor));
        CHECK(cursor == NULL);
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, cases[i].needle,
                    pickcube_cursor_set_desc(keeper, &d));
    }
    d = pickcube_cursor_desc_default();
    d.stickiness = NAN;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->stickiness = NaN",
                pickcube_cursor_create(&d, &cursor));
    d.stickiness = INFINITY;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->stickiness = inf",
                pickcube_cursor_set_desc(keeper, &d));
    d.stickiness = 0;
    d.struct_size = 72;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT,
                "desc->struct_size = 72 is not a published size of PickcubeCursorDesc",
                pickcube_cursor_create(&d, &cursor));
    pickcube_cursor_release(keeper);
}

/* A snap description with one bad field fails every snap function the same way, writes
 * nothing, and names the field. */
#define CHECK_SNAP_REJECTED(status, needle, desc)                                            \
    do {                                                                                     \
        PickcubeSnap out_;                                                                   \
        PickcubeSnapCandidate cands_[2];                                                     \
        size_t count_ = 777;                                                                 \
        memset(&out_, 0xAB, sizeof out_);                                                    \
        CHECK_FAILS(status, needle,                                                          \
                    pickcube_cursor_snap(cursor, scene, pc_vec(0.5, 0.5, 0), &(desc), &out_)); \
        CHECK_MESSAGE("pickcube_cursor_snap: ");                                             \
        CHECK(out_.mode == 0xABABABABu);                                                     \
        CHECK_FAILS(status, needle,                                                          \
                    pickcube_cursor_snap_ray(cursor, scene, &ray, &(desc), &out_));          \
        CHECK_MESSAGE("pickcube_cursor_snap_ray: ");                                         \
        CHECK_FAILS(status, needle,                                                          \
                    pickcube_cursor_snap_candidates(cursor, scene, pc_vec(0.5, 0.5, 0),      \
                                                    &(desc), cands_, 2, &count_));           \
        CHECK_MESSAGE("pickcube_cursor_snap_candidates: ");                                  \
        CHECK(count_ == 777);                                                                \
        CHECK(out_.mode == 0xABABABABu);                                                     \
    } while (0)

static void test_bad_snap_desc(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d;
    PickcubeRay ray;
    PickcubeCursorStats stats;
    struct {
        PickcubeSnapDesc desc;
        uint64_t newer[2];
    } big;
    ray.origin = pc_vec(0.5, 0.5, 1);
    ray.direction = pc_vec(0, 0, -1);
    ray.max_distance = INFINITY;

    d = pickcube_snap_desc_default();
    d.modes = PICKCUBE_SNAP_ALL | 0x4000;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->modes = 0x7fff has unknown bits 0x4000", d);
    d.modes = 0x80000000u;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "unknown bits 0x80000000", d);

    d = pickcube_snap_desc_default();
    d.priority[2] = PICKCUBE_SNAP_ENDPOINT | PICKCUBE_SNAP_MIDPOINT;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->priority[2] = 0x3 is not a single PICKCUBE_SNAP_* flag", d);
    d.priority[2] = 0x4000;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->priority[2] = 0x4000", d);
    d = pickcube_snap_desc_default();
    d.priority[0] = PICKCUBE_SNAP_GRID;
    d.priority[5] = PICKCUBE_SNAP_GRID;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->priority[5] = 0x400 is already listed at priority[0]", d);

    d = pickcube_snap_desc_default();
    d.tolerance = NAN;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->tolerance = NaN must be finite and >= 0", d);
    d.tolerance = -0.1;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->tolerance = -0.1", d);
    d.tolerance = INFINITY;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->tolerance = inf", d);

    d = pickcube_snap_desc_default();
    d.tolerance_unit = 2;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->tolerance_unit = 2 is not a PICKCUBE_TOLERANCE_* value", d);
    d.tolerance_unit = PICKCUBE_TOLERANCE_PIXELS;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "PICKCUBE_TOLERANCE_PIXELS needs a camera (has_camera = 1)", d);

    d = pickcube_snap_desc_default();
    d.has_camera = 2;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->has_camera = 2 must be 0 or 1", d);
    d.has_camera = 1;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->viewport = (0, 0)", d);
    d.viewport[0] = 640;
    d.viewport[1] = NAN;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->viewport = (640, NaN)", d);
    d.viewport[1] = 480;
    d.view_projection[7] = INFINITY;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->view_projection[7] = inf", d);
    memset(d.view_projection, 0, sizeof d.view_projection);
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->view_projection is singular", d);

    d = pickcube_snap_desc_default();
    d.has_reference = 3;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->has_reference = 3", d);
    d.has_reference = 1;
    d.reference = pc_vec(0, NAN, 0);
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->reference = (0, NaN, 0)", d);
    d.reference = pc_vec(0, 0, 2e15);
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->reference = (0, 0, 2000000000000000)", d);

    d = pickcube_snap_desc_default();
    d.has_working_plane = 7;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->has_working_plane = 7", d);
    d.has_working_plane = 1;
    d.plane_normal = pc_vec(0, 0, 0);
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->plane_normal = (0, 0, 0) must be finite and non-zero", d);
    d.plane_normal = pc_vec(0, 0, 1);
    d.plane_u_axis = pc_vec(0, 0, -2);
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->plane_u_axis = (0, 0, -2)", d);
    d.plane_u_axis = pc_vec(1, 0, 0);
    d.plane_origin = pc_vec(INFINITY, 0, 0);
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->plane_origin = (inf, 0, 0)", d);
    d.plane_origin = pc_vec(0, 0, 0);
    d.grid_spacing[1] = -1;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->grid_spacing = (0, -1)", d);

    d = pickcube_snap_desc_default();
    d.polar_step_degrees = 0;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->polar_step_degrees = 0 must be in (0, 180]", d);
    d.polar_step_degrees = 181;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->polar_step_degrees = 181", d);
    d.polar_step_degrees = NAN;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->polar_step_degrees = NaN", d);
    d = pickcube_snap_desc_default();
    d.hysteresis = 1.5;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->hysteresis = 1.5 must be in [0, 1]", d);
    d.hysteresis = -0.25;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->hysteresis = -0.25", d);
    d = pickcube_snap_desc_default();
    d.apparent_intersections = 2;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->apparent_intersections = 2", d);
    d = pickcube_snap_desc_default();
    d.constrain = 3;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->constrain = 3 must be 0 or 1", d);
    d = pickcube_snap_desc_default();
    d.reserved = 1;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT, "desc->reserved = 1 must be 0", d);

    d = pickcube_snap_desc_default();
    d.struct_size = 0;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->struct_size = 0: the struct is not initialised", d);
    d.struct_size = 100;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_INVALID_ARGUMENT,
                        "desc->struct_size = 100 is not a published size of PickcubeSnapDesc", d);
    memset(&big, 0, sizeof big);
    big.desc = pickcube_snap_desc_default();
    big.desc.struct_size = (uint32_t)sizeof big;
    CHECK_SNAP_REJECTED(PICKCUBE_ERROR_UNSUPPORTED, "desc->struct_size = 392 is larger", big.desc);

    /* None of the rejected calls counted as a snap. */
    CHECK_OK(pickcube_cursor_stats(cursor, &stats));
    CHECK(stats.picks == 0);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static void test_bad_arguments(void) {
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeScene *scene = pc_quad_scene(&mesh, &object);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = pickcube_snap_desc_default();
    PickcubeSnap s;
    PickcubeSnapCandidate c[2];
    PickcubeRay ray;
    PickcubeVec3d p = pc_vec(0.5, 0.5, 0);
    PickcubeVec3d pts[2];
    PickcubeEdgeCircle circle;
    size_t count = 5;
    ray.origin = pc_vec(0.5, 0.5, 1);
    ray.direction = pc_vec(0, 0, -1);
    ray.max_distance = INFINITY;
    pts[0] = pc_vec(0, 0, 0);
    pts[1] = pc_vec(1, 1, 1);
    memset(&circle, 0, sizeof circle);
    circle.normal = pc_vec(0, 0, 1);
    circle.radius = 1;

    /* NULL pointers. */
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap: cursor is NULL",
                pickcube_cursor_snap(NULL, scene, p, &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap: scene is NULL",
                pickcube_cursor_snap(cursor, NULL, p, &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap: desc is NULL",
                pickcube_cursor_snap(cursor, scene, p, NULL, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap: out is NULL",
                pickcube_cursor_snap(cursor, scene, p, &d, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_ray: cursor is NULL",
                pickcube_cursor_snap_ray(NULL, scene, &ray, &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_ray: scene is NULL",
                pickcube_cursor_snap_ray(cursor, NULL, &ray, &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_ray: ray is NULL",
                pickcube_cursor_snap_ray(cursor, scene, NULL, &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_ray: desc is NULL",
                pickcube_cursor_snap_ray(cursor, scene, &ray, NULL, &s));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_ray: out is NULL",
                pickcube_cursor_snap_ray(cursor, scene, &ray, &d, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_candidates: cursor is NULL",
                pickcube_cursor_snap_candidates(NULL, scene, p, &d, c, 2, &count));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_candidates: scene is NULL",
                pickcube_cursor_snap_candidates(cursor, NULL, p, &d, c, 2, &count));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_snap_candidates: desc is NULL",
                pickcube_cursor_snap_candidates(cursor, scene, p, NULL, c, 2, &count));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "count is NULL",
                pickcube_cursor_snap_candidates(cursor, scene, p, &d, c, 2, NULL));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "candidates is NULL but capacity = 2",
                pickcube_cursor_snap_candidates(cursor, scene, p, &d, NULL, 2, &count));
    CHECK(count == 5);
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_set_special_points: cursor is NULL",
                pickcube_cursor_set_special_points(NULL, object, pts, 2));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "points is NULL but count = 2",
                pickcube_cursor_set_special_points(cursor, object, NULL, 2));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "pickcube_cursor_set_edge_circles: cursor is NULL",
                pickcube_cursor_set_edge_circles(NULL, mesh, &circle, 1));
    CHECK_FAILS(PICKCUBE_ERROR_NULL_ARGUMENT, "circles is NULL but count = 1",
                pickcube_cursor_set_edge_circles(cursor, mesh, NULL, 1));

    /* Wrong handles. */
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "cursor = ",
                pickcube_cursor_snap((PickcubeCursor *)(void *)scene, scene, p, &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is not a live PickcubeScene",
                pickcube_cursor_snap(cursor, (const PickcubeScene *)(const void *)cursor, p, &d,
                                     &s));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "is not a live PickcubeCursor",
                pickcube_cursor_set_special_points((PickcubeCursor *)(void *)scene, object, pts, 1));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "object = 0 is not a valid object id",
                pickcube_cursor_set_special_points(cursor, 0, pts, 1));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_HANDLE, "mesh = 0 is not a valid mesh id",
                pickcube_cursor_set_edge_circles(cursor, 0, &circle, 1));

    /* Bad positions and rays. */
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "pickcube_cursor_snap: position = (NaN, 0, 0)",
                pickcube_cursor_snap(cursor, scene, pc_vec(NAN, 0, 0), &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "exceeds the coordinate limit",
                pickcube_cursor_snap(cursor, scene, pc_vec(0, 2e15, 0), &d, &s));
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT,
                "pickcube_cursor_snap_candidates: position = (inf, 0, 0)",
                pickcube_cursor_snap_candidates(cursor, scene, pc_vec(INFINITY, 0, 0), &d, c, 2,
                                                &count));
    ray.direction = pc_vec(0, 0, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT,
                "pickcube_cursor_snap_ray: ray direction = (0, 0, 0) must be finite and non-zero",
                pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    ray.direction = pc_vec(0, 0, -1);
    ray.max_distance = NAN;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray max_distance = NaN",
                pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));
    ray.max_distance = INFINITY;
    ray.origin = pc_vec(0, NAN, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "ray origin = (0, NaN, 0)",
                pickcube_cursor_snap_ray(cursor, scene, &ray, &d, &s));

    /* Misaligned output arrays and points. */
    {
        double storage[2 * sizeof(PickcubeSnapCandidate) / sizeof(double) + 1];
        PickcubeSnapCandidate *odd = (PickcubeSnapCandidate *)(void *)((char *)storage + 1);
        PickcubeVec3d *odd_points = (PickcubeVec3d *)(void *)((char *)storage + 1);
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "is not aligned",
                    pickcube_cursor_snap_candidates(cursor, scene, p, &d, odd, 1, &count));
        CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "points = ",
                    pickcube_cursor_set_special_points(cursor, object, odd_points, 1));
    }

    /* Bad points and circles. */
    pts[1] = pc_vec(0, 0, 5e15);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "points[1] = (0, 0, 5000000000000000) is not finite or too large",
                pickcube_cursor_set_special_points(cursor, object, pts, 2));
    CHECK_FAILS(PICKCUBE_ERROR_OUT_OF_MEMORY, "overflows the address space",
                pickcube_cursor_set_special_points(cursor, object, pts, SIZE_MAX / 8));
    circle.reserved = 1;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "circles[0].reserved = 1 must be 0",
                pickcube_cursor_set_edge_circles(cursor, mesh, &circle, 1));
    circle.reserved = 0;
    circle.normal = pc_vec(0, 0, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "circles[0] (edge 0) needs a finite centre, a non-zero normal",
                pickcube_cursor_set_edge_circles(cursor, mesh, &circle, 1));
    circle.normal = pc_vec(0, 0, 1);
    circle.radius = NAN;
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "circles[0]",
                pickcube_cursor_set_edge_circles(cursor, mesh, &circle, 1));
    circle.radius = 1;
    circle.centre = pc_vec(NAN, 0, 0);
    CHECK_FAILS(PICKCUBE_ERROR_INVALID_ARGUMENT, "circles[0]",
                pickcube_cursor_set_edge_circles(cursor, mesh, &circle, 1));
    CHECK_FAILS(PICKCUBE_ERROR_OUT_OF_MEMORY, "overflows the address space",
                pickcube_cursor_set_edge_circles(cursor, mesh, &circle, SIZE_MAX / 16));

    /* The empty arrays are fine. */
    CHECK_OK(pickcube_cursor_set_special_points(cursor, object, NULL, 0));
    CHECK_OK(pickcube_cursor_set_edge_circles(cursor, mesh, NULL, 0));

    /* After all of that the cursor still snaps. */
    d.tolerance = 0.1;
    s = snap_at(cursor, scene, 0.97, 0.96, 0.02, &d);
    CHECK(s.mode == PICKCUBE_SNAP_ENDPOINT);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* One cursor snapping two scenes: the hover history of one does not leak into the other. */
static void test_two_scenes(void) {
    PickcubeScene *a = wire_scene(SEGMENT, 2, SEGMENT_OFFSETS, SEGMENT_INDICES, 1, NULL, NULL);
    PickcubeScene *b = wire_scene(SEGMENT, 2, SEGMENT_OFFSETS, SEGMENT_INDICES, 1, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeSnapDesc d = snap_desc(0.1);
    PickcubeSnap s;
    s = snap_at(cursor, a, 0.5, 0.02, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_MIDPOINT);
    s = snap_at(cursor, b, 1.5, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_NONE);
    s = snap_at(cursor, b, 0.5, 0.02, 0.0, &d);
    s = snap_at(cursor, b, 1.5, 0.03, 0.0, &d);
    CHECK(s.mode == PICKCUBE_SNAP_EXTENSION);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(a);
    pickcube_scene_release(b);
}

int main(void) {
    printf("test_snap\n");
    RUN(test_layout_query);
    RUN(test_constants_and_defaults);
    RUN(test_square);
    RUN(test_intersection);
    RUN(test_perpendicular);
    RUN(test_extension);
    RUN(test_ray_and_grid);
    RUN(test_ray_over_hole);
    RUN(test_constrain);
    RUN(test_camera_apparent_intersection);
    RUN(test_snap_neutral_zone);
    RUN(test_pixel_tolerance);
    RUN(test_hysteresis);
    RUN(test_candidates);
    RUN(test_special_points);
    RUN(test_edge_circles);
    RUN(test_stickiness_rule);
    RUN(test_coherence_and_stats);
    RUN(test_old_cursor_desc_size);
    RUN(test_bad_cursor_options);
    RUN(test_bad_snap_desc);
    RUN(test_bad_arguments);
    RUN(test_two_scenes);
    return pc_finish("test_snap");
}
