//! The C-visible types and constants: `#[repr(C)]` structs, `uint32_t` enums and flags, and
//! the status codes. Everything here is plain data; conversions to the Rust API live in the
//! function modules.

/// Major version of the library. The shared library's SONAME is `libpickcube.so.<major>`.
pub const PICKCUBE_VERSION_MAJOR: u32 = 0;
/// Minor version of the library.
pub const PICKCUBE_VERSION_MINOR: u32 = 1;
/// Patch version of the library.
pub const PICKCUBE_VERSION_PATCH: u32 = 0;
/// The version as one number, `major << 22 | minor << 12 | patch`, as returned by
/// `pickcube_version()`. Compare it with this macro to detect a header/library mismatch.
pub const PICKCUBE_VERSION: u32 =
    (PICKCUBE_VERSION_MAJOR << 22) | (PICKCUBE_VERSION_MINOR << 12) | PICKCUBE_VERSION_PATCH;

/// Result of every fallible function: `PICKCUBE_OK` (0) or one of the `PICKCUBE_ERROR_*`
/// codes. Values are stable and never reused. On failure `pickcube_last_error_message()`
/// tells which argument, index and value were wrong.
pub type PickcubeStatus = i32;

/// Success.
pub const PICKCUBE_OK: PickcubeStatus = 0;
/// A required pointer argument was NULL, or an array pointer was NULL while its count was
/// non-zero. (NULL with count 0 is a valid empty array.)
pub const PICKCUBE_ERROR_NULL_ARGUMENT: PickcubeStatus = 1;
/// An argument was out of range, not finite, misaligned, inconsistent with another argument,
/// or carried an unknown enum value or unknown flag bits.
pub const PICKCUBE_ERROR_INVALID_ARGUMENT: PickcubeStatus = 2;
/// A mesh id or object id is 0, stale (removed), from another scene, of the wrong kind, or a
/// handle pointer does not point to a live object of the expected type.
pub const PICKCUBE_ERROR_INVALID_HANDLE: PickcubeStatus = 3;
/// A caller-owned output array is too small; the required count was written.
pub const PICKCUBE_ERROR_BUFFER_TOO_SMALL: PickcubeStatus = 4;
/// An allocation failed, or a size computation (count × stride) overflowed.
pub const PICKCUBE_ERROR_OUT_OF_MEMORY: PickcubeStatus = 5;
/// The cursor is being used by another thread right now. Nothing was done; the call never
/// blocks. Use one cursor per thread.
pub const PICKCUBE_ERROR_BUSY: PickcubeStatus = 6;
/// The request is well formed but not supported by this version of the library, for example
/// a `struct_size` larger than any this library knows (a newer header).
pub const PICKCUBE_ERROR_UNSUPPORTED: PickcubeStatus = 7;
/// A bug inside the library (a caught Rust panic). The call had no effect on the scene's
/// published snapshot; a scene whose edit panicked refuses further edits.
pub const PICKCUBE_ERROR_INTERNAL: PickcubeStatus = 8;

/// A mesh inside a scene: a generational 64-bit id. 0 is never a valid id.
pub type PickcubeMeshId = u64;
/// An object inside a scene: a generational 64-bit id. 0 is never a valid id.
pub type PickcubeObjectId = u64;

/// "No index": `PickcubeHit::triangle` of a vertex or edge hit.
pub const PICKCUBE_NO_INDEX: u32 = u32::MAX;

/// Hit kind: nothing was picked (the other fields of the hit are zero).
pub const PICKCUBE_ENTITY_NONE: u32 = 0;
/// Hit kind: a vertex (a corner, an edge end point, a point of a point cloud).
pub const PICKCUBE_ENTITY_VERTEX: u32 = 1;
/// Hit kind: an edge (a polyline: a feature edge, a B-rep edge, a wire).
pub const PICKCUBE_ENTITY_EDGE: u32 = 2;
/// Hit kind: a face (one or more triangles).
pub const PICKCUBE_ENTITY_FACE: u32 = 3;
/// Hit kind: the inside of a closed object whose surface the pick region does not touch.
pub const PICKCUBE_ENTITY_INTERIOR: u32 = 4;

/// Filter flag: vertices are candidates.
pub const PICKCUBE_FILTER_VERTEX: u32 = 1;
/// Filter flag: edges are candidates.
pub const PICKCUBE_FILTER_EDGE: u32 = 2;
/// Filter flag: faces are candidates.
pub const PICKCUBE_FILTER_FACE: u32 = 4;
/// Filter flag: report the inside of a closed object when no surface element is in the region.
pub const PICKCUBE_FILTER_INTERIOR: u32 = 8;
/// Filter flags: every kind (the default).
pub const PICKCUBE_FILTER_ALL: u32 = 15;

/// Region shape: a cube of half-size = pick distance (the paper's pick cube). Default.
pub const PICKCUBE_SHAPE_CUBE: u32 = 0;
/// Region shape: a ball of radius = pick distance.
pub const PICKCUBE_SHAPE_SPHERE: u32 = 1;

/// Priority: vertex beats edge beats face beats interior whatever the distances; the
/// closest wins within a kind. Default.
pub const PICKCUBE_PRIORITY_TOPOLOGY: u32 = 0;
/// Priority: the closest candidate of any kind wins; the kind order breaks exact ties.
pub const PICKCUBE_PRIORITY_NEAREST: u32 = 1;

/// Closed mode: the mesh is closed (enables the is-inside check) when every edge is shared by
/// an even, non-zero number of triangles. Default.
pub const PICKCUBE_CLOSED_MODE_AUTO: u32 = 0;
/// Closed mode: the caller asserts the mesh bounds a solid.
pub const PICKCUBE_CLOSED_MODE_CLOSED: u32 = 1;
/// Closed mode: never closed; no is-inside check.
pub const PICKCUBE_CLOSED_MODE_OPEN: u32 = 2;

/// Struct id for `pickcube_struct_size()` / `pickcube_struct_field_offset()`: `PickcubeVec3d`.
pub const PICKCUBE_STRUCT_VEC3D: u32 = 1;
/// Struct id: `PickcubeQuatd`.
pub const PICKCUBE_STRUCT_QUATD: u32 = 2;
/// Struct id: `PickcubeTransform`.
pub const PICKCUBE_STRUCT_TRANSFORM: u32 = 3;
/// Struct id: `PickcubeRay`.
pub const PICKCUBE_STRUCT_RAY: u32 = 4;
/// Struct id: `PickcubeMeshDesc`.
pub const PICKCUBE_STRUCT_MESH_DESC: u32 = 5;
/// Struct id: `PickcubeCursorDesc`.
pub const PICKCUBE_STRUCT_CURSOR_DESC: u32 = 6;
/// Struct id: `PickcubeCursorStats`.
pub const PICKCUBE_STRUCT_CURSOR_STATS: u32 = 7;
/// Struct id: `PickcubeHit`.
pub const PICKCUBE_STRUCT_HIT: u32 = 8;

/// Struct id: `PickcubeSnapDesc`.
pub const PICKCUBE_STRUCT_SNAP_DESC: u32 = 9;
/// Struct id: `PickcubeSnap`.
pub const PICKCUBE_STRUCT_SNAP: u32 = 10;
/// Struct id: `PickcubeSnapCandidate`.
pub const PICKCUBE_STRUCT_SNAP_CANDIDATE: u32 = 11;
/// Struct id: `PickcubeEdgeCircle`.
pub const PICKCUBE_STRUCT_EDGE_CIRCLE: u32 = 12;

/// Snap mode: none. `PickcubeSnap::mode` when nothing snapped; as `PickcubeSnapDesc::modes`
/// it snaps nothing.
pub const PICKCUBE_SNAP_NONE: u32 = 0;
/// Snap mode flag: vertices (edge end points, corners, isolated point-cloud points). Hit: the
/// vertex.
pub const PICKCUBE_SNAP_ENDPOINT: u32 = 0x1;
/// Snap mode flag: midpoints of edges (by arc length, or on the recognised arc; `index`
/// `PICKCUBE_NO_INDEX`) and of segment `index` of a general polyline. Hit: the edge.
pub const PICKCUBE_SNAP_MIDPOINT: u32 = 0x2;
/// Snap mode flag: centres of circular edges and arcs (hit: the edge; guide: the circle) and
/// centroids of planar faces (hit: the face).
pub const PICKCUBE_SNAP_CENTER: u32 = 0x4;
/// Snap mode flag: points at 0, 30, 45, 60, 90, ... 330 degrees on a circular edge (`index`:
/// the angle in degrees, from the working plane's u axis). Hit: the edge; guide: the circle.
pub const PICKCUBE_SNAP_ANGLE: u32 = 0x8;
/// Snap mode flag: where two edges meet (`index` 0: in 3D; 1: apparent, their projections
/// onto the working plane cross, the point lies on the plane; 3: apparent in the camera view
/// of `PickcubeSnapDesc::view_projection` (`has_camera` = 1), their screen projections cross
/// within the tolerance of the cursor's pixel but they do not meet in 3D, the point lies on
/// the edge nearer to the eye at the crossing, the first hit) or an edge pierces a face of
/// another object (`index` 2). Hits: both entities.
pub const PICKCUBE_SNAP_INTERSECTION: u32 = 0x10;
/// Snap mode flag: the foot of the perpendicular from the reference point onto an edge or
/// face. Hit: the entity; guide: the line from the reference point to the foot. Needs
/// `has_reference`.
pub const PICKCUBE_SNAP_PERPENDICULAR: u32 = 0x20;
/// Snap mode flag: points on the line extending a straight edge hovered now or recently
/// (the last 8 hovered by this cursor) beyond its first (`index` 0) or last (`index` 1)
/// point. Hit: the edge; guide: the line from that end to the point.
pub const PICKCUBE_SNAP_EXTENSION: u32 = 0x40;
/// Snap mode flag: points on the line through the reference point parallel to a straight
/// edge hovered now or recently. Hit: the edge; guide: the line from the reference point.
/// Needs `has_reference`.
pub const PICKCUBE_SNAP_PARALLEL: u32 = 0x80;
/// Snap mode flag ("near", passive): the nearest point of an edge. Hit: the edge. Never wins
/// over a precise mode.
pub const PICKCUBE_SNAP_NEAR_EDGE: u32 = 0x100;
/// Snap mode flag ("near", passive): the nearest point of a face. Hit: the face. Never wins
/// over a precise mode.
pub const PICKCUBE_SNAP_NEAR_FACE: u32 = 0x200;
/// Snap mode flag: the nearest node of the working plane's grid. No hit. Needs
/// `has_working_plane` and a non-zero grid spacing.
pub const PICKCUBE_SNAP_GRID: u32 = 0x400;
/// Snap mode flag: points supplied per object with `pickcube_cursor_set_special_points()`
/// (`index`: position in the object's list). Hit: the object, as a vertex hit with element
/// `PICKCUBE_NO_INDEX`.
pub const PICKCUBE_SNAP_SPECIAL: u32 = 0x800;
/// Snap constraint flag: points on the axis lines through the reference point (`index` 0,
/// 1, 2: working-plane u, v, normal; world x, y, z without a plane). No hit; guide: the line
/// from the reference point. Needs `has_reference`.
pub const PICKCUBE_SNAP_ORTHO: u32 = 0x1000;
/// Snap constraint flag: points on lines through the reference point in the working plane
/// (the world xy plane without one) at `index * polar_step_degrees` degrees. No hit; guide
/// as for ortho. Needs `has_reference`.
pub const PICKCUBE_SNAP_POLAR: u32 = 0x2000;
/// Snap mode flags: every mode (the default of `PickcubeSnapDesc::modes`).
pub const PICKCUBE_SNAP_ALL: u32 = 0x3FFF;
/// Number of snap modes: the length of `PickcubeSnapDesc::priority`.
pub const PICKCUBE_SNAP_MODE_COUNT: usize = 14;

/// Tolerance unit: world units (default).
pub const PICKCUBE_TOLERANCE_WORLD: u32 = 0;
/// Tolerance unit: screen pixels, converted to world units at the cursor's depth with the
/// camera of the snap description (`has_camera` must be 1).
pub const PICKCUBE_TOLERANCE_PIXELS: u32 = 1;

/// Snap guide: nothing to draw.
pub const PICKCUBE_SNAP_GUIDE_NONE: u32 = 0;
/// Snap guide: a (dotted) line segment `guide_from` to `guide_to`.
pub const PICKCUBE_SNAP_GUIDE_LINE: u32 = 1;
/// Snap guide: a circle `guide_centre`, `guide_normal` (unit), `guide_radius`.
pub const PICKCUBE_SNAP_GUIDE_CIRCLE: u32 = 2;

/// Snap rule: the winner was the only candidate.
pub const PICKCUBE_SNAP_RULE_ONLY_CANDIDATE: u32 = 0;
/// Snap rule: a precise snap beat a "near" snap (`_NEAR_EDGE`, `_NEAR_FACE`).
pub const PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR: u32 = 1;
/// Snap rule: the priority order decided.
pub const PICKCUBE_SNAP_RULE_PRIORITY: u32 = 2;
/// Snap rule: same mode priority, the nearer one won.
pub const PICKCUBE_SNAP_RULE_DISTANCE: u32 = 3;
/// Snap rule: same mode priority, the previous winner kept its place through hysteresis
/// although the other was nearer.
pub const PICKCUBE_SNAP_RULE_HYSTERESIS: u32 = 4;
/// Snap rule: same mode and distance; ids, index and coordinates decided.
pub const PICKCUBE_SNAP_RULE_TIE_BREAK: u32 = 5;

/// A point or vector in world space.
///
/// Layout (field index: offset): 0 `x`: 0, 1 `y`: 8, 2 `z`: 16; size 24.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PickcubeVec3d {
    /// X coordinate.
    pub x: f64,
    /// Y coordinate.
    pub y: f64,
    /// Z coordinate.
    pub z: f64,
}

/// A rotation quaternion `x i + y j + z k + w` (any non-zero length; it is normalized).
///
/// Layout: 0 `x`: 0, 1 `y`: 8, 2 `z`: 16, 3 `w`: 24; size 32.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PickcubeQuatd {
    /// Vector part, x.
    pub x: f64,
    /// Vector part, y.
    pub y: f64,
    /// Vector part, z.
    pub z: f64,
    /// Scalar part.
    pub w: f64,
}

/// An affine transform from mesh coordinates to world space, as a 4x4 matrix of doubles in
/// **column-major** order: `m[4 * column + row]`. The translation is `m[12], m[13], m[14]`;
/// the bottom row `m[3], m[7], m[11], m[15]` must be `0 0 0 1` (within 1e-12).
///
/// This is the layout of OpenGL, glm, Eigen (default), Unity's `Matrix4x4` memory and
/// Unreal's `FMatrix` transposed. Row-major users: `pickcube_transform_from_row_major()`.
///
/// Layout: 0 `m`: 0; size 128.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickcubeTransform {
    /// Column-major elements: `m[4 * column + row]`.
    pub m: [f64; 16],
}

/// A ray in world space.
///
/// Layout: 0 `origin`: 0, 1 `direction`: 24, 2 `max_distance`: 48; size 56.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickcubeRay {
    /// Start point.
    pub origin: PickcubeVec3d,
    /// Direction: finite and non-zero, any length (distances are world units regardless).
    pub direction: PickcubeVec3d,
    /// Farthest distance along the ray that is considered, in world units: `> 0`; use
    /// `INFINITY` (from `<math.h>`) for no limit. NaN, 0 and negative values are rejected.
    pub max_distance: f64,
}

/// Describes a mesh for `pickcube_scene_add_mesh()`. Initialise with
/// `pickcube_mesh_desc_default()` and set the fields you need. The library copies what it
/// needs during the call; the arrays may be freed as soon as the call returns.
///
/// Arrays are given as pointer + count. A NULL pointer with count 0 is an empty array; a
/// NULL pointer with a non-zero count is `PICKCUBE_ERROR_NULL_ARGUMENT`. The optional arrays
/// (`face_ids`, `edge_offsets`, `vertices`) are "not given" when their pointer is NULL, and
/// the library derives them; to give an explicitly empty optional array pass any non-NULL,
/// suitably aligned pointer with count 0.
///
/// Layout on 64-bit targets (field index: offset): 0 `struct_size`: 0, 1 `closed_mode`: 4,
/// 2 `positions_f32`: 8, 3 `positions_f64`: 16, 4 `position_count`: 24,
/// 5 `position_stride_bytes`: 32, 6 `triangles`: 40, 7 `triangle_index_count`: 48,
/// 8 `face_ids`: 56, 9 `edge_offsets`: 64, 10 `edge_count`: 72, 11 `edge_indices`: 80,
/// 12 `edge_index_count`: 88, 13 `vertices`: 96, 14 `vertex_count`: 104,
/// 15 `feature_angle_degrees`: 112, 16 `coplanar_angle_degrees`: 120; size 128.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct PickcubeMeshDesc {
    /// `sizeof(PickcubeMeshDesc)` of the header the caller was compiled with (set by
    /// `pickcube_mesh_desc_default()`). The struct only ever grows at the end.
    pub struct_size: u32,
    /// `PICKCUBE_CLOSED_MODE_AUTO` (default), `_CLOSED` or `_OPEN`.
    pub closed_mode: u32,
    /// Positions as `float` triples (x, y, z), `position_count` of them; or NULL when
    /// `positions_f64` is used. Must be 4-byte aligned. At most one of the two may be set.
    pub positions_f32: *const f32,
    /// Positions as `double` triples; or NULL when `positions_f32` is used. 8-byte aligned.
    pub positions_f64: *const f64,
    /// Number of positions.
    pub position_count: usize,
    /// Bytes from one position to the next; 0 means tightly packed (12 for float, 24 for
    /// double). Must be a multiple of the element size and at least 3 elements, so
    /// interleaved vertex buffers (for example Unity's `Vector3[]`, stride 12) pass without
    /// a copy.
    pub position_stride_bytes: usize,
    /// Triangles as index triples into the positions.
    pub triangles: *const u32,
    /// Number of triangle indices (3 per triangle; must be a multiple of 3). 0 is valid: a
    /// mesh of only edges and/or points.
    pub triangle_index_count: usize,
    /// Optional: a face id per triangle (`triangle_index_count / 3` entries); triangles with
    /// the same id form one face. NULL: faces are groups of adjacent coplanar triangles.
    pub face_ids: *const u32,
    /// Optional: polyline edges as `edge_count + 1` offsets into `edge_indices`, starting at
    /// 0 and never decreasing; edge `e` is `edge_indices[edge_offsets[e] ..
    /// edge_offsets[e + 1]]` (at least 2 points; a closed loop repeats its first index).
    /// NULL: feature edges are derived from the triangles.
    pub edge_offsets: *const u32,
    /// Number of polyline edges (`edge_offsets` has `edge_count + 1` entries).
    pub edge_count: usize,
    /// Position indices of all polylines, one after the other.
    pub edge_indices: *const u32,
    /// Number of entries in `edge_indices` (must equal `edge_offsets[edge_count]`).
    pub edge_index_count: usize,
    /// Optional: explicit vertices (pickable points) as position indices. NULL: edge end
    /// points and isolated positions (used by no triangle and no edge).
    pub vertices: *const u32,
    /// Number of entries in `vertices`.
    pub vertex_count: usize,
    /// Dihedral angle in degrees, in [0, 180], above which an edge between two triangles is a
    /// feature edge. Default 30.
    pub feature_angle_degrees: f64,
    /// Largest angle in degrees, in [0, 90], between triangle normals that still counts as
    /// coplanar when faces are derived. Default 0.05.
    pub coplanar_angle_degrees: f64,
}

/// Describes a cursor's pick settings for `pickcube_cursor_create()` and
/// `pickcube_cursor_set_desc()`. Initialise with `pickcube_cursor_desc_default()`.
///
/// Versions: 64 bytes (fields up to `reserved`; the cursor options then take their
/// defaults: coherence on, stickiness off) and 80 bytes (this header). Both sizes are
/// accepted.
///
/// Layout (field index: offset): 0 `struct_size`: 0, 1 `shape`: 4, 2 `pick_distance`: 8,
/// 3 `orientation`: 16, 4 `filter`: 48, 5 `priority`: 52, 6 `object_mask`: 56,
/// 7 `reserved`: 60, 8 `coherence`: 64, 9 `reserved2`: 68, 10 `stickiness`: 72; size 80.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickcubeCursorDesc {
    /// `sizeof(PickcubeCursorDesc)` of the header the caller was compiled with.
    pub struct_size: u32,
    /// `PICKCUBE_SHAPE_CUBE` (default) or `PICKCUBE_SHAPE_SPHERE`.
    pub shape: u32,
    /// Half-size of the cube or radius of the sphere, in world units: finite and `>= 0`.
    /// Default 0.01.
    pub pick_distance: f64,
    /// Orientation of the cube in world space (a VR hand); finite and non-zero. Default
    /// identity `(0, 0, 0, 1)`. Ignored for a sphere.
    pub orientation: PickcubeQuatd,
    /// `PICKCUBE_FILTER_*` bits: the entity kinds considered. Default `PICKCUBE_FILTER_ALL`.
    /// Unknown bits are rejected.
    pub filter: u32,
    /// `PICKCUBE_PRIORITY_TOPOLOGY` (default) or `PICKCUBE_PRIORITY_NEAREST`.
    pub priority: u32,
    /// Objects are considered when `object_mask & object's mask != 0`. Default `0xFFFFFFFF`.
    pub object_mask: u32,
    /// Must be 0 (room for a future field).
    pub reserved: u32,
    /// Coherence cache: 1 (default) reuses what the previous pick found near the cursor, 0
    /// computes every pick from scratch. Results are identical either way (the cache is an
    /// acceleration, never an approximation); only the cost differs. Other values are
    /// rejected.
    pub coherence: u32,
    /// Must be 0 (padding made explicit, room for a future field).
    pub reserved2: u32,
    /// Hysteresis ("stickiness") factor `k` of the point and ray picks: 0 (default) turns it
    /// off; otherwise a finite `k >= 1`. NaN, infinities, negative values and values in
    /// (0, 1) are rejected.
    ///
    /// The rule, exactly: let `P` be the hit this cursor returned last and `W` the winner of
    /// the new pick. If `W` is `P`'s entity, or `W`'s kind has higher priority than `P`'s
    /// (vertex > edge > face > interior), `W` is returned. Otherwise, if `P`'s entity (same
    /// object, kind and element, not an interior hit) is still within distance
    /// `k * pick_distance` of the cursor and still passes the filter and mask, `P`'s entity
    /// is returned, recomputed at the new position (nearest point, distance). Otherwise `W`
    /// is returned (possibly none).
    ///
    /// "Last hit" is cleared by `pickcube_cursor_reset()`, `pickcube_cursor_set_desc()` and
    /// a pick of a different scene. `pickcube_cursor_pick_all()` ignores stickiness and
    /// does not change the last hit.
    pub stickiness: f64,
}

/// Counters of one cursor's work since creation or the last `pickcube_cursor_reset()`.
///
/// Layout: 0 `picks`: 0, 1 `cache_hits`: 8, 2 `exact_computations`: 16, 3 `nodes_visited`:
/// 24; size 32.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PickcubeCursorStats {
    /// Pick and snap calls on this cursor (point, ray and pick-all picks; snaps, ray snaps
    /// and candidate lists). A call rejected for a NULL or invalid pointer, handle or
    /// description is not counted.
    pub picks: u64,
    /// Picks in which the coherence cache answered at least one entity kind without a tree
    /// search (from a neutral zone: its listed primitives only, or nothing), and snaps whose
    /// search around the cursor the snap neutral zone skipped (see `pickcube_cursor_snap()`).
    pub cache_hits: u64,
    /// Exact primitive computations (closest point, overlap, ray-triangle tests).
    pub exact_computations: u64,
    /// Tree nodes whose boxes were tested.
    pub nodes_visited: u64,
}

/// A picked entity, written by the pick functions. All positions are world space.
///
/// Layout (field index: offset): 0 `kind`: 0, 1 `element`: 4, 2 `object_id`: 8,
/// 3 `user_data`: 16, 4 `mesh_id`: 24, 5 `triangle`: 32, 6 `reserved`: 36, 7 `point`: 40,
/// 8 `normal`: 64, 9 `distance`: 88, 10 `edge_parameter`: 96; size 104.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PickcubeHit {
    /// `PICKCUBE_ENTITY_NONE` (nothing picked; every other field is zero),
    /// `PICKCUBE_ENTITY_VERTEX`, `_EDGE`, `_FACE` or `_INTERIOR`.
    pub kind: u32,
    /// Vertex: position index. Edge: polyline index (in `edge_offsets` order, or the derived
    /// edges' order). Face and interior: face id.
    pub element: u32,
    /// The object.
    pub object_id: PickcubeObjectId,
    /// The object's `user_data`.
    pub user_data: u64,
    /// The mesh the object instances.
    pub mesh_id: PickcubeMeshId,
    /// Face and interior: the input triangle (index / 3 into `triangles`) holding `point`;
    /// otherwise `PICKCUBE_NO_INDEX`.
    pub triangle: u32,
    /// Always 0.
    pub reserved: u32,
    /// The nearest point of the entity to the cursor. For an interior hit, the nearest
    /// surface point.
    pub point: PickcubeVec3d,
    /// Face and interior: the unit normal at `point`, oriented by the triangle's winding.
    /// Vertex and edge: zero.
    pub normal: PickcubeVec3d,
    /// Euclidean distance from the cursor to `point`. For a ray pick that met no surface, the
    /// distance from the ray; for `pickcube_cursor_raycast()`, the distance along the ray.
    pub distance: f64,
    /// Edge: `k + t` for the point at `t` in [0, 1] along segment `k` of the polyline.
    /// Otherwise -1.
    pub edge_parameter: f64,
}

/// Describes a snap for `pickcube_cursor_snap()`, `pickcube_cursor_snap_ray()` and
/// `pickcube_cursor_snap_candidates()`: which modes, which wins, the tolerance, the camera,
/// the reference point and the working plane. Initialise with `pickcube_snap_desc_default()`
/// and set the fields you need. Read during the call only.
///
/// Ranking (first rule that differs decides; `PickcubeSnap::rule` says which):
/// 1. a precise snap beats a "near" one (`_NEAR_EDGE`, `_NEAR_FACE`) whatever the order;
/// 2. the `priority` order (among `PICKCUBE_SNAP_INTERSECTION` snaps, real ones, `index` 0 and
///    2, before apparent ones, `index` 1 and 3);
/// 3. the distance from the cursor (from the ray for `pickcube_cursor_snap_ray()`; with
///    hysteresis, the previous winner's distance counts `hysteresis * tolerance` less, and it
///    stays eligible up to `(1 + hysteresis) * tolerance`);
/// 4. ids, index and coordinates, so the order is total.
///
/// Layout (field index: offset): 0 `struct_size`: 0, 1 `modes`: 4, 2 `priority`: 8,
/// 3 `tolerance`: 64, 4 `tolerance_unit`: 72, 5 `has_camera`: 76, 6 `view_projection`: 80,
/// 7 `viewport`: 208, 8 `has_reference`: 224, 9 `has_working_plane`: 228, 10 `reference`: 232,
/// 11 `plane_origin`: 256, 12 `plane_normal`: 280, 13 `plane_u_axis`: 304,
/// 14 `grid_spacing`: 328, 15 `polar_step_degrees`: 344, 16 `hysteresis`: 352,
/// 17 `apparent_intersections`: 360, 18 `object_mask`: 364, 19 `constrain`: 368,
/// 20 `reserved`: 372; size 376 (published sizes: 368, without `constrain` and `reserved`,
/// and 376).
///
/// The `struct_size` also tells which `PickcubeSnap` the caller has: with 368 the library
/// writes only the first 400 bytes of `*out` (the `PickcubeSnap` of that header), with 376
/// all of it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickcubeSnapDesc {
    /// `sizeof(PickcubeSnapDesc)` of the header the caller was compiled with (set by
    /// `pickcube_snap_desc_default()`). The struct only ever grows at the end.
    pub struct_size: u32,
    /// `PICKCUBE_SNAP_*` flags: the enabled modes. Default `PICKCUBE_SNAP_ALL`. Unknown bits
    /// are rejected.
    pub modes: u32,
    /// Priority order, first wins: single `PICKCUBE_SNAP_*` flags, each at most once; 0
    /// entries are skipped. Modes not listed follow the listed ones in the default order.
    /// All zeros (the default) is the CAD default order: endpoint, special, center, midpoint,
    /// angle, intersection, perpendicular, extension, parallel, ortho, polar, near edge,
    /// near face, grid. An entry that is not a single mode flag, or a mode listed twice, is
    /// rejected.
    pub priority: [u32; PICKCUBE_SNAP_MODE_COUNT],
    /// Snap radius around the cursor, in `tolerance_unit`: finite and `>= 0`. Every
    /// candidate lies within it (world distance from the cursor to the snapped point; for
    /// rays, from the ray at the candidate's depth). Default 0.01.
    pub tolerance: f64,
    /// `PICKCUBE_TOLERANCE_WORLD` (default) or `PICKCUBE_TOLERANCE_PIXELS` (needs
    /// `has_camera` = 1).
    pub tolerance_unit: u32,
    /// 1: `view_projection` and `viewport` are given (needed for pixel tolerances; also
    /// gives apparent intersections in the camera view); 0 (default): ignored.
    pub has_camera: u32,
    /// World to clip space (projection * view) as 16 doubles in **column-major** order
    /// (`m[4 * column + row]`, as `PickcubeTransform`), OpenGL or D3D depth convention:
    /// finite and invertible. A cursor behind the camera (clip w <= 0) fails the snap.
    pub view_projection: [f64; 16],
    /// Viewport width and height in pixels: finite and `> 0`.
    pub viewport: [f64; 2],
    /// 1: `reference` is given (the last point of the command, FreeCAD's "last point");
    /// 0 (default): perpendicular, parallel, ortho and polar produce nothing.
    pub has_reference: u32,
    /// 1: the working plane (`plane_origin`, `plane_normal`, `plane_u_axis`, `grid_spacing`)
    /// is given; 0 (default): no grid snaps and no apparent intersections in a plane, angle
    /// and polar directions are measured in the world xy plane from +x.
    pub has_working_plane: u32,
    /// The reference point, world space; finite, |coordinates| <= 1e15.
    pub reference: PickcubeVec3d,
    /// A point of the working plane, also a grid node.
    pub plane_origin: PickcubeVec3d,
    /// Working plane normal: finite, non-zero, any length.
    pub plane_normal: PickcubeVec3d,
    /// In-plane u direction (any length; its component along the normal is removed): finite,
    /// not parallel to the normal. The 0 degree direction of angle and polar snaps.
    pub plane_u_axis: PickcubeVec3d,
    /// Grid spacing along u and v in world units: finite and `>= 0`; 0 disables the grid.
    pub grid_spacing: [f64; 2],
    /// Angle step of polar lines in degrees, in (0, 180]. Default 45.
    pub polar_step_degrees: f64,
    /// Hysteresis as a fraction of the tolerance, in [0, 1]; 0 (default) disables it. See
    /// the ranking above.
    pub hysteresis: f64,
    /// 1 (default): report apparent intersections in the working plane (with
    /// `has_working_plane` = 1) and in the camera view (with `has_camera` = 1; the screen
    /// tolerance is the pixel tolerance, or the world tolerance converted to pixels at the
    /// cursor); 0: only 3D ones.
    pub apparent_intersections: u32,
    /// Objects are considered when `object_mask & object's mask != 0`. Default `0xFFFFFFFF`.
    pub object_mask: u32,
    /// 1: `PICKCUBE_SNAP_ORTHO` and `_POLAR` act as constraints on the winner (FreeCAD's
    /// `constrain`): with `has_reference` = 1 and either mode on, the winning snap's point,
    /// whatever its mode, is projected onto the enabled ortho or polar line through the
    /// reference point nearest to it (ties: ortho, then the lower index), and
    /// `PickcubeSnap::constraint` names that line; the projection need not lie within the
    /// tolerance. A winner that is itself an ortho or polar candidate is left as it is. The
    /// candidates (`pickcube_cursor_snap_candidates()`) are ranked and listed unconstrained.
    /// 0 (default): ortho and polar are only candidates of their own.
    pub constrain: u32,
    /// Must be 0.
    pub reserved: u32,
}

/// The result of `pickcube_cursor_snap()` and `pickcube_cursor_snap_ray()`. All positions
/// are world space. No snap: `mode == PICKCUBE_SNAP_NONE` and every other field zero.
///
/// Layout (field index: offset): 0 `mode`: 0, 1 `index`: 4, 2 `point`: 8, 3 `distance`: 32,
/// 4 `rule`: 40, 5 `hit_count`: 44, 6 `hits`: 48, 7 `guide_kind`: 256,
/// 8 `candidate_count`: 260, 9 `guide_from`: 264, 10 `guide_to`: 288, 11 `guide_centre`: 312,
/// 12 `guide_normal`: 336, 13 `guide_radius`: 360, 14 `cursor`: 368, 15 `tolerance`: 392,
/// 16 `constraint`: 400, 17 `constraint_index`: 404, 18 `unconstrained_point`: 408,
/// 19 `constraint_from`: 432, 20 `constraint_to`: 456; size 480 (published sizes: 400,
/// without the `constraint*` fields, and 480). How much is written follows the
/// `struct_size` of the `PickcubeSnapDesc` passed with it (see there).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PickcubeSnap {
    /// The winning mode: one `PICKCUBE_SNAP_*` flag, or `PICKCUBE_SNAP_NONE`.
    pub mode: u32,
    /// Mode-specific index (see each `PICKCUBE_SNAP_*` flag); otherwise `PICKCUBE_NO_INDEX`.
    pub index: u32,
    /// The snapped point.
    pub point: PickcubeVec3d,
    /// Distance from the cursor to `point`, world units; for `pickcube_cursor_snap_ray()`
    /// the distance from the ray's sight segment.
    pub distance: f64,
    /// `PICKCUBE_SNAP_RULE_*`: the rule that put the winner ahead of the runner-up.
    pub rule: u32,
    /// Number of valid entries in `hits` (0, 1 or 2).
    pub hit_count: u32,
    /// The entities involved, first `hit_count` valid (the rest zero). Each hit's `point` is
    /// the entity's point nearest to the snapped point; `distance` is from the cursor to it.
    pub hits: [PickcubeHit; 2],
    /// `PICKCUBE_SNAP_GUIDE_NONE`, `_LINE` or `_CIRCLE`: what a UI draws with the marker.
    pub guide_kind: u32,
    /// How many candidates there were (as `pickcube_cursor_snap_candidates()` would list).
    pub candidate_count: u32,
    /// Line guide: start. Otherwise zero.
    pub guide_from: PickcubeVec3d,
    /// Line guide: end. Otherwise zero.
    pub guide_to: PickcubeVec3d,
    /// Circle guide: centre. Otherwise zero.
    pub guide_centre: PickcubeVec3d,
    /// Circle guide: unit normal. Otherwise zero.
    pub guide_normal: PickcubeVec3d,
    /// Circle guide: radius. Otherwise zero.
    pub guide_radius: f64,
    /// The cursor position the snap was computed for (for a ray: where the ray placed it, see
    /// `pickcube_cursor_snap_ray()`).
    pub cursor: PickcubeVec3d,
    /// The tolerance used, in world units (a pixel tolerance converted at the cursor).
    pub tolerance: f64,
    /// `PICKCUBE_SNAP_ORTHO` or `PICKCUBE_SNAP_POLAR` when `PickcubeSnapDesc::constrain`
    /// projected `point` onto that constraint line through the reference point (`mode`,
    /// `hits`, `index` and the guide stay the winner's); `PICKCUBE_SNAP_NONE` (0) otherwise.
    pub constraint: u32,
    /// The constraint line, numbered as the `index` of that mode's snaps: ortho 0, 1, 2
    /// (working-plane u, v, normal, or world x, y, z), polar `k` (`k * polar_step_degrees`).
    /// 0 without a constraint.
    pub constraint_index: u32,
    /// The winner's own point before the projection; zero without a constraint.
    pub unconstrained_point: PickcubeVec3d,
    /// The constraint guide line (dotted in a UI): from the reference point...
    pub constraint_from: PickcubeVec3d,
    /// ... to the constrained `point`. Both zero without a constraint.
    pub constraint_to: PickcubeVec3d,
}

/// One candidate, written by `pickcube_cursor_snap_candidates()`. Fields as in
/// `PickcubeSnap`; `rule` is, for the winner, the rule that put it ahead of the runner-up,
/// and for every other candidate, the rule by which the winner beat it.
///
/// Layout (field index: offset): 0 `mode`: 0, 1 `index`: 4, 2 `point`: 8, 3 `distance`: 32,
/// 4 `rule`: 40, 5 `hit_count`: 44, 6 `hits`: 48, 7 `guide_kind`: 256, 8 `winner`: 260,
/// 9 `sticky`: 264, 10 `reserved`: 268, 11 `guide_from`: 272, 12 `guide_to`: 296,
/// 13 `guide_centre`: 320, 14 `guide_normal`: 344, 15 `guide_radius`: 368; size 376.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PickcubeSnapCandidate {
    /// The mode that produced it: one `PICKCUBE_SNAP_*` flag.
    pub mode: u32,
    /// Mode-specific index; otherwise `PICKCUBE_NO_INDEX`.
    pub index: u32,
    /// The snapped point.
    pub point: PickcubeVec3d,
    /// Distance from the cursor to `point`, world units.
    pub distance: f64,
    /// `PICKCUBE_SNAP_RULE_*` (see above).
    pub rule: u32,
    /// Number of valid entries in `hits` (0, 1 or 2).
    pub hit_count: u32,
    /// The entities involved, first `hit_count` valid (the rest zero).
    pub hits: [PickcubeHit; 2],
    /// `PICKCUBE_SNAP_GUIDE_*`.
    pub guide_kind: u32,
    /// 1 for the winner (always the first candidate), else 0.
    pub winner: u32,
    /// 1 when this candidate is the previous snap's winner (hysteresis applies to it).
    pub sticky: u32,
    /// Always 0.
    pub reserved: u32,
    /// Line guide: start. Otherwise zero.
    pub guide_from: PickcubeVec3d,
    /// Line guide: end. Otherwise zero.
    pub guide_to: PickcubeVec3d,
    /// Circle guide: centre. Otherwise zero.
    pub guide_centre: PickcubeVec3d,
    /// Circle guide: unit normal. Otherwise zero.
    pub guide_normal: PickcubeVec3d,
    /// Circle guide: radius. Otherwise zero.
    pub guide_radius: f64,
}

/// Exact circle data for one edge of a mesh (from a B-rep), for
/// `pickcube_cursor_set_edge_circles()`: that edge is a circle or arc with this centre,
/// normal and radius, and skips the circle fit.
///
/// Layout (field index: offset): 0 `edge`: 0, 1 `reserved`: 4, 2 `centre`: 8, 3 `normal`:
/// 32, 4 `radius`: 56; size 64.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PickcubeEdgeCircle {
    /// Edge (polyline) index in the mesh, as in `PickcubeHit::element` of its edge hits. An
    /// index the mesh does not have is never met (no error).
    pub edge: u32,
    /// Must be 0.
    pub reserved: u32,
    /// Centre, in the mesh's input coordinates (as passed to `pickcube_scene_add_mesh()`):
    /// finite.
    pub centre: PickcubeVec3d,
    /// Normal of the circle's plane: finite and non-zero, any length.
    pub normal: PickcubeVec3d,
    /// Radius: finite and `> 0`.
    pub radius: f64,
}

/// Size and field offsets of each public struct: the source of `pickcube_struct_size()` and
/// `pickcube_struct_field_offset()`, and of the compile-time checks below.
pub(crate) fn layout_of(struct_id: u32) -> Option<(usize, &'static [usize])> {
    use std::mem::{offset_of, size_of};
    macro_rules! layout {
        ($t:ty; $($f:ident),*) => {{
            const OFFSETS: &[usize] = &[$(offset_of!($t, $f)),*];
            Some((size_of::<$t>(), OFFSETS))
        }};
    }
    match struct_id {
        PICKCUBE_STRUCT_VEC3D => layout!(PickcubeVec3d; x, y, z),
        PICKCUBE_STRUCT_QUATD => layout!(PickcubeQuatd; x, y, z, w),
        PICKCUBE_STRUCT_TRANSFORM => layout!(PickcubeTransform; m),
        PICKCUBE_STRUCT_RAY => layout!(PickcubeRay; origin, direction, max_distance),
        PICKCUBE_STRUCT_MESH_DESC => layout!(PickcubeMeshDesc;
            struct_size, closed_mode, positions_f32, positions_f64, position_count,
            position_stride_bytes, triangles, triangle_index_count, face_ids, edge_offsets,
            edge_count, edge_indices, edge_index_count, vertices, vertex_count,
            feature_angle_degrees, coplanar_angle_degrees),
        PICKCUBE_STRUCT_CURSOR_DESC => layout!(PickcubeCursorDesc;
            struct_size, shape, pick_distance, orientation, filter, priority, object_mask,
            reserved, coherence, reserved2, stickiness),
        PICKCUBE_STRUCT_CURSOR_STATS => layout!(PickcubeCursorStats;
            picks, cache_hits, exact_computations, nodes_visited),
        PICKCUBE_STRUCT_HIT => layout!(PickcubeHit;
            kind, element, object_id, user_data, mesh_id, triangle, reserved, point, normal,
            distance, edge_parameter),
        PICKCUBE_STRUCT_SNAP_DESC => layout!(PickcubeSnapDesc;
            struct_size, modes, priority, tolerance, tolerance_unit, has_camera,
            view_projection, viewport, has_reference, has_working_plane, reference,
            plane_origin, plane_normal, plane_u_axis, grid_spacing, polar_step_degrees,
            hysteresis, apparent_intersections, object_mask, constrain, reserved),
        PICKCUBE_STRUCT_SNAP => layout!(PickcubeSnap;
            mode, index, point, distance, rule, hit_count, hits, guide_kind, candidate_count,
            guide_from, guide_to, guide_centre, guide_normal, guide_radius, cursor, tolerance,
            constraint, constraint_index, unconstrained_point, constraint_from, constraint_to),
        PICKCUBE_STRUCT_SNAP_CANDIDATE => layout!(PickcubeSnapCandidate;
            mode, index, point, distance, rule, hit_count, hits, guide_kind, winner, sticky,
            reserved, guide_from, guide_to, guide_centre, guide_normal, guide_radius),
        PICKCUBE_STRUCT_EDGE_CIRCLE => layout!(PickcubeEdgeCircle;
            edge, reserved, centre, normal, radius),
        _ => None,
    }
}

// The layout is part of the ABI: these fail the build when a struct changes by accident.
// (The C tests assert the same numbers with `_Static_assert`.)
const _: () = {
    use std::mem::{align_of, offset_of, size_of};
    assert!(size_of::<PickcubeVec3d>() == 24);
    assert!(size_of::<PickcubeQuatd>() == 32);
    assert!(size_of::<PickcubeTransform>() == 128);
    assert!(size_of::<PickcubeRay>() == 56);
    assert!(offset_of!(PickcubeRay, max_distance) == 48);
    assert!(size_of::<PickcubeCursorDesc>() == 80);
    assert!(offset_of!(PickcubeCursorDesc, coherence) == 64);
    assert!(offset_of!(PickcubeCursorDesc, stickiness) == 72);
    assert!(offset_of!(PickcubeCursorDesc, orientation) == 16);
    assert!(offset_of!(PickcubeCursorDesc, filter) == 48);
    assert!(offset_of!(PickcubeCursorDesc, reserved) == 60);
    assert!(size_of::<PickcubeCursorStats>() == 32);
    assert!(size_of::<PickcubeHit>() == 104);
    assert!(offset_of!(PickcubeHit, object_id) == 8);
    assert!(offset_of!(PickcubeHit, triangle) == 32);
    assert!(offset_of!(PickcubeHit, point) == 40);
    assert!(offset_of!(PickcubeHit, normal) == 64);
    assert!(offset_of!(PickcubeHit, distance) == 88);
    assert!(offset_of!(PickcubeHit, edge_parameter) == 96);
    assert!(align_of::<PickcubeHit>() == 8);
    assert!(offset_of!(PickcubeMeshDesc, positions_f32) == 8);
    assert!(size_of::<PickcubeSnapDesc>() == 376);
    assert!(offset_of!(PickcubeSnapDesc, constrain) == 368);
    assert!(offset_of!(PickcubeSnapDesc, priority) == 8);
    assert!(offset_of!(PickcubeSnapDesc, tolerance) == 64);
    assert!(offset_of!(PickcubeSnapDesc, view_projection) == 80);
    assert!(offset_of!(PickcubeSnapDesc, viewport) == 208);
    assert!(offset_of!(PickcubeSnapDesc, reference) == 232);
    assert!(offset_of!(PickcubeSnapDesc, grid_spacing) == 328);
    assert!(offset_of!(PickcubeSnapDesc, apparent_intersections) == 360);
    assert!(offset_of!(PickcubeSnapDesc, object_mask) == 364);
    assert!(size_of::<PickcubeSnap>() == 480);
    assert!(offset_of!(PickcubeSnap, constraint) == 400);
    assert!(offset_of!(PickcubeSnap, unconstrained_point) == 408);
    assert!(offset_of!(PickcubeSnap, constraint_to) == 456);
    assert!(offset_of!(PickcubeSnap, point) == 8);
    assert!(offset_of!(PickcubeSnap, hits) == 48);
    assert!(offset_of!(PickcubeSnap, guide_kind) == 256);
    assert!(offset_of!(PickcubeSnap, guide_radius) == 360);
    assert!(offset_of!(PickcubeSnap, cursor) == 368);
    assert!(offset_of!(PickcubeSnap, tolerance) == 392);
    assert!(size_of::<PickcubeSnapCandidate>() == 376);
    assert!(offset_of!(PickcubeSnapCandidate, winner) == 260);
    assert!(offset_of!(PickcubeSnapCandidate, guide_from) == 272);
    assert!(offset_of!(PickcubeSnapCandidate, guide_radius) == 368);
    assert!(size_of::<PickcubeEdgeCircle>() == 64);
    assert!(offset_of!(PickcubeEdgeCircle, centre) == 8);
    assert!(offset_of!(PickcubeEdgeCircle, radius) == 56);
    // The C flags are the Rust snap mode bits.
    assert!(PICKCUBE_SNAP_MODE_COUNT == crate::snap::SNAP_MODE_COUNT);
    assert!(PICKCUBE_SNAP_ENDPOINT == crate::snap::SnapMode::Endpoint as u32);
    assert!(PICKCUBE_SNAP_MIDPOINT == crate::snap::SnapMode::Midpoint as u32);
    assert!(PICKCUBE_SNAP_CENTER == crate::snap::SnapMode::Center as u32);
    assert!(PICKCUBE_SNAP_ANGLE == crate::snap::SnapMode::Angle as u32);
    assert!(PICKCUBE_SNAP_INTERSECTION == crate::snap::SnapMode::Intersection as u32);
    assert!(PICKCUBE_SNAP_PERPENDICULAR == crate::snap::SnapMode::Perpendicular as u32);
    assert!(PICKCUBE_SNAP_EXTENSION == crate::snap::SnapMode::Extension as u32);
    assert!(PICKCUBE_SNAP_PARALLEL == crate::snap::SnapMode::Parallel as u32);
    assert!(PICKCUBE_SNAP_NEAR_EDGE == crate::snap::SnapMode::NearEdge as u32);
    assert!(PICKCUBE_SNAP_NEAR_FACE == crate::snap::SnapMode::NearFace as u32);
    assert!(PICKCUBE_SNAP_GRID == crate::snap::SnapMode::Grid as u32);
    assert!(PICKCUBE_SNAP_SPECIAL == crate::snap::SnapMode::Special as u32);
    assert!(PICKCUBE_SNAP_ORTHO == crate::snap::SnapMode::Ortho as u32);
    assert!(PICKCUBE_SNAP_POLAR == crate::snap::SnapMode::Polar as u32);
    assert!(PICKCUBE_SNAP_ALL == (1 << crate::snap::SNAP_MODE_COUNT) - 1);
    assert!(PICKCUBE_TOLERANCE_WORLD == crate::snap::ToleranceUnit::World as u32);
    assert!(PICKCUBE_TOLERANCE_PIXELS == crate::snap::ToleranceUnit::Pixels as u32);
    assert!(PICKCUBE_SNAP_RULE_ONLY_CANDIDATE == crate::snap::SnapRule::OnlyCandidate as u32);
    assert!(PICKCUBE_SNAP_RULE_PRECISE_OVER_NEAR == crate::snap::SnapRule::PreciseOverNear as u32);
    assert!(PICKCUBE_SNAP_RULE_PRIORITY == crate::snap::SnapRule::Priority as u32);
    assert!(PICKCUBE_SNAP_RULE_DISTANCE == crate::snap::SnapRule::Distance as u32);
    assert!(PICKCUBE_SNAP_RULE_HYSTERESIS == crate::snap::SnapRule::Hysteresis as u32);
    assert!(PICKCUBE_SNAP_RULE_TIE_BREAK == crate::snap::SnapRule::TieBreak as u32);
};

#[cfg(target_pointer_width = "64")]
const _: () = {
    use std::mem::{offset_of, size_of};
    assert!(size_of::<PickcubeMeshDesc>() == 128);
    assert!(offset_of!(PickcubeMeshDesc, position_count) == 24);
    assert!(offset_of!(PickcubeMeshDesc, triangles) == 40);
    assert!(offset_of!(PickcubeMeshDesc, vertex_count) == 104);
    assert!(offset_of!(PickcubeMeshDesc, feature_angle_degrees) == 112);
    assert!(offset_of!(PickcubeMeshDesc, coplanar_angle_degrees) == 120);
};
