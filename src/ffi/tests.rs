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
