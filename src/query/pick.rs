//! Picks around a point: multi-level checks from the object tree down to exact closest points.

use std::cmp::Ordering;

use glam::{DAffine3, DMat3, DQuat, DVec3};

use super::cut::TreeCut;
use super::{
    EntityFilter, EntityKind, Hit, NO_INDEX, PickRequest, Priority, RegionShape, check_position,
    compare_hits,
};
use crate::bvh::{RayQuery, TraversalCounters, boxes_overlap, f32_down, f32_up, traverse};
use crate::error::Result;
use crate::geom;
use crate::scene::{ObjectInstance, Snapshot};

/// Reusable buffers for queries, so the query path does not allocate once warmed up.
#[derive(Debug, Default)]
pub struct QueryScratch {
    /// Candidate objects: (squared world box distance, slot).
    pub(crate) objects: Vec<(f64, u32)>,
    /// Statistics of the queries run with this scratch.
    pub counters: TraversalCounters,
}

/// The query frame: cursor at the origin, axes of the pick cube, world units.
#[derive(Clone, Copy, Debug)]
pub(crate) struct QueryFrame {
    pub position: DVec3,
    /// Query frame to world rotation (identity for an axis-aligned cube or a sphere).
    pub rotation: DMat3,
    /// Whether `rotation` is the identity: the frame's axes are the world's, and the
    /// products with it are skipped (they would only copy, up to the sign of zeros).
    pub axis_aligned: bool,
    pub h: f64,
    pub shape: RegionShape,
    /// World box of the region.
    pub world_min: DVec3,
    pub world_max: DVec3,
}

impl QueryFrame {
    pub(crate) fn new(request: &PickRequest, position: DVec3) -> Self {
        let h = request.pick_distance;
        let (rotation, axis_aligned) = match request.shape {
            // The default, unrotated cube: the identity without normalizing and expanding it.
            RegionShape::Cube if request.orientation == DQuat::IDENTITY => (DMat3::IDENTITY, true),
            RegionShape::Cube => {
                let rotation = DMat3::from_quat(request.orientation.normalize());
                (rotation, rotation == DMat3::IDENTITY)
            }
            RegionShape::Sphere => (DMat3::IDENTITY, true),
        };
        // The world box's half extent: |rotation| · (h, h, h), which is (h, h, h) itself for
        // the identity (the products with its zeros add nothing).
        let extent = if axis_aligned {
            DVec3::splat(h)
        } else {
            let abs = DMat3::from_cols(
                rotation.x_axis.abs(),
                rotation.y_axis.abs(),
                rotation.z_axis.abs(),
            );
            abs * DVec3::splat(h)
        };
        Self {
            position,
            rotation,
            axis_aligned,
            h,
            shape: request.shape,
            world_min: position - extent,
            world_max: position + extent,
        }
    }

    /// Whether a world-space point (given in the query frame) lies in the region.
    #[inline]
    pub(crate) fn contains_point(&self, q: DVec3, distance: f64) -> bool {
        match self.shape {
            RegionShape::Cube => geom::cube_contains_point(self.h, q),
            RegionShape::Sphere => distance <= self.h,
        }
    }

    /// Whether a segment (query frame) meets the region; `distance` is its distance from the
    /// cursor. The one membership predicate, shared with the oracle.
    #[inline]
    pub(crate) fn meets_segment(&self, a: DVec3, b: DVec3, distance: f64) -> bool {
        match self.shape {
            RegionShape::Cube => {
                distance <= self.h
                    || (distance <= self.h * 1.7320508075688774
                        && geom::cube_overlaps_segment(self.h, a, b))
            }
            RegionShape::Sphere => distance <= self.h,
        }
    }

    /// Whether a triangle (query frame) meets the region; shared with the oracle.
    #[inline]
    pub(crate) fn meets_triangle(&self, a: DVec3, b: DVec3, c: DVec3, distance: f64) -> bool {
        match self.shape {
            RegionShape::Cube => {
                distance <= self.h
                    || (distance <= self.h * 1.7320508075688774
                        && geom::cube_overlaps_triangle(self.h, a, b, c))
            }
            RegionShape::Sphere => distance <= self.h,
        }
    }

    /// A query-frame point back in world space.
    #[inline]
    pub(crate) fn to_world(self, q: DVec3) -> DVec3 {
        if self.axis_aligned {
            self.position + q
        } else {
            self.position + self.rotation * q
        }
    }
}

/// One object seen from the query frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ObjectFrame<'a> {
    pub instance: &'a ObjectInstance,
    /// Mesh storage coordinates to the query frame.
    pub to_query: DAffine3,
    /// Whether `to_query` only translates (an object placed without rotation or scale, seen
    /// from an axis-aligned region): corners then move by one addition each.
    pub translation_only: bool,
    /// The cursor in mesh storage coordinates.
    pub local_position: DVec3,
    /// Local box enclosing the region's pre-image.
    pub local_min: DVec3,
    pub local_max: DVec3,
    pub scale_sq: f64,
    /// Local-space rounding allowance added to every node box.
    pub slack: f64,
}

impl<'a> ObjectFrame<'a> {
    #[inline(always)]
    pub(crate) fn new(instance: &'a ObjectInstance, frame: &QueryFrame) -> Self {
        let to_query = if frame.axis_aligned {
            DAffine3 {
                matrix3: instance.to_world.matrix3,
                translation: instance.to_world.translation - frame.position,
            }
        } else {
            let inv_rotation = frame.rotation.transpose();
            DAffine3 {
                matrix3: inv_rotation * instance.to_world.matrix3,
                translation: inv_rotation * (instance.to_world.translation - frame.position),
            }
        };
        // Subtract in world space first: far from the origin (1e7 and beyond) this keeps the
        // local cursor accurate to the object's own scale, not to the world's.
        let local_position =
            instance.from_world.matrix3 * (frame.position - instance.to_world.translation);
        // Query frame to local: from_world ∘ rotation. Its absolute value bounds the cube.
        let m = if frame.axis_aligned {
            instance.from_world.matrix3
        } else {
            instance.from_world.matrix3 * frame.rotation
        };
        let abs = DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        let extent = abs * DVec3::splat(frame.h);
        // Rounding in `local_position` and in the query-frame vertices is far below this
        // slack; widening every box by it keeps culling and pruning conservative, so exact
        // ties are never pruned.
        let mesh_extent = f64::from(instance.mesh.local_extent());
        let slack = 1e-11
            * (local_position.abs().max_element() + extent.max_element() + mesh_extent.max(0.0));
        Self {
            instance,
            to_query,
            translation_only: to_query.matrix3 == DMat3::IDENTITY,
            local_position,
            local_min: local_position - extent - slack,
            local_max: local_position + extent + slack,
            scale_sq: instance.min_scale * instance.min_scale,
            slack,
        }
    }

    #[inline]
    pub(crate) fn vertex(&self, position_index: u32) -> DVec3 {
        let v = self.instance.mesh.positions[position_index as usize].as_dvec3();
        if self.translation_only {
            // What the full transform computes with an identity matrix, without the products.
            v + self.to_query.translation
        } else {
            self.to_query.transform_point3(v)
        }
    }

    /// Lower bound of the squared world distance from the cursor to anything in a local box,
    /// or infinity when the box misses the region.
    #[inline]
    pub(crate) fn region_bound(&self, lo: DVec3, hi: DVec3) -> f64 {
        if !boxes_overlap(lo, hi, self.local_min, self.local_max) {
            return f64::INFINITY;
        }
        self.distance_bound(lo, hi)
    }

    /// The region in `f32` for the fast region walk ([`crate::bvh::WideTree::walk_region`]).
    pub(crate) fn region_query(&self) -> crate::bvh::RegionQuery {
        let mesh_extent = self.instance.mesh.local_extent();
        let p = self.local_position.as_vec3a();
        // Covers |p − p32| (half an f32 ulp of |p|) and the cancellation in box − p (an ulp
        // of the box coordinates), with a wide margin.
        let slack = 1e-6 * (p.abs().max_element() + mesh_extent.max(0.0))
            + self.slack as f32
            + f32::MIN_POSITIVE;
        let (lo, hi) = crate::bvh::outward_f32_box_fast(self.local_min, self.local_max);
        crate::bvh::RegionQuery {
            p,
            lo,
            hi,
            slack,
            scale_sq: (self.scale_sq as f32) * (1.0 - 1e-6),
        }
    }

    /// A region walk query for the column around the line through the cursor along local axis
    /// `axis`, `grow` wide (local units) in the other two: the walk's box test alone (every
    /// bound is zero), for gathering what lies near that line.
    pub(crate) fn column_query(&self, axis: usize, grow: DVec3) -> crate::bvh::RegionQuery {
        let mut lo = self.local_position - grow - self.slack;
        let mut hi = self.local_position + grow + self.slack;
        lo[axis] = f64::NEG_INFINITY;
        hi[axis] = f64::INFINITY;
        crate::bvh::RegionQuery {
            lo: f32_down(lo),
            hi: f32_up(hi),
            scale_sq: 0.0,
            ..self.region_query()
        }
    }

    /// Lower bound without the region: for unbounded nearest-surface searches.
    #[inline]
    pub(crate) fn distance_bound(&self, lo: DVec3, hi: DVec3) -> f64 {
        geom::distance_squared_point_aabb(self.local_position, lo - self.slack, hi + self.slack)
            * self.scale_sq
    }

    pub(crate) fn world_normal(&self, triangle_slot: usize) -> DVec3 {
        face_world_normal(self.instance, triangle_slot)
    }
}

/// Unit world normal of the triangle in leaf slot `triangle_slot` of an object's face tree.
pub(crate) fn face_world_normal(instance: &ObjectInstance, triangle_slot: usize) -> DVec3 {
    let mesh = &instance.mesh;
    let c = mesh.trees.face_corners.get(triangle_slot);
    let p = |i: u32| mesh.positions[i as usize].as_dvec3();
    let n_local = (p(c[1]) - p(c[0])).cross(p(c[2]) - p(c[0]));
    // Normals transform by the inverse transpose, which keeps "outward" under mirrors.
    (instance.from_world.matrix3.transpose() * n_local).normalize_or_zero()
}

/// A candidate during traversal: enough to rank it and to build the hit afterwards.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Candidate {
    pub hit: Hit,
    /// Object slot and primitive slot in its tree, to compute the normal at the end.
    pub slot: u32,
    pub primitive: u32,
}

/// A hit on `instance` for ranking, at world `point`; the normal is filled in at the end.
fn hit_at(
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
        object: instance.id,
        user_data: instance.user_data,
        mesh: instance.mesh_id,
        element,
        triangle,
        point,
        normal: DVec3::ZERO,
        distance,
        edge_parameter,
    }
}

/// The length of `q` (the query-frame closest point of a primitive) if its square is within
/// `key` (a squared pruning distance, see [`prune_key`]). The squares are compared first: the
/// square root waits for the closest point, and most primitives a walk reaches are refused.
#[inline(always)]
fn distance_within(q: DVec3, key: f64) -> Option<f64> {
    let distance_sq = q.length_squared();
    if distance_sq > key {
        return None;
    }
    Some(distance_sq.sqrt())
}

/// Squared distance used to prune the traversal given the best distance so far. The margin
/// keeps exact ties (which the ranking may still decide by id) inside the search.
#[inline]
pub(crate) fn prune_key(distance: f64) -> f64 {
    if distance.is_finite() {
        distance * distance * (1.0 + 1e-9) + f64::MIN_POSITIVE
    } else {
        f64::INFINITY
    }
}

/// Collects the candidate objects (mask-filtered, exact world box meets the region box),
/// nearest box first.
pub(crate) fn candidate_objects(
    snapshot: &Snapshot,
    request: &PickRequest,
    frame: &QueryFrame,
    scratch: &mut QueryScratch,
) {
    scratch.objects.clear();
    let tree = &snapshot.tree;
    let mut best = f64::INFINITY;
    let objects = &mut scratch.objects;
    traverse(
        &tree.tree,
        &mut best,
        &mut scratch.counters,
        |lo, hi| {
            if boxes_overlap(lo, hi, frame.world_min, frame.world_max) {
                0.0
            } else {
                f64::INFINITY
            }
        },
        |first, count, _| {
            for i in first..first + count {
                let slot = tree.slots[i];
                let Some(instance) = snapshot.slot(slot) else {
                    continue;
                };
                if instance.mask & request.object_mask == 0 {
                    continue;
                }
                if !boxes_overlap(
                    instance.world_min,
                    instance.world_max,
                    frame.world_min,
                    frame.world_max,
                ) {
                    continue;
                }
                let d = geom::distance_squared_point_aabb(
                    frame.position,
                    instance.world_min,
                    instance.world_max,
                );
                objects.push((d, slot));
            }
        },
    );
    if objects.len() > 1 {
        objects.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    }
}

/// Object frames of one pick, kept across the per-kind searches of topology priority (each
/// costs a few hundred instructions to build). Keyed by object slot; no allocation.
pub(crate) struct FrameCache<'s> {
    entries: [Option<(u32, ObjectFrame<'s>)>; 8],
    len: usize,
}

impl<'s> FrameCache<'s> {
    pub(crate) fn new() -> Self {
        Self {
            entries: [None; 8],
            len: 0,
        }
    }

    /// The frame of `slot`'s object, built on first use. With more objects than entries the
    /// last entry is rebuilt for each further object (a frame only depends on its inputs).
    #[inline]
    pub(crate) fn get(
        &mut self,
        snapshot: &'s Snapshot,
        slot: u32,
        frame: &QueryFrame,
    ) -> &ObjectFrame<'s> {
        let found = self.entries[..self.len]
            .iter()
            .position(|e| e.as_ref().is_some_and(|e| e.0 == slot));
        let at = match found {
            Some(at) => at,
            None => {
                let instance = snapshot.slot(slot).expect("candidate slots are live");
                let at = self.len.min(self.entries.len() - 1);
                self.entries[at] = Some((slot, ObjectFrame::new(instance, frame)));
                self.len = at + 1;
                at
            }
        };
        &self.entries[at].as_ref().expect("filled above").1
    }
}

/// The best candidate of `kinds` among the candidate objects (in `scratch.objects`), starting
/// from a known candidate (a warm start: its distance prunes the search from the first node
/// on). `start` must be a genuine candidate at this position: the result is the best of it and
/// everything the search finds. A kind's walks start from its cut in `cuts` where that holds
/// (a cursor's: see [`TreeCut`]); fresh picks pass none.
#[allow(clippy::too_many_arguments)]
pub(crate) fn best_of_kinds_from<'s>(
    snapshot: &'s Snapshot,
    request: &PickRequest,
    frame: &QueryFrame,
    kinds: &[EntityKind],
    scratch: &mut QueryScratch,
    frames: &mut FrameCache<'s>,
    start: Option<Candidate>,
    cuts: &[TreeCut],
) -> Option<Candidate> {
    let mut best: Option<Candidate> = start;
    for &(box_distance_sq, slot) in &scratch.objects {
        let current = best.map_or(f64::INFINITY, |b| prune_key(b.hit.distance));
        if box_distance_sq > current {
            break; // objects are sorted by box distance
        }
        let object = frames.get(snapshot, slot, frame);
        for &kind in kinds {
            let cut = cuts.iter().find(|c| c.serves(kind));
            search_kind(
                object,
                slot,
                kind,
                request.priority,
                frame,
                cut,
                &mut best,
                &mut scratch.counters,
            );
        }
    }
    best
}

/// Offers `hit` to `best` under the ranking.
#[inline]
pub(crate) fn offer(best: &mut Option<Candidate>, priority: Priority, candidate: Candidate) {
    let better = match best {
        None => true,
        Some(b) => compare_hits(priority, &candidate.hit, &b.hit) == Ordering::Less,
    };
    if better {
        *best = Some(candidate);
    }
}

/// Nearest entity of one kind in one object that meets the region, merged into `best`; the
/// walk starts from `cut` where it holds (see [`TreeCut::start_for`]).
#[allow(clippy::too_many_arguments)]
fn search_kind(
    object: &ObjectFrame<'_>,
    slot: u32,
    kind: EntityKind,
    priority: Priority,
    frame: &QueryFrame,
    cut: Option<&TreeCut>,
    best: &mut Option<Candidate>,
    counters: &mut TraversalCounters,
) {
    // One walk per kind, each with its evaluation inlined in the leaf loop: no call and no
    // kind dispatch per primitive.
    let search = KindSearch {
        object,
        slot,
        kind,
        priority,
        frame,
        cut,
    };
    match kind {
        EntityKind::Vertex => search.run(best, counters, |i, key| {
            object.vertex_hit(frame, i, key, true)
        }),
        EntityKind::Edge => search.run(best, counters, |i, key| {
            object.edge_hit(frame, i, key, true)
        }),
        EntityKind::Face => search.run(best, counters, |i, key| {
            object.face_hit(frame, i, key, true)
        }),
        EntityKind::Interior => {}
    }
}

/// One kind's search in one object, as [`search_kind`] sets it up.
struct KindSearch<'a, 'o> {
    object: &'a ObjectFrame<'o>,
    slot: u32,
    kind: EntityKind,
    priority: Priority,
    frame: &'a QueryFrame,
    cut: Option<&'a TreeCut>,
}

impl KindSearch<'_, '_> {
    /// The search with the kind's evaluation `evaluate(primitive slot, key)`.
    #[inline(always)]
    fn run(
        &self,
        best: &mut Option<Candidate>,
        counters: &mut TraversalCounters,
        evaluate: impl Fn(usize, f64) -> Option<Hit>,
    ) {
        let (object, slot, frame) = (self.object, self.slot, self.frame);
        let Some(tree) = object.instance.mesh.trees.tree(self.kind) else {
            return;
        };
        let mut best_key = best.map_or(f64::INFINITY, |b| prune_key(b.hit.distance));
        // Nearest priority mixes kinds in one ranking: a later kind must still beat the best so
        // far; topology priority searches one kind at a time, so the same rule applies.
        let query = object.region_query();
        // What can still matter lies within the region's circumradius and within the best
        // candidate's distance (the key is at least its square).
        let start = self.cut.and_then(|cut| {
            let limit = frame.shape.circumradius(frame.h).min(best_key.sqrt());
            cut.start_for(object, slot, self.kind, frame, limit)
        });
        let leaf = |first, count, key: &mut f64| {
            for i in first..first + count {
                if let Some(hit) = evaluate(i, *key) {
                    offer(
                        best,
                        self.priority,
                        Candidate {
                            hit,
                            slot,
                            primitive: i as u32,
                        },
                    );
                    *key = prune_key(best.expect("just offered").hit.distance);
                }
            }
        };
        tree.walk_region_from(&query, start, &mut best_key, counters, leaf);
    }
}

impl ObjectFrame<'_> {
    /// The box of primitive slot `i` of the `kind` tree in the query frame.
    pub(crate) fn primitive_box(&self, kind: EntityKind, i: usize) -> (DVec3, DVec3) {
        let trees = &self.instance.mesh.trees;
        match kind {
            EntityKind::Vertex => {
                let q = self.vertex(trees.vertex_points[i]);
                (q, q)
            }
            EntityKind::Edge => {
                let (a, b) = self
                    .instance
                    .mesh
                    .topology
                    .segment_ends(trees.edge_segments[i]);
                let (a, b) = (self.vertex(a), self.vertex(b));
                (a.min(b), a.max(b))
            }
            _ => {
                let c = trees.face_corners.get(i);
                let (a, b, cc) = (self.vertex(c[0]), self.vertex(c[1]), self.vertex(c[2]));
                (a.min(b).min(cc), a.max(b).max(cc))
            }
        }
    }

    /// Exact evaluation of primitive slot `i` of the `kind` tree: the hit (nearest point,
    /// distance, element) when its squared distance is at most `key` and, if `in_region` is
    /// set, it meets the region. With the per-kind functions below, the one place where
    /// primitives are evaluated, so fresh picks, pick-all and the coherence cache agree to the
    /// last bit.
    #[inline]
    pub(crate) fn primitive(
        &self,
        frame: &QueryFrame,
        kind: EntityKind,
        i: usize,
        key: f64,
        in_region: bool,
    ) -> Option<Hit> {
        match kind {
            EntityKind::Vertex => self.vertex_hit(frame, i, key, in_region),
            EntityKind::Edge => self.edge_hit(frame, i, key, in_region),
            EntityKind::Face => self.face_hit(frame, i, key, in_region),
            EntityKind::Interior => None,
        }
    }

    /// [`ObjectFrame::primitive`] for slot `i` of the vertex tree.
    #[inline(always)]
    pub(crate) fn vertex_hit(
        &self,
        frame: &QueryFrame,
        i: usize,
        key: f64,
        in_region: bool,
    ) -> Option<Hit> {
        let v = self.instance.mesh.trees.vertex_points[i];
        let q = self.vertex(v);
        let distance = distance_within(q, key)?;
        if in_region && !frame.contains_point(q, distance) {
            return None;
        }
        Some(hit_at(
            self.instance,
            EntityKind::Vertex,
            v,
            NO_INDEX,
            distance,
            -1.0,
            frame.to_world(q),
        ))
    }

    /// [`ObjectFrame::primitive`] for slot `i` of the edge tree.
    #[inline(always)]
    pub(crate) fn edge_hit(
        &self,
        frame: &QueryFrame,
        i: usize,
        key: f64,
        in_region: bool,
    ) -> Option<Hit> {
        let mesh = &self.instance.mesh;
        let k = mesh.trees.edge_segments[i];
        let (a, b) = mesh.topology.segment_ends(k);
        let (a, b) = (self.vertex(a), self.vertex(b));
        let (q, t) = geom::closest_point_on_segment(DVec3::ZERO, a, b);
        let distance = distance_within(q, key)?;
        if in_region && !frame.meets_segment(a, b, distance) {
            return None;
        }
        let (edge, segment) = mesh.topology.polyline_of(k);
        Some(hit_at(
            self.instance,
            EntityKind::Edge,
            edge,
            NO_INDEX,
            distance,
            segment as f64 + t,
            frame.to_world(q),
        ))
    }

    /// [`ObjectFrame::primitive`] for slot `i` of the face tree.
    #[inline(always)]
    pub(crate) fn face_hit(
        &self,
        frame: &QueryFrame,
        i: usize,
        key: f64,
        in_region: bool,
    ) -> Option<Hit> {
        let mesh = &self.instance.mesh;
        let c = mesh.trees.face_corners.get(i);
        let (a, b, cc) = (self.vertex(c[0]), self.vertex(c[1]), self.vertex(c[2]));
        let (q, _) = geom::closest_point_on_triangle(DVec3::ZERO, a, b, cc);
        let distance = distance_within(q, key)?;
        if in_region && !frame.meets_triangle(a, b, cc, distance) {
            return None;
        }
        let triangle = mesh.trees.face_triangles[i];
        let face = mesh.trees.face_elements[i];
        Some(hit_at(
            self.instance,
            EntityKind::Face,
            face,
            triangle,
            distance,
            -1.0,
            frame.to_world(q),
        ))
    }
}

/// Kinds searched in order under each priority, restricted to the filter.
pub(crate) fn kind_passes(request: &PickRequest) -> ([EntityKind; 3], usize, bool) {
    let mut kinds = [EntityKind::Vertex; 3];
    let mut n = 0;
    for kind in [EntityKind::Vertex, EntityKind::Edge, EntityKind::Face] {
        if request.filter.contains(kind) {
            kinds[n] = kind;
            n += 1;
        }
    }
    (kinds, n, request.priority == Priority::Topology)
}

pub(crate) fn finish(snapshot: &Snapshot, candidate: Candidate) -> Hit {
    let mut hit = candidate.hit;
    if hit.kind == EntityKind::Face {
        let instance = snapshot
            .slot(candidate.slot)
            .expect("candidate slots are live");
        hit.normal = face_world_normal(instance, candidate.primitive as usize);
    }
    hit
}

/// The face `(object slot, triangle slot)` evaluated at the frame, if it is given, live and
/// meets the region: a warm start for face searches (the triangle a ray met).
pub(crate) fn face_candidate<'s>(
    snapshot: &'s Snapshot,
    frame: &QueryFrame,
    known_face: Option<(u32, u32)>,
    frames: &mut FrameCache<'s>,
) -> Option<Candidate> {
    let (slot, primitive) = known_face?;
    snapshot.slot(slot)?;
    let object = frames.get(snapshot, slot, frame);
    let hit = object.primitive(
        frame,
        EntityKind::Face,
        primitive as usize,
        f64::INFINITY,
        true,
    )?;
    Some(Candidate {
        hit,
        slot,
        primitive,
    })
}

/// Picks around `position` (world space): the winning entity under the request's priority,
/// or `None` when nothing of the allowed kinds meets the region (and the cursor is not inside
/// a closed object, when [`EntityFilter::INTERIOR`] is allowed).
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] for a non-finite position or invalid request.
pub fn pick(
    snapshot: &Snapshot,
    request: &PickRequest,
    position: DVec3,
    scratch: &mut QueryScratch,
) -> Result<Option<Hit>> {
    pick_near_face(snapshot, request, position, scratch, None)
}

/// [`pick`] with a face known to lie at (or next to) the position, `(object slot, triangle
/// slot)`: the ray pick's hit triangle. It starts the face search (a warm start), so that
/// search only visits what could tie with it.
pub(crate) fn pick_near_face<'s>(
    snapshot: &'s Snapshot,
    request: &PickRequest,
    position: DVec3,
    scratch: &mut QueryScratch,
    known_face: Option<(u32, u32)>,
) -> Result<Option<Hit>> {
    check_position(position, "pick")?;
    request.validate()?;
    let frame = QueryFrame::new(request, position);
    candidate_objects(snapshot, request, &frame, scratch);
    if scratch.objects.is_empty() {
        return Ok(None);
    }
    let (kinds, n, one_kind_at_a_time) = kind_passes(request);
    let mut frames = FrameCache::new();
    let face_start =
        |frames: &mut FrameCache<'s>| face_candidate(snapshot, &frame, known_face, frames);
    let found = if one_kind_at_a_time {
        kinds[..n].iter().find_map(|&kind| {
            let start = if kind == EntityKind::Face {
                face_start(&mut frames)
            } else {
                None
            };
            best_of_kinds_from(
                snapshot,
                request,
                &frame,
                &[kind],
                scratch,
                &mut frames,
                start,
                &[],
            )
        })
    } else {
        let start = if request.filter.contains(EntityKind::Face) {
            face_start(&mut frames)
        } else {
            None
        };
        best_of_kinds_from(
            snapshot,
            request,
            &frame,
            &kinds[..n],
            scratch,
            &mut frames,
            start,
            &[],
        )
    };
    if let Some(candidate) = found {
        return Ok(Some(finish(snapshot, candidate)));
    }
    if request.filter.contains(EntityKind::Interior) {
        let mut inside = Vec::new();
        interior_hits(snapshot, &frame, scratch, &mut inside);
        return Ok(inside
            .into_iter()
            .min_by(|a, b| compare_hits(request.priority, a, b)));
    }
    Ok(None)
}

/// Every entity of the allowed kinds that meets the region, one hit per entity (the nearest
/// point of each face and edge), sorted by [`compare_hits`]; when there is none, the closed
/// objects the cursor is inside (if [`EntityFilter::INTERIOR`] is allowed). Replaces the
/// contents of `out`.
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] for a non-finite position or invalid request.
pub fn pick_all(
    snapshot: &Snapshot,
    request: &PickRequest,
    position: DVec3,
    scratch: &mut QueryScratch,
    out: &mut Vec<Hit>,
) -> Result<()> {
    check_position(position, "pick_all")?;
    request.validate()?;
    out.clear();
    let frame = QueryFrame::new(request, position);
    candidate_objects(snapshot, request, &frame, scratch);
    for &(_, slot) in &scratch.objects {
        let instance = snapshot.slot(slot).expect("candidate slots are live");
        let object = ObjectFrame::new(instance, &frame);
        let start = out.len();
        collect_object(&object, request.filter, &frame, &mut scratch.counters, out);
        // One hit per entity: keep the best-ranked hit of each (kind, element).
        out[start..].sort_unstable_by(|a, b| {
            (a.kind, a.element)
                .cmp(&(b.kind, b.element))
                .then(compare_hits(request.priority, a, b))
        });
        let mut write = start;
        for read in start..out.len() {
            if write == start
                || (out[write - 1].kind, out[write - 1].element)
                    != (out[read].kind, out[read].element)
            {
                out[write] = out[read];
                write += 1;
            }
        }
        out.truncate(write);
    }
    if out.is_empty() && request.filter.contains(EntityKind::Interior) {
        interior_hits(snapshot, &frame, scratch, out);
    }
    out.sort_unstable_by(|a, b| compare_hits(request.priority, a, b));
    Ok(())
}

pub(crate) fn collect_object(
    object: &ObjectFrame<'_>,
    filter: EntityFilter,
    frame: &QueryFrame,
    counters: &mut TraversalCounters,
    out: &mut Vec<Hit>,
) {
    let cap = match frame.shape {
        RegionShape::Sphere => frame.h * frame.h,
        RegionShape::Cube => 3.0 * frame.h * frame.h,
    } * (1.0 + 1e-9)
        + f64::MIN_POSITIVE;
    let bound = |lo: DVec3, hi: DVec3| {
        let b = object.region_bound(lo, hi);
        if b > cap { f64::INFINITY } else { b }
    };
    for kind in [EntityKind::Vertex, EntityKind::Edge, EntityKind::Face] {
        if !filter.contains(kind) {
            continue;
        }
        let Some(tree) = object.instance.mesh.trees.tree(kind) else {
            continue;
        };
        let mut unbounded = f64::INFINITY;
        traverse(tree, &mut unbounded, counters, bound, |first, count, _| {
            for i in first..first + count {
                if let Some(mut hit) = object.primitive(frame, kind, i, f64::INFINITY, true) {
                    if kind == EntityKind::Face {
                        hit.normal = object.world_normal(i);
                    }
                    out.push(hit);
                }
            }
        });
    }
}

/// Fixed directions for the parity test, chosen irrational so that rays through shared edges
/// and vertices are (measure-zero) unlikely; three votes make a single unlucky ray harmless.
const INSIDE_DIRECTIONS: [DVec3; 3] = [
    DVec3::new(
        0.5773502691896258,
        0.5773502691896258 * 1.0000000003,
        0.5773502691896258 * 0.9999999991,
    ),
    DVec3::new(
        -0.3162277660168379,
        0.8944271909999159,
        0.3162277660168379 * 1.0000000007,
    ),
    DVec3::new(
        0.2672612419124244,
        -0.5345224838248488 * 1.0000000011,
        -0.8017837257372732,
    ),
];

/// The parity-test directions (shared with the oracle).
pub(crate) fn inside_directions() -> [DVec3; 3] {
    INSIDE_DIRECTIONS
}

/// Whether the local point is inside the closed mesh: majority of three ray parities. The
/// third ray is cast only when the first two disagree (it cannot change a majority they
/// already hold). Every crossing counts, so the walk is never pruned: its conservative `f32`
/// box tests only decide which triangles get the exact test, never a parity.
pub(crate) fn is_inside(object: &ObjectFrame<'_>, counters: &mut TraversalCounters) -> bool {
    let mesh = &object.instance.mesh;
    if !mesh.closed {
        return false;
    }
    let lo = mesh.bounds.min.as_dvec3();
    let hi = mesh.bounds.max.as_dvec3();
    if !boxes_overlap(object.local_position, object.local_position, lo, hi) {
        return false;
    }
    let trees = &mesh.trees;
    let origin = object.local_position;
    let extent = f64::from(mesh.local_extent());
    let mut votes = 0;
    for (cast, dir) in INSIDE_DIRECTIONS.into_iter().enumerate() {
        if cast == 2 && votes != 1 {
            break; // the first two agree
        }
        let Some(sheared) = geom::ShearedRay::new(origin, dir) else {
            continue;
        };
        let query = RayQuery::new(origin, dir, f64::INFINITY, extent);
        let mut crossings = 0u32;
        let mut unbounded = f64::INFINITY;
        trees
            .faces
            .walk_ray(&query, &mut unbounded, counters, |first, count, _| {
                for i in first..first + count {
                    let c = trees.face_corners.get(i);
                    let p = |k: u32| mesh.positions[k as usize].as_dvec3();
                    if let Some(t) = sheared.hit(p(c[0]), p(c[1]), p(c[2]), 0.0, f64::INFINITY) {
                        if t > 0.0 {
                            crossings += 1;
                        }
                    }
                }
            });
        votes += crossings % 2;
    }
    votes >= 2
}

/// Interior hits for every candidate object that contains the cursor: the nearest surface
/// point (unbounded search) as point, its face as element, the depth as distance.
pub(crate) fn interior_hits(
    snapshot: &Snapshot,
    frame: &QueryFrame,
    scratch: &mut QueryScratch,
    out: &mut Vec<Hit>,
) {
    for slot in inside_objects(snapshot, frame, scratch) {
        out.extend(interior_hit(snapshot, frame, slot, &mut scratch.counters));
    }
}

/// Slots of the candidate objects (in `scratch.objects`) whose closed mesh contains the cursor.
pub(crate) fn inside_objects(
    snapshot: &Snapshot,
    frame: &QueryFrame,
    scratch: &mut QueryScratch,
) -> Vec<u32> {
    let mut inside = Vec::new();
    for &(box_distance_sq, slot) in &scratch.objects {
        if box_distance_sq > 0.0 {
            continue; // the cursor is outside this object's box
        }
        let instance = snapshot.slot(slot).expect("candidate slots are live");
        let object = ObjectFrame::new(instance, frame);
        if is_inside(&object, &mut scratch.counters) {
            inside.push(slot);
        }
    }
    inside
}

/// The interior hit of an object known to contain the cursor: the nearest surface point
/// (unbounded search) as point, its face as element, the depth as distance.
pub(crate) fn interior_hit(
    snapshot: &Snapshot,
    frame: &QueryFrame,
    slot: u32,
    counters: &mut TraversalCounters,
) -> Option<Hit> {
    let instance = snapshot.slot(slot)?;
    let object = ObjectFrame::new(instance, frame);
    let trees = &instance.mesh.trees;
    let mut best: Option<(f64, usize, DVec3)> = None;
    let mut key = f64::INFINITY;
    traverse(
        &trees.faces,
        &mut key,
        counters,
        |lo, hi| object.distance_bound(lo, hi),
        |first, count, key| {
            for i in first..first + count {
                let c = trees.face_corners.get(i);
                let (a, b, cc) = (
                    object.vertex(c[0]),
                    object.vertex(c[1]),
                    object.vertex(c[2]),
                );
                let (q, _) = geom::closest_point_on_triangle(DVec3::ZERO, a, b, cc);
                let distance = q.length();
                let triangle = trees.face_triangles[i];
                let better = match best {
                    None => true,
                    Some((d, slot_i, _)) => {
                        distance < d || (distance == d && triangle < trees.face_triangles[slot_i])
                    }
                };
                if better {
                    best = Some((distance, i, q));
                    *key = prune_key(distance);
                }
            }
        },
    );
    let (distance, i, q) = best?;
    let triangle = trees.face_triangles[i];
    let face = trees.face_elements[i];
    let mut hit = hit_at(
        instance,
        EntityKind::Interior,
        face,
        triangle,
        distance,
        -1.0,
        frame.to_world(q),
    );
    hit.normal = object.world_normal(i);
    Some(hit)
}

/// Distance from `position` to the nearest entity of `kind` among the objects visible to the
/// request, searched up to `cap` (returns `cap` when nothing is closer).
pub(crate) fn clearance(
    snapshot: &Snapshot,
    request: &PickRequest,
    position: DVec3,
    kind: EntityKind,
    cap: f64,
    scratch: &mut QueryScratch,
) -> f64 {
    let query = NearestQuery {
        position,
        kind,
        cap,
        k: 0,
    };
    let mut nearest = Vec::with_capacity(1);
    nearest_primitives(snapshot, request, &query, scratch, &mut nearest)
}

/// A primitive near a point: its world distance from the point, its world box relative to
/// the point, and where it lives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NearPrimitive {
    pub distance: f64,
    pub lo: DVec3,
    pub hi: DVec3,
    /// Object slot.
    pub slot: u32,
    /// Primitive slot in the object's tree of the kind.
    pub primitive: u32,
}

/// What [`nearest_primitives`] looks for: the `k` primitives of `kind` nearest to `position`,
/// within `cap`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NearestQuery {
    pub position: DVec3,
    pub kind: EntityKind,
    pub cap: f64,
    pub k: usize,
}

/// The `k` primitives of the query's kind nearest to its position (among the objects visible
/// to the request, within the cap), nearest first, written to `out`. Returns the distance
/// beyond which every other primitive of the kind lies: that of the `(k + 1)`-th nearest, or
/// the cap when fewer are within it. With `k = 0` this is the distance to the nearest one.
pub(crate) fn nearest_primitives(
    snapshot: &Snapshot,
    request: &PickRequest,
    query: &NearestQuery,
    scratch: &mut QueryScratch,
    out: &mut Vec<NearPrimitive>,
) -> f64 {
    let NearestQuery {
        position,
        kind,
        cap,
        k,
    } = *query;
    out.clear();
    let ball = PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: cap,
        ..*request
    };
    let frame = QueryFrame::new(&ball, position);
    candidate_objects(snapshot, &ball, &frame, scratch);
    // The k + 1 nearest so far, sorted; the last one bounds the search once the list is full.
    let horizon = |out: &Vec<NearPrimitive>| {
        if out.len() > k { out[k].distance } else { cap }
    };
    for &(box_distance_sq, slot) in &scratch.objects {
        if box_distance_sq > prune_key(horizon(out)) {
            break;
        }
        let instance = snapshot.slot(slot).expect("candidate slots are live");
        let object = ObjectFrame::new(instance, &frame);
        let Some(tree) = instance.mesh.trees.tree(kind) else {
            continue;
        };
        let mut key = prune_key(horizon(out));
        let query = object.region_query();
        tree.walk_region(
            &query,
            &mut key,
            &mut scratch.counters,
            |first, count, key| {
                for i in first..first + count {
                    let Some(hit) = object.primitive(&frame, kind, i, *key, false) else {
                        continue;
                    };
                    if hit.distance >= horizon(out) {
                        continue;
                    }
                    let (lo, hi) = object.primitive_box(kind, i);
                    let entry = NearPrimitive {
                        distance: hit.distance,
                        lo,
                        hi,
                        slot,
                        primitive: i as u32,
                    };
                    let at = out.partition_point(|e| e.distance <= entry.distance);
                    out.insert(at, entry);
                    out.truncate(k + 1);
                    *key = prune_key(horizon(out));
                }
            },
        );
    }
    let beyond = horizon(out);
    out.truncate(k);
    beyond
}
