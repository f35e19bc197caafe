//! The coherence cache: the paper's neutral zone, generalised and exact.
//!
//! After an exact pick at `c₀` the cache keeps every entity that could still win while the
//! cursor stays within the *skin* `s` of `c₀`, each with its distance `dᵢ` from `c₀`, a nearest
//! point `qᵢ` and the unit direction `wᵢ` from `qᵢ` to the cursor. Two facts make later picks
//! cheap and exact:
//!
//! * the distance to a convex set (a point, a segment, a triangle) is 1-Lipschitz, so an entity
//!   with `dᵢ − |c − c₀|` beyond the best distance found so far cannot win: entries are sorted
//!   by `dᵢ` and the scan stops there (this is the paper's "stored distance minus movement");
//! * that distance is also convex, so it lies above its tangent plane: `wᵢ·(c − qᵢ)` is a lower
//!   bound at any cursor position `c`, tight for small moves. Only entities whose bound does not
//!   rule them out are recomputed exactly, and each recomputation refreshes `qᵢ` and `wᵢ`.
//!
//! What is kept: for each kind, all entities within `r + s` of `c₀` (`r` = the region's
//! circumradius: `h√3` for a cube, `h` for a sphere), or, when the kind's nearest entity is
//! certain to stay inside the region (`d_min + s ≤ h`), only those within `d_min + 2s` (nothing
//! farther can overtake it) — and then no lower-priority kind at all.
//!
//! The skin adapts to the cursor's motion: a multiple of the recent step length, so a 1 kHz
//! haptic stylus gets a thin skin and a mouse sweep a thick one. A jump far beyond the skin (a
//! teleport) is answered by a plain fresh pick, and the cache is rebuilt once the cursor
//! settles.
//!
//! Scene edits are handled per object: a new snapshot keeps the cache when the objects whose
//! boxes meet the cache's ball are the same, at the same revision, as when it was built. An
//! edit elsewhere does not touch it.

use std::cmp::Ordering;

use glam::DVec3;

use crate::error::Result;
use crate::query::{
    EntityKind, Hit, ObjectFrame, PickRequest, Priority, QueryFrame, QueryScratch, RegionShape,
    candidate_objects, check_position, compare_hits, pick,
};
use crate::scene::{ObjectId, Snapshot};

/// How the skin follows the cursor: skin = `SKIN_STEPS` × the recent step length, clamped to
/// `[h / 16, 2h]`.
const SKIN_STEPS: f64 = 8.0;
/// A step longer than this many recent step lengths (and beyond the skin) is a teleport.
const TELEPORT_STEPS: f64 = 8.0;

#[derive(Clone, Copy, Debug)]
struct Entry {
    /// Distance from the cache centre when the cache was built (the sort key).
    reference_distance: f64,
    /// A point of the entity and the unit direction from it to the cursor at the time it was
    /// last evaluated: `w·(c − q)` bounds the distance from below (convexity).
    point: DVec3,
    direction: DVec3,
    /// World bounds of the entity's primitive, for a cheap region pre-test.
    bounds_min: DVec3,
    bounds_max: DVec3,
    kind: EntityKind,
    /// Index into `CacheState::objects`.
    object: u32,
    /// Primitive slot in the object's tree of `kind`.
    primitive: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct CachedObject {
    slot: u32,
    id: ObjectId,
    revision: u64,
}

#[derive(Debug)]
struct CacheState {
    snapshot_address: usize,
    commit: u64,
    request: PickRequest,
    centre: DVec3,
    skin: f64,
    /// Radius of the ball whose objects were considered.
    ball: f64,
    objects: Vec<CachedObject>,
    /// Entries per kind, each sorted by `reference_distance`: vertices, edges, faces.
    entries: [Vec<Entry>; 3],
}

/// Per-cursor coherence state.
#[derive(Debug, Default)]
pub(crate) struct Coherence {
    state: Option<CacheState>,
    last_position: Option<DVec3>,
    step_estimate: Option<f64>,
    /// Scratch for object frames during a cached pick.
    frames: Vec<Option<usize>>,
}

fn kind_index(kind: EntityKind) -> usize {
    match kind {
        EntityKind::Vertex => 0,
        EntityKind::Edge => 1,
        _ => 2,
    }
}

const KINDS: [EntityKind; 3] = [EntityKind::Vertex, EntityKind::Edge, EntityKind::Face];

fn circumradius(request: &PickRequest) -> f64 {
    match request.shape {
        RegionShape::Cube => request.pick_distance * 3f64.sqrt(),
        RegionShape::Sphere => request.pick_distance,
    }
}

/// Conservative slack for bounds computed from cached points (rounding in `q`, `w`).
#[inline]
fn bound_slack(centre: DVec3, distance: f64) -> f64 {
    1e-12 * (centre.abs().max_element() + 1.0) + 1e-9 * distance
}

impl Coherence {
    /// Forgets everything.
    pub(crate) fn reset(&mut self) {
        *self = Coherence::default();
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
        let h = request.pick_distance;
        let step = self.last_position.map(|p| p.distance(position));
        self.last_position = Some(position);
        let estimate = self.step_estimate.unwrap_or(h * 0.25).max(h * 1e-3);

        if self.usable(snapshot, request, position, scratch) {
            *cache_hits += 1;
            if let Some(step) = step {
                self.step_estimate = Some(0.7 * estimate + 0.3 * step.max(h * 1e-3));
            }
            return Ok(self.cached_pick(snapshot, request, position, scratch));
        }

        let teleport = step.is_some_and(|s| s > TELEPORT_STEPS * estimate);
        if teleport {
            // A jump: answer fresh, rebuild once the cursor settles.
            self.state = None;
            return pick(snapshot, request, position, scratch);
        }
        if let Some(step) = step {
            self.step_estimate = Some(0.7 * estimate + 0.3 * step.max(h * 1e-3));
        }
        let skin = (SKIN_STEPS * self.step_estimate.unwrap_or(estimate))
            .clamp(h / 16.0, 2.0 * h)
            .max(1e-12);
        self.build(snapshot, request, position, skin, scratch);
        Ok(self.cached_pick(snapshot, request, position, scratch))
    }

    /// Whether the cache answers a pick at `position` on `snapshot`.
    fn usable(
        &mut self,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
    ) -> bool {
        let Some(state) = &self.state else {
            return false;
        };
        if state.request != *request || state.centre.distance(position) > state.skin {
            return false;
        }
        let address = snapshot as *const Snapshot as usize;
        if state.snapshot_address == address && state.commit == snapshot.commit_number() {
            return true;
        }
        // A new snapshot: still valid if the objects around the cache are unchanged.
        let ball = ball_request(request, state.ball);
        let frame = QueryFrame::new(&ball, state.centre);
        candidate_objects(snapshot, &ball, &frame, scratch);
        let mut now: Vec<CachedObject> = scratch
            .objects
            .iter()
            .filter_map(|&(_, slot)| {
                snapshot.slot(slot).map(|o| CachedObject {
                    slot,
                    id: o.id(),
                    revision: o.revision(),
                })
            })
            .collect();
        now.sort_unstable_by_key(|o| o.slot);
        let state = self.state.as_mut().expect("checked above");
        if now == state.objects {
            state.snapshot_address = address;
            state.commit = snapshot.commit_number();
            true
        } else {
            self.state = None;
            false
        }
    }

    /// Gathers the entries around `centre` (exact evaluations, counted).
    fn build(
        &mut self,
        snapshot: &Snapshot,
        request: &PickRequest,
        centre: DVec3,
        skin: f64,
        scratch: &mut QueryScratch,
    ) {
        let h = request.pick_distance;
        let reach = circumradius(request) + skin;
        let ball = ball_request(request, reach);
        let frame = QueryFrame::new(&ball, centre);
        candidate_objects(snapshot, &ball, &frame, scratch);
        let mut slots: Vec<u32> = scratch.objects.iter().map(|o| o.1).collect();
        slots.sort_unstable();
        let objects: Vec<CachedObject> = slots
            .iter()
            .filter_map(|&slot| {
                snapshot.slot(slot).map(|o| CachedObject {
                    slot,
                    id: o.id(),
                    revision: o.revision(),
                })
            })
            .collect();
        let frames: Vec<ObjectFrame<'_>> = objects
            .iter()
            .map(|o| ObjectFrame::new(snapshot.slot(o.slot).expect("live"), &frame))
            .collect();
        let mut entries: [Vec<Entry>; 3] = Default::default();
        // Kinds gathered together share one "nearest so far" (nearest priority), or go one at
        // a time (topology priority), stopping at a kind whose nearest is certain to win.
        let groups: Vec<Vec<EntityKind>> = match request.priority {
            Priority::Topology => KINDS
                .iter()
                .filter(|k| request.filter.contains(**k))
                .map(|k| vec![*k])
                .collect(),
            Priority::Nearest => vec![
                KINDS
                    .iter()
                    .copied()
                    .filter(|k| request.filter.contains(*k))
                    .collect(),
            ],
        };
        // The skin may shrink below the motion-based one: when a kind's nearest entity lies
        // within h, a skin of at most `h − nearest` keeps it certainly inside the region, so
        // only entities within `nearest + 2·skin` can win — a far smaller set to keep.
        let mut skin = skin;
        let radii = |nearest: f64, skin: f64| -> (f64, f64) {
            if nearest < h {
                let s = skin.min(h - nearest).max(h * 1e-9);
                ((nearest + 2.0 * s).min(circumradius(request) + s), s)
            } else {
                (circumradius(request) + skin, skin)
            }
        };
        for group in groups {
            let mut nearest = f64::INFINITY;
            let mut found: Vec<Entry> = Vec::new();
            for (index, object) in frames.iter().enumerate() {
                for &kind in &group {
                    let Some(tree) = object.instance.mesh.trees.tree(kind) else {
                        continue;
                    };
                    let r = radii(nearest, skin).0;
                    let mut key = r * r * (1.0 + 1e-9) + f64::MIN_POSITIVE;
                    crate::bvh::traverse(
                        tree,
                        &mut key,
                        &mut scratch.counters,
                        |lo, hi| object.distance_bound(lo, hi),
                        |first, count, key| {
                            for i in first..first + count {
                                let Some(hit) = object.primitive(&frame, kind, i, *key, false)
                                else {
                                    continue;
                                };
                                let direction = if hit.distance > 0.0 {
                                    (centre - hit.point) / hit.distance
                                } else {
                                    DVec3::ZERO
                                };
                                let (bounds_min, bounds_max) =
                                    object.primitive_world_bounds(kind, i);
                                found.push(Entry {
                                    reference_distance: hit.distance,
                                    point: hit.point,
                                    direction,
                                    bounds_min,
                                    bounds_max,
                                    kind,
                                    object: index as u32,
                                    primitive: i as u32,
                                });
                                if hit.distance < nearest {
                                    nearest = hit.distance;
                                    let r = radii(nearest, skin).0;
                                    *key = r * r * (1.0 + 1e-9) + f64::MIN_POSITIVE;
                                }
                            }
                        },
                    );
                }
            }
            let (r, s) = radii(nearest, skin);
            skin = s;
            let r = r * (1.0 + 1e-9);
            found.retain(|e| e.reference_distance <= r);
            for e in found {
                entries[kind_index(e.kind)].push(e);
            }
            if request.priority == Priority::Topology && nearest < h {
                break; // this kind always has a candidate in the region: lower kinds never win
            }
        }
        for list in &mut entries {
            list.sort_unstable_by(|a, b| a.reference_distance.total_cmp(&b.reference_distance));
        }
        self.state = Some(CacheState {
            snapshot_address: snapshot as *const Snapshot as usize,
            commit: snapshot.commit_number(),
            request: *request,
            centre,
            skin,
            ball: reach,
            objects,
            entries,
        });
    }

    /// The pick from the entries alone.
    fn cached_pick(
        &mut self,
        snapshot: &Snapshot,
        request: &PickRequest,
        position: DVec3,
        scratch: &mut QueryScratch,
    ) -> Option<Hit> {
        let state = self.state.as_mut().expect("cache built");
        let CacheState {
            objects,
            entries,
            centre,
            ..
        } = state;
        let centre = *centre;
        let frame = QueryFrame::new(request, position);
        let moved = centre.distance(position);
        let h = request.pick_distance;
        let r_region = circumradius(request);
        let mut frames = FrameStore::new(objects.len(), &mut self.frames);
        let groups: &[&[usize]] = match request.priority {
            Priority::Topology => &[&[0], &[1], &[2]],
            Priority::Nearest => &[&[0, 1, 2]],
        };
        let mut best: Option<(Hit, u32, u32)> = None;
        for group in groups {
            for &k in group.iter() {
                let kind = KINDS[k];
                if !request.filter.contains(kind) {
                    continue;
                }
                for entry in entries[k].iter_mut() {
                    let best_distance = best.as_ref().map_or(f64::INFINITY, |b| b.0.distance);
                    let slack = bound_slack(centre, entry.reference_distance);
                    let lipschitz = entry.reference_distance - moved - slack;
                    if lipschitz > r_region || lipschitz > best_distance {
                        break; // sorted: every later entry is at least as far
                    }
                    let convex = entry.direction.dot(position - entry.point) - slack;
                    if convex > r_region || convex > best_distance {
                        continue;
                    }
                    if !crate::bvh::boxes_overlap(
                        entry.bounds_min,
                        entry.bounds_max,
                        frame.world_min,
                        frame.world_max,
                    ) {
                        continue; // cannot meet the region
                    }
                    let object = frames.get(entry.object, snapshot, objects, &frame);
                    scratch.counters.exact_tests += 1;
                    let Some(hit) = object.primitive(
                        &frame,
                        kind,
                        entry.primitive as usize,
                        f64::INFINITY,
                        false,
                    ) else {
                        continue;
                    };
                    entry.point = hit.point;
                    entry.direction = if hit.distance > 0.0 {
                        (position - hit.point) / hit.distance
                    } else {
                        DVec3::ZERO
                    };
                    // Within h it meets either region; beyond, only a cube corner can reach it.
                    let meets = hit.distance <= h
                        || (request.shape == RegionShape::Cube
                            && object
                                .primitive(
                                    &frame,
                                    kind,
                                    entry.primitive as usize,
                                    f64::INFINITY,
                                    true,
                                )
                                .is_some());
                    if !meets {
                        continue;
                    }
                    let better = match &best {
                        None => true,
                        Some(b) => compare_hits(request.priority, &hit, &b.0) == Ordering::Less,
                    };
                    if better {
                        best = Some((hit, entry.object, entry.primitive));
                    }
                }
            }
            if best.is_some() {
                break;
            }
        }
        if let Some((mut hit, object, primitive)) = best {
            if hit.kind == EntityKind::Face {
                hit.normal = frames
                    .get(object, snapshot, objects, &frame)
                    .world_normal(primitive as usize);
            }
            return Some(hit);
        }
        if request.filter.contains(EntityKind::Interior) {
            // Inside checks are not cached: run the fresh procedure (it finds no entity either).
            return pick(snapshot, request, position, scratch).ok().flatten();
        }
        None
    }
}

/// Object frames built on demand during one cached pick, without allocating for the usual
/// handful of objects.
struct FrameStore<'s, 'i> {
    index: &'i mut Vec<Option<usize>>,
    inline: [Option<ObjectFrame<'s>>; 8],
    inline_len: usize,
    spill: Vec<ObjectFrame<'s>>,
}

impl<'s, 'i> FrameStore<'s, 'i> {
    fn new(objects: usize, index: &'i mut Vec<Option<usize>>) -> Self {
        index.clear();
        index.resize(objects, None);
        Self {
            index,
            inline: [None; 8],
            inline_len: 0,
            spill: Vec::new(),
        }
    }

    fn get(
        &mut self,
        object: u32,
        snapshot: &'s Snapshot,
        objects: &[CachedObject],
        frame: &QueryFrame,
    ) -> &ObjectFrame<'s> {
        let i = match self.index[object as usize] {
            Some(i) => i,
            None => {
                let instance = snapshot
                    .slot(objects[object as usize].slot)
                    .expect("validated object");
                let built = ObjectFrame::new(instance, frame);
                let i = self.inline_len + self.spill.len();
                if self.inline_len < self.inline.len() {
                    self.inline[self.inline_len] = Some(built);
                    self.inline_len += 1;
                } else {
                    self.spill.push(built);
                }
                self.index[object as usize] = Some(i);
                i
            }
        };
        if i < self.inline.len() {
            self.inline[i].as_ref().expect("stored above")
        } else {
            &self.spill[i - self.inline.len()]
        }
    }
}

/// A request whose region is the ball of radius `radius`: used to find the objects around the
/// cache centre.
fn ball_request(request: &PickRequest, radius: f64) -> PickRequest {
    PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: radius,
        ..*request
    }
}
