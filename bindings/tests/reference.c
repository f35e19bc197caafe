/* The reference transcript: one fixed scene, cursor and snap script run through the C
 * interface, every result printed with its doubles as exact bit patterns. The C++ binding's
 * test (bindings/cpp/tests/test_pickcube_hpp.cpp) and the C# binding's test
 * (bindings/csharp/tests/TestPickcube.cs) run the same script through their bindings and
 * print the same transcript; scripts/test-bindings.sh requires the three to be identical.
 *
 * The script (keep the three implementations in step):
 *   meshes   cube    unit cube [0,1]^3, packed float positions, 12 triangles
 *            quad    2 x 1 in z = 0, float positions interleaved with normals (stride 24)
 *            tri64   one triangle, double positions
 *            wire    a 3-segment polyline (0,0,0) (1,0,0) (1,1,0) (2,1,0), no triangles
 *            extra   a quad, added and removed again (remove_mesh)
 *   objects  A cube identity ud 101; B cube at (3,0,0) ud 102; C quad at (0,0,2) ud 103;
 *            D tri64 by a row-major scale 2 + translation (0,3,0), ud 104, mask 2;
 *            E wire at (0,-3,0) ud 105 then set_user_data 1050; F cube, removed; commit;
 *            B moved to (3,0,0.25); commit.
 *   cursors  c1 default, distance 0.1; c2 sphere, nearest, distance 0.15, no interior,
 *            object mask 1; c3 distance 0.6 (pick_all).
 *   picks    c1 and c2 at 9 fixed points and a 40-point sweep, 5 rays; c3 pick_all at
 *            3 points; c1 statistics (picks), reset, statistics.
 *   snaps    special points on A; an exact circle on edge 0 of quad; desc s1 (tolerance
 *            0.15) and s2 (s1 + reference, working plane z = 1 with grid 0.25, hysteresis
 *            0.2); snap with s1 and s2 at 3 fixed points and a 20-point sweep; snap_ray
 *            with both; snap_candidates with s2 at one point.
 */
#include "pickcube.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void ok(PickcubeStatus s, const char *what) {
    if (s != PICKCUBE_OK) {
        fprintf(stderr, "%s: %s: %s\n", what, pickcube_status_string(s),
                pickcube_last_error_message());
        exit(1);
    }
}

static void d(double v) {
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    printf(" %016" PRIx64, b);
}

static void v3(PickcubeVec3d v) {
    d(v.x);
    d(v.y);
    d(v.z);
}

static void hit(const PickcubeHit *h) {
    printf(" [%u %u %" PRIu64 " %" PRIu64 " %" PRIu64 " %u", h->kind, h->element, h->object_id,
           h->user_data, h->mesh_id, h->triangle);
    v3(h->point);
    v3(h->normal);
    d(h->distance);
    d(h->edge_parameter);
    printf("]");
}

static void snap(const PickcubeSnap *s) {
    printf(" %u %u", s->mode, s->index);
    v3(s->point);
    d(s->distance);
    printf(" %u %u", s->rule, s->hit_count);
    for (uint32_t i = 0; i < s->hit_count && i < 2; i++) hit(&s->hits[i]);
    printf(" %u %u", s->guide_kind, s->candidate_count);
    v3(s->guide_from);
    v3(s->guide_to);
    v3(s->guide_centre);
    v3(s->guide_normal);
    d(s->guide_radius);
    v3(s->cursor);
    d(s->tolerance);
}

static void candidate(const PickcubeSnapCandidate *s) {
    printf(" %u %u", s->mode, s->index);
    v3(s->point);
    d(s->distance);
    printf(" %u %u", s->rule, s->hit_count);
    for (uint32_t i = 0; i < s->hit_count && i < 2; i++) hit(&s->hits[i]);
    printf(" %u %u %u", s->guide_kind, s->winner, s->sticky);
    v3(s->guide_from);
    v3(s->guide_to);
    v3(s->guide_centre);
    v3(s->guide_normal);
    d(s->guide_radius);
}

static PickcubeVec3d vec(double x, double y, double z) {
    PickcubeVec3d v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static const double FIXED[9][3] = {
    {0.95, 0.93, 1.02}, {0.5, 0.5, 0.5}, {0.5, 0.5, 1.05}, {1.05, 0.5, 1.05}, {3.5, 0.5, 0.2},
    {1.9, 0.9, 2.03},   {0.3, 3.3, 0.02}, {0.5, -2.95, 0.03}, {10, 10, 10}};
static const double RAYS[5][7] = {{0.5, 0.5, 5, 0, 0, -1, INFINITY},
                                  {-5, 0.5, 0.5, 1, 0, 0, INFINITY},
                                  {0.98, 0.98, 5, 0, 0, -1, 10},
                                  {1.5, -2.5, 3, 0, -0.2, -1, INFINITY},
                                  {20, 20, 20, 1, 1, 1, INFINITY}};
static const double ALL[3][3] = {{1, 1, 1}, {0.5, 0.5, 0.5}, {1.5, 0.5, 1.5}};
static const double SNAPS[3][3] = {{0.48, 0.52, 1.01}, {1.02, 0.49, 2.0}, {0.5, 0.0, 1.0}};

int main(void) {
    static const float cube[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const uint32_t cube_tris[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                         3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
    static const float quad[] = {0, 0, 0, 0, 0, 1, 2, 0, 0, 0, 0, 1,
                                 2, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1};
    static const uint32_t quad_tris[] = {0, 1, 2, 0, 2, 3};
    static const double tri64[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const uint32_t tri_tris[] = {0, 1, 2};
    static const float wire[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 2, 1, 0};
    static const uint32_t wire_offsets[] = {0, 4};
    static const uint32_t wire_indices[] = {0, 1, 2, 3};
    static const double rows[16] = {2, 0, 0, 0, 0, 2, 0, 3, 0, 0, 2, 0, 0, 0, 0, 1};

    PickcubeScene *scene = NULL;
    ok(pickcube_scene_create(&scene), "scene_create");
    PickcubeMeshDesc md = pickcube_mesh_desc_default();
    md.positions_f32 = cube;
    md.position_count = 8;
    md.triangles = cube_tris;
    md.triangle_index_count = 36;
    PickcubeMeshId m_cube, m_quad, m_tri, m_wire, m_extra;
    ok(pickcube_scene_add_mesh(scene, &md, &m_cube), "cube");
    md = pickcube_mesh_desc_default();
    md.positions_f32 = quad;
    md.position_count = 4;
    md.position_stride_bytes = 24;
    md.triangles = quad_tris;
    md.triangle_index_count = 6;
    ok(pickcube_scene_add_mesh(scene, &md, &m_quad), "quad");
    ok(pickcube_scene_add_mesh(scene, &md, &m_extra), "extra");
    md = pickcube_mesh_desc_default();
    md.positions_f64 = tri64;
    md.position_count = 3;
    md.triangles = tri_tris;
    md.triangle_index_count = 3;
    ok(pickcube_scene_add_mesh(scene, &md, &m_tri), "tri64");
    md = pickcube_mesh_desc_default();
    md.positions_f32 = wire;
    md.position_count = 4;
    md.edge_offsets = wire_offsets;
    md.edge_count = 1;
    md.edge_indices = wire_indices;
    md.edge_index_count = 4;
    ok(pickcube_scene_add_mesh(scene, &md, &m_wire), "wire");
    ok(pickcube_scene_remove_mesh(scene, m_extra), "remove_mesh");

    PickcubeObjectId a, b, c, dd, e, f;
    PickcubeTransform t = pickcube_transform_identity();
    ok(pickcube_scene_add_object(scene, m_cube, &t, 101, &a), "A");
    t.m[12] = 3;
    ok(pickcube_scene_add_object(scene, m_cube, &t, 102, &b), "B");
    t = pickcube_transform_identity();
    t.m[14] = 2;
    ok(pickcube_scene_add_object(scene, m_quad, &t, 103, &c), "C");
    t = pickcube_transform_from_row_major(rows);
    ok(pickcube_scene_add_object(scene, m_tri, &t, 104, &dd), "D");
    ok(pickcube_object_set_mask(scene, dd, 2), "mask");
    t = pickcube_transform_identity();
    t.m[13] = -3;
    ok(pickcube_scene_add_object(scene, m_wire, &t, 105, &e), "E");
    ok(pickcube_object_set_user_data(scene, e, 1050), "user_data");
    ok(pickcube_scene_add_object(scene, m_cube, NULL, 106, &f), "F");
    ok(pickcube_scene_remove_object(scene, f), "remove_object");
    ok(pickcube_scene_commit(scene), "commit");
    t = pickcube_transform_identity();
    t.m[12] = 3;
    t.m[14] = 0.25;
    ok(pickcube_object_set_transform(scene, b, &t), "set_transform");
    ok(pickcube_scene_commit(scene), "commit 2");
    printf("ids %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64
           " %" PRIu64 " %" PRIu64 " %" PRIu64 "\n",
           m_cube, m_quad, m_tri, m_wire, a, b, c, dd, e, f);

    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    cd.pick_distance = 0.1;
    PickcubeCursor *c1, *c2, *c3;
    ok(pickcube_cursor_create(&cd, &c1), "c1");
    cd.shape = PICKCUBE_SHAPE_SPHERE;
    cd.priority = PICKCUBE_PRIORITY_NEAREST;
    cd.pick_distance = 0.15;
    cd.filter = PICKCUBE_FILTER_VERTEX | PICKCUBE_FILTER_EDGE | PICKCUBE_FILTER_FACE;
    cd.object_mask = 1;
    ok(pickcube_cursor_create(&cd, &c2), "c2");
    cd = pickcube_cursor_desc_default();
    ok(pickcube_cursor_create(&cd, &c3), "c3");
    cd.pick_distance = 0.6;
    ok(pickcube_cursor_set_desc(c3, &cd), "set_desc");

    PickcubeCursor *cursors[2] = {c1, c2};
    for (int k = 0; k < 2; k++) {
        PickcubeHit h;
        for (int i = 0; i < 9; i++) {
            ok(pickcube_cursor_pick(cursors[k], scene, vec(FIXED[i][0], FIXED[i][1], FIXED[i][2]),
                                    &h),
               "pick");
            printf("pick c%d f%d", k + 1, i);
            hit(&h);
            printf("\n");
        }
        for (int i = 0; i < 40; i++) {
            PickcubeVec3d p = vec(-0.05 + 0.055 * i, 0.02 + 0.026 * i, 0.97 + 0.028 * i);
            ok(pickcube_cursor_pick(cursors[k], scene, p, &h), "sweep");
            printf("pick c%d s%d", k + 1, i);
            hit(&h);
            printf("\n");
        }
        for (int i = 0; i < 5; i++) {
            PickcubeRay r;
            r.origin = vec(RAYS[i][0], RAYS[i][1], RAYS[i][2]);
            r.direction = vec(RAYS[i][3], RAYS[i][4], RAYS[i][5]);
            r.max_distance = RAYS[i][6];
            ok(pickcube_cursor_pick_ray(cursors[k], scene, &r, &h), "ray");
            printf("ray c%d r%d", k + 1, i);
            hit(&h);
            printf("\n");
            ok(pickcube_cursor_raycast(cursors[k], scene, &r, &h), "raycast");
            printf("cast c%d r%d", k + 1, i);
            hit(&h);
            printf("\n");
        }
    }
    for (int i = 0; i < 3; i++) {
        PickcubeVec3d p = vec(ALL[i][0], ALL[i][1], ALL[i][2]);
        size_t count = 0;
        ok(pickcube_cursor_pick_all(c3, scene, p, NULL, 0, &count), "pick_all count");
        PickcubeHit *hits = (PickcubeHit *)calloc(count ? count : 1, sizeof *hits);
        size_t got = 0;
        ok(pickcube_cursor_pick_all(c3, scene, p, hits, count, &got), "pick_all");
        printf("all a%d %zu", i, got);
        for (size_t j = 0; j < got; j++) hit(&hits[j]);
        printf("\n");
        free(hits);
    }
    PickcubeCursorStats st;
    ok(pickcube_cursor_stats(c1, &st), "stats");
    printf("stats c1 %" PRIu64 "\n", st.picks);
    ok(pickcube_cursor_reset(c1), "reset");
    ok(pickcube_cursor_stats(c1, &st), "stats");
    printf("stats c1 reset %" PRIu64 "\n", st.picks);

    /* Snapping. */
    PickcubeVec3d special[2];
    special[0] = vec(0.5, 0.5, 1.0);
    special[1] = vec(0.25, 0.25, 1.0);
    ok(pickcube_cursor_set_special_points(c1, a, special, 2), "special points");
    PickcubeEdgeCircle circle;
    memset(&circle, 0, sizeof circle);
    circle.edge = 0;
    circle.centre = vec(1, 0.5, 0);
    circle.normal = vec(0, 0, 1);
    circle.radius = 0.5;
    ok(pickcube_cursor_set_edge_circles(c1, m_quad, &circle, 1), "edge circles");
    PickcubeSnapDesc s1 = pickcube_snap_desc_default();
    s1.tolerance = 0.15;
    PickcubeSnapDesc s2 = s1;
    s2.has_reference = 1;
    s2.reference = vec(0, 0, 1);
    s2.has_working_plane = 1;
    s2.plane_origin = vec(0, 0, 1);
    s2.plane_normal = vec(0, 0, 1);
    s2.plane_u_axis = vec(1, 0, 0);
    s2.grid_spacing[0] = 0.25;
    s2.grid_spacing[1] = 0.25;
    s2.hysteresis = 0.2;
    const PickcubeSnapDesc *descs[2] = {&s1, &s2};
    for (int k = 0; k < 2; k++) {
        PickcubeSnap s;
        for (int i = 0; i < 3; i++) {
            ok(pickcube_cursor_snap(c1, scene, vec(SNAPS[i][0], SNAPS[i][1], SNAPS[i][2]),
                                    descs[k], &s),
               "snap");
            printf("snap s%d f%d", k + 1, i);
            snap(&s);
            printf("\n");
        }
        for (int i = 0; i < 20; i++) {
            PickcubeVec3d p = vec(0.05 * i, 0.5 + 0.03 * i, 1.02 - 0.01 * i);
            ok(pickcube_cursor_snap(c1, scene, p, descs[k], &s), "snap sweep");
            printf("snap s%d s%d", k + 1, i);
            snap(&s);
            printf("\n");
        }
        PickcubeRay r;
        r.origin = vec(0.5, 0.45, 5);
        r.direction = vec(0, 0, -1);
        r.max_distance = INFINITY;
        ok(pickcube_cursor_snap_ray(c1, scene, &r, descs[k], &s), "snap_ray");
        printf("snapray s%d", k + 1);
        snap(&s);
        printf("\n");
    }
    {
        size_t count = 0;
        PickcubeVec3d p = vec(0.52, 0.5, 1.01);
        ok(pickcube_cursor_snap_candidates(c1, scene, p, &s2, NULL, 0, &count), "cand count");
        PickcubeSnapCandidate *cs =
            (PickcubeSnapCandidate *)calloc(count ? count : 1, sizeof *cs);
        size_t got = 0;
        ok(pickcube_cursor_snap_candidates(c1, scene, p, &s2, cs, count, &got), "candidates");
        printf("candidates %zu\n", got);
        for (size_t j = 0; j < got; j++) {
            printf("candidate %zu", j);
            candidate(&cs[j]);
            printf("\n");
        }
        free(cs);
    }
    pickcube_cursor_release(c1);
    pickcube_cursor_release(c2);
    pickcube_cursor_release(c3);
    pickcube_scene_release(scene);
    printf("end\n");
    return 0;
}
