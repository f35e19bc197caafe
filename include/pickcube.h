/*
 * pickcube.h: the C interface of pickcube, exact 3D picking and snapping.
 *
 * OVERVIEW
 *   A cursor (a VR hand, a 3D mouse, or the point where a camera ray meets a surface) is
 *   surrounded by a pick region: a cube (or ball) of half-size "pick distance". Every vertex,
 *   edge and face of every object that meets the region is a candidate. With the default
 *   topology priority a vertex beats an edge and an edge beats a face whatever the distances;
 *   within a kind the closest wins. When nothing touches the region, the hit can report that
 *   the cursor is inside a closed object. All results are exact, in world space, in double.
 *
 *   Typical use:
 *     PickcubeScene *scene;   pickcube_scene_create(&scene);
 *     PickcubeMeshDesc mesh = pickcube_mesh_desc_default();
 *     mesh.positions_f32 = xyz; mesh.position_count = n;
 *     mesh.triangles = idx;     mesh.triangle_index_count = 3 * t;
 *     PickcubeMeshId mesh_id;   pickcube_scene_add_mesh(scene, &mesh, &mesh_id);
 *     PickcubeObjectId object;  pickcube_scene_add_object(scene, mesh_id, NULL, 42, &object);
 *     pickcube_scene_commit(scene);
 *     PickcubeCursorDesc cd = pickcube_cursor_desc_default(); cd.pick_distance = 0.05;
 *     PickcubeCursor *cursor;   pickcube_cursor_create(&cd, &cursor);
 *     PickcubeVec3d p = {0.9, 0.9, 0.0};
 *     PickcubeHit hit;          pickcube_cursor_pick(cursor, scene, p, &hit);
 *     if (hit.kind != PICKCUBE_ENTITY_NONE) { ... hit.user_data == 42 ... }
 *     pickcube_cursor_release(cursor); pickcube_scene_release(scene);
 *
 * OWNERSHIP
 *   - PickcubeScene and PickcubeCursor are opaque handles created by *_create() and owned by
 *     the caller until *_release() (which accepts NULL). They are the only memory the library
 *     hands out; nothing else is ever freed by the caller.
 *   - Meshes and objects live inside a scene and are named by 64-bit generational ids
 *     (PickcubeMeshId, PickcubeObjectId). 0 is never a valid id. A removed (stale) id, an id
 *     of another scene, or a mesh id used as an object id returns
 *     PICKCUBE_ERROR_INVALID_HANDLE: never undefined behaviour.
 *   - Input arrays (positions, indices, ...) are copied during the call; the caller may free
 *     them when the call returns. Output structs and arrays are owned by the caller.
 *   - Strings returned by the library (pickcube_status_string, pickcube_last_error_message)
 *     are owned by the library; see each function for how long they stay valid.
 *
 * THREADING
 *   - Edits (add/remove meshes and objects, set transforms and masks) and commits may be
 *     called from any thread; they are serialized inside the scene.
 *   - Picks read the scene's last *committed* snapshot. Any number of threads may pick the
 *     same scene at the same time, each with its own cursor, also while another thread edits
 *     and commits: a pick sees exactly one committed state, never a half-applied edit, and
 *     never waits for an edit. Edits become visible to picks at pickcube_scene_commit().
 *   - A cursor is used by one thread at a time. A call on a cursor that another thread is
 *     inside returns PICKCUBE_ERROR_BUSY immediately (it never blocks and never corrupts).
 *   - *_release() must not run concurrently with any other use of the same handle.
 *   - The error message is thread-local.
 *
 * ERRORS
 *   Every fallible function returns a PickcubeStatus: PICKCUBE_OK (0) or a PICKCUBE_ERROR_*
 *   code. On failure nothing changes (the scene keeps every mesh, object and transform; the
 *   published snapshot is untouched), output parameters are not written (except the required
 *   count of PICKCUBE_ERROR_BUFFER_TOO_SMALL), and pickcube_last_error_message() names the
 *   function, argument, index and value, e.g.
 *     "pickcube_scene_add_mesh: triangles[5] = 9 (triangle 1, corner 2) >= vertex count 4".
 *   No Rust panic ever crosses this interface: a bug inside the library returns
 *   PICKCUBE_ERROR_INTERNAL. The only undefined behaviour left is passing pointers that are
 *   not what this header says (dangling, too short, or freed handles).
 *
 * CONVENTIONS
 *   - Enums and flags are uint32_t with #defined values, validated on input (unknown values
 *     and unknown flag bits are PICKCUBE_ERROR_INVALID_ARGUMENT). Booleans are uint32_t.
 *   - Input structs start with uint32_t struct_size and only ever grow at the end: initialise
 *     them with pickcube_*_desc_default(). A struct_size from a newer header is
 *     PICKCUBE_ERROR_UNSUPPORTED.
 *   - Output arrays are caller-owned with a capacity and a count (two-call idiom: capacity 0
 *     returns the count needed).
 *   - Transforms are column-major 4x4 doubles (see PickcubeTransform).
 *   - Calling convention: the platform's C convention (cdecl on 32-bit Windows; C# callers use
 *     CallingConvention.Cdecl). Struct layouts can be checked at run time with
 *     pickcube_struct_size() and pickcube_struct_field_offset().
 *   - Linking: shared library libpickcube.so (SONAME libpickcube.so.<major>), or the static
 *     libpickcube.a plus -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc. pkg-config: pickcube;
 *     CMake: find_package(pickcube CONFIG), targets pickcube::pickcube and
 *     pickcube::pickcube_static.
 */

#ifndef PICKCUBE_H
#define PICKCUBE_H

/* Generated by cbindgen from src/ffi (see cbindgen.toml). Do not edit by hand. */

#include <stddef.h>
#include <stdint.h>

/**
 * A scene: meshes and objects, edited from any thread (edits are serialized inside), picked
 * by any number of threads at once (picks read the last committed snapshot).
 * Opaque: created by pickcube_scene_create(), freed by pickcube_scene_release().
 */
typedef struct PickcubeScene PickcubeScene;

/**
 * A cursor: pick settings, reusable query buffers and statistics. Used by one thread at a
 * time (a concurrent call returns PICKCUBE_ERROR_BUSY; it never blocks). Opaque: created by
 * pickcube_cursor_create(), freed by pickcube_cursor_release().
 */
typedef struct PickcubeCursor PickcubeCursor;

/**
 * Major version of the library. The shared library's SONAME is `libpickcube.so.<major>`.
 */
#define PICKCUBE_VERSION_MAJOR 0

/**
 * Minor version of the library.
 */
#define PICKCUBE_VERSION_MINOR 1

/**
 * Patch version of the library.
 */
#define PICKCUBE_VERSION_PATCH 0

/**
 * The version as one number, `major << 22 | minor << 12 | patch`, as returned by
 * `pickcube_version()`. Compare it with this macro to detect a header/library mismatch.
 */
#define PICKCUBE_VERSION (((PICKCUBE_VERSION_MAJOR << 22) | (PICKCUBE_VERSION_MINOR << 12)) | PICKCUBE_VERSION_PATCH)

/**
 * "No index": `PickcubeHit::triangle` of a vertex or edge hit.
 */
#define PICKCUBE_NO_INDEX UINT32_MAX

/**
 * Hit kind: nothing was picked (the other fields of the hit are zero).
 */
#define PICKCUBE_ENTITY_NONE 0

/**
 * Hit kind: a vertex (a corner, an edge end point, a point of a point cloud).
 */
#define PICKCUBE_ENTITY_VERTEX 1

/**
 * Hit kind: an edge (a polyline: a feature edge, a B-rep edge, a wire).
 */
#define PICKCUBE_ENTITY_EDGE 2

/**
 * Hit kind: a face (one or more triangles).
 */
#define PICKCUBE_ENTITY_FACE 3

/**
 * Hit kind: the inside of a closed object whose surface the pick region does not touch.
 */
#define PICKCUBE_ENTITY_INTERIOR 4

/**
 * Filter flag: vertices are candidates.
 */
#define PICKCUBE_FILTER_VERTEX 1

/**
 * Filter flag: edges are candidates.
 */
#define PICKCUBE_FILTER_EDGE 2

/**
 * Filter flag: faces are candidates.
 */
#define PICKCUBE_FILTER_FACE 4

/**
 * Filter flag: report the inside of a closed object when no surface element is in the region.
 */
#define PICKCUBE_FILTER_INTERIOR 8

/**
 * Filter flags: every kind (the default).
 */
#define PICKCUBE_FILTER_ALL 15

/**
 * Region shape: a cube of half-size = pick distance (the paper's pick cube). Default.
 */
#define PICKCUBE_SHAPE_CUBE 0

/**
 * Region shape: a ball of radius = pick distance.
 */
#define PICKCUBE_SHAPE_SPHERE 1

/**
 * Priority: vertex beats edge beats face beats interior whatever the distances; the
 * closest wins within a kind. Default.
 */
#define PICKCUBE_PRIORITY_TOPOLOGY 0

/**
 * Priority: the closest candidate of any kind wins; the kind order breaks exact ties.
 */
#define PICKCUBE_PRIORITY_NEAREST 1

/**
 * Closed mode: the mesh is closed (enables the is-inside check) when every edge is shared by
 * an even, non-zero number of triangles. Default.
 */
#define PICKCUBE_CLOSED_MODE_AUTO 0

/**
 * Closed mode: the caller asserts the mesh bounds a solid.
 */
#define PICKCUBE_CLOSED_MODE_CLOSED 1

/**
 * Closed mode: never closed; no is-inside check.
 */
#define PICKCUBE_CLOSED_MODE_OPEN 2

/**
 * Struct id for `pickcube_struct_size()` / `pickcube_struct_field_offset()`: `PickcubeVec3d`.
 */
#define PICKCUBE_STRUCT_VEC3D 1

/**
 * Struct id: `PickcubeQuatd`.
 */
#define PICKCUBE_STRUCT_QUATD 2

/**
 * Struct id: `PickcubeTransform`.
 */
#define PICKCUBE_STRUCT_TRANSFORM 3

/**
 * Struct id: `PickcubeRay`.
 */
#define PICKCUBE_STRUCT_RAY 4

/**
 * Struct id: `PickcubeMeshDesc`.
 */
#define PICKCUBE_STRUCT_MESH_DESC 5

/**
 * Struct id: `PickcubeCursorDesc`.
 */
#define PICKCUBE_STRUCT_CURSOR_DESC 6

/**
 * Struct id: `PickcubeCursorStats`.
 */
#define PICKCUBE_STRUCT_CURSOR_STATS 7

/**
 * Struct id: `PickcubeHit`.
 */
#define PICKCUBE_STRUCT_HIT 8

/**
 * Result of every fallible function: `PICKCUBE_OK` (0) or one of the `PICKCUBE_ERROR_*`
 * codes. Values are stable and never reused. On failure `pickcube_last_error_message()`
 * tells which argument, index and value were wrong.
 */
typedef int32_t PickcubeStatus;

/**
 * Describes a mesh for `pickcube_scene_add_mesh()`. Initialise with
 * `pickcube_mesh_desc_default()` and set the fields you need. The library copies what it
 * needs during the call; the arrays may be freed as soon as the call returns.
 *
 * Arrays are given as pointer + count. A NULL pointer with count 0 is an empty array; a
 * NULL pointer with a non-zero count is `PICKCUBE_ERROR_NULL_ARGUMENT`. The optional arrays
 * (`face_ids`, `edge_offsets`, `vertices`) are "not given" when their pointer is NULL, and
 * the library derives them; to give an explicitly empty optional array pass any non-NULL,
 * suitably aligned pointer with count 0.
 *
 * Layout on 64-bit targets (field index: offset): 0 `struct_size`: 0, 1 `closed_mode`: 4,
 * 2 `positions_f32`: 8, 3 `positions_f64`: 16, 4 `position_count`: 24,
 * 5 `position_stride_bytes`: 32, 6 `triangles`: 40, 7 `triangle_index_count`: 48,
 * 8 `face_ids`: 56, 9 `edge_offsets`: 64, 10 `edge_count`: 72, 11 `edge_indices`: 80,
 * 12 `edge_index_count`: 88, 13 `vertices`: 96, 14 `vertex_count`: 104,
 * 15 `feature_angle_degrees`: 112, 16 `coplanar_angle_degrees`: 120; size 128.
 */
typedef struct PickcubeMeshDesc {
  /**
   * `sizeof(PickcubeMeshDesc)` of the header the caller was compiled with (set by
   * `pickcube_mesh_desc_default()`). The struct only ever grows at the end.
   */
  uint32_t struct_size;
  /**
   * `PICKCUBE_CLOSED_MODE_AUTO` (default), `_CLOSED` or `_OPEN`.
   */
  uint32_t closed_mode;
  /**
   * Positions as `float` triples (x, y, z), `position_count` of them; or NULL when
   * `positions_f64` is used. Must be 4-byte aligned. At most one of the two may be set.
   */
  const float *positions_f32;
  /**
   * Positions as `double` triples; or NULL when `positions_f32` is used. 8-byte aligned.
   */
  const double *positions_f64;
  /**
   * Number of positions.
   */
  size_t position_count;
  /**
   * Bytes from one position to the next; 0 means tightly packed (12 for float, 24 for
   * double). Must be a multiple of the element size and at least 3 elements, so
   * interleaved vertex buffers (for example Unity's `Vector3[]`, stride 12) pass without
   * a copy.
   */
  size_t position_stride_bytes;
  /**
   * Triangles as index triples into the positions.
   */
  const uint32_t *triangles;
  /**
   * Number of triangle indices (3 per triangle; must be a multiple of 3). 0 is valid: a
   * mesh of only edges and/or points.
   */
  size_t triangle_index_count;
  /**
   * Optional: a face id per triangle (`triangle_index_count / 3` entries); triangles with
   * the same id form one face. NULL: faces are groups of adjacent coplanar triangles.
   */
  const uint32_t *face_ids;
  /**
   * Optional: polyline edges as `edge_count + 1` offsets into `edge_indices`, starting at
   * 0 and never decreasing; edge `e` is `edge_indices[edge_offsets[e] ..
   * edge_offsets[e + 1]]` (at least 2 points; a closed loop repeats its first index).
   * NULL: feature edges are derived from the triangles.
   */
  const uint32_t *edge_offsets;
  /**
   * Number of polyline edges (`edge_offsets` has `edge_count + 1` entries).
   */
  size_t edge_count;
  /**
   * Position indices of all polylines, one after the other.
   */
  const uint32_t *edge_indices;
  /**
   * Number of entries in `edge_indices` (must equal `edge_offsets[edge_count]`).
   */
  size_t edge_index_count;
  /**
   * Optional: explicit vertices (pickable points) as position indices. NULL: edge end
   * points and isolated positions (used by no triangle and no edge).
   */
  const uint32_t *vertices;
  /**
   * Number of entries in `vertices`.
   */
  size_t vertex_count;
  /**
   * Dihedral angle in degrees, in [0, 180], above which an edge between two triangles is a
   * feature edge. Default 30.
   */
  double feature_angle_degrees;
  /**
   * Largest angle in degrees, in [0, 90], between triangle normals that still counts as
   * coplanar when faces are derived. Default 0.05.
   */
  double coplanar_angle_degrees;
} PickcubeMeshDesc;

/**
 * A mesh inside a scene: a generational 64-bit id. 0 is never a valid id.
 */
typedef uint64_t PickcubeMeshId;

/**
 * An affine transform from mesh coordinates to world space, as a 4x4 matrix of doubles in
 * **column-major** order: `m[4 * column + row]`. The translation is `m[12], m[13], m[14]`;
 * the bottom row `m[3], m[7], m[11], m[15]` must be `0 0 0 1` (within 1e-12).
 *
 * This is the layout of OpenGL, glm, Eigen (default), Unity's `Matrix4x4` memory and
 * Unreal's `FMatrix` transposed. Row-major users: `pickcube_transform_from_row_major()`.
 *
 * Layout: 0 `m`: 0; size 128.
 */
typedef struct PickcubeTransform {
  /**
   * Column-major elements: `m[4 * column + row]`.
   */
  double m[16];
} PickcubeTransform;

/**
 * An object inside a scene: a generational 64-bit id. 0 is never a valid id.
 */
typedef uint64_t PickcubeObjectId;

/**
 * A rotation quaternion `x i + y j + z k + w` (any non-zero length; it is normalized).
 *
 * Layout: 0 `x`: 0, 1 `y`: 8, 2 `z`: 16, 3 `w`: 24; size 32.
 */
typedef struct PickcubeQuatd {
  /**
   * Vector part, x.
   */
  double x;
  /**
   * Vector part, y.
   */
  double y;
  /**
   * Vector part, z.
   */
  double z;
  /**
   * Scalar part.
   */
  double w;
} PickcubeQuatd;

/**
 * Describes a cursor's pick settings for `pickcube_cursor_create()` and
 * `pickcube_cursor_set_desc()`. Initialise with `pickcube_cursor_desc_default()`.
 *
 * Layout (field index: offset): 0 `struct_size`: 0, 1 `shape`: 4, 2 `pick_distance`: 8,
 * 3 `orientation`: 16, 4 `filter`: 48, 5 `priority`: 52, 6 `object_mask`: 56,
 * 7 `reserved`: 60; size 64.
 */
typedef struct PickcubeCursorDesc {
  /**
   * `sizeof(PickcubeCursorDesc)` of the header the caller was compiled with.
   */
  uint32_t struct_size;
  /**
   * `PICKCUBE_SHAPE_CUBE` (default) or `PICKCUBE_SHAPE_SPHERE`.
   */
  uint32_t shape;
  /**
   * Half-size of the cube or radius of the sphere, in world units: finite and `>= 0`.
   * Default 0.01.
   */
  double pick_distance;
  /**
   * Orientation of the cube in world space (a VR hand); finite and non-zero. Default
   * identity `(0, 0, 0, 1)`. Ignored for a sphere.
   */
  struct PickcubeQuatd orientation;
  /**
   * `PICKCUBE_FILTER_*` bits: the entity kinds considered. Default `PICKCUBE_FILTER_ALL`.
   * Unknown bits are rejected.
   */
  uint32_t filter;
  /**
   * `PICKCUBE_PRIORITY_TOPOLOGY` (default) or `PICKCUBE_PRIORITY_NEAREST`.
   */
  uint32_t priority;
  /**
   * Objects are considered when `object_mask & object's mask != 0`. Default `0xFFFFFFFF`.
   */
  uint32_t object_mask;
  /**
   * Must be 0 (room for a future field).
   */
  uint32_t reserved;
} PickcubeCursorDesc;

/**
 * Counters of one cursor's work since creation or the last `pickcube_cursor_reset()`.
 *
 * Layout: 0 `picks`: 0, 1 `cache_hits`: 8, 2 `exact_computations`: 16, 3 `nodes_visited`:
 * 24; size 32.
 */
typedef struct PickcubeCursorStats {
  /**
   * Pick calls that succeeded (point, ray and pick-all).
   */
  uint64_t picks;
  /**
   * Picks answered from the coherence cache without exact recomputation.
   */
  uint64_t cache_hits;
  /**
   * Exact primitive computations (closest point, overlap, ray-triangle tests).
   */
  uint64_t exact_computations;
  /**
   * Tree nodes whose boxes were tested.
   */
  uint64_t nodes_visited;
} PickcubeCursorStats;

/**
 * A point or vector in world space.
 *
 * Layout (field index: offset): 0 `x`: 0, 1 `y`: 8, 2 `z`: 16; size 24.
 */
typedef struct PickcubeVec3d {
  /**
   * X coordinate.
   */
  double x;
  /**
   * Y coordinate.
   */
  double y;
  /**
   * Z coordinate.
   */
  double z;
} PickcubeVec3d;

/**
 * A picked entity, written by the pick functions. All positions are world space.
 *
 * Layout (field index: offset): 0 `kind`: 0, 1 `element`: 4, 2 `object_id`: 8,
 * 3 `user_data`: 16, 4 `mesh_id`: 24, 5 `triangle`: 32, 6 `reserved`: 36, 7 `point`: 40,
 * 8 `normal`: 64, 9 `distance`: 88, 10 `edge_parameter`: 96; size 104.
 */
typedef struct PickcubeHit {
  /**
   * `PICKCUBE_ENTITY_NONE` (nothing picked; every other field is zero),
   * `PICKCUBE_ENTITY_VERTEX`, `_EDGE`, `_FACE` or `_INTERIOR`.
   */
  uint32_t kind;
  /**
   * Vertex: position index. Edge: polyline index (in `edge_offsets` order, or the derived
   * edges' order). Face and interior: face id.
   */
  uint32_t element;
  /**
   * The object.
   */
  PickcubeObjectId object_id;
  /**
   * The object's `user_data`.
   */
  uint64_t user_data;
  /**
   * The mesh the object instances.
   */
  PickcubeMeshId mesh_id;
  /**
   * Face and interior: the input triangle (index / 3 into `triangles`) holding `point`;
   * otherwise `PICKCUBE_NO_INDEX`.
   */
  uint32_t triangle;
  /**
   * Always 0.
   */
  uint32_t reserved;
  /**
   * The nearest point of the entity to the cursor. For an interior hit, the nearest
   * surface point.
   */
  struct PickcubeVec3d point;
  /**
   * Face and interior: the unit normal at `point`, oriented by the triangle's winding.
   * Vertex and edge: zero.
   */
  struct PickcubeVec3d normal;
  /**
   * Euclidean distance from the cursor to `point`. For a ray pick that met no surface, the
   * distance from the ray.
   */
  double distance;
  /**
   * Edge: `k + t` for the point at `t` in [0, 1] along segment `k` of the polyline.
   * Otherwise -1.
   */
  double edge_parameter;
} PickcubeHit;

/**
 * A ray in world space.
 *
 * Layout: 0 `origin`: 0, 1 `direction`: 24, 2 `max_distance`: 48; size 56.
 */
typedef struct PickcubeRay {
  /**
   * Start point.
   */
  struct PickcubeVec3d origin;
  /**
   * Direction: finite and non-zero, any length (distances are world units regardless).
   */
  struct PickcubeVec3d direction;
  /**
   * Farthest distance along the ray that is considered, in world units: `> 0`; use
   * `INFINITY` (from `<math.h>`) for no limit. NaN, 0 and negative values are rejected.
   */
  double max_distance;
} PickcubeRay;

/**
 * Success.
 */
#define PICKCUBE_OK 0

/**
 * A required pointer argument was NULL, or an array pointer was NULL while its count was
 * non-zero. (NULL with count 0 is a valid empty array.)
 */
#define PICKCUBE_ERROR_NULL_ARGUMENT 1

/**
 * An argument was out of range, not finite, misaligned, inconsistent with another argument,
 * or carried an unknown enum value or unknown flag bits.
 */
#define PICKCUBE_ERROR_INVALID_ARGUMENT 2

/**
 * A mesh id or object id is 0, stale (removed), from another scene, of the wrong kind, or a
 * handle pointer does not point to a live object of the expected type.
 */
#define PICKCUBE_ERROR_INVALID_HANDLE 3

/**
 * A caller-owned output array is too small; the required count was written.
 */
#define PICKCUBE_ERROR_BUFFER_TOO_SMALL 4

/**
 * An allocation failed, or a size computation (count × stride) overflowed.
 */
#define PICKCUBE_ERROR_OUT_OF_MEMORY 5

/**
 * The cursor is being used by another thread right now. Nothing was done; the call never
 * blocks. Use one cursor per thread.
 */
#define PICKCUBE_ERROR_BUSY 6

/**
 * The request is well formed but not supported by this version of the library, for example
 * a `struct_size` larger than any this library knows (a newer header).
 */
#define PICKCUBE_ERROR_UNSUPPORTED 7

/**
 * A bug inside the library (a caught Rust panic). The call had no effect on the scene's
 * published snapshot; a scene whose edit panicked refuses further edits.
 */
#define PICKCUBE_ERROR_INTERNAL 8

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

/**
 * The library's version, packed like `PICKCUBE_VERSION` (`major << 22 | minor << 12 |
 * patch`). Compare `pickcube_version() >> 22` with `PICKCUBE_VERSION_MAJOR` to detect a
 * library that does not match the header. Thread-safe; does not allocate.
 */
uint32_t pickcube_version(void);

/**
 * A static, NUL-terminated name of a status code, e.g. `"PICKCUBE_ERROR_BUSY"`;
 * `"PICKCUBE_UNKNOWN_STATUS"` for a value that is not a status. Never NULL; never freed.
 * Thread-safe; does not allocate.
 */
const char *pickcube_status_string(PickcubeStatus status);

/**
 * The message of the most recent failed call **on the calling thread**, naming the function,
 * the argument, the index and the value, e.g. `"pickcube_scene_add_mesh: triangles[5] = 9
 * (triangle 1, corner 2) >= vertex count 4"`; `""` when no call on this thread has failed.
 * Successful calls do not clear it.
 *
 * Never NULL. The string is owned by the library and stays valid until the next failed call
 * on the same thread, or the thread's exit; copy it to keep it. Does not allocate.
 */
const char *pickcube_last_error_message(void);

/**
 * Run-time layout query for language bindings: `sizeof` of a public struct, by
 * `PICKCUBE_STRUCT_*` id, as compiled into this library; 0 for an unknown id. A binding
 * compares it with its own mirror's size at start-up to catch a stale library. Thread-safe;
 * does not allocate.
 */
size_t pickcube_struct_size(uint32_t struct_id);

/**
 * Run-time layout query: the number of fields of a public struct (by `PICKCUBE_STRUCT_*`
 * id), 0 for an unknown id. Nested structs count as one field. Thread-safe.
 */
uint32_t pickcube_struct_field_count(uint32_t struct_id);

/**
 * Run-time layout query: the byte offset of field number `field` (0-based, in declaration
 * order, as listed in each struct's "Layout" comment) of a public struct, or `SIZE_MAX`
 * (`(size_t)-1`) for an unknown struct id or field index. Thread-safe; does not allocate.
 */
size_t pickcube_struct_field_offset(uint32_t struct_id, uint32_t field);

/**
 * Creates an empty scene and writes it to `*out`.
 *
 * Allocates. The scene is owned by the caller until `pickcube_scene_release()`.
 *
 * Returns `PICKCUBE_OK`, or `PICKCUBE_ERROR_NULL_ARGUMENT` (`out` is NULL),
 * `PICKCUBE_ERROR_INVALID_ARGUMENT` (`out` misaligned). On failure `*out` is not written.
 *
 * # Safety
 * `out` must be NULL or valid for writing one pointer.
 */
PickcubeStatus pickcube_scene_create(PickcubeScene **out);

/**
 * Frees a scene, its meshes and objects. NULL is a no-op.
 *
 * Hits already returned stay valid (they are plain values); the scene's ids become
 * meaningless. No other call may use the scene during or after this call (from any
 * thread): releasing a scene that another thread is picking or editing is undefined
 * behaviour. A pointer that is not a live scene is ignored when detected (best effort).
 *
 * # Safety
 * `scene` must be NULL or a pointer returned by `pickcube_scene_create()` that was not
 * released yet and is not in use by another thread.
 */
void pickcube_scene_release(PickcubeScene *scene);

/**
 * Publishes the scene's current state (every edit since the last commit) as the snapshot
 * that picks read. Picks running on other threads keep the snapshot they started with.
 *
 * Allocates (the new snapshot); cost grows with the number of objects, not triangles.
 * Thread-safe: serialized with edits.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT`, `PICKCUBE_ERROR_INVALID_HANDLE`
 * (not a live scene) or `PICKCUBE_ERROR_INTERNAL` (an earlier edit panicked).
 *
 * # Safety
 * `scene` must be NULL or a live scene.
 */
PickcubeStatus pickcube_scene_commit(PickcubeScene *scene);

/**
 * A mesh description with every field at its default: `struct_size` set, no arrays,
 * feature angle 30 degrees, coplanar angle 0.05 degrees, closed mode AUTO. Does not allocate.
 */
struct PickcubeMeshDesc pickcube_mesh_desc_default(void);

/**
 * Validates a mesh description, copies the geometry, derives its topology (vertices, edges,
 * faces) and trees, adds the mesh to the scene and writes its id to `*out`.
 *
 * The mesh is built before the scene's edit lock is taken, so other threads' edits and all
 * picks proceed meanwhile. Allocates (about the size of the input plus its trees). The mesh
 * is pickable only through objects (`pickcube_scene_add_object()`), after a commit.
 *
 * Returns `PICKCUBE_OK`, or (with the scene unchanged and `*out` not written):
 * `PICKCUBE_ERROR_NULL_ARGUMENT` (`scene`, `desc` or `out` NULL, or an array NULL with a
 * non-zero count); `PICKCUBE_ERROR_INVALID_ARGUMENT` (an index count not a multiple of 3,
 * an index out of range, a NaN, infinite or too large coordinate (limit 1e15), a bad or
 * misaligned stride or pointer, both position arrays set, malformed edge offsets, a face id
 * count mismatch, an angle out of range, an unknown closed mode, `struct_size` 0);
 * `PICKCUBE_ERROR_UNSUPPORTED` (`struct_size` from a newer header);
 * `PICKCUBE_ERROR_OUT_OF_MEMORY` (allocation failed, or count x stride overflows);
 * `PICKCUBE_ERROR_INVALID_HANDLE` (not a live scene). The message names the field, index
 * and value, e.g. `pickcube_scene_add_mesh: triangles[5] = 9 (triangle 1, corner 2) >=
 * vertex count 4`.
 *
 * Empty meshes (no positions) are valid and never hit. Degenerate triangles are accepted but
 * never reported as face hits.
 *
 * # Safety
 * `scene` must be NULL or a live scene; `desc` NULL or a valid description whose non-NULL
 * arrays hold at least as many elements as their counts say; `out` NULL or writable.
 */
PickcubeStatus pickcube_scene_add_mesh(PickcubeScene *scene,
                                       const struct PickcubeMeshDesc *desc,
                                       PickcubeMeshId *out);

/**
 * Removes a mesh id. Objects already using the mesh keep their geometry (the mesh is freed
 * with its last object); the id can no longer be used to add objects. Does not allocate.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT`, or `PICKCUBE_ERROR_INVALID_HANDLE`
 * (0, stale, foreign, or an object id; the scene is unchanged).
 *
 * # Safety
 * `scene` must be NULL or a live scene.
 */
PickcubeStatus pickcube_scene_remove_mesh(PickcubeScene *scene, PickcubeMeshId mesh);

/**
 * The identity transform. Does not allocate.
 */
struct PickcubeTransform pickcube_transform_identity(void);

/**
 * Converts a row-major 4x4 matrix (`rows[4 * row + column]`, as in DirectX-style math
 * libraries written out row by row) to a `PickcubeTransform` (column-major), i.e. transposes
 * it. The result is not validated here; the functions that take it validate it.
 *
 * `rows` NULL returns an all-zero matrix, which every function rejects (its bottom row is
 * not `0 0 0 1`). Does not allocate.
 *
 * # Safety
 * `rows` must be NULL or point to 16 readable doubles.
 */
struct PickcubeTransform pickcube_transform_from_row_major(const double *rows);

/**
 * Adds an object: `mesh` placed in the world by `transform` (NULL = identity), reported
 * with `user_data` in hits, visible to every cursor (mask 0xFFFFFFFF). Writes its id to
 * `*out`. The object is pickable after the next `pickcube_scene_commit()`.
 *
 * Transforms must be finite, affine (bottom row 0 0 0 1), invertible (not singular) and
 * translate by at most 1e15; mirrors and non-uniform scale are fine. Allocates a little.
 *
 * Returns `PICKCUBE_OK`, or (scene unchanged, `*out` not written)
 * `PICKCUBE_ERROR_NULL_ARGUMENT` (`scene` or `out`), `PICKCUBE_ERROR_INVALID_HANDLE` (bad
 * mesh id or scene), `PICKCUBE_ERROR_INVALID_ARGUMENT` (bad transform, naming the element).
 *
 * # Safety
 * `scene` must be NULL or a live scene, `transform` NULL or readable, `out` NULL or
 * writable.
 */
PickcubeStatus pickcube_scene_add_object(PickcubeScene *scene,
                                         PickcubeMeshId mesh,
                                         const struct PickcubeTransform *transform,
                                         uint64_t user_data,
                                         PickcubeObjectId *out);

/**
 * Moves an object (replaces its transform). Only its box in the top-level tree changes; no
 * mesh data is rebuilt. Takes effect at the next commit. Does not allocate.
 *
 * Returns `PICKCUBE_OK`, or (object unchanged) `PICKCUBE_ERROR_NULL_ARGUMENT` (`scene` or
 * `transform`), `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_INVALID_ARGUMENT` (bad
 * transform).
 *
 * # Safety
 * `scene` must be NULL or a live scene, `transform` NULL or readable.
 */
PickcubeStatus pickcube_object_set_transform(PickcubeScene *scene,
                                             PickcubeObjectId object,
                                             const struct PickcubeTransform *transform);

/**
 * Sets an object's visibility/layer mask: a cursor sees the object when
 * `mask & cursor object_mask != 0`; 0 hides it from every cursor. Takes effect at the next
 * commit. Does not allocate.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` or `PICKCUBE_ERROR_INVALID_HANDLE`.
 *
 * # Safety
 * `scene` must be NULL or a live scene.
 */
PickcubeStatus pickcube_object_set_mask(PickcubeScene *scene,
                                        PickcubeObjectId object,
                                        uint32_t mask);

/**
 * Sets the user data reported with an object's hits. Takes effect at the next commit.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` or `PICKCUBE_ERROR_INVALID_HANDLE`.
 *
 * # Safety
 * `scene` must be NULL or a live scene.
 */
PickcubeStatus pickcube_object_set_user_data(PickcubeScene *scene,
                                             PickcubeObjectId object,
                                             uint64_t user_data);

/**
 * Removes an object; its id becomes stale (never valid again). Takes effect for picks at
 * the next commit. Does not allocate.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` or `PICKCUBE_ERROR_INVALID_HANDLE`
 * (0, stale, foreign, or a mesh id; the scene is unchanged).
 *
 * # Safety
 * `scene` must be NULL or a live scene.
 */
PickcubeStatus pickcube_scene_remove_object(PickcubeScene *scene, PickcubeObjectId object);

/**
 * Cursor settings with every field at its default: `struct_size` set, cube shape, pick
 * distance 0.01, identity orientation, every entity kind, topology priority, object mask
 * 0xFFFFFFFF. Does not allocate.
 */
struct PickcubeCursorDesc pickcube_cursor_desc_default(void);

/**
 * Creates a cursor with the given settings and writes it to `*out`.
 *
 * Allocates. The cursor is owned by the caller until `pickcube_cursor_release()`; it is not
 * tied to a scene (pass the scene to each pick).
 *
 * Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`desc` or
 * `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (negative, NaN or infinite pick distance, zero or
 * non-finite orientation, unknown shape, priority or filter bits, non-zero `reserved`,
 * `struct_size` 0 or unknown and smaller), `PICKCUBE_ERROR_UNSUPPORTED` (`struct_size`
 * larger than this library knows).
 *
 * # Safety
 * `desc` must be NULL or readable; `out` NULL or writable.
 */
PickcubeStatus pickcube_cursor_create(const struct PickcubeCursorDesc *desc, PickcubeCursor **out);

/**
 * Replaces a cursor's settings; on failure the old settings stay. Does not allocate.
 *
 * Returns `PICKCUBE_OK`, the statuses of `pickcube_cursor_create()` for `desc`,
 * `PICKCUBE_ERROR_INVALID_HANDLE` (not a live cursor) or `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` must be NULL or a live cursor; `desc` NULL or readable.
 */
PickcubeStatus pickcube_cursor_set_desc(PickcubeCursor *cursor,
                                        const struct PickcubeCursorDesc *desc);

/**
 * Frees a cursor. NULL is a no-op. The cursor must not be in use by another thread during
 * or after this call; when another thread is detected inside a call on it, the cursor is
 * not freed (it leaks) and the thread's last error message says so. A pointer that is not a
 * live cursor is ignored when detected (best effort).
 *
 * # Safety
 * `cursor` must be NULL or a pointer returned by `pickcube_cursor_create()` that was not
 * released yet and is not in use by another thread.
 */
void pickcube_cursor_release(PickcubeCursor *cursor);

/**
 * Clears a cursor's statistics and cached state (keeps its settings). Does not allocate.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT`, `PICKCUBE_ERROR_INVALID_HANDLE` or
 * `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` must be NULL or a live cursor.
 */
PickcubeStatus pickcube_cursor_reset(PickcubeCursor *cursor);

/**
 * Writes a cursor's statistics since creation or the last reset. Does not allocate.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor` or `out`),
 * `PICKCUBE_ERROR_INVALID_HANDLE` or `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` must be NULL or a live cursor; `out` NULL or writable.
 */
PickcubeStatus pickcube_cursor_stats(PickcubeCursor *cursor, struct PickcubeCursorStats *out);

/**
 * Picks around a world-space position (a 3D cursor): the best vertex, edge or face that
 * meets the cursor's region (cube or sphere of half-size = pick distance), by the cursor's
 * priority and filter; when none does and the filter allows it, the closed object the
 * position is inside. Writes the result to `*out`; no hit is `PICKCUBE_OK` with
 * `out->kind == PICKCUBE_ENTITY_NONE` and every other field zero.
 *
 * Reads the scene's last committed snapshot: safe to call from many threads at once (each
 * with its own cursor), also while another thread edits and commits the scene; the result
 * is consistent with exactly one committed state. Does not allocate once the cursor is warm.
 *
 * Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
 * `scene` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (NaN, infinite or too large
 * position, limit 1e15), `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `out` NULL or writable.
 */
PickcubeStatus pickcube_cursor_pick(PickcubeCursor *cursor,
                                    const PickcubeScene *scene,
                                    struct PickcubeVec3d position,
                                    struct PickcubeHit *out);

/**
 * Ray pick (desktop mouse picking): places the cursor's region where the ray first meets a
 * surface and picks there, so a vertex or edge near the hit point wins over the face under
 * topology priority. When the ray meets no surface, vertices and edges within the pick
 * distance *of the ray* are candidates (wireframes and point clouds stay pickable) and
 * `distance` is the distance from the ray. No hit is `PICKCUBE_OK` with
 * `out->kind == PICKCUBE_ENTITY_NONE`.
 *
 * Threading and allocation as `pickcube_cursor_pick()`.
 *
 * Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
 * `scene`, `ray` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (non-finite origin, zero or
 * non-finite direction, `max_distance` NaN or `<= 0`; use `INFINITY` for no limit),
 * `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `ray` NULL or readable; `out` NULL or writable.
 */
PickcubeStatus pickcube_cursor_pick_ray(PickcubeCursor *cursor,
                                        const PickcubeScene *scene,
                                        const struct PickcubeRay *ray,
                                        struct PickcubeHit *out);

/**
 * Every entity of the allowed kinds that meets the cursor's region around `position`, one
 * hit per entity (its nearest point), best first (the order of the cursor's priority, ties
 * broken by object id then element id); when there is none, the closed objects the
 * position is inside (if the filter allows interiors).
 *
 * Two-call idiom: with `capacity` 0 (`hits` may then be NULL) only `*count` is written,
 * with the number of hits. When `capacity` is too small, the first `capacity` hits and
 * `*count` = the required number are written and the call returns
 * `PICKCUBE_ERROR_BUFFER_TOO_SMALL`. Otherwise the hits and `*count` are written and the
 * call returns `PICKCUBE_OK`. A scene committed between two
 * calls may change the count.
 *
 * Threading as `pickcube_cursor_pick()`. Allocates only when a call finds more hits than
 * any earlier call on this cursor (the cursor keeps its buffer).
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_BUFFER_TOO_SMALL`, or (nothing written)
 * `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`, `scene` or `count`, or `hits` NULL with
 * `capacity > 0`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (bad position or misaligned `hits`),
 * `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `hits` NULL or writable for `capacity`
 * elements; `count` NULL or writable.
 */
PickcubeStatus pickcube_cursor_pick_all(PickcubeCursor *cursor,
                                        const PickcubeScene *scene,
                                        struct PickcubeVec3d position,
                                        struct PickcubeHit *hits,
                                        size_t capacity,
                                        size_t *count);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* PICKCUBE_H */
