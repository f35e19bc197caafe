//! Cursors: per-cursor pick settings, scratch buffers and statistics.
//!
//! A cursor is what a user moves: a mouse, a VR hand, a haptic stylus. Each keeps its own
//! settings and buffers, so several cursors can pick the same snapshot from several threads
//! (one thread per cursor at a time).
//!
//! Each cursor also keeps a coherence cache (see [`coherence`](self) module docs in
//! `coherence.rs`): picks along a moving cursor reuse the entities found near the previous
//! position, with results identical to fresh picks.

mod coherence;

use glam::DVec3;

use crate::error::{Error, Result};
use crate::query::{self, EntityKind, Hit, PickRequest, QueryScratch, Ray, RegionShape};
use crate::scene::Snapshot;

use coherence::Coherence;

/// Per-cursor behaviour beyond the pick settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CursorOptions {
    /// Use the coherence cache (default on). Results are identical either way.
    pub coherence: bool,
    /// Hysteresis ("stickiness") factor `k`; 0 turns it off (the default), otherwise `k ≥ 1`.
    ///
    /// The rule, exactly: let `P` be the hit this cursor returned last and `W` the winner of
    /// the new pick. If `W` is `P`'s entity, or `W`'s kind has higher priority than `P`'s
    /// (vertex > edge > face > interior), `W` is returned. Otherwise, if `P`'s entity (same
    /// object, kind and element, not an interior hit) is still within distance `k × pick
    /// distance` of the cursor and still passes the filter and mask, `P`'s entity is returned,
    /// recomputed at the new position (nearest point, distance). Otherwise `W` is returned
    /// (possibly none).
    pub stickiness: f64,
}

impl Default for CursorOptions {
    fn default() -> Self {
        Self {
            coherence: true,
            stickiness: 0.0,
        }
    }
}

impl CursorOptions {
    fn validate(&self) -> Result<()> {
        let k = self.stickiness;
        if !(k == 0.0 || (k.is_finite() && k >= 1.0)) {
            return Err(Error::invalid(format!(
                "stickiness = {k} must be 0 (off) or a finite factor >= 1"
            )));
        }
        Ok(())
    }
}

/// Counters of one cursor's work since creation or the last [`Cursor::reset`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CursorStats {
    /// Pick calls (point, ray and pick-all).
    pub picks: u64,
    /// Picks in which the coherence cache answered at least one entity kind without a tree
    /// search (from a neutral zone: its listed primitives only, or nothing), and snaps whose
    /// search around the cursor the snap neutral zone skipped.
    pub cache_hits: u64,
    /// Exact primitive computations (closest point, overlap, ray–triangle): the paper's
    /// "nearest-point calculations".
    pub exact_computations: u64,
    /// Tree nodes whose boxes were tested.
    pub nodes_visited: u64,
}

/// A cursor: pick settings plus reusable buffers and statistics.
#[derive(Debug)]
pub struct Cursor {
    pub(crate) request: PickRequest,
    pub(crate) options: CursorOptions,
    pub(crate) scratch: QueryScratch,
    pub(crate) stats: CursorStats,
    coherence: Coherence,
    /// The last hit returned, for stickiness.
    last_hit: Option<Hit>,
    all_hits: Vec<Hit>,
}

impl Cursor {
    /// A cursor with the given settings.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when the settings are invalid.
    pub fn new(request: PickRequest) -> Result<Self> {
        Self::with_options(request, CursorOptions::default())
    }

    /// A cursor with settings and options.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when the settings or options are invalid.
    pub fn with_options(request: PickRequest, options: CursorOptions) -> Result<Self> {
        request.validate()?;
        options.validate()?;
        Ok(Self {
            request,
            options,
            scratch: QueryScratch::default(),
            stats: CursorStats::default(),
            coherence: Coherence::default(),
            last_hit: None,
            all_hits: Vec::new(),
        })
    }

    /// The options.
    pub fn options(&self) -> &CursorOptions {
        &self.options
    }

    /// Replaces the options; on error the old ones stay. Clears the cache and the sticky hit.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when the options are invalid.
    pub fn set_options(&mut self, options: CursorOptions) -> Result<()> {
        options.validate()?;
        self.options = options;
        self.coherence.reset();
        self.last_hit = None;
        Ok(())
    }

    /// The settings.
    pub fn request(&self) -> &PickRequest {
        &self.request
    }

    /// Replaces the settings; on error the old ones stay. Clears the sticky hit, and the
    /// coherence cache when the settings differ from the current ones.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when the settings are invalid.
    pub fn set_request(&mut self, request: PickRequest) -> Result<()> {
        request.validate()?;
        if request != self.request {
            self.coherence.reset();
        }
        self.request = request;
        self.last_hit = None;
        Ok(())
    }

    /// Statistics since creation or the last reset.
    pub fn stats(&self) -> CursorStats {
        self.stats
    }

    /// Clears the statistics only (the cache stays warm).
    pub fn reset_stats(&mut self) {
        self.stats = CursorStats::default();
        self.scratch.counters = Default::default();
    }

    /// Clears statistics, the coherence cache and the sticky hit.
    pub fn reset(&mut self) {
        self.stats = CursorStats::default();
        self.scratch.counters = Default::default();
        self.coherence.reset();
        self.last_hit = None;
    }

    fn account(&mut self) {
        self.stats.picks += 1;
        self.stats.exact_computations += std::mem::take(&mut self.scratch.counters.exact_tests);
        self.stats.nodes_visited += std::mem::take(&mut self.scratch.counters.nodes_visited);
    }

    /// Picks around a world-space position. See [`query::pick`].
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a non-finite position.
    pub fn pick(&mut self, snapshot: &Snapshot, position: DVec3) -> Result<Option<Hit>> {
        let result = self.pick_unaccounted(snapshot, position);
        self.account();
        result
    }

    fn pick_unaccounted(&mut self, snapshot: &Snapshot, position: DVec3) -> Result<Option<Hit>> {
        self.pick_near_face(snapshot, position, None)
    }

    /// A pick at `position` with a face known to lie there (the triangle a ray met), which
    /// starts the face search.
    fn pick_near_face(
        &mut self,
        snapshot: &Snapshot,
        position: DVec3,
        known_face: Option<(u32, u32)>,
    ) -> Result<Option<Hit>> {
        let winner = if self.options.coherence {
            self.coherence.pick(
                snapshot,
                &self.request,
                position,
                known_face,
                &mut self.scratch,
                &mut self.stats.cache_hits,
            )?
        } else {
            query::pick_near_face(
                snapshot,
                &self.request,
                position,
                &mut self.scratch,
                known_face,
            )?
        };
        // Nothing picked and nothing to stick to (a cursor hovering in empty space): the
        // answer and the last hit are both none, without moving a hit through the
        // stickiness rule.
        if winner.is_none() && self.last_hit.is_none() {
            return Ok(None);
        }
        let hit = self.apply_stickiness(snapshot, position, winner)?;
        self.last_hit = hit;
        Ok(hit)
    }

    /// The hysteresis rule of [`CursorOptions::stickiness`].
    fn apply_stickiness(
        &mut self,
        snapshot: &Snapshot,
        position: DVec3,
        winner: Option<Hit>,
    ) -> Result<Option<Hit>> {
        let k = self.options.stickiness;
        let Some(previous) = self.last_hit else {
            return Ok(winner);
        };
        if k == 0.0
            || previous.kind == EntityKind::Interior
            || !self.request.filter.contains(previous.kind)
        {
            return Ok(winner);
        }
        if let Some(w) = winner {
            if (w.object, w.kind, w.element) == (previous.object, previous.kind, previous.element)
                || w.kind < previous.kind
            {
                return Ok(winner);
            }
        }
        Ok(sticky_entity(
            snapshot,
            &self.request,
            &previous,
            position,
            k,
            &mut self.scratch,
            &mut self.all_hits,
        )?
        .or(winner))
    }

    /// Every candidate around a position, in ranking order. See [`query::pick_all`].
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a non-finite position.
    pub fn pick_all(
        &mut self,
        snapshot: &Snapshot,
        position: DVec3,
        out: &mut Vec<Hit>,
    ) -> Result<()> {
        let result = query::pick_all(snapshot, &self.request, position, &mut self.scratch, out);
        self.account();
        result
    }

    /// Ray pick (desktop mode). See [`query::pick_ray`].
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for an invalid ray.
    pub fn pick_ray(&mut self, snapshot: &Snapshot, ray: &Ray) -> Result<Option<Hit>> {
        let result = self.pick_ray_unaccounted(snapshot, ray);
        self.account();
        result
    }

    /// Raycast with the cursor's object mask: the first surface the ray meets, no pick
    /// region. See [`query::raycast`]. Counts as a pick in the statistics; it does not touch
    /// the cursor's cache or its last hit (hysteresis).
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for an invalid ray.
    pub fn raycast(&mut self, snapshot: &Snapshot, ray: &Ray) -> Result<Option<Hit>> {
        let result = query::raycast(snapshot, ray, self.request.object_mask, &mut self.scratch);
        self.account();
        result
    }

    fn pick_ray_unaccounted(&mut self, snapshot: &Snapshot, ray: &Ray) -> Result<Option<Hit>> {
        ray.validate()?;
        self.request.validate()?;
        // The surface hit is found fresh; the pick at the hit point goes through the cache,
        // which a coherent mouse path keeps warm.
        let hit = match query::ray::surface_point(
            snapshot,
            ray,
            self.request.object_mask,
            &mut self.scratch.counters,
        ) {
            Some((position, surface)) => {
                let found = self.pick_near_face(
                    snapshot,
                    position,
                    Some((surface.slot, surface.primitive)),
                )?;
                query::ray::or_hit_face(snapshot, &self.request, &surface, position, found)
            }
            None => query::ray::near_ray(snapshot, &self.request, ray, &mut self.scratch.counters),
        };
        self.last_hit = hit;
        Ok(hit)
    }
}

/// `previous`'s entity recomputed at `position`, if it is within `k × pick distance`.
fn sticky_entity(
    snapshot: &Snapshot,
    request: &PickRequest,
    previous: &Hit,
    position: DVec3,
    k: f64,
    scratch: &mut QueryScratch,
    all: &mut Vec<Hit>,
) -> Result<Option<Hit>> {
    let reach = PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: k * request.pick_distance,
        filter: previous.kind.flag(),
        ..*request
    };
    query::pick_all(snapshot, &reach, position, scratch, all)?;
    Ok(all
        .iter()
        .find(|h| {
            (h.object, h.kind, h.element) == (previous.object, previous.kind, previous.element)
        })
        .copied())
}
