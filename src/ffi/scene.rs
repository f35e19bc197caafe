//! Scenes, meshes, objects and transforms.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::DAffine3;

use super::boundary::{Out, check_magic, guard, guard_value, input_ref, input_slice, read_sized};
use super::types::*;
use crate::error::{Error, ErrorKind, Result};
use crate::mesh::{Closedness, Mesh, MeshDesc, Polylines, Positions};
use crate::scene::{MeshId, ObjectId, SharedScene, validate_transform};

/// Marks a live `PickcubeScene` (best-effort detection of wrong or released pointers).
const SCENE_MAGIC: u64 = 0x5049_434B_5343_4E45; // "PICKSCNE"

/// A scene: meshes and objects, edited by any thread (edits are serialized inside), picked
/// by any number of threads at once (picks read the last committed snapshot).
///
/// Opaque: created by `pickcube_scene_create()`, freed by `pickcube_scene_release()`.
/// (`repr(C)` only so that the magic number is the first field; the header declares the
/// type opaque, see `cbindgen.toml`.)
#[repr(C)]
pub struct PickcubeScene {
    magic: u64,
    /// Unique among all scenes of the process (never reused), so a cursor can tell that it
    /// is now picking a different scene.
    pub(crate) serial: u64,
    pub(crate) shared: SharedScene,
}

static NEXT_SCENE_SERIAL: AtomicU64 = AtomicU64::new(1);

/// Checks a scene pointer and borrows the scene.
///
/// # Safety
/// A non-null, aligned `ptr` must point to memory that is readable for `'a` (a live scene,
/// or at least a readable allocation so the magic check can reject it).
pub(crate) unsafe fn scene_ref<'a>(
    ptr: *const PickcubeScene,
    name: &str,
) -> Result<&'a PickcubeScene> {
    // SAFETY: the caller of `scene_ref` guarantees a non-null aligned `ptr` is a handle
    // (at least 8 readable bytes).
    unsafe { check_magic(ptr.cast::<u64>(), SCENE_MAGIC, name, "PickcubeScene") }?;
    // SAFETY: non-null, aligned and carrying the scene magic (checked above), so by the
    // caller's contract it is a live scene.
    Ok(unsafe { &*ptr })
}

/// Creates an empty scene and writes it to `*out`.
///
/// Allocates. The scene is owned by the caller until `pickcube_scene_release()`.
///
/// Returns `PICKCUBE_OK`, or `PICKCUBE_ERROR_NULL_ARGUMENT` (`out` is NULL),
/// `PICKCUBE_ERROR_INVALID_ARGUMENT` (`out` misaligned). On failure `*out` is not written.
///
/// # Safety
/// `out` must be NULL or valid for writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_create(out: *mut *mut PickcubeScene) -> PickcubeStatus {
    guard("pickcube_scene_create", || {
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let scene = Box::new(PickcubeScene {
            magic: SCENE_MAGIC,
            serial: NEXT_SCENE_SERIAL.fetch_add(1, Ordering::Relaxed),
            shared: SharedScene::new(),
        });
        out.write(Box::into_raw(scene));
        Ok(())
    })
}

/// Frees a scene, its meshes and objects. NULL is a no-op.
///
/// Hits already returned stay valid (they are plain values); the scene's ids become
/// meaningless. No other call may use the scene during or after this call (from any
/// thread): releasing a scene that another thread is picking or editing is undefined
/// behaviour. A pointer that is not a live scene is ignored when detected (best effort).
///
/// # Safety
/// `scene` must be NULL or a pointer returned by `pickcube_scene_create()` that was not
/// released yet and is not in use by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_release(scene: *mut PickcubeScene) {
    guard_value("pickcube_scene_release", (), || {
        if scene.is_null() {
            return;
        }
        // SAFETY: non-null; the caller's contract makes it a live scene or readable memory.
        if unsafe { scene_ref(scene, "scene") }.is_err() {
            return;
        }
        // SAFETY: `scene` came from `Box::into_raw` in `pickcube_scene_create` (magic
        // checked) and the caller gives up ownership; it is dropped exactly once here.
        let mut boxed = unsafe { Box::from_raw(scene) };
        // SAFETY: `boxed.magic` is a valid, aligned field of a live allocation; the volatile
        // write keeps the store although the memory is freed right after, so a later use of
        // the dangling pointer is more likely to be detected.
        unsafe { std::ptr::write_volatile(&mut boxed.magic, 0) };
        drop(boxed);
    })
}

/// Publishes the scene's current state (every edit since the last commit) as the snapshot
/// that picks read. Picks running on other threads keep the snapshot they started with.
///
/// Allocates (the new snapshot); cost grows with the number of objects, not triangles.
/// Thread-safe: serialized with edits.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT`, `PICKCUBE_ERROR_INVALID_HANDLE`
/// (not a live scene) or `PICKCUBE_ERROR_INTERNAL` (an earlier edit panicked).
///
/// # Safety
/// `scene` must be NULL or a live scene.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_commit(scene: *mut PickcubeScene) -> PickcubeStatus {
    guard("pickcube_scene_commit", || {
        // SAFETY: `scene` is NULL or a live scene (this function's safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        scene.shared.commit().map(|_| ())
    })
}

/// A mesh description with every field at its default: `struct_size` set, no arrays,
/// feature angle 30 degrees, coplanar angle 0.05 degrees, closed mode AUTO. Does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_mesh_desc_default() -> PickcubeMeshDesc {
    // The fallback (never used: nothing here can panic) has struct_size 0, which every
    // function rejects.
    let zero = PickcubeMeshDesc {
        struct_size: 0,
        ..mesh_desc_default()
    };
    guard_value("pickcube_mesh_desc_default", zero, mesh_desc_default)
}

fn mesh_desc_default() -> PickcubeMeshDesc {
    PickcubeMeshDesc {
        struct_size: std::mem::size_of::<PickcubeMeshDesc>() as u32,
        closed_mode: PICKCUBE_CLOSED_MODE_AUTO,
        positions_f32: std::ptr::null(),
        positions_f64: std::ptr::null(),
        position_count: 0,
        position_stride_bytes: 0,
        triangles: std::ptr::null(),
        triangle_index_count: 0,
        face_ids: std::ptr::null(),
        edge_offsets: std::ptr::null(),
        edge_count: 0,
        edge_indices: std::ptr::null(),
        edge_index_count: 0,
        vertices: std::ptr::null(),
        vertex_count: 0,
        feature_angle_degrees: MeshDesc::DEFAULT_FEATURE_ANGLE_DEGREES,
        coplanar_angle_degrees: MeshDesc::DEFAULT_COPLANAR_ANGLE_DEGREES,
    }
}

/// Every `sizeof(PickcubeMeshDesc)` ever published, ascending.
const MESH_DESC_SIZES: &[usize] = &[std::mem::size_of::<PickcubeMeshDesc>()];

/// Element stride of a position array given in bytes (0 = packed).
fn element_stride(stride_bytes: usize, element: usize, type_name: &str) -> Result<usize> {
    if stride_bytes == 0 {
        return Ok(3);
    }
    if stride_bytes % element != 0 {
        return Err(Error::invalid(format!(
            "desc->position_stride_bytes = {stride_bytes} is not a multiple of sizeof({type_name}) = {element}"
        )));
    }
    if stride_bytes < 3 * element {
        return Err(Error::invalid(format!(
            "desc->position_stride_bytes = {stride_bytes} is smaller than one position (3 x {type_name} = {} bytes)",
            3 * element
        )));
    }
    Ok(stride_bytes / element)
}

/// Elements spanned by `count` positions at `stride` elements.
fn position_span(count: usize, stride: usize) -> Result<usize> {
    (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(3))
        .ok_or_else(|| {
            Error::new(
                ErrorKind::OutOfMemory,
                format!(
                    "desc->position_count = {count} at a stride of {stride} elements overflows the address space"
                ),
            )
        })
}

/// Borrowed views of the caller's arrays, checked for null, alignment and size overflow.
///
/// # Safety
/// Every non-null pointer in `desc` must point to as many readable elements as its count
/// says, valid and unchanged for `'a`.
unsafe fn mesh_desc_view<'a>(desc: &PickcubeMeshDesc) -> Result<MeshDesc<'a>> {
    let closed = match desc.closed_mode {
        PICKCUBE_CLOSED_MODE_AUTO => Closedness::Auto,
        PICKCUBE_CLOSED_MODE_CLOSED => Closedness::Closed,
        PICKCUBE_CLOSED_MODE_OPEN => Closedness::Open,
        other => {
            return Err(Error::invalid(format!(
                "desc->closed_mode = {other} is not a PICKCUBE_CLOSED_MODE_* value (0, 1, 2)"
            )));
        }
    };
    let count = desc.position_count;
    let positions = match (desc.positions_f32.is_null(), desc.positions_f64.is_null()) {
        (false, false) => {
            return Err(Error::invalid(
                "desc->positions_f32 and desc->positions_f64 are both set; set one of them",
            ));
        }
        _ if count == 0 => Positions::F32 {
            data: &[],
            stride: 3,
            count: 0,
        },
        (true, true) => {
            return Err(Error::new(
                ErrorKind::NullArgument,
                format!(
                    "desc->positions_f32 and desc->positions_f64 are both NULL but desc->position_count = {count}"
                ),
            ));
        }
        (false, true) => {
            let stride = element_stride(desc.position_stride_bytes, 4, "float")?;
            let span = position_span(count, stride)?;
            // SAFETY: the caller of `mesh_desc_view` guarantees each non-NULL array
            // holds its count (here: `count` positions at `stride`).
            let data = unsafe {
                input_slice(
                    desc.positions_f32,
                    span,
                    "desc->positions_f32",
                    "position span",
                )
            }?;
            Positions::F32 {
                data,
                stride,
                count,
            }
        }
        (true, false) => {
            let stride = element_stride(desc.position_stride_bytes, 8, "double")?;
            let span = position_span(count, stride)?;
            // SAFETY: the caller of `mesh_desc_view` guarantees each non-NULL array holds its count.
            let data = unsafe {
                input_slice(
                    desc.positions_f64,
                    span,
                    "desc->positions_f64",
                    "position span",
                )
            }?;
            Positions::F64 {
                data,
                stride,
                count,
            }
        }
    };
    // SAFETY: non-NULL arrays hold as many elements as their counts say (safety contract).
    let triangles = unsafe {
        input_slice(
            desc.triangles,
            desc.triangle_index_count,
            "desc->triangles",
            "desc->triangle_index_count",
        )
    }?;
    let mut view = MeshDesc::new(positions, triangles).with_closed(closed);
    view.feature_angle_degrees = desc.feature_angle_degrees;
    view.coplanar_angle_degrees = desc.coplanar_angle_degrees;
    if !desc.face_ids.is_null() {
        // SAFETY: the caller of `mesh_desc_view` guarantees each non-NULL array
        // holds its count (here: one face id per triangle).
        let face_ids = unsafe {
            input_slice(
                desc.face_ids,
                desc.triangle_index_count / 3,
                "desc->face_ids",
                "triangle count",
            )
        }?;
        view = view.with_face_ids(face_ids);
    }
    if desc.edge_offsets.is_null() {
        if desc.edge_count != 0 || desc.edge_index_count != 0 {
            return Err(Error::new(
                ErrorKind::NullArgument,
                format!(
                    "desc->edge_offsets is NULL but desc->edge_count = {} and desc->edge_index_count = {}",
                    desc.edge_count, desc.edge_index_count
                ),
            ));
        }
    } else {
        let offset_count = desc.edge_count.checked_add(1).ok_or_else(|| {
            Error::new(
                ErrorKind::OutOfMemory,
                format!("desc->edge_count = {} overflows", desc.edge_count),
            )
        })?;
        // SAFETY: the caller of `mesh_desc_view` guarantees each non-NULL array
        // holds its count (here: `edge_count + 1` offsets).
        let offsets = unsafe {
            input_slice(
                desc.edge_offsets,
                offset_count,
                "desc->edge_offsets",
                "desc->edge_count + 1",
            )
        }?;
        // SAFETY: the caller of `mesh_desc_view` guarantees each non-NULL array holds its count.
        let indices = unsafe {
            input_slice(
                desc.edge_indices,
                desc.edge_index_count,
                "desc->edge_indices",
                "desc->edge_index_count",
            )
        }?;
        view = view.with_edges(Polylines { offsets, indices });
    }
    if desc.vertices.is_null() {
        if desc.vertex_count != 0 {
            return Err(Error::new(
                ErrorKind::NullArgument,
                format!(
                    "desc->vertices is NULL but desc->vertex_count = {}",
                    desc.vertex_count
                ),
            ));
        }
    } else {
        // SAFETY: the caller of `mesh_desc_view` guarantees each non-NULL array holds its count.
        let vertices = unsafe {
            input_slice(
                desc.vertices,
                desc.vertex_count,
                "desc->vertices",
                "desc->vertex_count",
            )
        }?;
        view = view.with_vertices(vertices);
    }
    Ok(view)
}

/// Validates a mesh description, copies the geometry, derives its topology (vertices, edges,
/// faces) and trees, adds the mesh to the scene and writes its id to `*out`.
///
/// The mesh is built before the scene's edit lock is taken, so other threads' edits and all
/// picks proceed meanwhile. Allocates (about the size of the input plus its trees). The mesh
/// is pickable only through objects (`pickcube_scene_add_object()`), after a commit.
///
/// Returns `PICKCUBE_OK`, or (with the scene unchanged and `*out` not written):
/// `PICKCUBE_ERROR_NULL_ARGUMENT` (`scene`, `desc` or `out` NULL, or an array NULL with a
/// non-zero count); `PICKCUBE_ERROR_INVALID_ARGUMENT` (an index count not a multiple of 3,
/// an index out of range, a NaN, infinite or too large coordinate (limit 1e15), a bad or
/// misaligned stride or pointer, both position arrays set, malformed edge offsets, a face id
/// count mismatch, an angle out of range, an unknown closed mode, `struct_size` 0);
/// `PICKCUBE_ERROR_UNSUPPORTED` (`struct_size` from a newer header);
/// `PICKCUBE_ERROR_OUT_OF_MEMORY` (allocation failed, or count x stride overflows);
/// `PICKCUBE_ERROR_INVALID_HANDLE` (not a live scene). The message names the field, index
/// and value, e.g. `pickcube_scene_add_mesh: triangles[5] = 9 (triangle 1, corner 2) >=
/// vertex count 4`.
///
/// Empty meshes (no positions) are valid and never hit. Degenerate triangles are accepted but
/// never reported as face hits.
///
/// # Safety
/// `scene` must be NULL or a live scene; `desc` NULL or a valid description whose non-NULL
/// arrays hold at least as many elements as their counts say; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_add_mesh(
    scene: *mut PickcubeScene,
    desc: *const PickcubeMeshDesc,
    out: *mut PickcubeMeshId,
) -> PickcubeStatus {
    guard("pickcube_scene_add_mesh", || {
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: `desc` is NULL or readable for its struct_size (safety contract).
        let desc = unsafe {
            read_sized(
                desc,
                "desc",
                "PickcubeMeshDesc",
                "pickcube_mesh_desc_default()",
                MESH_DESC_SIZES,
                mesh_desc_default(),
            )
        }?;
        // SAFETY: the description's arrays hold their counts and outlive this call
        // (this function's safety contract).
        let view = unsafe { mesh_desc_view(&desc) }?;
        let mesh = Mesh::new(&view)?;
        let id = scene.shared.edit(|s| Ok(s.add_built_mesh(mesh)))?;
        out.write(id.to_raw());
        Ok(())
    })
}

/// Removes a mesh id. Objects already using the mesh keep their geometry (the mesh is freed
/// with its last object); the id can no longer be used to add objects. Does not allocate.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT`, or `PICKCUBE_ERROR_INVALID_HANDLE`
/// (0, stale, foreign, or an object id; the scene is unchanged).
///
/// # Safety
/// `scene` must be NULL or a live scene.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_remove_mesh(
    scene: *mut PickcubeScene,
    mesh: PickcubeMeshId,
) -> PickcubeStatus {
    guard("pickcube_scene_remove_mesh", || {
        // SAFETY: `scene` is NULL or a live scene (this function's safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        scene.shared.edit(|s| s.remove_mesh(MeshId::from_raw(mesh)))
    })
}

/// The identity transform. Does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_transform_identity() -> PickcubeTransform {
    let zero = PickcubeTransform { m: [0.0; 16] };
    guard_value("pickcube_transform_identity", zero, || {
        let mut m = [0.0; 16];
        for i in 0..4 {
            m[5 * i] = 1.0;
        }
        PickcubeTransform { m }
    })
}

/// Converts a row-major 4x4 matrix (`rows[4 * row + column]`, as in DirectX-style math
/// libraries written out row by row) to a `PickcubeTransform` (column-major), i.e. transposes
/// it. The result is not validated here; the functions that take it validate it.
///
/// `rows` NULL returns an all-zero matrix, which every function rejects (its bottom row is
/// not `0 0 0 1`). Does not allocate.
///
/// # Safety
/// `rows` must be NULL or point to 16 readable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_transform_from_row_major(rows: *const f64) -> PickcubeTransform {
    let zero = PickcubeTransform { m: [0.0; 16] };
    guard_value("pickcube_transform_from_row_major", zero, || {
        // SAFETY: `rows` is NULL or points to 16 readable doubles (safety contract).
        let Ok(rows) = (unsafe { input_slice(rows, 16, "rows", "16") }) else {
            return zero;
        };
        let mut m = [0.0; 16];
        for row in 0..4 {
            for column in 0..4 {
                m[4 * column + row] = rows[4 * row + column];
            }
        }
        PickcubeTransform { m }
    })
}

/// Checks a C transform and converts it.
fn affine_from(transform: &PickcubeTransform, name: &str) -> Result<DAffine3> {
    let m = &transform.m;
    for (i, v) in m.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(format!(
                "{name}->m[{i}] (column {}, row {}) = {v} is not finite",
                i / 4,
                i % 4
            )));
        }
    }
    for (i, expected) in [(3, 0.0), (7, 0.0), (11, 0.0), (15, 1.0)] {
        if (m[i] - expected).abs() > 1e-12 {
            return Err(Error::invalid(format!(
                "{name}->m[{i}] (column {}, row 3) = {} but the bottom row must be 0 0 0 1 (affine)",
                i / 4,
                m[i]
            )));
        }
    }
    let affine = DAffine3::from_cols_array(&[
        m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10], m[12], m[13], m[14],
    ]);
    validate_transform(&affine, name)?;
    Ok(affine)
}

/// Adds an object: `mesh` placed in the world by `transform` (NULL = identity), reported
/// with `user_data` in hits, visible to every cursor (mask 0xFFFFFFFF). Writes its id to
/// `*out`. The object is pickable after the next `pickcube_scene_commit()`.
///
/// Transforms must be finite, affine (bottom row 0 0 0 1), invertible (not singular) and
/// translate by at most 1e15; mirrors and non-uniform scale are fine. Allocates a little.
///
/// Returns `PICKCUBE_OK`, or (scene unchanged, `*out` not written)
/// `PICKCUBE_ERROR_NULL_ARGUMENT` (`scene` or `out`), `PICKCUBE_ERROR_INVALID_HANDLE` (bad
/// mesh id or scene), `PICKCUBE_ERROR_INVALID_ARGUMENT` (bad transform, naming the element).
///
/// # Safety
/// `scene` must be NULL or a live scene, `transform` NULL or readable, `out` NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_add_object(
    scene: *mut PickcubeScene,
    mesh: PickcubeMeshId,
    transform: *const PickcubeTransform,
    user_data: u64,
    out: *mut PickcubeObjectId,
) -> PickcubeStatus {
    guard("pickcube_scene_add_object", || {
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let affine = if transform.is_null() {
            DAffine3::IDENTITY
        } else {
            // SAFETY: `transform` is NULL or readable (safety contract).
            affine_from(unsafe { input_ref(transform, "transform") }?, "transform")?
        };
        let id = scene
            .shared
            .edit(|s| s.add_object(MeshId::from_raw(mesh), affine, user_data))?;
        out.write(id.to_raw());
        Ok(())
    })
}

/// Moves an object (replaces its transform). Only its box in the top-level tree changes; no
/// mesh data is rebuilt. Takes effect at the next commit. Does not allocate.
///
/// Returns `PICKCUBE_OK`, or (object unchanged) `PICKCUBE_ERROR_NULL_ARGUMENT` (`scene` or
/// `transform`), `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_INVALID_ARGUMENT` (bad
/// transform).
///
/// # Safety
/// `scene` must be NULL or a live scene, `transform` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_object_set_transform(
    scene: *mut PickcubeScene,
    object: PickcubeObjectId,
    transform: *const PickcubeTransform,
) -> PickcubeStatus {
    guard("pickcube_object_set_transform", || {
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `transform` is NULL or readable (safety contract).
        let affine = affine_from(unsafe { input_ref(transform, "transform") }?, "transform")?;
        scene
            .shared
            .edit(|s| s.set_transform(ObjectId::from_raw(object), affine))
    })
}

/// Sets an object's visibility/layer mask: a cursor sees the object when
/// `mask & cursor object_mask != 0`; 0 hides it from every cursor. Takes effect at the next
/// commit. Does not allocate.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` or `PICKCUBE_ERROR_INVALID_HANDLE`.
///
/// # Safety
/// `scene` must be NULL or a live scene.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_object_set_mask(
    scene: *mut PickcubeScene,
    object: PickcubeObjectId,
    mask: u32,
) -> PickcubeStatus {
    guard("pickcube_object_set_mask", || {
        // SAFETY: `scene` is NULL or a live scene (this function's safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        scene
            .shared
            .edit(|s| s.set_mask(ObjectId::from_raw(object), mask))
    })
}

/// Sets the user data reported with an object's hits. Takes effect at the next commit.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` or `PICKCUBE_ERROR_INVALID_HANDLE`.
///
/// # Safety
/// `scene` must be NULL or a live scene.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_object_set_user_data(
    scene: *mut PickcubeScene,
    object: PickcubeObjectId,
    user_data: u64,
) -> PickcubeStatus {
    guard("pickcube_object_set_user_data", || {
        // SAFETY: `scene` is NULL or a live scene (this function's safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        scene
            .shared
            .edit(|s| s.set_user_data(ObjectId::from_raw(object), user_data))
    })
}

/// Removes an object; its id becomes stale (never valid again). Takes effect for picks at
/// the next commit. Does not allocate.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` or `PICKCUBE_ERROR_INVALID_HANDLE`
/// (0, stale, foreign, or a mesh id; the scene is unchanged).
///
/// # Safety
/// `scene` must be NULL or a live scene.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_scene_remove_object(
    scene: *mut PickcubeScene,
    object: PickcubeObjectId,
) -> PickcubeStatus {
    guard("pickcube_scene_remove_object", || {
        // SAFETY: `scene` is NULL or a live scene (this function's safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        scene
            .shared
            .edit(|s| s.remove_object(ObjectId::from_raw(object)))
    })
}
