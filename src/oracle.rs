//! Brute-force reference implementations of every query.
//!
//! They test every entity of every object with the same exact kernels and the same ranking
//! function ([`crate::compare_hits`]) as the accelerated queries, but use no tree at any level.
//! The test suite compares the two on random scenes; the benchmarks use them to check results
//! before timing. They are slow (linear in the scene size) by design.

use std::cmp::Ordering;

use glam::DVec3;

use crate::error::Result;
use crate::geom;
use crate::query::{
    EntityKind, Hit, NO_INDEX, ObjectFrame, PickRequest, Priority, QueryFrame, Ray, check_position,
    compare_hits,
};
use crate::scene::{ObjectInstance, Snapshot};

fn base_hit(
    instance: &ObjectInstance,
    kind: EntityKind,
    element: u32,
    triangle: u32,
    distance: f64,
    edge_parameter: f64,
    point: DVec3,
) -> Hit {
    Hit {
        kind,
        object: instance.id(),
        user_data: instance.user_data(),
        mesh: instance.mesh_id(),
        element,
        triangle,
        point,
        normal: DVec3::ZERO,
        distance,
        edge_parameter,
    }
}

fn face_normal(instance: &ObjectInstance, corners: [u32; 3]) -> DVec3 {
    let p = |i: u32| instance.mesh.positions[i as usize].as_dvec3();
    let n = (p(corners[1]) - p(corners[0])).cross(p(corners[2]) - p(corners[0]));
    (instance.from_world.matrix3.transpose() * n).normalize_or_zero()
}

/// Every entity meeting the region, one hit per entity, sorted by the ranking; the interior
/// hits when there is none and the filter allows them. Brute force.
///
/// # Errors
/// As [`crate::query::pick_all`].
pub fn pick_all(snapshot: &Snapshot, request: &PickRequest, position: DVec3) -> Result<Vec<Hit>> {
    check_position(position, "oracle::pick_all")?;
    request.validate()?;
    let frame = QueryFrame::new(request, position);
    let mut out: Vec<Hit> = Vec::new();
    for instance in snapshot.objects() {
        if instance.mask() & request.object_mask == 0 {
            continue;
        }
        let object = ObjectFrame::new(instance, &frame);
        let mesh = &instance.mesh;
        let trees = &mesh.trees;
        let mut hits: Vec<Hit> = Vec::new();
        if request.filter.contains(EntityKind::Vertex) {
            for &v in &mesh.trees.vertex_points {
                let q = object.vertex(v);
                let distance = q.length();
                if frame.contains_point(q, distance) {
                    hits.push(base_hit(
                        instance,
                        EntityKind::Vertex,
                        v,
                        NO_INDEX,
                        distance,
                        -1.0,
                        frame.to_world(q),
                    ));
                }
            }
        }
        if request.filter.contains(EntityKind::Edge) {
            for e in 0..mesh.topology.edge_count() {
                for (k, w) in mesh.topology.edge(e).windows(2).enumerate() {
                    let (a, b) = (object.vertex(w[0]), object.vertex(w[1]));
                    let (q, t) = geom::closest_point_on_segment(DVec3::ZERO, a, b);
                    let distance = q.length();
                    if frame.meets_segment(a, b, distance) {
                        hits.push(base_hit(
                            instance,
                            EntityKind::Edge,
                            e as u32,
                            NO_INDEX,
                            distance,
                            k as f64 + t,
                            frame.to_world(q),
                        ));
                    }
                }
            }
        }
        if request.filter.contains(EntityKind::Face) {
            for (i, c) in trees.face_corners.iter().enumerate() {
                let (a, b, cc) = (
                    object.vertex(c[0]),
                    object.vertex(c[1]),
                    object.vertex(c[2]),
                );
                let (q, _) = geom::closest_point_on_triangle(DVec3::ZERO, a, b, cc);
                let distance = q.length();
                if frame.meets_triangle(a, b, cc, distance) {
                    let triangle = trees.face_triangles[i];
                    let face = trees.face_elements[i];
                    let mut hit = base_hit(
                        instance,
                        EntityKind::Face,
                        face,
                        triangle,
                        distance,
                        -1.0,
                        frame.to_world(q),
                    );
                    hit.normal = face_normal(instance, c);
                    hits.push(hit);
                }
            }
        }
        // One hit per entity: the best-ranked one.
        hits.sort_by(|a, b| {
            (a.kind, a.element)
                .cmp(&(b.kind, b.element))
                .then(compare_hits(request.priority, a, b))
        });
        hits.dedup_by(|later, first| (later.kind, later.element) == (first.kind, first.element));
        out.extend(hits);
    }
    if out.is_empty() && request.filter.contains(EntityKind::Interior) {
        for instance in snapshot.objects() {
            if instance.mask() & request.object_mask == 0 || !instance.mesh.closed {
                continue;
            }
            let object = ObjectFrame::new(instance, &frame);
            if !inside_brute_force(instance, object.local_position) {
                continue;
            }
            let trees = &instance.mesh.trees;
            let mut best: Option<(f64, u32, usize, DVec3)> = None;
            for (i, c) in trees.face_corners.iter().enumerate() {
                let (a, b, cc) = (
                    object.vertex(c[0]),
                    object.vertex(c[1]),
                    object.vertex(c[2]),
                );
                let (q, _) = geom::closest_point_on_triangle(DVec3::ZERO, a, b, cc);
                let distance = q.length();
                let triangle = trees.face_triangles[i];
                if best.is_none_or(|(d, t, _, _)| distance < d || (distance == d && triangle < t)) {
                    best = Some((distance, triangle, i, q));
                }
            }
            if let Some((distance, _, i, q)) = best {
                out.push(triangle_hit(
                    instance,
                    EntityKind::Interior,
                    i,
                    distance,
                    frame.to_world(q),
                ));
            }
        }
    }
    out.sort_by(|a, b| compare_hits(request.priority, a, b));
    Ok(out)
}

/// The winning hit, brute force.
///
/// # Errors
/// As [`crate::query::pick`].
pub fn pick(snapshot: &Snapshot, request: &PickRequest, position: DVec3) -> Result<Option<Hit>> {
    Ok(pick_all(snapshot, request, position)?.into_iter().next())
}

/// Parity of three rays against every triangle (the same directions as the library).
fn inside_brute_force(instance: &ObjectInstance, local: DVec3) -> bool {
    let mesh = &instance.mesh;
    let trees = &mesh.trees;
    let p = |k: u32| mesh.positions[k as usize].as_dvec3();
    let mut votes = 0;
    for dir in crate::query::inside_directions() {
        let crossings = trees
            .face_corners
            .iter()
            .filter(|c| {
                geom::ray_triangle(local, dir, p(c[0]), p(c[1]), p(c[2]), 0.0, f64::INFINITY)
                    .is_some_and(|t| t > 0.0)
            })
            .count();
        votes += crossings % 2;
    }
    votes >= 2
}

/// Brute-force [`crate::query::raycast`]: every triangle of every visible object.
///
/// # Errors
/// As the accelerated raycast.
pub fn raycast(snapshot: &Snapshot, ray: &Ray, object_mask: u32) -> Result<Option<Hit>> {
    ray.validate()?;
    let dir = ray.direction.normalize();
    Ok(first_hit(snapshot, ray, object_mask).map(|(t, id, slot)| {
        let instance = snapshot.object(id).expect("hit object is live");
        triangle_hit(instance, EntityKind::Face, slot, t, ray.origin + dir * t)
    }))
}

/// The first triangle along a validated ray: `(t, object, face-tree slot)`, ties to the lower
/// object id, then the lower triangle index.
fn first_hit(
    snapshot: &Snapshot,
    ray: &Ray,
    object_mask: u32,
) -> Option<(f64, crate::scene::ObjectId, usize)> {
    let dir = ray.direction.normalize();
    let t_max = ray.max_distance;
    let mut best: Option<(f64, crate::scene::ObjectId, u32, usize)> = None;
    for instance in snapshot.objects() {
        if instance.mask() & object_mask == 0 {
            continue;
        }
        let local_origin =
            instance.from_world.matrix3 * (ray.origin - instance.to_world.translation);
        let local_dir = instance.from_world.transform_vector3(dir);
        let mesh = &instance.mesh;
        let p = |k: u32| mesh.positions[k as usize].as_dvec3();
        for (i, c) in mesh.trees.face_corners.iter().enumerate() {
            let hit = geom::ray_triangle(
                local_origin,
                local_dir,
                p(c[0]),
                p(c[1]),
                p(c[2]),
                0.0,
                t_max,
            );
            if let Some(t) = hit {
                let triangle = mesh.trees.face_triangles[i];
                let key = (instance.id(), triangle);
                if best.is_none_or(|(bt, id, tri, _)| t < bt || (t == bt && key < (id, tri))) {
                    best = Some((t, instance.id(), triangle, i));
                }
            }
        }
    }
    best.map(|(t, id, _, slot)| (t, id, slot))
}

/// A face or interior hit on the triangle of face-tree slot `slot`, at `point`.
fn triangle_hit(
    instance: &ObjectInstance,
    kind: EntityKind,
    slot: usize,
    distance: f64,
    point: DVec3,
) -> Hit {
    let triangle = instance.mesh.trees.face_triangles[slot];
    let face = instance.mesh.trees.face_elements[slot];
    let mut hit = base_hit(instance, kind, face, triangle, distance, -1.0, point);
    hit.normal = face_normal(instance, instance.mesh.trees.face_corners.get(slot));
    hit
}

/// Ray pick, brute force: the first surface hit over every triangle, then [`pick`] there;
/// or the vertices and edges within the pick distance of the ray when no surface is hit.
///
/// # Errors
/// As [`crate::query::pick_ray`].
pub fn pick_ray(snapshot: &Snapshot, request: &PickRequest, ray: &Ray) -> Result<Option<Hit>> {
    ray.validate()?;
    request.validate()?;
    let dir = ray.direction.normalize();
    let t_max = ray.max_distance;
    if let Some((t, id, slot)) = first_hit(snapshot, ray, request.object_mask) {
        let position = ray.origin + dir * t;
        let found = pick(snapshot, request, position)?;
        if found.is_none() && request.filter.contains(EntityKind::Face) {
            let instance = snapshot.object(id).expect("hit object is live");
            return Ok(Some(triangle_hit(
                instance,
                EntityKind::Face,
                slot,
                0.0,
                position,
            )));
        }
        return Ok(found);
    }
    let want_vertex = request.filter.contains(EntityKind::Vertex);
    let want_edge = request.filter.contains(EntityKind::Edge);
    let h = request.pick_distance;
    let mut hits = Vec::new();
    for instance in snapshot.objects() {
        if instance.mask() & request.object_mask == 0 {
            continue;
        }
        let to_frame = crate::query::ray_frame(instance, ray.origin);
        let mesh = &instance.mesh;
        let w = |k: u32| to_frame.transform_point3(mesh.positions[k as usize].as_dvec3());
        if want_vertex {
            for &v in &mesh.trees.vertex_points {
                let q = w(v);
                let t = q.dot(dir).max(0.0);
                let distance = (q - dir * t).length();
                if t <= t_max && distance <= h {
                    hits.push(base_hit(
                        instance,
                        EntityKind::Vertex,
                        v,
                        NO_INDEX,
                        distance,
                        -1.0,
                        q + ray.origin,
                    ));
                }
            }
        }
        if want_edge {
            for e in 0..mesh.topology.edge_count() {
                for (k, pts) in mesh.topology.edge(e).windows(2).enumerate() {
                    let (a, b) = (w(pts[0]), w(pts[1]));
                    let (s, t) = geom::closest_segment_ray(a, b, DVec3::ZERO, dir);
                    let on_segment = a + (b - a) * s;
                    let distance = (on_segment - dir * t).length();
                    if t <= t_max && distance <= h {
                        hits.push(base_hit(
                            instance,
                            EntityKind::Edge,
                            e as u32,
                            NO_INDEX,
                            distance,
                            k as f64 + s,
                            on_segment + ray.origin,
                        ));
                    }
                }
            }
        }
    }
    Ok(hits
        .into_iter()
        .min_by(|a, b| compare_hits(request.priority, a, b)))
}

/// The paper's `NearestPoint`: scan all boundary points (positions) of every visible object
/// for the one closest to `position`. Returns `(object, position index, distance)`.
///
/// This is the naive baseline of the benchmarks, not an exact closest point on the surface.
pub fn naive_nearest_point(
    snapshot: &Snapshot,
    position: DVec3,
    object_mask: u32,
) -> Option<(crate::scene::ObjectId, u32, f64)> {
    let mut best: Option<(crate::scene::ObjectId, u32, f64)> = None;
    for instance in snapshot.objects() {
        if instance.mask() & object_mask == 0 {
            continue;
        }
        let local = instance.from_world.transform_point3(position);
        let scale = instance.min_scale;
        let rigid = (instance.to_world.matrix3.determinant().abs() - scale * scale * scale).abs()
            < 1e-9 * scale * scale * scale;
        for (i, p) in instance.mesh.positions.iter().enumerate() {
            let d = if rigid {
                (p.as_dvec3() - local).length() * scale
            } else {
                (instance.to_world.transform_point3(p.as_dvec3()) - position).length()
            };
            if best.is_none_or(|b| d < b.2) {
                best = Some((instance.id(), i as u32, d));
            }
        }
    }
    best
}

/// Whether `a` ranks before `b`, for tests that compare hit lists.
pub fn ranks_before(priority: Priority, a: &Hit, b: &Hit) -> bool {
    compare_hits(priority, a, b) == Ordering::Less
}
