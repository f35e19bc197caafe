//! Ray picks (desktop mode): the first surface a camera ray meets, then a pick there.

use std::cmp::Ordering;

use glam::{DAffine3, DVec3};

use super::pick::{QueryScratch, face_world_normal, pick_near_face};
use super::{EntityKind, Hit, NO_INDEX, PickRequest, Priority, Ray, compare_hits};
use crate::bvh::{RayQuery, TraversalCounters, ray_box_entry, traverse};
use crate::error::Result;
use crate::geom;
use crate::scene::{ObjectInstance, Snapshot};

/// The first surface hit of a ray: distance along the (normalized) ray, object slot, triangle slot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SurfaceHit {
    pub t: f64,
    pub slot: u32,
    pub primitive: u32,
}

/// Normalized direction and world-unit distance limit of a validated ray.
pub(crate) fn normalized(ray: &Ray) -> (DVec3, f64) {
    (ray.direction.normalize(), ray.max_distance)
}

/// First surface hit along the ray among objects visible to `object_mask`.
pub(crate) fn first_surface_hit(
    snapshot: &Snapshot,
    ray: &Ray,
    object_mask: u32,
    counters: &mut TraversalCounters,
) -> Option<SurfaceHit> {
    let (dir, t_max) = normalized(ray);
    let origin = ray.origin;
    let inv = dir.recip();
    let mut best_t = t_max;
    let mut best: Option<SurfaceHit> = None;
    let tree = &snapshot.tree;
    let mut inner = TraversalCounters::default();
    traverse(
        &tree.tree,
        &mut best_t,
        counters,
        |lo, hi| ray_box_entry(origin, inv, t_max, lo, hi),
        |first, count, best_t| {
            for i in first..first + count {
                let slot = tree.slots[i];
                let Some(instance) = snapshot.slot(slot) else {
                    continue;
                };
                if instance.mask & object_mask == 0 {
                    continue;
                }
                if let Some((t, primitive)) =
                    object_surface_hit(instance, origin, dir, *best_t, &mut inner)
                {
                    let better = match best {
                        None => true,
                        Some(b) => {
                            t < b.t
                                || (t == b.t
                                    && instance.id
                                        < snapshot.slot(b.slot).map_or(instance.id, |o| o.id))
                        }
                    };
                    if better {
                        best = Some(SurfaceHit { t, slot, primitive });
                        *best_t = t;
                    }
                }
            }
        },
    );
    counters.nodes_visited += inner.nodes_visited;
    counters.exact_tests += inner.exact_tests;
    best
}

/// Nearest triangle hit of one object within `t_max`: `(t, triangle slot)`. The ray is mapped
/// into mesh storage coordinates with its parameter unchanged (affine maps preserve it).
pub(crate) fn object_surface_hit(
    instance: &ObjectInstance,
    origin: DVec3,
    dir: DVec3,
    t_max: f64,
    counters: &mut TraversalCounters,
) -> Option<(f64, u32)> {
    let local_origin = instance.from_world.matrix3 * (origin - instance.to_world.translation);
    let local_dir = instance.from_world.transform_vector3(dir);
    let mesh = &instance.mesh;
    let trees = &mesh.trees;
    let extent = f64::from(mesh.local_extent());
    let query = RayQuery::new(local_origin, local_dir, t_max, extent);
    let sheared = geom::ShearedRay::new(local_origin, local_dir)?;
    let mut best_t = t_max;
    let mut best: Option<(f64, u32)> = None;
    trees
        .faces
        .walk_ray(&query, &mut best_t, counters, |first, count, best_t| {
            for i in first..first + count {
                let c = trees.face_corners.get(i);
                let p = |k: u32| mesh.positions[k as usize].as_dvec3();
                if let Some(t) = sheared.hit(p(c[0]), p(c[1]), p(c[2]), 0.0, *best_t) {
                    let better = match best {
                        None => true,
                        Some((bt, bi)) => {
                            t < bt
                                || (t == bt
                                    && trees.face_triangles[i] < trees.face_triangles[bi as usize])
                        }
                    };
                    if better {
                        best = Some((t, i as u32));
                        *best_t = t;
                    }
                }
            }
        });
    best
}

/// Ray pick: places the pick region where the ray first meets a surface and picks there
/// (vertices and edges near the hit point win over the face under the chosen priority).
///
/// When the ray meets no surface, vertices and edges (if allowed) within the pick distance
/// *of the ray* are candidates: wireframes and point clouds stay pickable. They rank by kind
/// (topology priority) and by distance from the ray; `Hit::distance` is that distance.
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] for a non-finite origin, a zero or non-finite
/// direction, a non-positive distance limit, or an invalid request.
pub fn pick_ray(
    snapshot: &Snapshot,
    request: &PickRequest,
    ray: &Ray,
    scratch: &mut QueryScratch,
) -> Result<Option<Hit>> {
    ray.validate()?;
    request.validate()?;
    if let Some((position, hit)) =
        surface_point(snapshot, ray, request.object_mask, &mut scratch.counters)
    {
        let found = pick_near_face(
            snapshot,
            request,
            position,
            scratch,
            Some((hit.slot, hit.primitive)),
        )?;
        return Ok(or_hit_face(snapshot, request, &hit, position, found));
    }
    Ok(near_ray(snapshot, request, ray, &mut scratch.counters))
}

/// Raycast: the first surface a ray meets, with no pick region around it: the face hit of
/// the nearest triangle along the ray among the objects visible to `object_mask`, or `None`.
///
/// The hit is a [`EntityKind::Face`] hit: `point` is where the ray meets the triangle,
/// `normal` the triangle's unit normal (oriented by its winding), `triangle` the input
/// triangle and `element` its face, and `distance` the distance **along the ray** from its
/// origin (world units), at most `ray.max_distance`. Ties in distance go to the lower object
/// id, then the lower triangle index. Triangles are hit from both sides; a ray whose origin
/// lies on a surface hits it at distance 0.
///
/// This is what an engine places a pick cube with (see [`pick_ray`], which adds the pick
/// around the hit point); it is also the cheapest query when only the surface under a ray is
/// wanted.
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] for a non-finite origin, a zero or non-finite
/// direction, or a non-positive distance limit.
pub fn raycast(
    snapshot: &Snapshot,
    ray: &Ray,
    object_mask: u32,
    scratch: &mut QueryScratch,
) -> Result<Option<Hit>> {
    ray.validate()?;
    Ok(
        surface_point(snapshot, ray, object_mask, &mut scratch.counters).map(
            |(position, surface)| {
                let mut hit = surface_hit_as_face(snapshot, &surface, position);
                hit.distance = surface.t;
                hit
            },
        ),
    )
}

/// Where a ray pick places the region: the point where the ray first meets a surface, with
/// the triangle it met; `None` when it meets none.
pub(crate) fn surface_point(
    snapshot: &Snapshot,
    ray: &Ray,
    object_mask: u32,
    counters: &mut TraversalCounters,
) -> Option<(DVec3, SurfaceHit)> {
    let hit = first_surface_hit(snapshot, ray, object_mask, counters)?;
    let (dir, _) = normalized(ray);
    Some((ray.origin + dir * hit.t, hit))
}

/// The rule after the pick at the surface point: the face the ray met is always a candidate,
/// even when rounding puts the hit point a hair outside a region of zero size.
pub(crate) fn or_hit_face(
    snapshot: &Snapshot,
    request: &PickRequest,
    surface: &SurfaceHit,
    position: DVec3,
    found: Option<Hit>,
) -> Option<Hit> {
    if found.is_none() && request.filter.contains(EntityKind::Face) {
        return Some(surface_hit_as_face(snapshot, surface, position));
    }
    found
}

fn surface_hit_as_face(snapshot: &Snapshot, hit: &SurfaceHit, position: DVec3) -> Hit {
    let instance = snapshot.slot(hit.slot).expect("hit slots are live");
    let trees = &instance.mesh.trees;
    let triangle = trees.face_triangles[hit.primitive as usize];
    Hit {
        kind: EntityKind::Face,
        object: instance.id,
        user_data: instance.user_data,
        mesh: instance.mesh_id,
        element: trees.face_elements[hit.primitive as usize],
        triangle,
        point: position,
        normal: face_world_normal(instance, hit.primitive as usize),
        distance: 0.0,
        edge_parameter: -1.0,
    }
}

/// Vertices and edges within the pick distance of a ray that met no surface.
pub(crate) fn near_ray(
    snapshot: &Snapshot,
    request: &PickRequest,
    ray: &Ray,
    counters: &mut TraversalCounters,
) -> Option<Hit> {
    let want_vertex = request.filter.contains(EntityKind::Vertex);
    let want_edge = request.filter.contains(EntityKind::Edge);
    if !want_vertex && !want_edge {
        return None;
    }
    let (dir, t_max) = normalized(ray);
    let h = request.pick_distance;
    let origin = ray.origin;
    let inv = dir.recip();
    let tree = &snapshot.tree;
    let mut best: Option<Hit> = None;
    let mut unbounded = f64::INFINITY;
    let mut inner = TraversalCounters::default();
    traverse(
        &tree.tree,
        &mut unbounded,
        counters,
        |lo, hi| ray_box_entry(origin, inv, t_max, lo - h, hi + h),
        |first, count, _| {
            for i in first..first + count {
                let slot = tree.slots[i];
                let Some(instance) = snapshot.slot(slot) else {
                    continue;
                };
                if instance.mask & request.object_mask == 0 {
                    continue;
                }
                object_near_ray(
                    instance,
                    request,
                    origin,
                    dir,
                    t_max,
                    want_vertex,
                    want_edge,
                    &mut best,
                    &mut inner,
                );
            }
        },
    );
    counters.nodes_visited += inner.nodes_visited;
    counters.exact_tests += inner.exact_tests;
    best
}

/// The ray frame: world translated to the ray origin, so coordinates stay small.
pub(crate) fn ray_frame(instance: &ObjectInstance, origin: DVec3) -> DAffine3 {
    DAffine3 {
        matrix3: instance.to_world.matrix3,
        translation: instance.to_world.translation - origin,
    }
}

/// Offers the vertices and edges of one object within `h` of the ray.
#[allow(clippy::too_many_arguments)]
pub(crate) fn object_near_ray(
    instance: &ObjectInstance,
    request: &PickRequest,
    origin: DVec3,
    dir: DVec3,
    t_max: f64,
    want_vertex: bool,
    want_edge: bool,
    best: &mut Option<Hit>,
    counters: &mut TraversalCounters,
) {
    let h = request.pick_distance;
    let mesh = &instance.mesh;
    let trees = &mesh.trees;
    let to_frame = ray_frame(instance, origin);
    let local_origin = instance.from_world.matrix3 * (origin - instance.to_world.translation);
    let local_dir = instance.from_world.transform_vector3(dir);
    let inv = local_dir.recip();
    // The world capsule of radius h maps to a local ellipsoidal tube; its box half-extent along
    // local axis i is h times the length of row i of the inverse linear map.
    let m = instance.from_world.matrix3.transpose();
    let grow =
        DVec3::new(m.x_axis.length(), m.y_axis.length(), m.z_axis.length()) * h * (1.0 + 1e-9);
    let bound = |lo: DVec3, hi: DVec3| {
        let t = ray_box_entry(local_origin, inv, t_max, lo - grow, hi + grow);
        if t.is_finite() { 0.0 } else { f64::INFINITY }
    };
    let offer = |best: &mut Option<Hit>, hit: Hit| {
        let better = match best {
            None => true,
            Some(b) => compare_hits(request.priority, &hit, b) == Ordering::Less,
        };
        if better {
            *best = Some(hit);
        }
    };
    let skeleton = |kind, element, distance, edge_parameter, point: DVec3| Hit {
        kind,
        object: instance.id,
        user_data: instance.user_data,
        mesh: instance.mesh_id,
        element,
        triangle: NO_INDEX,
        point: point + origin,
        normal: DVec3::ZERO,
        distance,
        edge_parameter,
    };
    let mut unbounded = f64::INFINITY;
    if want_vertex {
        traverse(
            &trees.vertices,
            &mut unbounded,
            counters,
            bound,
            |first, count, _| {
                for i in first..first + count {
                    let v = trees.vertex_points[i];
                    let w = to_frame.transform_point3(mesh.positions[v as usize].as_dvec3());
                    let t = w.dot(dir).max(0.0);
                    if t > t_max {
                        continue;
                    }
                    let distance = (w - dir * t).length();
                    if distance <= h {
                        offer(best, skeleton(EntityKind::Vertex, v, distance, -1.0, w));
                    }
                }
            },
        );
    }
    // Topology priority: an edge never beats a vertex, so skip edges once a vertex is found.
    let vertex_found = best.is_some_and(|b| b.kind == EntityKind::Vertex);
    if want_edge && !(request.priority == Priority::Topology && vertex_found) {
        traverse(
            &trees.edges,
            &mut unbounded,
            counters,
            bound,
            |first, count, _| {
                for i in first..first + count {
                    let k = trees.edge_segments[i];
                    let (a, b) = mesh.topology.segment_ends(k);
                    let a = to_frame.transform_point3(mesh.positions[a as usize].as_dvec3());
                    let b = to_frame.transform_point3(mesh.positions[b as usize].as_dvec3());
                    let (sp, t) = geom::closest_segment_ray(a, b, DVec3::ZERO, dir);
                    if t > t_max {
                        continue;
                    }
                    let on_segment = a + (b - a) * sp;
                    let distance = (on_segment - dir * t).length();
                    if distance <= h {
                        let (edge, segment) = mesh.topology.polyline_of(k);
                        offer(
                            best,
                            skeleton(
                                EntityKind::Edge,
                                edge,
                                distance,
                                segment as f64 + sp,
                                on_segment,
                            ),
                        );
                    }
                }
            },
        );
    }
}
