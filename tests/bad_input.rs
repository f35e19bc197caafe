//! One test per bad-input class (DESIGN.md section 4): the error kind, a message naming what and
//! where, and nothing already in the scene lost or changed.

mod common;

use common::*;
use glam::{DAffine3, DQuat, DVec3};
use pickcube::{
    Cursor, ErrorKind, MeshDesc, ObjectId, PickRequest, Polylines, Positions, Ray, Scene,
};

/// A scene with one unit box and a probe that must keep answering the same.
fn scene_with_box() -> (Scene, ObjectId, impl Fn(&Scene) -> Option<pickcube::Hit>) {
    let mut scene = Scene::new();
    let b = box_mesh(DVec3::ZERO, DVec3::ONE);
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    let obj = scene.add_object(mesh, DAffine3::IDENTITY, 5).unwrap();
    scene.commit();
    let probe = |scene: &Scene| {
        let mut c = Cursor::new(PickRequest {
            pick_distance: 0.1,
            ..PickRequest::default()
        })
        .unwrap();
        c.pick(&scene.snapshot(), DVec3::new(0.98, 0.97, 1.01))
            .unwrap()
    };
    (scene, obj, probe)
}

fn expect_err(result: pickcube::Result<impl std::fmt::Debug>, kind: ErrorKind, needles: &[&str]) {
    let err = result.expect_err("must fail");
    assert_eq!(err.kind(), kind, "{err}");
    for needle in needles {
        assert!(
            err.message().contains(needle),
            "message {:?} lacks {:?}",
            err.message(),
            needle
        );
    }
}

#[test]
fn bad_meshes_are_rejected_and_change_nothing() {
    let (mut scene, _, probe) = scene_with_box();
    let before = probe(&scene).expect("the box corner");
    let pos = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    // Index count not a multiple of 3.
    expect_err(
        scene.add_mesh(&MeshDesc::new(Positions::packed_f32(&pos), &[0, 1])),
        ErrorKind::InvalidArgument,
        &["multiple of 3", "2"],
    );
    // Out-of-range index: names the array index, triangle, corner, value and limit.
    expect_err(
        scene.add_mesh(&MeshDesc::new(
            Positions::packed_f32(&pos),
            &[0, 1, 2, 0, 2, 7],
        )),
        ErrorKind::InvalidArgument,
        &["triangles[5] = 7", "triangle 1, corner 2", "vertex count 3"],
    );
    // NaN and infinite coordinates.
    let nan = [0.0f32, 0.0, 0.0, 1.0, f32::NAN, 0.0, 0.0, 1.0, 0.0];
    expect_err(
        scene.add_mesh(&MeshDesc::new(Positions::packed_f32(&nan), &[0, 1, 2])),
        ErrorKind::InvalidArgument,
        &["positions[1]", "NaN"],
    );
    let inf = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, f64::INFINITY];
    expect_err(
        scene.add_mesh(&MeshDesc::new(Positions::packed_f64(&inf), &[0, 1, 2])),
        ErrorKind::InvalidArgument,
        &["positions[2]", "inf"],
    );
    // Absurdly large coordinates.
    let huge = [0.0, 0.0, 0.0, 1e20, 0.0, 0.0, 0.0, 1.0, 0.0];
    expect_err(
        scene.add_mesh(&MeshDesc::new(Positions::packed_f64(&huge), &[0, 1, 2])),
        ErrorKind::InvalidArgument,
        &["positions[1]", "limit"],
    );
    // Bad stride and a buffer too short for count × stride.
    let desc = MeshDesc::new(
        Positions::F32 {
            data: &pos,
            stride: 2,
            count: 3,
        },
        &[0, 1, 2],
    );
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["stride = 2"],
    );
    let desc = MeshDesc::new(
        Positions::F32 {
            data: &pos,
            stride: 4,
            count: 3,
        },
        &[0, 1, 2],
    );
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["holds 9 elements", "need 11"],
    );
    // Face ids of the wrong length.
    let desc = MeshDesc::new(Positions::packed_f32(&pos), &[0, 1, 2]).with_face_ids(&[0, 1]);
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["face_ids count = 2", "triangle count 1"],
    );
    // Malformed polylines.
    let desc = MeshDesc::new(Positions::packed_f32(&pos), &[]).with_edges(Polylines {
        offsets: &[0, 1],
        indices: &[0],
    });
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["edge 0", "at least 2 points"],
    );
    let desc = MeshDesc::new(Positions::packed_f32(&pos), &[]).with_edges(Polylines {
        offsets: &[0, 2],
        indices: &[0, 9],
    });
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["edge_indices[1] = 9"],
    );
    let desc = MeshDesc::new(Positions::packed_f32(&pos), &[]).with_edges(Polylines {
        offsets: &[1, 3],
        indices: &[0, 1, 2],
    });
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["edge_offsets[0] = 1"],
    );
    // Explicit vertices out of range; feature angle out of range.
    let desc = MeshDesc::new(Positions::packed_f32(&pos), &[]).with_vertices(&[3]);
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["vertices[0] = 3"],
    );
    let desc = MeshDesc::new(Positions::packed_f32(&pos), &[]).with_feature_angle(f64::NAN);
    expect_err(
        scene.add_mesh(&desc),
        ErrorKind::InvalidArgument,
        &["feature_angle_degrees"],
    );
    assert_eq!(probe(&scene), Some(before));
    // Empty meshes and degenerate triangles are valid.
    assert!(
        scene
            .add_mesh(&MeshDesc::new(Positions::packed_f32(&[]), &[]))
            .is_ok()
    );
    assert!(
        scene
            .add_mesh(&MeshDesc::new(
                Positions::packed_f32(&pos),
                &[0, 0, 1, 0, 1, 1]
            ))
            .is_ok()
    );
}

#[test]
fn bad_transforms_are_rejected_and_the_object_keeps_its_place() {
    let (mut scene, obj, probe) = scene_with_box();
    let before = probe(&scene).expect("the box corner");
    let singular = DAffine3::from_scale(DVec3::new(1.0, 0.0, 1.0));
    expect_err(
        scene.set_transform(obj, singular),
        ErrorKind::InvalidArgument,
        &["singular"],
    );
    let mut nan = DAffine3::IDENTITY;
    nan.matrix3.y_axis.z = f64::NAN;
    expect_err(
        scene.set_transform(obj, nan),
        ErrorKind::InvalidArgument,
        &["column 1, row 2", "NaN"],
    );
    let far = DAffine3::from_translation(DVec3::new(0.0, 2e15, 0.0));
    expect_err(
        scene.set_transform(obj, far),
        ErrorKind::InvalidArgument,
        &["translation"],
    );
    let mesh = scene.snapshot().object(obj).unwrap().mesh_id();
    expect_err(
        scene.add_object(mesh, singular, 0),
        ErrorKind::InvalidArgument,
        &["add_object", "singular"],
    );
    assert_eq!(scene.object_count(), 1);
    scene.commit();
    assert_eq!(probe(&scene), Some(before));
}

#[test]
fn stale_foreign_and_wrong_kind_ids_are_handle_errors() {
    let (mut scene, obj, probe) = scene_with_box();
    let before = probe(&scene).expect("the box corner");
    let mesh = scene.snapshot().object(obj).unwrap().mesh_id();
    let (mut other, other_obj, _) = scene_with_box();
    expect_err(
        scene.set_mask(other_obj, 0),
        ErrorKind::InvalidHandle,
        &["another scene"],
    );
    expect_err(
        scene.set_mask(ObjectId::from_raw(0), 0),
        ErrorKind::InvalidHandle,
        &["is 0"],
    );
    expect_err(
        scene.set_mask(ObjectId::from_raw(mesh.to_raw()), 0),
        ErrorKind::InvalidHandle,
        &["mesh id, not an object id"],
    );
    let temp = scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    scene.remove_object(temp).unwrap();
    expect_err(
        scene.remove_object(temp),
        ErrorKind::InvalidHandle,
        &["stale"],
    );
    // The slot is reused by the next object, but the old id stays stale.
    let reused = scene
        .add_object(mesh, DAffine3::from_translation(DVec3::splat(9.0)), 0)
        .unwrap();
    assert_ne!(reused, temp);
    expect_err(
        scene.set_transform(temp, DAffine3::IDENTITY),
        ErrorKind::InvalidHandle,
        &["stale"],
    );
    scene.remove_object(reused).unwrap();
    // A removed mesh id cannot add objects; its objects keep their geometry.
    scene.remove_mesh(mesh).unwrap();
    expect_err(
        scene.add_object(mesh, DAffine3::IDENTITY, 0),
        ErrorKind::InvalidHandle,
        &["mesh", "stale"],
    );
    other.commit();
    scene.commit();
    assert_eq!(probe(&scene), Some(before));
}

#[test]
fn bad_query_arguments_are_rejected() {
    let (scene, _, _) = scene_with_box();
    let snap = scene.snapshot();
    expect_err(
        Cursor::new(PickRequest {
            pick_distance: -1.0,
            ..PickRequest::default()
        }),
        ErrorKind::InvalidArgument,
        &["pick_distance = -1"],
    );
    expect_err(
        Cursor::new(PickRequest {
            pick_distance: f64::NAN,
            ..PickRequest::default()
        }),
        ErrorKind::InvalidArgument,
        &["pick_distance = NaN"],
    );
    expect_err(
        Cursor::new(PickRequest {
            orientation: DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
            ..PickRequest::default()
        }),
        ErrorKind::InvalidArgument,
        &["orientation"],
    );
    expect_err(
        pickcube::EntityFilter::from_bits(0x30),
        ErrorKind::InvalidArgument,
        &["unknown bits 0x30"],
    );
    let mut c = Cursor::new(PickRequest::default()).unwrap();
    expect_err(
        c.pick(&snap, DVec3::new(f64::NAN, 0.0, 0.0)),
        ErrorKind::InvalidArgument,
        &["position", "NaN"],
    );
    expect_err(
        c.pick_ray(&snap, &Ray::new(DVec3::ZERO, DVec3::ZERO)),
        ErrorKind::InvalidArgument,
        &["direction"],
    );
    let mut r = Ray::new(DVec3::ZERO, DVec3::X);
    r.max_distance = 0.0;
    expect_err(
        c.pick_ray(&snap, &r),
        ErrorKind::InvalidArgument,
        &["max_distance"],
    );
    // A rejected setting keeps the old one.
    let old = *c.request();
    assert!(
        c.set_request(PickRequest {
            pick_distance: -2.0,
            ..old
        })
        .is_err()
    );
    assert_eq!(*c.request(), old);
}
