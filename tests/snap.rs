//! Snapping: CAD-like fixtures with the expected snap per cursor position and mode (including
//! the FreeCAD report cases), and property tests against the brute-force snap oracle.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use glam::{DAffine3, DMat4, DQuat, DVec2, DVec3, DVec4};
use pickcube::snap::{
    SnapCamera, SnapContext, SnapDesc, SnapGuide, SnapMode, SnapModes, SnapPriority, SnapRule,
    ToleranceUnit, WorkingPlane, snap_brute_force, snap_candidates,
};
use pickcube::{
    Cursor, EdgeCircle, EntityKind, ErrorKind, MeshDesc, MeshId, ObjectId, PickRequest, Polylines,
    Positions, Ray, Scene, Snap, Snapshot,
};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Fixtures

fn flat(points: &[DVec3]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

/// Polylines from lists of point indices.
fn polylines(lines: &[Vec<u32>]) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32];
    let mut indices = Vec::new();
    for l in lines {
        indices.extend_from_slice(l);
        offsets.push(indices.len() as u32);
    }
    (offsets, indices)
}

fn add_mesh(
    scene: &mut Scene,
    points: &[DVec3],
    triangles: &[u32],
    edges: Option<&[Vec<u32>]>,
) -> MeshId {
    let data = flat(points);
    let desc = MeshDesc::new(Positions::packed_f64(&data), triangles);
    match edges {
        Some(lines) => {
            let (offsets, indices) = polylines(lines);
            scene
                .add_mesh(&desc.with_edges(Polylines {
                    offsets: &offsets,
                    indices: &indices,
                }))
                .expect("valid mesh")
        }
        None => scene.add_mesh(&desc).expect("valid mesh"),
    }
}

/// A 10 × 10 × 2 plate with a round through hole of radius 2 at (5, 5), `n` segments
/// (a multiple of 8 so the outer corners are vertices). Closed solid, derived topology.
fn plate_with_hole(n: usize) -> (Vec<DVec3>, Vec<u32>) {
    assert!(n % 8 == 0);
    let c = DVec2::new(5.0, 5.0);
    let mut pts = Vec::new();
    for z in [0.0, 2.0] {
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            let d = DVec2::new(a.cos(), a.sin());
            pts.push((c + d * 2.0).extend(z));
            // Outer square point on the same ray: scale so that max(|x|, |y|) = 5.
            let s = 5.0 / d.x.abs().max(d.y.abs());
            pts.push((c + d * s).extend(z));
        }
    }
    let inner = |z: usize, i: usize| (z * 2 * n + 2 * (i % n)) as u32;
    let outer = |z: usize, i: usize| (z * 2 * n + 2 * (i % n) + 1) as u32;
    let mut tris = Vec::new();
    for i in 0..n {
        let j = i + 1;
        // Top (z = 2, normal +z) and bottom (normal -z) annulus quads.
        tris.extend([inner(1, i), outer(1, i), outer(1, j)]);
        tris.extend([inner(1, i), outer(1, j), inner(1, j)]);
        tris.extend([inner(0, i), outer(0, j), outer(0, i)]);
        tris.extend([inner(0, i), inner(0, j), outer(0, j)]);
        // Outer wall (normal outward) and hole wall (normal towards the axis).
        tris.extend([outer(0, i), outer(0, j), outer(1, j)]);
        tris.extend([outer(0, i), outer(1, j), outer(1, i)]);
        tris.extend([inner(0, i), inner(1, j), inner(0, j)]);
        tris.extend([inner(0, i), inner(1, i), inner(1, j)]);
    }
    (pts, tris)
}

/// A flat L profile in z = 0: (0,0) (4,0) (4,1) (1,1) (1,4) (0,4).
fn l_profile() -> (Vec<DVec3>, Vec<u32>) {
    let pts = [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 1.0),
        (1.0, 1.0),
        (1.0, 4.0),
        (0.0, 4.0),
    ]
    .map(|(x, y)| DVec3::new(x, y, 0.0))
    .to_vec();
    (pts, vec![0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5])
}

/// A closed cylinder of radius 1 from z = 0 to z = 2 around the z axis, `n` segments, caps
/// fanned from a rim vertex (no centre vertex). Returns points, triangles and the CAD
/// exporter's edges (top circle, bottom circle, seam).
fn cylinder(n: usize) -> (Vec<DVec3>, Vec<u32>, Vec<Vec<u32>>) {
    let mut pts = Vec::new();
    for z in [0.0, 2.0] {
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            pts.push(DVec3::new(a.cos(), a.sin(), z));
        }
    }
    let b = |i: usize| (i % n) as u32;
    let t = |i: usize| (n + i % n) as u32;
    let mut tris = Vec::new();
    for i in 0..n {
        tris.extend([b(i), b(i + 1), t(i + 1)]);
        tris.extend([b(i), t(i + 1), t(i)]);
    }
    for i in 1..n - 1 {
        tris.extend([t(0), t(i), t(i + 1)]);
        tris.extend([b(0), b(i + 1), b(i)]);
    }
    let top: Vec<u32> = (0..=n).map(t).collect();
    let bottom: Vec<u32> = (0..=n).map(b).collect();
    (pts, tris, vec![top, bottom, vec![b(0), t(0)]])
}

/// A 2D sketch in z = 0 (no triangles): a zigzag polyline (0,0) (2,0) (2,2) (4,2), a
/// vertical line x = 1.5 from y = -1 to y = 3 crossing it, and a 90° arc of radius 2 around
/// (10, 0) in three segments.
fn sketch() -> (Vec<DVec3>, Vec<Vec<u32>>) {
    let mut pts = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(2.0, 2.0, 0.0),
        DVec3::new(4.0, 2.0, 0.0),
        DVec3::new(1.5, -1.0, 0.0),
        DVec3::new(1.5, 3.0, 0.0),
    ];
    for k in 0..=3 {
        let a = PI / 2.0 * k as f64 / 3.0;
        pts.push(DVec3::new(10.0 + 2.0 * a.cos(), 2.0 * a.sin(), 0.0));
    }
    (pts, vec![vec![0, 1, 2, 3], vec![4, 5], vec![6, 7, 8, 9]])
}

/// Right-handed view matrix (OpenGL convention).
fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let f = (target - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    DMat4::from_cols(
        DVec4::new(s.x, u.x, -f.x, 0.0),
        DVec4::new(s.y, u.y, -f.y, 0.0),
        DVec4::new(s.z, u.z, -f.z, 0.0),
        DVec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// OpenGL perspective projection.
fn perspective_gl(fovy: f64, aspect: f64, near: f64, far: f64) -> DMat4 {
    let f = 1.0 / (fovy * 0.5).tan();
    DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
        DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
    )
}

/// OpenGL orthographic projection.
fn ortho_gl(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> DMat4 {
    DMat4::from_cols(
        DVec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
        DVec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
        DVec4::new(0.0, 0.0, -2.0 / (f - n), 0.0),
        DVec4::new(
            -(r + l) / (r - l),
            -(t + b) / (t - b),
            -(f + n) / (f - n),
            1.0,
        ),
    )
}

fn world_desc(modes: SnapModes, tolerance: f64) -> SnapDesc {
    SnapDesc {
        modes,
        tolerance,
        ..SnapDesc::default()
    }
}

fn cursor() -> Cursor {
    Cursor::new(PickRequest::default()).expect("cursor")
}

fn snap_at(snapshot: &Snapshot, desc: &SnapDesc, p: DVec3, ctx: &mut SnapContext) -> Option<Snap> {
    cursor().snap(snapshot, p, desc, ctx).expect("valid snap")
}

fn assert_close(a: DVec3, b: DVec3, tol: f64) {
    assert!(
        a.distance(b) <= tol,
        "{a} differs from {b} by {}",
        a.distance(b)
    );
}

fn modes(list: &[SnapMode]) -> SnapModes {
    list.iter()
        .fold(SnapModes::NONE, |m, &x| m | SnapModes::from(x))
}

// ---------------------------------------------------------------------------------------------
// Box with a hole

#[test]
fn plate_with_hole_snaps_to_hole_centre_corner_and_edge_midpoint() {
    let (pts, tris) = plate_with_hole(16);
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &tris, None);
    scene.add_object(mesh, DAffine3::IDENTITY, 7).unwrap();
    let snapshot = scene.commit();
    let mut ctx = SnapContext::new();
    let desc = world_desc(SnapModes::ALL, 0.3);

    // Near the hole's centre on the top: CENTER (circle centre, or the annulus centroid, at
    // the same point); nothing else is within the tolerance.
    let s = snap_at(&snapshot, &desc, DVec3::new(5.1, 4.95, 2.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Center);
    assert_close(s.point, DVec3::new(5.0, 5.0, 2.0), 1e-5);

    // Only circle centres: the top circle wins, with its guide circle.
    let mut ctx = SnapContext::new();
    let center_only = world_desc(modes(&[SnapMode::Center]), 0.3);
    let mut out = Vec::new();
    snap_candidates(
        &snapshot,
        &center_only,
        DVec3::new(5.1, 4.95, 2.0),
        &mut ctx,
        &mut Default::default(),
        &mut out,
    )
    .unwrap();
    let circle = out
        .iter()
        .find(|c| c.hits[0].unwrap().kind == EntityKind::Edge)
        .expect("the hole's top circle is recognised");
    match circle.guide {
        SnapGuide::Circle {
            centre,
            normal,
            radius,
        } => {
            assert_close(centre, DVec3::new(5.0, 5.0, 2.0), 1e-5);
            assert!((radius - 2.0).abs() < 1e-5);
            assert!(normal.z > 0.999);
        }
        g => panic!("expected a circle guide, got {g:?}"),
    }

    // Corner: ENDPOINT.
    let s = snap_at(&snapshot, &desc, DVec3::new(9.9, 9.85, 2.05), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Endpoint);
    assert_close(s.point, DVec3::new(10.0, 10.0, 2.0), 1e-6);
    assert_eq!(s.hits[0].unwrap().user_data, 7);

    // Midpoint of the top front edge (0,0,2)-(10,0,2).
    let s = snap_at(&snapshot, &desc, DVec3::new(5.2, 0.1, 2.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Midpoint);
    assert_close(s.point, DVec3::new(5.0, 0.0, 2.0), 1e-6);

    // On the top face away from everything: NEAR_FACE.
    let s = snap_at(&snapshot, &desc, DVec3::new(2.0, 7.5, 2.1), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::NearFace);
    assert_close(s.point, DVec3::new(2.0, 7.5, 2.0), 1e-9);
    assert!(s.hits[0].unwrap().normal.z > 0.999);
}

// ---------------------------------------------------------------------------------------------
// L profile

#[test]
fn l_profile_centroid_endpoint_midpoint_and_extension() {
    let (pts, tris) = l_profile();
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &tris, None);
    let object = scene.add_object(mesh, DAffine3::IDENTITY, 1).unwrap();
    let snapshot = scene.commit();
    let mut ctx = SnapContext::new();
    let desc = world_desc(SnapModes::ALL, 0.2);

    // The L's centroid (9.5/7, 9.5/7) lies in the notch, off the face: CENTER still finds it.
    let centroid = DVec3::new(9.5 / 7.0, 9.5 / 7.0, 0.0);
    let s = snap_at(
        &snapshot,
        &desc,
        centroid + DVec3::new(0.05, -0.04, 0.1),
        &mut ctx,
    )
    .unwrap();
    assert_eq!(s.mode, SnapMode::Center);
    assert_close(s.point, centroid, 1e-6);
    let hit = s.hits[0].unwrap();
    assert_eq!((hit.kind, hit.object), (EntityKind::Face, object));

    // The inner corner.
    let s = snap_at(&snapshot, &desc, DVec3::new(1.1, 1.05, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Endpoint);
    assert_close(s.point, DVec3::new(1.0, 1.0, 0.0), 1e-9);

    // Midpoint of the short edge (4,0)-(4,1).
    let s = snap_at(&snapshot, &desc, DVec3::new(4.05, 0.6, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Midpoint);
    assert_close(s.point, DVec3::new(4.0, 0.5, 0.0), 1e-9);

    // Extension beyond an end point: hover the bottom edge, then move past (4, 0).
    let mut ctx = SnapContext::new();
    snap_at(&snapshot, &desc, DVec3::new(3.0, 0.05, 0.0), &mut ctx).unwrap();
    let s = snap_at(&snapshot, &desc, DVec3::new(6.0, 0.07, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Extension);
    assert_close(s.point, DVec3::new(6.0, 0.0, 0.0), 1e-9);
    match s.guide {
        SnapGuide::Line { from, to } => {
            assert_close(from, DVec3::new(4.0, 0.0, 0.0), 1e-9);
            assert_close(to, s.point, 1e-12);
        }
        g => panic!("expected a line guide, got {g:?}"),
    }
    // A fresh context has no history: nothing there.
    assert!(
        snap_at(
            &snapshot,
            &desc,
            DVec3::new(6.0, 0.07, 0.0),
            &mut SnapContext::new()
        )
        .is_none()
    );

    // Just past the end with ENDPOINT off: the extension is found without history.
    let no_end = SnapDesc {
        modes: modes(&[SnapMode::Extension, SnapMode::NearEdge]),
        ..desc
    };
    let s = snap_at(
        &snapshot,
        &no_end,
        DVec3::new(4.15, -0.03, 0.0),
        &mut SnapContext::new(),
    )
    .unwrap();
    assert_eq!(s.mode, SnapMode::Extension);
    assert_close(s.point, DVec3::new(4.15, 0.0, 0.0), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Cylinders

#[test]
fn cylinder_centre_and_angle_at_several_tessellations() {
    for n in [8usize, 16, 24, 64] {
        for explicit in [true, false] {
            let (pts, tris, edges) = cylinder(n);
            let mut scene = Scene::new();
            let mesh = add_mesh(&mut scene, &pts, &tris, explicit.then_some(&edges[..]));
            scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
            let snapshot = scene.commit();
            let mut ctx = SnapContext::new();
            let desc = world_desc(SnapModes::ALL, 0.1);
            let s = snap_at(&snapshot, &desc, DVec3::new(0.04, -0.03, 2.02), &mut ctx)
                .unwrap_or_else(|| panic!("n = {n}, explicit = {explicit}: no snap"));
            assert_eq!(s.mode, SnapMode::Center, "n = {n}, explicit = {explicit}");
            assert_close(s.point, DVec3::new(0.0, 0.0, 2.0), 1e-6);
            let kind = s.hits[0].unwrap().kind;
            if explicit || n >= 16 {
                // The top circle is one polyline: the circle centre (or the cap centroid at
                // the same point) wins.
                let mut out = Vec::new();
                snap_candidates(
                    &snapshot,
                    &world_desc(modes(&[SnapMode::Center]), 0.1),
                    DVec3::new(0.04, -0.03, 2.02),
                    &mut ctx,
                    &mut Default::default(),
                    &mut out,
                )
                .unwrap();
                assert!(
                    out.iter()
                        .any(|c| c.hits[0].unwrap().kind == EntityKind::Edge),
                    "n = {n}, explicit = {explicit}: circle not recognised"
                );
            } else {
                // Coarse derived topology splits the rim at every vertex: the cap's centroid
                // still gives the centre.
                assert_eq!(kind, EntityKind::Face, "n = {n}");
            }

            // 30° on the top circle: ANGLE (for 24 segments 30° is also a vertex).
            if explicit || n >= 16 {
                let p30 = DVec3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 2.0);
                let s = snap_at(
                    &snapshot,
                    &world_desc(SnapModes::ALL, 0.05),
                    p30 + DVec3::new(0.01, 0.0, 0.01),
                    &mut ctx,
                );
                let s = s.unwrap_or_else(|| panic!("n = {n}: nothing at 30°"));
                if n == 24 {
                    assert!(matches!(s.mode, SnapMode::Endpoint | SnapMode::Angle));
                } else {
                    assert_eq!(s.mode, SnapMode::Angle, "n = {n}, explicit = {explicit}");
                    assert_eq!(s.index, 30);
                    assert_close(s.point, p30, 1e-6);
                }
            }
        }
    }
}

#[test]
fn moved_cylinder_centre_follows_the_transform() {
    let (pts, tris, edges) = cylinder(32);
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &tris, Some(&edges));
    let t = DAffine3::from_scale_rotation_translation(
        DVec3::splat(3.0),
        DQuat::from_rotation_x(PI / 2.0),
        DVec3::new(100.0, -50.0, 7.0),
    );
    let object = scene.add_object(mesh, t, 0).unwrap();
    let snapshot = scene.commit();
    let mut ctx = SnapContext::new();
    let centre = t.transform_point3(DVec3::new(0.0, 0.0, 2.0));
    let desc = world_desc(modes(&[SnapMode::Center]), 0.2);
    let s = snap_at(
        &snapshot,
        &desc,
        centre + DVec3::new(0.05, 0.05, 0.0),
        &mut ctx,
    )
    .unwrap();
    assert_close(s.point, centre, 1e-4);
    // Move it: the cached features are reused, the centre moves.
    let t2 = DAffine3::from_translation(DVec3::new(0.0, 0.0, 10.0)) * t;
    scene.set_transform(object, t2).unwrap();
    let snapshot = scene.commit();
    let centre2 = t2.transform_point3(DVec3::new(0.0, 0.0, 2.0));
    let s = snap_at(
        &snapshot,
        &desc,
        centre2 + DVec3::new(0.0, 0.1, 0.0),
        &mut ctx,
    )
    .unwrap();
    assert_close(s.point, centre2, 1e-4);
    assert_eq!(ctx.cached_mesh_count(), 1);
}

// ---------------------------------------------------------------------------------------------
// Sketch: FreeCAD report cases

fn sketch_scene() -> (Arc<Snapshot>, ObjectId, MeshId) {
    let (pts, lines) = sketch();
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &[], Some(&lines));
    let object = scene.add_object(mesh, DAffine3::IDENTITY, 3).unwrap();
    (scene.commit(), object, mesh)
}

#[test]
fn midpoint_wins_over_near_even_when_near_is_first_in_the_order() {
    // FreeCAD #15017: "Snap to midpoint does not work if near snap is active".
    let (snapshot, _, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let cursor_at = DVec3::new(1.03, 0.02, 0.0);
    for priority in [
        SnapPriority::default(),
        SnapPriority::from_order(&[SnapMode::NearEdge, SnapMode::NearFace]).unwrap(),
    ] {
        let desc = SnapDesc {
            priority,
            ..world_desc(SnapModes::ALL, 0.1)
        };
        let mut out = Vec::new();
        let s = snap_candidates(
            &snapshot,
            &desc,
            cursor_at,
            &mut ctx,
            &mut Default::default(),
            &mut out,
        )
        .unwrap()
        .unwrap();
        assert_eq!(s.mode, SnapMode::Midpoint);
        assert_close(s.point, DVec3::new(1.0, 0.0, 0.0), 1e-12);
        assert_eq!(s.index, 0, "segment 0 of the zigzag");
        let near = out.iter().find(|c| c.mode == SnapMode::NearEdge).unwrap();
        assert!(near.distance < s.distance, "near is nearer");
        assert_eq!(near.rule, SnapRule::PreciseOverNear);
        assert!(out[0].winner && !near.winner);
    }
}

#[test]
fn intersection_of_two_crossing_edges() {
    let (snapshot, object, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let desc = world_desc(SnapModes::ALL, 0.1);
    let s = snap_at(&snapshot, &desc, DVec3::new(1.52, 0.03, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Intersection);
    assert_eq!(s.index, 0);
    assert_close(s.point, DVec3::new(1.5, 0.0, 0.0), 1e-12);
    let (a, b) = (s.hits[0].unwrap(), s.hits[1].unwrap());
    assert_eq!((a.object, b.object), (object, object));
    let mut edges = [a.element, b.element];
    edges.sort();
    assert_eq!(edges, [0, 1]);
}

#[test]
fn perpendicular_foot_from_the_reference_point() {
    let (snapshot, _, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let desc = SnapDesc {
        reference: Some(DVec3::new(0.5, 1.5, 0.0)),
        ..world_desc(SnapModes::ALL, 0.1)
    };
    let s = snap_at(&snapshot, &desc, DVec3::new(1.53, 1.54, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Perpendicular);
    assert_close(s.point, DVec3::new(1.5, 1.5, 0.0), 1e-12);
    assert_eq!(s.hits[0].unwrap().element, 1);
    assert_eq!(
        s.guide,
        SnapGuide::Line {
            from: DVec3::new(0.5, 1.5, 0.0),
            to: s.point
        }
    );
}

#[test]
fn arc_centre_on_a_coarse_tessellation() {
    // A 90° arc in three segments (30° each).
    let (snapshot, _, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let desc = world_desc(SnapModes::ALL, 0.1);
    let s = snap_at(&snapshot, &desc, DVec3::new(10.03, 0.05, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Center);
    // f32 storage: the fitted centre is exact to single precision.
    assert_close(s.point, DVec3::new(10.0, 0.0, 0.0), 1e-6);
    assert_eq!(s.hits[0].unwrap().element, 2);
    // The arc's midpoint (45°) lies on the true arc, not on the chord.
    let mid = DVec3::new(10.0 + 2.0 * (PI / 4.0).cos(), 2.0 * (PI / 4.0).sin(), 0.0);
    let s = snap_at(&snapshot, &desc, mid + DVec3::new(0.02, 0.0, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Midpoint);
    assert_close(s.point, mid, 1e-6);
    // 45° is also an angle point; with MIDPOINT off, ANGLE gives the same point.
    let s = snap_at(
        &snapshot,
        &world_desc(modes(&[SnapMode::Angle, SnapMode::NearEdge]), 0.1),
        mid + DVec3::new(0.02, 0.0, 0.0),
        &mut ctx,
    )
    .unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Angle, 45));
    assert_close(s.point, mid, 1e-6);
    // Angle points outside the arc's span are not offered (270° lies below the arc).
    let p270 = DVec3::new(10.0, -2.0, 0.0);
    assert!(snap_at(&snapshot, &desc, p270, &mut ctx).is_none());
}

/// A lone 90° arc from 30° to 120°, radius 2 about (5, 0, z), as a polyline object: its box
/// spans y ∈ [1, 2], so the centre lies outside it, and outside the object's box.
fn lone_arc(z: f64) -> Arc<Snapshot> {
    let points: Vec<DVec3> = (0..=6)
        .map(|k| {
            let a = (30.0 + 15.0 * k as f64).to_radians();
            DVec3::new(2.0 * a.cos(), 2.0 * a.sin(), z)
        })
        .collect();
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &points, &[], Some(&[(0..=6).collect()]));
    let place = DAffine3::from_translation(DVec3::new(5.0, 0.0, 0.0));
    scene.add_object(mesh, place, 0).unwrap();
    scene.commit()
}

#[test]
fn arc_centre_outside_the_arcs_box() {
    let snapshot = lone_arc(0.0);
    let centre = DVec3::new(5.0, 0.0, 0.0);
    let desc = world_desc(modes(&[SnapMode::Center]), 0.1);
    let near = centre + DVec3::new(0.03, 0.02, 0.0);
    for coherence in [true, false] {
        let mut ctx = SnapContext::new();
        ctx.coherence = coherence;
        let s = snap_at(&snapshot, &desc, near, &mut ctx).expect("the arc's centre");
        assert_eq!(s.mode, SnapMode::Center);
        assert_close(s.point, centre, 1e-5);
        // Along a short path and back: the kept lists and the neutral zone find it too.
        for k in 0..20 {
            let p = near + DVec3::new(0.01 * k as f64, 0.0, 0.0);
            let fast = snap_at(&snapshot, &desc, p, &mut ctx);
            let mut oracle = SnapContext::new();
            let mut slow = Vec::new();
            let slow_snap =
                snap_brute_force(&snapshot, &desc, p, &mut oracle, true, &mut slow).unwrap();
            assert_eq!(fast, slow_snap, "at {p}");
        }
    }
}

#[test]
fn ray_snap_reaches_an_arc_centre_outside_the_arcs_box() {
    // The lone arc lifted to z = 1 (so that no working-plane crossing lands on the centre),
    // seen along a ray through its centre, which misses the arc's box by about 1.
    let snapshot = lone_arc(1.0);
    let centre = DVec3::new(5.0, 0.0, 1.0);
    let desc = world_desc(modes(&[SnapMode::Center]), 0.1);
    let ray = Ray::new(DVec3::new(5.0, 0.0, 10.0), DVec3::new(0.0, 0.0, -1.0));
    let mut slow = Vec::new();
    let oracle = pickcube::snap::snap_ray_brute_force(
        &snapshot,
        &desc,
        &ray,
        &mut SnapContext::new(),
        false,
        &mut slow,
    )
    .unwrap()
    .expect("the brute-force ray snap finds the centre");
    assert_close(oracle.point, centre, 1e-5);
    let mut counters = Default::default();
    let fast = pickcube::snap::snap_ray(
        &snapshot,
        &desc,
        &ray,
        &mut SnapContext::new(),
        &mut counters,
    )
    .unwrap();
    assert_eq!(fast, Some(oracle));
}

#[test]
fn exact_circle_data_replaces_the_fit() {
    // Two segments (too coarse to fit) of an arc of radius 2 about (10, 0).
    let pts = [
        DVec3::new(12.0, 0.0, 0.0),
        DVec3::new(10.0 + 2.0 * (PI / 3.0).cos(), 2.0 * (PI / 3.0).sin(), 0.0),
        DVec3::new(
            10.0 + 2.0 * (2.0 * PI / 3.0).cos(),
            2.0 * (2.0 * PI / 3.0).sin(),
            0.0,
        ),
    ];
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &[], Some(&[vec![0, 1, 2]]));
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let desc = world_desc(modes(&[SnapMode::Center]), 0.1);
    let mut ctx = SnapContext::new();
    let at = DVec3::new(10.02, 0.03, 0.0);
    assert!(snap_at(&snapshot, &desc, at, &mut ctx).is_none());
    ctx.set_edge_circles(
        mesh,
        &[EdgeCircle {
            edge: 0,
            centre: DVec3::new(10.0, 0.0, 0.0),
            normal: DVec3::Z,
            radius: 2.0,
        }],
    )
    .unwrap();
    let s = snap_at(&snapshot, &desc, at, &mut ctx).unwrap();
    assert_close(s.point, DVec3::new(10.0, 0.0, 0.0), 1e-6);
    let bad = ctx.set_edge_circles(
        mesh,
        &[EdgeCircle {
            edge: 0,
            centre: DVec3::ZERO,
            normal: DVec3::ZERO,
            radius: 1.0,
        }],
    );
    assert_eq!(bad.unwrap_err().kind(), ErrorKind::InvalidArgument);
}

#[test]
fn apparent_intersection_in_the_working_plane() {
    // Line A in z = 0, line B one unit above, crossing A in plan view at (2, 5).
    let pts = [
        DVec3::new(0.0, 5.0, 0.0),
        DVec3::new(5.0, 5.0, 0.0),
        DVec3::new(2.0, 4.0, 1.0),
        DVec3::new(2.0, 6.0, 1.0),
    ];
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &[], Some(&[vec![0, 1], vec![2, 3]]));
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let mut ctx = SnapContext::new();
    let desc = SnapDesc {
        working_plane: Some(WorkingPlane::xy(0.0)),
        ..world_desc(SnapModes::ALL, 0.1)
    };
    let s = snap_at(&snapshot, &desc, DVec3::new(2.03, 5.02, 0.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Intersection, 1));
    assert_close(s.point, DVec3::new(2.0, 5.0, 0.0), 1e-12);
    assert_close(s.hits[1].unwrap().point, DVec3::new(2.0, 5.0, 1.0), 1e-12);
    // Without apparent intersections: the nearest point of line A.
    let off = SnapDesc {
        apparent_intersections: false,
        ..desc
    };
    let s = snap_at(&snapshot, &off, DVec3::new(2.03, 5.02, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::NearEdge);
}

#[test]
fn apparent_intersection_in_the_camera_view() {
    // Line A in z = 0 along x, line B one unit above along y. Seen from the eye (2, -3, 8),
    // B's point (2, 4, 1) hides A's point (2, 5, 0): their screen projections cross there.
    let pts = [
        DVec3::new(0.0, 5.0, 0.0),
        DVec3::new(5.0, 5.0, 0.0),
        DVec3::new(2.0, 3.0, 1.0),
        DVec3::new(2.0, 6.0, 1.0),
    ];
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &[], Some(&[vec![0, 1], vec![2, 3]]));
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let eye = DVec3::new(2.0, -3.0, 8.0);
    let camera = SnapCamera {
        view_projection: perspective_gl(0.8, 1.0, 0.1, 100.0)
            * look_at(eye, DVec3::new(2.0, 5.0, 0.0), DVec3::Z),
        viewport: DVec2::new(1000.0, 1000.0),
    };
    let desc = SnapDesc {
        camera: Some(camera),
        ..world_desc(SnapModes::ALL, 0.1)
    };
    let mut ctx = SnapContext::new();
    // Hovering B near the crossing: the point on B, the edge nearer the eye.
    let p = DVec3::new(2.0, 4.03, 1.02);
    let s = snap_at(&snapshot, &desc, p, &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Intersection, 3));
    assert_close(s.point, DVec3::new(2.0, 4.0, 1.0), 1e-9);
    let (near, far) = (s.hits[0].unwrap(), s.hits[1].unwrap());
    assert_eq!((near.element, far.element), (1, 0));
    assert_close(near.point, DVec3::new(2.0, 4.0, 1.0), 1e-9);
    assert_close(far.point, DVec3::new(2.0, 5.0, 0.0), 1e-9);
    assert!((near.edge_parameter - 1.0 / 3.0).abs() < 1e-9);
    let mut out = Vec::new();
    let b = snap_brute_force(&snapshot, &desc, p, &mut ctx, false, &mut out).unwrap();
    assert_eq!(Some(s), b);
    // A pixel tolerance gives the same.
    let pixels = SnapDesc {
        tolerance: 8.0,
        tolerance_unit: ToleranceUnit::Pixels,
        ..desc
    };
    let s = snap_at(&snapshot, &pixels, p, &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Intersection, 3));
    // Hovering A at the hidden point: the apparent point lies on B, 1.4 away, out of reach.
    let s = snap_at(&snapshot, &desc, DVec3::new(2.03, 5.0, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::NearEdge);
    assert_eq!(s.hits[0].unwrap().element, 0);
    // A ray from the eye at the crossing: the apparent intersection, on the ray.
    let ray = Ray::new(eye, DVec3::new(2.0, 4.01, 1.0) - eye);
    let s = cursor()
        .snap_ray(&snapshot, &ray, &pixels, &mut ctx)
        .unwrap()
        .unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Intersection, 3));
    assert_close(s.point, DVec3::new(2.0, 4.0, 1.0), 1e-9);
    // Without the camera, or with apparent intersections off: only the edge.
    for d in [
        SnapDesc {
            camera: None,
            ..desc
        },
        SnapDesc {
            apparent_intersections: false,
            ..desc
        },
    ] {
        let s = snap_at(&snapshot, &d, p, &mut ctx).unwrap();
        assert_eq!(s.mode, SnapMode::NearEdge);
    }
    // Seen from straight above the lines' projections cross at (2, 5): B's point (2, 5, 1).
    let top = SnapCamera {
        view_projection: ortho_gl(-5.0, 5.0, -5.0, 5.0, 0.1, 50.0)
            * look_at(
                DVec3::new(2.0, 5.0, 10.0),
                DVec3::new(2.0, 5.0, 0.0),
                DVec3::Y,
            ),
        viewport: DVec2::new(1000.0, 1000.0),
    };
    let d = SnapDesc {
        camera: Some(top),
        ..desc
    };
    let s = snap_at(&snapshot, &d, DVec3::new(2.02, 5.03, 1.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Intersection, 3));
    assert_close(s.point, DVec3::new(2.0, 5.0, 1.0), 1e-9);
    // Edges that meet in 3D are a 3D intersection (index 0), not an apparent one.
    let (sk, _, _) = sketch_scene();
    let s = snap_at(&sk, &d, DVec3::new(1.52, 0.03, 0.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Intersection, 0));
    // A real intersection beats a nearer apparent one: L1 and L2 meet at (2, 0, 0); L3, one
    // unit below, appears to cross L1 at (2.03, 0, 0) from above.
    let pts = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(5.0, 0.0, 0.0),
        DVec3::new(2.0, -1.0, 0.0),
        DVec3::new(2.0, 1.6, 0.0),
        DVec3::new(2.03, -1.0, -1.0),
        DVec3::new(2.03, 1.0, -1.0),
    ];
    let mut scene = Scene::new();
    let mesh = add_mesh(
        &mut scene,
        &pts,
        &[],
        Some(&[vec![0, 1], vec![2, 3], vec![4, 5]]),
    );
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let three = scene.commit();
    let above = SnapDesc {
        camera: Some(SnapCamera {
            view_projection: ortho_gl(-5.0, 5.0, -5.0, 5.0, 0.1, 50.0)
                * look_at(
                    DVec3::new(2.0, 0.0, 10.0),
                    DVec3::new(2.0, 0.0, 0.0),
                    DVec3::Y,
                ),
            viewport: DVec2::new(1000.0, 1000.0),
        }),
        ..desc
    };
    let mut out = Vec::new();
    let s = snap_candidates(
        &three,
        &above,
        DVec3::new(2.03, 0.01, 0.0),
        &mut ctx,
        &mut Default::default(),
        &mut out,
    )
    .unwrap()
    .unwrap();
    assert_eq!(
        (s.mode, s.index, s.rule),
        (SnapMode::Intersection, 0, SnapRule::Priority)
    );
    assert_close(s.point, DVec3::new(2.0, 0.0, 0.0), 1e-6);
    let apparent = out
        .iter()
        .find(|c| c.mode == SnapMode::Intersection && c.index == 3)
        .expect("the apparent crossing is a candidate");
    assert_close(apparent.point, DVec3::new(2.03, 0.0, 0.0), 1e-6);
    assert!(apparent.distance < s.distance);
}

#[test]
fn parallel_ortho_polar_grid_and_special_points() {
    let (snapshot, object, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let reference = DVec3::new(5.0, 5.0, 0.0);

    // Parallel to the vertical line x = 1.5 through the reference, after hovering it.
    let desc = SnapDesc {
        reference: Some(reference),
        ..world_desc(modes(&[SnapMode::Parallel, SnapMode::NearEdge]), 0.1)
    };
    snap_at(&snapshot, &desc, DVec3::new(1.52, 2.5, 0.0), &mut ctx).unwrap();
    let s = snap_at(&snapshot, &desc, DVec3::new(5.04, 7.0, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Parallel);
    assert_close(s.point, DVec3::new(5.0, 7.0, 0.0), 1e-12);
    assert_eq!(s.hits[0].unwrap().element, 1);

    // Ortho: along world y through the reference.
    let desc = SnapDesc {
        reference: Some(reference),
        ..world_desc(modes(&[SnapMode::Ortho, SnapMode::Polar]), 0.1)
    };
    let s = snap_at(&snapshot, &desc, DVec3::new(5.05, 9.0, 0.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Ortho, 1));
    assert_close(s.point, DVec3::new(5.0, 9.0, 0.0), 1e-12);
    // Polar: the 45° line.
    let s = snap_at(&snapshot, &desc, DVec3::new(7.05, 6.98, 0.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Polar, 1));
    assert_close(s.point, DVec3::new(7.015, 7.015, 0.0), 1e-12);

    // Grid on a working plane.
    let desc = SnapDesc {
        working_plane: Some(WorkingPlane::xy(0.5)),
        ..world_desc(SnapModes::ALL, 0.1)
    };
    let s = snap_at(&snapshot, &desc, DVec3::new(6.04, 3.47, 0.0), &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Grid);
    assert_close(s.point, DVec3::new(6.0, 3.5, 0.0), 1e-12);

    // Special points beat the grid and move with the object.
    ctx.special_points
        .set(object, &[DVec3::new(6.02, 3.45, 0.0)])
        .unwrap();
    let s = snap_at(&snapshot, &desc, DVec3::new(6.04, 3.47, 0.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Special, 0));
    assert_eq!(s.hits[0].unwrap().object, object);
    assert_eq!(s.hits[0].unwrap().user_data, 3);
}

#[test]
fn ortho_and_polar_constrain_the_winner() {
    let (snapshot, _, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    // The zigzag's end (4, 2, 0) is an endpoint; the reference is off both its axes.
    let reference = DVec3::new(2.0, 0.1, 0.0);
    let cursor_at = DVec3::new(4.03, 2.02, 0.0);
    let both = SnapDesc {
        reference: Some(reference),
        constrain: true,
        ..world_desc(
            modes(&[SnapMode::Endpoint, SnapMode::Ortho, SnapMode::Polar]),
            0.1,
        )
    };
    // The 45° polar line is 0.07 from the end, the x axis line 1.9: polar wins.
    let s = snap_at(&snapshot, &both, cursor_at, &mut ctx).unwrap();
    assert_eq!(s.mode, SnapMode::Endpoint);
    let c = s.constraint.expect("constrained");
    assert_eq!((c.mode, c.index), (SnapMode::Polar, 1));
    assert_close(c.unconstrained, DVec3::new(4.0, 2.0, 0.0), 1e-12);
    assert_close(c.from, reference, 0.0);
    assert_close(s.point, DVec3::new(3.95, 2.05, 0.0), 1e-12);
    assert!((s.distance - s.point.distance(cursor_at)).abs() < 1e-15);
    assert_eq!(s.hits[0].unwrap().kind, EntityKind::Vertex);
    // Ortho only: the x axis line through the reference, 1.9 from the end (the projection
    // lies far outside the tolerance: constraints are not gated by it).
    let ortho = SnapDesc {
        modes: modes(&[SnapMode::Endpoint, SnapMode::Ortho]),
        ..both
    };
    let s = snap_at(&snapshot, &ortho, cursor_at, &mut ctx).unwrap();
    let c = s.constraint.expect("constrained");
    assert_eq!(
        (s.mode, c.mode, c.index),
        (SnapMode::Endpoint, SnapMode::Ortho, 0)
    );
    assert_close(s.point, DVec3::new(4.0, 0.1, 0.0), 1e-12);
    // In a working plane the axes are the plane's: u = (1, 1, 0) / √2 through the reference
    // is 0.07 from the end.
    let plane = SnapDesc {
        working_plane: Some(WorkingPlane {
            u_axis: DVec3::new(1.0, 1.0, 0.0),
            ..WorkingPlane::xy(0.0)
        }),
        ..ortho
    };
    let s = snap_at(&snapshot, &plane, cursor_at, &mut ctx).unwrap();
    let c = s.constraint.expect("constrained");
    assert_eq!((c.mode, c.index), (SnapMode::Ortho, 0));
    assert_close(s.point, DVec3::new(3.95, 2.05, 0.0), 1e-12);
    // Off (the default), or without a reference: the end itself.
    let off = SnapDesc {
        constrain: false,
        ..both
    };
    let s = snap_at(&snapshot, &off, cursor_at, &mut ctx).unwrap();
    assert_eq!(s.constraint, None);
    assert_close(s.point, DVec3::new(4.0, 2.0, 0.0), 0.0);
    assert!(!SnapDesc::default().constrain);
    let no_reference = SnapDesc {
        reference: None,
        ..both
    };
    let s = snap_at(&snapshot, &no_reference, cursor_at, &mut ctx).unwrap();
    assert_eq!((s.mode, s.constraint), (SnapMode::Endpoint, None));
    // Nothing else near: the cursor's own ortho candidate wins and stays as it is.
    let s = snap_at(&snapshot, &ortho, DVec3::new(6.0, 0.13, 0.0), &mut ctx).unwrap();
    assert_eq!((s.mode, s.index, s.constraint), (SnapMode::Ortho, 0, None));
    assert_close(s.point, DVec3::new(6.0, 0.1, 0.0), 1e-12);
    // The oracle constrains the same way.
    let mut out = Vec::new();
    let b = snap_brute_force(&snapshot, &both, cursor_at, &mut ctx, false, &mut out).unwrap();
    assert_eq!(b.unwrap().constraint.unwrap().index, 1);
}

#[test]
fn hysteresis_keeps_the_previous_winner_within_the_margin() {
    let pts = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.1, 0.0, 0.0)];
    let mut scene = Scene::new();
    let data = flat(&pts);
    let mesh = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f64(&data), &[]))
        .unwrap();
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let path = [0.04, 0.06, 0.09];
    let winners = |hysteresis: f64| {
        let mut ctx = SnapContext::new();
        let desc = SnapDesc {
            hysteresis,
            ..world_desc(SnapModes::ALL, 0.2)
        };
        path.map(|x| {
            let s = snap_at(&snapshot, &desc, DVec3::new(x, 0.0, 0.0), &mut ctx).unwrap();
            ((s.point.x * 1e6).round() / 1e6, s.rule)
        })
    };
    let plain = winners(0.0);
    assert_eq!(plain.map(|w| w.0), [0.0, 0.1, 0.1]);
    let sticky = winners(0.25); // margin 0.05
    assert_eq!(sticky.map(|w| w.0), [0.0, 0.0, 0.1]);
    assert_eq!(sticky[1].1, SnapRule::Hysteresis);
}

#[test]
fn pixel_tolerance_is_converted_at_the_cursor_depth() {
    // Orthographic: 10 world units over 1000 pixels.
    let ortho = SnapCamera {
        view_projection: ortho_gl(-5.0, 5.0, -5.0, 5.0, 0.1, 100.0)
            * look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y),
        viewport: DVec2::new(1000.0, 1000.0),
    };
    let desc = SnapDesc {
        tolerance: 8.0,
        tolerance_unit: ToleranceUnit::Pixels,
        camera: Some(ortho),
        ..SnapDesc::default()
    };
    let t = desc.world_tolerance(DVec3::new(1.0, 2.0, 0.0)).unwrap();
    assert!((t - 0.08).abs() < 1e-9, "{t}");
    // Perspective: twice as far, twice as large.
    let persp = SnapCamera {
        view_projection: perspective_gl(1.0, 1.0, 0.1, 100.0)
            * look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y),
        viewport: DVec2::new(800.0, 800.0),
    };
    let desc = SnapDesc {
        camera: Some(persp),
        ..desc
    };
    let near = desc.world_tolerance(DVec3::new(0.0, 0.0, 5.0)).unwrap();
    let far = desc.world_tolerance(DVec3::new(0.0, 0.0, 0.0)).unwrap();
    assert!((far / near - 2.0).abs() < 1e-6, "{near} {far}");
    // Behind the camera: an error, not a silent value.
    let err = desc
        .world_tolerance(DVec3::new(0.0, 0.0, 20.0))
        .unwrap_err();
    assert_eq!(err.kind(), ErrorKind::InvalidArgument);
}

#[test]
fn snap_ray_places_the_cursor_on_the_surface_then_snaps() {
    let (pts, tris) = plate_with_hole(16);
    let mut scene = Scene::new();
    let mesh = add_mesh(&mut scene, &pts, &tris, None);
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let eye = DVec3::new(5.0, -20.0, 30.0);
    let camera = SnapCamera {
        view_projection: perspective_gl(0.8, 1.0, 0.1, 200.0)
            * look_at(eye, DVec3::new(5.0, 5.0, 0.0), DVec3::Z),
        viewport: DVec2::new(1000.0, 1000.0),
    };
    let desc = SnapDesc {
        tolerance: 8.0,
        tolerance_unit: ToleranceUnit::Pixels,
        camera: Some(camera),
        ..SnapDesc::default()
    };
    let mut ctx = SnapContext::new();
    let mut c = cursor();
    // Aim just beside the corner (10, 0, 2) on the top face.
    let target = DVec3::new(9.93, 0.05, 2.0);
    let s = c
        .snap_ray(&snapshot, &Ray::new(eye, target - eye), &desc, &mut ctx)
        .unwrap()
        .unwrap();
    assert_eq!(s.mode, SnapMode::Endpoint);
    assert_close(s.point, DVec3::new(10.0, 0.0, 2.0), 1e-6);
    assert_close(s.cursor, target, 1e-9);
    assert!(s.tolerance > 0.05 && s.tolerance < 1.0, "{}", s.tolerance);
    assert!(c.stats().nodes_visited > 0);
    // Through the hole onto the working plane below.
    let wp = SnapDesc {
        working_plane: Some(WorkingPlane {
            origin: DVec3::new(0.0, 0.0, -1.0),
            ..WorkingPlane::xy(1.0)
        }),
        ..desc
    };
    let s = c
        .snap_ray(
            &snapshot,
            &Ray::new(DVec3::new(5.0, 0.0, 30.0), DVec3::new(0.0, 5.0, -31.0)),
            &wp,
            &mut ctx,
        )
        .unwrap()
        .unwrap();
    // The ray passes 0.15 from the hole's bottom centre (5, 5, 0) in front of the plane.
    assert_eq!(s.mode, SnapMode::Center);
    assert_close(s.point, DVec3::new(5.0, 5.0, 0.0), 1e-5);
    assert_close(s.cursor, DVec3::new(5.0, 5.0, -1.0), 1e-9);
    // Without centres: the grid node where the ray crosses the plane.
    let grid_only = SnapDesc {
        modes: modes(&[SnapMode::Grid, SnapMode::NearFace]),
        ..wp
    };
    let s = c
        .snap_ray(
            &snapshot,
            &Ray::new(DVec3::new(5.0, 0.0, 30.0), DVec3::new(0.0, 5.0, -31.0)),
            &grid_only,
            &mut ctx,
        )
        .unwrap()
        .unwrap();
    assert_eq!(s.mode, SnapMode::Grid);
    assert_close(s.point, DVec3::new(5.0, 5.0, -1.0), 1e-9);
}

/// The plate with a hole (object 1) over a floor square at z = -1 (object 2).
fn plate_over_floor() -> Arc<Snapshot> {
    let (pts, tris) = plate_with_hole(16);
    let mut scene = Scene::new();
    let plate = add_mesh(&mut scene, &pts, &tris, None);
    let floor_pts = [
        DVec3::new(-5.0, -5.0, -1.0),
        DVec3::new(15.0, -5.0, -1.0),
        DVec3::new(15.0, 15.0, -1.0),
        DVec3::new(-5.0, 15.0, -1.0),
    ];
    let floor = add_mesh(&mut scene, &floor_pts, &[0, 1, 2, 0, 2, 3], None);
    scene.add_object(plate, DAffine3::IDENTITY, 1).unwrap();
    scene.add_object(floor, DAffine3::IDENTITY, 2).unwrap();
    scene.commit()
}

/// A ray from 20 units back through `through` along `dir`, and a perspective camera on it.
fn camera_ray(through: DVec3, dir: DVec3) -> (Ray, SnapCamera) {
    let dir = dir.normalize();
    let eye = through - dir * 20.0;
    let up = if dir.z.abs() > 0.9 {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let camera = SnapCamera {
        view_projection: perspective_gl(0.8, 1.0, 0.1, 200.0) * look_at(eye, through, up),
        viewport: DVec2::new(1000.0, 1000.0),
    };
    (Ray::new(eye, dir), camera)
}

#[test]
fn ray_over_a_hole_seen_obliquely_snaps_to_its_centre_and_rim() {
    let snapshot = plate_over_floor();
    let pixels = |camera: SnapCamera, modes: SnapModes| SnapDesc {
        modes,
        tolerance: 8.0,
        tolerance_unit: ToleranceUnit::Pixels,
        camera: Some(camera),
        ..SnapDesc::default()
    };
    // Through the hole's top centre at about 37° below the horizontal: the ray meets the hole
    // wall at (7, 5, 0.5), 2.5 units behind the centre, but the centre is under the mouse.
    let (ray, camera) = camera_ray(DVec3::new(5.0, 5.0, 2.0), DVec3::new(1.0, 0.0, -0.75));
    let desc = pixels(camera, SnapModes::ALL);
    let mut ctx = SnapContext::new();
    let mut c = cursor();
    let s = c
        .snap_ray(&snapshot, &ray, &desc, &mut ctx)
        .unwrap()
        .unwrap();
    assert_eq!(s.mode, SnapMode::Center);
    assert_close(s.point, DVec3::new(5.0, 5.0, 2.0), 1e-5);
    assert!(s.distance < 1e-5, "{}", s.distance);
    // The cursor is still where the ray meets the wall; a point snap there sees only the wall.
    assert_close(s.cursor, DVec3::new(7.0, 5.0, 0.5), 1e-9);
    let there = c
        .snap(&snapshot, s.cursor, &desc, &mut ctx)
        .unwrap()
        .unwrap();
    assert_eq!(there.mode, SnapMode::NearFace);

    // At 45° past the rim point (7, 5, 2) through the hole onto the floor, CENTER off: the
    // rim's 0° point, 0.035 from the ray, 4.3 units in front of the floor point the ray meets
    // (the rim is one closed edge: no vertex there).
    let (ray, camera) = camera_ray(DVec3::new(6.95, 5.0, 2.0), DVec3::new(-1.0, 0.0, -1.0));
    let no_center =
        SnapModes::from_bits(SnapModes::ALL.bits() & !(SnapMode::Center as u32)).unwrap();
    let desc = pixels(camera, no_center);
    let s = c
        .snap_ray(&snapshot, &ray, &desc, &mut ctx)
        .unwrap()
        .unwrap();
    assert_eq!((s.mode, s.index), (SnapMode::Angle, 0));
    assert_close(s.point, DVec3::new(7.0, 5.0, 2.0), 1e-5);
    assert!(
        (s.distance - 0.05 / 2f64.sqrt()).abs() < 1e-5,
        "{}",
        s.distance
    );
    assert_close(s.cursor, DVec3::new(3.95, 5.0, -1.0), 1e-9);
    assert_eq!(s.hits[0].unwrap().user_data, 1);
    let there = c
        .snap(&snapshot, s.cursor, &desc, &mut ctx)
        .unwrap()
        .unwrap();
    assert_eq!(there.mode, SnapMode::NearFace);
    assert_eq!(there.hits[0].unwrap().user_data, 2);
    // A rim vertex: the hole's outer corner ring has vertices; aim past the plate's corner
    // (10, 10, 2) at the floor: ENDPOINT.
    let (corner_ray, corner_camera) =
        camera_ray(DVec3::new(10.03, 10.02, 2.0), DVec3::new(-0.3, -0.2, -1.0));
    let s = c
        .snap_ray(
            &snapshot,
            &corner_ray,
            &pixels(corner_camera, no_center),
            &mut ctx,
        )
        .unwrap()
        .unwrap();
    assert_eq!(s.mode, SnapMode::Endpoint);
    assert_close(s.point, DVec3::new(10.0, 10.0, 2.0), 1e-9);
    // Only near modes: the nearest rim point, on the ray.
    let desc = pixels(camera, modes(&[SnapMode::NearEdge, SnapMode::NearFace]));
    let mut out = Vec::new();
    let s = pickcube::snap::snap_ray_candidates(
        &snapshot,
        &desc,
        &ray,
        &mut ctx,
        &mut Default::default(),
        &mut out,
    )
    .unwrap()
    .unwrap();
    assert_eq!(s.mode, SnapMode::NearEdge);
    assert!(
        s.distance < 0.036,
        "the ray passes by the rim: {}",
        s.distance
    );
    let r = (s.point.truncate() - DVec2::new(5.0, 5.0)).length();
    assert!(r > 1.98 && r < 2.0 + 1e-9, "{r}");
    assert!((s.point.z - 2.0).abs() < 1e-12);
    // The floor below is a candidate too, but near never beats ... near: the rim is nearer.
    assert!(out.iter().any(|c| c.mode == SnapMode::NearFace));
    // The oracle agrees.
    let mut slow = Vec::new();
    let b =
        pickcube::snap::snap_ray_brute_force(&snapshot, &desc, &ray, &mut ctx, false, &mut slow)
            .unwrap();
    assert_eq!(Some(s), b);
    assert!(same_candidates(&out, &slow));
}

#[test]
fn candidates_explain_the_winner() {
    let (snapshot, _, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let desc = SnapDesc {
        reference: Some(DVec3::new(0.0, 0.0, 0.0)),
        ..world_desc(SnapModes::ALL, 0.7)
    };
    let mut out = Vec::new();
    let s = cursor()
        .snap_candidates(
            &snapshot,
            DVec3::new(1.6, 0.1, 0.0),
            &desc,
            &mut ctx,
            &mut out,
        )
        .unwrap()
        .unwrap();
    // The midpoint of segment 0 is farther than the crossing at (1.5, 0), but the priority
    // order puts midpoints first.
    assert_eq!(s.mode, SnapMode::Midpoint);
    assert_close(s.point, DVec3::new(1.0, 0.0, 0.0), 1e-12);
    assert_eq!(s.rule, SnapRule::Priority);
    assert_eq!(s.candidate_count as usize, out.len());
    assert!(out[0].winner && out.iter().skip(1).all(|c| !c.winner));
    assert!(
        out.iter()
            .any(|c| c.mode == SnapMode::Intersection && c.rule == SnapRule::Priority)
    );
    assert!(
        out.iter()
            .any(|c| c.mode == SnapMode::NearEdge && c.rule == SnapRule::PreciseOverNear)
    );
    assert!(out.iter().all(|c| c.distance <= 0.7));
    // Candidates are ranked: each ranks before the next.
    for w in out.windows(2) {
        let policy = pickcube::snap::RankingPolicy {
            priority: desc.priority,
            hysteresis_margin: 0.0,
        };
        assert_eq!(
            pickcube::snap::compare_candidates(&policy, &w[0], &w[1]).0,
            std::cmp::Ordering::Less
        );
    }
    // snap_candidates does not change the state: the history stays empty.
    assert_eq!(ctx.hover_history().count(), 0);
}

#[test]
fn bad_settings_are_rejected() {
    let (snapshot, _, _) = sketch_scene();
    let mut ctx = SnapContext::new();
    let mut c = cursor();
    let p = DVec3::new(1.0, 0.0, 0.0);
    let cases = [
        SnapDesc {
            tolerance: f64::NAN,
            ..SnapDesc::default()
        },
        SnapDesc {
            tolerance: -1.0,
            ..SnapDesc::default()
        },
        SnapDesc {
            tolerance_unit: ToleranceUnit::Pixels,
            ..SnapDesc::default()
        },
        SnapDesc {
            hysteresis: 2.0,
            ..SnapDesc::default()
        },
        SnapDesc {
            polar_step_degrees: 0.0,
            ..SnapDesc::default()
        },
        SnapDesc {
            reference: Some(DVec3::new(f64::INFINITY, 0.0, 0.0)),
            ..SnapDesc::default()
        },
        SnapDesc {
            working_plane: Some(WorkingPlane {
                u_axis: DVec3::Z,
                ..WorkingPlane::xy(1.0)
            }),
            ..SnapDesc::default()
        },
    ];
    for desc in cases {
        let err = c.snap(&snapshot, p, &desc, &mut ctx).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::InvalidArgument, "{desc:?}");
    }
    let err = c
        .snap(&snapshot, DVec3::NAN, &SnapDesc::default(), &mut ctx)
        .unwrap_err();
    assert_eq!(err.kind(), ErrorKind::InvalidArgument);
    assert!(SnapModes::from_bits(1 << 20).is_err());
    assert_eq!(SnapModes::from_bits(0x3fff).unwrap(), SnapModes::ALL);
    assert!(SnapPriority::from_raw(&[1, 1]).is_err());
    assert!(SnapPriority::from_raw(&[3]).is_err());
    let p = SnapPriority::from_raw(&[SnapMode::Grid as u32, 0]).unwrap();
    assert_eq!(p.order()[0], SnapMode::Grid);
    assert_eq!(p.order()[1], SnapMode::Endpoint);
    assert_eq!(
        SnapPriority::default().to_raw()[0],
        SnapMode::Endpoint as u32
    );
}

// ---------------------------------------------------------------------------------------------
// Property tests against the brute-force oracle

/// Points, triangles and optional explicit polylines of one random mesh.
type RandomMesh = (Vec<DVec3>, Vec<u32>, Option<Vec<Vec<u32>>>);

#[derive(Debug, Clone)]
struct RandomScene {
    meshes: Vec<RandomMesh>,
    objects: Vec<(usize, DAffine3)>,
}

fn point_strategy() -> impl Strategy<Value = DVec3> {
    // Integer-ish grid coordinates make coincidences (shared vertices, crossings) common.
    (-4i32..=4, -4i32..=4, -2i32..=2)
        .prop_map(|(x, y, z)| DVec3::new(x as f64, y as f64, z as f64) * 0.5)
}

fn mesh_strategy() -> impl Strategy<Value = RandomMesh> {
    prop_oneof![
        // Random triangles with derived topology.
        (
            prop::collection::vec(point_strategy(), 3..12),
            prop::collection::vec(any::<u32>(), 3..24)
        )
            .prop_map(|(pts, raw)| {
                let n = pts.len() as u32;
                let tris: Vec<u32> = raw[..raw.len() / 3 * 3].iter().map(|i| i % n).collect();
                (pts, tris, None)
            }),
        // Random polylines (sketches), some of them arcs.
        (
            prop::collection::vec(point_strategy(), 2..10),
            prop::collection::vec(2usize..5, 1..4),
            0usize..3,
        )
            .prop_map(|(mut pts, lens, arcs)| {
                let mut lines = Vec::new();
                let n = pts.len();
                for (k, len) in lens.into_iter().enumerate() {
                    let line: Vec<u32> = (0..len).map(|j| ((k + j) % n) as u32).collect();
                    if line.windows(2).all(|w| w[0] != w[1]) {
                        lines.push(line);
                    }
                }
                for a in 0..arcs {
                    let base = pts.len() as u32;
                    let c = DVec3::new(a as f64, -(a as f64), 0.5);
                    let segs = 6 + 6 * a;
                    let closed = a == 1;
                    let m = if closed { segs } else { segs + 1 };
                    for s in 0..m {
                        let ang = if closed {
                            TAU * s as f64 / segs as f64
                        } else {
                            PI * 0.75 * s as f64 / segs as f64
                        };
                        pts.push(c + DVec3::new(ang.cos(), ang.sin(), 0.0) * 1.5);
                    }
                    let mut line: Vec<u32> = (0..m as u32).map(|s| base + s).collect();
                    if closed {
                        line.push(base);
                    }
                    lines.push(line);
                }
                if lines.is_empty() {
                    lines.push(vec![0, 1]);
                    if pts[0] == pts[1] {
                        pts[1] += DVec3::X;
                    }
                }
                (pts, Vec::new(), Some(lines))
            }),
        // Cylinders.
        (8usize..20).prop_map(|n| {
            let (p, t, e) = cylinder(n);
            (p, t, Some(e))
        }),
    ]
}

fn transform_strategy() -> impl Strategy<Value = DAffine3> {
    (
        -2.0f64..2.0,
        -2.0f64..2.0,
        -1.0f64..1.0,
        -3.0f64..3.0,
        prop_oneof![Just(1.0f64), 0.5f64..2.0],
        any::<bool>(),
    )
        .prop_map(|(tx, ty, tz, angle, s, mirror)| {
            let scale = DVec3::new(if mirror { -s } else { s }, s, s);
            DAffine3::from_scale_rotation_translation(
                scale,
                DQuat::from_axis_angle(DVec3::new(0.3, -0.5, 1.0).normalize(), angle),
                DVec3::new(tx, ty, tz),
            )
        })
}

fn scene_strategy() -> impl Strategy<Value = RandomScene> {
    (
        prop::collection::vec(mesh_strategy(), 1..3),
        prop::collection::vec((0usize..8, transform_strategy()), 1..4),
    )
        .prop_map(|(meshes, objects)| {
            let n = meshes.len();
            RandomScene {
                meshes,
                objects: objects.into_iter().map(|(m, t)| (m % n, t)).collect(),
            }
        })
}

fn build(scene_desc: &RandomScene) -> Option<(Scene, Vec<ObjectId>)> {
    let mut scene = Scene::new();
    let mut ids = Vec::new();
    for (pts, tris, edges) in &scene_desc.meshes {
        let data = flat(pts);
        let desc = MeshDesc::new(Positions::packed_f64(&data), tris);
        let lines = edges.as_ref().map(|l| polylines(l));
        let desc = match &lines {
            Some((offsets, indices)) => desc.with_edges(Polylines { offsets, indices }),
            None => desc,
        };
        ids.push(scene.add_mesh(&desc).ok()?);
    }
    let mut objects = Vec::new();
    for (k, (m, t)) in scene_desc.objects.iter().enumerate() {
        objects.push(scene.add_object(ids[*m], *t, k as u64).ok()?);
    }
    Some((scene, objects))
}

fn desc_strategy() -> impl Strategy<Value = SnapDesc> {
    (
        0u32..(1 << 14),
        0.05f64..0.8,
        prop::option::of(point_strategy()),
        any::<bool>(),
        prop_oneof![Just(0.0f64), 0.1f64..0.5],
        any::<bool>(),
        any::<bool>(),
        0u8..4,
    )
        .prop_map(
            |(bits, tol, reference, plane, hysteresis, near_first, constrain, camera)| SnapDesc {
                modes: SnapModes::from_bits(bits | 1).unwrap(),
                // Camera 0: none; 1: perspective, world tolerance; 2: perspective, pixels
                // (about the same size at the scene); 3: orthographic, world tolerance.
                tolerance: if camera == 2 { tol * 100.0 } else { tol },
                tolerance_unit: if camera == 2 {
                    ToleranceUnit::Pixels
                } else {
                    ToleranceUnit::World
                },
                camera: match camera {
                    0 => None,
                    3 => Some(SnapCamera {
                        view_projection: ortho_gl(-6.0, 6.0, -6.0, 6.0, 0.1, 50.0)
                            * look_at(DVec3::new(4.0, -9.0, 7.0), DVec3::ZERO, DVec3::Z),
                        viewport: DVec2::new(1000.0, 800.0),
                    }),
                    _ => Some(SnapCamera {
                        view_projection: perspective_gl(0.8, 1.25, 0.1, 100.0)
                            * look_at(DVec3::new(3.0, -9.0, 7.0), DVec3::ZERO, DVec3::Z),
                        viewport: DVec2::new(1000.0, 800.0),
                    }),
                },
                reference,
                working_plane: plane.then(|| WorkingPlane {
                    origin: DVec3::new(0.1, -0.2, 0.25),
                    normal: DVec3::new(0.1, 0.2, 1.0),
                    u_axis: DVec3::X,
                    grid_spacing: DVec2::new(0.5, 0.75),
                }),
                hysteresis,
                priority: if near_first {
                    SnapPriority::from_order(&[SnapMode::NearFace, SnapMode::Grid, SnapMode::Ortho])
                        .unwrap()
                } else {
                    SnapPriority::default()
                },
                constrain,
                ..SnapDesc::default()
            },
        )
}

/// Cursor positions near the grid points the random geometry is built on.
fn near_grid_point() -> impl Strategy<Value = DVec3> {
    (point_strategy(), -0.3f64..0.3, -0.3f64..0.3, -0.3f64..0.3)
        .prop_map(|(p, x, y, z)| p + DVec3::new(x, y, z))
}

fn same_candidates(a: &[pickcube::SnapCandidate], b: &[pickcube::SnapCandidate]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.mode == y.mode
                && x.point == y.point
                && x.distance == y.distance
                && x.index == y.index
                && x.rule == y.rule
                && x.winner == y.winner
                && x.hits == y.hits
                && x.guide == y.guide
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn accelerated_snap_equals_brute_force(
        scene_desc in scene_strategy(),
        desc in desc_strategy(),
        path in prop::collection::vec(near_grid_point(), 1..6),
        special in prop::collection::vec(point_strategy(), 0..4),
    ) {
        let Some((scene, objects)) = build(&scene_desc) else {
            return Ok(());
        };
        let mut scene = scene;
        let snapshot = scene.commit();
        let mut fast_ctx = SnapContext::new();
        let mut slow_ctx = SnapContext::new();
        fast_ctx.special_points.set(objects[0], &special).unwrap();
        slow_ctx.special_points.set(objects[0], &special).unwrap();
        let mut fast = Vec::new();
        let mut slow = Vec::new();
        let mut counters = Default::default();
        for p in path {
            let a = snap_candidates(&snapshot, &desc, p, &mut fast_ctx, &mut counters, &mut fast).unwrap();
            let b = snap_brute_force(&snapshot, &desc, p, &mut slow_ctx, false, &mut slow).unwrap();
            prop_assert!(same_candidates(&fast, &slow), "at {p}:\nfast {fast:#?}\nslow {slow:#?}");
            prop_assert_eq!(a, b);
            // Advance both states the same way.
            let a = pickcube::snap::snap(&snapshot, &desc, p, &mut fast_ctx, &mut counters).unwrap();
            let b = snap_brute_force(&snapshot, &desc, p, &mut slow_ctx, true, &mut slow).unwrap();
            prop_assert_eq!(a, b);
            prop_assert_eq!(
                fast_ctx.hover_history().collect::<Vec<_>>(),
                slow_ctx.hover_history().collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn accelerated_ray_snap_equals_brute_force(
        scene_desc in scene_strategy(),
        desc in desc_strategy(),
        rays in prop::collection::vec(
            (near_grid_point(), (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)),
            1..5,
        ),
        special in prop::collection::vec(point_strategy(), 0..4),
    ) {
        let Some((scene, objects)) = build(&scene_desc) else {
            return Ok(());
        };
        let mut scene = scene;
        let snapshot = scene.commit();
        let mut fast_ctx = SnapContext::new();
        let mut slow_ctx = SnapContext::new();
        fast_ctx.special_points.set(objects[0], &special).unwrap();
        slow_ctx.special_points.set(objects[0], &special).unwrap();
        let (mut fast, mut slow) = (Vec::new(), Vec::new());
        let mut counters = Default::default();
        for (through, (x, y, z)) in rays {
            let dir = DVec3::new(x, y, z);
            if dir.length() < 0.1 {
                continue;
            }
            // From outside the scene through a point near the geometry.
            let ray = Ray::new(through - dir.normalize() * 8.0, dir);
            let a = pickcube::snap::snap_ray_candidates(&snapshot, &desc, &ray, &mut fast_ctx, &mut counters, &mut fast);
            let b = pickcube::snap::snap_ray_brute_force(&snapshot, &desc, &ray, &mut slow_ctx, false, &mut slow);
            let (a, b) = match (a, b) {
                (Ok(a), Ok(b)) => (a, b),
                (Err(x), Err(y)) => {
                    // A primary position behind the camera (pixel tolerance): both fail alike.
                    prop_assert_eq!(x.kind(), y.kind());
                    continue;
                }
                (a, b) => {
                    prop_assert!(false, "ray {ray:?}: {a:?} vs {b:?}");
                    unreachable!()
                }
            };
            prop_assert!(same_candidates(&fast, &slow), "ray {ray:?}:\nfast {fast:#?}\nslow {slow:#?}");
            prop_assert_eq!(a, b);
            for c in &fast {
                if desc.tolerance_unit == ToleranceUnit::World {
                    prop_assert!(c.distance <= desc.tolerance * (1.0 + desc.hysteresis));
                }
                prop_assert!(desc.modes.contains(c.mode));
            }
            let a = pickcube::snap::snap_ray(&snapshot, &desc, &ray, &mut fast_ctx, &mut counters).unwrap();
            let b = pickcube::snap::snap_ray_brute_force(&snapshot, &desc, &ray, &mut slow_ctx, true, &mut slow).unwrap();
            prop_assert_eq!(a, b);
            prop_assert_eq!(
                fast_ctx.hover_history().collect::<Vec<_>>(),
                slow_ctx.hover_history().collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn every_candidate_is_within_the_tolerance_and_ranked(
        scene_desc in scene_strategy(),
        desc in desc_strategy(),
        p in (-3.0f64..3.0, -3.0f64..3.0, -1.5f64..1.5).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
    ) {
        let Some((mut scene, _)) = build(&scene_desc) else {
            return Ok(());
        };
        let snapshot = scene.commit();
        let mut ctx = SnapContext::new();
        let mut out = Vec::new();
        let s = snap_candidates(&snapshot, &desc, p, &mut ctx, &mut Default::default(), &mut out).unwrap();
        prop_assert_eq!(s.is_some(), !out.is_empty());
        if let Some(s) = s {
            // Constrained: the winner's point projected onto an enabled line through the
            // reference, and no enabled line is nearer to the winner's point.
            match s.constraint {
                Some(c) => {
                    let r = desc.reference.unwrap();
                    prop_assert!(desc.constrain && desc.modes.contains(c.mode));
                    prop_assert_eq!(c.unconstrained, out[0].point);
                    let (u, v, n) = match desc.working_plane {
                        Some(wp) => {
                            let n = wp.normal.normalize();
                            let u = (wp.u_axis - n * wp.u_axis.dot(n)).normalize();
                            (u, n.cross(u), n)
                        }
                        None => (DVec3::X, DVec3::Y, DVec3::Z),
                    };
                    let dir = match c.mode {
                        SnapMode::Ortho => [u, v, n][c.index as usize],
                        _ => {
                            let a = (c.index as f64 * desc.polar_step_degrees).to_radians();
                            u * a.cos() + v * a.sin()
                        }
                    };
                    let rel = c.unconstrained - r;
                    prop_assert!((s.point - (r + dir * rel.dot(dir))).length() <= 1e-9 * (1.0 + rel.length()));
                    prop_assert!(((s.point - r).cross(dir)).length() <= 1e-9 * (1.0 + rel.length()));
                    let off = (rel - dir * rel.dot(dir)).length();
                    let mut lines = Vec::new();
                    if desc.modes.contains(SnapMode::Ortho) {
                        lines.extend([u, v, n]);
                    }
                    if desc.modes.contains(SnapMode::Polar) {
                        let count = (360.0 / desc.polar_step_degrees).ceil() as u32;
                        for k in 0..count {
                            let a = (k as f64 * desc.polar_step_degrees).to_radians();
                            lines.push(u * a.cos() + v * a.sin());
                        }
                    }
                    for d in lines {
                        prop_assert!((rel - d * rel.dot(d)).length() >= off - 1e-9 * (1.0 + rel.length()));
                    }
                }
                None => {
                    prop_assert_eq!(s.point, out[0].point);
                    let constrainable = desc.constrain
                        && desc.reference.is_some_and(|r| r != s.point)
                        && (desc.modes.contains(SnapMode::Ortho) || desc.modes.contains(SnapMode::Polar))
                        && !matches!(s.mode, SnapMode::Ortho | SnapMode::Polar);
                    prop_assert!(!constrainable, "{s:?} should be constrained");
                }
            }
        }
        let tolerance = desc.world_tolerance(p).unwrap_or(f64::INFINITY);
        for c in &out {
            prop_assert!(c.distance <= tolerance);
            prop_assert!((c.point.distance(p) - c.distance).abs() <= 1e-9 * (1.0 + p.length()));
            prop_assert!(desc.modes.contains(c.mode));
        }
        if let Some(first) = out.first() {
            // A near snap wins only when there is no precise candidate.
            if first.mode.is_near() {
                prop_assert!(out.iter().all(|c| c.mode.is_near()));
            }
        }
    }
}

/// Snaps along a path with a cached and an uncached context: identical candidate lists and
/// results. Returns the cached context's neutral-zone hits.
fn cached_equals_uncached(snapshot: &Snapshot, desc: &SnapDesc, path: &[DVec3]) -> u64 {
    let mut cached = SnapContext::new();
    let mut uncached = SnapContext::new();
    uncached.coherence = false;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut counters = Default::default();
    for &p in path {
        let x = snap_candidates(snapshot, desc, p, &mut cached, &mut counters, &mut a).unwrap();
        let y = snap_candidates(snapshot, desc, p, &mut uncached, &mut counters, &mut b).unwrap();
        assert!(
            same_candidates(&a, &b),
            "at {p}:\ncached {a:#?}\nuncached {b:#?}"
        );
        assert_eq!(x, y, "at {p}");
        let x = pickcube::snap::snap(snapshot, desc, p, &mut cached, &mut counters).unwrap();
        let y = pickcube::snap::snap(snapshot, desc, p, &mut uncached, &mut counters).unwrap();
        assert_eq!(x, y, "at {p}");
    }
    assert_eq!(uncached.neutral_zone_hits(), 0);
    cached.neutral_zone_hits()
}

#[test]
fn snapping_reuses_the_neutral_zone_and_equals_uncached_snaps() {
    let (pts, tris) = plate_with_hole(16);
    let (sp, sl) = sketch();
    let mut scene = Scene::new();
    let plate = add_mesh(&mut scene, &pts, &tris, None);
    let sketch_mesh = add_mesh(&mut scene, &sp, &[], Some(&sl));
    let plate_object = scene.add_object(plate, DAffine3::IDENTITY, 1).unwrap();
    scene
        .add_object(
            sketch_mesh,
            DAffine3::from_translation(DVec3::new(0.0, 12.0, 2.0)),
            2,
        )
        .unwrap();
    let snapshot = scene.commit();
    // Hover high above the plate, descend onto the top face, cross the hole and the corner,
    // and rise again; grid, ortho and polar snaps stay on throughout.
    let mut path = Vec::new();
    for i in 0..400 {
        let t = i as f64 / 399.0;
        let z = 2.0 + 6.0 * (2.0 * t - 1.0).abs().powi(3);
        path.push(DVec3::new(
            1.0 + 9.5 * t,
            1.0 + 4.0 * t + 2.0 * (7.0 * t).sin(),
            z,
        ));
    }
    let desc = SnapDesc {
        reference: Some(DVec3::new(3.0, 3.0, 2.0)),
        working_plane: Some(WorkingPlane {
            origin: DVec3::new(0.0, 0.0, 2.0),
            ..WorkingPlane::xy(0.5)
        }),
        ..world_desc(SnapModes::ALL, 0.1)
    };
    let hits = cached_equals_uncached(&snapshot, &desc, &path);
    assert!(hits > 100, "the zone answered only {hits} of 800 snaps");
    // Pixel tolerance with a camera, special points and hysteresis.
    let camera = SnapCamera {
        view_projection: perspective_gl(0.8, 1.0, 0.1, 200.0)
            * look_at(
                DVec3::new(5.0, -20.0, 30.0),
                DVec3::new(5.0, 5.0, 0.0),
                DVec3::Z,
            ),
        viewport: DVec2::new(1000.0, 1000.0),
    };
    let pixels = SnapDesc {
        tolerance: 6.0,
        tolerance_unit: ToleranceUnit::Pixels,
        camera: Some(camera),
        hysteresis: 0.3,
        ..desc
    };
    assert!(cached_equals_uncached(&snapshot, &pixels, &path) > 100);

    // Through a cursor: the cache hits show in the statistics; a cursor with coherence off
    // gives the same snaps without them.
    let mut on = cursor();
    let mut off = Cursor::with_options(
        PickRequest::default(),
        pickcube::CursorOptions {
            coherence: false,
            ..Default::default()
        },
    )
    .unwrap();
    let (mut c_on, mut c_off) = (SnapContext::new(), SnapContext::new());
    c_on.special_points
        .set(plate_object, &[DVec3::new(9.0, 3.0, 5.0)])
        .unwrap();
    c_off
        .special_points
        .set(plate_object, &[DVec3::new(9.0, 3.0, 5.0)])
        .unwrap();
    for (i, &p) in path.iter().enumerate() {
        if i == 200 {
            // Changing the special points drops the zone.
            for c in [&mut c_on, &mut c_off] {
                c.special_points
                    .set(plate_object, &[DVec3::new(6.0, 3.5, 4.0)])
                    .unwrap();
            }
        }
        let a = on.snap(&snapshot, p, &desc, &mut c_on).unwrap();
        let b = off.snap(&snapshot, p, &desc, &mut c_off).unwrap();
        assert_eq!(a, b, "at {p}");
    }
    assert!(on.stats().cache_hits > 100, "{:?}", on.stats());
    assert_eq!(off.stats().cache_hits, 0);
    assert_eq!(c_off.neutral_zone_hits(), 0);
    assert!(c_on.neutral_zone_measurements() > 0);

    // A hand moving about a room (inside a 20-unit box, away from the walls, then up to a
    // corner): the zone skips the room's trees, so the cached cursor visits fewer nodes.
    let s = 10.0;
    let corners: Vec<DVec3> = (0..8)
        .map(|k| {
            DVec3::new(
                if k & 1 == 0 { -s } else { s },
                if k & 2 == 0 { -s } else { s },
                if k & 4 == 0 { -s } else { s },
            )
        })
        .collect();
    let room_tris = [
        0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
        1, 3, 5, 3, 7, 5,
    ];
    let mut room_scene = Scene::new();
    let room = add_mesh(&mut room_scene, &corners, &room_tris, None);
    room_scene.add_object(room, DAffine3::IDENTITY, 0).unwrap();
    let room_snapshot = room_scene.commit();
    let hand: Vec<DVec3> = (0..300)
        .map(|i| {
            let t = i as f64 / 299.0;
            let wander = DVec3::new(3.0 * (5.0 * t).sin(), 2.0 * (3.0 * t).cos(), -1.0 + 2.0 * t);
            wander.lerp(DVec3::splat(9.95), t.powi(8))
        })
        .collect();
    let room_desc = world_desc(SnapModes::ALL, 0.1);
    assert!(cached_equals_uncached(&room_snapshot, &room_desc, &hand) > 250);
    let (mut on, mut off) = (
        cursor(),
        Cursor::with_options(
            PickRequest::default(),
            pickcube::CursorOptions {
                coherence: false,
                ..Default::default()
            },
        )
        .unwrap(),
    );
    let (mut c_on, mut c_off) = (SnapContext::new(), SnapContext::new());
    let mut last = None;
    for &p in &hand {
        let a = on.snap(&room_snapshot, p, &room_desc, &mut c_on).unwrap();
        let b = off.snap(&room_snapshot, p, &room_desc, &mut c_off).unwrap();
        assert_eq!(a, b);
        last = a;
    }
    assert_eq!(last.unwrap().mode, SnapMode::Endpoint);
    assert!(
        on.stats().nodes_visited * 2 < off.stats().nodes_visited,
        "{:?} vs {:?}",
        on.stats(),
        off.stats()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn cached_snaps_equal_uncached_along_random_walks(
        scene_desc in scene_strategy(),
        desc in desc_strategy(),
        start in near_grid_point(),
        steps in prop::collection::vec((-0.06f64..0.06, -0.06f64..0.06, -0.06f64..0.06), 5..40),
        edit_at in 0usize..40,
    ) {
        let Some((mut scene, objects)) = build(&scene_desc) else {
            return Ok(());
        };
        let mut snapshot = scene.commit();
        let mut cached = SnapContext::new();
        let mut uncached = SnapContext::new();
        uncached.coherence = false;
        let (mut a, mut b, mut slow) = (Vec::new(), Vec::new(), Vec::new());
        let mut counters = Default::default();
        let mut p = start;
        for (i, (x, y, z)) in steps.into_iter().enumerate() {
            if i == edit_at {
                // An edit: the first object moves a little.
                scene.set_transform(objects[0], DAffine3::from_translation(DVec3::new(0.05, 0.0, 0.02))).unwrap();
                snapshot = scene.commit();
            }
            p += DVec3::new(x, y, z);
            let r = snap_candidates(&snapshot, &desc, p, &mut cached, &mut counters, &mut a).unwrap();
            let s = snap_candidates(&snapshot, &desc, p, &mut uncached, &mut counters, &mut b).unwrap();
            prop_assert!(same_candidates(&a, &b), "at {p}:\ncached {a:#?}\nuncached {b:#?}");
            prop_assert_eq!(r, s);
            let o = snap_brute_force(&snapshot, &desc, p, &mut SnapContext::new(), false, &mut slow).unwrap();
            prop_assert_eq!(r, o);
        }
    }
}

/// A cursor move: a small step, a jitter in place, a rest or a jump (scene units).
fn cursor_move_strategy() -> impl Strategy<Value = DVec3> {
    let d = || (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| DVec3::new(x, y, z));
    prop_oneof![
        6 => d().prop_map(|v| v * 0.03),
        2 => d().prop_map(|v| v * 1e-4),
        1 => Just(DVec3::ZERO),
        1 => d().prop_map(|v| v * 2.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A context that keeps its gather lists (and neutral zone) from snap to snap, driven along
    /// a cursor path with scene and context edits between the steps, snaps exactly as the
    /// brute-force oracle and as a context without coherence, all three updating their hover
    /// history and previous winner alike.
    #[test]
    fn kept_gather_lists_snap_as_the_oracle_along_cursor_paths_with_edits(
        scene_desc in scene_strategy(),
        desc in desc_strategy(),
        start in near_grid_point(),
        moves in prop::collection::vec(cursor_move_strategy(), 10..40),
        edits in prop::collection::vec((0usize..40, 0u8..7, -0.2f64..0.2), 1..6),
    ) {
        let Some((mut scene, objects)) = build(&scene_desc) else {
            return Ok(());
        };
        let mut snapshot = scene.commit();
        let mut cached = SnapContext::new();
        let mut uncached = SnapContext::new();
        uncached.coherence = false;
        let mut oracle = SnapContext::new();
        let (mut fast, mut slow) = (Vec::new(), Vec::new());
        let mut counters = Default::default();
        let mut p = start;
        for (i, step) in moves.into_iter().enumerate() {
            for &(_, kind, amount) in edits.iter().filter(|e| e.0 == i) {
                let object = objects[i % objects.len()];
                match kind {
                    // (The object may have been removed by an earlier edit.)
                    0 => {
                        if let Ok(t) = scene.transform(object) {
                            let shift = DVec3::new(amount, 0.0, amount * 0.5);
                            let turn = DAffine3::from_rotation_z(amount * 10.0);
                            scene.set_transform(object, DAffine3::from_translation(shift) * turn * t).unwrap();
                        }
                    }
                    6 => {
                        // A new object centred on the cursor: geometry appears right there.
                        if let Some(o) = snapshot.object(object) {
                            let (lo, hi) = o.world_bounds();
                            let t = scene.transform(object).unwrap();
                            let centred = DAffine3::from_translation(p - (lo + hi) * 0.5) * t;
                            // (Refused for a mesh without bounds.)
                            let _ = scene.add_object(o.mesh_id(), centred, 99);
                        }
                    }
                    1 => {
                        let _ = scene.set_mask(object, if amount < 0.0 { 0 } else { u32::MAX });
                    }
                    2 => {
                        let _ = scene.remove_object(object);
                    }
                    3 => {
                        for ctx in [&mut cached, &mut uncached, &mut oracle] {
                            ctx.special_points.set(object, &[p + DVec3::splat(amount * 0.1)]).unwrap();
                        }
                    }
                    4 => {
                        for ctx in [&mut cached, &mut uncached, &mut oracle] {
                            ctx.circle_fit_tolerance = 1e-3 * (1.0 + amount.abs() * 10.0);
                        }
                    }
                    _ => {
                        let mesh = snapshot.object(object).map(|o| o.mesh_id());
                        if let Some(mesh) = mesh {
                            let circle = EdgeCircle {
                                edge: 0,
                                centre: p,
                                normal: DVec3::Z,
                                radius: 0.5 + amount.abs(),
                            };
                            for ctx in [&mut cached, &mut uncached, &mut oracle] {
                                ctx.set_edge_circles(mesh, &[circle]).unwrap();
                            }
                        }
                    }
                }
                snapshot = scene.commit();
            }
            p += step;
            let a = pickcube::snap::snap(&snapshot, &desc, p, &mut cached, &mut counters).unwrap();
            let b = pickcube::snap::snap(&snapshot, &desc, p, &mut uncached, &mut counters).unwrap();
            let o = snap_brute_force(&snapshot, &desc, p, &mut oracle, true, &mut slow).unwrap();
            prop_assert_eq!(a, b, "at step {} ({})", i, p);
            prop_assert_eq!(a, o, "at step {} ({})", i, p);
            // The candidate lists too (they do not change the context's state).
            let x = snap_candidates(&snapshot, &desc, p, &mut cached, &mut counters, &mut fast).unwrap();
            let y = snap_brute_force(&snapshot, &desc, p, &mut oracle, false, &mut slow).unwrap();
            prop_assert!(same_candidates(&fast, &slow), "at {}:\nkept {:#?}\noracle {:#?}", p, fast, slow);
            prop_assert_eq!(x, y);
        }
    }
}

#[test]
fn dense_region_matches_the_oracle_with_the_intersection_budget() {
    // Many crossing lines inside the tolerance: more than the pairing budget.
    let mut pts = Vec::new();
    let mut lines = Vec::new();
    for k in 0..60u32 {
        let a = k as f64 * PI / 60.0;
        let d = DVec3::new(a.cos(), a.sin(), 0.0);
        pts.push(d * -1.0 + DVec3::new(0.01 * k as f64, 0.0, 0.0));
        pts.push(d + DVec3::new(0.01 * k as f64, 0.0, 0.0));
        lines.push(vec![2 * k, 2 * k + 1]);
    }
    let (cp, ct, ce) = cylinder(256);
    let mut scene = Scene::new();
    let m1 = add_mesh(&mut scene, &pts, &[], Some(&lines));
    let m2 = add_mesh(&mut scene, &cp, &ct, Some(&ce));
    scene.add_object(m1, DAffine3::IDENTITY, 0).unwrap();
    scene
        .add_object(
            m2,
            DAffine3::from_translation(DVec3::new(0.0, 0.0, -1.0)),
            1,
        )
        .unwrap();
    let snapshot = scene.commit();
    let desc = SnapDesc {
        reference: Some(DVec3::new(0.3, -0.2, 0.0)),
        working_plane: Some(WorkingPlane::xy(0.25)),
        ..world_desc(SnapModes::ALL, 0.5)
    };
    for p in [
        DVec3::new(0.2, 0.1, 0.0),
        DVec3::new(0.9, 0.2, 0.5),
        DVec3::new(0.0, 1.0, 1.0),
    ] {
        let (mut fast, mut slow) = (Vec::new(), Vec::new());
        let a = snap_candidates(
            &snapshot,
            &desc,
            p,
            &mut SnapContext::new(),
            &mut Default::default(),
            &mut fast,
        )
        .unwrap();
        let b = snap_brute_force(
            &snapshot,
            &desc,
            p,
            &mut SnapContext::new(),
            false,
            &mut slow,
        )
        .unwrap();
        assert!(same_candidates(&fast, &slow), "at {p}");
        assert_eq!(a, b);
        if p.z == 0.0 {
            assert!(fast.iter().any(|c| c.mode == SnapMode::Intersection));
        }
    }
}
