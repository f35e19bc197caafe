// Tests of bindings/cpp/pickcube.hpp. Compiled as C++17 and C++20 with -Wall -Wextra
// -Werror, and once with -fno-exceptions (PICKCUBE_NO_EXCEPTIONS: only the try_* API).
//
//   test_pickcube_hpp [TRANSCRIPT_FILE]
//
// 1. Ownership: the C create/release functions are interposed (this executable defines
//    them and forwards to the library's through dlsym(RTLD_NEXT)), so the test counts
//    exactly how many handles were created and released: moves transfer, moved-from owners
//    release nothing, every handle is released exactly once.
// 2. Errors: pickcube::Error carries the status and the library's message; the try_*
//    functions return them in a Result without throwing.
// 3. Equality with the C API: the reference script of bindings/tests/reference.c is run
//    through the wrapper, and every pick and snap is repeated with the raw C function on the
//    same scene (a second cursor with the same settings and history) and compared field by
//    field, bit for bit.
// 4. The transcript of the script (same format as reference.c) is written to
//    TRANSCRIPT_FILE; scripts/test-bindings.sh compares it with the C program's.
#include "pickcube.hpp"
#include "pickcube.hpp"  // the header guards allow a second include

#include <dlfcn.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

// ---------------------------------------------------------------- interposed C functions
namespace {
int g_scene_creates = 0, g_scene_releases = 0, g_cursor_creates = 0, g_cursor_releases = 0;

template <class F>
F next_symbol(const char *name) {
    void *p = dlsym(RTLD_NEXT, name);
    if (p == nullptr) {
        std::fprintf(stderr, "dlsym(%s) failed\n", name);
        std::abort();
    }
    F f;
    std::memcpy(&f, &p, sizeof f);
    return f;
}
}  // namespace

extern "C" {
PickcubeStatus pickcube_scene_create(PickcubeScene **out) {
    static auto real = next_symbol<PickcubeStatus (*)(PickcubeScene **)>("pickcube_scene_create");
    PickcubeStatus s = real(out);
    if (s == PICKCUBE_OK) ++g_scene_creates;
    return s;
}
void pickcube_scene_release(PickcubeScene *scene) {
    static auto real = next_symbol<void (*)(PickcubeScene *)>("pickcube_scene_release");
    if (scene != nullptr) ++g_scene_releases;
    real(scene);
}
PickcubeStatus pickcube_cursor_create(const PickcubeCursorDesc *desc, PickcubeCursor **out) {
    static auto real = next_symbol<PickcubeStatus (*)(const PickcubeCursorDesc *, PickcubeCursor **)>(
        "pickcube_cursor_create");
    PickcubeStatus s = real(desc, out);
    if (s == PICKCUBE_OK) ++g_cursor_creates;
    return s;
}
void pickcube_cursor_release(PickcubeCursor *cursor) {
    static auto real = next_symbol<void (*)(PickcubeCursor *)>("pickcube_cursor_release");
    if (cursor != nullptr) ++g_cursor_releases;
    real(cursor);
}
}

// ---------------------------------------------------------------- tiny test framework
namespace {
int g_checks = 0, g_failures = 0;

#define T_CHECK(cond)                                                                    \
    do {                                                                                 \
        ++g_checks;                                                                      \
        if (!(cond)) {                                                                   \
            ++g_failures;                                                                \
            std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                                \
    } while (0)

template <class T>
T unwrap(pickcube::Result<T> r, const char *what) {
    if (!r.ok()) {
        std::fprintf(stderr, "%s failed: %s: %s\n", what, pickcube::status_name(r.status()),
                     r.message().c_str());
        std::abort();
    }
    return std::move(r).value();
}
void unwrap(pickcube::Result<void> r, const char *what) {
    if (!r.ok()) {
        std::fprintf(stderr, "%s failed: %s: %s\n", what, pickcube::status_name(r.status()),
                     r.message().c_str());
        std::abort();
    }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_vec(const PickcubeVec3d &a, const PickcubeVec3d &b) {
    return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}
bool same_hit(const pickcube::Hit &a, const PickcubeHit &b) {
    return static_cast<uint32_t>(a.kind) == b.kind && a.element == b.element &&
           a.object.value == b.object_id && a.user_data == b.user_data &&
           a.mesh.value == b.mesh_id && a.triangle == b.triangle && same_vec(a.point, b.point) &&
           same_vec(a.normal, b.normal) && same_bits(a.distance, b.distance) &&
           same_bits(a.edge_parameter, b.edge_parameter);
}
bool same_snap(const pickcube::Snap &a, const PickcubeSnap &b) {
    return a.mode == b.mode && a.index == b.index && same_vec(a.point, b.point) &&
           same_bits(a.distance, b.distance) && a.rule == b.rule && a.hit_count == b.hit_count &&
           same_hit(a.hits[0], b.hits[0]) && same_hit(a.hits[1], b.hits[1]) &&
           a.guide.kind == b.guide_kind && a.candidate_count == b.candidate_count &&
           same_vec(a.guide.from, b.guide_from) && same_vec(a.guide.to, b.guide_to) &&
           same_vec(a.guide.centre, b.guide_centre) && same_vec(a.guide.normal, b.guide_normal) &&
           same_bits(a.guide.radius, b.guide_radius) && same_vec(a.cursor, b.cursor) &&
           same_bits(a.tolerance, b.tolerance);
}
bool same_candidate(const pickcube::SnapCandidate &a, const PickcubeSnapCandidate &b) {
    return a.mode == b.mode && a.index == b.index && same_vec(a.point, b.point) &&
           same_bits(a.distance, b.distance) && a.rule == b.rule && a.hit_count == b.hit_count &&
           same_hit(a.hits[0], b.hits[0]) && same_hit(a.hits[1], b.hits[1]) &&
           a.guide.kind == b.guide_kind && a.winner == (b.winner != 0) &&
           a.sticky == (b.sticky != 0) && same_vec(a.guide.from, b.guide_from) &&
           same_vec(a.guide.to, b.guide_to) && same_vec(a.guide.centre, b.guide_centre) &&
           same_vec(a.guide.normal, b.guide_normal) && same_bits(a.guide.radius, b.guide_radius);
}

// ---------------------------------------------------------------- transcript output
FILE *g_out = nullptr;

void d(double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    std::fprintf(g_out, " %016" PRIx64, b);
}
void v3(const pickcube::Vec3 &v) {
    d(v.x);
    d(v.y);
    d(v.z);
}
void put_hit(const pickcube::Hit &h) {
    std::fprintf(g_out, " [%u %u %" PRIu64 " %" PRIu64 " %" PRIu64 " %u",
                 static_cast<unsigned>(h.kind), h.element, h.object.value, h.user_data,
                 h.mesh.value, h.triangle);
    v3(h.point);
    v3(h.normal);
    d(h.distance);
    d(h.edge_parameter);
    std::fprintf(g_out, "]");
}
void put_guide(const pickcube::SnapGuide &g) {
    v3(g.from);
    v3(g.to);
    v3(g.centre);
    v3(g.normal);
    d(g.radius);
}
void put_snap(const pickcube::Snap &s) {
    std::fprintf(g_out, " %u %u", s.mode, s.index);
    v3(s.point);
    d(s.distance);
    std::fprintf(g_out, " %u %u", s.rule, s.hit_count);
    for (uint32_t i = 0; i < s.hit_count && i < 2; i++) put_hit(s.hits[i]);
    std::fprintf(g_out, " %u %u", s.guide.kind, s.candidate_count);
    put_guide(s.guide);
    v3(s.cursor);
    d(s.tolerance);
}
void put_candidate(const pickcube::SnapCandidate &s) {
    std::fprintf(g_out, " %u %u", s.mode, s.index);
    v3(s.point);
    d(s.distance);
    std::fprintf(g_out, " %u %u", s.rule, s.hit_count);
    for (uint32_t i = 0; i < s.hit_count && i < 2; i++) put_hit(s.hits[i]);
    std::fprintf(g_out, " %u %u %u", s.guide.kind, s.winner ? 1u : 0u, s.sticky ? 1u : 0u);
    put_guide(s.guide);
}

// ---------------------------------------------------------------- the reference scene
const float kCube[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
const uint32_t kCubeTris[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                              3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
struct Vertex {  // an interleaved vertex buffer: position and normal
    float px, py, pz, nx, ny, nz;
};
const Vertex kQuad[] = {
    {0, 0, 0, 0, 0, 1}, {2, 0, 0, 0, 0, 1}, {2, 1, 0, 0, 0, 1}, {0, 1, 0, 0, 0, 1}};
const uint32_t kQuadTris[] = {0, 1, 2, 0, 2, 3};
const double kTri64[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
const uint32_t kTriTris[] = {0, 1, 2};
const float kWire[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 2, 1, 0};
const uint32_t kWireOffsets[] = {0, 4};
const uint32_t kWireIndices[] = {0, 1, 2, 3};
const double kRows[16] = {2, 0, 0, 0, 0, 2, 0, 3, 0, 0, 2, 0, 0, 0, 0, 1};

const double kFixed[9][3] = {{0.95, 0.93, 1.02}, {0.5, 0.5, 0.5},   {0.5, 0.5, 1.05},
                             {1.05, 0.5, 1.05},  {3.5, 0.5, 0.2},   {1.9, 0.9, 2.03},
                             {0.3, 3.3, 0.02},   {0.5, -2.95, 0.03}, {10, 10, 10}};
const double kRays[5][7] = {{0.5, 0.5, 5, 0, 0, -1, HUGE_VAL},
                            {-5, 0.5, 0.5, 1, 0, 0, HUGE_VAL},
                            {0.98, 0.98, 5, 0, 0, -1, 10},
                            {1.5, -2.5, 3, 0, -0.2, -1, HUGE_VAL},
                            {20, 20, 20, 1, 1, 1, HUGE_VAL}};
const double kAll[3][3] = {{1, 1, 1}, {0.5, 0.5, 0.5}, {1.5, 0.5, 1.5}};
const double kSnaps[3][3] = {{0.48, 0.52, 1.01}, {1.02, 0.49, 2.0}, {0.5, 0.0, 1.0}};

struct RawCursor {  // the C API's side of the comparison
    PickcubeCursor *p = nullptr;
    explicit RawCursor(const PickcubeCursorDesc &d) {
        if (pickcube_cursor_create(&d, &p) != PICKCUBE_OK) std::abort();
    }
    ~RawCursor() { pickcube_cursor_release(p); }
    RawCursor(const RawCursor &) = delete;
    RawCursor &operator=(const RawCursor &) = delete;
};

void run_reference_script() {
    using namespace pickcube;
    Scene scene = unwrap(Scene::try_create(), "scene");
    MeshDesc cube{Positions(Span<const float>(kCube)), Span<const uint32_t>(kCubeTris)};
    MeshId m_cube = unwrap(scene.try_add_mesh(cube), "cube");
    MeshDesc quad(Positions::of(Span<const Vertex>(kQuad), offsetof(Vertex, px)),
                  Span<const uint32_t>(kQuadTris));
    T_CHECK(quad.positions.stride_bytes == 24 && quad.positions.count == 4);
    MeshId m_quad = unwrap(scene.try_add_mesh(quad), "quad");
    MeshId m_extra = unwrap(scene.try_add_mesh(quad), "extra");
    MeshId m_tri = unwrap(scene.try_add_mesh(MeshDesc(Positions(kTri64, 3), kTriTris)), "tri64");
    MeshDesc wire;
    wire.positions = Positions(Span<const float>(kWire));
    wire.edge_offsets = kWireOffsets;
    wire.edge_indices = kWireIndices;
    MeshId m_wire = unwrap(scene.try_add_mesh(wire), "wire");
    unwrap(scene.try_remove_mesh(m_extra), "remove_mesh");

    ObjectId a = unwrap(scene.try_add_object(m_cube, identity(), 101), "A");
    ObjectId b = unwrap(scene.try_add_object(m_cube, translation(3, 0, 0), 102), "B");
    ObjectId c = unwrap(scene.try_add_object(m_quad, translation(0, 0, 2), 103), "C");
    ObjectId dd = unwrap(scene.try_add_object(m_tri, from_row_major(kRows), 104), "D");
    unwrap(scene.try_set_mask(dd, 2), "mask");
    ObjectId e = unwrap(scene.try_add_object(m_wire, translation(0, -3, 0), 105), "E");
    unwrap(scene.try_set_user_data(e, 1050), "user_data");
    ObjectId f = unwrap(scene.try_add_object(m_cube, identity(), 106), "F");
    unwrap(scene.try_remove_object(f), "remove_object");
    unwrap(scene.try_commit(), "commit");
    unwrap(scene.try_set_transform(b, translation(3, 0, 0.25)), "set_transform");
    unwrap(scene.try_commit(), "commit 2");
    std::fprintf(g_out,
                 "ids %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64
                 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 "\n",
                 m_cube.value, m_quad.value, m_tri.value, m_wire.value, a.value, b.value, c.value,
                 dd.value, e.value, f.value);

    CursorDesc d1 = cursor_desc(0.1);
    CursorDesc d2 = cursor_desc(0.15);
    d2.shape = PICKCUBE_SHAPE_SPHERE;
    d2.priority = PICKCUBE_PRIORITY_NEAREST;
    d2.filter = PICKCUBE_FILTER_VERTEX | PICKCUBE_FILTER_EDGE | PICKCUBE_FILTER_FACE;
    d2.object_mask = 1;
    Cursor c1 = unwrap(Cursor::try_create(d1), "c1");
    Cursor c2 = unwrap(Cursor::try_create(d2), "c2");
    Cursor c3 = unwrap(Cursor::try_create(), "c3");
    unwrap(c3.try_set_desc(cursor_desc(0.6)), "set_desc");
    RawCursor r1(d1), r2(d2), r3(cursor_desc(0.6));

    Cursor *cursors[2] = {&c1, &c2};
    RawCursor *raws[2] = {&r1, &r2};
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < 9; i++) {
            Vec3 p{kFixed[i][0], kFixed[i][1], kFixed[i][2]};
            Hit h = unwrap(cursors[k]->try_pick(scene, p), "pick");
            PickcubeHit raw;
            pickcube_cursor_pick(raws[k]->p, scene.get(), p, &raw);
            T_CHECK(same_hit(h, raw));
            std::fprintf(g_out, "pick c%d f%d", k + 1, i);
            put_hit(h);
            std::fprintf(g_out, "\n");
        }
        for (int i = 0; i < 40; i++) {
            Vec3 p{-0.05 + 0.055 * i, 0.02 + 0.026 * i, 0.97 + 0.028 * i};
            Hit h = unwrap(cursors[k]->try_pick(scene, p), "sweep");
            PickcubeHit raw;
            pickcube_cursor_pick(raws[k]->p, scene.get(), p, &raw);
            T_CHECK(same_hit(h, raw));
            std::fprintf(g_out, "pick c%d s%d", k + 1, i);
            put_hit(h);
            std::fprintf(g_out, "\n");
        }
        for (int i = 0; i < 5; i++) {
            Ray r = ray(Vec3{kRays[i][0], kRays[i][1], kRays[i][2]},
                        Vec3{kRays[i][3], kRays[i][4], kRays[i][5]}, kRays[i][6]);
            Hit h = unwrap(cursors[k]->try_pick_ray(scene, r), "ray");
            PickcubeHit raw;
            pickcube_cursor_pick_ray(raws[k]->p, scene.get(), &r, &raw);
            T_CHECK(same_hit(h, raw));
            std::fprintf(g_out, "ray c%d r%d", k + 1, i);
            put_hit(h);
            std::fprintf(g_out, "\n");
            Hit cast = unwrap(cursors[k]->try_raycast(scene, r), "raycast");
            pickcube_cursor_raycast(raws[k]->p, scene.get(), &r, &raw);
            T_CHECK(same_hit(cast, raw));
            std::fprintf(g_out, "cast c%d r%d", k + 1, i);
            put_hit(cast);
            std::fprintf(g_out, "\n");
        }
    }
    for (int i = 0; i < 3; i++) {
        Vec3 p{kAll[i][0], kAll[i][1], kAll[i][2]};
        std::vector<Hit> hits = unwrap(c3.try_pick_all(scene, p), "pick_all");
        std::vector<PickcubeHit> raw(hits.size() + 1);
        size_t count = 0;
        T_CHECK(pickcube_cursor_pick_all(r3.p, scene.get(), p, raw.data(), raw.size(), &count) ==
                PICKCUBE_OK);
        T_CHECK(count == hits.size());
        for (size_t j = 0; j < hits.size() && j < count; j++) T_CHECK(same_hit(hits[j], raw[j]));
        // The non-allocating form: a short buffer gets the first hits and the full count.
        Hit two[2];
        size_t n = unwrap(c3.try_pick_all(scene, p, Span<Hit>(two)), "pick_all span");
        T_CHECK(n == hits.size());
        for (size_t j = 0; j < 2 && j < n; j++) T_CHECK(same_hit(two[j], raw[j]));
        std::fprintf(g_out, "all a%d %zu", i, hits.size());
        for (const Hit &h : hits) put_hit(h);
        std::fprintf(g_out, "\n");
    }
    CursorStats st = unwrap(c1.try_stats(), "stats");
    std::fprintf(g_out, "stats c1 %" PRIu64 "\n", st.picks);
    unwrap(c1.try_reset(), "reset");
    st = unwrap(c1.try_stats(), "stats");
    std::fprintf(g_out, "stats c1 reset %" PRIu64 "\n", st.picks);
    pickcube_cursor_reset(r1.p);

    // Snapping.
    const Vec3 special[2] = {{0.5, 0.5, 1.0}, {0.25, 0.25, 1.0}};
    unwrap(c1.try_set_special_points(a, special), "special points");
    pickcube_cursor_set_special_points(r1.p, a.value, special, 2);
    EdgeCircle circle{};
    circle.edge = 0;
    circle.centre = Vec3{1, 0.5, 0};
    circle.normal = Vec3{0, 0, 1};
    circle.radius = 0.5;
    unwrap(c1.try_set_edge_circles(m_quad, Span<const EdgeCircle>(&circle, 1)), "edge circles");
    pickcube_cursor_set_edge_circles(r1.p, m_quad.value, &circle, 1);
    SnapDesc s1 = snap_desc();
    s1.tolerance = 0.15;
    SnapDesc s2 = s1;
    s2.has_reference = 1;
    s2.reference = Vec3{0, 0, 1};
    s2.has_working_plane = 1;
    s2.plane_origin = Vec3{0, 0, 1};
    s2.plane_normal = Vec3{0, 0, 1};
    s2.plane_u_axis = Vec3{1, 0, 0};
    s2.grid_spacing[0] = 0.25;
    s2.grid_spacing[1] = 0.25;
    s2.hysteresis = 0.2;
    const SnapDesc *descs[2] = {&s1, &s2};
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < 23; i++) {
            Vec3 p = i < 3 ? Vec3{kSnaps[i][0], kSnaps[i][1], kSnaps[i][2]}
                           : Vec3{0.05 * (i - 3), 0.5 + 0.03 * (i - 3), 1.02 - 0.01 * (i - 3)};
            Snap s = unwrap(c1.try_snap(scene, p, *descs[k]), "snap");
            PickcubeSnap raw;
            pickcube_cursor_snap(r1.p, scene.get(), p, descs[k], &raw);
            T_CHECK(same_snap(s, raw));
            if (i < 3)
                std::fprintf(g_out, "snap s%d f%d", k + 1, i);
            else
                std::fprintf(g_out, "snap s%d s%d", k + 1, i - 3);
            put_snap(s);
            std::fprintf(g_out, "\n");
        }
        Ray r = ray(Vec3{0.5, 0.45, 5}, Vec3{0, 0, -1});
        Snap s = unwrap(c1.try_snap_ray(scene, r, *descs[k]), "snap_ray");
        PickcubeSnap raw;
        pickcube_cursor_snap_ray(r1.p, scene.get(), &r, descs[k], &raw);
        T_CHECK(same_snap(s, raw));
        std::fprintf(g_out, "snapray s%d", k + 1);
        put_snap(s);
        std::fprintf(g_out, "\n");
    }
    {
        Vec3 p{0.52, 0.5, 1.01};
        std::vector<SnapCandidate> cs = unwrap(c1.try_snap_candidates(scene, p, s2), "candidates");
        std::vector<PickcubeSnapCandidate> raw(cs.size() + 1);
        size_t count = 0;
        T_CHECK(pickcube_cursor_snap_candidates(r1.p, scene.get(), p, &s2, raw.data(), raw.size(),
                                                &count) == PICKCUBE_OK);
        T_CHECK(count == cs.size());
        T_CHECK(!cs.empty() && cs[0].winner);
        std::fprintf(g_out, "candidates %zu\n", cs.size());
        for (size_t j = 0; j < cs.size(); j++) {
            if (j < count) T_CHECK(same_candidate(cs[j], raw[j]));
            std::fprintf(g_out, "candidate %zu", j);
            put_candidate(cs[j]);
            std::fprintf(g_out, "\n");
        }
    }
    std::fprintf(g_out, "end\n");
}

// ---------------------------------------------------------------- ownership
void test_ownership() {
    using namespace pickcube;
    const int sc0 = g_scene_creates, sr0 = g_scene_releases;
    const int cc0 = g_cursor_creates, cr0 = g_cursor_releases;
    {
        Scene a = unwrap(Scene::try_create(), "scene");
        PickcubeScene *raw = a.get();
        T_CHECK(raw != nullptr && static_cast<bool>(a));
        Scene b(std::move(a));  // move construction transfers
        T_CHECK(!a && a.get() == nullptr && b.get() == raw);
        Scene c = unwrap(Scene::try_create(), "scene 2");
        c = std::move(b);  // move assignment releases c's old scene, takes b's
        T_CHECK(g_scene_releases == sr0 + 1);
        T_CHECK(c.get() == raw && !b);
        Scene &self = c;
        c = std::move(self);  // self-move keeps the scene
        T_CHECK(c.get() == raw);
        std::vector<Scene> v;
        v.push_back(std::move(c));
        for (int i = 0; i < 8; i++) v.push_back(unwrap(Scene::try_create(), "scene n"));
        T_CHECK(v.front().get() == raw);
        PickcubeScene *released = v.back().release();  // gives up ownership
        T_CHECK(!v.back());
        Scene adopted = Scene::adopt(released);
        T_CHECK(adopted.get() == released);

        Cursor k = unwrap(Cursor::try_create(cursor_desc(0.1)), "cursor");
        PickcubeCursor *kraw = k.get();
        Cursor k2(std::move(k));
        T_CHECK(!k && k2.get() == kraw);
        Cursor k3 = unwrap(Cursor::try_create(), "cursor 2");
        k3 = std::move(k2);
        T_CHECK(k3.get() == kraw && g_cursor_releases == cr0 + 1);
        T_CHECK(unwrap(k3.try_pick(v.front(), Vec3{0, 0, 0}), "pick on moved").kind ==
                EntityKind::none);
    }
    // Every handle created in the block was released exactly once.
    T_CHECK(g_scene_creates - sc0 == 10);
    T_CHECK(g_scene_releases - sr0 == 10);
    T_CHECK(g_cursor_creates - cc0 == 2);
    T_CHECK(g_cursor_releases - cr0 == 2);
    static_assert(!std::is_copy_constructible<Scene>::value, "Scene is move-only");
    static_assert(!std::is_copy_assignable<Cursor>::value, "Cursor is move-only");
    static_assert(std::is_nothrow_move_constructible<Scene>::value, "noexcept moves");
    static_assert(std::is_nothrow_move_assignable<Cursor>::value, "noexcept moves");
}

// ---------------------------------------------------------------- errors
void test_errors() {
    using namespace pickcube;
    Scene scene = unwrap(Scene::try_create(), "scene");
    const float pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const uint32_t bad[] = {0, 1, 2, 0, 2, 9};
    MeshDesc desc{Positions(Span<const float>(pos)), Span<const uint32_t>(bad)};

    // The non-throwing variant: status and the library's message, no exception.
    Result<MeshId> r = scene.try_add_mesh(desc);
    T_CHECK(!r.ok() && !r);
    T_CHECK(r.status() == Status::invalid_argument);
    T_CHECK(r.message().find("triangles[5] = 9") != std::string::npos);
    T_CHECK(std::string(status_name(r.status())) == "PICKCUBE_ERROR_INVALID_ARGUMENT");
    T_CHECK(r.value_or(MeshId(77)) == MeshId(77));
    Result<Hit> bad_pick = Cursor::try_create().value_or(Cursor::adopt(nullptr))
                               .try_pick(scene, Vec3{NAN, 0, 0});
    T_CHECK(bad_pick.status() == Status::invalid_argument);
    T_CHECK(!bad_pick.message().empty());
    CursorDesc cd = cursor_desc(-1.0);
    Result<Cursor> rc = Cursor::try_create(cd);
    T_CHECK(rc.status() == Status::invalid_argument);
    T_CHECK(rc.message().find("pick_distance") != std::string::npos);
    T_CHECK(scene.try_remove_object(ObjectId(12345)).status() == Status::invalid_handle);
    T_CHECK(!last_error_message().empty());
    T_CHECK((library_version() >> 22) == PICKCUBE_VERSION_MAJOR);

#if !defined(PICKCUBE_NO_EXCEPTIONS)
    // The throwing variant: pickcube::Error with the same status and message.
    bool thrown = false;
    try {
        scene.add_mesh(desc);
    } catch (const Error &e) {
        thrown = true;
        T_CHECK(e.status() == Status::invalid_argument);
        T_CHECK(e.message().find("triangles[5] = 9") != std::string::npos);
        T_CHECK(std::string(e.what()).find("PICKCUBE_ERROR_INVALID_ARGUMENT: ") == 0);
    }
    T_CHECK(thrown);
    thrown = false;
    try {
        Cursor c(cd);
    } catch (const std::exception &e) {  // Error is a std::exception
        thrown = true;
        T_CHECK(std::string(e.what()).find("pick_distance") != std::string::npos);
    }
    T_CHECK(thrown);
    thrown = false;
    try {
        Result<MeshId> again = scene.try_add_mesh(desc);
        (void)again.value();  // value() of an error throws
    } catch (const Error &e) {
        thrown = e.status() == Status::invalid_argument;
    }
    T_CHECK(thrown);
    // Throwing API on good input.
    Scene s2;
    MeshId m = s2.add_mesh(MeshDesc(Positions(Span<const float>(pos)), {bad, 3}));
    ObjectId o = s2.add_object(m, identity(), 5);
    s2.commit();
    Cursor c(cursor_desc(0.1));
    Hit h = c.pick(s2, Vec3{0.98, 0.02, 0.01});
    T_CHECK(h && h.kind == EntityKind::vertex && h.object == o && h.user_data == 5);
    SnapDesc sd = snap_desc();
    sd.tolerance = 0.1;
    Snap sn = c.snap(s2, Vec3{0.98, 0.02, 0.01}, sd);
    T_CHECK(sn && sn.mode == PICKCUBE_SNAP_ENDPOINT && sn.hit_count == 1);
    T_CHECK(sn.hits[0].object == o && std::fabs(sn.point.x - 1.0) < 1e-12 &&
            std::fabs(sn.point.y) < 1e-12);
    T_CHECK(c.stats().picks == 2);
#endif
}

void test_span() {
    using namespace pickcube;
    std::vector<uint32_t> v = {1, 2, 3};
    Span<const uint32_t> s(v);
    T_CHECK(s.size() == 3 && s[2] == 3);
    const std::vector<uint32_t> &cv = v;
    Span<const uint32_t> cs(cv);
    T_CHECK(cs.data() == v.data());
    uint32_t arr[4] = {0, 0, 0, 0};
    Span<uint32_t> as(arr);
    T_CHECK(as.size() == 4);
    unsigned sum = 0;
    for (uint32_t x : s) sum += x;
    T_CHECK(sum == 6);
#if defined(PICKCUBE_HAS_STD_SPAN)
    std::span<const uint32_t> ss(v);
    Span<const uint32_t> fs(ss);
    T_CHECK(fs.size() == 3 && fs.data() == v.data());
#endif
}

}  // namespace

int main(int argc, char **argv) {
    g_out = std::fopen(argc > 1 ? argv[1] : "/dev/null", "w");
    if (g_out == nullptr) {
        std::perror("transcript");
        return 2;
    }
    // The script runs first: ids carry a per-process scene serial, so the transcript's ids
    // match the C program's only when its scene is the process's first.
    run_reference_script();
    T_CHECK(g_scene_creates == 1 && g_scene_releases == 1);
    test_ownership();
    test_errors();
    test_span();
    std::fclose(g_out);
    std::printf("test_pickcube_hpp (C++%ld%s): %d checks, %d failures\n", __cplusplus / 100 % 100,
#if defined(PICKCUBE_NO_EXCEPTIONS)
                ", no exceptions",
#else
                "",
#endif
                g_checks, g_failures);
    return g_failures == 0 ? 0 : 1;
}
