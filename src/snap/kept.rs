//! The kept gather list: the primitives within a *skin* beyond the gather radius of a centre,
//! kept in the [`SnapContext`] as a neighbour list is in molecular dynamics.
//!
//! While a later snap's gather ball (its position plus the gather radius) stays inside the
//! kept reach of the centre, everything the ball can hold is in the list, so the snap runs
//! only the exact per-primitive tests on the kept primitives instead of walking the trees.
//! The list holds mesh-frame indices (vertex and segment ends, face-tree slots, feature-tree
//! leaves), and each snap derives the query-frame values with the same arithmetic as a fresh
//! gather; after the canonical sort the gathered lists are identical to a fresh gather's. The
//! same holds for the segments near the working plane's normal line through the cursor
//! (apparent intersections), whose reach is measured in the plane.
//!
//! The skin follows the cursor's recent step length, so a list lasts a few snaps (a new list
//! is centred ahead of a cursor moving straight, which it then crosses); a cursor
//! moving too fast for a list to pay gathers fresh. A list is dropped when the snapshot, the
//! object mask, the circle data or the modes' needs change (the neutral zone's key).

use std::sync::Arc;

use glam::DVec3;

use super::candidates::Setup;
use super::context::SnapContext;
use super::features::MeshFeatures;
use super::gather::{
    Gathered, Reached, ball_objects, exact, gather_corners, gather_line_segment, gather_segment,
    gather_vertex, objects_meeting, prune, region_request, segment_near_line, segment_within,
    walk_mesh,
};
use super::zone::{Kinds, ZoneKey};
use crate::bvh::{TraversalCounters, line_meets_box};
use crate::query::{ObjectFrame, PickRequest, QueryFrame};
use crate::scene::{ObjectInstance, Snapshot};

/// The skin is this many recent cursor steps (a list centred ahead lasts about twice as many
/// snaps; a wider skin costs more exact tests per snap than the walks it saves) ...
const SKIN_STEPS: f64 = 3.0;
/// ... but at least this many gather radii (a resting cursor keeps its list) ...
const MIN_SKIN_RADII: f64 = 0.25;
/// ... and a cursor whose skin would exceed this many gather radii gathers fresh.
const MAX_SKIN_RADII: f64 = 2.0;

/// The kept lists of a context.
#[derive(Debug, Default)]
pub(crate) struct KeptGather {
    ball: Option<KeptBall>,
    line: Option<KeptLine>,
    /// The cursor at the previous snap, and a moving average of its displacements.
    last_position: Option<DVec3>,
    drift: DVec3,
    /// Buffers of dropped lists, reused by the next ones.
    spare: Spare,
}

#[derive(Debug, Default)]
struct Spare {
    objects: Vec<KeptObject>,
    segments: Vec<Vec<u32>>,
    slots: Vec<u32>,
    walk: Vec<u32>,
}

impl Spare {
    fn object(&mut self, slot: u32, features: Option<Arc<MeshFeatures>>) -> KeptObject {
        match self.objects.pop() {
            Some(mut o) => {
                o.slot = slot;
                o.features = features;
                o.vertices.clear();
                o.segments.clear();
                o.triangles.clear();
                o.feature_leaves = None;
                o
            }
            None => KeptObject {
                slot,
                features,
                vertices: Vec::new(),
                segments: Vec::new(),
                triangles: Vec::new(),
                feature_leaves: None,
            },
        }
    }

    fn keep_ball(&mut self, ball: Option<KeptBall>) -> Vec<KeptObject> {
        match ball {
            Some(mut b) => {
                self.objects.append(&mut b.objects);
                b.objects
            }
            None => Vec::new(),
        }
    }

    fn keep_line(&mut self, line: Option<KeptLine>) -> Vec<(u32, Vec<u32>)> {
        match line {
            Some(mut l) => {
                self.segments.extend(l.objects.drain(..).map(|(_, mut v)| {
                    v.clear();
                    v
                }));
                l.objects
            }
            None => Vec::new(),
        }
    }
}

/// What lies within `reach` of `centre` (the search around the cursor).
#[derive(Debug)]
struct KeptBall {
    centre: DVec3,
    reach: f64,
    key: ZoneKey,
    kinds: Kinds,
    /// By slot.
    objects: Vec<KeptObject>,
}

/// One object's primitives within the kept reach.
#[derive(Debug)]
pub(super) struct KeptObject {
    slot: u32,
    /// The features the feature leaves index (when features or segments are needed).
    features: Option<Arc<MeshFeatures>>,
    vertices: Vec<u32>,
    segments: Vec<u32>,
    triangles: Vec<KeptTriangle>,
    /// Feature-tree leaves whose box comes within the reach; `None` when the tree's boxes are
    /// not nested (then a leaf's own test does not decide whether a walk reaches it).
    feature_leaves: Option<Vec<FeatureLeaf>>,
}

/// A triangle with its corners in mesh storage coordinates, so a snap maps them without
/// looking them up in the mesh (the same values the mesh lookup gives).
#[derive(Clone, Copy, Debug)]
struct KeptTriangle {
    triangle: u32,
    face: u32,
    corners: [DVec3; 3],
}

#[derive(Clone, Copy, Debug)]
struct FeatureLeaf {
    lo: DVec3,
    hi: DVec3,
    first: u32,
    count: u32,
}

/// The segments whose projection onto the working plane comes within `reach` of the centre's
/// projection.
#[derive(Debug)]
struct KeptLine {
    centre: DVec3,
    normal: DVec3,
    reach: f64,
    key: ZoneKey,
    /// By slot.
    objects: Vec<(u32, Vec<u32>)>,
}

/// The skin for a gather radius `r` after recent steps of `step`, if a list pays.
fn skin(step: f64, r: f64) -> Option<f64> {
    let s = (SKIN_STEPS * step).max(MIN_SKIN_RADII * r);
    (s <= MAX_SKIN_RADII * r).then_some(s)
}

/// How far beyond the reach an object's primitives are kept: covers the rounding of the exact
/// tests at the centre and at later positions (both relative to the world coordinates
/// involved), with a wide margin.
fn margin(instance: &ObjectInstance, centre: DVec3, reach: f64) -> f64 {
    let world = instance
        .world_min
        .abs()
        .max(instance.world_max.abs())
        .max_element();
    1e-9 * (reach + centre.abs().max_element() + world)
}

/// `d` projected onto the plane with unit normal `n`.
fn flat(d: DVec3, n: DVec3) -> DVec3 {
    d - n * d.dot(n)
}

impl KeptGather {
    pub(crate) fn forget(&mut self) {
        *self = Self::default();
    }

    /// Makes the lists valid for this snap where they are needed: keeps a list whose reach
    /// covers the gather, else gathers a new one (when a list pays at the cursor's recent
    /// step) or drops it.
    pub(super) fn prepare(
        &mut self,
        snapshot: &Snapshot,
        setup: &Setup,
        ctx: &mut SnapContext,
        counters: &mut TraversalCounters,
        search_ball: bool,
    ) {
        let key = ZoneKey::of(snapshot, setup, ctx);
        let step = ctx.zone.step();
        let p = setup.position;
        if let Some(last) = self.last_position {
            self.drift = 0.75 * self.drift + 0.25 * (p - last);
        }
        self.last_position = Some(p);
        // A new list is centred ahead of the cursor, as far as its recent motion is straight
        // (the mean displacement over the mean step length): a cursor moving on then crosses
        // the whole list, which lasts about twice as long as one centred on the cursor.
        let straight = if step > 0.0 {
            (self.drift.length() / step).min(1.0)
        } else {
            0.0
        };
        let ahead = |skin: f64| p + self.drift.normalize_or_zero() * (skin * straight * 0.99);
        if setup.need_region && search_ball {
            let kinds = Kinds::of(setup);
            let r = setup.gather_radius;
            let valid = |b: &KeptBall| {
                b.key == key && b.kinds == kinds && b.centre.distance(p) + r <= b.reach
            };
            if !self.ball.as_ref().is_some_and(valid) {
                let objects = self.spare.keep_ball(self.ball.take());
                self.ball = skin(step, r)
                    .map(|s| {
                        let spare = &mut self.spare;
                        let centre = ahead(s);
                        build_ball(
                            snapshot,
                            setup,
                            ctx,
                            counters,
                            key,
                            kinds,
                            centre,
                            r + s,
                            objects,
                            spare,
                        )
                    })
                    // (Rounding could leave the cursor just outside: then it gathers fresh.)
                    .filter(valid);
            }
        }
        if let Some(n) = setup.line_normal() {
            let r = setup.radius;
            let valid = |l: &KeptLine| {
                l.key == key && l.normal == n && flat(p - l.centre, n).length() + r <= l.reach
            };
            if !self.line.as_ref().is_some_and(valid) {
                let objects = self.spare.keep_line(self.line.take());
                self.line = skin(step, r)
                    .map(|s| {
                        let spare = &mut self.spare;
                        let centre = ahead(s);
                        build_line(
                            snapshot,
                            setup,
                            counters,
                            key,
                            n,
                            centre,
                            r + s,
                            objects,
                            spare,
                        )
                    })
                    .filter(valid);
            }
        }
    }

    /// The kept ball primitives of an object whose features are `features` (the list was
    /// made valid for the ball by [`KeptGather::prepare`]).
    pub(super) fn ball_object(
        &self,
        slot: u32,
        features: Option<&Arc<MeshFeatures>>,
    ) -> Option<&KeptObject> {
        let ball = self.ball.as_ref()?;
        let i = ball.objects.binary_search_by_key(&slot, |o| o.slot).ok()?;
        let o = &ball.objects[i];
        let same = match (&o.features, features) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        same.then_some(o)
    }

    /// Whether a kept ball list holds any primitive.
    pub(super) fn ball_holds_primitives(&self) -> bool {
        self.ball.as_ref().is_some_and(|b| {
            b.objects.iter().any(|o| {
                !(o.vertices.is_empty()
                    && o.segments.is_empty()
                    && o.triangles.is_empty()
                    && o.feature_leaves.as_ref().is_some_and(|l| l.is_empty()))
            })
        })
    }

    /// The kept line segments of an object.
    pub(super) fn line_object(&self, slot: u32) -> Option<&[u32]> {
        let line = self.line.as_ref()?;
        let i = line.objects.binary_search_by_key(&slot, |o| o.0).ok()?;
        Some(&line.objects[i].1)
    }
}

/// An object seen from `centre` with a region of radius `reach`.
fn object_frame<'a>(
    instance: &'a ObjectInstance,
    setup: &Setup,
    centre: DVec3,
    reach: f64,
) -> ObjectFrame<'a> {
    let request = PickRequest {
        pick_distance: reach,
        ..region_request(setup)
    };
    ObjectFrame::new(instance, &QueryFrame::new(&request, centre))
}

#[allow(clippy::too_many_arguments)]
fn build_ball(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    counters: &mut TraversalCounters,
    key: ZoneKey,
    kinds: Kinds,
    centre: DVec3,
    reach: f64,
    mut objects: Vec<KeptObject>,
    spare: &mut Spare,
) -> KeptBall {
    let mut slots = std::mem::take(&mut spare.slots);
    let mut walk = std::mem::take(&mut spare.walk);
    slots.clear();
    ball_objects(snapshot, setup, ctx, centre, reach, counters, &mut slots);
    slots.sort_unstable();
    for &slot in &slots {
        let instance = snapshot.slot(slot).expect("gathered slots are live");
        let features = (setup.need_features || setup.need_segments).then(|| ctx.features(instance));
        let r = reach + margin(instance, centre, reach);
        let object = object_frame(instance, setup, centre, r);
        let mesh = &instance.mesh;
        let trees = &mesh.trees;
        let mut kept = spare.object(slot, features.clone());
        walk_mesh(&object, setup, r, counters, |reached| match reached {
            Reached::Vertex(i) => {
                let v = trees.vertex_points[i];
                if exact::vertex(object.vertex(v), r) {
                    kept.vertices.push(v);
                }
            }
            Reached::Segment(i) => {
                let k = trees.edge_segments[i];
                if segment_within(&object, k, r) {
                    kept.segments.push(k);
                }
            }
            Reached::Face(i) => {
                let c = trees.face_corners.get(i);
                if exact::triangle(
                    object.vertex(c[0]),
                    object.vertex(c[1]),
                    object.vertex(c[2]),
                    r,
                )
                .is_some()
                {
                    let triangle = trees.face_triangles[i];
                    kept.triangles.push(KeptTriangle {
                        triangle,
                        face: trees.face_elements[i],
                        corners: c.map(|k| mesh.positions[k as usize].as_dvec3()),
                    });
                }
            }
        });
        // In canonical order, so a snap's gathered lists come out sorted.
        kept.vertices.sort_unstable();
        // Segment indices grow with the polyline and the index in it.
        kept.segments.sort_unstable();
        kept.triangles.sort_unstable_by_key(|t| t.triangle);
        if setup.need_features {
            let features = features.as_ref().expect("features are needed");
            kept.feature_leaves = features.nested.then(|| {
                let mut leaves = kept.feature_leaves.take().unwrap_or_default();
                feature_leaves(&object, features, r, counters, &mut leaves, &mut walk);
                leaves.sort_unstable_by_key(|l| l.first);
                leaves
            });
        }
        objects.push(kept);
    }
    spare.slots = slots;
    spare.walk = walk;
    KeptBall {
        centre,
        reach,
        key,
        kinds,
        objects,
    }
}

/// The leaves of the feature tree a region walk of radius `r` reaches (replace `leaves`;
/// `stack` is a buffer).
fn feature_leaves(
    object: &ObjectFrame<'_>,
    features: &MeshFeatures,
    r: f64,
    counters: &mut TraversalCounters,
    leaves: &mut Vec<FeatureLeaf>,
    stack: &mut Vec<u32>,
) {
    let nodes = &features.tree.nodes;
    leaves.clear();
    let limit = prune(r);
    let node_box = |i: u32| {
        let n = &nodes[i as usize];
        (n.aabb().min.as_dvec3(), n.aabb().max.as_dvec3())
    };
    let passes = |lo: DVec3, hi: DVec3| {
        let b = object.region_bound(lo, hi);
        b != f64::INFINITY && b <= limit
    };
    if nodes.is_empty() {
        return;
    }
    stack.clear();
    stack.push(0);
    while let Some(i) = stack.pop() {
        counters.nodes_visited += 1;
        let (lo, hi) = node_box(i);
        if !passes(lo, hi) {
            continue;
        }
        let node = &nodes[i as usize];
        if node.is_leaf() {
            leaves.push(FeatureLeaf {
                lo,
                hi,
                first: node.first_index,
                count: node.prim_count,
            });
        } else {
            stack.push(node.first_index);
            stack.push(node.first_index + 1);
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn build_line(
    snapshot: &Snapshot,
    setup: &Setup,
    counters: &mut TraversalCounters,
    key: ZoneKey,
    n: DVec3,
    centre: DVec3,
    reach: f64,
    mut objects: Vec<(u32, Vec<u32>)>,
    spare: &mut Spare,
) -> KeptLine {
    let (o, inv) = (centre, n.recip());
    let wide = reach * (1.0 + 1e-6);
    let mut slots = std::mem::take(&mut spare.slots);
    slots.clear();
    objects_meeting(snapshot, setup, counters, &mut slots, |lo, hi| {
        line_meets_box(o, inv, lo - wide, hi + wide)
    });
    slots.sort_unstable();
    for &slot in &slots {
        let instance = snapshot.slot(slot).expect("gathered slots are live");
        let r = reach + margin(instance, centre, reach);
        let object = object_frame(instance, setup, centre, r);
        let mut kept = spare.segments.pop().unwrap_or_default();
        super::gather::walk_line(instance, &object, n, r, counters, |k| {
            if segment_near_line(&object, k, n, r) {
                kept.push(k);
            }
        });
        objects.push((slot, kept));
    }
    spare.slots = slots;
    KeptLine {
        centre,
        normal: n,
        reach,
        key,
        objects,
    }
}

/// [`super::gather`]'s search around the cursor for one object, from its kept primitives:
/// the same exact tests on the same query-frame values.
pub(super) fn gather_object(
    object: &ObjectFrame<'_>,
    obj: u32,
    setup: &Setup,
    kept: &KeptObject,
    counters: &mut TraversalCounters,
    out: &mut Gathered,
) {
    let r = setup.gather_radius;
    if setup.need_vertices {
        counters.exact_tests += kept.vertices.len() as u64;
        for &v in &kept.vertices {
            gather_vertex(object, obj, v, r, out);
        }
    }
    if setup.need_segments {
        counters.exact_tests += kept.segments.len() as u64;
        for &k in &kept.segments {
            gather_segment(object, obj, k, r, out);
        }
    }
    if setup.need_faces {
        counters.exact_tests += kept.triangles.len() as u64;
        // As `gather_triangle`, with the corners at hand.
        for t in &kept.triangles {
            let corners = t.corners.map(|p| object.to_query.transform_point3(p));
            gather_corners(obj, t.triangle, t.face, corners, r, out);
        }
    }
    if setup.need_features {
        match &kept.feature_leaves {
            Some(leaves) => {
                let limit = prune(r);
                for leaf in leaves {
                    counters.nodes_visited += 1;
                    let b = object.region_bound(leaf.lo, leaf.hi);
                    if b != f64::INFINITY && b <= limit {
                        counters.exact_tests += leaf.count as u64;
                        for i in leaf.first..leaf.first + leaf.count {
                            out.features
                                .push(super::gather::GFeature { obj, feature: i });
                        }
                    }
                }
            }
            None => {
                let features = kept.features.as_ref().expect("features are needed");
                super::gather::gather_features(object, obj, setup, features, counters, out);
            }
        }
    }
}

/// [`super::gather`]'s segments near the working plane's normal line for one object, from
/// its kept segments.
pub(super) fn gather_line(
    object: &ObjectFrame<'_>,
    obj: u32,
    n: DVec3,
    r: f64,
    kept: &[u32],
    counters: &mut TraversalCounters,
    out: &mut Gathered,
) {
    counters.exact_tests += kept.len() as u64;
    for &k in kept {
        gather_line_segment(object, obj, k, n, r, out);
    }
}
