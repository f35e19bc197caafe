//! Every query against the brute-force oracle on random scenes: random meshes (degenerate and
//! sliver triangles, duplicate vertices, point-only and edge-only meshes, open and closed boxes),
//! transforms with non-uniform scale, shear and mirroring, cube and sphere, every filter and
//! both priorities.

mod common;

use common::*;
use glam::{DAffine3, DVec3};
use pickcube::{EntityKind, Ray, Scene, oracle, query};
use proptest::prelude::{ProptestConfig, any, proptest};

/// Query points: uniform in the scene's neighbourhood, and near mesh positions (where ties,
/// corners and edges are).
fn query_points(
    rng: &mut Rng,
    scene: &RandomScene,
    snapshot: &pickcube::Snapshot,
    offset: DVec3,
    n: usize,
) -> Vec<DVec3> {
    let objects: Vec<_> = snapshot.objects().collect();
    let mut points = Vec::with_capacity(n);
    for _ in 0..n {
        let p = if rng.chance(0.5) || objects.is_empty() {
            offset + rng.vec(-4.0, 4.0)
        } else {
            let o = objects[rng.below(objects.len())];
            let data = &scene
                .meshes
                .iter()
                .find(|m| m.0 == o.mesh_id())
                .expect("mesh")
                .1;
            let count = data.positions.len() / 3;
            let i = rng.below(count);
            let local = DVec3::new(
                data.positions[3 * i] as f64,
                data.positions[3 * i + 1] as f64,
                data.positions[3 * i + 2] as f64,
            );
            o.mesh_to_world(local) + rng.vec(-0.3, 0.3)
        };
        points.push(p);
    }
    points
}

/// A ray pick and a raycast (with the request's object mask) along `ray`, each checked
/// against the oracle; returns both.
fn check_rays(
    snapshot: &pickcube::Snapshot,
    request: &pickcube::PickRequest,
    ray: &Ray,
    scratch: &mut query::QueryScratch,
    context: &str,
) -> (Option<pickcube::Hit>, Option<pickcube::Hit>) {
    let got = query::pick_ray(snapshot, request, ray, scratch).expect("valid ray");
    let want = oracle::pick_ray(snapshot, request, ray).expect("valid ray");
    assert_same_hit(got.as_ref(), want.as_ref(), &format!("{context}: ray pick"));
    let mask = request.object_mask;
    let cast = query::raycast(snapshot, ray, mask, scratch).expect("valid ray");
    let want = oracle::raycast(snapshot, ray, mask).expect("valid ray");
    assert_same_hit(
        cast.as_ref(),
        want.as_ref(),
        &format!("{context}: raycast, mask {mask}"),
    );
    (got, cast)
}

fn check_scene(seed: u64, offset: DVec3) {
    let mut rng = Rng::new(seed);
    let mut scene = random_scene(&mut rng, offset);
    let snapshot = scene.scene.commit();
    let mut scratch = query::QueryScratch::default();
    let mut all = Vec::new();
    for q in 0..24 {
        let request = random_request(&mut rng);
        let points = query_points(&mut rng, &scene, &snapshot, offset, 4);
        for (k, &p) in points.iter().enumerate() {
            let context = format!("seed {seed}, query {q}.{k} at {p}, {request:?}");
            let got = query::pick(&snapshot, &request, p, &mut scratch).expect("valid query");
            let want = oracle::pick(&snapshot, &request, p).expect("valid query");
            assert_same_hit(got.as_ref(), want.as_ref(), &context);

            query::pick_all(&snapshot, &request, p, &mut scratch, &mut all).expect("valid query");
            let want_all = oracle::pick_all(&snapshot, &request, p).expect("valid query");
            assert_eq!(
                all.len(),
                want_all.len(),
                "{context}: pick_all count\n got  {all:?}\n want {want_all:?}"
            );
            for (i, (g, w)) in all.iter().zip(&want_all).enumerate() {
                assert_same_hit(Some(g), Some(w), &format!("{context}: pick_all[{i}]"));
            }
            if let Some(hit) = got {
                assert!(
                    request.filter.contains(hit.kind),
                    "{context}: filtered kind returned"
                );
                if hit.kind == EntityKind::Face {
                    let data = &scene
                        .meshes
                        .iter()
                        .find(|m| m.0 == hit.mesh)
                        .expect("mesh")
                        .1;
                    assert!(
                        !is_degenerate_input(data, hit.triangle),
                        "{context}: degenerate triangle reported"
                    );
                }
            }
        }
        // Rays from outside toward the scene, and rays from query points.
        let origin = offset + rng.vec(-6.0, 6.0);
        let target = points[0];
        let mut ray = Ray::new(origin, target - origin);
        if rng.chance(0.2) {
            ray.max_distance = rng.range(0.5, 8.0);
        }
        check_rays(
            &snapshot,
            &request,
            &ray,
            &mut scratch,
            &format!("seed {seed}, ray {q} {ray:?}, {request:?}"),
        );
    }
    // Edits between commits: move, hide and remove objects, then check again.
    let ids: Vec<_> = snapshot.objects().map(|o| o.id()).collect();
    for &id in &ids {
        match rng.below(4) {
            0 => scene.scene.set_transform(id, {
                let mut t = random_transform(&mut rng);
                t.translation += offset;
                t
            }),
            1 => scene.scene.set_mask(id, 0),
            2 => scene.scene.remove_object(id),
            _ => Ok(()),
        }
        .expect("live object");
    }
    let snapshot = scene.scene.commit();
    for _ in 0..16 {
        let request = random_request(&mut rng);
        for p in query_points(&mut rng, &scene, &snapshot, offset, 4) {
            let got = query::pick(&snapshot, &request, p, &mut scratch).expect("valid query");
            let want = oracle::pick(&snapshot, &request, p).expect("valid query");
            assert_same_hit(
                got.as_ref(),
                want.as_ref(),
                &format!("seed {seed} after edits at {p}, {request:?}"),
            );
        }
    }
}

fn is_degenerate_input(data: &MeshData, triangle: u32) -> bool {
    let t = &data.triangles[3 * triangle as usize..3 * triangle as usize + 3];
    let p = |i: u32| {
        DVec3::new(
            data.positions[3 * i as usize] as f64,
            data.positions[3 * i as usize + 1] as f64,
            data.positions[3 * i as usize + 2] as f64,
        )
    };
    let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
    (b - a).cross(c - a).length() == 0.0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, .. ProptestConfig::default() })]

    #[test]
    fn picks_match_the_brute_force_oracle(seed in any::<u64>()) {
        check_scene(seed, DVec3::ZERO);
    }

    #[test]
    fn picks_match_the_oracle_far_from_the_origin(seed in any::<u64>()) {
        check_scene(seed, DVec3::new(1.0e7, -2.5e7, 1.0e7));
    }
}

/// The same scene at the origin and 10⁷ units away gives the same answers, to f64 accuracy.
#[test]
fn large_world_offsets_keep_full_accuracy() {
    for seed in 0..40u64 {
        let offset = DVec3::new(1.0e7, 3.0e7, -1.0e7);
        let mut rng_a = Rng::new(seed);
        let mut rng_b = Rng::new(seed);
        let mut near = random_scene(&mut rng_a, DVec3::ZERO);
        let mut far = random_scene(&mut rng_b, offset);
        let (sn, sf) = (near.scene.commit(), far.scene.commit());
        let mut scratch = query::QueryScratch::default();
        for _ in 0..40 {
            let request = random_request(&mut rng_a);
            let _ = random_request(&mut rng_b);
            let p = rng_a.vec(-3.0, 3.0);
            let _ = rng_b.vec(-3.0, 3.0);
            let a = query::pick(&sn, &request, p, &mut scratch).expect("valid");
            let b = query::pick(&sf, &request, p + offset, &mut scratch).expect("valid");
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    // Near-ties may legitimately flip with the last bits of the coordinates;
                    // when the entity agrees, the geometry must agree to f64 accuracy.
                    if (a.kind, a.element) == (b.kind, b.element) {
                        assert!(
                            (a.distance - b.distance).abs() < 1e-7,
                            "seed {seed}: {} vs {}",
                            a.distance,
                            b.distance
                        );
                        assert!((a.point + offset).distance(b.point) < 1e-7);
                    } else {
                        assert!(
                            (a.distance - b.distance).abs() < 1e-7,
                            "seed {seed}: tie broken differently but distances differ"
                        );
                    }
                }
                (a, b) => {
                    // Only possible when the entity touches the region boundary to within
                    // rounding: a region smaller by 1e-6 must lose it on both sides.
                    let mut shrunk = request;
                    shrunk.pick_distance = (request.pick_distance - 1e-6).max(0.0);
                    let a2 = query::pick(&sn, &shrunk, p, &mut scratch).expect("valid");
                    let b2 = query::pick(&sf, &shrunk, p + offset, &mut scratch).expect("valid");
                    let lost = |before: Option<pickcube::Hit>, after: Option<pickcube::Hit>| match (
                        before, after,
                    ) {
                        (Some(x), Some(y)) => (x.kind, x.element) != (y.kind, y.element),
                        (Some(_), None) => true,
                        _ => true,
                    };
                    assert!(
                        lost(a, a2) && lost(b, b2),
                        "seed {seed}: {a:?} vs {b:?} is not a boundary case"
                    );
                }
            }
        }
    }
}

/// Rays whose direction has tiny components (down to subnormal) along the axes they nearly
/// follow: the folded slab test would overflow its cancelling terms and cull the box the ray
/// meets, so such rays must take the unfolded test. Against the oracle, for boxes near the
/// origin and far from it.
#[test]
fn nearly_axis_parallel_rays_meet_what_the_oracle_meets() {
    for tiny in [
        1e-20, 1e-25, 1e-30, 1e-33, 1e-35, 1e-36, 1e-37, 1e-38, 3e-39,
    ] {
        for (origin, lo, hi) in [
            (
                DVec3::new(0.0, 15.0, 15.0),
                DVec3::splat(10.0),
                DVec3::splat(30.0),
            ),
            (
                DVec3::new(0.0, 1.5, 1.5),
                DVec3::splat(1.0),
                DVec3::splat(3.0),
            ),
            (
                DVec3::new(-1e6, 1e6 + 0.5, 1e6 + 0.5),
                DVec3::splat(1e6),
                DVec3::splat(1e6 + 1.0),
            ),
        ] {
            let mut scene = Scene::new();
            let mesh = scene.add_mesh(&box_mesh(lo, hi).desc()).expect("valid box");
            scene
                .add_object(mesh, DAffine3::IDENTITY, 1)
                .expect("identity");
            let snapshot = scene.commit();
            for dir in [
                DVec3::new(1.0, tiny, tiny),
                DVec3::new(1.0, -tiny, tiny),
                DVec3::new(1.0, tiny, 0.0),
            ] {
                let ray = Ray::new(origin, dir);
                let mut scratch = query::QueryScratch::default();
                let got = query::raycast(&snapshot, &ray, u32::MAX, &mut scratch).expect("valid");
                let want = oracle::raycast(&snapshot, &ray, u32::MAX).expect("valid");
                assert_eq!(got, want, "tiny {tiny:e}, box {lo}..{hi}, direction {dir}");
                assert!(got.is_some(), "the ray along x meets the box {lo}..{hi}");
            }
        }
    }
}

/// Meshes of up to 65 536 positions keep their corner indices in 16 bits, larger ones in 32:
/// on either side of that limit, triangles whose corners lie at the highest indices are
/// found where the input puts them (a corner read at the wrong index lands among the far-away
/// filler positions), by picks, ray picks and raycasts alike, as the oracle finds them.
#[test]
fn triangles_at_the_highest_indices_are_found_on_both_sides_of_16_bit_indices() {
    for total in [65_536usize, 65_537, 70_000] {
        let mut rng = Rng::new(total as u64);
        let corners = 30;
        let mut data = MeshData::default();
        // Filler positions far from the triangles, referenced by one triangle at the start.
        for i in 0..total - corners {
            let (x, y) = ((i % 400) as f32, (i / 400) as f32);
            data.positions.extend([100.0 + x, 100.0 + y, 50.0]);
        }
        data.triangles.extend([0, 1, 401]);
        let first = (total - corners) as u32;
        for _ in 0..corners {
            data.positions
                .extend([rng.grid(3), rng.grid(3), rng.grid(3)].map(|v| v as f32));
        }
        for _ in 0..40 {
            data.triangles
                .extend([(); 3].map(|_| first + rng.below(corners) as u32));
        }
        // No vertex entities: the filler would make tens of thousands of them.
        data.vertices = Some(Vec::new());
        let mut scene = Scene::new();
        let mesh = scene.add_mesh(&data.desc()).expect("valid mesh");
        scene
            .add_object(mesh, DAffine3::IDENTITY, 1)
            .expect("identity");
        let snapshot = scene.commit();
        let mut scratch = query::QueryScratch::default();
        let mut faces = 0;
        for q in 0..200 {
            let p = rng.vec(-4.0, 4.0);
            let request = pickcube::PickRequest {
                pick_distance: 0.5 + rng.unit(),
                ..random_request(&mut rng)
            };
            let context = format!("{total} positions, query {q} at {p}, {request:?}");
            let got = query::pick(&snapshot, &request, p, &mut scratch).expect("valid pick");
            let want = oracle::pick(&snapshot, &request, p).expect("valid pick");
            assert_same_hit(got.as_ref(), want.as_ref(), &context);
            let ray = Ray::new(
                p + DVec3::new(0.0, 0.0, 10.0),
                rng.vec(-0.3, 0.3) - DVec3::Z,
            );
            let (got_ray, cast) = check_rays(&snapshot, &request, &ray, &mut scratch, &context);
            for hit in [got, got_ray, cast].into_iter().flatten() {
                if hit.kind != EntityKind::Face || hit.triangle == 0 {
                    continue;
                }
                // On the input triangle: within its box, up to rounding.
                let t = hit.triangle as usize;
                let corner = |k: usize| {
                    let i = data.triangles[3 * t + k] as usize;
                    DVec3::new(
                        data.positions[3 * i] as f64,
                        data.positions[3 * i + 1] as f64,
                        data.positions[3 * i + 2] as f64,
                    )
                };
                let (lo, hi) = (
                    corner(0).min(corner(1)).min(corner(2)),
                    corner(0).max(corner(1)).max(corner(2)),
                );
                assert!(
                    hit.point.cmpge(lo - 1e-6).all() && hit.point.cmple(hi + 1e-6).all(),
                    "{context}: face hit at {} off triangle {t} ({lo}..{hi})",
                    hit.point
                );
                faces += 1;
            }
        }
        assert!(faces > 20, "{total} positions: only {faces} face hits");
    }
}
