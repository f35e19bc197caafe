//! Snapping: snap descriptions, snaps, candidate lists, special points and exact circles.

use glam::{DMat4, DVec2, DVec3};

use super::boundary::{Out, OutArray, guard, guard_value, input_ref, input_slice, read_sized};
use super::cursor::{cursor_ref, dvec3, hit_to_c, ray_from_c, vec3};
use super::scene::{PickcubeScene, scene_ref};
use super::types::*;
use crate::error::{Error, ErrorKind, Result};
use crate::query::Hit;
use crate::scene::{MeshId, ObjectId};
use crate::snap::{
    EdgeCircle, SNAP_MODE_COUNT, Snap, SnapCamera, SnapCandidate, SnapDesc, SnapGuide, SnapMode,
    SnapModes, SnapPriority, ToleranceUnit, WorkingPlane,
};

use super::cursor::PickcubeCursor;

const IDENTITY: [f64; 16] = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

/// A snap description with every field at its default: `struct_size` set, every mode
/// (`PICKCUBE_SNAP_ALL`), the CAD default priority (all zeros), tolerance 0.01 world units, no
/// camera (`view_projection` identity, `viewport` zero), no reference point, no working plane
/// (the fields hold the world xy plane with grid spacing 0), polar step 45 degrees, no
/// hysteresis, apparent intersections on, object mask 0xFFFFFFFF. Does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_snap_desc_default() -> PickcubeSnapDesc {
    // The fallback (never used: nothing here can panic) has struct_size 0, which every
    // function rejects.
    let zero = PickcubeSnapDesc {
        struct_size: 0,
        ..snap_desc_default()
    };
    guard_value("pickcube_snap_desc_default", zero, snap_desc_default)
}

fn snap_desc_default() -> PickcubeSnapDesc {
    let d = SnapDesc::default();
    PickcubeSnapDesc {
        struct_size: std::mem::size_of::<PickcubeSnapDesc>() as u32,
        modes: d.modes.bits(),
        priority: [0; PICKCUBE_SNAP_MODE_COUNT],
        tolerance: d.tolerance,
        tolerance_unit: d.tolerance_unit as u32,
        has_camera: 0,
        view_projection: IDENTITY,
        viewport: [0.0; 2],
        has_reference: 0,
        has_working_plane: 0,
        reference: PickcubeVec3d::default(),
        plane_origin: PickcubeVec3d::default(),
        plane_normal: PickcubeVec3d {
            x: 0.0,
            y: 0.0,
            z: 1.0,
        },
        plane_u_axis: PickcubeVec3d {
            x: 1.0,
            y: 0.0,
            z: 0.0,
        },
        grid_spacing: [0.0; 2],
        polar_step_degrees: d.polar_step_degrees,
        hysteresis: d.hysteresis,
        apparent_intersections: u32::from(d.apparent_intersections),
        object_mask: d.object_mask,
        constrain: u32::from(d.constrain),
        reserved: 0,
    }
}

/// `sizeof(PickcubeSnapDesc)` before `constrain` was added.
const SNAP_DESC_SIZE_V1: usize = 368;
/// `sizeof(PickcubeSnap)` of that header.
const SNAP_SIZE_V1: usize = 400;

/// Every `sizeof(PickcubeSnapDesc)` ever published, ascending.
const SNAP_DESC_SIZES: &[usize] = &[SNAP_DESC_SIZE_V1, std::mem::size_of::<PickcubeSnapDesc>()];

/// How many bytes of `PickcubeSnap` a caller with this `PickcubeSnapDesc::struct_size` has.
fn snap_size_for(desc_size: u32) -> usize {
    if desc_size as usize <= SNAP_DESC_SIZE_V1 {
        SNAP_SIZE_V1
    } else {
        std::mem::size_of::<PickcubeSnap>()
    }
}

/// A `uint32_t` boolean: exactly 0 or 1.
fn flag(value: u32, name: &str) -> Result<bool> {
    match value {
        0 => Ok(false),
        1 => Ok(true),
        other => Err(Error::invalid(format!(
            "desc->{name} = {other} must be 0 or 1"
        ))),
    }
}

fn finite_vec(v: PickcubeVec3d, name: &str) -> Result<DVec3> {
    let p = dvec3(v);
    if !p.is_finite() || p.abs().max_element() > crate::scene::MAX_POSITION {
        return Err(Error::invalid(format!(
            "desc->{name} = ({}, {}, {}) must be finite with |coordinates| <= {:e}",
            p.x,
            p.y,
            p.z,
            crate::scene::MAX_POSITION
        )));
    }
    Ok(p)
}

/// The priority array: single mode flags, none twice, zeros skipped.
fn priority_from(raw: &[u32; PICKCUBE_SNAP_MODE_COUNT]) -> Result<SnapPriority> {
    let mut seen = [usize::MAX; SNAP_MODE_COUNT];
    for (i, &bits) in raw.iter().enumerate() {
        if bits == 0 {
            continue;
        }
        let mode = SnapMode::from_bits(bits).map_err(|_| {
            Error::invalid(format!(
                "desc->priority[{i}] = {bits:#x} is not a single PICKCUBE_SNAP_* flag \
                 (or 0 for an unused entry)"
            ))
        })?;
        let first = seen[mode.bit_index()];
        if first != usize::MAX {
            return Err(Error::invalid(format!(
                "desc->priority[{i}] = {bits:#x} is already listed at priority[{first}]"
            )));
        }
        seen[mode.bit_index()] = i;
    }
    SnapPriority::from_raw(raw).map_err(|e| Error::new(e.kind(), format!("desc->{}", e.message())))
}

/// Reads, checks and converts a snap description; also returns its `struct_size`.
///
/// # Safety
/// `desc` must be NULL or point to a readable description of its `struct_size`.
unsafe fn snap_desc_from(desc: *const PickcubeSnapDesc) -> Result<(SnapDesc, u32)> {
    // SAFETY: the caller guarantees `desc` is NULL or readable for its struct_size.
    let d = unsafe {
        read_sized(
            desc,
            "desc",
            "PickcubeSnapDesc",
            "pickcube_snap_desc_default()",
            SNAP_DESC_SIZES,
            snap_desc_default(),
        )
    }?;
    let modes = SnapModes::from_bits(d.modes).map_err(|_| {
        Error::invalid(format!(
            "desc->modes = {:#x} has unknown bits {:#x} (known: PICKCUBE_SNAP_ALL = {:#x})",
            d.modes,
            d.modes & !PICKCUBE_SNAP_ALL,
            PICKCUBE_SNAP_ALL
        ))
    })?;
    let priority = priority_from(&d.priority)?;
    let t = d.tolerance;
    if !(t.is_finite() && t >= 0.0) {
        return Err(Error::invalid(format!(
            "desc->tolerance = {t} must be finite and >= 0"
        )));
    }
    let tolerance_unit = match d.tolerance_unit {
        PICKCUBE_TOLERANCE_WORLD => ToleranceUnit::World,
        PICKCUBE_TOLERANCE_PIXELS => ToleranceUnit::Pixels,
        other => {
            return Err(Error::invalid(format!(
                "desc->tolerance_unit = {other} is not a PICKCUBE_TOLERANCE_* value (0, 1)"
            )));
        }
    };
    let camera = if flag(d.has_camera, "has_camera")? {
        let m = DMat4::from_cols_array(&d.view_projection);
        if let Some(i) = d.view_projection.iter().position(|x| !x.is_finite()) {
            return Err(Error::invalid(format!(
                "desc->view_projection[{i}] = {} is not finite",
                d.view_projection[i]
            )));
        }
        let det = m.determinant();
        if !det.is_normal() {
            return Err(Error::invalid(format!(
                "desc->view_projection is singular (determinant {det:e})"
            )));
        }
        let [w, h] = d.viewport;
        if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
            return Err(Error::invalid(format!(
                "desc->viewport = ({w}, {h}) must be finite and > 0 (width, height in pixels)"
            )));
        }
        Some(SnapCamera {
            view_projection: m,
            viewport: DVec2::new(w, h),
        })
    } else {
        None
    };
    if tolerance_unit == ToleranceUnit::Pixels && camera.is_none() {
        return Err(Error::invalid(
            "desc->tolerance_unit = PICKCUBE_TOLERANCE_PIXELS needs a camera (has_camera = 1)",
        ));
    }
    let reference = if flag(d.has_reference, "has_reference")? {
        Some(finite_vec(d.reference, "reference")?)
    } else {
        None
    };
    let working_plane = if flag(d.has_working_plane, "has_working_plane")? {
        let origin = finite_vec(d.plane_origin, "plane_origin")?;
        let n = dvec3(d.plane_normal);
        if !n.is_finite() || !n.length().is_normal() {
            return Err(Error::invalid(format!(
                "desc->plane_normal = ({}, {}, {}) must be finite and non-zero",
                n.x, n.y, n.z
            )));
        }
        let u = dvec3(d.plane_u_axis);
        let nn = n.normalize();
        if !u.is_finite() || u == DVec3::ZERO || (u - nn * u.dot(nn)).length() <= 1e-9 * u.length()
        {
            return Err(Error::invalid(format!(
                "desc->plane_u_axis = ({}, {}, {}) must be finite, non-zero and not parallel \
                 to plane_normal",
                u.x, u.y, u.z
            )));
        }
        let [gu, gv] = d.grid_spacing;
        if !(gu.is_finite() && gv.is_finite() && gu >= 0.0 && gv >= 0.0) {
            return Err(Error::invalid(format!(
                "desc->grid_spacing = ({gu}, {gv}) must be finite and >= 0"
            )));
        }
        Some(WorkingPlane {
            origin,
            normal: n,
            u_axis: u,
            grid_spacing: DVec2::new(gu, gv),
        })
    } else {
        None
    };
    let s = d.polar_step_degrees;
    if !(s.is_finite() && s > 0.0 && s <= 180.0) {
        return Err(Error::invalid(format!(
            "desc->polar_step_degrees = {s} must be in (0, 180]"
        )));
    }
    let h = d.hysteresis;
    if !(h.is_finite() && (0.0..=1.0).contains(&h)) {
        return Err(Error::invalid(format!(
            "desc->hysteresis = {h} must be in [0, 1]"
        )));
    }
    let apparent_intersections = flag(d.apparent_intersections, "apparent_intersections")?;
    let constrain = flag(d.constrain, "constrain")?;
    if d.reserved != 0 {
        return Err(Error::invalid(format!(
            "desc->reserved = {} must be 0",
            d.reserved
        )));
    }
    let desc = SnapDesc {
        modes,
        priority,
        tolerance: t,
        tolerance_unit,
        camera,
        reference,
        working_plane,
        polar_step_degrees: s,
        hysteresis: h,
        apparent_intersections,
        object_mask: d.object_mask,
        constrain,
    };
    // A backstop: the checks above cover every rule of the Rust validation.
    desc.validate()
        .map_err(|e| Error::new(e.kind(), format!("desc: {}", e.message())))?;
    Ok((desc, d.struct_size))
}

/// `(hit_count, hits)`: the present hits first.
fn hits_to_c(hits: &[Option<Hit>; 2]) -> (u32, [PickcubeHit; 2]) {
    let mut out = [PickcubeHit::default(); 2];
    let mut n = 0;
    for h in hits.iter().flatten() {
        out[n] = hit_to_c(h);
        n += 1;
    }
    (n as u32, out)
}

/// `(kind, from, to, centre, normal, radius)`.
fn guide_to_c(
    guide: &SnapGuide,
) -> (
    u32,
    PickcubeVec3d,
    PickcubeVec3d,
    PickcubeVec3d,
    PickcubeVec3d,
    f64,
) {
    let zero = PickcubeVec3d::default();
    match *guide {
        SnapGuide::None => (PICKCUBE_SNAP_GUIDE_NONE, zero, zero, zero, zero, 0.0),
        SnapGuide::Line { from, to } => (
            PICKCUBE_SNAP_GUIDE_LINE,
            vec3(from),
            vec3(to),
            zero,
            zero,
            0.0,
        ),
        SnapGuide::Circle {
            centre,
            normal,
            radius,
        } => (
            PICKCUBE_SNAP_GUIDE_CIRCLE,
            zero,
            zero,
            vec3(centre),
            vec3(normal),
            radius,
        ),
    }
}

fn snap_to_c(snap: &Snap) -> PickcubeSnap {
    let (hit_count, hits) = hits_to_c(&snap.hits);
    let (guide_kind, guide_from, guide_to, guide_centre, guide_normal, guide_radius) =
        guide_to_c(&snap.guide);
    PickcubeSnap {
        mode: snap.mode as u32,
        index: snap.index,
        point: vec3(snap.point),
        distance: snap.distance,
        rule: snap.rule as u32,
        hit_count,
        hits,
        guide_kind,
        candidate_count: snap.candidate_count,
        guide_from,
        guide_to,
        guide_centre,
        guide_normal,
        guide_radius,
        cursor: vec3(snap.cursor),
        tolerance: snap.tolerance,
        constraint: snap
            .constraint
            .map_or(PICKCUBE_SNAP_NONE, |c| c.mode as u32),
        constraint_index: snap.constraint.map_or(0, |c| c.index),
        unconstrained_point: snap
            .constraint
            .map_or_else(PickcubeVec3d::default, |c| vec3(c.unconstrained)),
        constraint_from: snap
            .constraint
            .map_or_else(PickcubeVec3d::default, |c| vec3(c.from)),
        constraint_to: snap
            .constraint
            .map_or_else(PickcubeVec3d::default, |_| vec3(snap.point)),
    }
}

fn candidate_to_c(c: &SnapCandidate) -> PickcubeSnapCandidate {
    let (hit_count, hits) = hits_to_c(&c.hits);
    let (guide_kind, guide_from, guide_to, guide_centre, guide_normal, guide_radius) =
        guide_to_c(&c.guide);
    PickcubeSnapCandidate {
        mode: c.mode as u32,
        index: c.index,
        point: vec3(c.point),
        distance: c.distance,
        rule: c.rule as u32,
        hit_count,
        hits,
        guide_kind,
        winner: u32::from(c.winner),
        sticky: u32::from(c.sticky),
        reserved: 0,
        guide_from,
        guide_to,
        guide_centre,
        guide_normal,
        guide_radius,
    }
}

/// Snaps around a world-space cursor position: the best snap point within the tolerance, by
/// the description's modes and ranking (see `PickcubeSnapDesc`). Writes it to `*out`; no snap
/// is `PICKCUBE_OK` with `out->mode == PICKCUBE_SNAP_NONE` and every other field zero.
///
/// The cursor's pick settings (shape, pick distance, filter, priority, mask, stickiness) are
/// not used: the snap description carries everything. The cursor's snapping state is: its
/// feature caches (recognised circles, midpoints, face centroids; built once per mesh on
/// first use), its special points and exact circles, the straight edges it hovered recently
/// (for `PICKCUBE_SNAP_EXTENSION` and `_PARALLEL`; this call updates them) and the previous
/// winner (for hysteresis; this call updates it), and its snap neutral zone: when a snap finds
/// nothing from the geometry around the cursor, the distance to the nearest vertex, edge,
/// face, snap feature and special point it could have found is measured, and while the
/// cursor stays within that distance minus the tolerance (same scene commit, mask, special
/// points and circles), later snaps skip the search around the cursor (grid, ortho, polar,
/// extension, parallel and apparent intersections are still computed). Results are identical
/// either way; the zone is used when the cursor's `coherence` option is on, and such a snap
/// counts as a cache hit in `pickcube_cursor_stats()`. Snapping a different scene than the
/// last call forgets the hover history and the previous winner. Counts in the statistics
/// like a pick.
///
/// Threading as `pickcube_cursor_pick()`: reads the scene's last committed snapshot, any
/// number of cursors at once. Allocates when a mesh is met for the first time (its feature
/// cache) and when a call finds more candidates than any earlier call on this cursor.
///
/// Returns `PICKCUBE_OK`, or (`*out` not written) `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`,
/// `scene`, `desc` or `out`), `PICKCUBE_ERROR_INVALID_ARGUMENT` (NaN, infinite or too large
/// position, limit 1e15; any invalid field of `desc`: unknown mode bits, a priority entry
/// that is not a single mode flag or repeats one, NaN or negative tolerance, pixel tolerance
/// without a camera, a singular or non-finite camera, a cursor behind the camera, a boolean
/// field not 0 or 1, ...; `desc->struct_size` 0 or unknown), `PICKCUBE_ERROR_UNSUPPORTED`
/// (`desc->struct_size` larger than this library knows), `PICKCUBE_ERROR_INVALID_HANDLE`,
/// `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `desc` NULL or readable; `out` NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_snap(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    position: PickcubeVec3d,
    desc: *const PickcubeSnapDesc,
    out: *mut PickcubeSnap,
) -> PickcubeStatus {
    guard("pickcube_cursor_snap", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `desc` is NULL or a readable description (safety contract).
        let (desc, desc_size) = unsafe { snap_desc_from(desc) }?;
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let mut guard = cursor.lock()?;
        let state = &mut *guard;
        state.prepare(scene);
        let snapshot = scene.shared.snapshot();
        let snap = state
            .cursor
            .snap(&snapshot, dvec3(position), &desc, &mut state.snap)?;
        let value = snap.as_ref().map_or_else(PickcubeSnap::default, snap_to_c);
        // SAFETY: a caller with this desc size has a PickcubeSnap of at least this size.
        unsafe { out.write_prefix(value, snap_size_for(desc_size)) };
        Ok(())
    })
}

/// Snaps where a camera ray points (desktop mouse snapping). The entities that count are
/// those close to the *ray*: over a hole seen obliquely, the hole's rim and centre are right
/// under the mouse although the ray meets the far wall or the floor behind. The call snaps
/// like `pickcube_cursor_snap()` at several positions on the ray and merges the candidates:
/// the primary position (where the ray first meets a surface, else where it crosses the
/// working plane, if given, else the nearest vertex or edge point within the tolerance of the
/// ray), the working-plane crossing in front of it, and the ray's closest approaches to the
/// vertices, edges, circle centres, midpoints, face centroids and special points within the
/// tolerance of the ray (the 16 front-most). The ray up to the surface point plus the
/// tolerance there is the sight segment (geometry behind the surface is hidden); each
/// candidate's `distance` is from the sight segment, and it counts when that is within the
/// tolerance at its depth (a pixel tolerance is converted there). Then the ranking of
/// `PickcubeSnapDesc` decides. `out->cursor` is the primary position and `out->tolerance`
/// the tolerance there. A ray that finds nothing is `PICKCUBE_OK` with
/// `out->mode == PICKCUBE_SNAP_NONE` and every other field zero.
///
/// Threading, state and allocation as `pickcube_cursor_snap()`.
///
/// Returns the statuses of `pickcube_cursor_snap()`, with `PICKCUBE_ERROR_NULL_ARGUMENT` also
/// for `ray` and `PICKCUBE_ERROR_INVALID_ARGUMENT` also for a non-finite ray origin, a zero or
/// non-finite direction, or `max_distance` NaN or `<= 0` (use `INFINITY` for no limit).
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `ray` and `desc` NULL or readable; `out` NULL
/// or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_snap_ray(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    ray: *const PickcubeRay,
    desc: *const PickcubeSnapDesc,
    out: *mut PickcubeSnap,
) -> PickcubeStatus {
    guard("pickcube_cursor_snap_ray", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `ray` is NULL or readable (safety contract).
        let ray = unsafe { input_ref(ray, "ray") }?;
        // SAFETY: `desc` is NULL or a readable description (safety contract).
        let (desc, desc_size) = unsafe { snap_desc_from(desc) }?;
        // SAFETY: `out` is NULL or writable (this function's safety contract).
        let out = unsafe { Out::new(out, "out") }?;
        let ray = ray_from_c(ray);
        let mut guard = cursor.lock()?;
        let state = &mut *guard;
        state.prepare(scene);
        let snapshot = scene.shared.snapshot();
        let snap = state
            .cursor
            .snap_ray(&snapshot, &ray, &desc, &mut state.snap)?;
        let value = snap.as_ref().map_or_else(PickcubeSnap::default, snap_to_c);
        // SAFETY: a caller with this desc size has a PickcubeSnap of at least this size.
        unsafe { out.write_prefix(value, snap_size_for(desc_size)) };
        Ok(())
    })
}

/// Every snap candidate around `position`, ranked (the winner first, flagged `winner = 1`),
/// each with the `PICKCUBE_SNAP_RULE_*` that decided its place: "why did it snap there".
/// The first candidate is what `pickcube_cursor_snap()` would return at this position; this
/// call does not change the hover history or the previous winner.
///
/// Two-call idiom as `pickcube_cursor_pick_all()`: with `capacity` 0 (`candidates` may then
/// be NULL) only `*count` is written, with the number of candidates. When `capacity` is too
/// small, the first `capacity` candidates and `*count` = the required number are written and
/// the call returns `PICKCUBE_ERROR_BUFFER_TOO_SMALL`. Otherwise the candidates and `*count`
/// are written and the call returns `PICKCUBE_OK` (`*count` 0: nothing to snap to).
///
/// Threading as `pickcube_cursor_snap()`. Allocates when a call finds more candidates than
/// any earlier call on this cursor (the cursor keeps its buffer) and for new feature caches.
///
/// Returns `PICKCUBE_OK`, `PICKCUBE_ERROR_BUFFER_TOO_SMALL`, or (nothing written) the other
/// statuses of `pickcube_cursor_snap()`, with `PICKCUBE_ERROR_NULL_ARGUMENT` for `count` or
/// for `candidates` NULL with `capacity > 0`, and `PICKCUBE_ERROR_INVALID_ARGUMENT` for a
/// misaligned `candidates`.
///
/// # Safety
/// `cursor` and `scene` must be NULL or live; `desc` NULL or readable; `candidates` NULL or
/// writable for `capacity` elements; `count` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_snap_candidates(
    cursor: *mut PickcubeCursor,
    scene: *const PickcubeScene,
    position: PickcubeVec3d,
    desc: *const PickcubeSnapDesc,
    candidates: *mut PickcubeSnapCandidate,
    capacity: usize,
    count: *mut usize,
) -> PickcubeStatus {
    guard("pickcube_cursor_snap_candidates", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        // SAFETY: `scene` is NULL or a live scene (safety contract).
        let scene = unsafe { scene_ref(scene, "scene") }?;
        // SAFETY: `desc` is NULL or a readable description (safety contract).
        let (desc, _) = unsafe { snap_desc_from(desc) }?;
        // SAFETY: `candidates` is NULL or writable for `capacity` elements (safety contract).
        let out = unsafe { OutArray::new(candidates, capacity, "candidates", "capacity") }?;
        // SAFETY: `count` is NULL or writable (this function's safety contract).
        let count = unsafe { Out::new(count, "count") }?;
        let mut guard = cursor.lock()?;
        let state = &mut *guard;
        state.prepare(scene);
        let snapshot = scene.shared.snapshot();
        state.cursor.snap_candidates(
            &snapshot,
            dvec3(position),
            &desc,
            &mut state.snap,
            &mut state.snap_candidates,
        )?;
        let found = state.snap_candidates.len();
        count.write(found);
        out.write_prefix(state.snap_candidates.iter().map(candidate_to_c));
        if found > out.capacity() && out.capacity() > 0 {
            return Err(Error::new(
                ErrorKind::BufferTooSmall,
                format!(
                    "capacity = {} but {found} candidates were found; *count holds the \
                     required capacity",
                    out.capacity()
                ),
            ));
        }
        Ok(())
    })
}

/// Sets (replaces) the special points of an object for this cursor's snaps
/// (`PICKCUBE_SNAP_SPECIAL`: a wall's base point, a socket). The points are in the object's
/// mesh input coordinates (as passed to `pickcube_scene_add_mesh()`), so they move with the
/// object's transform. `count` 0 removes the object's points.
///
/// The points belong to the cursor, keyed by the id: they are copied (the array may be freed
/// when the call returns) and kept until replaced or the cursor is released
/// (`pickcube_cursor_reset()` keeps them). They apply to the object with this id in whatever
/// scene is snapped; an id that is not a live object there is never met (no error). Snap
/// cost grows with the number of objects that have special points near the cursor, not with
/// the number of points.
///
/// Allocates (the copy). Returns `PICKCUBE_OK`, or (nothing changed)
/// `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`, or `points` NULL with `count > 0`),
/// `PICKCUBE_ERROR_INVALID_HANDLE` (`object` 0 or not a live cursor),
/// `PICKCUBE_ERROR_INVALID_ARGUMENT` (a NaN, infinite or too large coordinate, limit 1e15;
/// misaligned `points`), `PICKCUBE_ERROR_OUT_OF_MEMORY` (`count` overflows),
/// `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` must be NULL or live; `points` NULL or readable for `count` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_set_special_points(
    cursor: *mut PickcubeCursor,
    object: PickcubeObjectId,
    points: *const PickcubeVec3d,
    count: usize,
) -> PickcubeStatus {
    guard("pickcube_cursor_set_special_points", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        if object == 0 {
            return Err(Error::invalid_handle(
                "object = 0 is not a valid object id (0 is never valid)",
            ));
        }
        // SAFETY: `points` is NULL or readable for `count` elements (safety contract).
        let points = unsafe { input_slice(points, count, "points", "count") }?;
        let points: Vec<DVec3> = points.iter().map(|p| dvec3(*p)).collect();
        let mut state = cursor.lock()?;
        state
            .snap
            .special_points
            .set(ObjectId::from_raw(object), &points)
    })
}

/// Sets (replaces) exact circle data for edges of a mesh, from a B-rep: those edges are
/// circles or arcs with the given centre, normal and radius (for `PICKCUBE_SNAP_CENTER` and
/// `_ANGLE`) instead of what the circle fit recognises. `count` 0 removes the mesh's data.
/// The other edges of the mesh are still fitted.
///
/// The data belongs to the cursor, keyed by the mesh id: it is copied (the array may be
/// freed when the call returns) and kept until replaced or the cursor is released
/// (`pickcube_cursor_reset()` keeps it). It applies to the mesh with this id in whatever
/// scene is snapped; an id that is not a live mesh there, or an edge index the mesh does not
/// have, is never met (no error). The mesh's feature cache is rebuilt on its next snap.
///
/// Allocates (the copy). Returns `PICKCUBE_OK`, or (nothing changed)
/// `PICKCUBE_ERROR_NULL_ARGUMENT` (`cursor`, or `circles` NULL with `count > 0`),
/// `PICKCUBE_ERROR_INVALID_HANDLE` (`mesh` 0 or not a live cursor),
/// `PICKCUBE_ERROR_INVALID_ARGUMENT` (a non-finite centre, a zero or non-finite normal, a
/// radius NaN or `<= 0`, non-zero `reserved`, misaligned `circles`),
/// `PICKCUBE_ERROR_OUT_OF_MEMORY` (`count` overflows), `PICKCUBE_ERROR_BUSY`.
///
/// # Safety
/// `cursor` must be NULL or live; `circles` NULL or readable for `count` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pickcube_cursor_set_edge_circles(
    cursor: *mut PickcubeCursor,
    mesh: PickcubeMeshId,
    circles: *const PickcubeEdgeCircle,
    count: usize,
) -> PickcubeStatus {
    guard("pickcube_cursor_set_edge_circles", || {
        // SAFETY: `cursor` is NULL or a live cursor (safety contract).
        let cursor = unsafe { cursor_ref(cursor) }?;
        if mesh == 0 {
            return Err(Error::invalid_handle(
                "mesh = 0 is not a valid mesh id (0 is never valid)",
            ));
        }
        // SAFETY: `circles` is NULL or readable for `count` elements (safety contract).
        let circles = unsafe { input_slice(circles, count, "circles", "count") }?;
        let mut converted = Vec::with_capacity(circles.len());
        for (i, c) in circles.iter().enumerate() {
            if c.reserved != 0 {
                return Err(Error::invalid(format!(
                    "circles[{i}].reserved = {} must be 0",
                    c.reserved
                )));
            }
            converted.push(EdgeCircle {
                edge: c.edge,
                centre: dvec3(c.centre),
                normal: dvec3(c.normal),
                radius: c.radius,
            });
        }
        let mut state = cursor.lock()?;
        state
            .snap
            .set_edge_circles(MeshId::from_raw(mesh), &converted)
    })
}
