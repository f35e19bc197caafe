//! Named cases: the paper's figures, topology derivation, transforms, dynamic objects, ray picks.

mod common;

use common::*;
use glam::{DAffine3, DQuat, DVec3};
use pickcube::{
    Cursor, EntityFilter, EntityKind, MeshDesc, PickRequest, Polylines, Positions, Priority, Ray,
    RegionShape, Scene,
};

fn square() -> (Vec<f32>, Vec<u32>) {
    (
        vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0],
        vec![0, 1, 2, 0, 2, 3],
    )
}

/// The unit square as one object at the identity, committed.
fn square_snapshot() -> std::sync::Arc<pickcube::Snapshot> {
    let (p, t) = square();
    let mut scene = Scene::new();
    let mesh = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f32(&p), &t))
        .unwrap();
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    scene.commit()
}

fn cursor(h: f64) -> Cursor {
    Cursor::new(PickRequest {
        pick_distance: h,
        ..PickRequest::default()
    })
    .expect("valid request")
}

#[test]
fn vertex_inside_the_cube_beats_a_nearer_edge_point() {
    let snap = square_snapshot();
    let mut c = cursor(0.15);
    // The edge y = 0 is 0.02 away, the corner (1, 0) about 0.10: the vertex wins.
    let hit = c.pick(&snap, DVec3::new(0.9, 0.02, 0.05)).unwrap().unwrap();
    assert_eq!((hit.kind, hit.element), (EntityKind::Vertex, 1));
    assert!((hit.distance - (0.01f64 + 0.0004 + 0.0025).sqrt()).abs() < 1e-12);
    // Nearest priority takes the closest entity: the face, 0.05 below the cursor.
    c.set_request(PickRequest {
        pick_distance: 0.15,
        priority: Priority::Nearest,
        ..PickRequest::default()
    })
    .unwrap();
    let hit = c.pick(&snap, DVec3::new(0.9, 0.02, 0.05)).unwrap().unwrap();
    assert_eq!(hit.kind, EntityKind::Face);
    assert!((hit.distance - 0.05).abs() < 1e-12);
    assert!((hit.normal - DVec3::Z).length() < 1e-12);
}

#[test]
fn of_two_vertices_in_the_cube_the_nearer_wins() {
    let snap = square_snapshot();
    let mut c = cursor(0.8);
    let hit = c.pick(&snap, DVec3::new(0.45, 0.2, 0.0)).unwrap().unwrap();
    assert_eq!((hit.kind, hit.element), (EntityKind::Vertex, 0));
    let hit = c.pick(&snap, DVec3::new(0.55, 0.2, 0.0)).unwrap().unwrap();
    assert_eq!((hit.kind, hit.element), (EntityKind::Vertex, 1));
}

#[test]
fn the_filter_removes_kinds() {
    let snap = square_snapshot();
    let at = DVec3::new(0.95, 0.03, 0.01);
    let kinds = |filter| {
        let mut c = Cursor::new(PickRequest {
            pick_distance: 0.1,
            filter,
            ..PickRequest::default()
        })
        .unwrap();
        c.pick(&snap, at).unwrap().map(|h| h.kind)
    };
    assert_eq!(kinds(EntityFilter::ALL), Some(EntityKind::Vertex));
    assert_eq!(
        kinds(EntityFilter::EDGE | EntityFilter::FACE),
        Some(EntityKind::Edge)
    );
    assert_eq!(kinds(EntityFilter::FACE), Some(EntityKind::Face));
    assert_eq!(kinds(EntityFilter::NONE), None);
}

#[test]
fn inside_check_on_a_closed_box_and_an_open_one() {
    let closed = box_mesh(DVec3::splat(-1.0), DVec3::splat(1.0));
    let mut open = closed.clone();
    open.triangles.truncate(30);
    let mut scene = Scene::new();
    let closed_mesh = scene.add_mesh(&closed.desc()).unwrap();
    let open_mesh = scene.add_mesh(&open.desc()).unwrap();
    assert!(scene.mesh(closed_mesh).unwrap().is_closed());
    assert!(!scene.mesh(open_mesh).unwrap().is_closed());
    let a = scene
        .add_object(closed_mesh, DAffine3::IDENTITY, 1)
        .unwrap();
    scene
        .add_object(
            open_mesh,
            DAffine3::from_translation(DVec3::new(5.0, 0.0, 0.0)),
            2,
        )
        .unwrap();
    let snap = scene.commit();
    let mut c = cursor(0.1);
    let hit = c
        .pick(&snap, DVec3::new(0.2, -0.3, 0.1))
        .unwrap()
        .expect("inside the closed box");
    assert_eq!((hit.kind, hit.object), (EntityKind::Interior, a));
    assert!(
        (hit.distance - 0.7).abs() < 1e-12,
        "depth below the nearest face (y = -1)"
    );
    assert!((hit.normal - DVec3::NEG_Y).length() < 1e-12);
    assert_eq!(
        c.pick(&snap, DVec3::new(5.2, -0.3, 0.1)).unwrap(),
        None,
        "open boxes have no inside"
    );
    assert_eq!(
        c.pick(&snap, DVec3::new(2.5, 0.0, 0.0)).unwrap(),
        None,
        "outside both"
    );
    // Without INTERIOR in the filter the inside check does not run.
    c.set_request(PickRequest {
        pick_distance: 0.1,
        filter: EntityFilter::VERTEX | EntityFilter::EDGE | EntityFilter::FACE,
        ..PickRequest::default()
    })
    .unwrap();
    assert_eq!(c.pick(&snap, DVec3::new(0.2, -0.3, 0.1)).unwrap(), None);
}

#[test]
fn cube_and_sphere_differ_at_the_corners() {
    let mut scene = Scene::new();
    let pts = [0.9f32, 0.9, 0.9];
    let mesh = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f32(&pts), &[]))
        .unwrap();
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snap = scene.commit();
    let mut cube = cursor(1.0);
    assert_eq!(
        cube.pick(&snap, DVec3::ZERO).unwrap().map(|h| h.kind),
        Some(EntityKind::Vertex)
    );
    let mut sphere = Cursor::new(PickRequest {
        pick_distance: 1.0,
        shape: RegionShape::Sphere,
        ..PickRequest::default()
    })
    .unwrap();
    assert_eq!(
        sphere.pick(&snap, DVec3::ZERO).unwrap(),
        None,
        "|(0.9, 0.9, 0.9)| = 1.56 > 1"
    );
    // An oriented cube turned 45° about z no longer reaches (0.9, 0.9, 0.9).
    let mut turned = Cursor::new(PickRequest {
        pick_distance: 1.0,
        orientation: DQuat::from_rotation_z(std::f64::consts::FRAC_PI_4),
        ..PickRequest::default()
    })
    .unwrap();
    assert_eq!(
        turned.pick(&snap, DVec3::ZERO).unwrap(),
        None,
        "rotated x' = 1.27 > 1"
    );
}

#[test]
fn derived_topology_of_common_shapes() {
    let mut scene = Scene::new();
    let (p, t) = square();
    let quad = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f32(&p), &t))
        .unwrap();
    let quad = scene.mesh(quad).unwrap();
    assert_eq!(
        (quad.face_count(), quad.edge_count(), quad.vertex_count()),
        (1, 4, 4)
    );
    let b = box_mesh(DVec3::ZERO, DVec3::ONE);
    let id = scene.add_mesh(&b.desc()).unwrap();
    let m = scene.mesh(id).unwrap();
    assert_eq!(
        (m.face_count(), m.edge_count(), m.vertex_count()),
        (6, 12, 8)
    );
    assert!(m.is_closed());
    // A box with split vertices per face (as STL files have) still welds into one solid.
    let mut split = MeshData::default();
    for k in 0..12 {
        for c in 0..3 {
            let v = b.triangles[3 * k + c] as usize;
            split
                .positions
                .extend_from_slice(&b.positions[3 * v..3 * v + 3]);
            split.triangles.push((3 * k + c) as u32);
        }
    }
    let id = scene.add_mesh(&split.desc()).unwrap();
    let m = scene.mesh(id).unwrap();
    assert_eq!(
        (m.face_count(), m.edge_count(), m.vertex_count()),
        (6, 12, 8)
    );
    assert!(m.is_closed());
    // Explicit faces: the whole box as one face gives no face-boundary edges, only the feature
    // edges (all 12 are 90° corners).
    let ids = vec![0u32; 12];
    let id = scene.add_mesh(&b.desc().with_face_ids(&ids)).unwrap();
    assert_eq!(scene.mesh(id).unwrap().face_count(), 1);
    // A smooth surface below the feature angle has no edges inside, only its boundary.
    let mut rng = Rng::new(1);
    let mut g = grid_mesh(&mut rng);
    for z in g.positions.iter_mut().skip(2).step_by(3) {
        *z = 0.0;
    }
    let id = scene.add_mesh(&g.desc()).unwrap();
    let m = scene.mesh(id).unwrap();
    assert_eq!(
        (m.face_count(), m.edge_count(), m.vertex_count()),
        (1, 4, 4),
        "a flat grid is one face"
    );
    // A point cloud: every point is a vertex. A wire: explicit polylines, end points are vertices.
    let cloud = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0];
    let id = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f32(&cloud), &[]))
        .unwrap();
    assert_eq!(scene.mesh(id).unwrap().vertex_count(), 3);
    let offsets = [0u32, 3];
    let indices = [0u32, 1, 2];
    let desc = MeshDesc::new(Positions::packed_f32(&cloud), &[]).with_edges(Polylines {
        offsets: &offsets,
        indices: &indices,
    });
    let id = scene.add_mesh(&desc).unwrap();
    let m = scene.mesh(id).unwrap();
    assert_eq!((m.edge_count(), m.vertex_count()), (1, 2));
}

#[test]
fn results_are_exact_under_non_uniform_scale_and_mirroring() {
    let (p, t) = square();
    let mut scene = Scene::new();
    let mesh = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f32(&p), &t))
        .unwrap();
    // Stretched 10× along x, mirrored in y, lifted to z = 3.
    let transform = DAffine3::from_scale_rotation_translation(
        DVec3::new(10.0, -1.0, 1.0),
        DQuat::IDENTITY,
        DVec3::new(0.0, 0.0, 3.0),
    );
    let obj = scene.add_object(mesh, transform, 9).unwrap();
    let snap = scene.commit();
    let mut c = Cursor::new(PickRequest {
        pick_distance: 0.5,
        filter: EntityFilter::EDGE,
        ..PickRequest::default()
    })
    .unwrap();
    // The world square spans x ∈ [0, 10], y ∈ [-1, 0]. From (4, 0.3, 3) the nearest edge point
    // is (4, 0, 3) at 0.3 (a local-space projection would give a different point).
    let hit = c.pick(&snap, DVec3::new(4.0, 0.3, 3.0)).unwrap().unwrap();
    assert_eq!(
        (hit.kind, hit.object, hit.user_data),
        (EntityKind::Edge, obj, 9)
    );
    assert!((hit.distance - 0.3).abs() < 1e-12);
    assert!(hit.point.distance(DVec3::new(4.0, 0.0, 3.0)) < 1e-12);
    assert!(
        (hit.edge_parameter - 0.4).abs() < 1e-12,
        "edge parameter is affine invariant"
    );
    // Face normal under the mirror still follows the winding of the mirrored surface.
    c.set_request(PickRequest {
        pick_distance: 0.5,
        filter: EntityFilter::FACE,
        ..PickRequest::default()
    })
    .unwrap();
    let hit = c.pick(&snap, DVec3::new(4.0, -0.5, 3.2)).unwrap().unwrap();
    assert!((hit.distance - 0.2).abs() < 1e-12);
    assert!((hit.normal.z.abs() - 1.0).abs() < 1e-12);
}

#[test]
fn moving_objects_update_picks_and_old_snapshots_stay_intact() {
    let b = box_mesh(DVec3::splat(-0.5), DVec3::splat(0.5));
    let mut scene = Scene::new();
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    let objects: Vec<_> = (0..50)
        .map(|i| {
            scene
                .add_object(
                    mesh,
                    DAffine3::from_translation(DVec3::new(i as f64 * 2.0, 0.0, 0.0)),
                    i,
                )
                .unwrap()
        })
        .collect();
    let before = scene.commit();
    scene
        .set_transform(
            objects[7],
            DAffine3::from_translation(DVec3::new(0.0, 10.0, 0.0)),
        )
        .unwrap();
    scene.remove_object(objects[8]).unwrap();
    scene.set_mask(objects[9], 0).unwrap();
    let after = scene.commit();
    let mut c = cursor(0.05);
    let at = DVec3::new(14.5, 0.5, 0.5); // a corner of object 7 before it moved
    assert_eq!(
        c.pick(&before, at).unwrap().map(|h| h.object),
        Some(objects[7])
    );
    assert_eq!(c.pick(&after, at).unwrap(), None);
    assert_eq!(
        c.pick(&after, DVec3::new(0.5, 10.5, 0.5))
            .unwrap()
            .map(|h| h.object),
        Some(objects[7])
    );
    assert_eq!(
        c.pick(&after, DVec3::new(16.5, 0.5, 0.5)).unwrap(),
        None,
        "removed"
    );
    assert_eq!(
        c.pick(&after, DVec3::new(18.5, 0.5, 0.5)).unwrap(),
        None,
        "hidden"
    );
    assert_eq!(
        c.pick(&before, DVec3::new(18.5, 0.5, 0.5))
            .unwrap()
            .map(|h| h.object),
        Some(objects[9])
    );
    assert_eq!(c.stats().picks, 6);
}

#[test]
fn ray_picks_place_the_cube_at_the_first_surface() {
    let b = box_mesh(DVec3::splat(-1.0), DVec3::splat(1.0));
    let mut scene = Scene::new();
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    let near = scene.add_object(mesh, DAffine3::IDENTITY, 1).unwrap();
    let far = scene
        .add_object(
            mesh,
            DAffine3::from_translation(DVec3::new(0.0, 0.0, -5.0)),
            2,
        )
        .unwrap();
    let snap = scene.commit();
    let mut c = cursor(0.1);
    // Straight down onto the middle of the top face of the near box: a face hit.
    let hit = c
        .pick_ray(
            &snap,
            &Ray::new(DVec3::new(0.2, 0.3, 10.0), DVec3::new(0.0, 0.0, -1.0)),
        )
        .unwrap()
        .unwrap();
    assert_eq!((hit.kind, hit.object), (EntityKind::Face, near));
    assert!(hit.point.distance(DVec3::new(0.2, 0.3, 1.0)) < 1e-12);
    // Near the top face's corner: the vertex wins.
    let hit = c
        .pick_ray(
            &snap,
            &Ray::new(DVec3::new(0.95, 0.96, 10.0), DVec3::new(0.0, 0.0, -1.0)),
        )
        .unwrap()
        .unwrap();
    assert_eq!((hit.kind, hit.object), (EntityKind::Vertex, near));
    // A ray that starts between the boxes sees only the far one.
    let hit = c
        .pick_ray(
            &snap,
            &Ray::new(DVec3::new(0.2, 0.3, -2.0), DVec3::new(0.0, 0.0, -1.0)),
        )
        .unwrap()
        .unwrap();
    assert_eq!(hit.object, far);
    // A distance limit stops short of it.
    let mut ray = Ray::new(DVec3::new(0.2, 0.3, -2.0), DVec3::new(0.0, 0.0, -1.0));
    ray.max_distance = 1.5;
    assert_eq!(c.pick_ray(&snap, &ray).unwrap(), None);
}

#[test]
fn a_ray_that_misses_every_surface_still_picks_wires_and_points() {
    let pts = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 3.0, 3.0, 0.0];
    let offsets = [0u32, 2];
    let indices = [0u32, 1];
    let mut scene = Scene::new();
    let desc = MeshDesc::new(Positions::packed_f32(&pts), &[]).with_edges(Polylines {
        offsets: &offsets,
        indices: &indices,
    });
    let mesh = scene.add_mesh(&desc).unwrap();
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snap = scene.commit();
    let mut c = cursor(0.1);
    // Passing 0.05 above the middle of the wire.
    let hit = c
        .pick_ray(
            &snap,
            &Ray::new(DVec3::new(0.5, 0.05, 5.0), DVec3::new(0.0, 0.0, -1.0)),
        )
        .unwrap()
        .unwrap();
    assert_eq!((hit.kind, hit.element), (EntityKind::Edge, 0));
    assert!((hit.distance - 0.05).abs() < 1e-12);
    assert!((hit.edge_parameter - 0.5).abs() < 1e-12);
    // Near the isolated point (3, 3, 0).
    let hit = c
        .pick_ray(
            &snap,
            &Ray::new(DVec3::new(3.02, 3.0, 5.0), DVec3::new(0.0, 0.0, -1.0)),
        )
        .unwrap()
        .unwrap();
    assert_eq!((hit.kind, hit.element), (EntityKind::Vertex, 2));
    assert_eq!(
        c.pick_ray(
            &snap,
            &Ray::new(DVec3::new(2.0, 1.0, 5.0), DVec3::new(0.0, 0.0, -1.0))
        )
        .unwrap(),
        None
    );
}

#[test]
fn pick_all_lists_every_candidate_in_ranking_order() {
    let snap = square_snapshot();
    let mut c = cursor(0.2);
    let mut all = Vec::new();
    c.pick_all(&snap, DVec3::new(0.9, 0.1, 0.0), &mut all)
        .unwrap();
    let kinds: Vec<_> = all.iter().map(|h| (h.kind, h.element)).collect();
    // Vertex (1,0); edges y=0 and x=1 (equal distance 0.1, ordered by edge id); the face.
    assert_eq!(kinds.len(), 4, "{all:?}");
    assert_eq!(kinds[0], (EntityKind::Vertex, 1));
    assert_eq!(
        (kinds[1].0, kinds[2].0, kinds[3].0),
        (EntityKind::Edge, EntityKind::Edge, EntityKind::Face)
    );
    assert!(kinds[1].1 < kinds[2].1);
}
