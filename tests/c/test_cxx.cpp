// Conformance: the header compiles as C++17 (-Wall -Wextra -Werror -pedantic), its types
// have the same layout as in C, and the API is callable from C++.
#include "pickcube.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <type_traits>

static_assert(std::is_standard_layout<PickcubeHit>::value, "PickcubeHit is standard layout");
static_assert(std::is_trivially_copyable<PickcubeHit>::value, "PickcubeHit is POD");
static_assert(std::is_trivially_copyable<PickcubeMeshDesc>::value, "PickcubeMeshDesc is POD");
static_assert(sizeof(PickcubeHit) == 104, "PickcubeHit size");
static_assert(offsetof(PickcubeHit, edge_parameter) == 96, "PickcubeHit layout");
static_assert(sizeof(PickcubeCursorDesc) == 80, "PickcubeCursorDesc size");
static_assert(sizeof(PickcubeTransform) == 128, "PickcubeTransform size");
static_assert(std::is_same<PickcubeStatus, int32_t>::value, "status is int32_t");
static_assert(std::is_same<PickcubeObjectId, uint64_t>::value, "ids are uint64_t");

namespace {

struct SceneDeleter {
    void operator()(PickcubeScene *scene) const noexcept { pickcube_scene_release(scene); }
};
struct CursorDeleter {
    void operator()(PickcubeCursor *cursor) const noexcept { pickcube_cursor_release(cursor); }
};

int failures = 0;

void check(bool ok, const char *what) {
    if (!ok) {
        std::fprintf(stderr, "CHECK failed: %s (%s)\n", what, pickcube_last_error_message());
        ++failures;
    }
}

}  // namespace

int main() {
    std::printf("test_cxx\n");
    static const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const uint32_t triangles[] = {0, 1, 2, 0, 2, 3};
    PickcubeScene *raw_scene = nullptr;
    check(pickcube_scene_create(&raw_scene) == PICKCUBE_OK, "scene_create");
    std::unique_ptr<PickcubeScene, SceneDeleter> scene(raw_scene);

    PickcubeMeshDesc desc = pickcube_mesh_desc_default();
    desc.positions_f32 = positions;
    desc.position_count = 4;
    desc.triangles = triangles;
    desc.triangle_index_count = 6;
    PickcubeMeshId mesh = 0;
    check(pickcube_scene_add_mesh(scene.get(), &desc, &mesh) == PICKCUBE_OK, "add_mesh");
    PickcubeObjectId object = 0;
    const PickcubeTransform t = pickcube_transform_identity();
    check(pickcube_scene_add_object(scene.get(), mesh, &t, 7, &object) == PICKCUBE_OK,
          "add_object");
    check(pickcube_scene_commit(scene.get()) == PICKCUBE_OK, "commit");

    PickcubeCursorDesc cd = pickcube_cursor_desc_default();
    cd.pick_distance = 0.1;
    PickcubeCursor *raw_cursor = nullptr;
    check(pickcube_cursor_create(&cd, &raw_cursor) == PICKCUBE_OK, "cursor_create");
    std::unique_ptr<PickcubeCursor, CursorDeleter> cursor(raw_cursor);

    PickcubeHit hit{};
    check(pickcube_cursor_pick(cursor.get(), scene.get(), PickcubeVec3d{0.95, 0.93, 0.02}, &hit) ==
              PICKCUBE_OK,
          "pick");
    check(hit.kind == PICKCUBE_ENTITY_VERTEX && hit.element == 2 && hit.user_data == 7,
          "vertex hit");
    check(std::fabs(hit.point.x - 1.0) < 1e-12 && std::fabs(hit.point.y - 1.0) < 1e-12, "point");
    check(pickcube_cursor_pick(cursor.get(), nullptr, PickcubeVec3d{0, 0, 0}, &hit) ==
              PICKCUBE_ERROR_NULL_ARGUMENT,
          "null scene");
    check(std::strcmp(pickcube_status_string(PICKCUBE_ERROR_BUSY), "PICKCUBE_ERROR_BUSY") == 0,
          "status string");
    check(pickcube_struct_size(PICKCUBE_STRUCT_HIT) == sizeof(PickcubeHit), "layout query");
    std::printf("test_cxx: %d failed\n", failures);
    return failures == 0 ? 0 : 1;
}
