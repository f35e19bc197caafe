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
/// Layout (field index: offset): 0 `struct_size`: 0, 1 `shape`: 4, 2 `pick_distance`: 8,
/// 3 `orientation`: 16, 4 `filter`: 48, 5 `priority`: 52, 6 `object_mask`: 56,
/// 7 `reserved`: 60; size 64.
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
}

/// Counters of one cursor's work since creation or the last `pickcube_cursor_reset()`.
///
/// Layout: 0 `picks`: 0, 1 `cache_hits`: 8, 2 `exact_computations`: 16, 3 `nodes_visited`:
/// 24; size 32.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PickcubeCursorStats {
    /// Pick calls that succeeded (point, ray and pick-all).
    pub picks: u64,
    /// Picks answered from the coherence cache without exact recomputation.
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
    /// distance from the ray.
    pub distance: f64,
    /// Edge: `k + t` for the point at `t` in [0, 1] along segment `k` of the polyline.
    /// Otherwise -1.
    pub edge_parameter: f64,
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
            reserved),
        PICKCUBE_STRUCT_CURSOR_STATS => layout!(PickcubeCursorStats;
            picks, cache_hits, exact_computations, nodes_visited),
        PICKCUBE_STRUCT_HIT => layout!(PickcubeHit;
            kind, element, object_id, user_data, mesh_id, triangle, reserved, point, normal,
            distance, edge_parameter),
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
    assert!(size_of::<PickcubeCursorDesc>() == 64);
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
