//! Meshes: validation of untrusted input (the single place where it happens) and topology.
//!
//! A [`MeshDesc`] is a borrowed view of the caller's buffers. [`Mesh::new`] checks every
//! field, copies the geometry into the library's own compact form (`f32` positions relative to
//! the mesh's centre) and derives the pickable entities:
//!
//! * **vertices**: explicit position indices, or by default the end points of edges plus
//!   isolated points (positions used by no triangle and no edge);
//! * **edges**: explicit polylines, or by default the feature edges (boundary edges, edges
//!   between different explicit faces, and edges whose dihedral angle exceeds the feature
//!   angle), chained into polylines that break at junctions and at sharp turns;
//! * **faces**: explicit face ids per triangle, or by default groups of coplanar adjacent
//!   triangles, so a quad or a planar CAD face is one face.
//!
//! Element ids reported by picks are: the position index for a vertex, the polyline index for
//! an edge, and the face id for a face.

mod topology;

use std::sync::Arc;

use glam::{DVec3, Vec3};

use crate::bvh::{EntityTrees, LocalAabb};
use crate::error::{Error, ErrorKind, Result};

pub use topology::Topology;
pub(crate) use topology::TreeInputs;

/// Coordinates larger than this (after subtracting the mesh centre) are rejected: beyond it
/// `f32` local storage loses more than about a millionth of the extent.
///
/// cbindgen:ignore
pub const MAX_COORDINATE: f64 = 1.0e15;

/// Vertex positions as a strided view of the caller's array.
///
/// `stride` counts elements (`f32` or `f64`), not bytes: position `i` is
/// `data[i * stride .. i * stride + 3]`. `stride` 3 is tightly packed; Unity's `Vector3[]` and
/// interleaved vertex buffers use larger strides.
#[derive(Clone, Copy, Debug)]
pub enum Positions<'a> {
    /// Single-precision positions.
    F32 {
        /// The backing array.
        data: &'a [f32],
        /// Elements from one position to the next (≥ 3).
        stride: usize,
        /// Number of positions.
        count: usize,
    },
    /// Double-precision positions (CAD kernels).
    F64 {
        /// The backing array.
        data: &'a [f64],
        /// Elements from one position to the next (≥ 3).
        stride: usize,
        /// Number of positions.
        count: usize,
    },
}

impl<'a> Positions<'a> {
    /// Tightly packed `f32` triples.
    pub fn packed_f32(data: &'a [f32]) -> Self {
        Positions::F32 {
            data,
            stride: 3,
            count: data.len() / 3,
        }
    }

    /// Tightly packed `f64` triples.
    pub fn packed_f64(data: &'a [f64]) -> Self {
        Positions::F64 {
            data,
            stride: 3,
            count: data.len() / 3,
        }
    }

    /// Number of positions.
    pub fn count(&self) -> usize {
        match *self {
            Positions::F32 { count, .. } | Positions::F64 { count, .. } => count,
        }
    }

    fn get(&self, i: usize) -> DVec3 {
        match *self {
            Positions::F32 { data, stride, .. } => {
                let o = i * stride;
                DVec3::new(data[o] as f64, data[o + 1] as f64, data[o + 2] as f64)
            }
            Positions::F64 { data, stride, .. } => {
                let o = i * stride;
                DVec3::new(data[o], data[o + 1], data[o + 2])
            }
        }
    }

    fn validate_layout(&self) -> Result<()> {
        let (len, stride, count) = match *self {
            Positions::F32 {
                data,
                stride,
                count,
            } => (data.len(), stride, count),
            Positions::F64 {
                data,
                stride,
                count,
            } => (data.len(), stride, count),
        };
        if count == 0 {
            return Ok(());
        }
        if stride < 3 {
            return Err(Error::invalid(format!(
                "add_mesh: positions stride = {stride} elements is smaller than one position (3)"
            )));
        }
        let needed = (count - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(3))
            .ok_or_else(|| {
                Error::new(
                    ErrorKind::OutOfMemory,
                    format!("add_mesh: positions count {count} × stride {stride} overflows"),
                )
            })?;
        if needed > len {
            return Err(Error::invalid(format!(
                "add_mesh: positions buffer holds {len} elements, {count} positions at stride {stride} need {needed}"
            )));
        }
        if count > u32::MAX as usize {
            return Err(Error::invalid(format!(
                "add_mesh: positions count = {count} exceeds the 32-bit index range"
            )));
        }
        Ok(())
    }
}

/// Polylines as offsets into one index array: edge `e` is `indices[offsets[e] .. offsets[e+1]]`.
///
/// `offsets` has `edge_count + 1` entries, starts at 0 and never decreases; each polyline
/// has at least two points. A closed loop repeats its first index at the end.
#[derive(Clone, Copy, Debug)]
pub struct Polylines<'a> {
    /// `edge_count + 1` offsets into `indices`.
    pub offsets: &'a [u32],
    /// Position indices of all polylines, one after the other.
    pub indices: &'a [u32],
}

/// Whether a mesh bounds a solid, which enables the is-inside check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Closedness {
    /// Closed when every edge is shared by an even, non-zero number of triangles.
    #[default]
    Auto,
    /// The caller asserts the mesh is closed.
    Closed,
    /// Never closed: no inside check.
    Open,
}

/// A borrowed description of a mesh. Build one with [`MeshDesc::new`] and the `with_*` setters.
#[derive(Clone, Copy, Debug)]
pub struct MeshDesc<'a> {
    /// Vertex positions (mesh-local coordinates).
    pub positions: Positions<'a>,
    /// Triangles as index triples into `positions`; length a multiple of 3. May be empty.
    pub triangles: &'a [u32],
    /// Optional face id per triangle (a B-rep face or polygon spans many triangles).
    pub face_ids: Option<&'a [u32]>,
    /// Optional explicit edges; by default feature edges are derived.
    pub edges: Option<Polylines<'a>>,
    /// Optional explicit vertices as position indices; by default edge end points and
    /// isolated points.
    pub vertices: Option<&'a [u32]>,
    /// Dihedral angle in degrees above which an edge between two triangles is a feature edge.
    pub feature_angle_degrees: f64,
    /// Largest angle in degrees between triangle normals that still counts as coplanar when
    /// faces are derived.
    pub coplanar_angle_degrees: f64,
    /// Closed-mesh flag or auto-detection.
    pub closed: Closedness,
}

impl<'a> MeshDesc<'a> {
    /// Default feature angle: 30°.
    ///
    /// cbindgen:ignore
    pub const DEFAULT_FEATURE_ANGLE_DEGREES: f64 = 30.0;
    /// Default coplanarity tolerance: 0.05°.
    ///
    /// cbindgen:ignore
    pub const DEFAULT_COPLANAR_ANGLE_DEGREES: f64 = 0.05;

    /// A description with the given positions and triangles and every option at its default.
    pub fn new(positions: Positions<'a>, triangles: &'a [u32]) -> Self {
        Self {
            positions,
            triangles,
            face_ids: None,
            edges: None,
            vertices: None,
            feature_angle_degrees: Self::DEFAULT_FEATURE_ANGLE_DEGREES,
            coplanar_angle_degrees: Self::DEFAULT_COPLANAR_ANGLE_DEGREES,
            closed: Closedness::Auto,
        }
    }

    /// Sets explicit face ids, one per triangle.
    pub fn with_face_ids(mut self, face_ids: &'a [u32]) -> Self {
        self.face_ids = Some(face_ids);
        self
    }

    /// Sets explicit polyline edges.
    pub fn with_edges(mut self, edges: Polylines<'a>) -> Self {
        self.edges = Some(edges);
        self
    }

    /// Sets explicit vertices (position indices).
    pub fn with_vertices(mut self, vertices: &'a [u32]) -> Self {
        self.vertices = Some(vertices);
        self
    }

    /// Sets the feature angle in degrees.
    pub fn with_feature_angle(mut self, degrees: f64) -> Self {
        self.feature_angle_degrees = degrees;
        self
    }

    /// Sets the closed-mesh mode.
    pub fn with_closed(mut self, closed: Closedness) -> Self {
        self.closed = closed;
        self
    }
}

/// A validated, immutable mesh: the library's own copy of the geometry, its topology and its
/// trees. Shared between every object that instances it.
#[derive(Debug)]
pub struct Mesh {
    /// Centre of the input bounding box, in the input's (f64) coordinates.
    pub(crate) centre: DVec3,
    /// Positions relative to `centre`.
    pub(crate) positions: Vec<Vec3>,
    pub(crate) topology: Topology,
    pub(crate) trees: EntityTrees,
    /// Bounds of every entity, relative to `centre`.
    pub(crate) bounds: LocalAabb,
    pub(crate) closed: bool,
    pub(crate) triangle_count: usize,
}

impl Mesh {
    /// The largest coordinate magnitude of the mesh's local bounds: the scale of its storage
    /// coordinates, which the queries' rounding allowances grow with.
    pub(crate) fn local_extent(&self) -> f32 {
        self.bounds
            .min
            .abs()
            .max(self.bounds.max.abs())
            .max_element()
    }

    /// Validates `desc` and builds the mesh. On error nothing is kept.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidArgument`] naming the field, index and value for: a triangle index
    /// count that is not a multiple of 3, an index out of range, a non-finite or too large
    /// coordinate, a face id count different from the triangle count, malformed polyline
    /// offsets, a bad stride, a feature angle outside `[0, 180]`.
    pub fn new(desc: &MeshDesc<'_>) -> Result<Arc<Mesh>> {
        let vertex_count = validate(desc)?;
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for i in 0..vertex_count {
            let p = desc.positions.get(i);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let centre = if vertex_count == 0 {
            DVec3::ZERO
        } else {
            (lo + hi) * 0.5
        };
        let mut positions = Vec::new();
        positions
            .try_reserve_exact(vertex_count)
            .map_err(|_| Error::new(ErrorKind::OutOfMemory, "add_mesh: positions"))?;
        for i in 0..vertex_count {
            let local = desc.positions.get(i) - centre;
            if local.abs().max_element() > MAX_COORDINATE {
                return Err(Error::invalid(format!(
                    "add_mesh: positions[{i}] = ({}, {}, {}) is farther than {MAX_COORDINATE:e} from the mesh centre",
                    local.x + centre.x,
                    local.y + centre.y,
                    local.z + centre.z
                )));
            }
            positions.push(local.as_vec3());
        }
        let triangles: Vec<[u32; 3]> = desc
            .triangles
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let (topology, inputs) = Topology::derive(desc, &positions, &triangles)?;
        let closed = match desc.closed {
            Closedness::Auto => topology.auto_closed,
            Closedness::Closed => !triangles.is_empty(),
            Closedness::Open => false,
        };
        let trees = EntityTrees::build(&positions, &triangles, &topology, &inputs);
        let bounds = trees.bounds();
        Ok(Arc::new(Mesh {
            centre,
            positions,
            topology,
            trees,
            bounds,
            closed,
            triangle_count: triangles.len(),
        }))
    }

    /// Number of triangles given.
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    /// Number of positions given.
    pub fn position_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of vertex entities (pickable points).
    pub fn vertex_count(&self) -> usize {
        self.trees.vertex_points.len()
    }

    /// Number of edge entities (polylines).
    pub fn edge_count(&self) -> usize {
        self.topology.edge_count()
    }

    /// Number of distinct faces.
    pub fn face_count(&self) -> usize {
        self.topology.face_count
    }

    /// Whether the is-inside check applies to this mesh.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Bytes the library holds for this mesh: geometry, topology and trees.
    pub fn memory_bytes(&self) -> usize {
        self.positions.capacity() * std::mem::size_of::<Vec3>()
            + self.topology.memory_bytes()
            + self.trees.memory_bytes()
    }
}

/// Checks every field of `desc`; returns the vertex count.
fn validate(desc: &MeshDesc<'_>) -> Result<usize> {
    desc.positions.validate_layout()?;
    let vertex_count = desc.positions.count();
    for i in 0..vertex_count {
        let p = desc.positions.get(i);
        for (axis, value) in [(0, p.x), (1, p.y), (2, p.z)] {
            if !value.is_finite() {
                return Err(Error::invalid(format!(
                    "add_mesh: positions[{i}] component {axis} = {value} is not finite"
                )));
            }
            if value.abs() > MAX_COORDINATE {
                return Err(Error::invalid(format!(
                    "add_mesh: positions[{i}] component {axis} = {value:e} exceeds the coordinate limit {MAX_COORDINATE:e}"
                )));
            }
        }
    }
    if desc.triangles.len() % 3 != 0 {
        return Err(Error::invalid(format!(
            "add_mesh: triangle index count = {} is not a multiple of 3",
            desc.triangles.len()
        )));
    }
    check_indices("triangles", desc.triangles, vertex_count, true)?;
    let triangle_count = desc.triangles.len() / 3;
    if let Some(face_ids) = desc.face_ids {
        if face_ids.len() != triangle_count {
            return Err(Error::invalid(format!(
                "add_mesh: face_ids count = {} differs from the triangle count {triangle_count}",
                face_ids.len()
            )));
        }
    }
    if let Some(edges) = desc.edges {
        if edges.offsets.is_empty() {
            return Err(Error::invalid(
                "add_mesh: edge_offsets is empty; it needs edge_count + 1 entries starting at 0",
            ));
        }
        if edges.offsets[0] != 0 {
            return Err(Error::invalid(format!(
                "add_mesh: edge_offsets[0] = {} must be 0",
                edges.offsets[0]
            )));
        }
        for e in 0..edges.offsets.len() - 1 {
            let (start, end) = (edges.offsets[e], edges.offsets[e + 1]);
            if end < start.saturating_add(2) {
                return Err(Error::invalid(format!(
                    "add_mesh: edge {e} spans edge_offsets[{e}] = {start} to edge_offsets[{}] = {end}; a polyline needs at least 2 points",
                    e + 1
                )));
            }
        }
        let last = *edges.offsets.last().unwrap_or(&0) as usize;
        if last != edges.indices.len() {
            return Err(Error::invalid(format!(
                "add_mesh: edge_offsets[{}] = {last} differs from the edge index count {}",
                edges.offsets.len() - 1,
                edges.indices.len()
            )));
        }
        check_indices("edge_indices", edges.indices, vertex_count, false)?;
    }
    if let Some(vertices) = desc.vertices {
        check_indices("vertices", vertices, vertex_count, false)?;
    }
    let angle = desc.feature_angle_degrees;
    if !(0.0..=180.0).contains(&angle) {
        return Err(Error::invalid(format!(
            "add_mesh: feature_angle_degrees = {angle} is outside [0, 180]"
        )));
    }
    let coplanar = desc.coplanar_angle_degrees;
    if !(0.0..=90.0).contains(&coplanar) {
        return Err(Error::invalid(format!(
            "add_mesh: coplanar_angle_degrees = {coplanar} is outside [0, 90]"
        )));
    }
    Ok(vertex_count)
}

fn check_indices(name: &str, indices: &[u32], vertex_count: usize, triangles: bool) -> Result<()> {
    for (i, &index) in indices.iter().enumerate() {
        if index as usize >= vertex_count {
            let location = if triangles {
                format!(" (triangle {}, corner {})", i / 3, i % 3)
            } else {
                String::new()
            };
            return Err(Error::invalid(format!(
                "add_mesh: {name}[{i}] = {index}{location} >= vertex count {vertex_count}"
            )));
        }
    }
    Ok(())
}
