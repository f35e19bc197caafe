/*
 * minimal.c: the whole pickcube C interface in one small C99 program.
 *
 * What it shows, in order:
 *   1. create a scene
 *   2. add a mesh (a unit cube: 8 positions, 12 triangles, 6 quad faces)
 *   3. add two objects that instance the mesh (one moved by a transform)
 *   4. commit (publish the edits to the picks)
 *   5. create a cursor (the pick cube around a 3D point)
 *   6. pick at a point: vertex beats edge beats face
 *   7. ray pick (desktop mouse picking)
 *   8. pick-all (every entity in the pick cube, best first; two-call idiom)
 *   9. snap: where a CAD cursor should go (endpoint or midpoint within a tolerance)
 *  10. read an error: a deliberately bad call, its status and its message
 *  11. move an object, commit, pick again, and read the cursor statistics
 *  12. release everything
 *
 * Build (after scripts/install.sh PREFIX):
 *   cc -std=c99 -Wall -Wextra minimal.c $(pkg-config --cflags --libs pickcube) -lm
 * or with CMake: examples-c/CMakeLists.txt, target `minimal`.
 */
#include <pickcube.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Every pickcube function that can fail returns a PickcubeStatus: PICKCUBE_OK (0) or an
 * error code. On failure, pickcube_last_error_message() says which argument, index and value
 * were wrong (the text is thread-local). This helper stops the program on any failure. */
static void check(PickcubeStatus status, const char *what) {
    if (status != PICKCUBE_OK) {
        fprintf(stderr, "%s failed: %s: %s\n", what, pickcube_status_string(status),
                pickcube_last_error_message());
        exit(1);
    }
}

/* A readable name for a hit kind. */
static const char *kind_name(uint32_t kind) {
    switch (kind) {
    case PICKCUBE_ENTITY_VERTEX: return "vertex";
    case PICKCUBE_ENTITY_EDGE: return "edge";
    case PICKCUBE_ENTITY_FACE: return "face";
    case PICKCUBE_ENTITY_INTERIOR: return "interior";
    default: return "none";
    }
}

/* Coordinates for printing with 3 decimals. Results are exact up to double rounding, so a
 * coordinate that is 0 may come back as -1.7e-17, which printf shows as "-0.000". */
static double shown(double v) { return fabs(v) < 5e-4 ? 0.0 : v; }

static void print_hit(const char *label, const PickcubeHit *hit) {
    if (hit->kind == PICKCUBE_ENTITY_NONE) {
        printf("%-10s nothing\n", label);
        return;
    }
    printf("%-10s %-8s element %u of object user_data %llu at (%.3f, %.3f, %.3f), "
           "distance %.4f\n",
           label, kind_name(hit->kind), hit->element, (unsigned long long)hit->user_data,
           hit->point.x, hit->point.y, hit->point.z, hit->distance);
}

int main(void) {
    /* ---- 0. Header and library must agree (same major version). ---------------------- */
    if ((pickcube_version() >> 22) != PICKCUBE_VERSION_MAJOR) {
        fprintf(stderr, "library major %u, header major %u\n", pickcube_version() >> 22,
                (unsigned)PICKCUBE_VERSION_MAJOR);
        return 1;
    }

    /* ---- 1. A scene holds meshes (shared geometry) and objects (mesh + transform). ---- */
    PickcubeScene *scene = NULL;
    check(pickcube_scene_create(&scene), "pickcube_scene_create");

    /* ---- 2. A mesh: the unit cube [0,1]^3. ------------------------------------------- */
    static const float positions[8 * 3] = {
        0, 0, 0,  1, 0, 0,  1, 1, 0,  0, 1, 0, /* bottom ring, z = 0 */
        0, 0, 1,  1, 0, 1,  1, 1, 1,  0, 1, 1, /* top ring,    z = 1 */
    };
    /* Triangles wound counter-clockwise seen from outside (normals point out). */
    static const uint32_t triangles[12 * 3] = {
        0, 2, 1,  0, 3, 2, /* bottom z=0 */
        4, 5, 6,  4, 6, 7, /* top    z=1 */
        0, 1, 5,  0, 5, 4, /* front  y=0 */
        2, 3, 7,  2, 7, 6, /* back   y=1 */
        1, 2, 6,  1, 6, 5, /* right  x=1 */
        3, 0, 4,  3, 4, 7, /* left   x=0 */
    };
    /* Optional face ids, one per triangle: the two triangles of each side are one face, so a
     * pick reports "face 3", not "triangle 7". Without them the library groups adjacent
     * coplanar triangles by itself (the same result here). */
    static const uint32_t face_ids[12] = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5};

    /* Every input struct starts with struct_size and has a *_default() initialiser, so new
     * fields added by later library versions keep their defaults. */
    PickcubeMeshDesc mesh = pickcube_mesh_desc_default();
    mesh.positions_f32 = positions;
    mesh.position_count = 8;
    mesh.triangles = triangles;
    mesh.triangle_index_count = 12 * 3;
    mesh.face_ids = face_ids;
    /* Edges and vertices are derived: the 12 cube edges are feature edges (90 degree
     * dihedral angle > the 30 degree default), the 8 corners are vertices. The arrays are
     * copied: they may be freed when the call returns. */
    PickcubeMeshId cube = 0;
    check(pickcube_scene_add_mesh(scene, &mesh, &cube), "pickcube_scene_add_mesh");

    /* ---- 3. Objects: instances of the mesh. user_data comes back in every hit. --------- */
    PickcubeObjectId near_cube = 0, far_cube = 0;
    check(pickcube_scene_add_object(scene, cube, NULL /* identity */, 100, &near_cube),
          "pickcube_scene_add_object");
    /* Transforms are column-major 4x4 doubles, m[4 * column + row]; translation in m[12..14]. */
    PickcubeTransform moved = pickcube_transform_identity();
    moved.m[12] = 3.0; /* x += 3 */
    check(pickcube_scene_add_object(scene, cube, &moved, 200, &far_cube),
          "pickcube_scene_add_object");

    /* ---- 4. Commit: picks read the last committed snapshot, never half an edit. -------- */
    check(pickcube_scene_commit(scene), "pickcube_scene_commit");

    /* ---- 5. A cursor: the pick cube (half-size = pick distance) and its settings. ------ */
    PickcubeCursorDesc cursor_desc = pickcube_cursor_desc_default();
    cursor_desc.pick_distance = 0.1;                     /* half-size of the pick cube */
    cursor_desc.filter = PICKCUBE_FILTER_ALL;            /* vertices, edges, faces, inside */
    cursor_desc.priority = PICKCUBE_PRIORITY_TOPOLOGY;   /* vertex > edge > face */
    PickcubeCursor *cursor = NULL;
    check(pickcube_cursor_create(&cursor_desc, &cursor), "pickcube_cursor_create");

    /* ---- 6. Point picks (a VR hand, a 3D mouse). ------------------------------------- */
    PickcubeHit hit;
    PickcubeVec3d near_corner = {0.95, 0.97, 1.05};      /* 0.05 from corner (1,1,1) */
    check(pickcube_cursor_pick(cursor, scene, near_corner, &hit), "pickcube_cursor_pick");
    print_hit("corner", &hit); /* vertex 6: the corner wins although faces are nearer */

    PickcubeVec3d near_edge = {0.5, 0.98, 1.02};         /* above the top back edge */
    check(pickcube_cursor_pick(cursor, scene, near_edge, &hit), "pickcube_cursor_pick");
    print_hit("edge", &hit);

    PickcubeVec3d above_face = {3.5, 0.5, 1.05};         /* over the far cube's top */
    check(pickcube_cursor_pick(cursor, scene, above_face, &hit), "pickcube_cursor_pick");
    print_hit("face", &hit); /* face 1 (top) of user_data 200 */

    PickcubeVec3d inside = {0.5, 0.5, 0.5};              /* deep inside the near cube */
    check(pickcube_cursor_pick(cursor, scene, inside, &hit), "pickcube_cursor_pick");
    print_hit("inside", &hit); /* nothing touches the cube: the interior is reported */

    /* ---- 7. Ray pick: the pick cube is placed where the ray first meets a surface. ----- */
    PickcubeRay ray;
    ray.origin.x = 3.5; ray.origin.y = 0.5; ray.origin.z = 10.0;
    ray.direction.x = 0.0; ray.direction.y = 0.0; ray.direction.z = -1.0;
    ray.max_distance = INFINITY;                         /* no limit */
    check(pickcube_cursor_pick_ray(cursor, scene, &ray, &hit), "pickcube_cursor_pick_ray");
    print_hit("ray", &hit); /* the top face of the far cube at z = 1 */
    /* A raycast is the surface hit alone (no pick region); its distance is along the ray. */
    check(pickcube_cursor_raycast(cursor, scene, &ray, &hit), "pickcube_cursor_raycast");
    print_hit("raycast", &hit); /* the same face, 9 along the ray */

    /* ---- 8. Pick-all: every entity meeting the pick cube, best first. ----------------- */
    /* Two-call idiom: capacity 0 asks for the count; then a buffer of that size. */
    size_t count = 0;
    check(pickcube_cursor_pick_all(cursor, scene, near_corner, NULL, 0, &count),
          "pickcube_cursor_pick_all (count)");
    PickcubeHit *hits = (PickcubeHit *)malloc((count ? count : 1) * sizeof *hits);
    if (!hits) return 1;
    check(pickcube_cursor_pick_all(cursor, scene, near_corner, hits, count, &count),
          "pickcube_cursor_pick_all");
    printf("pick-all   %zu hits near the corner:\n", count);
    for (size_t i = 0; i < count; i++) print_hit("  ", &hits[i]);
    free(hits);

    /* ---- 9. Snap: the point a CAD cursor jumps to (FreeCAD Draft-style modes). -------- */
    /* A snap description says which modes are on (PICKCUBE_SNAP_* flags), the tolerance
     * (world units here; pixels with a camera), and optionally a reference point (the last
     * point of a drawing command) and a working plane. With the default priority an
     * endpoint beats a midpoint; a "near" snap never beats a precise one. */
    PickcubeSnapDesc snap_desc = pickcube_snap_desc_default();
    snap_desc.modes = PICKCUBE_SNAP_ENDPOINT | PICKCUBE_SNAP_MIDPOINT;
    snap_desc.tolerance = 0.1;                           /* world units (the default unit) */
    PickcubeVec3d near_middle = {0.53, 0.02, 1.02};      /* near the top front edge's middle */
    PickcubeSnap snap;
    check(pickcube_cursor_snap(cursor, scene, near_middle, &snap_desc, &snap),
          "pickcube_cursor_snap");
    if (snap.mode == PICKCUBE_SNAP_NONE) {
        printf("snap       nothing within the tolerance\n");
    } else {
        /* The corners are 0.53 away, beyond the tolerance: the edge's midpoint wins. `hits`
         * says which entities the snap came from (here the edge). */
        printf("snap       %s at (%.3f, %.3f, %.3f), distance %.4f, from %s element %u of "
               "object user_data %llu\n",
               snap.mode == PICKCUBE_SNAP_ENDPOINT ? "endpoint" : "midpoint",
               shown(snap.point.x), shown(snap.point.y), shown(snap.point.z),
               snap.distance,
               snap.hit_count ? kind_name(snap.hits[0].kind) : "none",
               snap.hit_count ? snap.hits[0].element : 0,
               (unsigned long long)(snap.hit_count ? snap.hits[0].user_data : 0));
    }

    /* ---- 10. Errors: a bad call changes nothing and explains itself. ------------------ */
    PickcubeVec3d bad = {NAN, 0.0, 0.0};
    PickcubeStatus status = pickcube_cursor_pick(cursor, scene, bad, &hit);
    printf("bad call   status %s, message: %s\n", pickcube_status_string(status),
           pickcube_last_error_message());
    if (status != PICKCUBE_ERROR_INVALID_ARGUMENT) return 1; /* it must be rejected */

    /* ---- 11. Dynamic objects: moving one only updates its box; commit to publish. ----- */
    moved.m[12] = 0.0;
    moved.m[13] = 0.0;
    moved.m[14] = 2.0; /* the far cube now sits on top of the near one, z in [2, 3] */
    check(pickcube_object_set_transform(scene, far_cube, &moved),
          "pickcube_object_set_transform");
    check(pickcube_scene_commit(scene), "pickcube_scene_commit");
    PickcubeVec3d above_stack = {0.5, 0.5, 3.05};
    check(pickcube_cursor_pick(cursor, scene, above_stack, &hit), "pickcube_cursor_pick");
    print_hit("moved", &hit); /* the top face of user_data 200, now at z = 3 */

    /* The cursor counts its work: picks, coherence-cache hits (picks answered without an
     * exact recomputation because the cursor stayed in its neutral zone), exact primitive
     * tests and tree nodes visited. Snaps count as picks. */
    PickcubeCursorStats stats;
    check(pickcube_cursor_stats(cursor, &stats), "pickcube_cursor_stats");
    printf("stats      picks %llu, cache hits %llu, exact computations %llu, nodes %llu\n",
           (unsigned long long)stats.picks, (unsigned long long)stats.cache_hits,
           (unsigned long long)stats.exact_computations,
           (unsigned long long)stats.nodes_visited);

    /* ---- 12. Release: handles are the only memory the library hands out. -------------- */
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene); /* frees its meshes and objects too */
    return 0;
}
