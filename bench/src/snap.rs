//! `snap`: snapping with every mode on, along a cursor path over a CAD-like model (a plate of
//! slotted cells: planar faces, long thin triangles, arcs), against a plain pick on the same
//! path (issue 5: target ≤ 3× the pick's cost).
//!
//! Before timing, a sample of the path is snapped with `pickcube::snap::snap_brute_force`
//! (every primitive, same ranking) and compared mode for mode and point for point.

use glam::{DVec2, DVec3};
use pickcube::snap::{SnapContext, SnapDesc, SnapModes, WorkingPlane, snap_brute_force};
use pickcube::{Cursor, MeshDesc, PickRequest, Positions, Scene};

use crate::cad::CadModel;
use crate::cli::Options;
use crate::report::{Record, Value};
use crate::timing;

/// Plate sizes (cells in x × y) per run: about 1M triangles in the full run.
fn plate_cells(options: &Options) -> (usize, usize) {
    if options.quick { (30, 40) } else { (90, 90) }
}

pub fn run(options: &Options) -> Vec<Record> {
    let (nx, ny) = plate_cells(options);
    let model = CadModel::slotted_plate(nx, ny, 12);
    let triangles = model.triangles.len() / 3;
    let (snapshot, build_ms, bytes_per_triangle) = {
        let ((snapshot, bytes), ms) = timing::time_ms(|| {
            let mut scene = Scene::new();
            let desc = MeshDesc::new(Positions::packed_f32(&model.positions), &model.triangles);
            let mesh = scene.add_mesh(&desc).expect("the CAD model is valid");
            let bytes = scene.mesh(mesh).expect("just added").memory_bytes();
            scene
                .add_object(mesh, glam::DAffine3::IDENTITY, 0)
                .expect("identity is valid");
            (scene.commit(), bytes)
        });
        (snapshot, ms, bytes as f64 / triangles as f64)
    };
    let (lo, hi) = bounds(&model.positions);
    // Tolerance: a fifth of a slot's width, as a CAD user sets it in pixels at this zoom.
    let tolerance = 0.025;
    let count = options
        .queries
        .unwrap_or(if options.quick { 4_000 } else { 20_000 });
    let path = plate_path(lo, hi, count, tolerance * 0.25);
    println!(
        "snap: slotted plate {nx}×{ny} cells, {triangles} triangles, built in {build_ms:.1} ms, {bytes_per_triangle:.1} B/tri; \
         tolerance {tolerance}, {count} path points at 0.25·tolerance per step"
    );

    let desc = SnapDesc {
        modes: SnapModes::ALL,
        tolerance,
        // A reference point off the plate, as after clicking a first polyline point there:
        // perpendicular, parallel, extension, ortho and polar candidates all come into play.
        reference: Some(DVec3::new(lo.x - 0.37, lo.y - 0.29, hi.z)),
        working_plane: Some(WorkingPlane {
            origin: DVec3::new(0.0, 0.0, hi.z),
            normal: DVec3::Z,
            u_axis: DVec3::X,
            grid_spacing: DVec2::splat(0.1),
        }),
        ..SnapDesc::default()
    };
    let request = PickRequest {
        pick_distance: tolerance,
        ..PickRequest::default()
    };

    // Check: the accelerated snap equals the brute-force snap on a sample of the path (the
    // brute force scans the whole model, so only a prefix is checked).
    let checks = options
        .checks
        .unwrap_or(if options.quick { 100 } else { 300 })
        .min(path.len());
    let mut mismatches = 0;
    {
        let mut fast = SnapContext::default();
        let mut slow = SnapContext::default();
        let mut counters = Default::default();
        let mut out = Vec::new();
        for &p in &path[..checks] {
            let a = pickcube::snap::snap(&snapshot, &desc, p, &mut fast, &mut counters)
                .expect("valid snap");
            let b = snap_brute_force(&snapshot, &desc, p, &mut slow, true, &mut out)
                .expect("valid snap");
            let same = match (&a, &b) {
                (None, None) => true,
                (Some(a), Some(b)) => {
                    a.mode == b.mode && a.point.distance(b.point) <= 1e-9 * (1.0 + b.point.length())
                }
                _ => false,
            };
            mismatches += usize::from(!same);
        }
    }
    println!(
        "    check: accelerated vs brute-force snap differ at {mismatches} of {checks} path points"
    );

    let mut picker = Cursor::new(request).expect("valid request");
    let pick = timing::time_each(&path, |&p| {
        std::hint::black_box(picker.pick(&snapshot, p).expect("valid pick"));
    });
    let mut snapper = Cursor::new(request).expect("valid request");
    let mut context = SnapContext::default();
    // The first snap on a mesh derives its snap features (midpoints, centroids, circle fits)
    // once; time that separately so the per-snap figures are the steady state.
    let (_, features_ms) = timing::time_ms(|| {
        snapper
            .snap(&snapshot, path[0], &desc, &mut context)
            .expect("valid snap")
    });
    println!("    snap features derived on first use in {features_ms:.1} ms");
    let mut kinds = std::collections::BTreeMap::<String, usize>::new();
    let snap = timing::time_each(&path, |&p| {
        let s = snapper
            .snap(&snapshot, p, &desc, &mut context)
            .expect("valid snap");
        *kinds
            .entry(s.map_or("none".into(), |s| format!("{:?}", s.mode)))
            .or_default() += 1;
    });
    let ratio = snap.mean_us / pick.mean_us;
    println!("    snapped modes along the path: {kinds:?}");
    println!("    snap / pick mean cost: {ratio:.2}× (target ≤ 3×)");

    let record = |system: &str,
                  stats: &timing::LatencyStats,
                  mismatches: Option<usize>,
                  checked: Option<usize>| Record {
        scenario: "cad_path".into(),
        system: system.into(),
        triangles,
        pick_distance: tolerance,
        mean_us: stats.mean_us,
        p50_us: stats.p50_us,
        p99_us: stats.p99_us,
        build_ms,
        bytes_per_triangle,
        mismatches,
        checked,
        extra: vec![("snap_over_pick".into(), Value::Number(ratio))],
    };
    vec![
        record("pickcube-pick", &pick, None, None),
        record("pickcube-snap", &snap, Some(mismatches), Some(checks)),
    ]
}

fn bounds(positions: &[f32]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in positions.chunks_exact(3) {
        let p = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo, hi)
}

/// A boustrophedon sweep just above the plate's top face, `step` apart, wandering a little in
/// height so the cursor alternates between touching the surface and hovering.
fn plate_path(lo: DVec3, hi: DVec3, count: usize, step: f64) -> Vec<DVec3> {
    let mut points = Vec::with_capacity(count);
    let width = hi.x - lo.x;
    let mut x = lo.x;
    let mut y = lo.y + 0.02;
    let mut direction = 1.0;
    for k in 0..count {
        let z = hi.z + 0.004 * (1.0 + (k as f64 * 0.05).sin());
        points.push(DVec3::new(x, y, z));
        x += direction * step;
        if x > lo.x + width || x < lo.x {
            direction = -direction;
            x = x.clamp(lo.x, hi.x);
            y += 0.083;
            if y > hi.y {
                y = lo.y + 0.02;
            }
        }
    }
    points
}
