//! Rust-side tests of the C functions (the C conformance suite in `tests/c` is the main one):
//! things that are awkward or non-deterministic to provoke from C.

use std::ffi::CStr;
use std::ptr;

use super::*;

const QUAD: [f32; 12] = [0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.];
const QUAD_TRIANGLES: [u32; 6] = [0, 1, 2, 0, 2, 3];

fn last_error() -> String {
    // SAFETY: the library returns a valid NUL-terminated string owned by this thread.
    unsafe { CStr::from_ptr(pickcube_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

struct Fixture {
    scene: *mut PickcubeScene,
    cursor: *mut PickcubeCursor,
}

impl Fixture {
    fn new() -> Self {
        let mut scene = ptr::null_mut();
        let mut cursor = ptr::null_mut();
        let mut desc = pickcube_mesh_desc_default();
        desc.positions_f32 = QUAD.as_ptr();
        desc.position_count = 4;
        desc.triangles = QUAD_TRIANGLES.as_ptr();
        desc.triangle_index_count = 6;
        let mut cursor_desc = pickcube_cursor_desc_default();
        cursor_desc.pick_distance = 0.1;
        let (mut mesh, mut object) = (0, 0);
        // SAFETY: every pointer is valid for the duration of the calls.
        unsafe {
            assert_eq!(pickcube_scene_create(&mut scene), PICKCUBE_OK);
            assert_eq!(
                pickcube_scene_add_mesh(scene, &desc, &mut mesh),
                PICKCUBE_OK
            );
            let status = pickcube_scene_add_object(scene, mesh, ptr::null(), 7, &mut object);
            assert_eq!(status, PICKCUBE_OK);
            assert_eq!(pickcube_scene_commit(scene), PICKCUBE_OK);
            assert_eq!(
                pickcube_cursor_create(&cursor_desc, &mut cursor),
                PICKCUBE_OK
            );
        }
        Self { scene, cursor }
    }

    fn pick(&self, x: f64, y: f64, z: f64) -> (PickcubeStatus, PickcubeHit) {
        let mut hit = PickcubeHit::default();
        let position = PickcubeVec3d { x, y, z };
        // SAFETY: live handles and a valid output.
        let status = unsafe { pickcube_cursor_pick(self.cursor, self.scene, position, &mut hit) };
        (status, hit)
    }

    fn cursor(&self) -> &PickcubeCursor {
        // SAFETY: the cursor is live until the fixture is dropped.
        unsafe { &*self.cursor }
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        // SAFETY: handles from the create functions, released once.
        unsafe {
            pickcube_cursor_release(self.cursor);
            pickcube_scene_release(self.scene);
        }
    }
}

#[test]
fn a_held_cursor_is_busy_and_never_blocks() {
    let f = Fixture::new();
    let held = f.cursor().lock().map_err(|e| e.message().to_owned());
    let held = held.expect("the cursor is free");
    let (status, _) = f.pick(0.5, 0.5, 0.05);
    assert_eq!(status, PICKCUBE_ERROR_BUSY);
    assert!(last_error().contains("pickcube_cursor_pick: cursor is in use"));
    let mut stats = PickcubeCursorStats::default();
    // SAFETY: live cursor, valid output.
    let status = unsafe { pickcube_cursor_stats(f.cursor, &mut stats) };
    assert_eq!(status, PICKCUBE_ERROR_BUSY);
    // SAFETY: live cursor.
    let status = unsafe { pickcube_cursor_reset(f.cursor) };
    assert_eq!(status, PICKCUBE_ERROR_BUSY);
    drop(held);
    let (status, hit) = f.pick(0.5, 0.5, 0.05);
    assert_eq!(status, PICKCUBE_OK);
    assert_eq!(hit.kind, PICKCUBE_ENTITY_FACE);
}

#[test]
fn releasing_a_busy_cursor_is_refused() {
    let f = Fixture::new();
    let held = f.cursor().lock().map_err(|e| e.message().to_owned());
    let held = held.expect("the cursor is free");
    // SAFETY: a live cursor; the call detects the other user and does not free it.
    unsafe { pickcube_cursor_release(f.cursor) };
    assert!(last_error().contains("was not released"));
    drop(held);
    let (status, _) = f.pick(0.5, 0.5, 0.05);
    assert_eq!(status, PICKCUBE_OK);
}

#[test]
fn a_cursor_poisoned_by_a_panic_recovers() {
    let f = Fixture::new();
    let cursor = f.cursor();
    std::thread::scope(|s| {
        let result = s
            .spawn(|| {
                let _state = cursor.state.lock();
                std::panic::panic_any("simulated panic inside a cursor call");
            })
            .join();
        assert!(result.is_err());
    });
    assert!(cursor.state.is_poisoned());
    let (status, hit) = f.pick(0.95, 0.93, 0.02);
    assert_eq!(status, PICKCUBE_OK);
    assert_eq!(hit.kind, PICKCUBE_ENTITY_VERTEX);
    assert!(!cursor.state.is_poisoned());
}

#[test]
fn status_codes_follow_error_kinds() {
    use crate::error::ErrorKind::*;
    let table = [
        (NullArgument, PICKCUBE_ERROR_NULL_ARGUMENT),
        (InvalidArgument, PICKCUBE_ERROR_INVALID_ARGUMENT),
        (InvalidHandle, PICKCUBE_ERROR_INVALID_HANDLE),
        (BufferTooSmall, PICKCUBE_ERROR_BUFFER_TOO_SMALL),
        (OutOfMemory, PICKCUBE_ERROR_OUT_OF_MEMORY),
        (Busy, PICKCUBE_ERROR_BUSY),
        (Unsupported, PICKCUBE_ERROR_UNSUPPORTED),
        (Internal, PICKCUBE_ERROR_INTERNAL),
    ];
    for (kind, status) in table {
        assert_eq!(super::boundary::status_of(kind), status);
        // SAFETY: static NUL-terminated strings.
        let name = unsafe { CStr::from_ptr(pickcube_status_string(status)) };
        assert!(name.to_string_lossy().starts_with("PICKCUBE_ERROR_"));
    }
}

#[test]
fn hit_kinds_equal_entity_kind_values() {
    use crate::query::EntityKind;
    assert_eq!(EntityKind::Vertex as u32, PICKCUBE_ENTITY_VERTEX);
    assert_eq!(EntityKind::Edge as u32, PICKCUBE_ENTITY_EDGE);
    assert_eq!(EntityKind::Face as u32, PICKCUBE_ENTITY_FACE);
    assert_eq!(EntityKind::Interior as u32, PICKCUBE_ENTITY_INTERIOR);
    assert_eq!(crate::query::NO_INDEX, PICKCUBE_NO_INDEX);
    assert_eq!(crate::EntityFilter::ALL.bits(), PICKCUBE_FILTER_ALL);
}

#[test]
fn picks_through_the_c_functions_equal_the_rust_api() {
    let f = Fixture::new();
    let mut scene = crate::Scene::new();
    let mesh = scene
        .add_mesh(&crate::MeshDesc::new(
            crate::Positions::packed_f32(&QUAD),
            &QUAD_TRIANGLES,
        ))
        .expect("a valid mesh");
    scene
        .add_object(mesh, glam::DAffine3::IDENTITY, 7)
        .expect("a valid object");
    let snapshot = scene.commit();
    let request = crate::PickRequest {
        pick_distance: 0.1,
        ..crate::PickRequest::default()
    };
    let mut cursor = crate::Cursor::new(request).expect("valid settings");
    for &(x, y, z) in &[
        (0.95, 0.93, 0.02),
        (0.5, 0.4, 0.05),
        (1.04, 0.5, 0.03),
        (3., 3., 3.),
    ] {
        let (status, c_hit) = f.pick(x, y, z);
        assert_eq!(status, PICKCUBE_OK);
        let rust_hit = cursor
            .pick(&snapshot, glam::DVec3::new(x, y, z))
            .expect("a valid pick");
        match rust_hit {
            None => assert_eq!(c_hit, PickcubeHit::default()),
            Some(h) => {
                let mut expected = super::cursor::hit_to_c(&h);
                // Ids differ between the two scenes; everything else is identical.
                expected.object_id = c_hit.object_id;
                expected.mesh_id = c_hit.mesh_id;
                assert_eq!(c_hit, expected);
            }
        }
    }
}

#[test]
fn snapping_on_a_held_cursor_is_busy() {
    let f = Fixture::new();
    let desc = pickcube_snap_desc_default();
    let position = PickcubeVec3d {
        x: 0.5,
        y: 0.5,
        z: 0.0,
    };
    let ray = PickcubeRay {
        origin: PickcubeVec3d {
            x: 0.5,
            y: 0.5,
            z: 1.0,
        },
        direction: PickcubeVec3d {
            x: 0.0,
            y: 0.0,
            z: -1.0,
        },
        max_distance: f64::INFINITY,
    };
    let point = PickcubeVec3d::default();
    let circle = PickcubeEdgeCircle {
        normal: PickcubeVec3d {
            x: 0.0,
            y: 0.0,
            z: 1.0,
        },
        radius: 1.0,
        ..PickcubeEdgeCircle::default()
    };
    let mut snap = PickcubeSnap::default();
    let mut candidates = [PickcubeSnapCandidate::default(); 4];
    let mut count = 0usize;
    let held = f.cursor().lock().map_err(|e| e.message().to_owned());
    let held = held.expect("the cursor is free");
    // SAFETY: live handles, valid inputs and outputs for every call.
    unsafe {
        let status = pickcube_cursor_snap(f.cursor, f.scene, position, &desc, &mut snap);
        assert_eq!(status, PICKCUBE_ERROR_BUSY);
        assert!(last_error().contains("pickcube_cursor_snap: cursor is in use"));
        let status = pickcube_cursor_snap_ray(f.cursor, f.scene, &ray, &desc, &mut snap);
        assert_eq!(status, PICKCUBE_ERROR_BUSY);
        let status = pickcube_cursor_snap_candidates(
            f.cursor,
            f.scene,
            position,
            &desc,
            candidates.as_mut_ptr(),
            candidates.len(),
            &mut count,
        );
        assert_eq!(status, PICKCUBE_ERROR_BUSY);
        let status = pickcube_cursor_set_special_points(f.cursor, 1, &point, 1);
        assert_eq!(status, PICKCUBE_ERROR_BUSY);
        let status = pickcube_cursor_set_edge_circles(f.cursor, 1, &circle, 1);
        assert_eq!(status, PICKCUBE_ERROR_BUSY);
        assert!(last_error().contains("pickcube_cursor_set_edge_circles: cursor is in use"));
    }
    assert_eq!(count, 0);
    assert_eq!(snap, PickcubeSnap::default());
    drop(held);
    let mut desc = desc;
    desc.tolerance = 0.1;
    let corner = PickcubeVec3d {
        x: 0.97,
        y: 0.96,
        z: 0.0,
    };
    // SAFETY: live handles, valid inputs and outputs.
    let status = unsafe { pickcube_cursor_snap(f.cursor, f.scene, corner, &desc, &mut snap) };
    assert_eq!(status, PICKCUBE_OK);
    assert_eq!(snap.mode, PICKCUBE_SNAP_ENDPOINT);
}

#[test]
fn snaps_through_the_c_functions_equal_the_rust_api() {
    use crate::snap::{SnapContext, SnapDesc};
    let f = Fixture::new();
    let mut scene = crate::Scene::new();
    let mesh = scene
        .add_mesh(&crate::MeshDesc::new(
            crate::Positions::packed_f32(&QUAD),
            &QUAD_TRIANGLES,
        ))
        .expect("a valid mesh");
    scene
        .add_object(mesh, glam::DAffine3::IDENTITY, 7)
        .expect("a valid object");
    let snapshot = scene.commit();
    let mut cursor = crate::Cursor::new(crate::PickRequest::default()).expect("valid settings");
    let mut ctx = SnapContext::new();
    let rust_desc = SnapDesc {
        tolerance: 0.1,
        ..SnapDesc::default()
    };
    let mut desc = pickcube_snap_desc_default();
    desc.tolerance = 0.1;
    for &(x, y, z) in &[
        (0.97, 0.96, 0.02),
        (0.53, 0.03, 0.0),
        (0.52, 0.47, 0.03),
        (0.3, 0.6, 0.0),
        (3., 3., 3.),
    ] {
        let mut c_snap = PickcubeSnap::default();
        let position = PickcubeVec3d { x, y, z };
        // SAFETY: live handles, valid inputs and output.
        let status =
            unsafe { pickcube_cursor_snap(f.cursor, f.scene, position, &desc, &mut c_snap) };
        assert_eq!(status, PICKCUBE_OK);
        let rust = cursor
            .snap(&snapshot, glam::DVec3::new(x, y, z), &rust_desc, &mut ctx)
            .expect("a valid snap");
        match rust {
            None => assert_eq!(c_snap, PickcubeSnap::default()),
            Some(s) => {
                assert_eq!(c_snap.mode, s.mode as u32);
                assert_eq!(c_snap.point, super::cursor::vec3(s.point));
                assert_eq!(c_snap.distance, s.distance);
                assert_eq!(c_snap.rule, s.rule as u32);
                assert_eq!(c_snap.index, s.index);
                assert_eq!(c_snap.candidate_count, s.candidate_count);
                assert_eq!(c_snap.hit_count as usize, s.hits.iter().flatten().count());
            }
        }
    }
}
