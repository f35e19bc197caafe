//! The snap context: per-mesh feature caches, caller data (special points, exact circles) and
//! the state that carries from one snap call to the next (hover history, previous winner).

use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Weak};

use glam::DVec3;

use super::SnapIdentity;
use super::features::MeshFeatures;
use super::gather::Gathered;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::{MeshId, ObjectId, ObjectInstance, Snapshot};

/// How many recently hovered straight edges extension and parallel snaps remember (as
/// FreeCAD's `lastObj`).
///
/// cbindgen:ignore
pub const HOVER_HISTORY: usize = 8;

/// Exact circle data for one edge of a mesh, from a B-rep: replaces the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeCircle {
    /// Edge (polyline) index in the mesh.
    pub edge: u32,
    /// Centre, in the mesh's input coordinates (as passed to `add_mesh`).
    pub centre: DVec3,
    /// Normal of the circle's plane (any non-zero length).
    pub normal: DVec3,
    /// Radius (> 0).
    pub radius: f64,
}

/// Caller-supplied snap points per object (a wall's base point, a socket), in the mesh's input
/// coordinates, so they move with the object.
///
/// Lookup is per object: the points of objects whose points' box (moved with the object)
/// comes within the tolerance are tested, so the cost grows with the number of objects that
/// have special points, not with the number of points.
#[derive(Clone, Debug, Default)]
pub struct SnapPoints {
    points: HashMap<ObjectId, ObjectPoints>,
    /// Bumped by every change (the snap neutral zone depends on the points).
    revision: u64,
}

#[derive(Clone, Debug)]
pub(crate) struct ObjectPoints {
    pub points: Vec<DVec3>,
    pub min: DVec3,
    pub max: DVec3,
}

impl SnapPoints {
    /// Sets (replaces) the special points of an object; an empty slice removes them.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a non-finite or too large coordinate.
    pub fn set(&mut self, object: ObjectId, points: &[DVec3]) -> Result<()> {
        for (i, p) in points.iter().enumerate() {
            if !p.is_finite() || p.abs().max_element() > crate::scene::MAX_POSITION {
                return Err(Error::invalid(format!(
                    "set_special_points: points[{i}] = ({}, {}, {}) is not finite or too large",
                    p.x, p.y, p.z
                )));
            }
        }
        self.revision += 1;
        if points.is_empty() {
            self.points.remove(&object);
            return Ok(());
        }
        let min = points.iter().fold(DVec3::INFINITY, |m, p| m.min(*p));
        let max = points.iter().fold(DVec3::NEG_INFINITY, |m, p| m.max(*p));
        self.points.insert(
            object,
            ObjectPoints {
                points: points.to_vec(),
                min,
                max,
            },
        );
        Ok(())
    }

    /// The special points of an object.
    pub fn get(&self, object: ObjectId) -> &[DVec3] {
        self.points.get(&object).map_or(&[], |p| &p.points)
    }

    /// Removes every point.
    pub fn clear(&mut self) {
        self.revision += 1;
        self.points.clear();
    }

    pub(crate) fn revision(&self) -> u64 {
        self.revision
    }

    /// Objects with special points and their points, in object id order.
    pub(crate) fn sorted(&self) -> Vec<(ObjectId, &ObjectPoints)> {
        let mut v: Vec<_> = self.points.iter().map(|(k, v)| (*k, v)).collect();
        v.sort_unstable_by_key(|e| e.0);
        v
    }
}

#[derive(Clone)]
struct CacheEntry {
    mesh: Weak<Mesh>,
    features: Arc<MeshFeatures>,
}

/// State and caches for snapping with one cursor. Create one per cursor and pass it to every
/// snap call; it is cheap to create, and fills its caches as meshes are met.
pub struct SnapContext {
    /// Special points per object ([`super::SnapMode::Special`]).
    pub special_points: SnapPoints,
    /// Relative tolerance of the circle fit: a polyline is an arc when every point lies within
    /// `circle_fit_tolerance × radius` of the fitted circle (and the arc is planar, turns one
    /// way, with segments of at most 50°). Default 1e-3. Changing it clears the caches on the
    /// next call.
    pub circle_fit_tolerance: f64,
    fit_tolerance_used: f64,
    exact_circles: HashMap<MeshId, Vec<EdgeCircle>>,
    cache: HashMap<(usize, MeshId), CacheEntry>,
    /// The entry last looked up (most snaps meet one or two meshes): spares the hashing.
    last: Option<((usize, MeshId), CacheEntry)>,
    history: VecDeque<(ObjectId, u32)>,
    last_winner: Option<SnapIdentity>,
    pub(crate) gathered: Gathered,
    pub(crate) candidates: Vec<super::SnapCandidate>,
    pub(crate) scratch: super::candidates::Scratch,
    pub(crate) ray_found: Vec<super::SnapCandidate>,
    /// Use the snap neutral zone (the coherence cache for snapping; default on). Results are
    /// identical either way; see [`SnapContext::neutral_zone_hits`]. [`crate::Cursor`]'s snap
    /// methods use it only when the cursor's [`crate::CursorOptions::coherence`] is on too.
    pub coherence: bool,
    pub(crate) zone: super::zone::ZoneState,
    pub(crate) kept: super::kept::KeptGather,
    /// Bumped when exact circle data changes (the features, and so the neutral zone).
    feature_revision: u64,
    /// Objects whose features reach outside their boxes, for the snapshot it was made for.
    feature_reach: FeatureReach,
    /// Per mesh (and fit tolerance), the box of its features beyond the mesh's own box.
    overhangs: HashMap<(usize, MeshId, u64), OverhangEntry>,
}

/// A mesh (held weakly, so its address is not reused while the entry lives) and the box of its
/// features beyond its own box.
type OverhangEntry = (Weak<Mesh>, Option<(DVec3, DVec3)>);

/// The objects of a snapshot whose snap features reach outside the object's own box (see
/// [`super::features::circle_overhang`]), each with the world box of those features: searches
/// that find objects near the cursor through the object tree add those whose feature box is
/// near.
#[derive(Debug, Default)]
pub(crate) struct FeatureReach {
    /// (scene, commit, feature revision, fit tolerance bits) it was made for.
    key: Option<(u64, u64, u64, u64)>,
    pub boxes: Vec<(u32, DVec3, DVec3)>,
}

impl std::fmt::Debug for SnapContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SnapContext")
            .field("cached_meshes", &self.cache.len())
            .field("history", &self.history)
            .field("last_winner", &self.last_winner)
            .finish()
    }
}

impl Default for SnapContext {
    fn default() -> Self {
        Self::new()
    }
}

impl SnapContext {
    /// An empty context.
    pub fn new() -> Self {
        Self {
            special_points: SnapPoints::default(),
            circle_fit_tolerance: 1e-3,
            fit_tolerance_used: 1e-3,
            exact_circles: HashMap::new(),
            cache: HashMap::new(),
            last: None,
            history: VecDeque::new(),
            last_winner: None,
            gathered: Gathered::default(),
            candidates: Vec::new(),
            scratch: super::candidates::Scratch::default(),
            ray_found: Vec::new(),
            coherence: true,
            zone: super::zone::ZoneState::default(),
            kept: super::kept::KeptGather::default(),
            feature_revision: 0,
            feature_reach: FeatureReach::default(),
            overhangs: HashMap::new(),
        }
    }

    /// Sets exact circle data for edges of a mesh (replacing earlier data for that mesh);
    /// those edges skip the fit. An empty slice removes the data.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a non-finite centre, a zero normal or a
    /// non-positive radius.
    pub fn set_edge_circles(&mut self, mesh: MeshId, circles: &[EdgeCircle]) -> Result<()> {
        for (i, c) in circles.iter().enumerate() {
            let valid = c.centre.is_finite()
                && c.normal.is_finite()
                && c.normal.length().is_normal()
                && c.radius.is_finite()
                && c.radius > 0.0;
            if !valid {
                return Err(Error::invalid(format!(
                    "set_edge_circles: circles[{i}] (edge {}) needs a finite centre, a non-zero normal and a radius > 0",
                    c.edge
                )));
            }
        }
        if circles.is_empty() {
            self.exact_circles.remove(&mesh);
        } else {
            self.exact_circles.insert(mesh, circles.to_vec());
        }
        self.cache.retain(|k, _| k.1 != mesh);
        self.overhangs.retain(|k, _| k.1 != mesh);
        self.last = None;
        self.feature_revision += 1;
        Ok(())
    }

    /// The objects of `snapshot` whose features reach outside their boxes, with the world
    /// boxes of those features. Made once per commit (and circle data or fit tolerance); the
    /// circle fits of each mesh's edges run once per mesh for this context.
    pub(crate) fn feature_reach(&mut self, snapshot: &Snapshot) -> &[(u32, DVec3, DVec3)] {
        let key = (
            snapshot.scene_serial(),
            snapshot.commit_number(),
            self.feature_revision,
            self.circle_fit_tolerance.to_bits(),
        );
        if self.feature_reach.key != Some(key) {
            let mut boxes = std::mem::take(&mut self.feature_reach.boxes);
            boxes.clear();
            for (slot, instance) in snapshot.slots() {
                if let Some((lo, hi)) = self.overhang(instance) {
                    let (lo, hi) = crate::scene::box_to_world(&instance.to_world, lo, hi);
                    boxes.push((slot, lo, hi));
                }
            }
            self.feature_reach = FeatureReach {
                key: Some(key),
                boxes,
            };
        }
        &self.feature_reach.boxes
    }

    /// [`super::features::circle_overhang`] of the instance's mesh, cached.
    fn overhang(&mut self, instance: &ObjectInstance) -> Option<(DVec3, DVec3)> {
        let tolerance = self.circle_fit_tolerance;
        let key = (
            Arc::as_ptr(&instance.mesh) as usize,
            instance.mesh_id,
            tolerance.to_bits(),
        );
        // A weak reference keeps its allocation from being reused, so an entry whose pointer
        // is the live mesh's is that mesh's.
        if let Some((mesh, overhang)) = self.overhangs.get(&key) {
            if Weak::as_ptr(mesh) == Arc::as_ptr(&instance.mesh) {
                return *overhang;
            }
        }
        if self.overhangs.len() >= 256 {
            self.overhangs.retain(|_, e| e.0.strong_count() > 0);
        }
        let exact = self
            .exact_circles
            .get(&instance.mesh_id)
            .map_or(&[][..], |v| v.as_slice());
        let overhang = super::features::circle_overhang(&instance.mesh, exact, tolerance);
        self.overhangs
            .insert(key, (Arc::downgrade(&instance.mesh), overhang));
        overhang
    }

    pub(crate) fn feature_revision(&self) -> u64 {
        self.feature_revision
    }

    /// Snaps (snap positions, for rays) whose search around the cursor the neutral zone
    /// skipped: after a snap found nothing from the geometry around the cursor, the distance
    /// to the nearest entity it could have found is measured, and while the cursor stays
    /// within that distance minus the tolerance, later snaps skip the search (grid, ortho,
    /// polar, extension, parallel and apparent intersections are still computed). Results
    /// are identical to uncached snaps.
    pub fn neutral_zone_hits(&self) -> u64 {
        self.zone.hits
    }

    /// Clearance measurements made for the neutral zone.
    pub fn neutral_zone_measurements(&self) -> u64 {
        self.zone.measurements
    }

    /// Forgets the hover history and the previous winner (call when a command starts).
    pub fn reset_state(&mut self) {
        self.history.clear();
        self.last_winner = None;
    }

    /// Drops the per-mesh caches, the neutral zone and the kept gather list (they are rebuilt
    /// on demand).
    pub fn clear_caches(&mut self) {
        self.cache.clear();
        self.last = None;
        self.zone.forget();
        self.kept.forget();
    }

    /// Number of meshes with cached snap features.
    pub fn cached_mesh_count(&self) -> usize {
        self.cache.len()
    }

    /// Recently hovered straight edges, most recent first.
    pub fn hover_history(&self) -> impl Iterator<Item = (ObjectId, u32)> + '_ {
        self.history.iter().copied()
    }

    pub(crate) fn last_winner(&self) -> Option<SnapIdentity> {
        self.last_winner
    }

    /// The snap features of an object's mesh, built on first use.
    pub(crate) fn features(&mut self, instance: &ObjectInstance) -> Arc<MeshFeatures> {
        if self.fit_tolerance_used != self.circle_fit_tolerance {
            self.cache.clear();
            self.last = None;
            self.fit_tolerance_used = self.circle_fit_tolerance;
        }
        let key = (Arc::as_ptr(&instance.mesh) as usize, instance.mesh_id);
        // A weak reference keeps its allocation from being reused, so an entry whose pointer
        // is the live mesh's is that mesh's.
        let current = |entry: &CacheEntry| Weak::as_ptr(&entry.mesh) == Arc::as_ptr(&instance.mesh);
        if let Some((k, entry)) = &self.last {
            if *k == key && current(entry) {
                return entry.features.clone();
            }
        }
        if let Some(entry) = self.cache.get(&key) {
            if current(entry) {
                self.last = Some((key, entry.clone()));
                return entry.features.clone();
            }
        }
        if self.cache.len() >= 64 {
            self.cache.retain(|_, e| e.mesh.strong_count() > 0);
        }
        let exact = self
            .exact_circles
            .get(&instance.mesh_id)
            .map_or(&[][..], |v| v.as_slice());
        let features = Arc::new(MeshFeatures::build(
            &instance.mesh,
            exact,
            self.circle_fit_tolerance,
        ));
        self.cache.insert(
            key,
            CacheEntry {
                mesh: Arc::downgrade(&instance.mesh),
                features: features.clone(),
            },
        );
        features
    }

    /// After a snap: the winner for hysteresis, and the hovered straight edges (nearest first)
    /// to the front of the history.
    pub(crate) fn remember(&mut self, winner: Option<SnapIdentity>, hovered: &[(ObjectId, u32)]) {
        self.last_winner = winner;
        for &e in hovered.iter().rev() {
            self.history.retain(|h| *h != e);
            self.history.push_front(e);
        }
        self.history.truncate(HOVER_HISTORY);
    }
}
