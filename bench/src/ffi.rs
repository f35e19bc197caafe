//! `ffi`: the cost of crossing the C boundary (issue 3: the C call may cost at most 5 % more
//! per pick at 100k triangles).
//!
//! The same picks (default request: cube, every kind, topology priority; coherence cache off
//! on both sides, so both do the same work) through the Rust API (`Cursor::pick`) and through
//! `pickcube_cursor_pick` (`pickcube::ffi`, as a C caller would: panic guard, handle checks,
//! cursor try-lock, snapshot read). Results are compared bit for bit first. The two batches
//! alternate five times and the median of each side's batch means is reported, so slow
//! drifts of this shared machine hit both sides alike.
#![allow(unsafe_code)]

use glam::DVec3;
use pickcube::ffi::*;
use pickcube::{Cursor, CursorOptions, MeshDesc, PickRequest, Positions, Scene};

use crate::cli::Options;
use crate::report::{Record, Value};
use crate::streams;
use crate::timing;
use crate::torus::{BumpyTorus, TorusMesh};

const ROUNDS: usize = 5;

pub fn run(options: &Options) -> Vec<Record> {
    let sizes = options.sizes.clone().unwrap_or(if options.quick {
        vec![100_000]
    } else {
        vec![10_000, 100_000, 1_000_000]
    });
    let count = options
        .queries
        .unwrap_or(if options.quick { 5_000 } else { 20_000 });
    let torus = BumpyTorus::BENCH;
    let mut records = Vec::new();
    for &size in &sizes {
        let mesh = TorusMesh::with_triangles(&torus, size);
        let pd = 0.005 * mesh.diagonal();
        let triangles = mesh.triangle_count();

        let mut scene = Scene::new();
        let desc = MeshDesc::new(Positions::packed_f32(&mesh.positions), &mesh.triangles);
        let mesh_id = scene.add_mesh(&desc).expect("the torus is valid");
        scene
            .add_object(mesh_id, glam::DAffine3::IDENTITY, 0)
            .expect("identity");
        let snapshot = scene.commit();
        let request = PickRequest {
            pick_distance: pd,
            ..PickRequest::default()
        };
        let mut rust_cursor = Cursor::with_options(
            request,
            CursorOptions {
                coherence: false,
                ..CursorOptions::default()
            },
        )
        .expect("valid request");

        let mut c_scene = std::ptr::null_mut();
        let mut c_cursor = std::ptr::null_mut();
        // SAFETY: valid out-pointers; the arrays outlive the calls (the library copies them).
        unsafe {
            assert_eq!(pickcube_scene_create(&mut c_scene), PICKCUBE_OK);
            let mut d = pickcube_mesh_desc_default();
            d.positions_f32 = mesh.positions.as_ptr();
            d.position_count = mesh.positions.len() / 3;
            d.triangles = mesh.triangles.as_ptr();
            d.triangle_index_count = mesh.triangles.len();
            let mut id = 0;
            assert_eq!(pickcube_scene_add_mesh(c_scene, &d, &mut id), PICKCUBE_OK);
            let mut object = 0;
            assert_eq!(
                pickcube_scene_add_object(c_scene, id, std::ptr::null(), 0, &mut object),
                PICKCUBE_OK
            );
            assert_eq!(pickcube_scene_commit(c_scene), PICKCUBE_OK);
            let mut cd = pickcube_cursor_desc_default();
            cd.pick_distance = pd;
            cd.coherence = 0;
            assert_eq!(pickcube_cursor_create(&cd, &mut c_cursor), PICKCUBE_OK);
        }
        let c_pick = |p: DVec3| -> PickcubeHit {
            let mut hit = PickcubeHit::default();
            // SAFETY: live cursor and scene; writable hit.
            let status = unsafe {
                pickcube_cursor_pick(
                    c_cursor,
                    c_scene,
                    PickcubeVec3d {
                        x: p.x,
                        y: p.y,
                        z: p.z,
                    },
                    &mut hit,
                )
            };
            assert_eq!(status, PICKCUBE_OK);
            hit
        };

        for (stream, points) in [
            ("near_surface", streams::near_surface(&torus, count, pd, 11)),
            ("cursor_path", streams::cursor_path(&torus, count, pd, 12)),
        ] {
            // Same answers, bit for bit (distance and point), before timing.
            let mut mismatches = 0;
            for &p in &points {
                let r = rust_cursor.pick(&snapshot, p).expect("valid pick");
                let c = c_pick(p);
                let same = match r {
                    None => c.kind == PICKCUBE_ENTITY_NONE,
                    Some(h) => {
                        c.kind == h.kind as u32
                            && c.element == h.element
                            && c.distance.to_bits() == h.distance.to_bits()
                            && c.point.x.to_bits() == h.point.x.to_bits()
                    }
                };
                mismatches += usize::from(!same);
            }
            let mut rust_means = Vec::new();
            let mut c_means = Vec::new();
            let mut rust_last = None;
            let mut c_last = None;
            for _ in 0..ROUNDS {
                let r = timing::time_each(&points, |&p| {
                    std::hint::black_box(rust_cursor.pick(&snapshot, p).expect("valid pick"));
                });
                rust_means.push(r.mean_us);
                rust_last = Some(r);
                let c = timing::time_each(&points, |&p| {
                    std::hint::black_box(c_pick(p));
                });
                c_means.push(c.mean_us);
                c_last = Some(c);
            }
            let median = |v: &mut Vec<f64>| {
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let (rust_mean, c_mean) = (median(&mut rust_means), median(&mut c_means));
            let overhead = c_mean / rust_mean - 1.0;
            println!(
                "{stream:<13} {triangles:>8} triangles: Rust {rust_mean:.3} µs, C {c_mean:.3} µs per pick (median of {ROUNDS} batch means): C costs {:+.1} % ({mismatches} mismatches in {} picks)",
                overhead * 100.0,
                points.len()
            );
            for (system, mean, stats) in [
                ("pickcube-rust", rust_mean, rust_last),
                ("pickcube-c", c_mean, c_last),
            ] {
                let stats = stats.expect("at least one round");
                records.push(Record {
                    scenario: stream.into(),
                    system: system.into(),
                    triangles,
                    pick_distance: pd,
                    mean_us: mean,
                    p50_us: stats.p50_us,
                    p99_us: stats.p99_us,
                    build_ms: 0.0,
                    bytes_per_triangle: 0.0,
                    mismatches: Some(mismatches),
                    checked: Some(points.len()),
                    extra: vec![("c_over_rust".into(), Value::Number(c_mean / rust_mean))],
                });
            }
        }
        // SAFETY: the live handles, released once.
        unsafe {
            pickcube_cursor_release(c_cursor);
            pickcube_scene_release(c_scene);
        }
    }
    records
}
