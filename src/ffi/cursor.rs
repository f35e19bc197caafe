//! Cursors and picks.

use std::sync::{Mutex, MutexGuard, TryLockError};

use glam::{DQuat, DVec3};

use super::boundary::{
    Out, OutArray, check_magic, guard, guard_value, input_ref, read_sized, set_last_error,
};
use super::scene::{PickcubeScene, scene_ref};
use super::types::*;
use crate::cursor::{Cursor, CursorOptions, CursorStats};
use crate::error::{Error, ErrorKind, Result};
use crate::query::{EntityFilter, Hit, PickRequest, Priority, Ray, RegionShape};
use crate::snap::{SnapCandidate, SnapContext};

/// Marks a live `PickcubeCursor`.
const CURSOR_MAGIC: u64 = 0x5049_434B_4355_5253; // "PICKCURS"

pub(super) struct CursorState {
    pub(super) cursor: Cursor,
    /// Reused by `pickcube_cursor_pick_all`, so repeated calls do not allocate.
    hits: Vec<Hit>,
    /// The cursor's snapping state: feature caches, special points, exact circles, hover
    /// history and the previous winner.
    pub(super) snap: SnapContext,
    /// Reused by `pickcube_cursor_snap_candidates`.
    pub(super) snap_candidates: Vec<SnapCandidate>,
    /// Serial of the scene of the last pick (0: none yet).
    scene: u64,
    /// The snapshot of the last pick, reused while the scene has not committed since.
    pub(super) snapshot: Option<std::sync::Arc<crate::scene::Snapshot>>,
    /// Statistics of the cursor's work before its cache was last dropped for a scene change.
    carried: CursorStats,
}

impl CursorState {
    fn new(cursor: Cursor) -> Self {
        Self {
            cursor,
            hits: Vec::new(),
            snap: SnapContext::new(),
            snap_candidates: Vec::new(),
            scene: 0,
            snapshot: None,
            carried: CursorStats::default(),
        }
    }

    /// Prepares a pick of `scene`: a cursor's cached state describes the scene it last
    /// picked, so moving to another scene starts from a clean cache (keeping the statistics).
    /// The snap context's hover history and previous winner are dropped too (they name the
    /// old scene's objects); its special points and exact circles are caller data and stay.
    pub(super) fn prepare(&mut self, scene: &PickcubeScene) {
        if self.scene != scene.serial {
            if self.scene != 0 {
                let s = self.cursor.stats();
                self.carried.picks += s.picks;
                self.carried.cache_hits += s.cache_hits;
                self.carried.exact_computations += s.exact_computations;
                self.carried.nodes_visited += s.nodes_visited;
                self.cursor.reset();
                self.snap.reset_state();
            }
            self.scene = scene.serial;
        }
    }

    fn stats(&self) -> CursorStats {
        let s = self.cursor.stats();
        CursorStats {
            picks: self.carried.picks + s.picks,
            cache_hits: self.carried.cache_hits + s.cache_hits,
            exact_computations: self.carried.exact_computations + s.exact_computations,
            nodes_visited: self.carried.nodes_visited + s.nodes_visited,
        }
    }

    /// Statistics, coherence cache, sticky hit, snap feature caches, hover history and
    /// previous snap winner; keeps the settings, special points and exact circles.
    fn reset(&mut self) {
        self.cursor.reset();
        self.hits.clear();
        self.snap.reset_state();
        self.snap.clear_caches();
        self.snap_candidates.clear();
        self.carried = CursorStats::default();
    }
}

/// A cursor: pick settings (shape, pick distance, filter, priority, object mask), reusable
/// query buffers and statistics.
///
/// Opaque: created by `pickcube_cursor_create()`, freed by `pickcube_cursor_release()`. Used
/// by one thread at a time; a call while another thread is inside a call on the same cursor
/// returns `PICKCUBE_ERROR_BUSY` at once (it never blocks). Any number of cursors may pick the
/// same scene concurrently.
/// (`repr(C)` only so that the magic number is the first field; the header declares the
/// type opaque, see `cbindgen.toml`.)
#[repr(C)]
pub struct PickcubeCursor {
    magic: u64,
    pub(super) state: Mutex<CursorState>,
}

impl PickcubeCursor {
    /// Exclusive use of the cursor, or `Busy` without waiting.
    pub(super) fn lock(&self) -> Result<MutexGuard<'_, CursorState>> {
        match self.state.try_lock() {
            Ok(state) => Ok(state),
            Err(TryLockError::WouldBlock) => Err(Error::new(
                ErrorKind::Busy,
                "cursor is in use by another thread right now (use one cursor per thread)",
            )),
            Err(TryLockError::Poisoned(poisoned)) => {
                // A panic inside an earlier call left the cursor's scratch state behind;
                // nothing in it must survive, so clear it and carry on.
                let mut state = poisoned.into_inner();
                let carried = state.stats();
                state.reset();
                state.carried = carried;
                self.state.clear_poison();
                Ok(state)
            }
        }
    }
}

/// Checks a cursor pointer and borrows the cursor.
///
/// # Safety
/// A non-null, aligned `ptr` must point to readable memory for `'a` (a live cursor).
pub(super) unsafe fn cursor_ref<'a>(ptr: *const PickcubeCursor) -> Result<&'a PickcubeCursor> {
    // SAFETY: the caller of `cursor_ref` guarantees a non-null aligned `ptr` is a handle
    // (at least 8 readable bytes).
    unsafe { check_magic(ptr.cast::<u64>(), CURSOR_MAGIC, "cursor", "PickcubeCursor") }?;
    // SAFETY: non-null, aligned and carrying the cursor magic (checked above), so by the
    // caller's contract it is a live cursor.
    Ok(unsafe { &*ptr })
}

/// Cursor settings with every field at its default: `struct_size` set, cube shape, pick
/// distance 0.01, identity orientation, every entity kind, topology priority, object mask
/// 0xFFFFFFFF, coherence cache on, stickiness off. Does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_cursor_desc_default() -> PickcubeCursorDesc {
    // The fallback (never used: nothing here can panic) has struct_size 0, which every
    // function rejects.
    let zero = PickcubeCursorDesc {
        struct_size: 0,
        ..cursor_desc_default()
    };
    guard_value("pickcube_cursor_desc_default", zero, cursor_desc_default)
}

fn cursor_desc_default() -> PickcubeCursorDesc {
    let request = PickRequest::default();
    let options = CursorOptions::default();
    let q = request.orientation;
    PickcubeCursorDesc {
        struct_size: std::mem::size_of::<PickcubeCursorDesc>() as u32,
        shape: PICKCUBE_SHAPE_CUBE,
        pick_distance: request.pick_distance,
        orientation: PickcubeQuatd {
            x: q.x,
            y: q.y,
            z: q.z,
            w: q.w,
        },
        filter: request.filter.bits(),
        priority: PICKCUBE_PRIORITY_TOPOLOGY,
        object_mask: request.object_mask,
        reserved: 0,
        coherence: u32::from(options.coherence),
        reserved2: 0,
        stickiness: options.stickiness,
    }
}

/// Every `sizeof(PickcubeCursorDesc)` ever published, ascending: 64 (up to `reserved`), 80
/// (with `coherence`, `reserved2`, `stickiness`).
const CURSOR_DESC_SIZES: &[usize] = &[64, std::mem::size_of::<PickcubeCursorDesc>()];

/// Reads, checks and converts a cursor description.
///
/// # Safety
/// `desc` must be NULL or point to a readable description of its `struct_size`.
unsafe fn request_from(desc: *const PickcubeCursorDesc) -> Result<(PickRequest, CursorOptions)> {
    // SAFETY: the caller of `request_from` guarantees `desc` is NULL or readable for its struct_size.
    let desc = unsafe {
        read_sized(
            desc,
            "desc",
            "PickcubeCursorDesc",
            "pickcube_cursor_desc_default()",
            CURSOR_DESC_SIZES,
            cursor_desc_default(),
        )
    }?;
    let shape = match desc.shape {
        PICKCUBE_SHAPE_CUBE => RegionShape::Cube,
        PICKCUBE_SHAPE_SPHERE => RegionShape::Sphere,
        other => {
            return Err(Error::invalid(format!(
                "desc->shape = {other} is not a PICKCUBE_SHAPE_* value (0, 1)"
            )));
        }
    };
    let priority = match desc.priority {
        PICKCUBE_PRIORITY_TOPOLOGY => Priority::Topology,
        PICKCUBE_PRIORITY_NEAREST => Priority::Nearest,
        other => {
            return Err(Error::invalid(format!(
                "desc->priority = {other} is not a PICKCUBE_PRIORITY_* value (0, 1)"
            )));
        }
    };
    let filter = EntityFilter::from_bits(desc.filter).map_err(|_| {
        Error::invalid(format!(
            "desc->filter = {:#x} has unknown bits {:#x} (known: PICKCUBE_FILTER_ALL = 0xf)",
            desc.filter,
            desc.filter & !PICKCUBE_FILTER_ALL
        ))
    })?;
    if desc.reserved != 0 {
        return Err(Error::invalid(format!(
            "desc->reserved = {} must be 0",
            desc.reserved
        )));
    }
    let coherence = match desc.coherence {
        0 => false,
        1 => true,
        other => {
            return Err(Error::invalid(format!(
                "desc->coherence = {other} must be 0 (off) or 1 (on)"
            )));
        }
    };
    if desc.reserved2 != 0 {
        return Err(Error::invalid(format!(
            "desc->reserved2 = {} must be 0",
            desc.reserved2
        )));
    }
    let k = desc.stickiness;
    if !(k == 0.0 || (k.is_finite() && k >= 1.0)) {
        return Err(Error::invalid(format!(
            "desc->stickiness = {k} must be 0 (off) or a finite factor >= 1"
        )));
    }
    let options = CursorOptions {
        coherence,
        stickiness: k,
    };
    let d = desc.pick_distance;
    if !(d.is_finite() && d >= 0.0) {
        return Err(Error::invalid(format!(
            "desc->pick_distance = {d} must be finite and >= 0"
        )));
    }
    let q = desc.orientation;
    let request = PickRequest {
        shape,
        pick_distance: d,
        orientation: DQuat::from_xyzw(q.x, q.y, q.z, q.w),
        filter,
        priority,
        object_mask: desc.object_mask,
    };
    request
        .validate()
        .map_err(|e| Error::new(e.kind(), format!("desc->{}", e.message())))?;
    Ok((request, options))
}

/// Creates a cursor with the given settings and writes it to `*out`.
///
/// Allocates. The cursor is owned by the caller until `pickcube_cursor_release()`; it is not
/// tied to a scene (pass the scene to each pick). It owns its coherence cache, statistics
/// and snapping state (feature caches, special points, exact circles, hover history).
///
/// Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`desc` or
/// `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (negative, NaN or infinite pick distance, zero or
/// non-finite orientation, unknown shape, priority or filter bits, non-zero `reserved` or
/// `reserved2`, `coherence` not 0 or 1, `stickiness` not 0 and not a finite value >= 1,
/// `struct_size` 0 or unknown and smaller), `PICKCUBE_ERROR_UNSUPPORTED` (`struct_size`
/// larger than this library knows).
///
/// # Safety
/// `desc` must be NULL or readable; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_create(
    desc: *const PickcubeCursorDesc,
    out: *mut *mut PickcubeCursor,
) -> PickcubeStatus {
    guard("pickcube_cursor_create", || {
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: `desc` is NULL or a readable description (safety contract).
        let (request, options) = unsafe { request_from(desc) }?;
        let cursor = Cursor::with_options(request, options)?;
        let boxed = Box::new(PickcubeCursor {
            magic: CURSOR_MAGIC,
            state: Mutex::new(CursorState::new(cursor)),
        });
        out.write(Box::into_raw(boxed));
        Ok(())
    })
}

/// Replaces a cursor's settings; on failure the old settings stay. Does not allocate.
///
/// Clears the sticky hit (the stickiness rule starts afresh). Changing the pick settings
/// (pick distance, shape, filter, priority, object mask), `coherence` or `stickiness` also
/// drops the coherence cache (results are the same; the next pick is a fresh one); the same
/// settings again keep it. Statistics and snapping state are kept.
///
/// Returns `PICKCUBE_OK`, the statuses of `pickcube_cursor_create()` for `desc`,
/// `PICKCUBE_ERROR_INVALID_HANDLE` (not a live cursor) or `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` must be NULL or a live cursor; `desc` NULL or readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_set_desc(
    cursor: *mut PickcubeCursor,
    desc: *const PickcubeCursorDesc,
) -> PickcubeStatus {
    guard("pickcube_cursor_set_desc", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `desc` is NULL or a readable description (safety contract).
        let (request, options) = unsafe { request_from(desc) }?;
        let mut state = cursor.lock()?;
        state.cursor.set_request(request)?;
        if *state.cursor.options() != options {
            // Validated like `request_from`, so this cannot fail after the request changed.
            state.cursor.set_options(options)?;
        }
        Ok(())
    })
}

/// Frees a cursor. NULL is a no-op. The cursor must not be in use by another thread during
/// or after this call; when another thread is detected inside a call on it, the cursor is
/// not freed (it leaks) and the thread's last error message says so. A pointer that is not a
/// live cursor is ignored when detected (best effort).
///
/// # Safety
/// `cursor` must be NULL or a pointer returned by `pickcube_cursor_create()` that was not
/// released yet and is not in use by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_release(cursor: *mut PickcubeCursor) {
    guard_value("pickcube_cursor_release", (), || {
        if cursor.is_null() {
            return;
        }
        // SAFETY: non-null; the caller's contract makes it a live cursor or readable memory.
        let Ok(live) = (unsafe { cursor_ref(cursor) }) else {
            return;
        };
        // Releasing a cursor that another thread is inside is a contract violation; refuse
        // (and leak) rather than free memory in use. Best effort: it cannot catch a thread
        // that starts using the cursor after this check.
        if matches!(live.state.try_lock(), Err(TryLockError::WouldBlock)) {
            set_last_error(
                "pickcube_cursor_release",
                "cursor is in use by another thread; it was not released",
            );
            return;
        }
        // SAFETY: the pointer came from `Box::into_raw` in `pickcube_cursor_create` (magic
        // checked) and the caller gives up ownership; it is dropped exactly once here.
        let mut boxed = unsafe { Box::from_raw(cursor) };
        // SAFETY: a valid, aligned field of a live allocation; volatile so the store is kept
        // although the memory is freed right after (helps detect later use).
        unsafe { std::ptr::write_volatile(&mut boxed.magic, 0) };
        drop(boxed);
    })
}

/// Clears a cursor's statistics and cached state: the counters of `pickcube_cursor_stats()`,
/// the coherence cache, the sticky hit of the stickiness rule, and the snapping state (feature
/// caches, hover history of extension and parallel snaps, previous snap winner of the
/// hysteresis). Keeps the settings, the special points and the exact circles. The next pick
/// is computed from scratch. Does not allocate.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT`, `PICKCUBE_ERROR_INVALID_HANDLE` or
/// `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` must be NULL or a live cursor.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_reset(cursor: *mut PickcubeCursor) -> PickcubeStatus {
    guard("pickcube_cursor_reset", || {
        // SAFETY: `cursor` is NULL or a live cursor (this function's safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        cursor.lock()?.reset();
        Ok(())
    })
}

/// Writes a cursor's statistics since creation or the last reset. Does not allocate.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor` or `out`),
/// `PICKCUBE_ERROR_INVALID_HANDLE` or `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` must be NULL or a live cursor; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_stats(
    cursor: *mut PickcubeCursor,
    out: *mut PickcubeCursorStats,
) -> PickcubeStatus {
    guard("pickcube_cursor_stats", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let stats = cursor.lock()?.stats();
        out.write(PickcubeCursorStats {
            picks: stats.picks,
            cache_hits: stats.cache_hits,
            exact_computations: stats.exact_computations,
            nodes_visited: stats.nodes_visited,
        });
        Ok(())
    })
}

pub(super) fn vec3(v: DVec3) -> PickcubeVec3d {
    PickcubeVec3d {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

pub(super) fn dvec3(v: PickcubeVec3d) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// The ray a C ray describes (validated by the query that takes it).
pub(super) fn ray_from_c(ray: &PickcubeRay) -> Ray {
    Ray {
        origin: dvec3(ray.origin),
        direction: dvec3(ray.direction),
        max_distance: ray.max_distance,
    }
}

/// The C record of a hit.
pub(crate) fn hit_to_c(hit: &Hit) -> PickcubeHit {
    PickcubeHit {
        kind: hit.kind as u32,
        element: hit.element,
        object_id: hit.object.to_raw(),
        user_data: hit.user_data,
        mesh_id: hit.mesh.to_raw(),
        triangle: hit.triangle,
        reserved: 0,
        point: vec3(hit.point),
        normal: vec3(hit.normal),
        distance: hit.distance,
        edge_parameter: hit.edge_parameter,
    }
}

/// Picks around a world-space position (a 3D cursor): the best vertex, edge or face that
/// meets the cursor's region (cube or sphere of half-size = pick distance), by the cursor's
/// priority and filter; when none does and the filter allows it, the closed object the
/// position is inside. Writes the result to `*out`; no hit is `PICKCUBE_OK` with
/// `out->kind == PICKCUBE_ENTITY_NONE` and every other field zero.
///
/// Reads the scene's last committed snapshot: safe to call from many threads at once (each
/// with its own cursor), also while another thread edits and commits the scene; the result
/// is consistent with exactly one committed state. Does not allocate once the cursor is warm.
///
/// Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
/// `scene` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (NaN, infinite or too large
/// position, limit 1e15), `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_pick(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    position: PickcubeVec3d,
    out: *mut PickcubeHit,
) -> PickcubeStatus {
    guard("pickcube_cursor_pick", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let mut state = cursor.lock()?;
        state.prepare(scene);
        let state = &mut *state;
        let snapshot = scene.shared.current_snapshot(&mut state.snapshot);
        let hit = state.cursor.pick(snapshot, dvec3(position))?;
        out.write(hit.as_ref().map_or_else(PickcubeHit::default, hit_to_c));
        Ok(())
    })
}

/// Ray pick (desktop mouse picking): places the cursor's region where the ray first meets a
/// surface and picks there, so a vertex or edge near the hit point wins over the face under
/// topology priority. When the ray meets no surface, vertices and edges within the pick
/// distance *of the ray* are candidates (wireframes and point clouds stay pickable) and
/// `distance` is the distance from the ray. No hit is `PICKCUBE_OK` with
/// `out->kind == PICKCUBE_ENTITY_NONE`.
///
/// Threading and allocation as `pickcube_cursor_pick()`.
///
/// Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
/// `scene`, `ray` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (non-finite origin, zero or
/// non-finite direction, `max_distance` NaN or `<= 0`; use `INFINITY` for no limit),
/// `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `ray` NULL or readable; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_pick_ray(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    ray: *const PickcubeRay,
    out: *mut PickcubeHit,
) -> PickcubeStatus {
    // SAFETY: this function's safety contract is `ray_hit_call`'s.
    unsafe {
        ray_hit_call(
            "pickcube_cursor_pick_ray",
            cursor,
            scene,
            ray,
            out,
            |c, s, r| c.pick_ray(s, r),
        )
    }
}

/// Raycast: the first surface the ray meets among the objects the cursor's `object_mask`
/// lets through, with no pick region around it (the cheapest ray query; it is what places a
/// pick cube where a camera ray meets a surface). A hit is written as a
/// `PICKCUBE_ENTITY_FACE` hit: `point` on the triangle, `normal` the triangle's unit normal
/// (oriented by its winding), `triangle` the input triangle, `element` its face, and
/// `distance` the distance **along the ray** from its origin (world units, at most
/// `max_distance`). Ties go to the lower object id, then the lower triangle index. No hit is
/// `PICKCUBE_OK` with `out->kind == PICKCUBE_ENTITY_NONE`. The cursor's filter, shape and pick
/// distance are not used; the call counts as a pick in `pickcube_cursor_stats()` and leaves
/// the cursor's cache and hysteresis state alone.
///
/// Threading as `pickcube_cursor_pick()`. Never allocates.
///
/// Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
/// `scene`, `ray` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (non-finite origin, zero or
/// non-finite direction, `max_distance` NaN or `<= 0`; use `INFINITY` for no limit),
/// `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `ray` NULL or readable; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_raycast(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    ray: *const PickcubeRay,
    out: *mut PickcubeHit,
) -> PickcubeStatus {
    // SAFETY: this function's safety contract is `ray_hit_call`'s.
    unsafe {
        ray_hit_call(
            "pickcube_cursor_raycast",
            cursor,
            scene,
            ray,
            out,
            |c, s, r| c.raycast(s, r),
        )
    }
}

/// The body of the ray queries that write one hit: the argument checks, the cursor's lock
/// and the scene's snapshot, then `query`, whose hit (or none) goes to `*out`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `ray` NULL or readable; `out` NULL or writable.
unsafe fn ray_hit_call(
    function: &'static str,
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    ray: *const PickcubeRay,
    out: *mut PickcubeHit,
    query: impl FnOnce(&mut Cursor, &crate::scene::Snapshot, &Ray) -> Result<Option<Hit>>,
) -> PickcubeStatus {
    guard(function, || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `ray` is NULL or readable (safety contract).
        let ray = ray_from_c(unsafe { input_ref(ray, "ray") }?);
        // SAFETY: `out` is NULL or writable (safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let mut state = cursor.lock()?;
        state.prepare(scene);
        let state = &mut *state;
        let snapshot = scene.shared.current_snapshot(&mut state.snapshot);
        let hit = query(&mut state.cursor, snapshot, &ray)?;
        out.write(hit.as_ref().map_or_else(PickcubeHit::default, hit_to_c));
        Ok(())
    })
}

/// Every entity of the allowed kinds that meets the cursor's region around `position`, one
/// hit per entity (its nearest point), best first (the order of the cursor's priority, ties
/// broken by object id then element id); when there is none, the closed objects the
/// position is inside (if the filter allows interiors).
///
/// Two-call idiom: with `capacity` 0 (`hits` may then be NULL) only `*count` is written,
/// with the number of hits. When `capacity` is too small, the first `capacity` hits and
/// `*count` = the required number are written and the call returns
/// `PICKCUBE_ERROR_BUFFER_TOO_SMALL`. Otherwise the hits and `*count` are written and the
/// call returns `PICKCUBE_OK`. A scene committed between two
/// calls may change the count.
///
/// Threading as `pickcube_cursor_pick()`. Allocates only when a call finds more hits than
/// any earlier call on this cursor (the cursor keeps its buffer).
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_BUFFER_TOO_SMALL`, or (nothing written)
/// `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`, `scene` or `count`, or `hits` NULL with
/// `capacity > 0`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (bad position or misaligned `hits`),
/// `PICKCUBE_ERROR_INVALID_HANDLE`, `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `hits` NULL or writable for `capacity`
/// elements; `count` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_pick_all(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    position: PickcubeVec3d,
    hits: *mut PickcubeHit,
    capacity: usize,
    count: *mut usize,
) -> PickcubeStatus {
    guard("pickcube_cursor_pick_all", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `hits` is NULL or writable for `capacity` elements (safety contract).
        let out = unsafe { OutArray::new(hits, capacity, "hits", "capacity") }?;
        // SAFETY: `count` is NULL or writable (this function's safety contract).
        let count = unsafe { Out::new(count, "count") }?;
        let mut guard = cursor.lock()?;
        let state = &mut *guard;
        state.prepare(scene);
        let snapshot = scene.shared.snapshot();
        state
            .cursor
            .pick_all(&snapshot, dvec3(position), &mut state.hits)?;
        let found = state.hits.len();
        count.write(found);
        out.write_prefix(state.hits.iter().map(hit_to_c));
        if found > out.capacity() && out.capacity() > 0 {
            return Err(Error::new(
                ErrorKind::BufferTooSmall,
                format!(
                    "capacity = {} but {found} hits were found; *count holds the required capacity",
                    out.capacity()
                ),
            ));
        }
        Ok(())
    })
}
