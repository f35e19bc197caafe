//! The snap neutral zone: the cursor's coherence cache applied to snapping.
//!
//! When a snap finds no candidate derived from the geometry around the cursor (endpoints,
//! midpoints, centres, angle points, 3D and edge-face intersections, perpendicular feet, near
//! points, special points), the context measures the *clearance*: a lower bound of the
//! distance from the cursor to the nearest vertex, edge, face, snap feature (midpoint, face
//! centroid, circle centre or circle) and special point, of the kinds the enabled modes need,
//! searched up to a cap. While later snaps stay within `clearance − gather radius` of that
//! point (same scene snapshot, object mask and caller data; no kind needed that was not
//! measured), nothing of those kinds can come within the gather radius, so the search around
//! the cursor is skipped; the candidates that do not come from it (grid, ortho, polar,
//! extension and parallel from the hover history, apparent intersections in the working plane
//! and in the camera view) are still computed. The result is identical to an uncached snap.
//! Measurements that do not produce a zone back off exponentially.

use glam::DVec3;

use super::SnapMode;
use super::candidates::Setup;
use super::context::SnapContext;
use super::features::FeatureKind;
use crate::bvh::{TraversalCounters, traverse};
use crate::query::{EntityKind, ObjectFrame, PickRequest, QueryFrame, QueryScratch, RegionShape};
use crate::scene::Snapshot;

/// The clearance is searched up to `gather radius × CAP_RADII + CAP_STEPS × recent step`.
const CAP_RADII: f64 = 8.0;
const CAP_STEPS: f64 = 64.0;

/// Which kinds the ball search gathers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Kinds {
    vertices: bool,
    segments: bool,
    faces: bool,
    features: bool,
    special: bool,
}

impl Kinds {
    pub(crate) fn of(setup: &Setup) -> Self {
        let region = setup.need_region;
        Self {
            vertices: region && setup.need_vertices,
            segments: region && setup.need_segments,
            faces: region && setup.need_faces,
            features: region && setup.need_features,
            special: setup.desc.modes.contains(SnapMode::Special),
        }
    }

    fn covers(&self, other: &Self) -> bool {
        (self.vertices || !other.vertices)
            && (self.segments || !other.segments)
            && (self.faces || !other.faces)
            && (self.features || !other.features)
            && (self.special || !other.special)
    }

    fn any(&self) -> bool {
        self.vertices || self.segments || self.faces || self.features || self.special
    }
}

/// What the ball search depends on besides the position: the snapshot, the mask and the
/// context's caller data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ZoneKey {
    scene: u64,
    commit: u64,
    object_mask: u32,
    special_revision: u64,
    feature_revision: u64,
    fit_tolerance: f64,
}

impl ZoneKey {
    pub(crate) fn of(snapshot: &Snapshot, setup: &Setup, ctx: &SnapContext) -> Self {
        Self {
            scene: snapshot.scene_serial(),
            commit: snapshot.commit_number(),
            object_mask: setup.desc.object_mask,
            special_revision: ctx.special_points.revision(),
            feature_revision: ctx.feature_revision(),
            fit_tolerance: ctx.circle_fit_tolerance,
        }
    }
}

/// Nothing of `kinds` lies within `clearance` of `centre`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SnapZone {
    centre: DVec3,
    clearance: f64,
    kinds: Kinds,
    key: ZoneKey,
}

/// The zone state kept in the context.
#[derive(Clone, Debug, Default)]
pub(crate) struct ZoneState {
    zone: Option<SnapZone>,
    /// Measurements to skip, and the current back-off length.
    backoff: u32,
    backoff_len: u32,
    /// Snaps the current zone has answered.
    uses: u32,
    last_position: Option<DVec3>,
    step: f64,
    /// Snaps whose search around the cursor the zone skipped.
    pub hits: u64,
    /// Clearance measurements.
    pub measurements: u64,
}

/// Whether a candidate comes from the search around the cursor.
pub(crate) fn from_ball(c: &super::SnapCandidate) -> bool {
    match c.mode {
        SnapMode::Grid
        | SnapMode::Ortho
        | SnapMode::Polar
        | SnapMode::Extension
        | SnapMode::Parallel => false,
        SnapMode::Intersection => !matches!(c.index, 1 | 3),
        _ => true,
    }
}

impl ZoneState {
    /// Drops the zone (the statistics stay).
    pub(crate) fn forget(&mut self) {
        *self = Self {
            hits: self.hits,
            measurements: self.measurements,
            ..Self::default()
        };
    }

    /// The cursor's recent step length (a moving average).
    pub(crate) fn step(&self) -> f64 {
        self.step
    }

    /// Tracks the cursor's step length (for the measurement cap and the kept list's skin).
    pub(crate) fn moved_to(&mut self, position: DVec3) {
        if let Some(last) = self.last_position {
            let d = last.distance(position);
            self.step = if self.step == 0.0 {
                d
            } else {
                0.75 * self.step + 0.25 * d
            };
        }
        self.last_position = Some(position);
    }
}

/// Whether the context's zone rules out every entity the search around `setup.position` would
/// gather.
pub(crate) fn holds(snapshot: &Snapshot, setup: &Setup, ctx: &mut SnapContext) -> bool {
    let kinds = Kinds::of(setup);
    let key = ZoneKey::of(snapshot, setup, ctx);
    let Some(zone) = ctx.zone.zone else {
        return false;
    };
    let slack = 1e-12 * (zone.centre.abs().max_element() + 1.0) + 1e-9 * zone.clearance;
    let inside = zone.centre.distance(setup.position) + setup.gather_radius * (1.0 + 1e-9) + slack
        < zone.clearance;
    if inside && zone.key == key && zone.kinds.covers(&kinds) {
        ctx.zone.hits += 1;
        ctx.zone.uses += 1;
        true
    } else {
        if !inside || zone.key != key {
            // A zone that answered fewer than two snaps did not pay for its measurement:
            // measure less often for a while.
            let z = &mut ctx.zone;
            z.zone = None;
            if z.uses < 2 {
                z.backoff_len = (z.backoff_len * 2).clamp(1, 64);
                z.backoff = z.backoff_len;
            } else {
                z.backoff_len = 0;
            }
        }
        false
    }
}

/// After a snap without candidates from the search around the cursor: measures and keeps
/// the zone (or backs off when there is none to keep).
pub(crate) fn measure(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    counters: &mut TraversalCounters,
) {
    let kinds = Kinds::of(setup);
    if !kinds.any() {
        return;
    }
    if ctx.zone.backoff > 0 {
        ctx.zone.backoff -= 1;
        return;
    }
    let r = setup.gather_radius;
    let cap = r * CAP_RADII + CAP_STEPS * ctx.zone.step;
    let d = clearance(snapshot, setup, ctx, &kinds, cap, counters);
    ctx.zone.measurements += 1;
    if d > r * 1.01 {
        ctx.zone.zone = Some(SnapZone {
            centre: setup.position,
            clearance: d,
            kinds,
            key: ZoneKey::of(snapshot, setup, ctx),
        });
        ctx.zone.uses = 0;
    } else {
        ctx.zone.zone = None;
        ctx.zone.backoff_len = (ctx.zone.backoff_len * 2).clamp(1, 64);
        ctx.zone.backoff = ctx.zone.backoff_len;
    }
}

/// A lower bound of the distance from the cursor to the nearest entity of `kinds`, at most
/// `cap`.
fn clearance(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    kinds: &Kinds,
    cap: f64,
    counters: &mut TraversalCounters,
) -> f64 {
    let p = setup.position;
    let request = ball_request(setup, cap);
    let mut scratch = QueryScratch::default();
    let mut d = cap;
    for (on, kind) in [
        (kinds.vertices, EntityKind::Vertex),
        (kinds.segments, EntityKind::Edge),
        (kinds.faces, EntityKind::Face),
    ] {
        if on {
            d = d.min(crate::query::clearance(
                snapshot,
                &request,
                p,
                kind,
                d,
                &mut scratch,
            ));
        }
    }
    counters.nodes_visited += scratch.counters.nodes_visited;
    counters.exact_tests += scratch.counters.exact_tests;
    if kinds.features {
        d = d.min(feature_clearance(snapshot, setup, ctx, d, counters));
    }
    if kinds.special {
        for (id, points) in ctx.special_points.sorted() {
            let Some(instance) = snapshot.object(id) else {
                continue;
            };
            if instance.mask & setup.desc.object_mask == 0 {
                continue;
            }
            for q in &points.points {
                d = d.min(instance.mesh_to_world(*q).distance(p));
            }
        }
    }
    d
}

/// Local distance from `p` to a feature's geometry: its point, and for a circle also the
/// circle (where its angle points and arc midpoint lie).
fn feature_distance(features: &super::features::MeshFeatures, i: usize, p: DVec3) -> f64 {
    let f = &features.features[i];
    let mut d = f.point.distance(p);
    if let FeatureKind::Circle { edge } = f.kind {
        if let super::features::EdgeShape::Circle(c) = features.edges[edge as usize] {
            let q = p - c.centre;
            let h = q.dot(c.normal);
            let radial = (q - c.normal * h).length();
            // The world circle of angle points is fitted to the mapped circle within a
            // relative 1e-9 of its radius: a margin for that.
            let on_circle = (h * h + (radial - c.radius) * (radial - c.radius)).sqrt();
            d = d.min((on_circle - 1e-8 * c.radius).max(0.0));
        }
    }
    d
}

/// A ball of radius `cap` around the snap position, seeing the objects the snap sees.
fn ball_request(setup: &Setup, cap: f64) -> PickRequest {
    PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: cap,
        object_mask: setup.desc.object_mask,
        ..PickRequest::default()
    }
}

/// The nearest snap feature, as a lower bound of the world distance (local distance times the
/// object's smallest scale).
fn feature_clearance(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    cap: f64,
    counters: &mut TraversalCounters,
) -> f64 {
    let p = setup.position;
    let request = ball_request(setup, cap);
    let frame = QueryFrame::new(&request, p);
    // The objects near enough, with those whose features reach outside their boxes (arc
    // centres), as the gather finds them (features are needed here).
    let mut slots = Vec::new();
    super::gather::ball_objects(snapshot, setup, ctx, p, cap, counters, &mut slots);
    let mut nearest = cap;
    for slot in slots {
        let instance = snapshot.slot(slot).expect("gathered slots are live");
        let features = ctx.features(instance);
        let object = ObjectFrame::new(instance, &frame);
        let scale = instance.min_scale;
        let local = object.local_position;
        let mut key = nearest * nearest * (1.0 + 1e-9);
        traverse(
            &features.tree,
            &mut key,
            counters,
            |lo, hi| object.distance_bound(lo, hi),
            |first, count, key| {
                for i in first..first + count {
                    let d = feature_distance(&features, i, local) * scale;
                    if d < nearest {
                        nearest = d;
                        *key = nearest * nearest * (1.0 + 1e-9);
                    }
                }
            },
        );
    }
    // Rounding in the local position and the scale bound: a relative margin.
    nearest * (1.0 - 1e-9)
}
