//! Ray snaps: the sight line of a camera ray, the snap positions along it, and the merge of
//! the candidates found at those positions into one ranked list measured from the ray.
//!
//! A ray snap runs the point snap at several positions on the ray: where the ray first meets
//! a surface (or its fallbacks, see [`super::snap_ray_position`]), where it crosses the
//! working plane in front of that, and the ray's closest approaches to the vertices, edges,
//! snap features (circle centres, midpoints, face centroids) and special points within the
//! tolerance of the ray. Every candidate is then measured by its distance from the *sight
//! segment* (the ray up to the surface point plus the tolerance there, or the whole ray) and
//! kept when that distance is within the tolerance at the candidate's depth.

use std::collections::HashMap;

use glam::{DMat4, DVec3};

use super::candidates::Setup;
use super::context::SnapContext;
use super::{SnapCamera, SnapCandidate, SnapDesc, SnapIdentity, SnapMode, ToleranceUnit};
use crate::bvh::{TraversalCounters, ray_box_entry, traverse};
use crate::error::Result;
use crate::geom;
use crate::query::Ray;
use crate::scene::{ObjectInstance, Snapshot};

/// At most this many positions besides the surface point and the working-plane crossing are
/// snapped at along a ray: the front-most distinct closest approaches. Bounds the cost of a
/// ray snap in dense regions.
///
/// cbindgen:ignore
pub const MAX_RAY_SNAP_POSITIONS: usize = 16;

/// The tolerance along the ray: constant in world units, or pixels converted at each depth.
/// (One per ray snap, on the stack: the size difference does not matter.)
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
enum Tolerance {
    World(f64),
    Pixels {
        camera: SnapCamera,
        inverse: DMat4,
        pixels: f64,
    },
}

/// The ray's sight segment and the tolerance along it (coordinates relative to the origin).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sight {
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
    /// End of the sight segment (may be infinite).
    pub t_lim: f64,
    /// `1 + hysteresis`: the radius factor for the previous winner.
    scale: f64,
    tolerance: Tolerance,
}

impl Sight {
    fn new(desc: &SnapDesc, ray: &Ray, t_lim: f64) -> Self {
        let tolerance = match (desc.tolerance_unit, desc.camera) {
            (ToleranceUnit::Pixels, Some(camera)) => Tolerance::Pixels {
                camera,
                inverse: camera.view_projection.inverse(),
                pixels: desc.tolerance,
            },
            _ => Tolerance::World(desc.tolerance),
        };
        Self {
            origin: ray.origin,
            dir: ray.direction.normalize(),
            t_lim,
            scale: 1.0 + desc.hysteresis,
            tolerance,
        }
    }

    /// The tolerance at a world point; `None` where it is undefined (behind the camera).
    pub fn tolerance_at(&self, world: DVec3) -> Option<f64> {
        match &self.tolerance {
            Tolerance::World(t) => Some(*t),
            Tolerance::Pixels {
                camera,
                inverse,
                pixels,
            } => camera.world_size_with(inverse, world, *pixels).ok(),
        }
    }

    /// Depth and distance of a point (relative to the origin) from the sight segment.
    pub fn measure(&self, w: DVec3) -> (f64, f64) {
        let t = w.dot(self.dir).clamp(0.0, self.t_lim);
        (t, (w - self.dir * t).length())
    }

    /// Depth and distance of the segment's point nearest to the sight segment.
    fn measure_segment(&self, a: DVec3, b: DVec3) -> (f64, f64) {
        let (mut s, mut t) = geom::closest_segment_ray(a, b, DVec3::ZERO, self.dir);
        if t > self.t_lim {
            t = self.t_lim;
            s = geom::closest_point_on_segment(self.dir * t, a, b).1;
        }
        let p = a + (b - a) * s;
        (t, (p - self.dir * t).length())
    }

    /// Whether a candidate at distance `d` with its foot at depth `t` is within the tolerance
    /// there (`sticky`: within the hysteresis radius).
    fn accepts(&self, t: f64, d: f64, sticky: bool) -> bool {
        match self.tolerance_at(self.origin + self.dir * t) {
            Some(tol) => d <= tol || (sticky && d <= tol * self.scale),
            None => false,
        }
    }

    /// The gathering test: within the hysteresis radius at the foot.
    fn gathers(&self, t: f64, d: f64) -> bool {
        self.accepts(t, d, true)
    }
}

/// A closest approach that becomes a snap position.
#[derive(Clone, Copy, Debug)]
struct Foot {
    t: f64,
    d: f64,
    /// 0 vertex, 1 edge, 2 feature, 3 special point.
    kind: u8,
    slot: u64,
    id: u32,
    aux: u32,
}

impl Foot {
    fn key(&self) -> (u8, u64, u32) {
        (self.kind, self.slot, self.id)
    }
}

fn object_visible(instance: &ObjectInstance, desc: &SnapDesc) -> bool {
    instance.mask & desc.object_mask != 0
}

/// The exact tests of one object's primitives, shared by both gatherings.
struct ObjectTests<'a> {
    instance: &'a ObjectInstance,
    slot: u64,
    map: glam::DAffine3,
    sight: &'a Sight,
}

impl ObjectTests<'_> {
    fn point(&self, p: DVec3) -> DVec3 {
        self.map.transform_point3(p)
    }

    fn vertex(&self, v: u32, out: &mut Vec<Foot>) {
        let w = self.point(self.instance.mesh.positions[v as usize].as_dvec3());
        let (t, d) = self.sight.measure(w);
        if self.sight.gathers(t, d) {
            out.push(Foot {
                t,
                d,
                kind: 0,
                slot: self.slot,
                id: v,
                aux: 0,
            });
        }
    }

    /// Edge segment `k` (the index of its first end in the topology's polyline points).
    fn segment(&self, k: u32, out: &mut Vec<Foot>) {
        let topology = &self.instance.mesh.topology;
        let (ia, ib) = topology.segment_ends(k);
        let p = |i: u32| self.point(self.instance.mesh.positions[i as usize].as_dvec3());
        let (t, d) = self.sight.measure_segment(p(ia), p(ib));
        if self.sight.gathers(t, d) {
            let (edge, segment) = topology.polyline_of(k);
            out.push(Foot {
                t,
                d,
                kind: 1,
                slot: self.slot,
                id: edge,
                aux: segment,
            });
        }
    }

    fn feature(&self, index: u32, point: DVec3, out: &mut Vec<Foot>) {
        let (t, d) = self.sight.measure(self.point(point));
        if self.sight.gathers(t, d) {
            out.push(Foot {
                t,
                d,
                kind: 2,
                slot: self.slot,
                id: index,
                aux: 0,
            });
        }
    }
}

/// What the positions are gathered from, by the enabled modes.
struct Wants {
    vertices: bool,
    segments: bool,
    features: bool,
    special: bool,
}

fn wants(desc: &SnapDesc) -> Wants {
    let s = Setup::new(desc, DVec3::ZERO, 0.0, 0.0);
    Wants {
        vertices: s.need_vertices,
        segments: s.need_region,
        features: s.need_features,
        special: desc.modes.contains(SnapMode::Special),
    }
}

/// The finite depth up to which geometry can lie: the sight end, or the far side of the
/// scene's root box and of the feature boxes in `reach` (features outside their objects' boxes,
/// see [`SnapContext::feature_reach`]).
fn depth_bound(snapshot: &Snapshot, sight: &Sight, reach: &[(u32, DVec3, DVec3)]) -> Option<f64> {
    let root = snapshot.tree.tree.nodes.first()?;
    let root_box = (root.aabb().min.as_dvec3(), root.aabb().max.as_dvec3());
    let boxes = std::iter::once(root_box).chain(reach.iter().map(|&(_, lo, hi)| (lo, hi)));
    let mut far = 0.0f64;
    for (lo, hi) in boxes {
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            far = far.max((c - sight.origin).dot(sight.dir));
        }
    }
    Some(far.min(sight.t_lim).max(0.0))
}

/// A radius that contains the gathering radius at every depth in `[0, t_end]`: twice the
/// largest value sampled along the segment (the pixel size of a perspective or orthographic
/// camera varies affinely with depth, so its maximum is at a sampled end).
fn tube_radius(sight: &Sight, t_end: f64) -> Option<f64> {
    const SAMPLES: usize = 16;
    let mut r: Option<f64> = None;
    for k in 0..=SAMPLES {
        let t = t_end * k as f64 / SAMPLES as f64;
        if let Some(tol) = sight.tolerance_at(sight.origin + sight.dir * t) {
            r = Some(r.map_or(tol, |x: f64| x.max(tol)));
        }
    }
    let factor = match sight.tolerance {
        Tolerance::World(_) => 1.0 + 1e-9,
        Tolerance::Pixels { .. } => 2.0,
    };
    r.map(|r| r * sight.scale * factor + f64::MIN_POSITIVE)
}

fn gather_special(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ctx: &SnapContext,
    sight: &Sight,
    out: &mut Vec<Foot>,
) {
    for (id, points) in ctx.special_points.sorted() {
        let Some(instance) = snapshot.object(id) else {
            continue;
        };
        if !object_visible(instance, desc) {
            continue;
        }
        for (i, p) in points.points.iter().enumerate() {
            let (t, d) = sight.measure(instance.mesh_to_world(*p) - sight.origin);
            if sight.gathers(t, d) {
                out.push(Foot {
                    t,
                    d,
                    kind: 3,
                    slot: id.to_raw(),
                    id: i as u32,
                    aux: 0,
                });
            }
        }
    }
}

/// The closest approaches with the trees.
fn feet_accelerated(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ctx: &mut SnapContext,
    sight: &Sight,
    counters: &mut TraversalCounters,
    out: &mut Vec<Foot>,
) {
    let want = wants(desc);
    // Objects whose features reach outside their boxes are near the sight through those too.
    let reach = if want.features {
        ctx.feature_reach(snapshot)
    } else {
        &[]
    };
    let tube = depth_bound(snapshot, sight, reach)
        .and_then(|t_end| Some((t_end, tube_radius(sight, t_end)?)));
    if let (true, Some((t_end, h))) = (want.vertices || want.segments || want.features, tube) {
        let origin = sight.origin;
        let inv = sight.dir.recip();
        let tree = &snapshot.tree;
        let mut slots: Vec<u32> = reach
            .iter()
            .filter(|&&(slot, lo, hi)| {
                snapshot.slot(slot).is_some_and(|o| object_visible(o, desc))
                    && ray_box_entry(origin, inv, t_end, lo - h, hi + h).is_finite()
            })
            .map(|&(slot, ..)| slot)
            .collect();
        let mut unbounded = f64::INFINITY;
        traverse(
            &tree.tree,
            &mut unbounded,
            counters,
            |lo, hi| {
                if ray_box_entry(origin, inv, t_end, lo - h, hi + h).is_finite() {
                    0.0
                } else {
                    f64::INFINITY
                }
            },
            |first, count, _| {
                for i in first..first + count {
                    let slot = tree.slots[i];
                    if let Some(instance) = snapshot.slot(slot) {
                        if object_visible(instance, desc)
                            && ray_box_entry(
                                origin,
                                inv,
                                t_end,
                                instance.world_min - h,
                                instance.world_max + h,
                            )
                            .is_finite()
                        {
                            slots.push(slot);
                        }
                    }
                }
            },
        );
        slots.sort_unstable();
        slots.dedup();
        for slot in slots {
            let instance = snapshot.slot(slot).expect("gathered slots are live");
            let tests = ObjectTests {
                instance,
                slot: slot as u64,
                map: crate::query::ray_frame(instance, origin),
                sight,
            };
            let trees = &instance.mesh.trees;
            let local_origin =
                instance.from_world.matrix3 * (origin - instance.to_world.translation);
            let local_dir = instance.from_world.transform_vector3(sight.dir);
            let linv = local_dir.recip();
            let m = instance.from_world.matrix3.transpose();
            let grow = DVec3::new(m.x_axis.length(), m.y_axis.length(), m.z_axis.length())
                * h
                * (1.0 + 1e-9);
            let bound = |lo: DVec3, hi: DVec3| {
                if ray_box_entry(local_origin, linv, t_end, lo - grow, hi + grow).is_finite() {
                    0.0
                } else {
                    f64::INFINITY
                }
            };
            let mut key = f64::INFINITY;
            if want.vertices {
                traverse(&trees.vertices, &mut key, counters, bound, |first, n, _| {
                    for i in first..first + n {
                        tests.vertex(trees.vertex_points[i], out);
                    }
                });
            }
            if want.segments {
                traverse(&trees.edges, &mut key, counters, bound, |first, n, _| {
                    for i in first..first + n {
                        tests.segment(trees.edge_segments[i], out);
                    }
                });
            }
            if want.features {
                let features = ctx.features(instance);
                traverse(&features.tree, &mut key, counters, bound, |first, n, _| {
                    for i in first..first + n {
                        tests.feature(i as u32, features.features[i].point, out);
                    }
                });
            }
        }
    }
    if want.special {
        gather_special(snapshot, desc, ctx, sight, out);
    }
}

/// The closest approaches by brute force: every primitive of every visible object.
fn feet_brute_force(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ctx: &mut SnapContext,
    sight: &Sight,
    out: &mut Vec<Foot>,
) {
    let want = wants(desc);
    for (slot, entry) in snapshot.objects.iter().enumerate() {
        let Some(instance) = entry.as_ref() else {
            continue;
        };
        if !object_visible(instance, desc) {
            continue;
        }
        let tests = ObjectTests {
            instance,
            slot: slot as u64,
            map: crate::query::ray_frame(instance, sight.origin),
            sight,
        };
        let topology = &instance.mesh.topology;
        if want.vertices {
            for &v in &instance.mesh.trees.vertex_points {
                tests.vertex(v, out);
            }
        }
        if want.segments {
            for k in topology.segments() {
                tests.segment(k, out);
            }
        }
        if want.features {
            let features = ctx.features(instance);
            for (i, f) in features.features.iter().enumerate() {
                tests.feature(i as u32, f.point, out);
            }
        }
    }
    if want.special {
        gather_special(snapshot, desc, ctx, sight, out);
    }
}

/// The secondary snap positions: per primitive (per edge: its segment nearest the ray) the
/// foot of the closest approach on the ray, the front-most [`MAX_RAY_SNAP_POSITIONS`]
/// distinct ones, nearest the eye first.
pub(crate) fn positions(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ctx: &mut SnapContext,
    sight: &Sight,
    counters: &mut TraversalCounters,
    brute_force: bool,
) -> Vec<DVec3> {
    let mut feet = Vec::new();
    if brute_force {
        feet_brute_force(snapshot, desc, ctx, sight, &mut feet);
    } else {
        feet_accelerated(snapshot, desc, ctx, sight, counters, &mut feet);
    }
    // One per primitive (an edge: its segment nearest the ray).
    feet.sort_by(|a, b| {
        a.key()
            .cmp(&b.key())
            .then(a.d.total_cmp(&b.d))
            .then(a.t.total_cmp(&b.t))
            .then(a.aux.cmp(&b.aux))
    });
    feet.dedup_by(|later, first| later.key() == first.key());
    feet.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.key().cmp(&b.key())));
    feet.dedup_by(|later, first| later.t == first.t);
    feet.truncate(MAX_RAY_SNAP_POSITIONS);
    feet.into_iter()
        .map(|f| sight.origin + sight.dir * f.t)
        .collect()
}

/// Builds the sight line for a ray snap whose primary position is `primary` (`surface`:
/// it is where the ray meets a surface, at depth `t`).
pub(crate) fn sight(desc: &SnapDesc, ray: &Ray, surface: Option<(f64, f64)>) -> Sight {
    let t_lim = match surface {
        Some((t, tolerance)) => t + tolerance * (1.0 + desc.hysteresis),
        None => ray.max_distance,
    };
    Sight::new(desc, ray, t_lim)
}

/// Merges the candidates found at the positions (in position order): each is measured from the
/// sight segment, kept when within the tolerance at its depth, and of candidates with the same
/// identity (mode, entities, index) the one nearest the ray is kept (the earlier on a tie).
pub(crate) fn merge(sight: &Sight, found: &[SnapCandidate], out: &mut Vec<SnapCandidate>) {
    out.clear();
    let mut index: HashMap<SnapIdentity, usize> = HashMap::new();
    for c in found {
        let (t, d) = sight.measure(c.point - sight.origin);
        if !sight.accepts(t, d, c.sticky) {
            continue;
        }
        let c = SnapCandidate { distance: d, ..*c };
        match index.get(&SnapIdentity::of(&c)) {
            Some(&i) => {
                if c.distance < out[i].distance {
                    out[i] = c;
                }
            }
            None => {
                index.insert(SnapIdentity::of(&c), out.len());
                out.push(c);
            }
        }
    }
}

/// The primary position and, when it is a surface point, its depth.
pub(crate) fn primary(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    counters: &mut TraversalCounters,
    brute_force: bool,
) -> Result<Option<(DVec3, Option<f64>)>> {
    super::gather::ray_position_with(snapshot, desc, ray, counters, brute_force)
}

/// Where the ray crosses the working plane, if it does within `[0, t_lim]`.
pub(crate) fn plane_crossing(desc: &SnapDesc, sight: &Sight, max_distance: f64) -> Option<DVec3> {
    let wp = desc.working_plane.as_ref()?;
    let (_, _, n) = wp.axes();
    let denom = sight.dir.dot(n);
    if denom.abs() <= 1e-12 {
        return None;
    }
    let t = (wp.origin - sight.origin).dot(n) / denom;
    (t >= 0.0 && t <= sight.t_lim.min(max_distance)).then(|| sight.origin + sight.dir * t)
}
