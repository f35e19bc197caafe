//! Snapping: *where should the cursor go?* Snap modes as in CAD programs (FreeCAD's Draft
//! snapper), a configurable priority order, and explainable results.
//!
//! A snap call takes a cursor position (or a camera ray), a [`SnapDesc`] (modes, priority,
//! tolerance in world units or pixels, reference point, working plane and grid) and a
//! [`SnapContext`] (per-mesh caches of recognised circles, straight edges, midpoints and face
//! centroids; caller-supplied special points and exact circles; the recently hovered edges;
//! the previous winner for hysteresis). It returns the winning [`Snap`] and, on request, every
//! [`SnapCandidate`] with the [`SnapRule`] that decided against it.
//!
//! ```
//! use glam::{DAffine3, DVec3};
//! use pickcube::snap::{SnapContext, SnapDesc, SnapMode, SnapModes};
//! use pickcube::{Cursor, MeshDesc, PickRequest, Polylines, Positions, Scene};
//!
//! // A sketch line from (0, 0, 0) to (2, 0, 0).
//! let positions = [0.0f32, 0.0, 0.0, 2.0, 0.0, 0.0];
//! let (offsets, indices) = ([0u32, 2], [0u32, 1]);
//! let desc = MeshDesc::new(Positions::packed_f32(&positions), &[])
//!     .with_edges(Polylines { offsets: &offsets, indices: &indices });
//! let mut scene = Scene::new();
//! let mesh = scene.add_mesh(&desc)?;
//! scene.add_object(mesh, DAffine3::IDENTITY, 0)?;
//! let snapshot = scene.commit();
//!
//! let mut cursor = Cursor::new(PickRequest::default())?;
//! let mut ctx = SnapContext::new();
//! let snap_desc = SnapDesc { modes: SnapModes::ALL, tolerance: 0.1, ..SnapDesc::default() };
//! // The nearest point of the line is closer, but the midpoint is a precise snap.
//! let snap = cursor
//!     .snap(&snapshot, DVec3::new(1.04, 0.02, 0.0), &snap_desc, &mut ctx)?
//!     .expect("a snap");
//! assert_eq!(snap.mode, SnapMode::Midpoint);
//! assert_eq!(snap.point, DVec3::new(1.0, 0.0, 0.0));
//! # Ok::<(), pickcube::Error>(())
//! ```
//!
//! # Modes
//!
//! Every candidate lies within the tolerance of the cursor (world distance from the cursor to
//! the snapped point); see [`SnapMode`] for what each mode produces.
//!
//! # Ray snaps
//!
//! [`snap_ray`] snaps where a camera ray points. The entities that matter are those close to
//! the *ray*, not to one point on it: over a hole seen obliquely the ray meets the far wall
//! (or the floor behind), while the hole's rim and centre, right under the mouse on screen,
//! lie far from that point in 3D. So a ray snap runs the point snap at several positions on
//! the ray and merges what they find:
//! 1. the primary position [`snap_ray_position`]: where the ray first meets a surface, else
//!    where it crosses the working plane, else the nearest vertex or edge point near the ray;
//! 2. where the ray crosses the working plane, if that is in front of the sight end;
//! 3. the ray's closest approaches to the vertices, edges (per edge, its segment nearest the
//!    ray), snap features (circle centres, midpoints, face centroids) and special points that
//!    come within the tolerance of the ray, the front-most [`MAX_RAY_SNAP_POSITIONS`]
//!    distinct ones.
//!
//! The *sight segment* is the ray from its origin up to the surface point plus the tolerance
//! there (the whole ray when no surface is met): geometry behind the surface is hidden. Each
//! candidate's `distance` is its distance from the sight segment, and it is kept when that
//! distance is within the tolerance at its depth (in pixels with a camera: converted at the
//! candidate's foot on the ray; the previous winner within the hysteresis radius). Of the
//! candidates with the same mode, entities and index found at several positions, the one
//! nearest the ray is kept. Then the single ranking below decides; with a pixel tolerance a
//! nearer entity has the smaller world distance for the same screen distance, so front-most
//! wins among equals. The brute-force oracle [`snap_ray_brute_force`] follows the same
//! definition.
//!
//! # Ranking
//!
//! [`compare_candidates`] is the single ranking function; the brute-force oracle
//! [`snap_brute_force`] uses it too. In order:
//! 1. a precise candidate beats a "near" one ([`SnapMode::NearEdge`], [`SnapMode::NearFace`])
//!    whatever the configured order (FreeCAD issue #15017: "Near" is almost always nearest);
//! 2. the [`SnapPriority`] order (CAD default: endpoint, special, center, midpoint, angle,
//!    intersection, perpendicular, extension, parallel, ortho, polar, near edge, near face,
//!    grid); among intersections, real ones (in 3D, edge-face) before apparent ones (in the
//!    working plane, in the camera view);
//! 3. the distance from the cursor; with hysteresis, the previous winner's distance counts
//!    `hysteresis × tolerance` less, and it stays eligible up to `(1 + hysteresis) × tolerance`;
//! 4. ids, the mode-specific index and the coordinates, so the order is total.
//!
//! # Constraints
//!
//! [`SnapMode::Ortho`] and [`SnapMode::Polar`] produce candidates of their own: the cursor
//! projected onto the axis and polar lines through the reference point. With
//! [`SnapDesc::constrain`] they also act as constraints, as FreeCAD's `constrain`: the
//! winner, whatever its mode, is projected onto the enabled ortho or polar line through the
//! reference point nearest to its point, and [`Snap::constraint`] names the line (the mode,
//! hits and guide stay the winner's). Ranking is unchanged: the candidates are ranked
//! unconstrained, and the oracle applies the same projection.
//!
//! # Acceleration
//!
//! Candidates are gathered with the scene's trees: the object tree, then each mesh's vertex,
//! edge and face trees, and a per-mesh tree over snap features (midpoints, face centroids,
//! circles) built once per mesh and cached in the [`SnapContext`]. Nothing scans every entity.
//!
//! # Coherence
//!
//! Snapping reuses the cursor's coherence cache in the form of a *neutral zone* kept in the
//! [`SnapContext`] (as the cursor's neutral zones for picks): when a snap finds no candidate
//! from the geometry around the cursor, the context measures a lower bound of the distance to
//! the nearest vertex, edge, face, snap feature (midpoint, face centroid, circle centre or
//! circle) and special point of the kinds the modes need. While the cursor stays within that
//! distance minus the gather radius (same snapshot, object mask, special points and circle
//! data), nothing can come within reach, so later snaps skip the search around the cursor;
//! grid, ortho, polar, extension and parallel candidates and apparent intersections are still
//! computed. Results are identical to uncached snaps ([`SnapContext::coherence`] turns it
//! off); [`SnapContext::neutral_zone_hits`] counts the skipped searches. The brute-force
//! oracles never use it.
//!
//! Near geometry, the context keeps a *gather list with a skin* instead (a neighbour list): the
//! primitives within the gather radius plus a skin of a few recent cursor steps around a
//! centre. While a snap's gather ball stays inside that reach, only the kept primitives get
//! their exact tests, with the same arithmetic and in the same order as a fresh gather, so the
//! result is the same. Any commit, a change of object mask, special points, circle data or of
//! the kinds the modes need drops the list; ray snaps and camera-view segments always gather
//! fresh.

mod candidates;
mod context;
mod features;
mod gather;
mod kept;
mod ray;
mod view;
mod zone;

use std::cmp::Ordering;

use glam::{DMat4, DVec2, DVec3, DVec4};

use crate::cursor::Cursor;
use crate::error::{Error, Result};
use crate::query::{Hit, Ray};
use crate::scene::Snapshot;

pub use candidates::{MAX_INTERSECTION_PRIMITIVES, SNAP_ANGLES_DEGREES};
pub use context::{EdgeCircle, HOVER_HISTORY, SnapContext, SnapPoints};
pub use ray::MAX_RAY_SNAP_POSITIONS;

/// Number of snap modes (including the ORTHO and POLAR constraints).
///
/// cbindgen:ignore
pub const SNAP_MODE_COUNT: usize = 14;

/// A set of snap modes as `u32` flags (`PICKCUBE_SNAP_*` in C).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SnapModes(u32);

impl SnapModes {
    /// Vertices: edge end points, corners, isolated (point-cloud) points.
    ///
    /// cbindgen:ignore
    pub const ENDPOINT: Self = Self(1);
    /// Midpoints of edges (polylines, by arc length or on the recognised arc) and of the
    /// segments of general polylines.
    ///
    /// cbindgen:ignore
    pub const MIDPOINT: Self = Self(1 << 1);
    /// Centres of circular edges and arcs; centroids of planar faces.
    ///
    /// cbindgen:ignore
    pub const CENTER: Self = Self(1 << 2);
    /// Points at 0, 30, 45, 60, 90, ... 330 degrees on circular edges.
    ///
    /// cbindgen:ignore
    pub const ANGLE: Self = Self(1 << 3);
    /// Intersections of two edges (3D, apparent in the working plane, apparent in the camera
    /// view) and of an edge with a face of another object. Only the [`MAX_INTERSECTION_PRIMITIVES`] segments and
    /// triangles nearest to the cursor are paired, which bounds the cost in dense regions.
    ///
    /// cbindgen:ignore
    pub const INTERSECTION: Self = Self(1 << 4);
    /// The foot of the perpendicular from the reference point onto an edge or face.
    ///
    /// cbindgen:ignore
    pub const PERPENDICULAR: Self = Self(1 << 5);
    /// Points on the line extending a straight edge beyond its ends.
    ///
    /// cbindgen:ignore
    pub const EXTENSION: Self = Self(1 << 6);
    /// Points on the line through the reference point parallel to a straight edge.
    ///
    /// cbindgen:ignore
    pub const PARALLEL: Self = Self(1 << 7);
    /// The nearest point on an edge.
    ///
    /// cbindgen:ignore
    pub const NEAR_EDGE: Self = Self(1 << 8);
    /// The nearest point on a face.
    ///
    /// cbindgen:ignore
    pub const NEAR_FACE: Self = Self(1 << 9);
    /// The nearest node of the working plane's grid.
    ///
    /// cbindgen:ignore
    pub const GRID: Self = Self(1 << 10);
    /// Points supplied by the caller per object ([`SnapPoints`]).
    ///
    /// cbindgen:ignore
    pub const SPECIAL: Self = Self(1 << 11);
    /// Constraint: points on the axis-parallel lines through the reference point.
    ///
    /// cbindgen:ignore
    pub const ORTHO: Self = Self(1 << 12);
    /// Constraint: points on lines through the reference point at multiples of the polar step
    /// in the working plane.
    ///
    /// cbindgen:ignore
    pub const POLAR: Self = Self(1 << 13);
    /// Every mode.
    ///
    /// cbindgen:ignore
    pub const ALL: Self = Self((1 << SNAP_MODE_COUNT) - 1);
    /// No mode (snaps nothing).
    ///
    /// cbindgen:ignore
    pub const NONE: Self = Self(0);

    /// From C flag bits.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for bits outside [`SnapModes::ALL`].
    pub fn from_bits(bits: u32) -> Result<Self> {
        if bits & !Self::ALL.0 != 0 {
            return Err(Error::invalid(format!(
                "snap modes = {bits:#x} has unknown bits {:#x}",
                bits & !Self::ALL.0
            )));
        }
        Ok(Self(bits))
    }

    /// The flag bits.
    pub fn bits(self) -> u32 {
        self.0
    }

    /// Whether `mode` is in the set.
    pub fn contains(self, mode: SnapMode) -> bool {
        self.0 & mode as u32 != 0
    }
}

impl std::ops::BitOr for SnapModes {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

impl From<SnapMode> for SnapModes {
    fn from(mode: SnapMode) -> Self {
        Self(mode as u32)
    }
}

/// One snap mode; its value is its [`SnapModes`] flag bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u32)]
pub enum SnapMode {
    /// A vertex entity. Hit: the vertex.
    Endpoint = 1,
    /// The midpoint of an edge (index [`crate::NO_INDEX`]) or of segment `index` of a general
    /// polyline. Hit: the edge.
    Midpoint = 1 << 1,
    /// The centre of a circular edge (hit: the edge; guide: the circle) or the centroid of a
    /// planar face (hit: the face).
    Center = 1 << 2,
    /// A point at `index` degrees on a circular edge. Hit: the edge; guide: the circle.
    Angle = 1 << 3,
    /// Where two edges meet (index 0: in 3D; 1: apparent, their projections onto the working
    /// plane cross, the point lies on the plane; 3: apparent in the camera view, their screen
    /// projections cross within the tolerance of the cursor's pixel, the point lies on the
    /// edge nearer to the eye at the crossing, the first hit) or an edge pierces a face of
    /// another object (index 2). Hits: both entities.
    Intersection = 1 << 4,
    /// The foot of the perpendicular from the reference point onto an edge or face. Hit: the
    /// entity; guide: the line from the reference point to the foot.
    Perpendicular = 1 << 5,
    /// On the line extending a straight edge beyond its first (index 0) or last (index 1)
    /// point. Hit: the edge; guide: the line from that end to the point.
    Extension = 1 << 6,
    /// On the line through the reference point parallel to a straight edge. Hit: the edge;
    /// guide: the line from the reference point to the point.
    Parallel = 1 << 7,
    /// The nearest point of an edge. Hit: the edge.
    NearEdge = 1 << 8,
    /// The nearest point of a face. Hit: the face.
    NearFace = 1 << 9,
    /// The nearest grid node of the working plane. No hit.
    Grid = 1 << 10,
    /// A caller-supplied point (index: its position in the object's list). Hit: the object,
    /// as a [`crate::EntityKind::Vertex`] hit with element [`crate::NO_INDEX`].
    Special = 1 << 11,
    /// On an axis line through the reference point (index 0, 1, 2: working-plane u, v, normal,
    /// or world x, y, z without a plane). No hit; guide: the line from the reference point.
    Ortho = 1 << 12,
    /// On a polar line through the reference point in the working plane (world xy plane
    /// without one) at `index × polar step` degrees. No hit; guide as for ortho.
    Polar = 1 << 13,
}

impl SnapMode {
    /// Every mode, in flag-bit order.
    ///
    /// cbindgen:ignore
    pub const EVERY: [SnapMode; SNAP_MODE_COUNT] = [
        SnapMode::Endpoint,
        SnapMode::Midpoint,
        SnapMode::Center,
        SnapMode::Angle,
        SnapMode::Intersection,
        SnapMode::Perpendicular,
        SnapMode::Extension,
        SnapMode::Parallel,
        SnapMode::NearEdge,
        SnapMode::NearFace,
        SnapMode::Grid,
        SnapMode::Special,
        SnapMode::Ortho,
        SnapMode::Polar,
    ];

    /// The mode with this flag value (exactly one bit set).
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a value that is not a single mode bit.
    pub fn from_bits(bits: u32) -> Result<Self> {
        Self::EVERY
            .into_iter()
            .find(|m| *m as u32 == bits)
            .ok_or_else(|| Error::invalid(format!("snap mode = {bits:#x} is not a single mode")))
    }

    /// Position of the mode's bit (0 .. [`SNAP_MODE_COUNT`]).
    pub fn bit_index(self) -> usize {
        (self as u32).trailing_zeros() as usize
    }

    /// Whether this is a "near" (passive) mode that never beats a precise one.
    pub fn is_near(self) -> bool {
        matches!(self, SnapMode::NearEdge | SnapMode::NearFace)
    }
}

/// The priority order of snap modes: a permutation of every mode, first wins.
///
/// Build one with [`SnapPriority::from_order`] (Rust) or [`SnapPriority::from_raw`] (the C
/// array of mode flags); unlisted modes follow the listed ones in the default order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SnapPriority {
    order: [SnapMode; SNAP_MODE_COUNT],
    /// `rank[mode.bit_index()]`: position in `order`.
    rank: [u8; SNAP_MODE_COUNT],
}

impl SnapPriority {
    /// The CAD default: endpoint, special, center, midpoint, angle, intersection,
    /// perpendicular, extension, parallel, ortho, polar, near edge, near face, grid.
    ///
    /// cbindgen:ignore
    pub const CAD_DEFAULT: [SnapMode; SNAP_MODE_COUNT] = [
        SnapMode::Endpoint,
        SnapMode::Special,
        SnapMode::Center,
        SnapMode::Midpoint,
        SnapMode::Angle,
        SnapMode::Intersection,
        SnapMode::Perpendicular,
        SnapMode::Extension,
        SnapMode::Parallel,
        SnapMode::Ortho,
        SnapMode::Polar,
        SnapMode::NearEdge,
        SnapMode::NearFace,
        SnapMode::Grid,
    ];

    /// The listed modes first, in the given order, then the others in the default order.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] when a mode is listed twice.
    pub fn from_order(modes: &[SnapMode]) -> Result<Self> {
        let mut order = [SnapMode::Endpoint; SNAP_MODE_COUNT];
        let mut seen = [false; SNAP_MODE_COUNT];
        let mut n = 0;
        for (i, &m) in modes.iter().enumerate() {
            if seen[m.bit_index()] {
                return Err(Error::invalid(format!(
                    "snap priority[{i}] = {:#x} is listed twice",
                    m as u32
                )));
            }
            seen[m.bit_index()] = true;
            order[n] = m;
            n += 1;
        }
        for m in Self::CAD_DEFAULT {
            if !seen[m.bit_index()] {
                order[n] = m;
                n += 1;
            }
        }
        let mut rank = [0u8; SNAP_MODE_COUNT];
        for (i, m) in order.iter().enumerate() {
            rank[m.bit_index()] = i as u8;
        }
        Ok(Self { order, rank })
    }

    /// From the C array: mode flags in order, `0` entries ignored.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for an entry that is not a single mode flag or a
    /// mode listed twice.
    pub fn from_raw(raw: &[u32]) -> Result<Self> {
        let mut modes = Vec::with_capacity(SNAP_MODE_COUNT);
        for (i, &bits) in raw.iter().enumerate() {
            if bits == 0 {
                continue;
            }
            let mode = SnapMode::from_bits(bits).map_err(|_| {
                Error::invalid(format!(
                    "snap priority[{i}] = {bits:#x} is not a single snap mode flag"
                ))
            })?;
            modes.push(mode);
        }
        if modes.len() > SNAP_MODE_COUNT {
            return Err(Error::invalid("snap priority lists more modes than exist"));
        }
        Self::from_order(&modes)
    }

    /// The full order, first wins.
    pub fn order(&self) -> [SnapMode; SNAP_MODE_COUNT] {
        self.order
    }

    /// The order as C flags.
    pub fn to_raw(&self) -> [u32; SNAP_MODE_COUNT] {
        self.order.map(|m| m as u32)
    }

    /// Position of `mode` in the order (0 = highest priority).
    pub fn rank(&self, mode: SnapMode) -> u32 {
        self.rank[mode.bit_index()] as u32
    }
}

impl Default for SnapPriority {
    fn default() -> Self {
        Self::from_order(&Self::CAD_DEFAULT).expect("the default order is a permutation")
    }
}

/// Unit of [`SnapDesc::tolerance`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(u32)]
pub enum ToleranceUnit {
    /// World units.
    #[default]
    World = 0,
    /// Screen pixels, converted at the cursor's depth with [`SnapDesc::camera`].
    Pixels = 1,
}

/// A camera for pixel tolerances: a world-to-clip matrix and the viewport size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapCamera {
    /// World to clip space (projection × view), OpenGL or D3D depth convention.
    pub view_projection: DMat4,
    /// Viewport width and height in pixels (> 0).
    pub viewport: DVec2,
}

impl SnapCamera {
    /// World size of `pixels` screen pixels at `position`: the mean of the horizontal and
    /// vertical sizes (they agree for square pixels).
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] for a non-finite or singular matrix, a
    /// non-positive viewport, or a position behind the camera (clip `w ≤ 0`).
    pub fn world_size(&self, position: DVec3, pixels: f64) -> Result<f64> {
        self.check()?;
        self.world_size_with(&self.view_projection.inverse(), position, pixels)
    }

    /// The checks of [`SnapCamera::world_size`] that do not depend on the position.
    pub(crate) fn check(&self) -> Result<()> {
        let m = self.view_projection;
        if !m.is_finite() {
            return Err(Error::invalid("snap camera: view_projection is not finite"));
        }
        let vp = self.viewport;
        if !(vp.is_finite() && vp.x > 0.0 && vp.y > 0.0) {
            return Err(Error::invalid(format!(
                "snap camera: viewport = ({}, {}) must be finite and > 0",
                vp.x, vp.y
            )));
        }
        let det = m.determinant();
        if !det.is_normal() {
            return Err(Error::invalid(format!(
                "snap camera: view_projection is singular (determinant {det:e})"
            )));
        }
        Ok(())
    }

    /// [`SnapCamera::world_size`] with the inverse matrix given (computed once per call).
    pub(crate) fn world_size_with(
        &self,
        inverse: &DMat4,
        position: DVec3,
        pixels: f64,
    ) -> Result<f64> {
        let m = self.view_projection;
        let vp = self.viewport;
        let clip = m * position.extend(1.0);
        if !(clip.w > 0.0) {
            return Err(Error::invalid(format!(
                "snap camera: position ({}, {}, {}) is behind the camera (clip w = {})",
                position.x, position.y, position.z, clip.w
            )));
        }
        let ndc = clip.truncate() / clip.w;
        let unproject = |n: DVec3| {
            let w: DVec4 = *inverse * n.extend(1.0);
            w.truncate() / w.w
        };
        let dx = unproject(ndc + DVec3::new(2.0 * pixels / vp.x, 0.0, 0.0)) - position;
        let dy = unproject(ndc + DVec3::new(0.0, 2.0 * pixels / vp.y, 0.0)) - position;
        let size = 0.5 * (dx.length() + dy.length());
        if !size.is_finite() {
            return Err(Error::invalid(
                "snap camera: the pixel size at the position is not finite",
            ));
        }
        Ok(size)
    }
}

/// A working plane: origin, normal and in-plane u axis, with an optional grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkingPlane {
    /// A point of the plane; also a grid node.
    pub origin: DVec3,
    /// Plane normal (any non-zero length).
    pub normal: DVec3,
    /// In-plane u direction (any length; its component along the normal is removed). It is
    /// the 0° direction of [`SnapMode::Angle`] and [`SnapMode::Polar`].
    pub u_axis: DVec3,
    /// Grid spacing along u and v (world units); a zero component disables the grid.
    pub grid_spacing: DVec2,
}

impl WorkingPlane {
    /// The world xy plane through the origin with the given grid spacing.
    pub fn xy(grid_spacing: f64) -> Self {
        Self {
            origin: DVec3::ZERO,
            normal: DVec3::Z,
            u_axis: DVec3::X,
            grid_spacing: DVec2::splat(grid_spacing),
        }
    }

    /// Orthonormal (u, v, n).
    pub(crate) fn axes(&self) -> (DVec3, DVec3, DVec3) {
        let n = self.normal.normalize();
        let u = (self.u_axis - n * self.u_axis.dot(n)).normalize();
        (u, n.cross(u), n)
    }

    fn validate(&self) -> Result<()> {
        crate::query::check_position(self.origin, "snap working plane origin")?;
        let n = self.normal;
        if !n.is_finite() || !n.length().is_normal() {
            return Err(Error::invalid(format!(
                "snap working plane: normal = ({}, {}, {}) must be finite and non-zero",
                n.x, n.y, n.z
            )));
        }
        let u = self.u_axis;
        let nn = n.normalize();
        if !u.is_finite() || (u - nn * u.dot(nn)).length() <= 1e-9 * u.length() || u == DVec3::ZERO
        {
            return Err(Error::invalid(format!(
                "snap working plane: u_axis = ({}, {}, {}) must be finite and not parallel to the normal",
                u.x, u.y, u.z
            )));
        }
        let g = self.grid_spacing;
        if !(g.is_finite() && g.x >= 0.0 && g.y >= 0.0) {
            return Err(Error::invalid(format!(
                "snap working plane: grid_spacing = ({}, {}) must be finite and >= 0",
                g.x, g.y
            )));
        }
        Ok(())
    }
}

/// What to snap to and how. Plain data; maps to the C `PickcubeSnapDesc`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapDesc {
    /// Enabled modes.
    pub modes: SnapModes,
    /// Which mode wins; see the module docs for the full ranking.
    pub priority: SnapPriority,
    /// Snap radius around the cursor (≥ 0), in [`SnapDesc::tolerance_unit`].
    pub tolerance: f64,
    /// World units or pixels.
    pub tolerance_unit: ToleranceUnit,
    /// Required for pixel tolerances.
    pub camera: Option<SnapCamera>,
    /// The last point of the command (FreeCAD's `lastpoint`), for perpendicular, parallel,
    /// ortho and polar. Those modes produce nothing without it.
    pub reference: Option<DVec3>,
    /// Working plane: grid, apparent intersections, 0° direction of angle and polar snaps.
    pub working_plane: Option<WorkingPlane>,
    /// Angle step of polar lines in degrees, in `(0, 180]`.
    pub polar_step_degrees: f64,
    /// Hysteresis as a fraction of the tolerance, in `[0, 1]`; 0 disables it.
    pub hysteresis: f64,
    /// Whether to report apparent intersections: in the working plane (when given) and in
    /// the view of [`SnapDesc::camera`] (when given; see [`SnapMode::Intersection`], index 3:
    /// the screen tolerance is the pixel tolerance, or the world tolerance converted to pixels
    /// at the cursor).
    pub apparent_intersections: bool,
    /// Objects are considered when `object.mask & object_mask != 0`.
    pub object_mask: u32,
    /// ORTHO and POLAR as constraints (FreeCAD's `constrain`): with a reference point and
    /// either mode on, the winner's point, whatever its mode, is projected onto the enabled
    /// ortho or polar line through the reference point nearest to it, and
    /// [`Snap::constraint`] names the line. The projection need not lie within the tolerance.
    /// A winner that is itself an ortho or polar candidate is left as it is. The candidates
    /// (ortho and polar ones included, as the constrained cursor) are ranked unconstrained.
    /// Default off.
    pub constrain: bool,
}

impl Default for SnapDesc {
    fn default() -> Self {
        Self {
            modes: SnapModes::ALL,
            priority: SnapPriority::default(),
            tolerance: 0.01,
            tolerance_unit: ToleranceUnit::World,
            camera: None,
            reference: None,
            working_plane: None,
            polar_step_degrees: 45.0,
            hysteresis: 0.0,
            apparent_intersections: true,
            object_mask: u32::MAX,
            constrain: false,
        }
    }
}

impl SnapDesc {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`crate::ErrorKind::InvalidArgument`] naming the field and value.
    pub fn validate(&self) -> Result<()> {
        let t = self.tolerance;
        if !(t.is_finite() && t >= 0.0) {
            return Err(Error::invalid(format!(
                "snap tolerance = {t} must be finite and >= 0"
            )));
        }
        if self.tolerance_unit == ToleranceUnit::Pixels && self.camera.is_none() {
            return Err(Error::invalid(
                "snap tolerance is in pixels but no camera is given",
            ));
        }
        if let Some(r) = self.reference {
            crate::query::check_position(r, "snap reference point")?;
        }
        if let Some(wp) = &self.working_plane {
            wp.validate()?;
        }
        let s = self.polar_step_degrees;
        if !(s.is_finite() && s > 0.0 && s <= 180.0) {
            return Err(Error::invalid(format!(
                "snap polar_step_degrees = {s} must be in (0, 180]"
            )));
        }
        let h = self.hysteresis;
        if !(h.is_finite() && (0.0..=1.0).contains(&h)) {
            return Err(Error::invalid(format!(
                "snap hysteresis = {h} must be in [0, 1]"
            )));
        }
        Ok(())
    }

    /// The tolerance in world units at `position` (converted with the camera for pixels).
    ///
    /// # Errors
    /// As [`SnapCamera::world_size`].
    pub fn world_tolerance(&self, position: DVec3) -> Result<f64> {
        match self.tolerance_unit {
            ToleranceUnit::World => Ok(self.tolerance),
            ToleranceUnit::Pixels => self
                .camera
                .as_ref()
                .ok_or_else(|| Error::invalid("snap tolerance in pixels needs a camera"))?
                .world_size(position, self.tolerance),
        }
    }
}

/// Guide geometry for the UI: what to draw with the marker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SnapGuide {
    /// Nothing.
    None,
    /// A (dotted) line segment, world space.
    Line {
        /// Start.
        from: DVec3,
        /// End.
        to: DVec3,
    },
    /// A circle, world space.
    Circle {
        /// Centre.
        centre: DVec3,
        /// Unit normal.
        normal: DVec3,
        /// Radius.
        radius: f64,
    },
}

/// Why a candidate ranks where it does relative to the winner.
///
/// For the winner: the rule that put it ahead of the runner-up. For every other candidate:
/// the rule by which the winner beat it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum SnapRule {
    /// The winner was the only candidate.
    OnlyCandidate = 0,
    /// A precise snap beat a "near" snap.
    PreciseOverNear = 1,
    /// The priority order decided.
    Priority = 2,
    /// Same mode priority: the nearer one won.
    Distance = 3,
    /// Same mode priority: the previous winner kept its place through hysteresis although
    /// the other was nearer.
    Hysteresis = 4,
    /// Same mode and distance: ids, index and coordinates decided.
    TieBreak = 5,
}

/// One snap candidate. Maps to the C `PickcubeSnapCandidate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapCandidate {
    /// The mode that produced it.
    pub mode: SnapMode,
    /// The snapped point, world space.
    pub point: DVec3,
    /// Distance from the cursor to `point`, world units (ray snaps: from the sight segment).
    pub distance: f64,
    /// Up to two entities involved (first, second). Their `point` is the entity's point
    /// nearest to the snapped point; `distance` is from the cursor to that point (ray snaps:
    /// from the snap position on the ray that found the candidate).
    pub hits: [Option<Hit>; 2],
    /// Mode-specific index; see [`SnapMode`] (otherwise [`crate::NO_INDEX`]).
    pub index: u32,
    /// Guide geometry for the UI.
    pub guide: SnapGuide,
    /// Whether this candidate won.
    pub winner: bool,
    /// See [`SnapRule`].
    pub rule: SnapRule,
    /// Whether this candidate is the previous winner (hysteresis applies to it).
    pub sticky: bool,
}

/// A snap result. Maps to the C `PickcubeSnap`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snap {
    /// The snapped point, world space.
    pub point: DVec3,
    /// The mode that won.
    pub mode: SnapMode,
    /// Distance from the cursor, world units (ray snaps: from the sight segment).
    pub distance: f64,
    /// Up to two entities involved.
    pub hits: [Option<Hit>; 2],
    /// Mode-specific index; see [`SnapMode`].
    pub index: u32,
    /// Guide geometry for the UI.
    pub guide: SnapGuide,
    /// The rule that put it ahead of the runner-up.
    pub rule: SnapRule,
    /// The cursor position the snap was computed for (ray snaps: the primary position, the
    /// surface or plane point, or the front-most snap position when there is none).
    pub cursor: DVec3,
    /// The tolerance used, world units (ray snaps: at [`Snap::cursor`]).
    pub tolerance: f64,
    /// How many candidates there were.
    pub candidate_count: u32,
    /// With [`SnapDesc::constrain`]: the constraint line the winner's point was projected
    /// onto (`point` is the projection; `mode`, `hits`, `index` and `guide` stay the
    /// winner's).
    pub constraint: Option<SnapConstraint>,
}

/// How a constrained snap ([`SnapDesc::constrain`]) was projected: onto the ortho or polar
/// line through the reference point nearest to the winner's point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapConstraint {
    /// [`SnapMode::Ortho`] or [`SnapMode::Polar`].
    pub mode: SnapMode,
    /// The line, numbered as the index of that mode's candidates: ortho 0, 1, 2 (working-plane
    /// u, v, normal, or world x, y, z), polar `k` (at `k × polar step` degrees).
    pub index: u32,
    /// The winner's own point, before the projection.
    pub unconstrained: DVec3,
    /// The reference point: the constraint guide line runs from it to [`Snap::point`].
    pub from: DVec3,
}

/// What the ranking needs besides the candidates: the order and the hysteresis margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RankingPolicy {
    /// Priority order.
    pub priority: SnapPriority,
    /// Distance credit of the sticky (previous winner) candidate, world units.
    pub hysteresis_margin: f64,
}

/// Hit identity used in tie-breaks and hysteresis.
fn hit_key(h: &Option<Hit>) -> (u64, u32, u32) {
    match h {
        Some(h) => (h.object.to_raw(), h.kind as u32, h.element),
        None => (0, 0, 0),
    }
}

/// The ranking of snap candidates: `Less` means `a` wins over `b`, with the rule that decided.
///
/// Near modes lose to precise ones; then priority (real intersections before apparent ones);
/// then distance (the sticky candidate's
/// distance reduced by the hysteresis margin); then hit ids, edge parameters, index and
/// coordinates, so the order is total.
pub fn compare_candidates(
    policy: &RankingPolicy,
    a: &SnapCandidate,
    b: &SnapCandidate,
) -> (Ordering, SnapRule) {
    let near = a.mode.is_near().cmp(&b.mode.is_near());
    if near != Ordering::Equal {
        return (near, SnapRule::PreciseOverNear);
    }
    let rank = policy
        .priority
        .rank(a.mode)
        .cmp(&policy.priority.rank(b.mode));
    if rank != Ordering::Equal {
        return (rank, SnapRule::Priority);
    }
    // Within INTERSECTION, where edges really meet beats where they only appear to.
    let apparent = |c: &SnapCandidate| c.mode == SnapMode::Intersection && matches!(c.index, 1 | 3);
    let real = apparent(a).cmp(&apparent(b));
    if real != Ordering::Equal {
        return (real, SnapRule::Priority);
    }
    let credit = |c: &SnapCandidate| {
        if c.sticky {
            c.distance - policy.hysteresis_margin
        } else {
            c.distance
        }
    };
    let effective = credit(a).total_cmp(&credit(b));
    if effective != Ordering::Equal {
        let raw = a.distance.total_cmp(&b.distance);
        let rule = if raw != effective && (a.sticky || b.sticky) {
            SnapRule::Hysteresis
        } else {
            SnapRule::Distance
        };
        return (effective, rule);
    }
    let param = |h: &Option<Hit>| h.map_or(-2.0, |h| h.edge_parameter);
    let order = hit_key(&a.hits[0])
        .cmp(&hit_key(&b.hits[0]))
        .then(hit_key(&a.hits[1]).cmp(&hit_key(&b.hits[1])))
        .then(param(&a.hits[0]).total_cmp(&param(&b.hits[0])))
        .then(param(&a.hits[1]).total_cmp(&param(&b.hits[1])))
        .then(a.index.cmp(&b.index))
        .then(a.point.x.total_cmp(&b.point.x))
        .then(a.point.y.total_cmp(&b.point.y))
        .then(a.point.z.total_cmp(&b.point.z))
        .then(a.distance.total_cmp(&b.distance));
    (order, SnapRule::TieBreak)
}

/// Sorts candidates by the ranking and fills in `winner` and `rule`.
pub fn rank_candidates(policy: &RankingPolicy, candidates: &mut [SnapCandidate]) {
    candidates.sort_by(|a, b| compare_candidates(policy, a, b).0);
    let n = candidates.len();
    if n == 0 {
        return;
    }
    let winner = candidates[0];
    candidates[0].winner = true;
    candidates[0].rule = if n == 1 {
        SnapRule::OnlyCandidate
    } else {
        compare_candidates(policy, &winner, &candidates[1]).1
    };
    for c in candidates.iter_mut().skip(1) {
        c.winner = false;
        c.rule = compare_candidates(policy, &winner, c).1;
    }
}

/// What [`rank_candidates`] decides about the winner alone, for a snap that reports only the
/// winner: the winner (the first of the least candidates, as the stable sort keeps it) goes
/// to the front with its rule against the runner-up (the first of the least of the others),
/// which goes second; the others stay unranked.
fn rank_winner(policy: &RankingPolicy, candidates: &mut [SnapCandidate]) {
    let least = |skip: Option<usize>| {
        let mut best: Option<usize> = None;
        for (i, c) in candidates.iter().enumerate() {
            if Some(i) == skip {
                continue;
            }
            if best.is_none_or(|b| compare_candidates(policy, c, &candidates[b]).0.is_lt()) {
                best = Some(i);
            }
        }
        best
    };
    let Some(first) = least(None) else {
        return;
    };
    let second = least(Some(first));
    candidates.swap(0, first);
    if let Some(mut second) = second {
        if second == 0 {
            second = first;
        }
        candidates.swap(1, second);
    }
    candidates[0].winner = true;
    candidates[0].rule = if candidates.len() == 1 {
        SnapRule::OnlyCandidate
    } else {
        compare_candidates(policy, &candidates[0], &candidates[1]).1
    };
}

/// The identity of a candidate for hysteresis: the same mode on the same entities.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct SnapIdentity {
    mode: SnapMode,
    hits: [(u64, u32, u32); 2],
    index: u32,
}

impl SnapIdentity {
    pub(crate) fn of(c: &SnapCandidate) -> Self {
        Self {
            mode: c.mode,
            hits: [hit_key(&c.hits[0]), hit_key(&c.hits[1])],
            index: c.index,
        }
    }
}

/// The result for the winner: with [`SnapDesc::constrain`], its point projected onto the
/// nearest constraint line (`distance` re-measured with `measure`).
fn to_snap(
    desc: &SnapDesc,
    winner: &SnapCandidate,
    cursor: DVec3,
    tolerance: f64,
    count: usize,
    measure: impl Fn(DVec3) -> f64,
) -> Snap {
    let mut snap = Snap {
        point: winner.point,
        mode: winner.mode,
        distance: winner.distance,
        hits: winner.hits,
        index: winner.index,
        guide: winner.guide,
        rule: winner.rule,
        cursor,
        tolerance,
        candidate_count: count as u32,
        constraint: None,
    };
    if let Some((mode, index, point)) = candidates::constrain(desc, winner) {
        snap.constraint = Some(SnapConstraint {
            mode,
            index,
            unconstrained: winner.point,
            from: desc
                .reference
                .expect("a constraint needs the reference point"),
        });
        snap.point = point;
        snap.distance = measure(point);
    }
    snap
}

/// How the candidates are gathered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Gathering {
    /// With the trees; `cache`: with the snap neutral zone.
    Accelerated {
        cache: bool,
    },
    BruteForce,
}

/// Gathers and generates the candidates around one position (unranked, appended to `out`);
/// `hovered` receives the hovered straight edges, nearest first. With `keep_list` (and the
/// context's coherence), the kept gather list is used and renewed: for a cursor that moves
/// coherently, not for the scattered positions of a ray snap.
#[allow(clippy::too_many_arguments)]
fn collect(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    position: DVec3,
    tolerance: f64,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
    gathering: Gathering,
    keep_list: bool,
    out: &mut Vec<SnapCandidate>,
    hovered: &mut Vec<(crate::scene::ObjectId, u32)>,
) {
    let margin = tolerance * desc.hysteresis;
    let setup = candidates::Setup::new(desc, position, tolerance, margin);
    let mut gathered = std::mem::take(&mut ctx.gathered);
    let cached = matches!(gathering, Gathering::Accelerated { cache: true });
    let mut skipped = false;
    match gathering {
        Gathering::Accelerated { cache } => {
            if cache {
                ctx.zone.moved_to(position);
                skipped = zone::holds(snapshot, &setup, ctx);
            } else {
                ctx.zone.forget();
                ctx.kept.forget();
            }
            let keep = cache && keep_list;
            gather::gather(
                snapshot,
                &setup,
                ctx,
                counters,
                skipped,
                keep,
                &mut gathered,
            )
        }
        Gathering::BruteForce => gather::gather_brute_force(snapshot, &setup, ctx, &mut gathered),
    }
    let first = out.len();
    candidates::generate(snapshot, &setup, ctx, &gathered, out, hovered);
    ctx.gathered = gathered;
    // A kept list with primitives near the cursor answers the search around it for little,
    // and a zone could only be small there: measure one where the kept list is empty or
    // missing.
    let near_kept = keep_list && ctx.kept.ball_holds_primitives();
    if cached && !skipped && !near_kept && !out[first..].iter().any(zone::from_ball) {
        zone::measure(snapshot, &setup, ctx, counters);
    }
}

/// The shared procedure: gather, generate, rank (every candidate with `rank_all`, else the
/// winner alone), update the context state.
#[allow(clippy::too_many_arguments)]
fn run(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    position: DVec3,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
    gathering: Gathering,
    update_state: bool,
    rank_all: bool,
    out: &mut Vec<SnapCandidate>,
) -> Result<Option<Snap>> {
    crate::query::check_position(position, "snap")?;
    desc.validate()?;
    out.clear();
    let tolerance = desc.world_tolerance(position)?;
    let mut hovered = Vec::new();
    collect(
        snapshot,
        desc,
        position,
        tolerance,
        ctx,
        counters,
        gathering,
        true,
        out,
        &mut hovered,
    );
    let policy = RankingPolicy {
        priority: desc.priority,
        hysteresis_margin: tolerance * desc.hysteresis,
    };
    if rank_all {
        rank_candidates(&policy, out);
    } else {
        rank_winner(&policy, out);
    }
    let result = out.first().map(|w| {
        to_snap(desc, w, position, tolerance, out.len(), |p| {
            p.distance(position)
        })
    });
    if update_state {
        ctx.remember(out.first().map(SnapIdentity::of), &hovered);
    }
    Ok(result)
}

/// The ray procedure: snap positions along the ray, candidates at each, merged and measured
/// from the sight segment, ranked by [`compare_candidates`].
#[allow(clippy::too_many_arguments)]
fn run_ray(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
    gathering: Gathering,
    update_state: bool,
    out: &mut Vec<SnapCandidate>,
) -> Result<Option<Snap>> {
    desc.validate()?;
    ray.validate()?;
    if let (ToleranceUnit::Pixels, Some(camera)) = (desc.tolerance_unit, &desc.camera) {
        camera.check()?;
    }
    out.clear();
    let brute_force = matches!(gathering, Gathering::BruteForce);
    let primary = ray::primary(snapshot, desc, ray, counters, brute_force)?;
    let primary = match primary {
        Some((p, surface)) => {
            let tolerance = desc.world_tolerance(p)?;
            Some((p, tolerance, surface))
        }
        None => None,
    };
    let sight = ray::sight(
        desc,
        ray,
        primary.and_then(|(_, tol, t)| t.map(|t| (t, tol))),
    );
    let mut positions: Vec<(DVec3, f64)> = Vec::new();
    if let Some((p, tol, _)) = primary {
        positions.push((p, tol));
    }
    let mut more = Vec::new();
    more.extend(ray::plane_crossing(desc, &sight, ray.max_distance));
    more.extend(ray::positions(
        snapshot,
        desc,
        ctx,
        &sight,
        counters,
        brute_force,
    ));
    for p in more {
        if positions.iter().any(|(q, _)| *q == p) {
            continue;
        }
        if let Ok(tol) = desc.world_tolerance(p) {
            positions.push((p, tol));
        }
    }
    let mut found = std::mem::take(&mut ctx.ray_found);
    found.clear();
    let mut hovered_all: Vec<(crate::scene::ObjectId, u32)> = Vec::new();
    let mut hovered = Vec::new();
    for &(p, tol) in &positions {
        collect(
            snapshot,
            desc,
            p,
            tol,
            ctx,
            counters,
            gathering,
            false,
            &mut found,
            &mut hovered,
        );
        for e in &hovered {
            if !hovered_all.contains(e) {
                hovered_all.push(*e);
            }
        }
    }
    ray::merge(&sight, &found, out);
    ctx.ray_found = found;
    let Some(&(cursor, tolerance)) = positions.first() else {
        if update_state {
            ctx.remember(None, &[]);
        }
        return Ok(None);
    };
    let policy = RankingPolicy {
        priority: desc.priority,
        hysteresis_margin: tolerance * desc.hysteresis,
    };
    rank_candidates(&policy, out);
    let result = out.first().map(|w| {
        to_snap(desc, w, cursor, tolerance, out.len(), |p| {
            sight.measure(p - sight.origin).1
        })
    });
    if update_state {
        ctx.remember(out.first().map(SnapIdentity::of), &hovered_all);
    }
    Ok(result)
}

/// Snaps around a world-space cursor position with the scene's trees.
///
/// Updates the context's hover history (for extension and parallel snaps) and the previous
/// winner (for hysteresis).
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] for a non-finite position or invalid settings.
pub fn snap(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    position: DVec3,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
) -> Result<Option<Snap>> {
    let mut out = std::mem::take(&mut ctx.candidates);
    let cache = ctx.coherence;
    let r = run(
        snapshot,
        desc,
        position,
        ctx,
        counters,
        Gathering::Accelerated { cache },
        true,
        // Only the winner is reported: the rest of the ranking is not needed.
        false,
        &mut out,
    );
    ctx.candidates = out;
    r
}

/// Every candidate around a position, ranked (winner first), with the deciding rules.
/// Replaces the contents of `out`. Does not change the context's history or previous
/// winner, so it explains what [`snap`] would do at this position.
///
/// # Errors
/// As [`snap`].
pub fn snap_candidates(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    position: DVec3,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
    out: &mut Vec<SnapCandidate>,
) -> Result<Option<Snap>> {
    let cache = ctx.coherence;
    run(
        snapshot,
        desc,
        position,
        ctx,
        counters,
        Gathering::Accelerated { cache },
        false,
        true,
        out,
    )
}

/// The brute-force snap oracle: the same candidate rules and the same ranking function
/// ([`compare_candidates`]), but every vertex, segment, triangle, feature and special point of
/// every object is tested (no tree at any level). Fills `out` with the ranked candidates and
/// updates the context state like [`snap`] when `update_state` is set.
///
/// # Errors
/// As [`snap`].
pub fn snap_brute_force(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    position: DVec3,
    ctx: &mut SnapContext,
    update_state: bool,
    out: &mut Vec<SnapCandidate>,
) -> Result<Option<Snap>> {
    let mut counters = crate::bvh::TraversalCounters::default();
    run(
        snapshot,
        desc,
        position,
        ctx,
        &mut counters,
        Gathering::BruteForce,
        update_state,
        true,
        out,
    )
}

/// Where a snap ray places the cursor: the first surface it meets, else its crossing with
/// the working plane, else the nearest vertex or edge point within the tolerance of the ray.
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] for an invalid ray or settings.
pub fn snap_ray_position(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    counters: &mut crate::bvh::TraversalCounters,
) -> Result<Option<DVec3>> {
    gather::ray_position(snapshot, desc, ray, counters)
}

/// Snaps where a camera ray points (see "Ray snaps" in the module docs): the point snap runs
/// at the ray's snap positions (the cursor placed by [`snap_ray_position`], the working-plane
/// crossing in front of it, the closest approaches to nearby entities) and the candidates are
/// measured from the ray. [`Snap::cursor`] is the first of those positions (the surface point
/// when the ray meets a surface) and [`Snap::tolerance`] the tolerance there.
///
/// Updates the context's hover history and previous winner like [`snap`].
///
/// # Errors
/// As [`snap_ray_position`] and [`snap`].
pub fn snap_ray(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
) -> Result<Option<Snap>> {
    let mut out = std::mem::take(&mut ctx.candidates);
    let cache = ctx.coherence;
    let r = run_ray(
        snapshot,
        desc,
        ray,
        ctx,
        counters,
        Gathering::Accelerated { cache },
        true,
        &mut out,
    );
    ctx.candidates = out;
    r
}

/// Every candidate of a ray snap, ranked (winner first), with the deciding rules; `distance`
/// is from the ray. Replaces the contents of `out`; does not change the context's history or
/// previous winner.
///
/// # Errors
/// As [`snap_ray`].
pub fn snap_ray_candidates(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    ctx: &mut SnapContext,
    counters: &mut crate::bvh::TraversalCounters,
    out: &mut Vec<SnapCandidate>,
) -> Result<Option<Snap>> {
    let cache = ctx.coherence;
    run_ray(
        snapshot,
        desc,
        ray,
        ctx,
        counters,
        Gathering::Accelerated { cache },
        false,
        out,
    )
}

/// The brute-force ray snap oracle: the same positions, candidate rules, merge and ranking as
/// [`snap_ray`], with every triangle, vertex, segment, feature and special point of every
/// object tested (no tree at any level). Updates the context state like [`snap_ray`] when
/// `update_state` is set.
///
/// # Errors
/// As [`snap_ray`].
pub fn snap_ray_brute_force(
    snapshot: &Snapshot,
    desc: &SnapDesc,
    ray: &Ray,
    ctx: &mut SnapContext,
    update_state: bool,
    out: &mut Vec<SnapCandidate>,
) -> Result<Option<Snap>> {
    let mut counters = crate::bvh::TraversalCounters::default();
    run_ray(
        snapshot,
        desc,
        ray,
        ctx,
        &mut counters,
        Gathering::BruteForce,
        update_state,
        out,
    )
}

impl Cursor {
    /// Runs a snap call with the context's neutral zone on only when the cursor's coherence
    /// option is on too, and counts it in the statistics (a cache hit when the zone skipped
    /// the search around the cursor).
    fn counted_snap<T>(
        &mut self,
        ctx: &mut SnapContext,
        call: impl FnOnce(&mut SnapContext, &mut crate::bvh::TraversalCounters) -> T,
    ) -> T {
        let coherence = ctx.coherence;
        ctx.coherence = coherence && self.options.coherence;
        let hits = ctx.neutral_zone_hits();
        let r = call(ctx, &mut self.scratch.counters);
        ctx.coherence = coherence;
        self.stats.picks += 1;
        if ctx.neutral_zone_hits() > hits {
            self.stats.cache_hits += 1;
        }
        let c = std::mem::take(&mut self.scratch.counters);
        self.stats.exact_computations += c.exact_tests;
        self.stats.nodes_visited += c.nodes_visited;
        r
    }

    /// Snaps around a world-space position. See [`snap()`]. The cursor's pick settings are
    /// not used (the [`SnapDesc`] carries everything); its statistics count the work (a cache
    /// hit when the snap neutral zone skipped the search around the cursor). The neutral zone
    /// is used when both [`SnapContext::coherence`] and the cursor's
    /// [`crate::CursorOptions::coherence`] are on.
    ///
    /// # Errors
    /// As [`snap()`].
    pub fn snap(
        &mut self,
        snapshot: &Snapshot,
        position: DVec3,
        desc: &SnapDesc,
        ctx: &mut SnapContext,
    ) -> Result<Option<Snap>> {
        self.counted_snap(ctx, |ctx, counters| {
            snap(snapshot, desc, position, ctx, counters)
        })
    }

    /// Snaps where a camera ray points. See [`snap_ray()`] and [`Cursor::snap`].
    ///
    /// # Errors
    /// As [`snap_ray()`].
    pub fn snap_ray(
        &mut self,
        snapshot: &Snapshot,
        ray: &Ray,
        desc: &SnapDesc,
        ctx: &mut SnapContext,
    ) -> Result<Option<Snap>> {
        self.counted_snap(ctx, |ctx, counters| {
            snap_ray(snapshot, desc, ray, ctx, counters)
        })
    }

    /// Every candidate around a position, ranked. See [`snap_candidates()`] and
    /// [`Cursor::snap`].
    ///
    /// # Errors
    /// As [`snap_candidates()`].
    pub fn snap_candidates(
        &mut self,
        snapshot: &Snapshot,
        position: DVec3,
        desc: &SnapDesc,
        ctx: &mut SnapContext,
        out: &mut Vec<SnapCandidate>,
    ) -> Result<Option<Snap>> {
        self.counted_snap(ctx, |ctx, counters| {
            snap_candidates(snapshot, desc, position, ctx, counters, out)
        })
    }
}
