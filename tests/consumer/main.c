/* A tiny program outside the pickcube build: it only sees the installed header and library
 * (found by CMake's find_package(pickcube CONFIG) or by pkg-config). */
#include <pickcube.h>

#include <stdio.h>

int main(void) {
    static const float positions[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const uint32_t triangles[6] = {0, 1, 2, 0, 2, 3};
    PickcubeScene *scene = NULL;
    PickcubeCursor *cursor = NULL;
    PickcubeMeshDesc mesh = pickcube_mesh_desc_default();
    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    PickcubeMeshId mesh_id = 0;
    PickcubeObjectId object = 0;
    PickcubeVec3d p = {0.95, 0.93, 0.02};
    PickcubeHit hit;
    int ok;

    if ((pickcube_version() >> 22) != PICKCUBE_VERSION_MAJOR) {
        fprintf(stderr, "library version %u does not match the header\n", pickcube_version());
        return 1;
    }
    mesh.positions_f32 = positions;
    mesh.position_count = 4;
    mesh.triangles = triangles;
    mesh.triangle_index_count = 6;
    cd.pick_distance = 0.1;
    ok = pickcube_scene_create(&scene) == PICKCUBE_OK &&
         pickcube_scene_add_mesh(scene, &mesh, &mesh_id) == PICKCUBE_OK &&
         pickcube_scene_add_object(scene, mesh_id, NULL, 42, &object) == PICKCUBE_OK &&
         pickcube_scene_commit(scene) == PICKCUBE_OK &&
         pickcube_cursor_create(&cd, &cursor) == PICKCUBE_OK &&
         pickcube_cursor_pick(cursor, scene, p, &hit) == PICKCUBE_OK;
    if (!ok) {
        fprintf(stderr, "pickcube call failed: %s\n", pickcube_last_error_message());
        return 1;
    }
    ok = hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 2 && hit.user_data == 42;
    printf("consumer: pickcube %u.%u.%u, hit kind %u element %u user data %llu: %s\n",
           pickcube_version() >> 22, (pickcube_version() >> 12) & 0x3FF,
           pickcube_version() & 0xFFF, hit.kind, hit.element,
           (unsigned long long)hit.user_data, ok ? "ok" : "WRONG");
    pickcube_cursor_release(cursor);
    pickcube_scene_release(scene);
    return ok ? 0 : 1;
}
