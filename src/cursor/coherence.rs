//! The coherence cache: the paper's neutral zone, made exact for every kind of entity.
//!
//! The paper stores, per element, its distance from the cursor, and recomputes nothing while
//! the cursor moved less than "the stored distance minus the pick distance". The cache keeps
//! that idea per entity kind, bounded in size:
//!
//! * **Neutral zones.** After a search of a kind at `c`, the cursor also finds the `K`
//!   primitives of that kind nearest to `c` (`K` = [`ZONE_PRIMITIVES`]) with their exact
//!   distances `d_i`, and the distance `D` beyond which every other primitive lies (that of
//!   the `(K + 1)`-th, or the search cap). At a cursor position `p`, every unlisted primitive
//!   is farther than `D − |p − c|` from `p` (distances are 1-Lipschitz). When that exceeds `r`
//!   (the region's circumradius: `h√3` for a cube, `h` for a sphere), no unlisted primitive
//!   meets the region; when it exceeds the distance of the best listed one that does, no
//!   unlisted one can beat it. Either way the kind is answered from its list: no tree search,
//!   and exact computations only for the listed primitives that could matter (one can meet the
//!   region only if `d_i − |p − c| ≤ r`, and beat the best so far only if `d_i − |p − c|` is
//!   below its distance). The second rule keeps a zone useful among features denser than `K`
//!   per region, where the nearest one wins long before the list covers the whole region. An
//!   empty list is the paper's neutral zone proper: a cursor hovering in empty space, or over
//!   faces far from any edge or vertex, skips those kinds at no cost.
//! * **Faces bound the other kinds.** A mesh whose vertex and edge entities are all derived
//!   from its triangles keeps them on its faces, so none is nearer to the cursor than its
//!   nearest face. While the face zone shows that no face meets the region and every object
//!   around is such a mesh, picks answer the vertex and edge kinds from the face zone alone
//!   (a cursor hovering in empty space then keeps one zone, not three). When the face zone
//!   also shows the cursor inside no object (or the interior is not requested), the whole
//!   pick is answered empty before anything else is set up (about 120 instructions with the
//!   cursor's bookkeeping, against about 650 through the per-kind answers).
//! * **A warm start** for kinds that still need a tree search: the previous winner is
//!   evaluated exactly at the new position first; if it still meets the region, its distance
//!   bounds the search from the root down. After a jump (a step far longer than the recent
//!   ones) the search goes without it, and without zone bookkeeping: the old winner is almost
//!   never near, and the pick costs what a fresh one does.
//!
//! * **Tree cuts** for the searches that remain: after a tree search of a kind, the cursor
//!   keeps a cut of that kind's tree in the winner's object (its subtrees within the answer's
//!   distance plus [`CUT_STEPS`] recent steps: leaves, or nodes no wider than [`CUT_WIDTH`]
//!   times that; see [`TreeCut`]). The next searches of the kind in that object start from the cut instead
//!   of the root while the cursor stays close enough to its centre for the cut to hold all
//!   that can matter, so a cursor on a large mesh stops walking down through the same upper
//!   nodes at every pick. Cuts that are refused (too many subtrees) or serve fewer than two
//!   searches back off like zones (a mesh of long thin triangles, whose cuts are all leaves).
//!
//! All of these are exact: a listed primitive is evaluated with the same function as in a fresh
//! search, an unlisted one provably cannot meet the region, a warm start is a genuine
//! candidate that the search then tries to beat, and a cut holds every primitive that could
//! meet the region and beat the best so far. Results equal fresh picks, always. Zones that
//! do not pay for themselves (that expire after fewer than two picks, as on a dense surface
//! where the winner changes every step) back off exponentially, so the cache costs little where
//! it cannot help.
//!
//! The lists are searched up to a cap that follows the cursor (a multiple of its recent step
//! length, at least a few pick distances), so a fast sweep measures farther.
//!
//! Scene edits: a new snapshot keeps a zone when the objects whose boxes meet its ball are the
//! same, at the same revision, as when it was measured. An edit elsewhere does not touch it; an
//! edit that could matter drops it.

use glam::DVec3;

use crate::bvh::boxes_overlap;
use crate::error::Result;
use crate::geom;
use crate::query::{
    Candidate, EntityKind, FrameCache, Hit, NearPrimitive, NearestQuery, PickRequest, QueryFrame,
    QueryScratch, RegionShape, TreeCut, best_of_kinds_from, candidate_objects, check_position,
    compare_hits, face_candidate, finish, inside_objects, interior_hit, kind_passes,
    nearest_primitives, offer, prune_key,
};
use crate::scene::{ObjectId, Snapshot};

/// Zones are searched up to `r + max(CAP_STEPS × recent step, CAP_MIN × h)` after a search
/// that found something, and up to `r + CAP_MIN × h` after one that found nothing. The search
/// is a nearest-primitives search, so a generous cap costs nothing when the listed primitives
/// are close. When nothing meets the region (a cursor hovering in empty space) the zone only
/// needs to clear the region for a while, and a generous cap costs dearly where surfaces lie
/// just inside it: the search walks across them to list `K` of them, for a zone that would
/// have held as long with none listed (1M torus, hover in the hole: 20 000 instructions per
/// measurement; 14 % fewer instructions per pick with the short cap, see docs/PERFORMANCE.md).
const CAP_STEPS: f64 = 64.0;
const CAP_MIN: f64 = 8.0;

/// Primitives listed per neutral zone. More make a zone last longer among dense features but
/// cost more to measure and to scan; among sparse ones (CAD edges and corners, feature lines of
/// a scan) a handful covers several pick distances.
pub(crate) const ZONE_PRIMITIVES: usize = 8;

#[derive(Clone, Copy, Debug, PartialEq)]
struct NearbyObject {
    slot: u32,
    id: ObjectId,
    revision: u64,
}

/// Around `centre`, the primitives of one kind are `near` (nearest first, with their exact
/// distances from `centre`) and nothing else within `clearance`, while the zone is `live`.
/// A dropped zone keeps its lists' storage for the next measurement.
#[derive(Clone, Debug, Default)]
struct NeutralZone {
    live: bool,
    centre: DVec3,
    clearance: f64,
    near: Vec<NearPrimitive>,
    /// The objects whose boxes met the ball when it was measured, by slot.
    objects: Vec<NearbyObject>,
    /// Whether all of those objects keep their vertex and edge entities on their faces (see
    /// [`Coherence::faces_clear_region`]).
    features_on_faces: bool,
    commit: u64,
    /// The work its measurement took.
    cost: f64,
}

/// The last winner, for the warm start.
#[derive(Clone, Copy, Debug)]
struct Winner {
    kind: EntityKind,
    slot: u32,
    object: ObjectId,
    primitive: u32,
}

/// Per-cursor coherence state.
#[derive(Debug, Default)]
pub(crate) struct Coherence {
    /// The scene the state below belongs to: a cursor may pick several scenes in turn.
    scene: Option<u64>,
    request: Option<PickRequest>,
    zones: [NeutralZone; 3],
    /// Work (see [`work`]) each zone has saved since it was measured: per answered pick, the
    /// recent cost of a tree search of its kind less the cost of the answer.
    zone_saved: [f64; 3],
    /// Recent work of one tree search per kind (a running average).
    search_work: [f64; 3],
    /// Per kind, the measurements to skip after zones that saved less than they cost to
    /// measure: on a dense surface a zone may not outlive one step, and measuring it would
    /// only add work.
    zone_backoff: [Backoff; 3],
    /// The objects of a zone's ball while it is checked (see `nearby_objects`).
    ball_objects: Vec<(f64, u32)>,
    /// The object set of a zone's ball, found again when a zone is checked after a commit.
    ball_check: Vec<NearbyObject>,
    /// Bumped whenever the face zone changes; the inside set below is valid for one stamp.
    face_zone_stamp: u64,
    /// Objects containing the cursor, valid while the cursor stays in the part of the face
    /// zone that was current when they were computed where no face lies (it cannot cross a
    /// surface there).
    inside: Option<(u64, Vec<u32>)>,
    /// Whether that set was still known at the cursor when the face zone it belonged to was
    /// dropped in this pick, so that the zone measured next, at the same position, takes it
    /// over.
    inside_carried: bool,
    /// The work (see [`work`]) of the last computation of that set.
    inside_work: f64,
    winner: Option<Winner>,
    last_position: Option<DVec3>,
    step_estimate: Option<f64>,
    /// Whether this pick's position is a jump away from the last one.
    jumped: bool,
    /// Per kind, a cut of that kind's tree in the object of its last searched winner, near
    /// where it won; the kind's searches start from it while it holds (see [`TreeCut`]).
    cuts: [TreeCut; 3],
    /// Cuts to skip per kind after cuts that were refused or served fewer than two searches.
    cut_backoff: [Backoff; 3],
}

/// An exponential back-off: after a failure, the next `len` chances are skipped, `len`
/// doubling (up to [`MAX_BACKOFF`]) while failures follow one another; a success resets it.
#[derive(Clone, Copy, Debug, Default)]
struct Backoff {
    skip: u32,
    len: u32,
}

impl Backoff {
    fn failed(&mut self) {
        self.len = (self.len * 2).clamp(1, MAX_BACKOFF);
        self.skip = self.len;
    }

    fn succeeded(&mut self) {
        self.len = 0;
    }

    /// Whether this chance is skipped (counting it).
    fn waits(&mut self) -> bool {
        let waits = self.skip > 0;
        self.skip = self.skip.saturating_sub(1);
        waits
    }
}

/// Work done so far in a query, in child-box tests; an exact primitive computation costs
/// about eight of them (instruction counts of both on the benchmark torus). Used only to
/// decide whether zones pay for themselves, from counters that do not depend on timing noise.
fn work(scratch: &QueryScratch) -> f64 {
    scratch.counters.nodes_visited as f64 + 8.0 * scratch.counters.exact_tests as f64
}

/// Fixed work of measuring a zone beyond its counted tests (collecting and sorting the
/// objects twice, setting up their frames), in the units of [`work`].
const MEASURE_OVERHEAD: f64 = 40.0;

/// The stamp of an inside set computed outside the face zone's empty ball: no zone stamp
/// reaches it, so the set is never reused.
const INSIDE_UNKEPT: u64 = u64::MAX;

/// A step longer than this many recent steps is a jump (a teleport, a new hand position).
const JUMP_STEPS: f64 = 8.0;

/// A step longer than this many region circumradii is a jump whatever the recent steps were:
/// the regions before and after are far apart, so the previous winner is out of reach unless
/// it is huge and a zone measured here would have to outlast such steps. Without this, a
/// cursor placed at random positions (clicks around a model) is soon not "jumping" by the
/// relative rule (its step estimate grows to its typical jump) and pays for warm starts and
/// zone measurements that never answer.
const JUMP_REGIONS: f64 = 16.0;

/// A zone ends its kind's back-off only when it saved this many times the work its
/// measurement counted. The counted work (node and exact tests) leaves out what every cached
/// pick pays besides: the scan of the list, its box tests, the warm start and the cursor's
/// step bookkeeping; with a factor of 1, zones that barely broke even by the count kept being
/// measured and made the dense cursor paths slower than fresh picks (10k and 100k torus
/// paths 11–15 % slower, 2–6 % with this factor; haptic and hover streams, where zones save
/// many times their cost, are unchanged).
const ZONE_PAYBACK: f64 = 2.0;

/// A kind's tree cut reaches this many recent steps beyond the distance its search needed.
const CUT_STEPS: f64 = 16.0;

/// The subtrees of a tree cut are at most this many times its reach wide.
const CUT_WIDTH: f64 = 2.0;

/// Longest back-off, in skipped measurements.
const MAX_BACKOFF: u32 = 256;

fn kind_index(kind: EntityKind) -> usize {
    match kind {
        EntityKind::Vertex => 0,
        EntityKind::Edge => 1,
        _ => 2,
    }
}

fn circumradius(request: &PickRequest) -> f64 {
    request.shape.circumradius(request.pick_distance)
}

/// Rounding allowance of the zone tests. Distances are computed in `f64` from the objects'
/// placements relative to the zone's centre or the cursor, so their rounding scales with the
/// largest coordinate involved: the centre's, the cursor's, or any object's (an object whose
/// mesh centre is far from the cursor rounds every distance to a coarse grid). This is far
/// above those roundings.
fn zone_slack(zone: &NeutralZone, position: DVec3, snapshot: &Snapshot) -> f64 {
    1e-12
        * (zone.centre.abs().max_element()
            + position.abs().max_element()
            + snapshot.tree.magnitude()
            + 1.0)
        + 1e-9 * zone.clearance
}

/// The objects whose boxes meet the ball, by slot, into `objects`. Leaves the candidate
/// objects in `scratch` as they were (a pick may validate a zone between collecting them and
/// searching them): the ball's are collected in `spare`, a buffer kept for this.
fn nearby_objects(
    snapshot: &Snapshot,
    request: &PickRequest,
    centre: DVec3,
    radius: f64,
    scratch: &mut QueryScratch,
    spare: &mut Vec<(f64, u32)>,
    objects: &mut Vec<NearbyObject>,
) {
    let ball = PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: radius,
        ..*request
    };
    std::mem::swap(&mut scratch.objects, spare);
    candidate_objects(snapshot, &ball, &QueryFrame::new(&ball, centre), scratch);
    std::mem::swap(&mut scratch.objects, spare);
    objects.clear();
    objects.extend(spare.iter().filter_map(|&(_, slot)| {
        snapshot.slot(slot).map(|o| NearbyObject {
            slot,
            id: o.id(),
            revision: o.revision(),
        })
    }));
    objects.sort_unstable_by_key(|o| o.slot);
}

impl Coherence {
    /// Forgets everything.
    pub(crate) fn reset(&mut self) {
        *self = Coherence::default();
    }

    /// The best entity of `kind` meeting the region at `frame`, answered from the kind's
    /// neutral zone: `Some(best)` (`best` may be `None`: nothing of the kind meets the region)
    /// while the zone holds, `None` when it does not and the trees must be searched.
    #[inline(always)]
    fn zone_answer<'s>(
        &mut self,
        kind: EntityKind,
        snapshot: &'s Snapshot,
        request: &PickRequest,
        frame: &QueryFrame,
        frames: &mut FrameCache<'s>,
        scratch: &mut QueryScratch,
    ) -> Option<Option<Candidate>> {
        let index = kind_index(kind);
        let zone = &self.zones[index];
        if !zone.live {
            return None;
        }
        let moved = zone.centre.distance(frame.position);
        // Out of the zone (a jump, a sweep): dropped without the finer tests below.
        if moved >= zone.clearance {
            self.drop_zone(index, frame.position, snapshot);
            return None;
        }
        self.zone_answer_near(kind, moved, snapshot, request, frame, frames, scratch)
    }

    /// [`Self::zone_answer`] for a cursor within the zone's clearance of its centre.
    #[allow(clippy::too_many_arguments)]
    fn zone_answer_near<'s>(
        &mut self,
        kind: EntityKind,
        moved: f64,
        snapshot: &'s Snapshot,
        request: &PickRequest,
        frame: &QueryFrame,
        frames: &mut FrameCache<'s>,
        scratch: &mut QueryScratch,
    ) -> Option<Option<Candidate>> {
        let index = kind_index(kind);
        let position = frame.position;
        let zone = &self.zones[index];
        let slack = zone_slack(zone, position, snapshot);
        let r = circumradius(request) * (1.0 + 1e-9);
        // Every unlisted primitive is farther than this from the cursor (distances are
        // 1-Lipschitz in the cursor's position).
        let unlisted = zone.clearance - moved - slack;
        let valid = unlisted > 0.0
            && (zone.commit == snapshot.commit_number() || {
                nearby_objects(
                    snapshot,
                    request,
                    zone.centre,
                    zone.clearance,
                    scratch,
                    &mut self.ball_objects,
                    &mut self.ball_check,
                );
                self.ball_check == zone.objects
            });
        if !valid {
            self.drop_zone(index, frame.position, snapshot);
            return None;
        }
        let zone = &mut self.zones[index];
        zone.commit = snapshot.commit_number();
        // A listed primitive is at least `d − moved` from the cursor: it can meet the region
        // only if that is at most r, and beat the best so far only if it is below its distance.
        // Its box (relative to the centre) gives a sharper test of both.
        let reach = r + moved + slack;
        // The paper's neutral zone proper (a cursor hovering in empty space): no listed
        // primitive within reach and no unlisted one either. Nothing of the kind meets the
        // region, at no work; the bookkeeping below then reduces to crediting a search.
        if r < unlisted && zone.near.first().is_none_or(|e| e.distance > reach) {
            self.zone_saved[index] += self.search_work[index];
            return Some(None);
        }
        let before = work(scratch);
        let cursor = position - zone.centre;
        let (region_lo, region_hi) = (
            frame.world_min - zone.centre - slack,
            frame.world_max - zone.centre + slack,
        );
        let mut best: Option<Candidate> = None;
        for e in &zone.near {
            if e.distance > reach {
                break;
            }
            let best_distance = best.map_or(f64::INFINITY, |b| b.hit.distance * (1.0 + 1e-9));
            if e.distance - moved - slack > best_distance {
                break;
            }
            if !boxes_overlap(e.lo, e.hi, region_lo, region_hi)
                || geom::distance_squared_point_aabb(cursor, e.lo, e.hi).sqrt() - slack
                    > best_distance
            {
                continue;
            }
            let object = frames.get(snapshot, e.slot, frame);
            let key = best.map_or(f64::INFINITY, |b| prune_key(b.hit.distance));
            scratch.counters.exact_tests += 1;
            if let Some(hit) = object.primitive(frame, kind, e.primitive as usize, key, true) {
                let candidate = Candidate {
                    hit,
                    slot: e.slot,
                    primitive: e.primitive,
                };
                offer(&mut best, request.priority, candidate);
            }
        }
        // No unlisted primitive meets the region once `unlisted` exceeds its circumradius,
        // and none beats the answer once `unlisted` exceeds the answer's distance; otherwise
        // the list cannot decide and the trees are searched.
        let decided =
            r < unlisted || best.is_some_and(|b| b.hit.distance * (1.0 + 1e-9) < unlisted);
        if !decided {
            self.drop_zone(index, frame.position, snapshot);
            return None;
        }
        let answer_work = work(scratch) - before;
        self.zone_saved[index] += self.search_work[index] - answer_work;
        // The bounds `d − moved` weaken as the cursor moves away from the centre; once an
        // answer costs more than a search would, the zone goes (this answer still stands) and
        // the next pick searches and re-measures where the cursor is.
        if self.search_work[index] > 0.0 && answer_work > self.search_work[index] {
            self.drop_zone(index, frame.position, snapshot);
        }
        Some(best)
    }

    /// Whether the face zone, measured in this snapshot, shows that no face meets the region
    /// at `position`, among objects that keep their vertex and edge entities on their faces.
    /// Then no vertex or edge meets the region either: each lies on a face of its object, so
    /// it is at least as far from the cursor as that face. A cursor hovering in empty space
    /// is then answered for every kind from the one face zone, without the vertex and edge
    /// zones' tests and measurements.
    fn faces_clear_region(&self, position: DVec3, snapshot: &Snapshot, r: f64) -> bool {
        self.zones[2].features_on_faces && self.faces_out_of_reach(position, snapshot, r)
    }

    /// Whether the live face zone, measured in this snapshot, shows no face within `r` of
    /// `position`.
    fn faces_out_of_reach(&self, position: DVec3, snapshot: &Snapshot, r: f64) -> bool {
        self.zones[2].commit == snapshot.commit_number()
            && self.face_free_reach(position, snapshot) > r
    }

    /// The paper's neutral zone proper, for the whole request: whether the face zone shows
    /// that nothing the request picks meets the region at `position`, so the pick is empty
    /// without a query frame, a zone answer per kind or the candidate bookkeeping. It holds
    /// when the zone shows no face within reach of the region ([`Self::faces_out_of_reach`]
    /// with the circumradius); with vertices or edges requested, when every object around also
    /// keeps them on its faces ([`Self::faces_clear_region`]); and
    /// with the interior requested, when the objects containing the cursor are known for this
    /// zone and there are none. A hovering cursor (a VR hand in empty space, a mouse over the
    /// background) spends most picks here. When it holds, the zone is credited with the
    /// searches it spared, as the per-kind answers would be.
    #[inline(always)]
    fn nothing_within_reach(
        &mut self,
        request: &PickRequest,
        position: DVec3,
        snapshot: &Snapshot,
    ) -> bool {
        let filter = request.filter;
        let r = circumradius(request) * (1.0 + 1e-9);
        let features = filter.contains(EntityKind::Vertex) || filter.contains(EntityKind::Edge);
        let clear = if features {
            self.faces_clear_region(position, snapshot, r)
        } else {
            self.faces_out_of_reach(position, snapshot, r)
        };
        if !(filter.contains(EntityKind::Face) && clear) {
            return false;
        }
        if filter.contains(EntityKind::Interior) {
            let known_outside = matches!(
                &self.inside,
                Some((stamp, slots)) if *stamp == self.face_zone_stamp && slots.is_empty()
            );
            if !known_outside {
                return false;
            }
            self.zone_saved[2] += self.inside_work;
        }
        self.zone_saved[2] += self.search_work[2];
        true
    }

    /// Whether `position` lies in the live face zone's empty ball: out to its nearest listed
    /// face (or its clearance) no surface lies, so every position in it is inside the same
    /// objects.
    fn in_face_zone_ball(&self, position: DVec3, snapshot: &Snapshot) -> bool {
        self.face_free_reach(position, snapshot) > 0.0
    }

    /// How far from `position` no face lies by the live face zone (its nearest listed face,
    /// or its clearance, less the distance moved from its centre and the rounding allowance);
    /// negative infinity without a live face zone.
    fn face_free_reach(&self, position: DVec3, snapshot: &Snapshot) -> f64 {
        let z = &self.zones[2];
        if !z.live {
            return f64::NEG_INFINITY;
        }
        let empty = z.near.first().map_or(z.clearance, |e| e.distance);
        empty - z.centre.distance(position) - zone_slack(z, position, snapshot)
    }

    /// Whether the objects containing the cursor are known at `position` from the set kept
    /// for the current face zone: the zone holds in this snapshot and `position` lies in its
    /// empty ball, where the set was found (no surface lies between).
    fn inside_known(&self, position: DVec3, snapshot: &Snapshot) -> bool {
        self.zones[2].commit == snapshot.commit_number()
            && matches!(&self.inside, Some((s, _)) if *s == self.face_zone_stamp)
            && self.in_face_zone_ball(position, snapshot)
    }

    /// Forgets a zone (the cursor is at `position`); one that saved less work than its
    /// measurement cost lengthens the back-off, one that paid resets it. A face zone dropped
    /// where the objects containing the cursor are known hands that set to the zone measured
    /// next at the same position: a hovering cursor then leaves one zone for the next without
    /// casting the is-inside rays again.
    fn drop_zone(&mut self, index: usize, position: DVec3, snapshot: &Snapshot) {
        if index == 2 && self.inside_known(position, snapshot) {
            self.inside_carried = true;
        }
        let zone = &mut self.zones[index];
        if zone.live {
            zone.live = false;
            if self.zone_saved[index] > ZONE_PAYBACK * zone.cost {
                self.zone_backoff[index].succeeded();
            } else {
                self.zone_backoff[index].failed();
            }
            if index == 2 {
                self.face_zone_stamp += 1;
            }
        }
    }

    /// Measures and stores the neutral zone of `kind` at `position` (after a tree search of
    /// that kind that found `best`, the distance of its answer), unless measuring is backed
    /// off. Returns whether it measured (which replaces the candidate objects in `scratch`).
    fn measure_zone(
        &mut self,
        kind: EntityKind,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        best: Option<f64>,
        scratch: &mut QueryScratch,
    ) -> bool {
        let index = kind_index(kind);
        if self.zone_backoff[index].waits() {
            return false;
        }
        let h = request.pick_distance;
        let r = circumradius(request);
        let step = self.step_estimate.unwrap_or(h * 0.25);
        let mut cap = match best {
            Some(_) => r + (CAP_STEPS * step).max(CAP_MIN * h),
            None => r + CAP_MIN * h,
        };
        // The kind's last measurement (a zone's cost is set when it is measured), in this
        // snapshot, found `ZONE_PRIMITIVES + 1`
        // primitives within its clearance of its centre (or everything within it): they are
        // all within that clearance plus the distance moved from here, so the search need not
        // look farther, and until its list fills it is pruned by that instead of the cap. A
        // bound that were too short would only shorten the zone: the clearance returned is
        // always one within which the search saw everything.
        let previous = &self.zones[index];
        if previous.cost > 0.0 && previous.commit == snapshot.commit_number() {
            let bound = (previous.clearance + previous.centre.distance(position)) * (1.0 + 1e-9);
            cap = cap.min(bound);
        }
        // The dropped zone's storage, refilled.
        let mut near = std::mem::take(&mut self.zones[index].near);
        let before = work(scratch);
        // A face zone measured where no face met the region lists none: the cursor is away
        // from every surface, and the zone's empty ball (out to the nearest face, which the
        // search with no list still finds) is what answers its picks. Listing faces there only
        // makes the search walk across the surface to find them. Vertex and edge zones keep
        // their lists, which answer a cursor approaching a feature (10k torus path: 25 % more
        // instructions with none).
        let k = if best.is_none() && kind == EntityKind::Face {
            0
        } else {
            ZONE_PRIMITIVES
        };
        let query = NearestQuery {
            position,
            kind,
            cap,
            k,
        };
        let clearance = nearest_primitives(snapshot, request, &query, scratch, &mut near);
        self.zone_saved[index] = 0.0;
        if index == 2 {
            self.face_zone_stamp += 1;
        }
        // A zone that cannot outlast the cursor's next step is not worth keeping: it must then
        // still clear the region, or an answer about as far as this one.
        let step = step.min(h);
        let needed = best.map_or(r, |d| r.min(d + step));
        if clearance > needed * 1.01 + step {
            let mut objects = std::mem::take(&mut self.zones[index].objects);
            nearby_objects(
                snapshot,
                request,
                position,
                clearance,
                scratch,
                &mut self.ball_objects,
                &mut objects,
            );
            let features_on_faces = objects.iter().all(|o| {
                snapshot
                    .slot(o.slot)
                    .is_some_and(|i| i.mesh.topology.features_on_faces)
            });
            self.zones[index] = NeutralZone {
                live: true,
                centre: position,
                clearance,
                near,
                objects,
                features_on_faces,
                commit: snapshot.commit_number(),
                cost: work(scratch) - before + MEASURE_OVERHEAD,
            };
            // Known at this zone's centre, so in all of its empty ball.
            if index == 2 && self.inside_carried {
                if let Some((stamp, _)) = &mut self.inside {
                    *stamp = self.face_zone_stamp;
                }
            }
        } else {
            self.zones[index].near = near;
            self.zone_backoff[index].failed();
        }
        true
    }

    /// After a tree search of `kind` that took `work` and found `best` (the distance of its
    /// answer): records the work and measures the kind's zone. Returns whether it measured
    /// (which replaces the candidate objects in `scratch`). After a jump neither happens: the
    /// cursor may jump again, and a measurement costs more than a pick.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn learn_from_search(
        &mut self,
        kind: EntityKind,
        work: f64,
        best: Option<f64>,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
    ) -> bool {
        if self.jumped {
            return false;
        }
        let w = &mut self.search_work[kind_index(kind)];
        *w = if *w == 0.0 {
            work
        } else {
            0.8 * *w + 0.2 * work
        };
        self.measure_zone(kind, snapshot, request, position, best, scratch)
    }

    /// After a tree search of `kind` that found `found`: unless the kind's cut still holds
    /// here for an answer as far as this one, takes a new one in the winner's object, reaching
    /// [`CUT_STEPS`] recent steps beyond what the search needed.
    #[allow(clippy::too_many_arguments)]
    fn refresh_cut<'s>(
        &mut self,
        kind: EntityKind,
        found: Option<Candidate>,
        snapshot: &'s Snapshot,
        request: &PickRequest,
        frame: &QueryFrame,
        frames: &mut FrameCache<'s>,
        scratch: &mut QueryScratch,
    ) {
        let Some(winner) = found.filter(|c| c.hit.kind == kind) else {
            return;
        };
        let object = frames.get(snapshot, winner.slot, frame);
        let limit = circumradius(request).min(winner.hit.distance);
        let index = kind_index(kind);
        let cut = &mut self.cuts[index];
        if cut.covers(object, winner.slot, kind, frame, limit) {
            return;
        }
        // A cut that served fewer than two searches before the cursor left it did not pay for
        // its walk (as on a mesh of long thin triangles, whose cuts are mostly leaves), nor
        // does one refused for holding too many subtrees: the kind then waits, exponentially
        // longer while cuts keep failing, before it takes the next.
        if cut.is_live() {
            let served = cut.uses();
            cut.drop_cut();
            if served < 2 {
                self.cut_backoff[index].failed();
                return;
            }
            self.cut_backoff[index].succeeded();
        }
        if self.cut_backoff[index].waits() {
            return;
        }
        let step = self.step_estimate.unwrap_or(request.pick_distance * 0.25);
        let reach = limit + CUT_STEPS * step;
        cut.take(
            object,
            winner.slot,
            kind,
            frame,
            reach,
            CUT_WIDTH,
            &mut scratch.counters,
        );
        if !cut.is_live() {
            self.cut_backoff[index].failed();
        }
    }

    /// The previous winner re-evaluated at this position, if it still meets the region.
    /// `moved` is the distance from the last pick's position: a vertex winner lay within the
    /// last region, so a step longer than the region's diameter puts it out of reach and it
    /// is not evaluated (an edge or a face may reach across, so theirs is).
    ///
    /// The two cheap refusals (after a jump; a winner of another kind, for two of the three
    /// kinds of every pick) are inlined into the pick; the evaluation is not.
    #[inline]
    fn warm_start<'s>(
        &self,
        snapshot: &'s Snapshot,
        frame: &QueryFrame,
        kind: EntityKind,
        moved: f64,
        frames: &mut FrameCache<'s>,
    ) -> Option<Candidate> {
        // After a jump the previous winner is almost never near.
        if self.jumped {
            return None;
        }
        let winner = self.winner.filter(|w| w.kind == kind)?;
        self.warm_start_from(snapshot, frame, winner, moved, frames)
    }

    /// The evaluation behind [`Coherence::warm_start`]: `winner` (of the searched kind)
    /// evaluated at the frame, if it is still reachable, live and visible.
    #[inline(never)]
    fn warm_start_from<'s>(
        &self,
        snapshot: &'s Snapshot,
        frame: &QueryFrame,
        winner: Winner,
        moved: f64,
        frames: &mut FrameCache<'s>,
    ) -> Option<Candidate> {
        let kind = winner.kind;
        let request = self.request?;
        if winner.kind == EntityKind::Vertex && moved > 2.0 * circumradius(&request) * (1.0 + 1e-9)
        {
            return None;
        }
        let instance = snapshot
            .slot(winner.slot)
            .filter(|o| o.id() == winner.object)?;
        if instance.mask() & request.object_mask == 0 {
            return None;
        }
        let object = frames.get(snapshot, winner.slot, frame);
        let hit = object.primitive(frame, kind, winner.primitive as usize, f64::INFINITY, true)?;
        Some(Candidate {
            hit,
            slot: winner.slot,
            primitive: winner.primitive,
        })
    }

    /// A pick through the cache: identical to [`crate::query::pick`], always. `known_face`
    /// (object slot, triangle slot), when given, is a face at the position (the triangle a ray
    /// met), tried as a start of the face search like the previous winner.
    pub(crate) fn pick(
        &mut self,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        known_face: Option<(u32, u32)>,
        scratch: &mut QueryScratch,
        cache_hits: &mut u64,
    ) -> Result<Option<Hit>> {
        check_position(position, "pick")?;
        // `request` is the cursor's, validated when it was set (`Cursor::new`,
        // `Cursor::set_request`): not validated again at every pick.
        debug_assert!(request.validate().is_ok());
        // A cursor resets its cache when its request changes (`Cursor::set_request`), so the
        // request is compared only in debug builds; a cursor may pick several scenes in turn.
        debug_assert!(self.request.is_none_or(|r| r == *request));
        if self.scene != Some(snapshot.scene_serial()) {
            *self = Coherence::default();
            self.request = Some(*request);
            self.scene = Some(snapshot.scene_serial());
        }
        let h = request.pick_distance;
        self.inside_carried = false;
        // The first pick (after creation, a reset or a change of request or scene) is
        // treated as a jump: nothing says the cursor will move coherently, and a cursor reset
        // before every pick (a fresh pick through the C ABI) would otherwise measure zones at
        // every pick, several times the cost of the pick itself.
        self.jumped = self.last_position.is_none();
        let moved = self
            .last_position
            .map_or(0.0, |last| last.distance(position));
        if self.last_position.is_some() {
            let step = moved.max(h * 1e-3);
            let estimate = self.step_estimate.unwrap_or(step);
            // A teleport (a step far beyond the recent ones) gets a fresh pick and no zone
            // measurement: the cursor may jump again, and a measurement costs more than a
            // pick. The next coherent step measures.
            let relative_jump = self.step_estimate.is_some() && step > JUMP_STEPS * estimate;
            self.jumped = relative_jump || moved > JUMP_REGIONS * circumradius(request);
            // A relative jump doubles the estimate instead of entering it: one teleport barely
            // moves it, and a cursor that really sped up stops counting as jumping after a few
            // steps (it would otherwise skip every zone and warm start from then on).
            self.step_estimate = Some(if relative_jump {
                2.0 * estimate
            } else {
                0.7 * estimate + 0.3 * step
            });
        }
        self.last_position = Some(position);
        // A ray pick's known face lies at the position, so no zone can show the region empty.
        if known_face.is_none() && self.nothing_within_reach(request, position, snapshot) {
            *cache_hits += 1;
            self.winner = None;
            return Ok(None);
        }

        let frame = QueryFrame::new(request, position);
        // No object's box meets the region: nothing can be picked, and the cursor (inside the
        // region) is inside no object; a fresh pick ends at the same root box test. The zones
        // are kept for the picks that come back to the geometry.
        if !snapshot.tree.root_meets(frame.world_min, frame.world_max) {
            scratch.counters.nodes_visited += 1;
            self.winner = None;
            return Ok(None);
        }
        let mut frames = FrameCache::new();
        let (kinds, n, one_kind_at_a_time) = kind_passes(request);
        let mut answered_any = false;
        let mut found: Option<Candidate> = None;
        // The candidate objects of this position, collected once, on the first tree search (a
        // zone measurement overwrites them, so each search comes before its measurement).
        let mut have_objects = false;
        // A face known to lie at the position (a ray pick's hit) bounds the face search at
        // distance zero from the root on: that search visits only what could tie with it,
        // which costs less than a zone answer, a warm start or a zone measurement would.
        // Faces are then searched without them.
        let from_known_face = |kind: EntityKind| kind == EntityKind::Face && known_face.is_some();
        // No face meets the region, and no vertex or edge either (see `faces_clear_region`):
        // those kinds are answered with nothing, without their zones.
        let faces_clear = request.filter.contains(EntityKind::Face)
            && self.faces_clear_region(position, snapshot, circumradius(request) * (1.0 + 1e-9));
        if one_kind_at_a_time {
            for &kind in &kinds[..n] {
                if faces_clear && kind != EntityKind::Face {
                    answered_any = true;
                    continue;
                }
                let known_surface = from_known_face(kind);
                let zone = if known_surface {
                    None
                } else {
                    self.zone_answer(kind, snapshot, request, &frame, &mut frames, scratch)
                };
                if let Some(answer) = zone {
                    answered_any = true;
                    found = answer;
                } else {
                    let mut start = if known_surface {
                        None
                    } else {
                        self.warm_start(snapshot, &frame, kind, moved, &mut frames)
                    };
                    if kind == EntityKind::Face {
                        if let Some(c) = face_candidate(snapshot, &frame, known_face, &mut frames) {
                            offer(&mut start, request.priority, c);
                        }
                    }
                    if !have_objects {
                        candidate_objects(snapshot, request, &frame, scratch);
                        have_objects = true;
                    }
                    let before = work(scratch);
                    found = best_of_kinds_from(
                        snapshot,
                        request,
                        &frame,
                        &[kind],
                        scratch,
                        &mut frames,
                        start,
                        &self.cuts,
                    );
                    let searched = work(scratch) - before;
                    if !self.jumped {
                        self.refresh_cut(
                            kind,
                            found,
                            snapshot,
                            request,
                            &frame,
                            &mut frames,
                            scratch,
                        );
                    }
                    let best = found.map(|c| c.hit.distance);
                    if !known_surface
                        && self.learn_from_search(
                            kind, searched, best, snapshot, request, position, scratch,
                        )
                    {
                        have_objects = false;
                    }
                }
                if found.is_some() {
                    break;
                }
            }
        } else {
            // One ranking across kinds: kinds whose zones hold are answered from their lists,
            // the others searched, starting from the best answer so far.
            let mut open = [EntityKind::Vertex; 3];
            let mut m = 0;
            for &kind in &kinds[..n] {
                if faces_clear && kind != EntityKind::Face {
                    answered_any = true;
                    continue;
                }
                let zone = if from_known_face(kind) {
                    None
                } else {
                    self.zone_answer(kind, snapshot, request, &frame, &mut frames, scratch)
                };
                match zone {
                    Some(answer) => {
                        answered_any = true;
                        if let Some(c) = answer {
                            offer(&mut found, request.priority, c);
                        }
                    }
                    None => {
                        open[m] = kind;
                        m += 1;
                    }
                }
            }
            if m > 0 {
                if let Some(c) = self
                    .winner
                    .and_then(|w| self.warm_start(snapshot, &frame, w.kind, moved, &mut frames))
                {
                    offer(&mut found, request.priority, c);
                }
                if open[..m].contains(&EntityKind::Face) {
                    if let Some(c) = face_candidate(snapshot, &frame, known_face, &mut frames) {
                        offer(&mut found, request.priority, c);
                    }
                }
                candidate_objects(snapshot, request, &frame, scratch);
                let before = work(scratch);
                found = best_of_kinds_from(
                    snapshot,
                    request,
                    &frame,
                    &open[..m],
                    scratch,
                    &mut frames,
                    found,
                    &self.cuts,
                );
                let share = (work(scratch) - before) / m as f64;
                // The winner's kind keeps a cut, if that kind was searched here.
                let searched_winner =
                    found.filter(|c| !self.jumped && open[..m].contains(&c.hit.kind));
                if let Some(winner) = searched_winner {
                    let kind = winner.hit.kind;
                    self.refresh_cut(kind, found, snapshot, request, &frame, &mut frames, scratch);
                }
                for &kind in &open[..m] {
                    if from_known_face(kind) {
                        continue;
                    }
                    let best = found.filter(|c| c.hit.kind == kind).map(|c| c.hit.distance);
                    self.learn_from_search(kind, share, best, snapshot, request, position, scratch);
                }
            }
        }
        if answered_any {
            *cache_hits += 1;
        }
        self.winner = found.and_then(|c| {
            snapshot.slot(c.slot).map(|o| Winner {
                kind: c.hit.kind,
                slot: c.slot,
                object: o.id(),
                primitive: c.primitive,
            })
        });
        if let Some(candidate) = found {
            return Ok(Some(finish(snapshot, candidate)));
        }
        if request.filter.contains(EntityKind::Interior) {
            // The set of objects containing the cursor only changes when it crosses a surface.
            // The face zone's ball out to its nearest listed face holds no surface, so every
            // position in it is inside the same objects.
            let face_zone_holds = request.filter.contains(EntityKind::Face)
                && self.in_face_zone_ball(position, snapshot);
            let stamp = self.face_zone_stamp;
            let cached = matches!(&self.inside, Some((s, _)) if face_zone_holds && *s == stamp);
            if cached {
                // What the face zone saved here beyond its searches: the zone pays for its
                // measurements with these too, so it is not backed off while it spares them.
                self.zone_saved[2] += self.inside_work;
            } else {
                let before = work(scratch);
                candidate_objects(snapshot, request, &frame, scratch);
                let found = inside_objects(snapshot, &frame, scratch);
                self.inside_work = work(scratch) - before;
                // Kept only where it stays valid; elsewhere it serves this pick alone.
                self.inside = Some((
                    if face_zone_holds {
                        stamp
                    } else {
                        INSIDE_UNKEPT
                    },
                    found,
                ));
            }
            let slots = &self.inside.as_ref().expect("set above").1;
            return Ok(slots
                .iter()
                .filter_map(|&slot| interior_hit(snapshot, &frame, slot, &mut scratch.counters))
                .min_by(|a, b| compare_hits(request.priority, a, b)));
        }
        Ok(None)
    }
}
