/* Conformance: pick results against hand-computed answers on small scenes (a quad, the unit
 * cube, an open box, a wire polyline, a point cloud), priority, filters, masks, ray picks,
 * pick-all ordering and the two-call idiom, cursor settings and statistics. */
#include "pc_test.h"

#define EPS 1e-9

static PickcubeCursor *cursor_with(double distance, uint32_t filter, uint32_t priority,
                                   uint32_t shape) {
    PickcubeCursorDesc d = pickcube_cursor_desc_default();
    PickcubeCursor *cursor = NULL;
    d.pick_distance = distance;
    d.filter = filter;
    d.priority = priority;
    d.shape = shape;
    CHECK_OK(pickcube_cursor_create(&d, &cursor));
    return cursor;
}

static PickcubeHit pick(PickcubeCursor *cursor, const PickcubeScene *scene, double x, double y,
                        double z) {
    PickcubeHit hit;
    memset(&hit, 0xAB, sizeof hit);
    CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(x, y, z), &hit));
    return hit;
}

static PickcubeScene *scene_with(const PickcubeMeshDesc *desc, uint64_t user_data,
                                 PickcubeMeshId *mesh_out, PickcubeObjectId *object_out) {
    PickcubeScene *scene = NULL;
    PickcubeMeshId mesh = 0;
    PickcubeObjectId object = 0;
    CHECK_OK(pickcube_scene_create(&scene));
    CHECK_OK(pickcube_scene_add_mesh(scene, desc, &mesh));
    CHECK_OK(pickcube_scene_add_object(scene, mesh, NULL, user_data, &object));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(mesh != 0 && object != 0 && mesh != object);
    if (mesh_out) *mesh_out = mesh;
    if (object_out) *object_out = object;
    return scene;
}

/* Near a corner of the quad the vertex wins over the nearer edge and the nearer face. */
static void test_quad_vertex_beats_nearer_edge_and_face(void) {
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeScene *scene = pc_quad_scene(&mesh, &object);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit = pick(cursor, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX);
    CHECK(hit.element == 2); /* position (1, 1, 0) */
    CHECK(hit.object_id == object && hit.mesh_id == mesh && hit.user_data == 7);
    CHECK(hit.triangle == PICKCUBE_NO_INDEX);
    CHECK(hit.reserved == 0);
    CHECK_VEC(hit.point, 1, 1, 0, EPS);
    CHECK_VEC(hit.normal, 0, 0, 0, 0);
    CHECK_NEAR(hit.distance, sqrt(0.05 * 0.05 + 0.07 * 0.07 + 0.02 * 0.02), EPS);
    CHECK(hit.edge_parameter == -1.0);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static void test_quad_face_and_edge(void) {
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeScene *scene = pc_quad_scene(&mesh, &object);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit = pick(cursor, scene, 0.5, 0.4, 0.05);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK(hit.element == 0);
    CHECK(hit.triangle == 0 || hit.triangle == 1);
    CHECK_VEC(hit.point, 0.5, 0.4, 0, EPS);
    CHECK_VEC(hit.normal, 0, 0, 1, EPS);
    CHECK_NEAR(hit.distance, 0.05, EPS);
    CHECK(hit.edge_parameter == -1.0);

    /* Just outside the edge x = 1: an edge hit at the foot of the perpendicular. */
    hit = pick(cursor, scene, 1.04, 0.5, 0.03);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    CHECK(hit.triangle == PICKCUBE_NO_INDEX);
    CHECK_VEC(hit.point, 1, 0.5, 0, EPS);
    CHECK_NEAR(hit.distance, 0.05, EPS);
    CHECK_NEAR(hit.edge_parameter - floor(hit.edge_parameter), 0.5, EPS);
    CHECK_VEC(hit.normal, 0, 0, 0, 0);

    /* Far away: no hit is OK with kind NONE and every field zero. */
    hit = pick(cursor, scene, 5, 5, 5);
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    CHECK(hit.object_id == 0 && hit.user_data == 0 && hit.mesh_id == 0 && hit.element == 0);
    CHECK(hit.distance == 0 && hit.point.x == 0 && hit.edge_parameter == 0);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* The pick cube reaches farther along its diagonal than a sphere of the same size. */
static void test_cube_versus_sphere(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cube = cursor_with(0.1, PICKCUBE_FILTER_ALL, PICKCUBE_PRIORITY_TOPOLOGY,
                                       PICKCUBE_SHAPE_CUBE);
    PickcubeCursor *sphere = cursor_with(0.1, PICKCUBE_FILTER_ALL, PICKCUBE_PRIORITY_TOPOLOGY,
                                         PICKCUBE_SHAPE_SPHERE);
    /* Corner (1,1,0) is 0.08 away on x and y: inside the cube (|d| <= 0.1 per axis), outside
     * the ball (0.113 > 0.1), and so is everything else of the quad. */
    PickcubeHit a = pick(cube, scene, 1.08, 1.08, 0.0);
    PickcubeHit b = pick(sphere, scene, 1.08, 1.08, 0.0);
    PickcubeHit c = pick(sphere, scene, 1.06, 1.06, 0.0); /* 0.085: inside the ball too */
    CHECK(a.kind == PICKCUBE_ENTITY_VERTEX && a.element == 2);
    CHECK_NEAR(a.distance, 0.08 * sqrt(2.0), EPS);
    CHECK(b.kind == PICKCUBE_ENTITY_NONE);
    CHECK(c.kind == PICKCUBE_ENTITY_VERTEX && c.element == 2);
    pickcube_cursor_release(cube);
    pickcube_cursor_release(sphere);
    pickcube_scene_release(scene);
}

static void test_filters_remove_kinds(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *c;
    PickcubeHit hit;

    c = cursor_with(0.1, PICKCUBE_FILTER_FACE, PICKCUBE_PRIORITY_TOPOLOGY, PICKCUBE_SHAPE_CUBE);
    hit = pick(c, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK_VEC(hit.point, 0.95, 0.93, 0, EPS);
    CHECK_NEAR(hit.distance, 0.02, EPS);
    pickcube_cursor_release(c);

    c = cursor_with(0.1, PICKCUBE_FILTER_EDGE, PICKCUBE_PRIORITY_TOPOLOGY, PICKCUBE_SHAPE_CUBE);
    hit = pick(c, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE); /* the edge x = 1 (0.054) beats y = 1 (0.073) */
    CHECK_VEC(hit.point, 1, 0.93, 0, EPS);
    CHECK_NEAR(hit.distance, sqrt(0.05 * 0.05 + 0.02 * 0.02), EPS);
    pickcube_cursor_release(c);

    c = cursor_with(0.1, PICKCUBE_FILTER_EDGE | PICKCUBE_FILTER_FACE, PICKCUBE_PRIORITY_TOPOLOGY,
                    PICKCUBE_SHAPE_CUBE);
    hit = pick(c, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    pickcube_cursor_release(c);

    c = cursor_with(0.1, 0, PICKCUBE_PRIORITY_TOPOLOGY, PICKCUBE_SHAPE_CUBE);
    hit = pick(c, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(c);

    /* Nearest priority: the face (0.02) beats the edge and the vertex. */
    c = cursor_with(0.1, PICKCUBE_FILTER_ALL, PICKCUBE_PRIORITY_NEAREST, PICKCUBE_SHAPE_CUBE);
    hit = pick(c, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK_NEAR(hit.distance, 0.02, EPS);
    pickcube_cursor_release(c);
    pickcube_scene_release(scene);
}

/* A point cloud (positions used by no triangle and no edge are vertices). */
static void test_point_cloud_nearest_vertex_wins(void) {
    static const double points[12] = {0.50, 0, 0, 0.56, 0, 0, 0.70, 0, 0, 0.0, 2.0, 0.0};
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    PickcubeScene *scene;
    PickcubeCursor *cursor = pc_cursor(0.05);
    PickcubeHit hit;
    d.positions_f64 = points;
    d.position_count = 4;
    scene = scene_with(&d, 99, NULL, NULL);
    hit = pick(cursor, scene, 0.54, 0.0, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX);
    CHECK(hit.element == 1);
    /* Mesh geometry is stored as float relative to the mesh centre: 1e-7 relative. */
    CHECK_VEC(hit.point, 0.56, 0, 0, 1e-7);
    CHECK_NEAR(hit.distance, 0.02, 1e-7);
    CHECK(hit.user_data == 99);
    hit = pick(cursor, scene, 0.52, 0.0, 0.0); /* 0.02 from point 0, 0.04 from point 1 */
    CHECK(hit.element == 0);
    hit = pick(cursor, scene, 0.0, 2.03, 0.03);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 3);
    hit = pick(cursor, scene, 0.63, 0.0, 0.0); /* 0.07 from both neighbours: none */
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* A wire: one explicit polyline (0,0,0) -> (1,0,0) -> (1,1,0), no triangles. Its end points
 * are vertices; the bend is not. */
static void test_wire_polyline(void) {
    static const float wire[9] = {0, 0, 0, 1, 0, 0, 1, 1, 0};
    static const uint32_t offsets[2] = {0, 3};
    static const uint32_t indices[3] = {0, 1, 2};
    PickcubeMeshDesc d = pickcube_mesh_desc_default();
    PickcubeScene *scene;
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit;
    d.positions_f32 = wire;
    d.position_count = 3;
    d.edge_offsets = offsets;
    d.edge_count = 1;
    d.edge_indices = indices;
    d.edge_index_count = 3;
    scene = scene_with(&d, 5, NULL, NULL);

    hit = pick(cursor, scene, 1.02, 0.5, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    CHECK(hit.element == 0);
    CHECK_VEC(hit.point, 1, 0.5, 0, EPS);
    CHECK_NEAR(hit.distance, 0.02, EPS);
    CHECK_NEAR(hit.edge_parameter, 1.5, EPS);

    hit = pick(cursor, scene, 0.25, -0.03, 0.04);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    CHECK_NEAR(hit.edge_parameter, 0.25, EPS);
    CHECK_NEAR(hit.distance, 0.05, EPS);

    hit = pick(cursor, scene, 1.03, 1.04, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX);
    CHECK(hit.element == 2);
    CHECK_VEC(hit.point, 1, 1, 0, EPS);

    hit = pick(cursor, scene, 1.05, -0.05, 0.0); /* at the bend: an edge point, not a vertex */
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    CHECK_VEC(hit.point, 1, 0, 0, EPS);
    CHECK_NEAR(hit.edge_parameter, 1.0, EPS);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Explicit vertices and face ids replace the derived ones. */
static void test_explicit_vertices_and_face_ids(void) {
    static const uint32_t face_ids[2] = {40, 41};
    static const uint32_t vertices[1] = {0};
    PickcubeMeshDesc d = pc_quad_desc();
    PickcubeScene *scene;
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit;
    d.face_ids = face_ids;
    d.vertices = vertices;
    d.vertex_count = 1;
    scene = scene_with(&d, 1, NULL, NULL);
    hit = pick(cursor, scene, 0.7, 0.2, 0.05); /* below the diagonal: triangle 0 */
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE && hit.element == 40 && hit.triangle == 0);
    hit = pick(cursor, scene, 0.2, 0.7, 0.05); /* above: triangle 1 */
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE && hit.element == 41 && hit.triangle == 1);
    /* With two faces the diagonal is an edge between different faces: a feature edge. */
    hit = pick(cursor, scene, 0.5, 0.5, 0.05);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    /* Corner 2 is not an explicit vertex any more; corner 0 is. */
    hit = pick(cursor, scene, 0.97, 0.97, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    hit = pick(cursor, scene, 0.03, 0.03, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 0);
    pickcube_scene_release(scene);
    /* An explicitly empty vertex list (non-NULL pointer, count 0): no vertices at all. */
    d = pc_quad_desc();
    d.vertices = vertices;
    d.vertex_count = 0;
    scene = scene_with(&d, 1, NULL, NULL);
    hit = pick(cursor, scene, 0.03, 0.03, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    pickcube_scene_release(scene);
    /* NULL: the derived vertices (the corners). */
    d.vertices = NULL;
    scene = scene_with(&d, 1, NULL, NULL);
    hit = pick(cursor, scene, 0.03, 0.03, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 0);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* The unit cube: corners, edges, faces with outward normals, inside. */
static void test_unit_cube(void) {
    PickcubeMeshDesc d = pc_cube_desc();
    PickcubeScene *scene = scene_with(&d, 3, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit;

    hit = pick(cursor, scene, 0.95, 0.95, 0.95);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 7);
    CHECK_VEC(hit.point, 1, 1, 1, EPS);
    CHECK_NEAR(hit.distance, sqrt(3 * 0.05 * 0.05), EPS);

    hit = pick(cursor, scene, 0.5, 1.05, 1.05);
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    CHECK_VEC(hit.point, 0.5, 1, 1, EPS);
    CHECK_NEAR(hit.distance, sqrt(2 * 0.05 * 0.05), EPS);

    hit = pick(cursor, scene, 0.5, 0.4, 1.05);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK(hit.triangle == 2 || hit.triangle == 3);
    CHECK_VEC(hit.point, 0.5, 0.4, 1, EPS);
    CHECK_VEC(hit.normal, 0, 0, 1, EPS);

    hit = pick(cursor, scene, -0.03, 0.4, 0.6);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK(hit.triangle == 8 || hit.triangle == 9);
    CHECK_VEC(hit.normal, -1, 0, 0, EPS);

    /* Inside, away from the surface: the closed cube reports the interior and the nearest
     * surface point (the bottom face at distance 0.3). */
    hit = pick(cursor, scene, 0.5, 0.45, 0.3);
    CHECK(hit.kind == PICKCUBE_ENTITY_INTERIOR);
    CHECK(hit.user_data == 3);
    CHECK(hit.triangle == 0 || hit.triangle == 1);
    CHECK_VEC(hit.point, 0.5, 0.45, 0, EPS);
    CHECK_VEC(hit.normal, 0, 0, -1, EPS);
    CHECK_NEAR(hit.distance, 0.3, EPS);
    pickcube_cursor_release(cursor);

    /* Without INTERIOR in the filter, nothing. */
    cursor = cursor_with(0.1, PICKCUBE_FILTER_VERTEX | PICKCUBE_FILTER_EDGE | PICKCUBE_FILTER_FACE,
                         PICKCUBE_PRIORITY_TOPOLOGY, PICKCUBE_SHAPE_CUBE);
    hit = pick(cursor, scene, 0.5, 0.45, 0.3);
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Closed box vs open box: the inside check needs a closed mesh. */
static void test_inside_closed_versus_open(void) {
    PickcubeMeshDesc closed = pc_cube_desc();
    PickcubeMeshDesc forced_open = pc_cube_desc();
    PickcubeMeshDesc open_box = pc_cube_desc();
    PickcubeScene *a, *b, *c;
    PickcubeCursor *cursor = pc_cursor(0.1);
    forced_open.closed_mode = PICKCUBE_CLOSED_MODE_OPEN;
    open_box.triangles = PC_CUBE_TRIANGLES + 6; /* no bottom face: auto-detected open */
    open_box.triangle_index_count = 30;
    closed.closed_mode = PICKCUBE_CLOSED_MODE_CLOSED;
    a = scene_with(&closed, 1, NULL, NULL);
    b = scene_with(&forced_open, 2, NULL, NULL);
    c = scene_with(&open_box, 3, NULL, NULL);
    CHECK(pick(cursor, a, 0.5, 0.5, 0.6).kind == PICKCUBE_ENTITY_INTERIOR);
    CHECK(pick(cursor, b, 0.5, 0.5, 0.6).kind == PICKCUBE_ENTITY_NONE);
    CHECK(pick(cursor, c, 0.5, 0.5, 0.6).kind == PICKCUBE_ENTITY_NONE);
    /* Outside the closed box: nothing. */
    CHECK(pick(cursor, a, 0.5, 0.5, 1.6).kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(a);
    pickcube_scene_release(b);
    pickcube_scene_release(c);
}

/* Transforms: translation, non-uniform scale and a mirror are applied exactly; column-major
 * and row-major inputs agree. */
static void test_transformed_objects(void) {
    PickcubeMeshDesc d = pc_quad_desc();
    PickcubeScene *scene = NULL;
    PickcubeMeshId mesh;
    PickcubeObjectId object;
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeTransform t = pickcube_transform_identity();
    const double rows[16] = {-2, 0, 0, 10, 0, 1, 0, 20, 0, 0, 3, 30, 0, 0, 0, 1};
    PickcubeHit hit;
    CHECK_OK(pickcube_scene_create(&scene));
    CHECK_OK(pickcube_scene_add_mesh(scene, &d, &mesh));
    /* x -> -2x + 10, y -> y + 20, z -> 3z + 30 */
    t.m[0] = -2;
    t.m[10] = 3;
    t.m[12] = 10;
    t.m[13] = 20;
    t.m[14] = 30;
    CHECK_OK(pickcube_scene_add_object(scene, mesh, &t, 11, &object));
    CHECK_OK(pickcube_scene_commit(scene));
    /* Corner 2 (1,1,0) lands at (8, 21, 30). */
    hit = pick(cursor, scene, 8.05, 21.02, 30.01);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 2);
    CHECK_VEC(hit.point, 8, 21, 30, EPS);
    /* The face spans x in [8, 10] at z = 30; its normal is a unit z vector. */
    hit = pick(cursor, scene, 9.0, 20.5, 30.05);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK_VEC(hit.point, 9, 20.5, 30, EPS);
    CHECK_NEAR(fabs(hit.normal.z), 1.0, EPS);
    /* Row-major helper gives the same transform. */
    t = pickcube_transform_from_row_major(rows);
    CHECK_OK(pickcube_object_set_transform(scene, object, &t));
    CHECK_OK(pickcube_scene_commit(scene));
    hit = pick(cursor, scene, 8.05, 21.02, 30.01);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 2);
    /* Moving the object takes effect at commit. */
    t = pc_translation(100, 0, 0);
    CHECK_OK(pickcube_object_set_transform(scene, object, &t));
    hit = pick(cursor, scene, 8.05, 21.02, 30.01);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX); /* not committed yet */
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(pick(cursor, scene, 8.05, 21.02, 30.01).kind == PICKCUBE_ENTITY_NONE);
    hit = pick(cursor, scene, 101.02, 1.03, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 2);
    CHECK_VEC(hit.point, 101, 1, 0, EPS);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static void test_masks_and_user_data(void) {
    PickcubeObjectId object;
    PickcubeScene *scene = pc_quad_scene(NULL, &object);
    PickcubeCursorDesc d = pickcube_cursor_desc_default();
    PickcubeCursor *layer1 = NULL, *layer2 = NULL;
    d.pick_distance = 0.1;
    d.object_mask = 1;
    CHECK_OK(pickcube_cursor_create(&d, &layer1));
    d.object_mask = 2;
    CHECK_OK(pickcube_cursor_create(&d, &layer2));
    CHECK(pick(layer1, scene, 0.5, 0.5, 0.05).kind == PICKCUBE_ENTITY_FACE);
    CHECK_OK(pickcube_object_set_mask(scene, object, 2));
    CHECK_OK(pickcube_object_set_user_data(scene, object, 1234));
    CHECK(pick(layer1, scene, 0.5, 0.5, 0.05).user_data == 7); /* not committed */
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(pick(layer1, scene, 0.5, 0.5, 0.05).kind == PICKCUBE_ENTITY_NONE);
    CHECK(pick(layer2, scene, 0.5, 0.5, 0.05).user_data == 1234);
    CHECK_OK(pickcube_object_set_mask(scene, object, 0));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(pick(layer2, scene, 0.5, 0.5, 0.05).kind == PICKCUBE_ENTITY_NONE);
    /* set_desc changes the mask of an existing cursor. */
    CHECK_OK(pickcube_object_set_mask(scene, object, 1));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(pick(layer2, scene, 0.5, 0.5, 0.05).kind == PICKCUBE_ENTITY_NONE);
    d.object_mask = 3;
    CHECK_OK(pickcube_cursor_set_desc(layer2, &d));
    CHECK(pick(layer2, scene, 0.5, 0.5, 0.05).kind == PICKCUBE_ENTITY_FACE);
    pickcube_cursor_release(layer1);
    pickcube_cursor_release(layer2);
    pickcube_scene_release(scene);
}

static void test_ray_picks(void) {
    PickcubeMeshDesc d = pc_cube_desc();
    PickcubeScene *scene = scene_with(&d, 3, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeRay ray;
    PickcubeHit hit;

    /* Straight down onto the top face: the cube is placed at (0.5, 0.4, 1). */
    ray.origin = pc_vec(0.5, 0.4, 5);
    ray.direction = pc_vec(0, 0, -2); /* any length */
    ray.max_distance = INFINITY;
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK_VEC(hit.point, 0.5, 0.4, 1, EPS);
    CHECK_VEC(hit.normal, 0, 0, 1, EPS);
    CHECK_NEAR(hit.distance, 0, EPS);

    /* Near a corner the vertex wins at the ray's hit point. */
    ray.origin = pc_vec(0.97, 0.96, 5);
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 7);

    /* Distance limit: the surface is 4 away. */
    ray.origin = pc_vec(0.5, 0.4, 5);
    ray.max_distance = 3.5;
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    ray.max_distance = 4.5;
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);

    /* A ray that misses the cube by 0.05 still picks the edge it passes. */
    ray.origin = pc_vec(1.05, 0.5, 5);
    ray.max_distance = INFINITY;
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_EDGE);
    CHECK_NEAR(hit.distance, 0.05, EPS);
    CHECK_NEAR(hit.point.x, 1, EPS);
    CHECK_NEAR(hit.point.y, 0.5, EPS);

    /* Pointing away: nothing. */
    ray.origin = pc_vec(0.5, 0.4, 5);
    ray.direction = pc_vec(0, 0, 1);
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static void test_raycast(void) {
    PickcubeMeshDesc d = pc_cube_desc();
    PickcubeScene *scene = scene_with(&d, 3, NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeCursorStats before, after;
    PickcubeRay ray;
    PickcubeHit hit, picked;

    /* Near a corner the ray pick answers the vertex; the raycast answers the face it meets,
     * with the distance along the ray. */
    ray.origin = pc_vec(0.97, 0.96, 5);
    ray.direction = pc_vec(0, 0, -3); /* any length */
    ray.max_distance = INFINITY;
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &picked));
    CHECK(picked.kind == PICKCUBE_ENTITY_VERTEX);
    CHECK_OK(pickcube_cursor_stats(cursor, &before));
    CHECK_OK(pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    CHECK_OK(pickcube_cursor_stats(cursor, &after));
    CHECK(after.picks == before.picks + 1);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK(hit.user_data == 3);
    CHECK(hit.triangle != PICKCUBE_NO_INDEX);
    CHECK_VEC(hit.point, 0.97, 0.96, 1, EPS);
    CHECK_VEC(hit.normal, 0, 0, 1, EPS);
    CHECK_NEAR(hit.distance, 4, EPS);
    CHECK_NEAR(hit.edge_parameter, -1, 0);

    /* From below, through the bottom face (normal -z, hit from behind counts). */
    ray.origin = pc_vec(0.25, 0.5, -2);
    ray.direction = pc_vec(0, 0, 1);
    CHECK_OK(pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    CHECK_VEC(hit.point, 0.25, 0.5, 0, EPS);
    CHECK_VEC(hit.normal, 0, 0, -1, EPS);
    CHECK_NEAR(hit.distance, 2, EPS);

    /* The distance limit, a miss that a ray pick would still answer with an edge, and a
     * masked-out object. */
    ray.max_distance = 1.5;
    CHECK_OK(pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    ray.origin = pc_vec(1.05, 0.5, 5);
    ray.direction = pc_vec(0, 0, -1);
    ray.max_distance = INFINITY;
    CHECK_OK(pickcube_cursor_pick_ray(cursor, scene, &ray, &picked));
    CHECK(picked.kind == PICKCUBE_ENTITY_EDGE);
    CHECK_OK(pickcube_cursor_raycast(cursor, scene, &ray, &hit));
    CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
    {
        PickcubeCursorDesc cd = pickcube_cursor_desc_default();
        PickcubeCursor *masked = NULL;
        cd.object_mask = 0;
        CHECK_OK(pickcube_cursor_create(&cd, &masked));
        ray.origin = pc_vec(0.5, 0.5, 5);
        CHECK_OK(pickcube_cursor_raycast(masked, scene, &ray, &hit));
        CHECK(hit.kind == PICKCUBE_ENTITY_NONE);
        pickcube_cursor_release(masked);
    }
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static void test_pick_all_ordering(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *topology = pc_cursor(0.1);
    PickcubeCursor *nearest = cursor_with(0.1, PICKCUBE_FILTER_ALL, PICKCUBE_PRIORITY_NEAREST,
                                          PICKCUBE_SHAPE_CUBE);
    PickcubeVec3d p = pc_vec(0.95, 0.93, 0.02);
    PickcubeHit hits[8];
    PickcubeHit single;
    size_t count = 0, i;

    CHECK_OK(pickcube_cursor_pick_all(topology, scene, p, hits, 8, &count));
    CHECK(count == 4);
    if (count == 4) {
        CHECK(hits[0].kind == PICKCUBE_ENTITY_VERTEX && hits[0].element == 2);
        CHECK(hits[1].kind == PICKCUBE_ENTITY_EDGE);
        CHECK_VEC(hits[1].point, 1, 0.93, 0, EPS);
        CHECK(hits[2].kind == PICKCUBE_ENTITY_EDGE);
        CHECK_VEC(hits[2].point, 0.95, 1, 0, EPS);
        CHECK(hits[3].kind == PICKCUBE_ENTITY_FACE);
        CHECK_NEAR(hits[3].distance, 0.02, EPS);
    }
    /* The first of pick-all is the single pick. */
    CHECK_OK(pickcube_cursor_pick(topology, scene, p, &single));
    CHECK(pc_same_hit(&single, &hits[0]));

    CHECK_OK(pickcube_cursor_pick_all(nearest, scene, p, hits, 8, &count));
    CHECK(count == 4);
    for (i = 1; i < count && i < 8; i++) CHECK(hits[i - 1].distance <= hits[i].distance);
    CHECK(hits[0].kind == PICKCUBE_ENTITY_FACE && hits[3].kind == PICKCUBE_ENTITY_VERTEX);

    /* Nothing in range: count 0, OK. */
    CHECK_OK(pickcube_cursor_pick_all(topology, scene, pc_vec(9, 9, 9), hits, 8, &count));
    CHECK(count == 0);
    pickcube_cursor_release(topology);
    pickcube_cursor_release(nearest);
    pickcube_scene_release(scene);
}

static void test_pick_all_two_call_idiom(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeVec3d p = pc_vec(0.95, 0.93, 0.02);
    PickcubeHit all[4], some[3];
    size_t count = 12345;

    CHECK_OK(pickcube_cursor_pick_all(cursor, scene, p, NULL, 0, &count));
    CHECK(count == 4);
    count = 0;
    CHECK_OK(pickcube_cursor_pick_all(cursor, scene, p, all, 0, &count)); /* capacity 0 */
    CHECK(count == 4);
    CHECK_OK(pickcube_cursor_pick_all(cursor, scene, p, all, 4, &count));
    CHECK(count == 4);

    /* Too small: the first two hits and the required count are written, the rest untouched. */
    memset(some, 0x5A, sizeof some);
    count = 0;
    CHECK_FAILS(PICKCUBE_ERROR_BUFFER_TOO_SMALL, "capacity = 2 but 4 hits",
                pickcube_cursor_pick_all(cursor, scene, p, some, 2, &count));
    CHECK(count == 4);
    CHECK(pc_same_hit(&some[0], &all[0]));
    CHECK(pc_same_hit(&some[1], &all[1]));
    CHECK(some[2].kind == 0x5A5A5A5Au);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

static void test_cursor_stats_and_reset(void) {
    PickcubeScene *scene = pc_quad_scene(NULL, NULL);
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeCursorStats stats;
    PickcubeHit hit;
    size_t count;
    int i;
    CHECK_OK(pickcube_cursor_stats(cursor, &stats));
    CHECK(stats.picks == 0 && stats.cache_hits == 0 && stats.exact_computations == 0 &&
          stats.nodes_visited == 0);
    for (i = 0; i < 5; i++) CHECK_OK(pickcube_cursor_pick(cursor, scene, pc_vec(0.5, 0.5, 0.01 * i), &hit));
    CHECK_OK(pickcube_cursor_pick_all(cursor, scene, pc_vec(0.5, 0.5, 0), NULL, 0, &count));
    CHECK_OK(pickcube_cursor_stats(cursor, &stats));
    CHECK_EQ_U64(stats.picks, 6);
    CHECK(stats.exact_computations > 0);
    CHECK(stats.nodes_visited > 0);
    CHECK(stats.cache_hits <= stats.picks);
    CHECK_OK(pickcube_cursor_reset(cursor));
    CHECK_OK(pickcube_cursor_stats(cursor, &stats));
    CHECK(stats.picks == 0 && stats.exact_computations == 0 && stats.nodes_visited == 0);
    /* Reset keeps the settings. */
    hit = pick(cursor, scene, 0.5, 0.5, 0.09);
    CHECK(hit.kind == PICKCUBE_ENTITY_FACE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Several objects sharing one mesh; ties between equal distances go to the lower object id. */
static void test_instances_and_ties(void) {
    PickcubeMeshDesc d = pc_quad_desc();
    PickcubeScene *scene = NULL;
    PickcubeMeshId mesh;
    PickcubeObjectId a, b;
    PickcubeTransform t = pc_translation(1, 0, 0); /* b's corner 3 lands on a's corner 2 */
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hits[16];
    size_t count = 0;
    PickcubeHit hit;
    CHECK_OK(pickcube_scene_create(&scene));
    CHECK_OK(pickcube_scene_add_mesh(scene, &d, &mesh));
    CHECK_OK(pickcube_scene_add_object(scene, mesh, NULL, 100, &a));
    CHECK_OK(pickcube_scene_add_object(scene, mesh, &t, 200, &b));
    CHECK_OK(pickcube_scene_commit(scene));
    /* (1,1,0) is a's corner 2 and b's corner 3: equal distance, the lower id wins. */
    hit = pick(cursor, scene, 1.0, 1.05, 0.0);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX);
    CHECK(hit.object_id == (a < b ? a : b));
    CHECK_OK(pickcube_cursor_pick_all(cursor, scene, pc_vec(1.0, 1.05, 0.0), hits, 16, &count));
    CHECK(count >= 2);
    if (count >= 2) {
        CHECK(hits[0].kind == PICKCUBE_ENTITY_VERTEX && hits[1].kind == PICKCUBE_ENTITY_VERTEX);
        CHECK(hits[0].object_id < hits[1].object_id);
        CHECK(hits[0].user_data + hits[1].user_data == 300);
    }
    /* Removing the mesh id keeps the objects pickable. */
    CHECK_OK(pickcube_scene_remove_mesh(scene, mesh));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(pick(cursor, scene, 1.5, 0.5, 0.05).user_data == 200);
    CHECK_OK(pickcube_scene_remove_object(scene, b));
    CHECK_OK(pickcube_scene_commit(scene));
    CHECK(pick(cursor, scene, 1.5, 0.5, 0.05).kind == PICKCUBE_ENTITY_NONE);
    CHECK(pick(cursor, scene, 0.5, 0.5, 0.05).user_data == 100);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Strided float input (an interleaved vertex buffer: position + normal + uv = 8 floats). */
static void test_strided_positions(void) {
    float interleaved[4 * 8];
    PickcubeMeshDesc d = pc_quad_desc();
    PickcubeScene *scene;
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeHit hit;
    int i, k;
    for (i = 0; i < 4; i++) {
        for (k = 0; k < 3; k++) interleaved[8 * i + k] = PC_QUAD_POSITIONS[3 * i + k];
        for (k = 3; k < 8; k++) interleaved[8 * i + k] = 1e30f; /* never read as positions */
    }
    d.positions_f32 = interleaved;
    d.position_stride_bytes = 8 * sizeof(float);
    scene = scene_with(&d, 1, NULL, NULL);
    hit = pick(cursor, scene, 0.95, 0.93, 0.02);
    CHECK(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 2);
    CHECK_VEC(hit.point, 1, 1, 0, EPS);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
}

/* Empty meshes are valid and never hit; degenerate triangles never give face hits. */
static void test_empty_and_degenerate(void) {
    static const float pts[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    static const uint32_t tri[3] = {0, 1, 2}; /* collinear: zero area */
    PickcubeMeshDesc empty = pickcube_mesh_desc_default();
    PickcubeMeshDesc flat = pickcube_mesh_desc_default();
    PickcubeScene *a, *b;
    PickcubeCursor *cursor = cursor_with(0.1, PICKCUBE_FILTER_FACE, PICKCUBE_PRIORITY_TOPOLOGY,
                                         PICKCUBE_SHAPE_CUBE);
    flat.positions_f32 = pts;
    flat.position_count = 3;
    flat.triangles = tri;
    flat.triangle_index_count = 3;
    a = scene_with(&empty, 1, NULL, NULL);
    b = scene_with(&flat, 1, NULL, NULL);
    CHECK(pick(cursor, a, 0, 0, 0).kind == PICKCUBE_ENTITY_NONE);
    CHECK(pick(cursor, b, 0.5, 0.0, 0.01).kind == PICKCUBE_ENTITY_NONE);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(a);
    pickcube_scene_release(b);
}

/* One cursor used with several scenes: no state of one scene leaks into picks of another,
 * even when both are at the same commit number with objects in the same slots. */
static void test_one_cursor_many_scenes(void) {
    static const uint32_t no_vertices[1] = {0};
    PickcubeMeshDesc bare = pc_quad_desc();
    PickcubeScene *a, *b;
    PickcubeCursor *cursor = pc_cursor(0.1);
    PickcubeCursorStats stats;
    int i;
    bare.vertices = no_vertices;
    bare.vertex_count = 0;
    a = scene_with(&bare, 1, NULL, NULL);
    b = pc_quad_scene(NULL, NULL);
    for (i = 0; i < 3; i++) {
        PickcubeHit ha = pick(cursor, a, 0.03, 0.03, 0.0);
        PickcubeHit hb = pick(cursor, b, 0.03, 0.03, 0.0);
        PickcubeHit hb2 = pick(cursor, b, 0.031, 0.03, 0.0);
        CHECK(ha.kind == PICKCUBE_ENTITY_EDGE && ha.user_data == 1);
        CHECK(hb.kind == PICKCUBE_ENTITY_VERTEX && hb.element == 0 && hb.user_data == 7);
        CHECK(hb2.kind == PICKCUBE_ENTITY_VERTEX && hb2.element == 0);
    }
    /* The statistics count every pick across the scene changes. */
    CHECK_OK(pickcube_cursor_stats(cursor, &stats));
    CHECK_EQ_U64(stats.picks, 9);
    pickcube_cursor_release(cursor);
    pickcube_scene_release(a);
    pickcube_scene_release(b);
}

int main(void) {
    printf("test_picks\n");
    RUN(test_quad_vertex_beats_nearer_edge_and_face);
    RUN(test_quad_face_and_edge);
    RUN(test_cube_versus_sphere);
    RUN(test_filters_remove_kinds);
    RUN(test_point_cloud_nearest_vertex_wins);
    RUN(test_wire_polyline);
    RUN(test_explicit_vertices_and_face_ids);
    RUN(test_unit_cube);
    RUN(test_inside_closed_versus_open);
    RUN(test_transformed_objects);
    RUN(test_masks_and_user_data);
    RUN(test_ray_picks);
    RUN(test_raycast);
    RUN(test_pick_all_ordering);
    RUN(test_pick_all_two_call_idiom);
    RUN(test_cursor_stats_and_reset);
    RUN(test_instances_and_ties);
    RUN(test_strided_positions);
    RUN(test_empty_and_degenerate);
    RUN(test_one_cursor_many_scenes);
    return pc_finish("test_picks");
}
