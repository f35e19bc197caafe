// pickcube.hpp: header-only C++17 wrapper over the pickcube C interface (pickcube.h).
//
//   #include "pickcube.hpp"
//   pickcube::Scene scene;                                        // throws pickcube::Error
//   pickcube::MeshId mesh = scene.add_mesh(pickcube::MeshDesc{
//       pickcube::Positions(xyz, n), pickcube::Span<const uint32_t>(idx, 3 * t)});
//   pickcube::ObjectId obj = scene.add_object(mesh, pickcube::identity(), 42);
//   scene.commit();
//   pickcube::CursorDesc cd = pickcube::cursor_desc();  cd.pick_distance = 0.05;
//   pickcube::Cursor cursor(cd);
//   pickcube::Hit hit = cursor.pick(scene, {0.9, 0.9, 0.0});
//   if (hit) { /* hit.user_data == 42, hit.object == obj */ }
//
// Design:
//   - Scene and Cursor are move-only owners of the C handles (released exactly once; a
//     moved-from owner holds nullptr and releases nothing).
//   - MeshId and ObjectId are distinct types (a mesh id does not convert to an object id).
//   - Mesh input is a view: pointer + count + byte stride (Positions, Span<T>); nothing is
//     copied on the C++ side (the library copies what it keeps during the call).
//   - Results (Hit, Snap, SnapCandidate) are plain structs.
//   - Errors: the throwing functions throw pickcube::Error (status + the library's message);
//     every one has a try_* twin returning pickcube::Result<T> that never throws. Define
//     PICKCUBE_NO_EXCEPTIONS (automatic under -fno-exceptions) to get only the try_* API.
//   - No link step beyond the C library (-lpickcube); every function is inline.
//   - Identifiers avoid Unreal's macros (check, verify, ensure).
#ifndef PICKCUBE_HPP
#define PICKCUBE_HPP

#include "pickcube.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if !defined(PICKCUBE_NO_EXCEPTIONS) && !defined(__cpp_exceptions) && !defined(__EXCEPTIONS) && \
    !defined(_CPPUNWIND)
#define PICKCUBE_NO_EXCEPTIONS 1
#endif
#if !defined(PICKCUBE_NO_EXCEPTIONS)
#include <exception>
#endif
#if defined(__has_include)
#if __has_include(<span>) && __cplusplus >= 202002L
#include <span>
#define PICKCUBE_HAS_STD_SPAN 1
#endif
#endif

namespace pickcube {

// ------------------------------------------------------------------------------ basics

/// Status codes of the C interface.
enum class Status : int32_t {
    ok = PICKCUBE_OK,
    null_argument = PICKCUBE_ERROR_NULL_ARGUMENT,
    invalid_argument = PICKCUBE_ERROR_INVALID_ARGUMENT,
    invalid_handle = PICKCUBE_ERROR_INVALID_HANDLE,
    buffer_too_small = PICKCUBE_ERROR_BUFFER_TOO_SMALL,
    out_of_memory = PICKCUBE_ERROR_OUT_OF_MEMORY,
    busy = PICKCUBE_ERROR_BUSY,
    unsupported = PICKCUBE_ERROR_UNSUPPORTED,
    internal = PICKCUBE_ERROR_INTERNAL,
};

/// "PICKCUBE_ERROR_BUSY" etc.
inline const char *status_name(Status s) noexcept {
    return pickcube_status_string(static_cast<PickcubeStatus>(s));
}

/// The calling thread's last error message ("" if none).
inline std::string last_error_message() { return pickcube_last_error_message(); }

/// The library's packed version (compare with PICKCUBE_VERSION).
inline uint32_t library_version() noexcept { return pickcube_version(); }

/// Which kind of entity a hit is.
enum class EntityKind : uint32_t {
    none = PICKCUBE_ENTITY_NONE,
    vertex = PICKCUBE_ENTITY_VERTEX,
    edge = PICKCUBE_ENTITY_EDGE,
    face = PICKCUBE_ENTITY_FACE,
    interior = PICKCUBE_ENTITY_INTERIOR,
};

namespace detail {
template <class Tag>
struct Id {
    uint64_t value = 0;
    constexpr Id() noexcept = default;
    constexpr explicit Id(uint64_t v) noexcept : value(v) {}
    constexpr bool valid() const noexcept { return value != 0; }
    constexpr explicit operator bool() const noexcept { return value != 0; }
    friend constexpr bool operator==(Id a, Id b) noexcept { return a.value == b.value; }
    friend constexpr bool operator!=(Id a, Id b) noexcept { return a.value != b.value; }
    friend constexpr bool operator<(Id a, Id b) noexcept { return a.value < b.value; }
};
struct MeshTag {};
struct ObjectTag {};
}  // namespace detail

/// A mesh inside a scene (0 is never valid). Not convertible to or from ObjectId.
using MeshId = detail::Id<detail::MeshTag>;
/// An object inside a scene (0 is never valid).
using ObjectId = detail::Id<detail::ObjectTag>;
static_assert(!std::is_convertible<MeshId, ObjectId>::value, "ids are distinct types");
static_assert(!std::is_convertible<uint64_t, MeshId>::value, "ids are explicit");

using Vec3 = PickcubeVec3d;
using Quat = PickcubeQuatd;
using Transform = PickcubeTransform;
using Ray = PickcubeRay;
using CursorDesc = PickcubeCursorDesc;
using CursorStats = PickcubeCursorStats;
using SnapDesc = PickcubeSnapDesc;
using EdgeCircle = PickcubeEdgeCircle;

/// Identity transform.
inline Transform identity() noexcept { return pickcube_transform_identity(); }
/// A translation.
inline Transform translation(double x, double y, double z) noexcept {
    Transform t = pickcube_transform_identity();
    t.m[12] = x;
    t.m[13] = y;
    t.m[14] = z;
    return t;
}
/// From a row-major matrix (rows[4 * row + column]).
inline Transform from_row_major(const double (&rows)[16]) noexcept {
    return pickcube_transform_from_row_major(rows);
}
/// Cursor settings at their defaults (set the fields you need).
inline CursorDesc cursor_desc() noexcept { return pickcube_cursor_desc_default(); }
/// Cursor settings at their defaults with a pick distance.
inline CursorDesc cursor_desc(double pick_distance) noexcept {
    CursorDesc d = pickcube_cursor_desc_default();
    d.pick_distance = pick_distance;
    return d;
}
/// Snap settings at their defaults.
inline SnapDesc snap_desc() noexcept { return pickcube_snap_desc_default(); }
/// A ray (max_distance infinite by default).
inline Ray ray(Vec3 origin, Vec3 direction, double max_distance = HUGE_VAL) noexcept {
    return Ray{origin, direction, max_distance};
}

// ------------------------------------------------------------------------------ views

/// A contiguous view (pointer + count), std::span-like; converts from std::vector, C arrays
/// and (C++20) std::span.
template <class T>
class Span {
public:
    constexpr Span() noexcept = default;
    constexpr Span(T *data, size_t size) noexcept : data_(data), size_(size) {}
    template <size_t N>
    constexpr Span(T (&array)[N]) noexcept : data_(array), size_(N) {}
    template <class U, class A,
              class = std::enable_if_t<std::is_convertible<U (*)[], T (*)[]>::value>>
    Span(std::vector<U, A> &v) noexcept : data_(v.data()), size_(v.size()) {}
    template <class U, class A,
              class = std::enable_if_t<std::is_const<T>::value &&
                                       std::is_convertible<const U (*)[], T (*)[]>::value>>
    Span(const std::vector<U, A> &v) noexcept : data_(v.data()), size_(v.size()) {}
#if defined(PICKCUBE_HAS_STD_SPAN)
    template <class U, size_t E,
              class = std::enable_if_t<std::is_convertible<U (*)[], T (*)[]>::value>>
    constexpr Span(std::span<U, E> s) noexcept : data_(s.data()), size_(s.size()) {}
#endif
    constexpr T *data() const noexcept { return data_; }
    constexpr size_t size() const noexcept { return size_; }
    constexpr bool empty() const noexcept { return size_ == 0; }
    constexpr T &operator[](size_t i) const noexcept { return data_[i]; }
    constexpr T *begin() const noexcept { return data_; }
    constexpr T *end() const noexcept { return data_ + size_; }

private:
    T *data_ = nullptr;
    size_t size_ = 0;
};

/// Vertex positions: float or double triples, `count` of them, `stride_bytes` apart (0 =
/// packed). Interleaved vertex buffers pass without a copy:
///   Positions(&vertices[0].px, vertices.size(), sizeof(Vertex))
struct Positions {
    const float *f32 = nullptr;
    const double *f64 = nullptr;
    size_t count = 0;
    size_t stride_bytes = 0;

    constexpr Positions() noexcept = default;
    /// `count` float triples starting at `first`, `stride_bytes` apart (0 = packed).
    constexpr Positions(const float *first, size_t count_, size_t stride = 0) noexcept
        : f32(first), count(count_), stride_bytes(stride) {}
    constexpr Positions(const double *first, size_t count_, size_t stride = 0) noexcept
        : f64(first), count(count_), stride_bytes(stride) {}
    /// Packed xyz floats (size a multiple of 3).
    Positions(Span<const float> xyz) noexcept : f32(xyz.data()), count(xyz.size() / 3) {}
    Positions(Span<const double> xyz) noexcept : f64(xyz.data()), count(xyz.size() / 3) {}
    /// An array of vertex structs holding float x, y, z at `offset_bytes` (e.g. with
    /// offsetof(Vertex, position)).
    template <class V>
    static Positions of(Span<const V> vertices, size_t offset_bytes = 0) noexcept {
        const char *base = reinterpret_cast<const char *>(vertices.data()) + offset_bytes;
        return Positions(reinterpret_cast<const float *>(base), vertices.size(), sizeof(V));
    }
};

/// A mesh for Scene::add_mesh. Optional arrays (face_ids, edge_offsets/edge_indices,
/// vertices) are "not given" while their data() is nullptr; the library then derives them.
struct MeshDesc {
    Positions positions;
    Span<const uint32_t> triangles;
    Span<const uint32_t> face_ids;
    Span<const uint32_t> edge_offsets;  // edge_count + 1 entries
    Span<const uint32_t> edge_indices;
    Span<const uint32_t> vertices;
    uint32_t closed_mode = PICKCUBE_CLOSED_MODE_AUTO;
    double feature_angle_degrees = 30.0;
    double coplanar_angle_degrees = 0.05;

    MeshDesc() = default;
    MeshDesc(Positions p, Span<const uint32_t> tris) : positions(p), triangles(tris) {}

    /// The C description (pointers into the viewed arrays).
    PickcubeMeshDesc to_c() const noexcept {
        PickcubeMeshDesc d = pickcube_mesh_desc_default();
        d.closed_mode = closed_mode;
        d.positions_f32 = positions.f32;
        d.positions_f64 = positions.f64;
        d.position_count = positions.count;
        d.position_stride_bytes = positions.stride_bytes;
        d.triangles = triangles.data();
        d.triangle_index_count = triangles.size();
        d.face_ids = face_ids.data();
        d.edge_offsets = edge_offsets.data();
        d.edge_count = edge_offsets.data() != nullptr && edge_offsets.size() > 0
                           ? edge_offsets.size() - 1
                           : 0;
        d.edge_indices = edge_indices.data();
        d.edge_index_count = edge_indices.size();
        d.vertices = vertices.data();
        d.vertex_count = vertices.size();
        d.feature_angle_degrees = feature_angle_degrees;
        d.coplanar_angle_degrees = coplanar_angle_degrees;
        return d;
    }
};

// ------------------------------------------------------------------------------ results

/// A picked entity (PickcubeHit with typed ids). `kind == none` (and false) when nothing.
struct Hit {
    EntityKind kind = EntityKind::none;
    uint32_t element = 0;
    ObjectId object;
    uint64_t user_data = 0;
    MeshId mesh;
    uint32_t triangle = 0;  // face/interior: input triangle; else PICKCUBE_NO_INDEX
    Vec3 point{0, 0, 0};
    Vec3 normal{0, 0, 0};
    double distance = 0;
    double edge_parameter = 0;

    explicit operator bool() const noexcept { return kind != EntityKind::none; }

    static Hit from_c(const PickcubeHit &h) noexcept {
        Hit r;
        r.kind = static_cast<EntityKind>(h.kind);
        r.element = h.element;
        r.object = ObjectId(h.object_id);
        r.user_data = h.user_data;
        r.mesh = MeshId(h.mesh_id);
        r.triangle = h.triangle;
        r.point = h.point;
        r.normal = h.normal;
        r.distance = h.distance;
        r.edge_parameter = h.edge_parameter;
        return r;
    }
};

/// What a UI draws with a snap marker.
struct SnapGuide {
    uint32_t kind = PICKCUBE_SNAP_GUIDE_NONE;  // PICKCUBE_SNAP_GUIDE_*
    Vec3 from{0, 0, 0}, to{0, 0, 0};           // line
    Vec3 centre{0, 0, 0}, normal{0, 0, 0};     // circle
    double radius = 0;
};

/// A snap result (PickcubeSnap). `mode == PICKCUBE_SNAP_NONE` (and false) when nothing.
struct Snap {
    uint32_t mode = PICKCUBE_SNAP_NONE;  // one PICKCUBE_SNAP_* flag
    uint32_t index = 0;
    Vec3 point{0, 0, 0};
    double distance = 0;
    uint32_t rule = 0;  // PICKCUBE_SNAP_RULE_*
    uint32_t hit_count = 0;
    Hit hits[2];
    SnapGuide guide;
    uint32_t candidate_count = 0;
    Vec3 cursor{0, 0, 0};
    double tolerance = 0;

    explicit operator bool() const noexcept { return mode != PICKCUBE_SNAP_NONE; }

    static Snap from_c(const PickcubeSnap &s) noexcept {
        Snap r;
        r.mode = s.mode;
        r.index = s.index;
        r.point = s.point;
        r.distance = s.distance;
        r.rule = s.rule;
        r.hit_count = s.hit_count;
        r.hits[0] = Hit::from_c(s.hits[0]);
        r.hits[1] = Hit::from_c(s.hits[1]);
        r.guide = SnapGuide{s.guide_kind,   s.guide_from,   s.guide_to,
                            s.guide_centre, s.guide_normal, s.guide_radius};
        r.candidate_count = s.candidate_count;
        r.cursor = s.cursor;
        r.tolerance = s.tolerance;
        return r;
    }
};

/// One ranked snap candidate (PickcubeSnapCandidate).
struct SnapCandidate {
    uint32_t mode = 0;
    uint32_t index = 0;
    Vec3 point{0, 0, 0};
    double distance = 0;
    uint32_t rule = 0;
    uint32_t hit_count = 0;
    Hit hits[2];
    SnapGuide guide;
    bool winner = false;
    bool sticky = false;

    static SnapCandidate from_c(const PickcubeSnapCandidate &s) noexcept {
        SnapCandidate r;
        r.mode = s.mode;
        r.index = s.index;
        r.point = s.point;
        r.distance = s.distance;
        r.rule = s.rule;
        r.hit_count = s.hit_count;
        r.hits[0] = Hit::from_c(s.hits[0]);
        r.hits[1] = Hit::from_c(s.hits[1]);
        r.guide = SnapGuide{s.guide_kind,   s.guide_from,   s.guide_to,
                            s.guide_centre, s.guide_normal, s.guide_radius};
        r.winner = s.winner != 0;
        r.sticky = s.sticky != 0;
        return r;
    }
};

// ------------------------------------------------------------------------------ errors

#if !defined(PICKCUBE_NO_EXCEPTIONS)
/// A failed call: the status and the library's message.
class Error : public std::exception {
public:
    Error(Status status, std::string message)
        : status_(status), message_(std::move(message)),
          what_(std::string(status_name(status)) + ": " + message_) {}
    Status status() const noexcept { return status_; }
    /// pickcube_last_error_message() right after the failed call.
    const std::string &message() const noexcept { return message_; }
    const char *what() const noexcept override { return what_.c_str(); }

private:
    Status status_;
    std::string message_;
    std::string what_;
};
#endif

/// The outcome of a try_* call: a value, or a status and the library's message. Never
/// throws except value() on an error (which throws Error, or aborts without exceptions).
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : status_(Status::ok), value_(std::move(value)) {}
    Result(Status status, std::string message) : status_(status), message_(std::move(message)) {}

    bool ok() const noexcept { return status_ == Status::ok; }
    explicit operator bool() const noexcept { return ok(); }
    Status status() const noexcept { return status_; }
    const std::string &message() const noexcept { return message_; }

    T &value() & {
        fail_if_error();
        return *value_;
    }
    const T &value() const & {
        fail_if_error();
        return *value_;
    }
    T &&value() && {
        fail_if_error();
        return std::move(*value_);
    }
    T *operator->() { return &value(); }
    T &operator*() & { return value(); }
    T value_or(T other) const & { return ok() ? *value_ : std::move(other); }
    T value_or(T other) && { return ok() ? std::move(*value_) : std::move(other); }

private:
    void fail_if_error() const {
        if (!ok()) {
#if !defined(PICKCUBE_NO_EXCEPTIONS)
            throw Error(status_, message_);
#else
            std::abort();
#endif
        }
    }
    Status status_;
    std::string message_;
    std::optional<T> value_;
};

/// Result of a call without a value.
template <>
class [[nodiscard]] Result<void> {
public:
    Result() : status_(Status::ok) {}
    Result(Status status, std::string message) : status_(status), message_(std::move(message)) {}
    bool ok() const noexcept { return status_ == Status::ok; }
    explicit operator bool() const noexcept { return ok(); }
    Status status() const noexcept { return status_; }
    const std::string &message() const noexcept { return message_; }
    void value() const {
        if (!ok()) {
#if !defined(PICKCUBE_NO_EXCEPTIONS)
            throw Error(status_, message_);
#else
            std::abort();
#endif
        }
    }

private:
    Status status_;
    std::string message_;
};

namespace detail {
/// A failed status as a Result (the message read right away, on this thread).
inline Result<void> status_result(PickcubeStatus s) {
    if (s == PICKCUBE_OK) return Result<void>();
    return Result<void>(static_cast<Status>(s), pickcube_last_error_message());
}
template <class T>
inline Result<T> fail(PickcubeStatus s) {
    return Result<T>(static_cast<Status>(s), pickcube_last_error_message());
}
}  // namespace detail

// ------------------------------------------------------------------------------ owners

class Cursor;

/// A scene: move-only owner of a PickcubeScene*.
class Scene {
public:
#if !defined(PICKCUBE_NO_EXCEPTIONS)
    /// Creates an empty scene (throws Error on failure).
    Scene() : Scene(try_create().value()) {}
#endif
    /// Creates an empty scene without throwing.
    static Result<Scene> try_create() {
        PickcubeScene *raw = nullptr;
        PickcubeStatus s = pickcube_scene_create(&raw);
        if (s != PICKCUBE_OK) return detail::fail<Scene>(s);
        return Scene(raw);
    }
    /// Takes ownership of a raw scene (nullptr is allowed: an empty owner).
    static Scene adopt(PickcubeScene *raw) noexcept { return Scene(raw); }

    Scene(Scene &&o) noexcept : raw_(std::exchange(o.raw_, nullptr)) {}
    Scene &operator=(Scene &&o) noexcept {
        if (this != &o) {
            pickcube_scene_release(raw_);
            raw_ = std::exchange(o.raw_, nullptr);
        }
        return *this;
    }
    Scene(const Scene &) = delete;
    Scene &operator=(const Scene &) = delete;
    ~Scene() { pickcube_scene_release(raw_); }

    PickcubeScene *get() const noexcept { return raw_; }
    explicit operator bool() const noexcept { return raw_ != nullptr; }
    /// Gives up ownership (the caller releases it).
    PickcubeScene *release() noexcept { return std::exchange(raw_, nullptr); }

    Result<MeshId> try_add_mesh(const MeshDesc &desc) { return try_add_mesh(desc.to_c()); }
    Result<MeshId> try_add_mesh(const PickcubeMeshDesc &desc) {
        PickcubeMeshId id = 0;
        PickcubeStatus s = pickcube_scene_add_mesh(raw_, &desc, &id);
        if (s != PICKCUBE_OK) return detail::fail<MeshId>(s);
        return MeshId(id);
    }
    Result<void> try_remove_mesh(MeshId mesh) {
        return detail::status_result(pickcube_scene_remove_mesh(raw_, mesh.value));
    }
    Result<ObjectId> try_add_object(MeshId mesh, const Transform &transform,
                                    uint64_t user_data = 0) {
        PickcubeObjectId id = 0;
        PickcubeStatus s = pickcube_scene_add_object(raw_, mesh.value, &transform, user_data, &id);
        if (s != PICKCUBE_OK) return detail::fail<ObjectId>(s);
        return ObjectId(id);
    }
    Result<void> try_set_transform(ObjectId object, const Transform &transform) {
        return detail::status_result(pickcube_object_set_transform(raw_, object.value, &transform));
    }
    Result<void> try_set_mask(ObjectId object, uint32_t mask) {
        return detail::status_result(pickcube_object_set_mask(raw_, object.value, mask));
    }
    Result<void> try_set_user_data(ObjectId object, uint64_t user_data) {
        return detail::status_result(pickcube_object_set_user_data(raw_, object.value, user_data));
    }
    Result<void> try_remove_object(ObjectId object) {
        return detail::status_result(pickcube_scene_remove_object(raw_, object.value));
    }
    Result<void> try_commit() { return detail::status_result(pickcube_scene_commit(raw_)); }

#if !defined(PICKCUBE_NO_EXCEPTIONS)
    MeshId add_mesh(const MeshDesc &desc) { return try_add_mesh(desc).value(); }
    MeshId add_mesh(const PickcubeMeshDesc &desc) { return try_add_mesh(desc).value(); }
    void remove_mesh(MeshId mesh) { try_remove_mesh(mesh).value(); }
    ObjectId add_object(MeshId mesh, const Transform &transform = identity(),
                        uint64_t user_data = 0) {
        return try_add_object(mesh, transform, user_data).value();
    }
    void set_transform(ObjectId object, const Transform &t) { try_set_transform(object, t).value(); }
    void set_mask(ObjectId object, uint32_t mask) { try_set_mask(object, mask).value(); }
    void set_user_data(ObjectId object, uint64_t d) { try_set_user_data(object, d).value(); }
    void remove_object(ObjectId object) { try_remove_object(object).value(); }
    void commit() { try_commit().value(); }
#endif

private:
    explicit Scene(PickcubeScene *raw) noexcept : raw_(raw) {}
    PickcubeScene *raw_ = nullptr;
};

/// A cursor: move-only owner of a PickcubeCursor* (plus reusable result buffers). One
/// thread at a time.
class Cursor {
public:
#if !defined(PICKCUBE_NO_EXCEPTIONS)
    /// Creates a cursor (throws Error on failure).
    explicit Cursor(const CursorDesc &desc = cursor_desc()) : Cursor(try_create(desc).value()) {}
#endif
    static Result<Cursor> try_create(const CursorDesc &desc = cursor_desc()) {
        PickcubeCursor *raw = nullptr;
        PickcubeStatus s = pickcube_cursor_create(&desc, &raw);
        if (s != PICKCUBE_OK) return detail::fail<Cursor>(s);
        return Cursor(raw);
    }
    static Cursor adopt(PickcubeCursor *raw) noexcept { return Cursor(raw); }

    Cursor(Cursor &&o) noexcept
        : raw_(std::exchange(o.raw_, nullptr)), hits_(std::move(o.hits_)),
          candidates_(std::move(o.candidates_)) {}
    Cursor &operator=(Cursor &&o) noexcept {
        if (this != &o) {
            pickcube_cursor_release(raw_);
            raw_ = std::exchange(o.raw_, nullptr);
            hits_ = std::move(o.hits_);
            candidates_ = std::move(o.candidates_);
        }
        return *this;
    }
    Cursor(const Cursor &) = delete;
    Cursor &operator=(const Cursor &) = delete;
    ~Cursor() { pickcube_cursor_release(raw_); }

    PickcubeCursor *get() const noexcept { return raw_; }
    explicit operator bool() const noexcept { return raw_ != nullptr; }
    PickcubeCursor *release() noexcept { return std::exchange(raw_, nullptr); }

    Result<void> try_set_desc(const CursorDesc &desc) {
        return detail::status_result(pickcube_cursor_set_desc(raw_, &desc));
    }
    Result<void> try_reset() { return detail::status_result(pickcube_cursor_reset(raw_)); }
    Result<CursorStats> try_stats() const {
        CursorStats st{};
        PickcubeStatus s = pickcube_cursor_stats(raw_, &st);
        if (s != PICKCUBE_OK) return detail::fail<CursorStats>(s);
        return st;
    }
    Result<Hit> try_pick(const Scene &scene, Vec3 position) {
        PickcubeHit h;
        PickcubeStatus s = pickcube_cursor_pick(raw_, scene.get(), position, &h);
        if (s != PICKCUBE_OK) return detail::fail<Hit>(s);
        return Hit::from_c(h);
    }
    Result<Hit> try_pick_ray(const Scene &scene, const Ray &r) {
        PickcubeHit h;
        PickcubeStatus s = pickcube_cursor_pick_ray(raw_, scene.get(), &r, &h);
        if (s != PICKCUBE_OK) return detail::fail<Hit>(s);
        return Hit::from_c(h);
    }
    /// The first surface the ray meets, no pick region (`pickcube_cursor_raycast()`):
    /// a face hit whose `distance` is the distance along the ray.
    Result<Hit> try_raycast(const Scene &scene, const Ray &r) {
        PickcubeHit h;
        PickcubeStatus s = pickcube_cursor_raycast(raw_, scene.get(), &r, &h);
        if (s != PICKCUBE_OK) return detail::fail<Hit>(s);
        return Hit::from_c(h);
    }
    /// Every entity in the region, best first.
    Result<std::vector<Hit>> try_pick_all(const Scene &scene, Vec3 position) {
        Result<size_t> n = fill_hits(scene, position);
        if (!n) return Result<std::vector<Hit>>(n.status(), n.message());
        std::vector<Hit> out;
        out.reserve(*n);
        for (size_t i = 0; i < *n; ++i) out.push_back(Hit::from_c(hits_[i]));
        return out;
    }
    /// Every entity in the region into `out` without allocating: returns the number there
    /// are (the first min(count, out.size()) are written).
    Result<size_t> try_pick_all(const Scene &scene, Vec3 position, Span<Hit> out) {
        Result<size_t> n = fill_hits(scene, position);
        if (!n) return n;
        for (size_t i = 0; i < *n && i < out.size(); ++i) out[i] = Hit::from_c(hits_[i]);
        return n;
    }
    Result<Snap> try_snap(const Scene &scene, Vec3 position, const SnapDesc &desc) {
        PickcubeSnap out;
        PickcubeStatus s = pickcube_cursor_snap(raw_, scene.get(), position, &desc, &out);
        if (s != PICKCUBE_OK) return detail::fail<Snap>(s);
        return Snap::from_c(out);
    }
    Result<Snap> try_snap_ray(const Scene &scene, const Ray &r, const SnapDesc &desc) {
        PickcubeSnap out;
        PickcubeStatus s = pickcube_cursor_snap_ray(raw_, scene.get(), &r, &desc, &out);
        if (s != PICKCUBE_OK) return detail::fail<Snap>(s);
        return Snap::from_c(out);
    }
    /// Every snap candidate, ranked, the winner first.
    Result<std::vector<SnapCandidate>> try_snap_candidates(const Scene &scene, Vec3 position,
                                                           const SnapDesc &desc) {
        for (;;) {
            size_t count = 0;
            PickcubeStatus s = pickcube_cursor_snap_candidates(
                raw_, scene.get(), position, &desc, candidates_.data(), candidates_.size(), &count);
            if (s == PICKCUBE_ERROR_BUFFER_TOO_SMALL ||
                (s == PICKCUBE_OK && count > candidates_.size())) {
                candidates_.resize(count);
                continue;
            }
            if (s != PICKCUBE_OK) return detail::fail<std::vector<SnapCandidate>>(s);
            std::vector<SnapCandidate> out;
            out.reserve(count);
            for (size_t i = 0; i < count; ++i) out.push_back(SnapCandidate::from_c(candidates_[i]));
            return out;
        }
    }
    Result<void> try_set_special_points(ObjectId object, Span<const Vec3> points) {
        return detail::status_result(
            pickcube_cursor_set_special_points(raw_, object.value, points.data(), points.size()));
    }
    Result<void> try_set_edge_circles(MeshId mesh, Span<const EdgeCircle> circles) {
        return detail::status_result(
            pickcube_cursor_set_edge_circles(raw_, mesh.value, circles.data(), circles.size()));
    }

#if !defined(PICKCUBE_NO_EXCEPTIONS)
    void set_desc(const CursorDesc &desc) { try_set_desc(desc).value(); }
    void reset() { try_reset().value(); }
    CursorStats stats() const { return try_stats().value(); }
    Hit pick(const Scene &scene, Vec3 position) { return try_pick(scene, position).value(); }
    Hit pick_ray(const Scene &scene, const Ray &r) { return try_pick_ray(scene, r).value(); }
    Hit raycast(const Scene &scene, const Ray &r) { return try_raycast(scene, r).value(); }
    std::vector<Hit> pick_all(const Scene &scene, Vec3 position) {
        return try_pick_all(scene, position).value();
    }
    size_t pick_all(const Scene &scene, Vec3 position, Span<Hit> out) {
        return try_pick_all(scene, position, out).value();
    }
    Snap snap(const Scene &scene, Vec3 position, const SnapDesc &desc = snap_desc()) {
        return try_snap(scene, position, desc).value();
    }
    Snap snap_ray(const Scene &scene, const Ray &r, const SnapDesc &desc = snap_desc()) {
        return try_snap_ray(scene, r, desc).value();
    }
    std::vector<SnapCandidate> snap_candidates(const Scene &scene, Vec3 position,
                                               const SnapDesc &desc = snap_desc()) {
        return try_snap_candidates(scene, position, desc).value();
    }
    void set_special_points(ObjectId object, Span<const Vec3> points) {
        try_set_special_points(object, points).value();
    }
    void set_edge_circles(MeshId mesh, Span<const EdgeCircle> circles) {
        try_set_edge_circles(mesh, circles).value();
    }
#endif

private:
    explicit Cursor(PickcubeCursor *raw) noexcept : raw_(raw) {}
    /// pick_all into hits_ (grown as needed; the cursor keeps it): the number of hits.
    Result<size_t> fill_hits(const Scene &scene, Vec3 position) {
        for (;;) {
            size_t count = 0;
            PickcubeStatus s = pickcube_cursor_pick_all(raw_, scene.get(), position, hits_.data(),
                                                        hits_.size(), &count);
            if (s == PICKCUBE_ERROR_BUFFER_TOO_SMALL || (s == PICKCUBE_OK && count > hits_.size())) {
                hits_.resize(count);
                continue;
            }
            if (s != PICKCUBE_OK) return detail::fail<size_t>(s);
            return count;
        }
    }
    PickcubeCursor *raw_ = nullptr;
    std::vector<PickcubeHit> hits_;
    std::vector<PickcubeSnapCandidate> candidates_;
};

}  // namespace pickcube

#endif  // PICKCUBE_HPP
