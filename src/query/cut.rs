//! Tree walks that start near the cursor instead of at the root.
//!
//! A search of one kind in one object walks that kind's tree from its root down to the
//! region. A cursor that moves a little goes down through the same upper nodes at every pick,
//! and on a large mesh those are a good part of the walk. A [`TreeCut`] keeps, for one object
//! and kind, the subtrees of a cut of the tree that come within `reach` of the position
//! `centre` where it was taken ([`crate::bvh::WideTree::cut_near`]). At a cursor `δ` from the
//! centre, everything within `reach − δ` of the cursor lies in those subtrees, so a search
//! that only needs what lies within `limit` of the cursor (the region's circumradius, or the
//! distance of the best candidate so far, whichever is less) may walk from them instead of
//! from the root whenever `limit + δ ≤ reach`. It then finds exactly what the walk from the
//! root finds: the subtrees hold every primitive that could meet the region and beat the best,
//! and the same node and leaf tests run below them.

use std::cell::Cell;

use glam::DVec3;

use crate::bvh::{TraversalCounters, TreeCutBoxes};
use crate::query::{EntityKind, ObjectFrame, QueryFrame};
use crate::scene::ObjectId;

/// A cut of one object's tree of one kind near `centre` (see the module docs).
#[derive(Clone, Debug, Default)]
pub(crate) struct TreeCut {
    live: bool,
    kind: Option<EntityKind>,
    slot: u32,
    object: Option<ObjectId>,
    /// The object's revision when the cut was taken: a moved or replaced object drops it.
    revision: u64,
    centre: DVec3,
    /// World distance from `centre` within which every primitive lies in `subtrees`.
    reach: f64,
    subtrees: TreeCutBoxes,
    /// Searches that started from the cut since it was taken.
    uses: Cell<u32>,
}

impl TreeCut {
    /// Whether the cut is live (for any kind and object).
    pub(crate) fn is_live(&self) -> bool {
        self.live
    }

    /// Searches that started from the cut since it was taken.
    pub(crate) fn uses(&self) -> u32 {
        self.uses.get()
    }

    /// Forgets the cut, keeping its storage.
    pub(crate) fn drop_cut(&mut self) {
        self.live = false;
    }

    /// Whether the cut is live and of `kind`'s tree.
    #[inline]
    pub(crate) fn serves(&self, kind: EntityKind) -> bool {
        self.live && self.kind == Some(kind)
    }

    /// The subtrees to walk from for a search of `kind` in `object` (at `slot`) at `frame`
    /// that needs only what lies within `limit` (world units) of the cursor, or `None` when
    /// the cut is not for that object and kind or does not reach that far ([`Self::covers`]).
    /// Counts the search as a use of the cut.
    #[inline]
    pub(crate) fn start_for(
        &self,
        object: &ObjectFrame<'_>,
        slot: u32,
        kind: EntityKind,
        frame: &QueryFrame,
        limit: f64,
    ) -> Option<&TreeCutBoxes> {
        if !self.covers(object, slot, kind, frame, limit) {
            return None;
        }
        self.uses.set(self.uses.get().saturating_add(1));
        Some(&self.subtrees)
    }

    /// Whether the cut is live, of `kind`'s tree in `object` (at `slot`, unchanged since the
    /// cut was taken), and holds everything within `limit` (world units) of the cursor of
    /// `frame`.
    #[inline]
    pub(crate) fn covers(
        &self,
        object: &ObjectFrame<'_>,
        slot: u32,
        kind: EntityKind,
        frame: &QueryFrame,
        limit: f64,
    ) -> bool {
        let same = self.live
            && self.slot == slot
            && self.kind == Some(kind)
            && self.object == Some(object.instance.id())
            && self.revision == object.instance.revision();
        if !same {
            return false;
        }
        let position = frame.position;
        // Far above the rounding of the distances involved, which scales with the largest
        // coordinate.
        let slack = 1e-9
            * (self.reach
                + self.centre.abs().max_element()
                + position.abs().max_element()
                + limit.min(f64::MAX));
        limit * (1.0 + 1e-9) + self.centre.distance(position) + slack <= self.reach
    }

    /// Takes a cut of `object`'s tree of `kind` at the cursor of `frame`, holding everything
    /// within `reach` (world units) of it; its subtrees are leaves (of any width) or nodes no
    /// wider than `width` times the reach (in local units). Counts its box tests in
    /// `counters`. A cut that [`crate::bvh::WideTree::cut_near`] refuses (more than
    /// [`crate::bvh::CUT_MAX`] subtrees) is not kept: the cut is then not live.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn take(
        &mut self,
        object: &ObjectFrame<'_>,
        slot: u32,
        kind: EntityKind,
        frame: &QueryFrame,
        reach: f64,
        width: f64,
        counters: &mut TraversalCounters,
    ) {
        self.live = false;
        let Some(tree) = object.instance.mesh.trees.tree(kind) else {
            return;
        };
        let scale = object.scale_sq.sqrt();
        if !(reach.is_finite() && scale > 0.0) {
            return;
        }
        let max_extent = (width * reach / scale) as f32;
        if !tree.cut_near(
            object.local_position,
            object.scale_sq,
            reach * reach,
            max_extent,
            counters,
            &mut self.subtrees,
        ) {
            return;
        }
        *self = TreeCut {
            live: true,
            kind: Some(kind),
            slot,
            object: Some(object.instance.id()),
            revision: object.instance.revision(),
            centre: frame.position,
            reach,
            subtrees: std::mem::take(&mut self.subtrees),
            uses: Cell::new(0),
        };
    }
}
