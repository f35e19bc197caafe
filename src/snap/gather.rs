//! Gathering the primitives snap candidates are made from: with the trees (the object tree,
//! then each mesh's vertex, edge, face and feature trees), or by brute force for the oracle.
//! Both keep exactly the primitives that pass the same exact tests, in the same order.

use std::sync::Arc;

use glam::DVec3;

use super::SnapDesc;
use super::candidates::Setup;
use super::context::SnapContext;
use super::features::MeshFeatures;
use super::view::View;
use crate::bvh::{TraversalCounters, boxes_overlap, line_meets_box, traverse};
use crate::error::Result;
use crate::geom;
use crate::query::{EntityFilter, ObjectFrame, PickRequest, QueryFrame, Ray, RegionShape};
use crate::scene::{ObjectId, ObjectInstance, Snapshot};

/// A gathered object: its slot and its mesh's features.
#[derive(Debug, Clone)]
pub(crate) struct GObject {
    pub slot: u32,
    pub features: Arc<MeshFeatures>,
}

/// A vertex entity within the gather radius (`q`: query frame, cursor at the origin).
#[derive(Debug, Clone, Copy)]
pub(crate) struct GVertex {
    pub obj: u32,
    pub vertex: u32,
    pub q: DVec3,
}

/// An edge segment (query frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct GSegment {
    pub obj: u32,
    pub edge: u32,
    pub segment: u32,
    pub ia: u32,
    pub ib: u32,
    pub a: DVec3,
    pub b: DVec3,
    /// For the segments around the cursor ([`Gathered::segments`]): the segment's point
    /// nearest to the cursor and its parameter, as the exact test found them (zero in the
    /// other lists).
    pub q: DVec3,
    pub t: f64,
}

impl GSegment {
    /// Edge segment `k` of `object` (see [`segment_ends`]), with its ends `a`, `b` in the
    /// query frame, its polyline and its index in it.
    fn of(object: &ObjectFrame<'_>, obj: u32, k: u32, a: DVec3, b: DVec3) -> Self {
        let topology = &object.instance.mesh.topology;
        let (ia, ib) = topology.segment_ends(k);
        let (edge, segment) = topology.polyline_of(k);
        Self {
            obj,
            edge,
            segment,
            ia,
            ib,
            a,
            b,
            q: DVec3::ZERO,
            t: 0.0,
        }
    }

    /// With the nearest point `(q, t)` of the exact test.
    pub(super) fn near(self, (q, t): (DVec3, f64)) -> Self {
        Self { q, t, ..self }
    }
}

/// A triangle (query frame) with its leaf slot, input index and face.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GTriangle {
    pub obj: u32,
    pub triangle: u32,
    pub face: u32,
    pub a: DVec3,
    pub b: DVec3,
    pub c: DVec3,
    /// The triangle's point nearest to the cursor, as the exact test found it.
    pub q: DVec3,
}

/// A feature of an object's mesh (index into [`MeshFeatures::features`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct GFeature {
    pub obj: u32,
    pub feature: u32,
}

/// A special point (query frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct GSpecial {
    pub object: ObjectId,
    pub index: u32,
    pub q: DVec3,
}

/// Everything gathered for one snap call.
#[derive(Debug, Default)]
pub(crate) struct Gathered {
    pub objects: Vec<GObject>,
    pub vertices: Vec<GVertex>,
    pub segments: Vec<GSegment>,
    pub triangles: Vec<GTriangle>,
    pub features: Vec<GFeature>,
    /// Segments whose projection onto the working plane comes within the radius of the
    /// cursor's projection (for apparent intersections).
    pub line_segments: Vec<GSegment>,
    /// Segments whose screen projection comes within the radius of the cursor's pixel (for
    /// apparent intersections in the camera view).
    pub view_segments: Vec<GSegment>,
    pub special: Vec<GSpecial>,
    /// Object slots met by the search around the cursor, near the working plane's normal
    /// line, near the view's pick line, and all of them: buffers reused between snaps.
    slots: [Vec<u32>; 4],
}

impl Gathered {
    fn clear(&mut self) {
        self.objects.clear();
        self.vertices.clear();
        self.segments.clear();
        self.triangles.clear();
        self.features.clear();
        self.line_segments.clear();
        self.view_segments.clear();
        self.special.clear();
    }

    /// Canonical order, so both gatherings hand identical lists to candidate generation.
    fn sort(&mut self) {
        self.vertices.sort_unstable_by_key(|v| (v.obj, v.vertex));
        self.segments
            .sort_unstable_by_key(|s| (s.obj, s.edge, s.segment));
        self.line_segments
            .sort_unstable_by_key(|s| (s.obj, s.edge, s.segment));
        self.view_segments
            .sort_unstable_by_key(|s| (s.obj, s.edge, s.segment));
        self.triangles.sort_unstable_by_key(|t| (t.obj, t.triangle));
        self.features.sort_unstable_by_key(|f| (f.obj, f.feature));
        self.special.sort_unstable_by_key(|s| (s.object, s.index));
    }
}

/// The pick request whose sphere is the gather region.
pub(super) fn region_request(setup: &Setup) -> PickRequest {
    PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: setup.gather_radius,
        filter: EntityFilter::ALL,
        object_mask: setup.desc.object_mask,
        ..PickRequest::default()
    }
}

/// The exact tests, shared by both gatherings.
pub(super) mod exact {
    use super::*;

    #[inline]
    pub fn vertex(q: DVec3, radius: f64) -> bool {
        q.length() <= radius
    }

    /// The nearest point and its parameter, when within the radius.
    #[inline]
    pub fn segment(a: DVec3, b: DVec3, radius: f64) -> Option<(DVec3, f64)> {
        let (q, t) = geom::closest_point_on_segment(DVec3::ZERO, a, b);
        (q.length() <= radius).then_some((q, t))
    }

    /// The nearest point, when within the radius.
    #[inline]
    pub fn triangle(a: DVec3, b: DVec3, c: DVec3, radius: f64) -> Option<DVec3> {
        let q = geom::closest_point_on_triangle(DVec3::ZERO, a, b, c).0;
        (q.length() <= radius).then_some(q)
    }

    /// The segment's screen projection within the view radius of the cursor's pixel.
    #[inline]
    pub fn segment_in_view(view: &View, position: DVec3, a: DVec3, b: DVec3) -> bool {
        view.segment_near(position + a, position + b)
    }

    /// The segment's projection onto the plane within `radius` of the cursor's projection.
    #[inline]
    pub fn segment_near_normal_line(a: DVec3, b: DVec3, n: DVec3, radius: f64) -> bool {
        let flat = |p: DVec3| p - n * p.dot(n);
        geom::closest_point_on_segment(DVec3::ZERO, flat(a), flat(b))
            .0
            .length()
            <= radius
    }
}

fn object_needed(instance: &ObjectInstance, setup: &Setup) -> bool {
    instance.mask & setup.desc.object_mask != 0
}

pub(super) fn prune(radius: f64) -> f64 {
    radius * radius * (1.0 + 1e-9) + f64::MIN_POSITIVE
}

/// Slots of the needed objects whose world boxes pass `meets` (a conservative box test), found
/// through the object tree with the same test on its nodes (appended to `slots`).
pub(super) fn objects_meeting(
    snapshot: &Snapshot,
    setup: &Setup,
    counters: &mut TraversalCounters,
    slots: &mut Vec<u32>,
    meets: impl Fn(DVec3, DVec3) -> bool,
) {
    let tree = &snapshot.tree;
    let bound = |lo: DVec3, hi: DVec3| if meets(lo, hi) { 0.0 } else { f64::INFINITY };
    let mut key = f64::INFINITY;
    traverse(&tree.tree, &mut key, counters, bound, |first, count, _| {
        for &slot in &tree.slots[first..first + count] {
            let Some(instance) = snapshot.slot(slot) else {
                continue;
            };
            if object_needed(instance, setup) && meets(instance.world_min, instance.world_max) {
                slots.push(slot);
            }
        }
    });
}

/// Slots of the needed objects whose world boxes come within `r` of `centre`, found through
/// the object tree, and, when the snap needs features, of those whose features reach outside
/// their boxes ([`SnapContext::feature_reach`]) with a feature box that does; sorted, without
/// repeats.
pub(super) fn ball_objects(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    centre: DVec3,
    r: f64,
    counters: &mut TraversalCounters,
    slots: &mut Vec<u32>,
) {
    let tree = &snapshot.tree;
    let (lo_w, hi_w) = (centre - r, centre + r);
    let mut key = prune(r);
    traverse(
        &tree.tree,
        &mut key,
        counters,
        |lo, hi| {
            if boxes_overlap(lo, hi, lo_w, hi_w) {
                geom::distance_squared_point_aabb(centre, lo, hi)
            } else {
                f64::INFINITY
            }
        },
        |first, count, key| {
            for i in first..first + count {
                let slot = tree.slots[i];
                let Some(instance) = snapshot.slot(slot) else {
                    continue;
                };
                if !object_needed(instance, setup) {
                    continue;
                }
                let d = geom::distance_squared_point_aabb(
                    centre,
                    instance.world_min,
                    instance.world_max,
                );
                if d <= *key {
                    slots.push(slot);
                }
            }
        },
    );
    let reach = if setup.need_features {
        ctx.feature_reach(snapshot)
    } else {
        &[]
    };
    for &(slot, lo, hi) in reach {
        let needed = snapshot.slot(slot).is_some_and(|o| object_needed(o, setup));
        if needed && geom::distance_squared_point_aabb(centre, lo, hi) <= prune(r) {
            slots.push(slot);
        }
    }
    slots.sort_unstable();
    slots.dedup();
}

/// Accelerated gathering.
/// With `skip_ball` (the snap neutral zone holds), the search around the cursor (vertices,
/// segments, triangles, features, special points) is skipped: it would find nothing. With
/// `keep`, the context's kept gather list ([`super::kept`]) stands in for the mesh tree walks
/// where it covers the gather (the result is the same).
pub(crate) fn gather(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    counters: &mut TraversalCounters,
    skip_ball: bool,
    keep: bool,
    out: &mut Gathered,
) {
    out.clear();
    let mut kept = std::mem::take(&mut ctx.kept);
    if keep {
        kept.prepare(snapshot, setup, ctx, counters, !skip_ball);
    }
    let request = region_request(setup);
    let frame = QueryFrame::new(&request, setup.position);
    let r = setup.gather_radius;
    let [mut slots, mut line_slots, mut view_slots, mut all] = std::mem::take(&mut out.slots);
    for v in [&mut slots, &mut line_slots, &mut view_slots, &mut all] {
        v.clear();
    }
    if setup.need_region && !skip_ball {
        ball_objects(
            snapshot,
            setup,
            ctx,
            setup.position,
            r,
            counters,
            &mut slots,
        );
    }
    if let Some(n) = setup.line_normal() {
        let (rr, o, inv) = (setup.radius, setup.position, n.recip());
        objects_meeting(snapshot, setup, counters, &mut line_slots, |lo, hi| {
            line_meets_box(o, inv, lo - rr, hi + rr)
        });
    }
    if let Some(view) = &setup.view {
        let mm = view.object_matrix(&glam::DAffine3::IDENTITY);
        objects_meeting(snapshot, setup, counters, &mut view_slots, |lo, hi| {
            view.box_near(&mm, lo, hi)
        });
    }
    all.extend(
        slots
            .iter()
            .chain(line_slots.iter())
            .chain(view_slots.iter())
            .copied(),
    );
    all.sort_unstable();
    all.dedup();
    slots.sort_unstable();
    line_slots.sort_unstable();
    view_slots.sort_unstable();
    for (obj, &slot) in all.iter().enumerate() {
        let instance = snapshot.slot(slot).expect("gathered slots are live");
        let features = if setup.need_features || setup.need_segments {
            ctx.features(instance)
        } else {
            Arc::new(MeshFeatures::default())
        };
        out.objects.push(GObject {
            slot,
            features: features.clone(),
        });
        let object = ObjectFrame::new(instance, &frame);
        let obj = obj as u32;
        if slots.binary_search(&slot).is_ok() {
            let needs_features = setup.need_features || setup.need_segments;
            match keep
                .then(|| kept.ball_object(slot, needs_features.then_some(&features)))
                .flatten()
            {
                Some(k) => super::kept::gather_object(&object, obj, setup, k, counters, out),
                None => gather_object(&object, obj, setup, &features, counters, out),
            }
        }
        if line_slots.binary_search(&slot).is_ok() {
            match (
                keep.then(|| kept.line_object(slot)).flatten(),
                setup.line_normal(),
            ) {
                (Some(k), Some(n)) => {
                    super::kept::gather_line(&object, obj, n, setup.radius, k, counters, out)
                }
                _ => gather_line(instance, &object, obj, setup, counters, out),
            }
        }
        if view_slots.binary_search(&slot).is_ok() {
            gather_view(instance, &object, obj, setup, counters, out);
        }
    }
    ctx.kept = kept;
    out.slots = [slots, line_slots, view_slots, all];
    if !skip_ball {
        gather_special(snapshot, setup, ctx, false, out);
    }
    out.sort();
}

fn gather_object(
    object: &ObjectFrame<'_>,
    obj: u32,
    setup: &Setup,
    features: &MeshFeatures,
    counters: &mut TraversalCounters,
    out: &mut Gathered,
) {
    let trees = &object.instance.mesh.trees;
    let r = setup.gather_radius;
    walk_mesh(object, setup, r, counters, |reached| match reached {
        Reached::Vertex(i) => gather_vertex(object, obj, trees.vertex_points[i], r, out),
        Reached::Segment(i) => gather_segment(object, obj, trees.edge_segments[i], r, out),
        Reached::Face(i) => gather_triangle(object, obj, i, r, out),
    });
    if setup.need_features {
        gather_features(object, obj, setup, features, counters, out);
    }
}

/// A primitive in a leaf a region walk of an object's mesh trees reached: its slot in the
/// vertex, edge or face tree.
pub(super) enum Reached {
    Vertex(usize),
    Segment(usize),
    Face(usize),
}

/// The region walks (radius `r` around the cursor, `f32` node tests) of the vertex, edge and
/// face trees of `object` that `setup` needs, in that order, calling `visit` for every
/// primitive in the leaves they reach; the exact tests are the caller's. The fresh gather and
/// the kept list's build both walk this way.
pub(super) fn walk_mesh(
    object: &ObjectFrame<'_>,
    setup: &Setup,
    r: f64,
    counters: &mut TraversalCounters,
    mut visit: impl FnMut(Reached),
) {
    let trees = &object.instance.mesh.trees;
    let region = object.region_query();
    let mut walk = |tree: &crate::bvh::WideTree, reached: fn(usize) -> Reached| {
        let mut key = prune(r);
        tree.walk_region(&region, &mut key, counters, |first, n, _| {
            for i in first..first + n {
                visit(reached(i));
            }
        });
    };
    if setup.need_vertices {
        walk(&trees.vertices, Reached::Vertex);
    }
    if setup.need_segments {
        walk(&trees.edges, Reached::Segment);
    }
    if setup.need_faces {
        walk(&trees.faces, Reached::Face);
    }
}

/// Vertex `v` (a position index), if it lies within `r` of the cursor.
pub(super) fn gather_vertex(
    object: &ObjectFrame<'_>,
    obj: u32,
    v: u32,
    r: f64,
    out: &mut Gathered,
) {
    let q = object.vertex(v);
    if exact::vertex(q, r) {
        out.vertices.push(GVertex { obj, vertex: v, q });
    }
}

/// The ends of edge segment `k` (the index of its first end in the topology's polyline
/// points, as the edge tree stores it) in the object's query frame.
fn segment_ends(object: &ObjectFrame<'_>, k: u32) -> (DVec3, DVec3) {
    let (a, b) = object.instance.mesh.topology.segment_ends(k);
    (object.vertex(a), object.vertex(b))
}

/// Edge segment `k` (see [`segment_ends`]), if it comes within `r` of the cursor (with its
/// nearest point).
pub(super) fn gather_segment(
    object: &ObjectFrame<'_>,
    obj: u32,
    k: u32,
    r: f64,
    out: &mut Gathered,
) {
    let (a, b) = segment_ends(object, k);
    if let Some(near) = exact::segment(a, b, r) {
        out.segments
            .push(GSegment::of(object, obj, k, a, b).near(near));
    }
}

/// Edge segment `k`, if its screen projection comes within the view radius of the cursor's
/// pixel (apparent intersections in the camera view).
fn gather_view_segment(
    object: &ObjectFrame<'_>,
    obj: u32,
    k: u32,
    view: &View,
    position: DVec3,
    out: &mut Gathered,
) {
    let (a, b) = segment_ends(object, k);
    if exact::segment_in_view(view, position, a, b) {
        out.view_segments.push(GSegment::of(object, obj, k, a, b));
    }
}

/// Edge segment `k`, if its projection onto the plane of normal `n` comes within `r` of the
/// cursor's (the segments near the working plane's normal line).
pub(super) fn gather_line_segment(
    object: &ObjectFrame<'_>,
    obj: u32,
    k: u32,
    n: DVec3,
    r: f64,
    out: &mut Gathered,
) {
    let (a, b) = segment_ends(object, k);
    if exact::segment_near_normal_line(a, b, n, r) {
        out.line_segments.push(GSegment::of(object, obj, k, a, b));
    }
}

/// Whether edge segment `k` comes near the line through the cursor along `n` (see
/// [`gather_line_segment`]).
pub(super) fn segment_near_line(object: &ObjectFrame<'_>, k: u32, n: DVec3, r: f64) -> bool {
    let (a, b) = segment_ends(object, k);
    exact::segment_near_normal_line(a, b, n, r)
}

/// Whether edge segment `k` comes within `r` of the cursor.
pub(super) fn segment_within(object: &ObjectFrame<'_>, k: u32, r: f64) -> bool {
    let (a, b) = segment_ends(object, k);
    exact::segment(a, b, r).is_some()
}

/// The features in the leaves of the feature tree a region walk reaches.
pub(super) fn gather_features(
    object: &ObjectFrame<'_>,
    obj: u32,
    setup: &Setup,
    features: &MeshFeatures,
    counters: &mut TraversalCounters,
    out: &mut Gathered,
) {
    let bound = |lo: DVec3, hi: DVec3| object.region_bound(lo, hi);
    let mut key = prune(setup.gather_radius);
    traverse(&features.tree, &mut key, counters, bound, |first, n, _| {
        for i in first..first + n {
            out.features.push(GFeature {
                obj,
                feature: i as u32,
            });
        }
    });
}

/// Triangle slot `i` of the object's face tree, if it lies within `r` of the cursor.
pub(super) fn gather_triangle(
    object: &ObjectFrame<'_>,
    obj: u32,
    i: usize,
    r: f64,
    out: &mut Gathered,
) {
    let mesh = &object.instance.mesh;
    let trees = &mesh.trees;
    let triangle = trees.face_triangles[i];
    let face = trees.face_elements[i];
    let corners = trees.face_corners.get(i).map(|k| object.vertex(k));
    gather_corners(obj, triangle, face, corners, r, out);
}

/// Input triangle `triangle` of face `face`, given by its corners in the query frame, if it
/// lies within `r` of the cursor.
pub(super) fn gather_corners(
    obj: u32,
    triangle: u32,
    face: u32,
    [a, b, c]: [DVec3; 3],
    r: f64,
    out: &mut Gathered,
) {
    if let Some(q) = exact::triangle(a, b, c, r) {
        out.triangles.push(GTriangle {
            obj,
            triangle,
            face,
            a,
            b,
            c,
            q,
        });
    }
}

fn gather_line(
    instance: &ObjectInstance,
    object: &ObjectFrame<'_>,
    obj: u32,
    setup: &Setup,
    counters: &mut TraversalCounters,
    out: &mut Gathered,
) {
    let Some(n) = setup.line_normal() else {
        return;
    };
    let r = setup.radius;
    walk_line(instance, object, n, r, counters, |k| {
        gather_line_segment(object, obj, k, n, r, out);
    });
}

/// Calls `found` with the object's edge segments in the edge-tree leaves that can come within
/// `r` of the line through the cursor along `n` (world direction).
pub(super) fn walk_line(
    instance: &ObjectInstance,
    object: &ObjectFrame<'_>,
    n: DVec3,
    r: f64,
    counters: &mut TraversalCounters,
    mut found: impl FnMut(u32),
) {
    let trees = &instance.mesh.trees;
    let origin = object.local_position;
    let dir = instance.from_world.transform_vector3(n);
    let m = instance.from_world.matrix3.transpose();
    let grow =
        DVec3::new(m.x_axis.length(), m.y_axis.length(), m.z_axis.length()) * r * (1.0 + 1e-9);
    let inv = dir.recip();
    let bound = |lo: DVec3, hi: DVec3| {
        let (lo, hi) = (lo - grow, hi + grow);
        let hit = line_meets_box(origin, inv, lo, hi);
        if hit { 0.0 } else { f64::INFINITY }
    };
    let mut key = f64::INFINITY;
    let leaf = |first: usize, count: usize, _: &mut f64| {
        for &k in &trees.edge_segments[first..first + count] {
            found(k);
        }
    };
    // A line along a local axis (the usual case: an axis-aligned working plane and an
    // unrotated object) is a column the region walk tests in f32 lanes.
    let along = |k: usize| dir[k] != 0.0 && (0..3).all(|j| j == k || dir[j] == 0.0);
    match (0..3).find(|&k| along(k)) {
        Some(axis) => {
            let column = object.column_query(axis, grow);
            trees.edges.walk_region(&column, &mut key, counters, leaf);
        }
        None => traverse(&trees.edges, &mut key, counters, bound, leaf),
    }
}

fn gather_view(
    instance: &ObjectInstance,
    object: &ObjectFrame<'_>,
    obj: u32,
    setup: &Setup,
    counters: &mut TraversalCounters,
    out: &mut Gathered,
) {
    let Some(view) = &setup.view else {
        return;
    };
    let trees = &instance.mesh.trees;
    let mm = view.object_matrix(&instance.to_world);
    let bound = |lo: DVec3, hi: DVec3| {
        if view.box_near(&mm, lo, hi) {
            0.0
        } else {
            f64::INFINITY
        }
    };
    let mut key = f64::INFINITY;
    traverse(
        &trees.edges,
        &mut key,
        counters,
        bound,
        |first, count, _| {
            for &k in &trees.edge_segments[first..first + count] {
                gather_view_segment(object, obj, k, view, setup.position, out);
            }
        },
    );
}

/// World box of a local box under an affine map (exact for the corners).
fn mapped_box(instance: &ObjectInstance, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
    let mut min = DVec3::INFINITY;
    let mut max = DVec3::NEG_INFINITY;
    for k in 0..8 {
        let p = DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let w = instance.mesh_to_world(p);
        min = min.min(w);
        max = max.max(w);
    }
    let slack = (min.abs().max(max.abs())) * 1e-12;
    (min - slack, max + slack)
}

fn gather_special(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &SnapContext,
    brute_force: bool,
    out: &mut Gathered,
) {
    if !setup.desc.modes.contains(super::SnapMode::Special) {
        return;
    }
    let r = setup.radius;
    for (id, points) in ctx.special_points.sorted() {
        let Some(instance) = snapshot.object(id) else {
            continue;
        };
        if !object_needed(instance, setup) {
            continue;
        }
        if !brute_force {
            let (lo, hi) = mapped_box(instance, points.min, points.max);
            if geom::distance_squared_point_aabb(setup.position, lo, hi) > prune(r) {
                continue;
            }
        }
        for (i, p) in points.points.iter().enumerate() {
            let q = instance.mesh_to_world(*p) - setup.position;
            if exact::vertex(q, r) {
                out.special.push(GSpecial {
                    object: id,
                    index: i as u32,
                    q,
                });
            }
        }
    }
}

/// Brute-force gathering: every primitive of every visible object through the exact tests.
pub(crate) fn gather_brute_force(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    out: &mut Gathered,
) {
    out.clear();
    let request = region_request(setup);
    let frame = QueryFrame::new(&request, setup.position);
    let r = setup.gather_radius;
    let mut obj = 0u32;
    for (slot, entry) in snapshot.objects.iter().enumerate() {
        let Some(instance) = entry.as_ref() else {
            continue;
        };
        if !object_needed(instance, setup) {
            continue;
        }
        let features = if setup.need_features || setup.need_segments {
            ctx.features(instance)
        } else {
            Arc::new(MeshFeatures::default())
        };
        out.objects.push(GObject {
            slot: slot as u32,
            features: features.clone(),
        });
        let object = ObjectFrame::new(instance, &frame);
        let mesh = &instance.mesh;
        let topology = &mesh.topology;
        if setup.need_region {
            if setup.need_vertices {
                for &v in &mesh.trees.vertex_points {
                    gather_vertex(&object, obj, v, r, out);
                }
            }
            if setup.need_segments {
                for k in topology.segments() {
                    gather_segment(&object, obj, k, r, out);
                }
            }
            if setup.need_faces {
                for i in 0..mesh.trees.face_corners.len() {
                    gather_triangle(&object, obj, i, r, out);
                }
            }
            if setup.need_features {
                for i in 0..features.features.len() {
                    out.features.push(GFeature {
                        obj,
                        feature: i as u32,
                    });
                }
            }
        }
        if let Some(view) = &setup.view {
            for k in topology.segments() {
                gather_view_segment(&object, obj, k, view, setup.position, out);
            }
        }
        if let Some(n) = setup.line_normal() {
            for k in topology.segments() {
                gather_line_segment(&object, obj, k, n, setup.radius, out);
            }
        }
        obj += 1;
    }
    gather_special(snapshot, setup, ctx, true, out);
    out.sort();
}

/// Where a snap ray places the cursor (see [`super::snap_ray_position`]) and, when that is a
/// surface point, its depth along the ray.
pub(crate) fn ray_position_with(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    counters: &mut TraversalCounters,
    brute_force: bool,
) -> Result<Option<(DVec3, Option<f64>)>> {
    desc.validate()?;
    ray.validate()?;
    let dir = ray.direction.normalize();
    // The surface a ray snap starts from is the one a raycast meets (the oracle's for the
    // brute-force snap): the same walk and arithmetic as ray picks.
    let surface = if brute_force {
        crate::oracle::raycast(snapshot, ray, desc.object_mask)?.map(|hit| hit.distance)
    } else {
        crate::query::ray::first_surface_hit(snapshot, ray, desc.object_mask, counters)
            .map(|hit| hit.t)
    };
    if let Some(t) = surface {
        return Ok(Some((ray.origin + dir * t, Some(t))));
    }
    if let Some(wp) = &desc.working_plane {
        let (_, _, n) = wp.axes();
        let denom = dir.dot(n);
        if denom.abs() > 1e-12 {
            let t = (wp.origin - ray.origin).dot(n) / denom;
            if t >= 0.0 && t <= ray.max_distance {
                return Ok(Some((ray.origin + dir * t, None)));
            }
        }
    }
    // Wireframes and point clouds: the nearest vertex or edge near the ray.
    let far = snapshot.tree.tree.nodes.first().map(|root| {
        let lo = root.aabb().min.as_dvec3();
        let hi = root.aabb().max.as_dvec3();
        let mut d = 0.0f64;
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            d = d.max((c - ray.origin).dot(dir));
        }
        d
    });
    let Some(far) = far else {
        return Ok(None);
    };
    let Ok(generous) = desc.world_tolerance(ray.origin + dir * far.max(0.0)) else {
        return Ok(None);
    };
    let request = PickRequest {
        pick_distance: generous,
        filter: EntityFilter::VERTEX | EntityFilter::EDGE,
        object_mask: desc.object_mask,
        ..PickRequest::default()
    };
    let mut scratch = crate::query::QueryScratch::default();
    let hit = if brute_force {
        crate::oracle::pick_ray(snapshot, &request, ray)?
    } else {
        crate::query::pick_ray(snapshot, &request, ray, &mut scratch)?
    };
    counters.nodes_visited += scratch.counters.nodes_visited;
    counters.exact_tests += scratch.counters.exact_tests;
    Ok(hit.and_then(|h| {
        let tol = desc.world_tolerance(h.point).ok()?;
        (h.distance <= tol).then_some((h.point, None))
    }))
}

pub(crate) fn ray_position(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    counters: &mut TraversalCounters,
) -> Result<Option<DVec3>> {
    Ok(ray_position_with(snapshot, desc, ray, counters, false)?.map(|p| p.0))
}
