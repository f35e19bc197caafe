//! The coherence cache: the paper's neutral zone, made exact for every kind of entity.
//!
//! Three things carry over from one pick to the next:
//!
//! * **Neutral zones of empty kinds.** When a search finds no entity of a kind in the region,
//!   the cursor also measures its *clearance*: the distance `D` to the nearest entity of that
//!   kind (searched up to a cap). While the cursor stays within `D − r` of where it was
//!   measured (`r` = the region's circumradius: `h√3` for a cube, `h` for a sphere), no entity
//!   of that kind can meet the region, so its trees are not searched at all. This is the
//!   paper's "no recomputation while the cursor moved less than the stored distance minus the
//!   pick distance", per kind instead of per element. A cursor hovering in empty space, or
//!   over faces far from any edge or vertex, skips those searches entirely.
//! * **A warm start for the winning kind.** The previous winner is evaluated exactly at the
//!   new position first; if it still meets the region, its distance bounds the tree search
//!   from the root down, so the search visits only what could beat it.
//!
//! * **A winner certificate** (topology priority). After a search, the gap `g` between the
//!   winner's distance and the nearest *other* primitive of its kind is measured. While the
//!   cursor moves less than `g / 2`, the winner stays strictly nearest (distances are
//!   1-Lipschitz), so the pick re-evaluates the winner alone: one exact computation and no
//!   tree search. A haptic stylus at 1 kHz or a hand holding still lives here.
//!
//! All three are exact: a skipped kind provably has nothing in the region, a warm start is a
//! genuine candidate that the search then tries to beat, and a certified winner provably beats
//! everything else. Results equal fresh picks, always. Measurements that do not pay for
//! themselves (zones or certificates that expire after fewer than two picks, as among dense
//! vertices) back off exponentially, so the cache costs little where it cannot help.
//!
//! The clearance is searched up to a cap that follows the cursor (a multiple of its recent step
//! length, at least a few pick distances), so a fast sweep measures farther.
//!
//! Scene edits: a new snapshot keeps a neutral zone when the objects whose boxes meet its ball
//! are the same, at the same revision, as when it was measured. An edit elsewhere does not
//! touch it; an edit that could matter drops it.

use glam::DVec3;

use crate::error::Result;
use crate::query::{
    Candidate, EntityKind, FrameCache, Hit, ObjectFrame, PickRequest, QueryFrame, QueryScratch,
    RegionShape, best_of_kinds_from, candidate_objects, check_position, clearance,
    clearance_except, compare_hits, finish, inside_objects, interior_hit, kind_passes,
};
use crate::scene::{ObjectId, Snapshot};

/// Clearance is searched up to `r + max(CAP_STEPS × recent step, CAP_MIN × h)`. The search is a
/// nearest-entity search, so a generous cap costs nothing when something is close and makes
/// the zone last when nothing is.
const CAP_STEPS: f64 = 64.0;
const CAP_MIN: f64 = 8.0;

#[derive(Clone, Copy, Debug, PartialEq)]
struct NearbyObject {
    slot: u32,
    id: ObjectId,
    revision: u64,
}

/// No entity of one kind lies within `clearance` of `centre`.
#[derive(Clone, Debug)]
struct NeutralZone {
    centre: DVec3,
    clearance: f64,
    /// The objects whose boxes met the ball when it was measured, by slot.
    objects: Vec<NearbyObject>,
    commit: u64,
}

/// The winner found at `centre` is strictly nearer than every other primitive of its kind, by
/// at least `2 × half_gap`.
#[derive(Clone, Copy, Debug)]
struct Certificate {
    kind: EntityKind,
    centre: DVec3,
    half_gap: f64,
    commit: u64,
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
    zones: [Option<NeutralZone>; 3],
    /// Picks each zone has answered since it was measured.
    zone_uses: [u32; 3],
    /// Measurements to skip (and the current back-off length) after zones that paid nothing:
    /// among dense vertices and edges a zone may not outlive one step, and measuring it would
    /// only add work.
    backoff: [u32; 3],
    backoff_len: [u32; 3],
    /// The winner certificate (topology priority), its use count and back-off.
    certificate: Option<Certificate>,
    certificate_uses: u32,
    certificate_backoff: u32,
    certificate_backoff_len: u32,
    /// Bumped whenever the face zone changes; the inside set below is valid for one stamp.
    face_zone_stamp: u64,
    /// Objects containing the cursor, valid while the face zone that was current when they
    /// were computed still holds (the cursor cannot cross a surface without coming near it).
    inside: Option<(u64, Vec<u32>)>,
    winner: Option<Winner>,
    last_position: Option<DVec3>,
    step_estimate: Option<f64>,
}

fn kind_index(kind: EntityKind) -> usize {
    match kind {
        EntityKind::Vertex => 0,
        EntityKind::Edge => 1,
        _ => 2,
    }
}

fn circumradius(request: &PickRequest) -> f64 {
    match request.shape {
        RegionShape::Cube => request.pick_distance * 3f64.sqrt(),
        RegionShape::Sphere => request.pick_distance,
    }
}

fn nearby_objects(
    snapshot: &Snapshot,
    request: &PickRequest,
    centre: DVec3,
    radius: f64,
    scratch: &mut QueryScratch,
) -> Vec<NearbyObject> {
    let ball = PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: radius,
        ..*request
    };
    candidate_objects(snapshot, &ball, &QueryFrame::new(&ball, centre), scratch);
    let mut objects: Vec<NearbyObject> = scratch
        .objects
        .iter()
        .filter_map(|&(_, slot)| {
            snapshot.slot(slot).map(|o| NearbyObject {
                slot,
                id: o.id(),
                revision: o.revision(),
            })
        })
        .collect();
    objects.sort_unstable_by_key(|o| o.slot);
    objects
}

impl Coherence {
    /// Forgets everything.
    pub(crate) fn reset(&mut self) {
        *self = Coherence::default();
    }

    /// Whether the neutral zone of `kind` rules it out at `position`.
    fn zone_excludes(
        &mut self,
        kind: EntityKind,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
    ) -> bool {
        let index = kind_index(kind);
        let Some(zone) = &self.zones[index] else {
            return false;
        };
        let slack = 1e-12 * (zone.centre.abs().max_element() + 1.0) + 1e-9 * zone.clearance;
        let inside = zone.centre.distance(position) + circumradius(request) * (1.0 + 1e-9) + slack
            < zone.clearance;
        let valid = inside
            && (zone.commit == snapshot.commit_number()
                || nearby_objects(snapshot, request, zone.centre, zone.clearance, scratch)
                    == zone.objects);
        if !valid {
            self.drop_zone(index);
            return false;
        }
        let zone = self.zones[index].as_mut().expect("checked above");
        zone.commit = snapshot.commit_number();
        self.zone_uses[index] += 1;
        true
    }

    /// Forgets a zone; one that answered fewer than two picks lengthens the back-off.
    fn drop_zone(&mut self, index: usize) {
        if self.zones[index].take().is_some() {
            if self.zone_uses[index] < 2 {
                self.backoff_len[index] = (self.backoff_len[index] * 2).clamp(1, 64);
                self.backoff[index] = self.backoff_len[index];
            } else {
                self.backoff_len[index] = 0;
            }
            if index == 2 {
                self.face_zone_stamp += 1;
            }
        }
    }

    /// Measures and stores the neutral zone of `kind` at `position` (after a search found no
    /// entity of that kind in the region).
    fn measure_zone(
        &mut self,
        kind: EntityKind,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
    ) {
        let index = kind_index(kind);
        if self.backoff[index] > 0 {
            self.backoff[index] -= 1;
            return;
        }
        let h = request.pick_distance;
        let step = self.step_estimate.unwrap_or(h * 0.25);
        let cap = circumradius(request) + (CAP_STEPS * step).max(CAP_MIN * h);
        let clearance = clearance(snapshot, request, position, kind, cap, scratch);
        self.zone_uses[index] = 0;
        if index == 2 {
            self.face_zone_stamp += 1;
        }
        self.zones[index] = if clearance > circumradius(request) * 1.01 {
            Some(NeutralZone {
                centre: position,
                clearance,
                objects: nearby_objects(snapshot, request, position, clearance, scratch),
                commit: snapshot.commit_number(),
            })
        } else {
            None
        };
    }

    /// Whether the winner certificate of `kind` still holds at `position`.
    fn certified(&mut self, kind: EntityKind, snapshot: &Snapshot, position: DVec3) -> bool {
        let Some(c) = &self.certificate else {
            return false;
        };
        let holds = c.kind == kind
            && c.commit == snapshot.commit_number()
            && c.centre.distance(position) + 1e-12 * (c.centre.abs().max_element() + 1.0)
                < c.half_gap;
        if holds {
            self.certificate_uses += 1;
        } else {
            self.drop_certificate();
        }
        holds
    }

    fn drop_certificate(&mut self) {
        if self.certificate.take().is_some() {
            if self.certificate_uses < 2 {
                self.certificate_backoff_len = (self.certificate_backoff_len * 2).clamp(1, 64);
                self.certificate_backoff = self.certificate_backoff_len;
            } else {
                self.certificate_backoff_len = 0;
            }
        }
    }

    /// After a search found `winner`: measures the gap to the nearest other primitive of its
    /// kind. While the cursor moves less than half the gap, the winner stays strictly nearest
    /// (distances are 1-Lipschitz), so only the winner itself needs re-evaluating.
    fn certify(
        &mut self,
        kind: EntityKind,
        winner: &Candidate,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
    ) {
        self.certificate = None;
        if self.certificate_backoff > 0 {
            self.certificate_backoff -= 1;
            return;
        }
        let h = request.pick_distance;
        let step = self.step_estimate.unwrap_or(h * 0.25);
        let d = winner.hit.distance;
        let cap = d + (CAP_STEPS * step).min(2.0 * h).max(h * 1e-3);
        let other = clearance_except(
            snapshot,
            request,
            position,
            kind,
            cap,
            Some((winner.slot, winner.primitive)),
            scratch,
        );
        let gap = other - d - 1e-9 * other - 1e-12 * (position.abs().max_element() + 1.0);
        self.certificate_uses = 0;
        if gap > 0.0 {
            self.certificate = Some(Certificate {
                kind,
                centre: position,
                half_gap: gap * 0.5,
                commit: snapshot.commit_number(),
            });
        } else {
            self.certificate_backoff_len = (self.certificate_backoff_len * 2).clamp(1, 64);
            self.certificate_backoff = self.certificate_backoff_len;
        }
    }

    /// The previous winner re-evaluated at this position, if it still meets the region.
    fn warm_start(
        &self,
        snapshot: &Snapshot,
        frame: &QueryFrame,
        kind: EntityKind,
    ) -> Option<Candidate> {
        let winner = self.winner.filter(|w| w.kind == kind)?;
        let instance = snapshot
            .slot(winner.slot)
            .filter(|o| o.id() == winner.object)?;
        let request_mask = self.request.map_or(0, |r| r.object_mask);
        if instance.mask() & request_mask == 0 {
            return None;
        }
        let object = ObjectFrame::new(instance, frame);
        let hit = object.primitive(frame, kind, winner.primitive as usize, f64::INFINITY, true)?;
        Some(Candidate {
            hit,
            slot: winner.slot,
            primitive: winner.primitive,
        })
    }

    /// A pick through the cache: identical to [`crate::query::pick`], always.
    pub(crate) fn pick(
        &mut self,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
        cache_hits: &mut u64,
    ) -> Result<Option<Hit>> {
        check_position(position, "pick")?;
        request.validate()?;
        if self.request != Some(*request) || self.scene != Some(snapshot.scene_serial()) {
            *self = Coherence::default();
            self.request = Some(*request);
            self.scene = Some(snapshot.scene_serial());
        }
        let h = request.pick_distance;
        if let Some(last) = self.last_position {
            let step = last.distance(position).max(h * 1e-3);
            let estimate = self.step_estimate.unwrap_or(step);
            self.step_estimate = Some(0.7 * estimate + 0.3 * step);
        }
        self.last_position = Some(position);

        let frame = QueryFrame::new(request, position);
        let mut frames = FrameCache::new();
        let (kinds, n, one_kind_at_a_time) = kind_passes(request);
        let mut skipped_any = false;
        let mut found: Option<Candidate> = None;
        if one_kind_at_a_time {
            for &kind in &kinds[..n] {
                if self.zone_excludes(kind, snapshot, request, position, scratch) {
                    skipped_any = true;
                    continue;
                }
                let start = self.warm_start(snapshot, &frame, kind);
                if let Some(start) = start.filter(|_| self.certified(kind, snapshot, position)) {
                    // Every other primitive of this kind is provably farther: no search.
                    skipped_any = true;
                    found = Some(start);
                    break;
                }
                candidate_objects(snapshot, request, &frame, scratch);
                found = best_of_kinds_from(
                    snapshot,
                    request,
                    &frame,
                    &[kind],
                    scratch,
                    &mut frames,
                    start,
                );
                if let Some(winner) = found {
                    self.certify(kind, &winner, snapshot, request, position, scratch);
                    break;
                }
                self.measure_zone(kind, snapshot, request, position, scratch);
            }
        } else {
            let mut open = [EntityKind::Vertex; 3];
            let mut m = 0;
            for &kind in &kinds[..n] {
                if self.zone_excludes(kind, snapshot, request, position, scratch) {
                    skipped_any = true;
                } else {
                    open[m] = kind;
                    m += 1;
                }
            }
            if m > 0 {
                candidate_objects(snapshot, request, &frame, scratch);
                let start = self
                    .winner
                    .and_then(|w| self.warm_start(snapshot, &frame, w.kind))
                    .filter(|c| open[..m].contains(&c.hit.kind));
                found = best_of_kinds_from(
                    snapshot,
                    request,
                    &frame,
                    &open[..m],
                    scratch,
                    &mut frames,
                    start,
                );
                if found.is_none() {
                    for &kind in &open[..m] {
                        self.measure_zone(kind, snapshot, request, position, scratch);
                    }
                }
            }
        }
        if skipped_any {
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
            return Ok(Some(finish(snapshot, &frame, candidate)));
        }
        if request.filter.contains(EntityKind::Interior) {
            // The set of objects containing the cursor only changes when it crosses a surface,
            // which it cannot do while the face zone holds.
            let face_zone_holds = request.filter.contains(EntityKind::Face)
                && self.zones[2].as_ref().is_some_and(|z| {
                    z.centre.distance(position) + 1e-9 * z.clearance < z.clearance
                });
            let stamp = self.face_zone_stamp;
            let inside = match &self.inside {
                Some((s, slots)) if face_zone_holds && *s == stamp => slots.clone(),
                _ => {
                    candidate_objects(snapshot, request, &frame, scratch);
                    let slots = inside_objects(snapshot, &frame, scratch);
                    self.inside = face_zone_holds.then(|| (stamp, slots.clone()));
                    slots
                }
            };
            return Ok(inside
                .into_iter()
                .filter_map(|slot| interior_hit(snapshot, &frame, slot, &mut scratch.counters))
                .min_by(|a, b| compare_hits(request.priority, a, b)));
        }
        Ok(None)
    }
}
