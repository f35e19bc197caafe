//! The coherence cache is an acceleration, never an approximation: along random cursor paths
//! (smooth, jittery, with teleports) through random scenes edited between steps, every hit with
//! the cache equals a fresh brute-force pick. And the stickiness rule, exactly as documented.

mod common;

use common::*;
use glam::{DAffine3, DVec3};
use pickcube::{
    Cursor, CursorOptions, EntityFilter, EntityKind, Hit, MeshDesc, PickRequest, Positions,
    Priority, Ray, Scene, Snapshot, oracle,
};
use proptest::prelude::{ProptestConfig, any, proptest};

/// A cursor with the coherence cache off: fresh picks, the reference for cached ones.
fn uncached(request: PickRequest) -> Cursor {
    Cursor::with_options(
        request,
        CursorOptions {
            coherence: false,
            ..CursorOptions::default()
        },
    )
    .unwrap()
}

/// An edit between steps: move, hide, re-show or remove an object, or add one; returns the
/// new snapshot.
fn random_edit(
    rng: &mut Rng,
    scene: &mut RandomScene,
    snapshot: &Snapshot,
    offset: DVec3,
) -> std::sync::Arc<Snapshot> {
    let ids: Vec<_> = snapshot.objects().map(|o| o.id()).collect();
    if !ids.is_empty() && rng.chance(0.8) {
        let id = ids[rng.below(ids.len())];
        match rng.below(4) {
            0 => scene.scene.set_transform(id, {
                let mut t = random_transform(rng);
                t.translation += offset;
                t
            }),
            1 => scene.scene.set_mask(id, 0),
            2 => scene.scene.set_mask(id, u32::MAX),
            _ => scene.scene.remove_object(id),
        }
        .unwrap();
    } else {
        let mesh = scene.meshes[rng.below(scene.meshes.len())].0;
        let mut t = random_transform(rng);
        t.translation += offset;
        scene.scene.add_object(mesh, t, 99).unwrap();
    }
    scene.scene.commit()
}

fn walk(seed: u64, offset: DVec3) {
    let mut rng = Rng::new(seed);
    let mut scene = random_scene(&mut rng, offset);
    let mut snapshot = scene.scene.commit();
    let request = random_request(&mut rng);
    let mut cached = Cursor::new(request).unwrap();
    let mut position = offset + rng.vec(-2.0, 2.0);
    let mut velocity = rng.vec(-1.0, 1.0).normalize_or_zero()
        * request.pick_distance.max(0.05)
        * rng.range(0.05, 0.6);
    for step in 0..160 {
        match rng.below(20) {
            0 => position = offset + rng.vec(-3.0, 3.0), // teleport
            1 | 2 => {
                velocity = rng.vec(-1.0, 1.0).normalize_or_zero()
                    * request.pick_distance.max(0.05)
                    * rng.range(0.01, 0.6)
            }
            3 => position += rng.vec(-1.0, 1.0) * request.pick_distance * 0.05, // jitter
            _ => {}
        }
        position += velocity;
        if step % 23 == 22 {
            snapshot = random_edit(&mut rng, &mut scene, &snapshot, offset);
        }
        let got = cached.pick(&snapshot, position).unwrap();
        let want = oracle::pick(&snapshot, &request, position).unwrap();
        assert_same_hit(
            got.as_ref(),
            want.as_ref(),
            &format!("seed {seed}, step {step} at {position}, {request:?}"),
        );
    }
}

/// Rays along a coherent mouse path (a fixed eye) or a controller's sweep (a moving eye),
/// through random scenes edited between steps, with a cached cursor: every step equals the
/// brute-force ray pick, and bit for bit the same cursor's pick with the cache off.
fn ray_walk(seed: u64, offset: DVec3) {
    let mut rng = Rng::new(seed);
    let mut scene = random_scene(&mut rng, offset);
    let mut snapshot = scene.scene.commit();
    let request = random_request(&mut rng);
    let mut cached = Cursor::new(request).unwrap();
    let mut fresh = uncached(request);
    let mut eye = offset + rng.vec(-6.0, 6.0);
    let eye_velocity = if rng.chance(0.5) {
        DVec3::ZERO
    } else {
        rng.vec(-1.0, 1.0) * 0.03
    };
    let mut target = offset + rng.vec(-2.0, 2.0);
    let mut velocity = rng.vec(-1.0, 1.0) * rng.range(0.002, 0.05);
    for step in 0..150 {
        match rng.below(25) {
            0 => target = offset + rng.vec(-2.0, 2.0), // a jump
            1 => velocity = rng.vec(-1.0, 1.0) * rng.range(0.002, 0.05),
            _ => {}
        }
        target += velocity + rng.vec(-1.0, 1.0) * 0.002;
        eye += eye_velocity;
        let mut ray = Ray::new(eye, target - eye);
        if step % 17 == 16 {
            ray.max_distance = rng.range(0.5, 8.0);
        }
        if step % 29 == 28 {
            snapshot = random_edit(&mut rng, &mut scene, &snapshot, offset);
        }
        let got = cached.pick_ray(&snapshot, &ray).unwrap();
        let context = format!("seed {seed}, ray step {step} {ray:?}, {request:?}");
        assert_eq!(got, fresh.pick_ray(&snapshot, &ray).unwrap(), "{context}");
        let want = oracle::pick_ray(&snapshot, &request, &ray).unwrap();
        assert_same_hit(got.as_ref(), want.as_ref(), &context);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, .. ProptestConfig::default() })]

    #[test]
    fn cached_ray_picks_equal_brute_force_along_mouse_paths(seed in any::<u64>()) {
        ray_walk(seed, DVec3::ZERO);
    }

    #[test]
    fn cached_ray_picks_equal_brute_force_far_from_the_origin(seed in any::<u64>()) {
        ray_walk(seed, DVec3::new(-3.0e7, 1.0e7, 2.0e6));
    }

    #[test]
    fn cached_picks_equal_brute_force_along_random_paths(seed in any::<u64>()) {
        walk(seed, DVec3::ZERO);
    }

    #[test]
    fn cached_picks_equal_brute_force_far_from_the_origin(seed in any::<u64>()) {
        walk(seed, DVec3::new(-3.0e7, 1.0e7, 2.0e6));
    }
}

/// Picks `p` with a cached and an uncached cursor: the two must agree.
fn same_pick(cached: &mut Cursor, fresh: &mut Cursor, snapshot: &Snapshot, p: DVec3, step: usize) {
    assert_eq!(
        cached.pick(snapshot, p).unwrap(),
        fresh.pick(snapshot, p).unwrap(),
        "step {step}"
    );
}

/// The wavy sheet with a cached and an uncached cursor for `request`.
fn sheet_with_cursors(request: PickRequest) -> (std::sync::Arc<Snapshot>, Cursor, Cursor) {
    (
        wavy_sheet(),
        Cursor::new(request).unwrap(),
        uncached(request),
    )
}

/// A dense grid surface so the cache has many entries; a slow sweep across it must reuse them.
/// A 61 × 61 grid over the unit square, lifted into a gentle wave (2 cm high).
fn wavy_sheet() -> std::sync::Arc<pickcube::Snapshot> {
    let mut scene = Scene::new();
    let mesh = add_wavy_sheet_mesh(&mut scene);
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    scene.commit()
}

/// The mesh of [`wavy_sheet`], added to `scene`.
fn add_wavy_sheet_mesh(scene: &mut Scene) -> pickcube::MeshId {
    let n = 60u32;
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f32 / n as f32, j as f32 / n as f32);
            positions.extend([x, y, 0.02 * (9.0 * x).sin() * (7.0 * y).cos()]);
        }
    }
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            triangles.extend([a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
        }
    }
    scene
        .add_mesh(&MeshDesc::new(
            Positions::packed_f32(&positions),
            &triangles,
        ))
        .unwrap()
}

fn wave_height(x: f64, y: f64) -> f64 {
    0.02 * (9.0 * x).sin() * (7.0 * y).cos()
}

#[test]
fn a_slow_sweep_hits_the_cache_and_walks_the_trees_less() {
    let (snapshot, mut cached, mut fresh) = sheet_with_cursors(PickRequest {
        pick_distance: 0.02,
        ..PickRequest::default()
    });
    for step in 0..400 {
        let t = step as f64 / 400.0;
        let (x, y) = (0.2 + 0.6 * t, 0.3 + 0.1 * (t * 9.0).sin());
        // Hovering 5 mm (a quarter of the pick distance) above the wavy surface.
        let p = DVec3::new(x, y, wave_height(x, y) + 0.005);
        same_pick(&mut cached, &mut fresh, &snapshot, p, step);
    }
    let (c, f) = (cached.stats(), fresh.stats());
    assert_eq!((c.picks, f.picks), (400, 400));
    assert!(c.cache_hits > 300, "cache hits {}", c.cache_hits);
    // Neutral zones skip the (empty) vertex and edge searches and the warm start prunes the
    // face search from the root on.
    assert!(
        c.nodes_visited < f.nodes_visited,
        "cached {} vs fresh {} node visits",
        c.nodes_visited,
        f.nodes_visited
    );
    assert_eq!(f.cache_hits, 0);
}

/// Among dense corners (far more of them within reach of the pick region than a zone lists),
/// a zone still answers while its best listed corner is nearer than everything unlisted.
#[test]
fn dense_corners_are_answered_from_the_zone_while_the_answer_is_certain() {
    let b = box_mesh(DVec3::ZERO, DVec3::splat(0.05));
    let mut scene = Scene::new();
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    for j in 0..12 {
        for i in 0..12 {
            let at = DVec3::new(0.1 * i as f64, 0.1 * j as f64, 0.0);
            scene
                .add_object(mesh, DAffine3::from_translation(at), 0)
                .unwrap();
        }
    }
    let snapshot = scene.commit();
    // The cube's circumradius (0.26) reaches about 80 top corners.
    let request = PickRequest {
        pick_distance: 0.15,
        ..PickRequest::default()
    };
    let mut cached = Cursor::new(request).unwrap();
    let mut fresh = uncached(request);
    for step in 0..300 {
        let t = step as f64 * 0.0025;
        let p = DVec3::new(0.3 + t, 0.45 + 0.2 * (3.0 * t).sin(), 0.08);
        let hit = cached.pick(&snapshot, p).unwrap();
        assert_eq!(hit, fresh.pick(&snapshot, p).unwrap(), "step {step}");
        assert_eq!(hit.map(|h| h.kind), Some(EntityKind::Vertex), "step {step}");
    }
    let stats = cached.stats();
    assert!(stats.cache_hits > 100, "{stats:?}");
    assert!(
        stats.exact_computations < fresh.stats().exact_computations,
        "cached {stats:?} vs fresh {:?}",
        fresh.stats()
    );
}

/// A point cloud spanning a million units, picked near one end: its mesh centre is far from
/// the cursor, so its distances are rounded to a grid of 2⁻³⁴ (about 6e-11). A zone's rounding
/// allowance must cover that, or a listed vertex is certified while an unlisted one is nearer
/// by a few grid steps. Constants from a constructed case: the zone measured at `c` lists `b`
/// and not the origin, which lies exactly at its clearance.
#[test]
fn a_far_mesh_centre_is_within_the_zone_rounding_allowance() {
    let u = 2f64.powi(-34);
    let h = 1_718_000.0 * u;
    let cap = 17.0 * h;
    let mut scene = Scene::new();
    let cloud = scene
        .add_mesh(&MeshDesc::new(
            Positions::packed_f32(&[0.0, 0.0, 0.0, 1e6, 0.0, 0.0]),
            &[],
        ))
        .unwrap();
    scene.add_object(cloud, DAffine3::IDENTITY, 1).unwrap();
    let b = [
        f32::from_bits(0xb586_37bd),
        f32::from_bits(0x375d_1111),
        0.0,
    ];
    let single = scene
        .add_mesh(&MeshDesc::new(Positions::packed_f32(&b), &[]))
        .unwrap();
    scene.add_object(single, DAffine3::IDENTITY, 2).unwrap();
    let snapshot = scene.commit();
    let request = PickRequest {
        shape: pickcube::RegionShape::Sphere,
        pick_distance: h,
        filter: pickcube::EntityFilter::VERTEX,
        ..PickRequest::default()
    };
    let c = DVec3::new(-(cap - u / 2.0 + u / 64.0), 0.0, 0.0);
    let p = DVec3::new(-(1_500_000.0 * u + u / 2.0 - u / 64.0), 0.0, 0.0);
    let mut cached = Cursor::new(request).unwrap();
    let mut fresh = uncached(request);
    for q in [c, p] {
        let hit = cached.pick(&snapshot, q).unwrap();
        assert_eq!(hit, fresh.pick(&snapshot, q).unwrap(), "at {q}");
        assert_eq!(hit, oracle::pick(&snapshot, &request, q).unwrap(), "at {q}");
    }
    let at_p = cached
        .pick(&snapshot, p)
        .unwrap()
        .expect("the origin is within reach");
    assert_eq!(at_p.user_data, 1, "the origin, not b");
}

/// A cursor that speeds up tenfold and stays fast is a jump for a few steps, then a cursor
/// that moves fast: its zones are measured and answer picks again.
#[test]
fn a_sustained_speed_up_stops_counting_as_jumps() {
    let (snapshot, mut cached, mut fresh) = sheet_with_cursors(PickRequest {
        pick_distance: 0.02,
        ..PickRequest::default()
    });
    let (mut x, mut hits_when_fast) = (0.1f64, 0);
    for step in 0..300 {
        x += if step < 100 { 0.0005 } else { 0.005 };
        let y = 0.5 + 0.2 * (3.0 * x).sin();
        let p = DVec3::new(x.min(0.95), y, wave_height(x, y) + 0.005);
        let before = cached.stats().cache_hits;
        same_pick(&mut cached, &mut fresh, &snapshot, p, step);
        if step >= 150 {
            hits_when_fast += cached.stats().cache_hits - before;
        }
    }
    assert!(
        hits_when_fast > 100,
        "{hits_when_fast} cache hits in the last 150 picks"
    );
}

/// A cursor placed at random positions (clicks around a model, far more than the region apart)
/// gets fresh picks: it measures no zones and evaluates no previous winners, however long it
/// keeps jumping, so it does the exact computations of an uncached cursor plus those of the
/// one zone measured after its first pick. (Faces only: the sheet's few corners would
/// otherwise stay answered, cheaply, from the vertex zone of that first pick.)
#[test]
fn random_clicks_cost_what_fresh_picks_cost() {
    let (snapshot, mut cached, mut fresh) = sheet_with_cursors(PickRequest {
        pick_distance: 0.005,
        filter: EntityFilter::FACE,
        ..PickRequest::default()
    });
    let mut rng = Rng::new(7);
    for step in 0..300 {
        // Alternate halves of the sheet: every step is at least 0.2 long (the region's
        // circumradius is 0.0087).
        let x0 = if step % 2 == 0 { 0.0 } else { 0.6 };
        let (x, y) = (x0 + rng.range(0.0, 0.4), rng.range(0.0, 1.0));
        let p = DVec3::new(x, y, wave_height(x, y) + rng.range(-0.003, 0.003));
        same_pick(&mut cached, &mut fresh, &snapshot, p, step);
    }
    let (c, f) = (cached.stats(), fresh.stats());
    // One measurement lists a few dozen faces at most; a cursor still measuring and warm
    // starting after each step would add several per pick (over 250 here).
    assert!(
        c.exact_computations <= f.exact_computations + 64,
        "cached {c:?} vs fresh {f:?}"
    );
}

/// A cursor reset before every pick (the C ABI's way to a fresh pick) costs what a fresh pick
/// costs: a first pick measures no zones.
#[test]
fn a_reset_before_every_pick_costs_a_fresh_pick() {
    let (snapshot, mut cached, mut fresh) = sheet_with_cursors(PickRequest {
        pick_distance: 0.02,
        ..PickRequest::default()
    });
    let mut exact = 0;
    for step in 0..200 {
        let x = 0.2 + 0.002 * step as f64;
        let p = DVec3::new(x, 0.5, wave_height(x, 0.5) + 0.005);
        cached.reset();
        same_pick(&mut cached, &mut fresh, &snapshot, p, step);
        exact += cached.stats().exact_computations;
    }
    assert_eq!(exact, fresh.stats().exact_computations);
}

/// A sliver (doubled area 1.9e-8 of its longest edge squared, above the degenerate cut) picked
/// a tenth of a micrometre off it, twice: both picks find it, cached as fresh.
#[test]
fn a_sliver_is_found_at_its_distance() {
    let mut scene = Scene::new();
    let mesh = scene
        .add_mesh(&MeshDesc::new(
            Positions::packed_f32(&[0.5, 0.5, 1.0, -1.5, 0.5, 1.0, 2.089_759_8, 0.5, 1.000_000_1]),
            &[0, 1, 2],
        ))
        .unwrap();
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let request = PickRequest {
        shape: pickcube::RegionShape::Sphere,
        pick_distance: 0.01,
        filter: pickcube::EntityFilter::FACE,
        ..PickRequest::default()
    };
    let mut cached = Cursor::new(request).unwrap();
    let mut fresh = uncached(request);
    for p in [
        DVec3::new(
            -1.062_037_373_370_898_8,
            0.499_999_949_204_658_96,
            1.000_000_002_611_227_5,
        ),
        DVec3::new(
            -1.062_037_297_224_791_3,
            0.499_999_878_378_662_1,
            1.000_000_037_517_420_5,
        ),
    ] {
        let hit = cached.pick(&snapshot, p).unwrap();
        assert_eq!(hit, fresh.pick(&snapshot, p).unwrap(), "at {p}");
        let hit = hit.expect("the sliver is within reach");
        assert!(hit.distance < 1e-6, "{hit:?}");
        assert!(hit.point.distance(p) < 1e-6, "{hit:?}");
    }
}

/// A scene of unit boxes (one shared closed mesh) with their lower corners at `corners`, and
/// the boxes' object ids in that order.
fn unit_boxes_at(corners: &[DVec3]) -> (Scene, Vec<pickcube::ObjectId>) {
    let b = box_mesh(DVec3::ZERO, DVec3::ONE);
    let mut scene = Scene::new();
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    let ids = corners
        .iter()
        .map(|&c| {
            scene
                .add_object(mesh, DAffine3::from_translation(c), 0)
                .unwrap()
        })
        .collect();
    (scene, ids)
}

/// Hovering in empty space between objects (inside the box around all of them, so the
/// object tree does not end the search at its root): after the first pick every search is
/// skipped.
#[test]
fn hovering_in_empty_space_costs_no_tree_search() {
    let (mut scene, _) = unit_boxes_at(&[DVec3::ZERO, DVec3::new(0.0, 0.0, 3.0)]);
    let snapshot = scene.commit();
    let request = PickRequest {
        pick_distance: 0.02,
        ..PickRequest::default()
    };
    let mut cursor = Cursor::new(request).unwrap();
    for step in 0..200 {
        let p = DVec3::new(0.5 + 0.001 * step as f64, 0.5, 1.5);
        assert_eq!(cursor.pick(&snapshot, p).unwrap(), None);
        if step == 0 {
            cursor.reset_stats();
        }
    }
    let stats = cursor.stats();
    // The zone is re-measured when the cursor nears its edge: once or twice along this path.
    assert!(stats.cache_hits >= 195, "{stats:?}");
    assert_eq!(stats.exact_computations, 0, "{stats:?}");
}

/// Hovering where no object's box reaches: each pick ends at the object tree's root box, as a
/// fresh pick does, with no zone work and no exact computation.
#[test]
fn hovering_outside_every_object_box_stops_at_the_root() {
    let b = box_mesh(DVec3::ZERO, DVec3::ONE);
    let mut scene = Scene::new();
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let snapshot = scene.commit();
    let request = PickRequest {
        pick_distance: 0.02,
        ..PickRequest::default()
    };
    let mut cursor = Cursor::new(request).unwrap();
    let mut fresh = uncached(request);
    for step in 0..200 {
        // Above the box (half a unit clear of its top face), then back down onto the face.
        if step == 190 {
            let stats = cursor.stats();
            assert_eq!(
                (
                    stats.nodes_visited,
                    stats.exact_computations,
                    stats.cache_hits
                ),
                (190, 0, 0),
                "one root box test per pick: {stats:?}"
            );
        }
        let z = if step < 190 { 1.5 } else { 1.01 };
        let p = DVec3::new(0.5 + 0.001 * step as f64, 0.5, z);
        let (got, want) = (
            cursor.pick(&snapshot, p).unwrap(),
            fresh.pick(&snapshot, p).unwrap(),
        );
        assert_eq!(got, want, "step {step}");
        assert_eq!(got.is_some(), step >= 190, "step {step}");
    }
}

/// An edit far from the cursor keeps the cache; an edit near it rebuilds it.
#[test]
fn far_edits_keep_the_cache_near_edits_invalidate_it() {
    let b = box_mesh(DVec3::ZERO, DVec3::ONE);
    let mut scene = Scene::new();
    let mesh = scene.add_mesh(&b.desc()).unwrap();
    let near = scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let far = scene
        .add_object(
            mesh,
            DAffine3::from_translation(DVec3::new(50.0, 0.0, 0.0)),
            1,
        )
        .unwrap();
    let mut cursor = Cursor::new(PickRequest {
        pick_distance: 0.05,
        ..PickRequest::default()
    })
    .unwrap();
    let snapshot = scene.commit();
    // The first pick measures nothing (it might be the only one); the second measures the
    // zones and the third is answered from them.
    let mut p = DVec3::new(0.5, 0.5, 1.01);
    for _ in 0..3 {
        cursor.pick(&snapshot, p).unwrap();
        p += DVec3::new(0.001, 0.0, 0.0);
    }
    p -= DVec3::new(0.001, 0.0, 0.0);
    assert_eq!(cursor.stats().cache_hits, 1);
    scene
        .set_transform(far, DAffine3::from_translation(DVec3::new(60.0, 0.0, 0.0)))
        .unwrap();
    let snapshot = scene.commit();
    cursor.pick(&snapshot, p).unwrap();
    assert_eq!(cursor.stats().cache_hits, 2, "a far edit keeps the cache");
    scene
        .set_transform(near, DAffine3::from_translation(DVec3::new(0.0, 0.0, 0.5)))
        .unwrap();
    let snapshot = scene.commit();
    let hit = cursor.pick(&snapshot, p).unwrap();
    assert_eq!(
        cursor.stats().cache_hits,
        2,
        "a near edit rebuilds the cache"
    );
    assert_eq!(hit, oracle::pick(&snapshot, cursor.request(), p).unwrap());
}

/// The stickiness rule of `CursorOptions::stickiness`, checked against a direct reading of it.
#[test]
fn stickiness_follows_its_documented_rule() {
    for seed in 0..60u64 {
        let mut rng = Rng::new(seed);
        let mut scene = random_scene(&mut rng, DVec3::ZERO);
        let snapshot = scene.scene.commit();
        let mut request = random_request(&mut rng);
        request.pick_distance = request.pick_distance.max(0.1);
        let k = rng.range(1.0, 3.0);
        let mut sticky = Cursor::with_options(
            request,
            CursorOptions {
                stickiness: k,
                ..CursorOptions::default()
            },
        )
        .unwrap();
        let mut previous: Option<Hit> = None;
        let mut position = rng.vec(-2.0, 2.0);
        for step in 0..120 {
            position += rng.vec(-1.0, 1.0) * request.pick_distance * 0.3;
            let got = sticky.pick(&snapshot, position).unwrap();
            let winner = oracle::pick(&snapshot, &request, position).unwrap();
            // The rule, read literally.
            let want = match previous {
                Some(p) if p.kind != EntityKind::Interior && request.filter.contains(p.kind) => {
                    let same = winner.is_some_and(|w| {
                        (w.object, w.kind, w.element) == (p.object, p.kind, p.element)
                    });
                    let higher = winner.is_some_and(|w| w.kind < p.kind);
                    if same || higher {
                        winner
                    } else {
                        let reach = PickRequest {
                            shape: pickcube::RegionShape::Sphere,
                            pick_distance: k * request.pick_distance,
                            filter: p.kind.flag(),
                            ..request
                        };
                        oracle::pick_all(&snapshot, &reach, position)
                            .unwrap()
                            .into_iter()
                            .find(|h| {
                                (h.object, h.kind, h.element) == (p.object, p.kind, p.element)
                            })
                            .or(winner)
                    }
                }
                _ => winner,
            };
            assert_same_hit(
                got.as_ref(),
                want.as_ref(),
                &format!("seed {seed} step {step}"),
            );
            previous = got;
        }
    }
}

/// One cursor used on two scenes in turn (both at the same commit number) never mixes them.
#[test]
fn one_cursor_on_two_scenes_keeps_them_apart() {
    let mut rng = Rng::new(77);
    let mut a = random_scene(&mut rng, DVec3::ZERO);
    let mut b = random_scene(&mut rng, DVec3::ZERO);
    let (sa, sb) = (a.scene.commit(), b.scene.commit());
    assert_eq!(sa.commit_number(), sb.commit_number());
    let request = PickRequest {
        pick_distance: 0.3,
        ..PickRequest::default()
    };
    let mut cursor = Cursor::new(request).unwrap();
    for step in 0..200 {
        let p = DVec3::new(-2.0 + 0.02 * step as f64, 0.1, 0.2);
        let snapshot = if step % 2 == 0 { &sa } else { &sb };
        let got = cursor.pick(snapshot, p).unwrap();
        let want = oracle::pick(snapshot, &request, p).unwrap();
        assert_same_hit(got.as_ref(), want.as_ref(), &format!("step {step}"));
    }
}
/// A path whose edit validates a neutral zone between collecting a pick's candidate objects
/// and searching them; the validation must not replace those objects.
#[test]
fn a_zone_validated_after_an_edit_leaves_the_pick_objects_alone() {
    walk(12608488590850192344, DVec3::new(-3.0e7, 1.0e7, 2.0e6));
}

/// A cursor wandering slowly through closed objects and out again, the interior kind in the
/// filter: the objects containing the cursor, which the cache keeps while no surface can lie
/// between, follow every crossing; every step equals the brute-force pick, across zone
/// re-measurements and edits of an object far away.
/// A cursor sweeping back and forth along x at 4 mm per step within `x`, wandering in y and z
/// by up to `jitter` per step within `y` and `z`.
struct Sweep {
    position: DVec3,
    direction: f64,
    x: (f64, f64),
    y: (f64, f64),
    z: (f64, f64),
    jitter: f64,
}

impl Sweep {
    fn next(&mut self, rng: &mut Rng) -> DVec3 {
        let p = &mut self.position;
        if p.x > self.x.1 || p.x < self.x.0 {
            self.direction = -self.direction;
        }
        p.x += self.direction * 0.004;
        p.y = (p.y + rng.range(-self.jitter, self.jitter)).clamp(self.y.0, self.y.1);
        p.z = (p.z + rng.range(-self.jitter, self.jitter)).clamp(self.z.0, self.z.1);
        *p
    }
}

/// The cursor's pick at `position`, checked against the brute-force pick with its request.
fn oracle_checked_pick(
    cursor: &mut Cursor,
    snapshot: &Snapshot,
    position: DVec3,
    step: usize,
) -> Option<Hit> {
    let got = cursor.pick(snapshot, position).unwrap();
    let want = oracle::pick(snapshot, cursor.request(), position).unwrap();
    assert_same_hit(
        got.as_ref(),
        want.as_ref(),
        &format!("step {step} at {position}"),
    );
    got
}

#[test]
fn interior_hits_follow_a_cursor_in_and_out_of_closed_objects() {
    let (mut scene, ids) = unit_boxes_at(&[
        DVec3::ZERO,
        DVec3::new(2.5, 0.0, 0.0),
        DVec3::new(0.0, 9.0, 0.0),
    ]);
    let far = ids[2];
    let mut snapshot = scene.commit();
    let request = PickRequest {
        pick_distance: 0.02,
        ..PickRequest::default()
    };
    let mut cached = Cursor::new(request).unwrap();
    let mut rng = Rng::new(0x1de5_1de5);
    let mut sweep = Sweep {
        position: DVec3::new(-0.4, 0.5, 0.5),
        direction: 1.0,
        x: (-0.5, 4.0),
        y: (0.1, 0.9),
        z: (0.1, 0.9),
        jitter: 0.002,
    };
    let (mut inside, mut outside) = (0, 0);
    for step in 0..4000 {
        let position = sweep.next(&mut rng);
        if step % 250 == 249 {
            let t = DAffine3::from_translation(DVec3::new(rng.range(-1.0, 1.0), 9.0, 0.0));
            scene.set_transform(far, t).unwrap();
            snapshot = scene.commit();
        }
        let got = oracle_checked_pick(&mut cached, &snapshot, position, step);
        match got.map(|h| h.kind) {
            Some(EntityKind::Interior) => inside += 1,
            None => outside += 1,
            _ => {}
        }
    }
    // Both boxes crossed many times, most of the path away from any surface.
    assert!(
        inside > 1000 && outside > 1000,
        "{inside} inside, {outside} outside"
    );
    assert!(cached.stats().cache_hits > 2000, "{:?}", cached.stats());
}

#[test]
fn a_cursor_whose_request_changes_mid_path_picks_what_a_fresh_cursor_picks() {
    // The cache belongs to one request: `set_request` with new settings must drop it (zones
    // list the primitives of the objects the request's mask shows, and the inside set is the
    // request's too), and the same settings again may keep it. Two copies of the wavy sheet,
    // 4 mm apart, shown to different masks.
    let mut scene = Scene::new();
    let mesh = add_wavy_sheet_mesh(&mut scene);
    let low = scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
    let high = scene
        .add_object(
            mesh,
            DAffine3::from_translation(DVec3::new(0.0, 0.0, 0.004)),
            0,
        )
        .unwrap();
    scene.set_mask(low, 1).unwrap();
    scene.set_mask(high, 2).unwrap();
    let snapshot = scene.commit();
    let small = PickRequest {
        pick_distance: 0.01,
        object_mask: 1,
        ..PickRequest::default()
    };
    let requests = [
        small,
        PickRequest {
            object_mask: 2,
            ..small
        },
        PickRequest {
            pick_distance: 0.03,
            object_mask: 3,
            ..small
        },
        PickRequest {
            filter: EntityFilter::FACE,
            shape: pickcube::RegionShape::Sphere,
            object_mask: 2,
            ..small
        },
        small,
    ];
    let (mut cached, mut fresh) = (Cursor::new(small).unwrap(), uncached(small));
    let mut rng = Rng::new(0x5e7_4e9);
    let mut p = DVec3::new(0.3, 0.4, 0.0);
    for step in 0..3000 {
        if step % 100 == 0 {
            let request = requests[(step / 100) % requests.len()];
            cached.set_request(request).unwrap();
            fresh.set_request(request).unwrap();
        }
        p.x = (p.x + rng.range(-0.002, 0.004)).rem_euclid(1.0);
        p.y = (p.y + rng.range(-0.003, 0.003)).clamp(0.0, 1.0);
        p.z = wave_height(p.x, p.y) + rng.range(-0.004, 0.008);
        same_pick(&mut cached, &mut fresh, &snapshot, p, step);
    }
    assert!(cached.stats().cache_hits > 1000, "{:?}", cached.stats());
}

#[test]
fn vertices_and_edges_off_the_faces_are_found_while_the_faces_are_far() {
    // Far from every face, the face zone alone answers the vertex and edge kinds too when a
    // mesh keeps all of them on its faces. A loose point and a floating polyline are not on
    // any face: a cursor sweeping past them, far above the boxes, must find them as the
    // brute-force pick does.
    let mut loose = box_mesh(DVec3::ZERO, DVec3::ONE);
    loose.positions.extend([0.5f32, 0.5, 2.0]);
    let mut wire = box_mesh(DVec3::ZERO, DVec3::ONE);
    wire.positions.extend([0.2f32, 0.5, 2.0, 0.8, 0.5, 2.0]);
    wire.edge_offsets = Some(vec![0, 2]);
    wire.edge_indices = vec![8, 9];
    let mut scene = Scene::new();
    let loose = scene.add_mesh(&loose.desc()).unwrap();
    let wire = scene.add_mesh(&wire.desc()).unwrap();
    scene.add_object(loose, DAffine3::IDENTITY, 0).unwrap();
    let shift = DAffine3::from_translation(DVec3::new(3.0, 0.0, 0.0));
    scene.add_object(wire, shift, 0).unwrap();
    let snapshot = scene.commit();
    for priority in [Priority::Topology, Priority::Nearest] {
        let request = PickRequest {
            pick_distance: 0.05,
            priority,
            ..PickRequest::default()
        };
        let mut cached = Cursor::new(request).unwrap();
        let mut rng = Rng::new(0x0ff_face);
        let mut sweep = Sweep {
            position: DVec3::new(-0.5, 0.5, 2.0),
            direction: 1.0,
            x: (-0.5, 4.5),
            y: (0.47, 0.53),
            z: (1.97, 2.03),
            jitter: 0.003,
        };
        let (mut vertices, mut edges) = (0, 0);
        for step in 0..6000 {
            let position = sweep.next(&mut rng);
            let got = oracle_checked_pick(&mut cached, &snapshot, position, step);
            match got.map(|h| h.kind) {
                Some(EntityKind::Vertex) => vertices += 1,
                Some(EntityKind::Edge) => edges += 1,
                _ => {}
            }
        }
        assert!(
            vertices > 20 && edges > 200,
            "{priority:?}: {vertices} vertex and {edges} edge hits"
        );
        assert!(cached.stats().cache_hits > 3000, "{:?}", cached.stats());
    }
}

/// A cursor jittering over the wavy sheet keeps its tree cuts for many picks; the sheet moving
/// under it (back and forth by less than a pick distance, every ten picks) must drop them:
/// a cut lists the subtrees near the cursor in the mesh's own frame, which the move shifts.
/// Each pick is compared with a fresh cursor's. (Without the cut's check of the object's
/// revision, picks after a move came from the old position's subtrees and differed.)
#[test]
fn moving_the_object_under_a_jittering_cursor_drops_its_tree_cuts() {
    for (shift, pd) in [(0.05, 0.02), (0.1, 0.02), (0.1, 0.05), (0.3, 0.05)] {
        let request = PickRequest {
            pick_distance: pd,
            ..PickRequest::default()
        };
        let mut scene = Scene::new();
        let mesh = add_wavy_sheet_mesh(&mut scene);
        let sheet = scene.add_object(mesh, DAffine3::IDENTITY, 0).unwrap();
        let mut snapshot = scene.commit();
        let (mut cached, mut fresh) = (Cursor::new(request).unwrap(), uncached(request));
        for step in 0..200 {
            if step % 10 == 5 {
                let away = ((step / 10) % 2) as f64;
                let offset = DVec3::new(shift * away, 0.5 * shift * away, 0.0);
                scene
                    .set_transform(sheet, DAffine3::from_translation(offset))
                    .unwrap();
                snapshot = scene.commit();
            }
            let s = step as f64;
            let p = DVec3::new(
                0.2 + 0.00125 * s + 0.003 * (1.7 * s).sin(),
                0.4 + 0.003 * (2.3 * s).cos(),
                0.03,
            );
            assert_eq!(
                cached.pick(&snapshot, p).unwrap(),
                fresh.pick(&snapshot, p).unwrap(),
                "shift {shift}, pd {pd}, step {step}"
            );
        }
    }
}
