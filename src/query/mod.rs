//! The pick procedure: requests, hit records and the one ranking function.
//!
//! * [`pick()`]: the paper's procedure around a world-space point (a 3D cursor);
//! * [`pick_all`]: every candidate in ranking order (for UIs that cycle through overlaps);
//! * [`pick_ray`]: desktop mode, the cube placed where a camera ray first meets a surface.
//!
//! [`compare_hits`] is the single definition of priority and tie-breaking; the brute-force
//! oracle in [`crate::oracle`] uses it too, so the two can only disagree on geometry.

mod cut;
mod pick;
pub(crate) mod ray;

use std::cmp::Ordering;

use glam::{DQuat, DVec3};

use crate::error::{Error, Result};
use crate::scene::{MeshId, ObjectId};

pub(crate) use cut::TreeCut;
pub(crate) use pick::{
    Candidate, FrameCache, NearPrimitive, NearestQuery, ObjectFrame, QueryFrame,
    best_of_kinds_from, candidate_objects, clearance, face_candidate, finish, inside_directions,
    inside_objects, interior_hit, kind_passes, nearest_primitives, offer, pick_near_face,
    prune_key,
};
pub use pick::{QueryScratch, pick, pick_all};
pub(crate) use ray::ray_frame;
pub use ray::{pick_ray, raycast};

/// "No index": the triangle of a non-face hit, the element of an interior hit without one.
///
/// cbindgen:ignore
pub const NO_INDEX: u32 = u32::MAX;

/// The kind of a picked entity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u32)]
pub enum EntityKind {
    /// A vertex (a corner, an edge end point, a point of a point cloud).
    Vertex = 1,
    /// An edge (a polyline: a B-rep edge, a feature edge, a wire).
    Edge = 2,
    /// A face (one or more triangles).
    Face = 3,
    /// The inside of a closed object that the region does not touch the surface of.
    Interior = 4,
}

impl EntityKind {
    /// The kind's flag in an [`EntityFilter`].
    pub fn flag(self) -> EntityFilter {
        match self {
            EntityKind::Vertex => EntityFilter::VERTEX,
            EntityKind::Edge => EntityFilter::EDGE,
            EntityKind::Face => EntityFilter::FACE,
            EntityKind::Interior => EntityFilter::INTERIOR,
        }
    }
}

/// A set of entity kinds: the pick filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EntityFilter(u32);

impl EntityFilter {
    /// Vertices.
    ///
    /// cbindgen:ignore
    pub const VERTEX: Self = Self(1);
    /// Edges.
    ///
    /// cbindgen:ignore
    pub const EDGE: Self = Self(2);
    /// Faces.
    ///
    /// cbindgen:ignore
    pub const FACE: Self = Self(4);
    /// The is-inside check.
    ///
    /// cbindgen:ignore
    pub const INTERIOR: Self = Self(8);
    /// Every kind.
    ///
    /// cbindgen:ignore
    pub const ALL: Self = Self(15);
    /// No kind (picks nothing).
    ///
    /// cbindgen:ignore
    pub const NONE: Self = Self(0);

    /// From C flag bits.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for bits outside [`EntityFilter::ALL`].
    pub fn from_bits(bits: u32) -> Result<Self> {
        if bits & !Self::ALL.0 != 0 {
            return Err(Error::invalid(format!(
                "entity filter = {bits:#x} has unknown bits {:#x}",
                bits & !Self::ALL.0
            )));
        }
        Ok(Self(bits))
    }

    /// The flag bits.
    pub fn bits(self) -> u32 {
        self.0
    }

    /// Whether `kind` is in the set.
    pub fn contains(self, kind: EntityKind) -> bool {
        self.0 & kind.flag().0 != 0
    }
}

impl std::ops::BitOr for EntityFilter {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

/// Which candidate wins.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Priority {
    /// The paper's rule: vertex > edge > face > interior whatever the distances; the closest
    /// wins within a kind.
    #[default]
    Topology,
    /// The closest of any kind; the kind order breaks exact distance ties.
    Nearest,
}

/// The shape of the pick region around the cursor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum RegionShape {
    /// A cube of half-size = pick distance (the paper's pick cube).
    #[default]
    Cube,
    /// A ball of radius = pick distance.
    Sphere,
}

impl RegionShape {
    /// The circumradius of the region of this shape and half-size (pick distance) `h`, in
    /// any orientation: nothing farther from the cursor meets it.
    pub(crate) fn circumradius(self, h: f64) -> f64 {
        match self {
            RegionShape::Cube => h * 3f64.sqrt(),
            RegionShape::Sphere => h,
        }
    }
}

/// What to pick and how: the settings a cursor carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickRequest {
    /// Cube or sphere.
    pub shape: RegionShape,
    /// Half-size of the cube or radius of the sphere, in world units (≥ 0).
    pub pick_distance: f64,
    /// Orientation of the cube in world space (a VR hand); identity = axis-aligned.
    pub orientation: DQuat,
    /// Entity kinds considered.
    pub filter: EntityFilter,
    /// Which candidate wins.
    pub priority: Priority,
    /// Objects are considered when `object.mask & object_mask != 0`.
    pub object_mask: u32,
}

impl Default for PickRequest {
    fn default() -> Self {
        Self {
            shape: RegionShape::Cube,
            pick_distance: 0.01,
            orientation: DQuat::IDENTITY,
            filter: EntityFilter::ALL,
            priority: Priority::Topology,
            object_mask: u32::MAX,
        }
    }
}

impl PickRequest {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a negative, NaN or infinite pick distance
    /// or a zero or non-finite orientation.
    pub fn validate(&self) -> Result<()> {
        let d = self.pick_distance;
        if !(d.is_finite() && d >= 0.0) {
            return Err(Error::invalid(format!(
                "pick_distance = {d} must be finite and >= 0"
            )));
        }
        let q = self.orientation;
        if !q.is_finite() || q.length_squared() < 1e-12 {
            return Err(Error::invalid(format!(
                "orientation = ({}, {}, {}, {}) must be a finite non-zero quaternion",
                q.x, q.y, q.z, q.w
            )));
        }
        Ok(())
    }
}

/// A ray in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point.
    pub origin: DVec3,
    /// Direction (any non-zero length; distances are measured in world units regardless).
    pub direction: DVec3,
    /// Farthest distance along the ray considered (`f64::INFINITY` for no limit).
    pub max_distance: f64,
}

impl Ray {
    /// A ray without a distance limit.
    pub fn new(origin: DVec3, direction: DVec3) -> Self {
        Self {
            origin,
            direction,
            max_distance: f64::INFINITY,
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        let (o, d) = (self.origin, self.direction);
        if !o.is_finite() {
            return Err(Error::invalid(format!(
                "ray origin = ({}, {}, {}) is not finite",
                o.x, o.y, o.z
            )));
        }
        if !d.is_finite() || d.length_squared() == 0.0 || !d.length().is_normal() {
            return Err(Error::invalid(format!(
                "ray direction = ({}, {}, {}) must be finite and non-zero",
                d.x, d.y, d.z
            )));
        }
        if self.max_distance.is_nan() || self.max_distance <= 0.0 {
            return Err(Error::invalid(format!(
                "ray max_distance = {} must be > 0",
                self.max_distance
            )));
        }
        Ok(())
    }
}

/// A picked entity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// What was picked.
    pub kind: EntityKind,
    /// The object.
    pub object: ObjectId,
    /// The object's user data.
    pub user_data: u64,
    /// The mesh the object instances.
    pub mesh: MeshId,
    /// Vertex: position index. Edge: polyline index. Face and interior: face id.
    pub element: u32,
    /// Face and interior: the input triangle holding `point`; otherwise [`NO_INDEX`].
    pub triangle: u32,
    /// The nearest point of the entity to the cursor, world space. For an interior hit, the
    /// nearest surface point.
    pub point: DVec3,
    /// Face and interior: the unit surface normal at `point` in world space, oriented by the
    /// triangle's winding (outward for a consistently wound closed mesh, also under mirrors).
    /// Vertex and edge: zero.
    pub normal: DVec3,
    /// Euclidean distance from the cursor to `point` (world units). For a ray pick that met no
    /// surface, the distance from the ray; for a [`raycast`], the distance along the ray.
    pub distance: f64,
    /// Edge: `k + t` for the point `t ∈ [0, 1]` along segment `k` of the polyline (invariant
    /// under every affine transform). Otherwise -1.
    pub edge_parameter: f64,
}

impl Hit {
    fn kind_rank(&self) -> u32 {
        self.kind as u32
    }
}

/// The ranking of hits: `Less` means `a` wins over `b`.
///
/// [`Priority::Topology`]: kind (vertex, edge, face, interior), then distance; [`Priority::Nearest`]:
/// distance, then kind. Then object id, element id, triangle and edge parameter, so the order is
/// total and deterministic.
pub fn compare_hits(priority: Priority, a: &Hit, b: &Hit) -> Ordering {
    let kind = a.kind_rank().cmp(&b.kind_rank());
    let distance = a.distance.total_cmp(&b.distance);
    let primary = match priority {
        Priority::Topology => kind.then(distance),
        Priority::Nearest => distance.then(kind),
    };
    primary
        .then(a.object.cmp(&b.object))
        .then(a.element.cmp(&b.element))
        .then(a.triangle.cmp(&b.triangle))
        .then(a.edge_parameter.total_cmp(&b.edge_parameter))
}

pub(crate) fn check_position(position: DVec3, what: &str) -> Result<()> {
    if !position.is_finite() {
        return Err(Error::invalid(format!(
            "{what}: position = ({}, {}, {}) is not finite",
            position.x, position.y, position.z
        )));
    }
    if position.abs().max_element() > crate::scene::MAX_POSITION {
        return Err(Error::invalid(format!(
            "{what}: position = ({}, {}, {}) exceeds the coordinate limit {:e}",
            position.x,
            position.y,
            position.z,
            crate::scene::MAX_POSITION
        )));
    }
    Ok(())
}
