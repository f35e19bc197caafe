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
 *   Snapping (pickcube_cursor_snap, _snap_ray, _snap_candidates) says where the cursor should
 *   go: FreeCAD-class modes (PICKCUBE_SNAP_ENDPOINT, _MIDPOINT, _CENTER, _ANGLE,
 *   _INTERSECTION, _PERPENDICULAR, _EXTENSION, _PARALLEL, _NEAR_EDGE, _NEAR_FACE, _GRID,
 *   _SPECIAL, _ORTHO, _POLAR) ranked by a configurable priority in which a "near" snap never
 *   beats a precise one, with the guide geometry a viewer draws and, on request, every
 *   candidate with the rule that decided the winner.
 *
 *   Each cursor keeps a coherence cache (exact: results equal fresh picks) and optional
 *   stickiness; see PickcubeCursorDesc.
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
 * Struct id: `PickcubeSnapDesc`.
 */
#define PICKCUBE_STRUCT_SNAP_DESC 9

/**
 * Struct id: `PickcubeSnap`.
 */
#define PICKCUBE_STRUCT_SNAP 10

/**
 * Struct id: `PickcubeSnapCandidate`.
 */
#define PICKCUBE_STRUCT_SNAP_CANDIDATE 11

/**
 * Struct id: `PickcubeEdgeCircle`.
 */
#define PICKCUBE_STRUCT_EDGE_CIRCLE 12

/**
 * Snap mode: none. `PickcubeSnap::mode` when nothing snapped; as `PickcubeSnapDesc::modes`
 * it snaps nothing.
 */
#define PICKCUBE_SNAP_NONE 0

/**
 * Snap mode flag: vertices (edge end points, corners, isolated point-cloud points). Hit: the
 * vertex.
 */
#define PICKCUBE_SNAP_ENDPOINT 1

/**
 * Snap mode flag: midpoints of edges (by arc length, or on the recognised arc; `index`
 * `PICKCUBE_NO_INDEX`) and of segment `index` of a general polyline. Hit: the edge.
 */
#define PICKCUBE_SNAP_MIDPOINT 2

/**
 * Snap mode flag: centres of circular edges and arcs (hit: the edge; guide: the circle) and
 * centroids of planar faces (hit: the face).
 */
#define PICKCUBE_SNAP_CENTER 4

/**
 * Snap mode flag: points at 0, 30, 45, 60, 90, ... 330 degrees on a circular edge (`index`:
 * the angle in degrees, from the working plane's u axis). Hit: the edge; guide: the circle.
 */
#define PICKCUBE_SNAP_ANGLE 8

/**
 * Snap mode flag: where two edges meet (`index` 0: in 3D; 1: apparent, their projections
 * onto the working plane cross, the point lies on the plane; 3: apparent in the camera view
 * of `PickcubeSnapDesc::view_projection` (`has_camera` = 1), their screen projections cross
 * within the tolerance of the cursor's pixel but they do not meet in 3D, the point lies on
 * the edge nearer to the eye at the crossing, the first hit) or an edge pierces a face of
 * another object (`index` 2). Hits: both entities.
 */
#define PICKCUBE_SNAP_INTERSECTION 16

/**
 * Snap mode flag: the foot of the perpendicular from the reference point onto an edge or
 * face. Hit: the entity; guide: the line from the reference point to the foot. Needs
 * `has_reference`.
 */
#define PICKCUBE_SNAP_PERPENDICULAR 32

/**
 * Snap mode flag: points on the line extending a straight edge hovered now or recently
 * (the last 8 hovered by this cursor) beyond its first (`index` 0) or last (`index` 1)
 * point. Hit: the edge; guide: the line from that end to the point.
 */
#define PICKCUBE_SNAP_EXTENSION 64

/**
 * Snap mode flag: points on the line through the reference point parallel to a straight
 * edge hovered now or recently. Hit: the edge; guide: the line from the reference point.
 * Needs `has_reference`.
 */
#define PICKCUBE_SNAP_PARALLEL 128

/**
 * Snap mode flag ("near", passive): the nearest point of an edge. Hit: the edge. Never wins
 * over a precise mode.
 */
#define PICKCUBE_SNAP_NEAR_EDGE 256

/**
 * Snap mode flag ("near", passive): the nearest point of a face. Hit: the face. Never wins
 * over a precise mode.
 */
#define PICKCUBE_SNAP_NEAR_FACE 512

/**
 * Snap mode flag: the nearest node of the working plane's grid. No hit. Needs
 * `has_working_plane` and a non-zero grid spacing.
 */
#define PICKCUBE_SNAP_GRID 1024

/**
 * Snap mode flag: points supplied per object with `pickcube_cursor_set_special_points()`
 * (`index`: position in the object's list). Hit: the object, as a vertex hit with element
 * `PICKCUBE_NO_INDEX`.
 */
#define PICKCUBE_SNAP_SPECIAL 2048

/**
 * Snap constraint flag: points on the axis lines through the reference point (`index` 0,
 * 1, 2: working-plane u, v, normal; world x, y, z without a plane). No hit; guide: the line
 * from the reference point. Needs `has_reference`.
 */
#define PICKCUBE_SNAP_ORTHO 4096

/**
 * Snap constraint flag: points on lines through the reference point in the working plane
 * (the world xy plane without one) at `index * polar_step_degrees` degrees. No hit; guide
 * as for ortho. Needs `has_reference`.
 */
#define PICKCUBE_SNAP_POLAR 8192

/**
 * Snap mode flags: every mode (the default of `PickcubeSnapDesc::modes`).
 */
#define PICKCUBE_SNAP_ALL 16383

/**
 * Number of snap modes: the length of `PickcubeSnapDesc::priority`.
 */
#define PICKCUBE_SNAP_MODE_COUNT 14

/**
 * Tolerance unit: world units (default).
 */
#define PICKCUBE_TOLERANCE_WORLD 0

/**
 * Tolerance unit: screen pixels, converted to world units at the cursor's depth with the
 * camera of the snap description (`has_camera` must be 1).
 */
#define PICKCUBE_TOLERANCE_PIXELS 1

/**
 * Snap guide: nothing to draw.
 */
#define PICKCUBE_SNAP_GUIDE_NONE 0

/**
 * Snap guide: a (dotted) line segment `guide_from` to `guide_to`.
 */
#define PICKCUBE_SNAP_GUIDE_LINE 1

/**
 * Snap guide: a circle `guide_centre`, `guide_normal` (unit), `guide_radius`.
 */
#define PICKCUBE_SNAP_GUIDE_CIRCLE 2

/**
 * Snap rule: the winner was the only candidate.
 */
#define PICKCUBE_SNAP_RULE_ONLY_CANDIDATE 0

/**
 * Snap rule: a precise snap beat a "near" snap (`_NEAR_EDGE`, `_NEAR_FACE`).
 */
#define PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR 1

/**
 * Snap rule: the priority order decided.
 */
#define PICKCUBE_SNAP_RULE_PRIORITY 2

/**
 * Snap rule: same mode priority, the nearer one won.
 */
#define PICKCUBE_SNAP_RULE_DISTANCE 3

/**
 * Snap rule: same mode priority, the previous winner kept its place through hysteresis
 * although the other was nearer.
 */
#define PICKCUBE_SNAP_RULE_HYSTERESIS 4

/**
 * Snap rule: same mode and distance; ids, index and coordinates decided.
 */
#define PICKCUBE_SNAP_RULE_TIE_BREAK 5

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
 * Versions: 64 bytes (fields up to `reserved`; the cursor options then take their
 * defaults: coherence on, stickiness off) and 80 bytes (this header). Both sizes are
 * accepted.
 *
 * Layout (field index: offset): 0 `struct_size`: 0, 1 `shape`: 4, 2 `pick_distance`: 8,
 * 3 `orientation`: 16, 4 `filter`: 48, 5 `priority`: 52, 6 `object_mask`: 56,
 * 7 `reserved`: 60, 8 `coherence`: 64, 9 `reserved2`: 68, 10 `stickiness`: 72; size 80.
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
  /**
   * Coherence cache: 1 (default) reuses what the previous pick found near the cursor, 0
   * computes every pick from scratch. Results are identical either way (the cache is an
   * acceleration, never an approximation); only the cost differs. Other values are
   * rejected.
   */
  uint32_t coherence;
  /**
   * Must be 0 (padding made explicit, room for a future field).
   */
  uint32_t reserved2;
  /**
   * Hysteresis ("stickiness") factor `k` of the point and ray picks: 0 (default) turns it
   * off; otherwise a finite `k >= 1`. NaN, infinities, negative values and values in
   * (0, 1) are rejected.
   *
   * The rule, exactly: let `P` be the hit this cursor returned last and `W` the winner of
   * the new pick. If `W` is `P`'s entity, or `W`'s kind has higher priority than `P`'s
   * (vertex > edge > face > interior), `W` is returned. Otherwise, if `P`'s entity (same
   * object, kind and element, not an interior hit) is still within distance
   * `k * pick_distance` of the cursor and still passes the filter and mask, `P`'s entity
   * is returned, recomputed at the new position (nearest point, distance). Otherwise `W`
   * is returned (possibly none).
   *
   * "Last hit" is cleared by `pickcube_cursor_reset()`, `pickcube_cursor_set_desc()` and
   * a pick of a different scene. `pickcube_cursor_pick_all()` ignores stickiness and
   * does not change the last hit.
   */
  double stickiness;
} PickcubeCursorDesc;

/**
 * Counters of one cursor's work since creation or the last `pickcube_cursor_reset()`.
 *
 * Layout: 0 `picks`: 0, 1 `cache_hits`: 8, 2 `exact_computations`: 16, 3 `nodes_visited`:
 * 24; size 32.
 */
typedef struct PickcubeCursorStats {
  /**
   * Pick and snap calls on this cursor (point, ray and pick-all picks; snaps, ray snaps
   * and candidate lists). A call rejected for a NULL or invalid pointer, handle or
   * description is not counted.
   */
  uint64_t picks;
  /**
   * Picks in which the coherence cache answered at least one entity kind without a tree
   * search (from a neutral zone: its listed primitives only, or nothing), and snaps whose
   * search around the cursor the snap neutral zone skipped (see `pickcube_cursor_snap()`).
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
   * distance from the ray; for `pickcube_cursor_raycast()`, the distance along the ray.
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
 * Describes a snap for `pickcube_cursor_snap()`, `pickcube_cursor_snap_ray()` and
 * `pickcube_cursor_snap_candidates()`: which modes, which wins, the tolerance, the camera,
 * the reference point and the working plane. Initialise with `pickcube_snap_desc_default()`
 * and set the fields you need. Read during the call only.
 *
 * Ranking (first rule that differs decides; `PickcubeSnap::rule` says which):
 * 1. a precise snap beats a "near" one (`_NEAR_EDGE`, `_NEAR_FACE`) whatever the order;
 * 2. the `priority` order (among `PICKCUBE_SNAP_INTERSECTION` snaps, real ones, `index` 0 and
 *    2, before apparent ones, `index` 1 and 3);
 * 3. the distance from the cursor (from the ray for `pickcube_cursor_snap_ray()`; with
 *    hysteresis, the previous winner's distance counts `hysteresis * tolerance` less, and it
 *    stays eligible up to `(1 + hysteresis) * tolerance`);
 * 4. ids, index and coordinates, so the order is total.
 *
 * Layout (field index: offset): 0 `struct_size`: 0, 1 `modes`: 4, 2 `priority`: 8,
 * 3 `tolerance`: 64, 4 `tolerance_unit`: 72, 5 `has_camera`: 76, 6 `view_projection`: 80,
 * 7 `viewport`: 208, 8 `has_reference`: 224, 9 `has_working_plane`: 228, 10 `reference`: 232,
 * 11 `plane_origin`: 256, 12 `plane_normal`: 280, 13 `plane_u_axis`: 304,
 * 14 `grid_spacing`: 328, 15 `polar_step_degrees`: 344, 16 `hysteresis`: 352,
 * 17 `apparent_intersections`: 360, 18 `object_mask`: 364, 19 `constrain`: 368,
 * 20 `reserved`: 372; size 376 (published sizes: 368, without `constrain` and `reserved`,
 * and 376).
 *
 * The `struct_size` also tells which `PickcubeSnap` the caller has: with 368 the library
 * writes only the first 400 bytes of `*out` (the `PickcubeSnap` of that header), with 376
 * all of it.
 */
typedef struct PickcubeSnapDesc {
  /**
   * `sizeof(PickcubeSnapDesc)` of the header the caller was compiled with (set by
   * `pickcube_snap_desc_default()`). The struct only ever grows at the end.
   */
  uint32_t struct_size;
  /**
   * `PICKCUBE_SNAP_*` flags: the enabled modes. Default `PICKCUBE_SNAP_ALL`. Unknown bits
   * are rejected.
   */
  uint32_t modes;
  /**
   * Priority order, first wins: single `PICKCUBE_SNAP_*` flags, each at most once; 0
   * entries are skipped. Modes not listed follow the listed ones in the default order.
   * All zeros (the default) is the CAD default order: endpoint, special, center, midpoint,
   * angle, intersection, perpendicular, extension, parallel, ortho, polar, near edge,
   * near face, grid. An entry that is not a single mode flag, or a mode listed twice, is
   * rejected.
   */
  uint32_t priority[PICKCUBE_SNAP_MODE_COUNT];
  /**
   * Snap radius around the cursor, in `tolerance_unit`: finite and `>= 0`. Every
   * candidate lies within it (world distance from the cursor to the snapped point; for
   * rays, from the ray at the candidate's depth). Default 0.01.
   */
  double tolerance;
  /**
   * `PICKCUBE_TOLERANCE_WORLD` (default) or `PICKCUBE_TOLERANCE_PIXELS` (needs
   * `has_camera` = 1).
   */
  uint32_t tolerance_unit;
  /**
   * 1: `view_projection` and `viewport` are given (needed for pixel tolerances; also
   * gives apparent intersections in the camera view); 0 (default): ignored.
   */
  uint32_t has_camera;
  /**
   * World to clip space (projection * view) as 16 doubles in **column-major** order
   * (`m[4 * column + row]`, as `PickcubeTransform`), OpenGL or D3D depth convention:
   * finite and invertible. A cursor behind the camera (clip w <= 0) fails the snap.
   */
  double view_projection[16];
  /**
   * Viewport width and height in pixels: finite and `> 0`.
   */
  double viewport[2];
  /**
   * 1: `reference` is given (the last point of the command, FreeCAD's "last point");
   * 0 (default): perpendicular, parallel, ortho and polar produce nothing.
   */
  uint32_t has_reference;
  /**
   * 1: the working plane (`plane_origin`, `plane_normal`, `plane_u_axis`, `grid_spacing`)
   * is given; 0 (default): no grid snaps and no apparent intersections in a plane, angle
   * and polar directions are measured in the world xy plane from +x.
   */
  uint32_t has_working_plane;
  /**
   * The reference point, world space; finite, |coordinates| <= 1e15.
   */
  struct PickcubeVec3d reference;
  /**
   * A point of the working plane, also a grid node.
   */
  struct PickcubeVec3d plane_origin;
  /**
   * Working plane normal: finite, non-zero, any length.
   */
  struct PickcubeVec3d plane_normal;
  /**
   * In-plane u direction (any length; its component along the normal is removed): finite,
   * not parallel to the normal. The 0 degree direction of angle and polar snaps.
   */
  struct PickcubeVec3d plane_u_axis;
  /**
   * Grid spacing along u and v in world units: finite and `>= 0`; 0 disables the grid.
   */
  double grid_spacing[2];
  /**
   * Angle step of polar lines in degrees, in (0, 180]. Default 45.
   */
  double polar_step_degrees;
  /**
   * Hysteresis as a fraction of the tolerance, in [0, 1]; 0 (default) disables it. See
   * the ranking above.
   */
  double hysteresis;
  /**
   * 1 (default): report apparent intersections in the working plane (with
   * `has_working_plane` = 1) and in the camera view (with `has_camera` = 1; the screen
   * tolerance is the pixel tolerance, or the world tolerance converted to pixels at the
   * cursor); 0: only 3D ones.
   */
  uint32_t apparent_intersections;
  /**
   * Objects are considered when `object_mask & object's mask != 0`. Default `0xFFFFFFFF`.
   */
  uint32_t object_mask;
  /**
   * 1: `PICKCUBE_SNAP_ORTHO` and `_POLAR` act as constraints on the winner (FreeCAD's
   * `constrain`): with `has_reference` = 1 and either mode on, the winning snap's point,
   * whatever its mode, is projected onto the enabled ortho or polar line through the
   * reference point nearest to it (ties: ortho, then the lower index), and
   * `PickcubeSnap::constraint` names that line; the projection need not lie within the
   * tolerance. A winner that is itself an ortho or polar candidate is left as it is. The
   * candidates (`pickcube_cursor_snap_candidates()`) are ranked and listed unconstrained.
   * 0 (default): ortho and polar are only candidates of their own.
   */
  uint32_t constrain;
  /**
   * Must be 0.
   */
  uint32_t reserved;
} PickcubeSnapDesc;

/**
 * The result of `pickcube_cursor_snap()` and `pickcube_cursor_snap_ray()`. All positions
 * are world space. No snap: `mode == PICKCUBE_SNAP_NONE` and every other field zero.
 *
 * Layout (field index: offset): 0 `mode`: 0, 1 `index`: 4, 2 `point`: 8, 3 `distance`: 32,
 * 4 `rule`: 40, 5 `hit_count`: 44, 6 `hits`: 48, 7 `guide_kind`: 256,
 * 8 `candidate_count`: 260, 9 `guide_from`: 264, 10 `guide_to`: 288, 11 `guide_centre`: 312,
 * 12 `guide_normal`: 336, 13 `guide_radius`: 360, 14 `cursor`: 368, 15 `tolerance`: 392,
 * 16 `constraint`: 400, 17 `constraint_index`: 404, 18 `unconstrained_point`: 408,
 * 19 `constraint_from`: 432, 20 `constraint_to`: 456; size 480 (published sizes: 400,
 * without the `constraint*` fields, and 480). How much is written follows the
 * `struct_size` of the `PickcubeSnapDesc` passed with it (see there).
 */
typedef struct PickcubeSnap {
  /**
   * The winning mode: one `PICKCUBE_SNAP_*` flag, or `PICKCUBE_SNAP_NONE`.
   */
  uint32_t mode;
  /**
   * Mode-specific index (see each `PICKCUBE_SNAP_*` flag); otherwise `PICKCUBE_NO_INDEX`.
   */
  uint32_t index;
  /**
   * The snapped point.
   */
  struct PickcubeVec3d point;
  /**
   * Distance from the cursor to `point`, world units; for `pickcube_cursor_snap_ray()`
   * the distance from the ray's sight segment.
   */
  double distance;
  /**
   * `PICKCUBE_SNAP_RULE_*`: the rule that put the winner ahead of the runner-up.
   */
  uint32_t rule;
  /**
   * Number of valid entries in `hits` (0, 1 or 2).
   */
  uint32_t hit_count;
  /**
   * The entities involved, first `hit_count` valid (the rest zero). Each hit's `point` is
   * the entity's point nearest to the snapped point; `distance` is from the cursor to it.
   */
  struct PickcubeHit hits[2];
  /**
   * `PICKCUBE_SNAP_GUIDE_NONE`, `_LINE` or `_CIRCLE`: what a UI draws with the marker.
   */
  uint32_t guide_kind;
  /**
   * How many candidates there were (as `pickcube_cursor_snap_candidates()` would list).
   */
  uint32_t candidate_count;
  /**
   * Line guide: start. Otherwise zero.
   */
  struct PickcubeVec3d guide_from;
  /**
   * Line guide: end. Otherwise zero.
   */
  struct PickcubeVec3d guide_to;
  /**
   * Circle guide: centre. Otherwise zero.
   */
  struct PickcubeVec3d guide_centre;
  /**
   * Circle guide: unit normal. Otherwise zero.
   */
  struct PickcubeVec3d guide_normal;
  /**
   * Circle guide: radius. Otherwise zero.
   */
  double guide_radius;
  /**
   * The cursor position the snap was computed for (for a ray: where the ray placed it, see
   * `pickcube_cursor_snap_ray()`).
   */
  struct PickcubeVec3d cursor;
  /**
   * The tolerance used, in world units (a pixel tolerance converted at the cursor).
   */
  double tolerance;
  /**
   * `PICKCUBE_SNAP_ORTHO` or `PICKCUBE_SNAP_POLAR` when `PickcubeSnapDesc::constrain`
   * projected `point` onto that constraint line through the reference point (`mode`,
   * `hits`, `index` and the guide stay the winner's); `PICKCUBE_SNAP_NONE` (0) otherwise.
   */
  uint32_t constraint;
  /**
   * The constraint line, numbered as the `index` of that mode's snaps: ortho 0, 1, 2
   * (working-plane u, v, normal, or world x, y, z), polar `k` (`k * polar_step_degrees`).
   * 0 without a constraint.
   */
  uint32_t constraint_index;
  /**
   * The winner's own point before the projection; zero without a constraint.
   */
  struct PickcubeVec3d unconstrained_point;
  /**
   * The constraint guide line (dotted in a UI): from the reference point...
   */
  struct PickcubeVec3d constraint_from;
  /**
   * ... to the constrained `point`. Both zero without a constraint.
   */
  struct PickcubeVec3d constraint_to;
} PickcubeSnap;

/**
 * One candidate, written by `pickcube_cursor_snap_candidates()`. Fields as in
 * `PickcubeSnap`; `rule` is, for the winner, the rule that put it ahead of the runner-up,
 * and for every other candidate, the rule by which the winner beat it.
 *
 * Layout (field index: offset): 0 `mode`: 0, 1 `index`: 4, 2 `point`: 8, 3 `distance`: 32,
 * 4 `rule`: 40, 5 `hit_count`: 44, 6 `hits`: 48, 7 `guide_kind`: 256, 8 `winner`: 260,
 * 9 `sticky`: 264, 10 `reserved`: 268, 11 `guide_from`: 272, 12 `guide_to`: 296,
 * 13 `guide_centre`: 320, 14 `guide_normal`: 344, 15 `guide_radius`: 368; size 376.
 */
typedef struct PickcubeSnapCandidate {
  /**
   * The mode that produced it: one `PICKCUBE_SNAP_*` flag.
   */
  uint32_t mode;
  /**
   * Mode-specific index; otherwise `PICKCUBE_NO_INDEX`.
   */
  uint32_t index;
  /**
   * The snapped point.
   */
  struct PickcubeVec3d point;
  /**
   * Distance from the cursor to `point`, world units.
   */
  double distance;
  /**
   * `PICKCUBE_SNAP_RULE_*` (see above).
   */
  uint32_t rule;
  /**
   * Number of valid entries in `hits` (0, 1 or 2).
   */
  uint32_t hit_count;
  /**
   * The entities involved, first `hit_count` valid (the rest zero).
   */
  struct PickcubeHit hits[2];
  /**
   * `PICKCUBE_SNAP_GUIDE_*`.
   */
  uint32_t guide_kind;
  /**
   * 1 for the winner (always the first candidate), else 0.
   */
  uint32_t winner;
  /**
   * 1 when this candidate is the previous snap's winner (hysteresis applies to it).
   */
  uint32_t sticky;
  /**
   * Always 0.
   */
  uint32_t reserved;
  /**
   * Line guide: start. Otherwise zero.
   */
  struct PickcubeVec3d guide_from;
  /**
   * Line guide: end. Otherwise zero.
   */
  struct PickcubeVec3d guide_to;
  /**
   * Circle guide: centre. Otherwise zero.
   */
  struct PickcubeVec3d guide_centre;
  /**
   * Circle guide: unit normal. Otherwise zero.
   */
  struct PickcubeVec3d guide_normal;
  /**
   * Circle guide: radius. Otherwise zero.
   */
  double guide_radius;
} PickcubeSnapCandidate;

/**
 * Exact circle data for one edge of a mesh (from a B-rep), for
 * `pickcube_cursor_set_edge_circles()`: that edge is a circle or arc with this centre,
 * normal and radius, and skips the circle fit.
 *
 * Layout (field index: offset): 0 `edge`: 0, 1 `reserved`: 4, 2 `centre`: 8, 3 `normal`:
 * 32, 4 `radius`: 56; size 64.
 */
typedef struct PickcubeEdgeCircle {
  /**
   * Edge (polyline) index in the mesh, as in `PickcubeHit::element` of its edge hits. An
   * index the mesh does not have is never met (no error).
   */
  uint32_t edge;
  /**
   * Must be 0.
   */
  uint32_t reserved;
  /**
   * Centre, in the mesh's input coordinates (as passed to `pickcube_scene_add_mesh()`):
   * finite.
   */
  struct PickcubeVec3d centre;
  /**
   * Normal of the circle's plane: finite and non-zero, any length.
   */
  struct PickcubeVec3d normal;
  /**
   * Radius: finite and `> 0`.
   */
  double radius;
} PickcubeEdgeCircle;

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
 * 0xFFFFFFFF, coherence cache on, stickiness off. Does not allocate.
 */
struct PickcubeCursorDesc pickcube_cursor_desc_default(void);

/**
 * Creates a cursor with the given settings and writes it to `*out`.
 *
 * Allocates. The cursor is owned by the caller until `pickcube_cursor_release()`; it is not
 * tied to a scene (pass the scene to each pick). It owns its coherence cache, statistics
 * and snapping state (feature caches, special points, exact circles, hover history).
 *
 * Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`desc` or
 * `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (negative, NaN or infinite pick distance, zero or
 * non-finite orientation, unknown shape, priority or filter bits, non-zero `reserved` or
 * `reserved2`, `coherence` not 0 or 1, `stickiness` not 0 and not a finite value >= 1,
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
 * Clears the sticky hit (the stickiness rule starts afresh). Changing the pick settings
 * (pick distance, shape, filter, priority, object mask), `coherence` or `stickiness` also
 * drops the coherence cache (results are the same; the next pick is a fresh one); the same
 * settings again keep it. Statistics and snapping state are kept.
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
 * Clears a cursor's statistics and cached state: the counters of `pickcube_cursor_stats()`,
 * the coherence cache, the sticky hit of the stickiness rule, and the snapping state (feature
 * caches, hover history of extension and parallel snaps, previous snap winner of the
 * hysteresis). Keeps the settings, the special points and the exact circles. The next pick
 * is computed from scratch. Does not allocate.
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
 * Raycast: the first surface the ray meets among the objects the cursor's `object_mask`
 * lets through, with no pick region around it (the cheapest ray query; it is what places a
 * pick cube where a camera ray meets a surface). A hit is written as a
 * `PICKCUBE_ENTITY_FACE` hit: `point` on the triangle, `normal` the triangle's unit normal
 * (oriented by its winding), `triangle` the input triangle, `element` its face, and
 * `distance` the distance **along the ray** from its origin (world units, at most
 * `max_distance`). Ties go to the lower object id, then the lower triangle index. No hit is
 * `PICKCUBE_OK` with `out->kind == PICKCUBE_ENTITY_NONE`. The cursor's filter, shape and pick
 * distance are not used; the call counts as a pick in `pickcube_cursor_stats()` and leaves
 * the cursor's cache and hysteresis state alone.
 *
 * Threading as `pickcube_cursor_pick()`. Never allocates.
 *
 * Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
 * `scene`, `ray` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (non-finite origin, zero or
 * non-finite direction, `max_distance` NaN or `<= 0`; use `INFINITY` for no limit),
 * `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `ray` NULL or readable; `out` NULL or writable.
 */
PickcubeStatus pickcube_cursor_raycast(PickcubeCursor *cursor,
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

/**
 * A snap description with every field at its default: `struct_size` set, every mode
 * (`PICKCUBE_SNAP_ALL`), the CAD default priority (all zeros), tolerance 0.01 world units, no
 * camera (`view_projection` identity, `viewport` zero), no reference point, no working plane
 * (the fields hold the world xy plane with grid spacing 0), polar step 45 degrees, no
 * hysteresis, apparent intersections on, object mask 0xFFFFFFFF. Does not allocate.
 */
struct PickcubeSnapDesc pickcube_snap_desc_default(void);

/**
 * Snaps around a world-space cursor position: the best snap point within the tolerance, by
 * the description's modes and ranking (see `PickcubeSnapDesc`). Writes it to `*out`; no snap
 * is `PICKCUBE_OK` with `out->mode == PICKCUBE_SNAP_NONE` and every other field zero.
 *
 * The cursor's pick settings (shape, pick distance, filter, priority, mask, stickiness) are
 * not used: the snap description carries everything. The cursor's snapping state is: its
 * feature caches (recognised circles, midpoints, face centroids; built once per mesh on
 * first use), its special points and exact circles, the straight edges it hovered recently
 * (for `PICKCUBE_SNAP_EXTENSION` and `_PARALLEL`; this call updates them) and the previous
 * winner (for hysteresis; this call updates it), and its snap neutral zone: when a snap finds
 * nothing from the geometry around the cursor, the distance to the nearest vertex, edge,
 * face, snap feature and special point it could have found is measured, and while the
 * cursor stays within that distance minus the tolerance (same scene commit, mask, special
 * points and circles), later snaps skip the search around the cursor (grid, ortho, polar,
 * extension, parallel and apparent intersections are still computed). Results are identical
 * either way; the zone is used when the cursor's `coherence` option is on, and such a snap
 * counts as a cache hit in `pickcube_cursor_stats()`. Snapping a different scene than the
 * last call forgets the hover history and the previous winner. Counts in the statistics
 * like a pick.
 *
 * Threading as `pickcube_cursor_pick()`: reads the scene's last committed snapshot, any
 * number of cursors at once. Allocates when a mesh is met for the first time (its feature
 * cache) and when a call finds more candidates than any earlier call on this cursor.
 *
 * Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
 * `scene`, `desc` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (NaN, infinite or too large
 * position, limit 1e15; any invalid field of `desc`: unknown mode bits, a priority entry
 * that is not a single mode flag or repeats one, NaN or negative tolerance, pixel tolerance
 * without a camera, a singular or non-finite camera, a cursor behind the camera, a boolean
 * field not 0 or 1, ...; `desc->struct_size` 0 or unknown), `PICKCUBE_ERROR_UNSUPPORTED`
 * (`desc->struct_size` larger than this library knows), `PICKCUBE_ERROR_INVALID_HANDLE`,
 * `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `desc` NULL or readable; `out` NULL or
 * writable.
 */
PickcubeStatus pickcube_cursor_snap(PickcubeCursor *cursor,
                                    const PickcubeScene *scene,
                                    struct PickcubeVec3d position,
                                    const struct PickcubeSnapDesc *desc,
                                    struct PickcubeSnap *out);

/**
 * Snaps where a camera ray points (desktop mouse snapping). The entities that count are
 * those close to the *ray*: over a hole seen obliquely, the hole's rim and centre are right
 * under the mouse although the ray meets the far wall or the floor behind. The call snaps
 * like `pickcube_cursor_snap()` at several positions on the ray and merges the candidates:
 * the primary position (where the ray first meets a surface, else where it crosses the
 * working plane, if given, else the nearest vertex or edge point within the tolerance of the
 * ray), the working-plane crossing in front of it, and the ray's closest approaches to the
 * vertices, edges, circle centres, midpoints, face centroids and special points within the
 * tolerance of the ray (the 16 front-most). The ray up to the surface point plus the
 * tolerance there is the sight segment (geometry behind the surface is hidden); each
 * candidate's `distance` is from the sight segment, and it counts when that is within the
 * tolerance at its depth (a pixel tolerance is converted there). Then the ranking of
 * `PickcubeSnapDesc` decides. `out->cursor` is the primary position and `out->tolerance`
 * the tolerance there. A ray that finds nothing is `PICKCUBE_OK` with
 * `out->mode == PICKCUBE_SNAP_NONE` and every other field zero.
 *
 * Threading, state and allocation as `pickcube_cursor_snap()`.
 *
 * Returns the statuses of `pickcube_cursor_snap()`, with `PICKCUBE_ERROR_NULL_ARGUMENT` also
 * for `ray` and `PICKCUBE_ERROR_INVALID_ARGUMENT` also for a non-finite ray origin, a zero or
 * non-finite direction, or `max_distance` NaN or `<= 0` (use `INFINITY` for no limit).
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `ray` and `desc` NULL or readable; `out` NULL
 * or writable.
 */
PickcubeStatus pickcube_cursor_snap_ray(PickcubeCursor *cursor,
                                        const PickcubeScene *scene,
                                        const struct PickcubeRay *ray,
                                        const struct PickcubeSnapDesc *desc,
                                        struct PickcubeSnap *out);

/**
 * Every snap candidate around `position`, ranked (the winner first, flagged `winner = 1`),
 * each with the `PICKCUBE_SNAP_RULE_*` that decided its place: "why did it snap there".
 * The first candidate is what `pickcube_cursor_snap()` would return at this position; this
 * call does not change the hover history or the previous winner.
 *
 * Two-call idiom as `pickcube_cursor_pick_all()`: with `capacity` 0 (`candidates` may then
 * be NULL) only `*count` is written, with the number of candidates. When `capacity` is too
 * small, the first `capacity` candidates and `*count` = the required number are written and
 * the call returns `PICKCUBE_ERROR_BUFFER_TOO_SMALL`. Otherwise the candidates and `*count`
 * are written and the call returns `PICKCUBE_OK` (`*count` 0: nothing to snap to).
 *
 * Threading as `pickcube_cursor_snap()`. Allocates when a call finds more candidates than
 * any earlier call on this cursor (the cursor keeps its buffer) and for new feature caches.
 *
 * Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_BUFFER_TOO_SMALL`, or (nothing written) the other
 * statuses of `pickcube_cursor_snap()`, with `PICKCUBE_ERROR_NULL_ARGUMENT` for `count` or
 * for `candidates` NULL with `capacity > 0`, and `PICKCUBE_ERROR_INVALID_ARGUMENT` for a
 * misaligned `candidates`.
 *
 * # Safety
 * `cursor` and `scene` must be NULL or live; `desc` NULL or readable; `candidates` NULL or
 * writable for `capacity` elements; `count` NULL or writable.
 */
PickcubeStatus pickcube_cursor_snap_candidates(PickcubeCursor *cursor,
                                               const PickcubeScene *scene,
                                               struct PickcubeVec3d position,
                                               const struct PickcubeSnapDesc *desc,
                                               struct PickcubeSnapCandidate *candidates,
                                               size_t capacity,
                                               size_t *count);

/**
 * Sets (replaces) the special points of an object for this cursor's snaps
 * (`PICKCUBE_SNAP_SPECIAL`: a wall's base point, a socket). The points are in the object's
 * mesh input coordinates (as passed to `pickcube_scene_add_mesh()`), so they move with the
 * object's transform. `count` 0 removes the object's points.
 *
 * The points belong to the cursor, keyed by the id: they are copied (the array may be freed
 * when the call returns) and kept until replaced or the cursor is released
 * (`pickcube_cursor_reset()` keeps them). They apply to the object with this id in whatever
 * scene is snapped; an id that is not a live object there is never met (no error). Snap
 * cost grows with the number of objects that have special points near the cursor, not with
 * the number of points.
 *
 * Allocates (the copy). Returns `PICKCUBE_OK`, or (nothing changed)
 * `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`, or `points` NULL with `count > 0`),
 * `PICKCUBE_ERROR_INVALID_HANDLE` (`object` 0 or not a live cursor),
 * `PICKCUBE_ERROR_INVALID_ARGUMENT` (a NaN, infinite or too large coordinate, limit 1e15;
 * misaligned `points`), `PICKCUBE_ERROR_OUT_OF_MEMORY` (`count` overflows),
 * `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` must be NULL or live; `points` NULL or readable for `count` elements.
 */
PickcubeStatus pickcube_cursor_set_special_points(PickcubeCursor *cursor,
                                                  PickcubeObjectId object,
                                                  const struct PickcubeVec3d *points,
                                                  size_t count);

/**
 * Sets (replaces) exact circle data for edges of a mesh, from a B-rep: those edges are
 * circles or arcs with the given centre, normal and radius (for `PICKCUBE_SNAP_CENTER` and
 * `_ANGLE`) instead of what the circle fit recognises. `count` 0 removes the mesh's data.
 * The other edges of the mesh are still fitted.
 *
 * The data belongs to the cursor, keyed by the mesh id: it is copied (the array may be
 * freed when the call returns) and kept until replaced or the cursor is released
 * (`pickcube_cursor_reset()` keeps it). It applies to the mesh with this id in whatever
 * scene is snapped; an id that is not a live mesh there, or an edge index the mesh does not
 * have, is never met (no error). The mesh's feature cache is rebuilt on its next snap.
 *
 * Allocates (the copy). Returns `PICKCUBE_OK`, or (nothing changed)
 * `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`, or `circles` NULL with `count > 0`),
 * `PICKCUBE_ERROR_INVALID_HANDLE` (`mesh` 0 or not a live cursor),
 * `PICKCUBE_ERROR_INVALID_ARGUMENT` (a non-finite centre, a zero or non-finite normal, a
 * radius NaN or `<= 0`, non-zero `reserved`, misaligned `circles`),
 * `PICKCUBE_ERROR_OUT_OF_MEMORY` (`count` overflows), `PICKCUBE_ERROR_BUSY`.
 *
 * # Safety
 * `cursor` must be NULL or live; `circles` NULL or readable for `count` elements.
 */
PickcubeStatus pickcube_cursor_set_edge_circles(PickcubeCursor *cursor,
                                                PickcubeMeshId mesh,
                                                const struct PickcubeEdgeCircle *circles,
                                                size_t count);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* PICKCUBE_H */
