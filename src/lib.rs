//! # pickcube
//!
//! Exact, fast answers to *what is the user pointing at, and where should the cursor snap?*
//! for CAD programs, VR applications and game engines.
//!
//! The method is the "pick cube": a cube (or ball) of half-size *pick distance* around a 3D
//! cursor, or placed where a camera ray first meets a surface. Every vertex, edge and face of
//! every object that meets the region is a candidate; a vertex beats an edge and an edge beats
//! a face whatever the distances, and the closest wins within a kind ([`Priority::Topology`]).
//! A pick filter restricts the kinds; when nothing touches the region, an is-inside check tells
//! whether the cursor is inside a closed object.
//!
//! Multi-level bounding-box checks (a top-level tree over objects, one tree per entity kind per
//! mesh, then exact closest points on triangles and segments) make picks fast; results are
//! exact in world space (`f64`) for every invertible affine transform.
//!
//! ```
//! use glam::{DAffine3, DVec3};
//! use pickcube::{Cursor, EntityKind, MeshDesc, PickRequest, Positions, Scene};
//!
//! // A unit square made of two triangles: one face, four edges, four vertices.
//! let positions = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0];
//! let triangles = [0u32, 1, 2, 0, 2, 3];
//! let mut scene = Scene::new();
//! let mesh = scene.add_mesh(&MeshDesc::new(Positions::packed_f32(&positions), &triangles))?;
//! let object = scene.add_object(mesh, DAffine3::IDENTITY, 42)?;
//! let snapshot = scene.commit();
//!
//! let mut cursor = Cursor::new(PickRequest { pick_distance: 0.1, ..PickRequest::default() })?;
//! // Near a corner: the vertex wins over the nearer edge and face points.
//! let hit = cursor.pick(&snapshot, DVec3::new(0.95, 0.93, 0.02))?.expect("a hit");
//! assert_eq!(hit.kind, EntityKind::Vertex);
//! assert_eq!((hit.object, hit.user_data, hit.element), (object, 42, 2));
//! // In the middle: the face.
//! let hit = cursor.pick(&snapshot, DVec3::new(0.5, 0.5, 0.05))?.expect("a hit");
//! assert_eq!(hit.kind, EntityKind::Face);
//! assert!((hit.distance - 0.05).abs() < 1e-12);
//! # Ok::<(), pickcube::Error>(())
//! ```
//!
//! Layout (data flows one way): [`ffi`] (the C ABI, the only `unsafe`) → [`scene`] →
//! [`query`] → `geom` (exact kernels). [`oracle`] holds brute-force references.

pub mod bvh;
pub mod cursor;
mod error;
pub mod ffi;
pub mod geom;
pub mod mesh;
pub mod oracle;
pub mod query;
pub mod scene;
pub mod snap;

/// The README's examples, compiled and run as doctests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
mod readme {}

pub use cursor::{Cursor, CursorOptions, CursorStats};
pub use error::{Error, ErrorKind, Result};
pub use mesh::{Closedness, Mesh, MeshDesc, Polylines, Positions};
pub use query::{
    EntityFilter, EntityKind, Hit, NO_INDEX, PickRequest, Priority, Ray, RegionShape, compare_hits,
};
pub use scene::{MeshId, ObjectId, ObjectInstance, Scene, SharedScene, Snapshot};
pub use snap::{
    EdgeCircle, Snap, SnapCandidate, SnapConstraint, SnapContext, SnapDesc, SnapGuide, SnapMode,
    SnapModes, SnapPoints, SnapPriority, SnapRule, WorkingPlane,
};
