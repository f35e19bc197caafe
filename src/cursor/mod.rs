//! Cursors: per-cursor pick settings, scratch buffers and statistics.
//!
//! A cursor is what a user moves: a mouse, a VR hand, a haptic stylus. Each keeps its own
//! settings and buffers, so several cursors can pick the same snapshot from several threads
//! (one thread per cursor at a time).

use glam::DVec3;

use crate::error::Result;
use crate::query::{self, Hit, PickRequest, QueryScratch, Ray};
use crate::scene::Snapshot;

/// Counters of one cursor's work since creation or the last [`Cursor::reset`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CursorStats {
    /// Pick calls (point, ray and pick-all).
    pub picks: u64,
    /// Picks answered from the coherence cache without exact recomputation.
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
    pub(crate) scratch: QueryScratch,
    pub(crate) stats: CursorStats,
}

impl Cursor {
    /// A cursor with the given settings.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when the settings are invalid.
    pub fn new(request: PickRequest) -> Result<Self> {
        request.validate()?;
        Ok(Self {
            request,
            scratch: QueryScratch::default(),
            stats: CursorStats::default(),
        })
    }

    /// The settings.
    pub fn request(&self) -> &PickRequest {
        &self.request
    }

    /// Replaces the settings; on error the old ones stay.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when the settings are invalid.
    pub fn set_request(&mut self, request: PickRequest) -> Result<()> {
        request.validate()?;
        self.request = request;
        Ok(())
    }

    /// Statistics since creation or the last reset.
    pub fn stats(&self) -> CursorStats {
        self.stats
    }

    /// Clears statistics and any cached state.
    pub fn reset(&mut self) {
        self.stats = CursorStats::default();
        self.scratch.counters = Default::default();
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
        let result = query::pick(snapshot, &self.request, position, &mut self.scratch);
        self.account();
        result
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
        let result = query::pick_ray(snapshot, &self.request, ray, &mut self.scratch);
        self.account();
        result
    }
}
