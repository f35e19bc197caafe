//! Scenes: meshes (shared geometry) and objects (a mesh placed by an `f64` affine transform,
//! with a visibility mask and the caller's user data).
//!
//! Edits go to a [`Scene`]; [`Scene::commit`] publishes an immutable [`Snapshot`] that queries
//! read. A query never sees a half-applied edit, and edits never wait for queries.
//! [`SharedScene`] wraps both for many threads: one editor at a time, any number of readers.

mod transform;

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, RwLock};

use glam::{DAffine3, DVec3};

use crate::bvh::{FrozenObjectTree, ObjectTree, outward_f32_box};
use crate::error::{Error, ErrorKind, Result};
use crate::mesh::{Mesh, MeshDesc};

pub use transform::validate_transform;

/// Largest coordinate accepted for query positions, in world units.
///
/// cbindgen:ignore
pub const MAX_POSITION: f64 = 1.0e15;
pub(crate) use transform::min_singular_value;

/// A mesh inside a scene. Generational: a removed mesh's id never becomes valid again (until
/// its slot's 19-bit generation wraps), and an id from another scene is rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshId(u64);

/// An object inside a scene; generational like [`MeshId`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectId(u64);

macro_rules! id_impl {
    ($name:ident) => {
        impl $name {
            /// The raw 64-bit value as passed through the C ABI (never 0).
            pub fn to_raw(self) -> u64 {
                self.0
            }

            /// Wraps a raw value. Validity is checked when the id is used.
            pub fn from_raw(raw: u64) -> Self {
                Self(raw)
            }
        }
    };
}
id_impl!(MeshId);
id_impl!(ObjectId);

/// Bit layout of ids: `[scene tag: 12][kind: 1][generation: 19][slot + 1: 32]`.
const GENERATION_BITS: u32 = 19;
const KIND_OBJECT: u64 = 1 << 51;

static NEXT_SCENE_TAG: AtomicU32 = AtomicU32::new(1);
/// Unique per scene for the life of the process (unlike the 12-bit tag inside ids).
static NEXT_SCENE_SERIAL: AtomicU64 = AtomicU64::new(1);

fn pack_id(tag: u16, object: bool, generation: u32, slot: u32) -> u64 {
    ((tag as u64) << 52)
        | if object { KIND_OBJECT } else { 0 }
        | ((generation as u64 & ((1 << GENERATION_BITS) - 1)) << 32)
        | (slot as u64 + 1)
}

/// Slots with generations: the storage behind generational ids.
#[derive(Debug, Clone)]
struct Slots<T> {
    entries: Vec<(u32, Option<T>)>,
    free: Vec<u32>,
}

impl<T> Default for Slots<T> {
    fn default() -> Self {
        Self {
            entries: Vec::new(),
            free: Vec::new(),
        }
    }
}

impl<T> Slots<T> {
    fn insert(&mut self, value: T) -> (u32, u32) {
        if let Some(slot) = self.free.pop() {
            let entry = &mut self.entries[slot as usize];
            entry.0 = (entry.0 + 1) & ((1 << GENERATION_BITS) - 1);
            entry.1 = Some(value);
            (slot, entry.0)
        } else {
            self.entries.push((0, Some(value)));
            ((self.entries.len() - 1) as u32, 0)
        }
    }

    fn remove(&mut self, slot: u32) -> Option<T> {
        let value = self.entries.get_mut(slot as usize)?.1.take();
        if value.is_some() {
            self.free.push(slot);
        }
        value
    }
}

/// What the scene stores per object.
#[derive(Debug, Clone)]
struct ObjectRecord {
    id: ObjectId,
    mesh_id: MeshId,
    mesh: Arc<Mesh>,
    transform: DAffine3,
    mask: u32,
    user_data: u64,
    /// Commit number at which this object last changed; lets cursor caches keep what an edit
    /// elsewhere could not affect.
    revision: u64,
    in_tree: bool,
}

/// One object as queries see it.
#[derive(Debug, Clone)]
pub struct ObjectInstance {
    pub(crate) id: ObjectId,
    pub(crate) mesh_id: MeshId,
    pub(crate) mesh: Arc<Mesh>,
    /// Mesh-local storage coordinates (relative to the mesh centre) to world.
    pub(crate) to_world: DAffine3,
    /// World to mesh-local storage coordinates.
    pub(crate) from_world: DAffine3,
    /// Lower bound of `|to_world(x) - to_world(y)| / |x - y|`: turns local distances into
    /// world distance bounds for any invertible transform, including non-uniform scale.
    pub(crate) min_scale: f64,
    pub(crate) mask: u32,
    pub(crate) user_data: u64,
    pub(crate) revision: u64,
    /// Exact world bounds of the transformed mesh bounds.
    pub(crate) world_min: DVec3,
    pub(crate) world_max: DVec3,
}

impl ObjectInstance {
    /// The object's id.
    pub fn id(&self) -> ObjectId {
        self.id
    }
    /// The mesh it instances.
    pub fn mesh_id(&self) -> MeshId {
        self.mesh_id
    }
    /// The mesh it instances.
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }
    /// The caller's user data.
    pub fn user_data(&self) -> u64 {
        self.user_data
    }
    /// The visibility mask.
    pub fn mask(&self) -> u32 {
        self.mask
    }
    /// Commit number of the last change to this object.
    pub fn revision(&self) -> u64 {
        self.revision
    }
    /// Exact world bounding box `(min, max)`; `min > max` for an empty mesh.
    pub fn world_bounds(&self) -> (DVec3, DVec3) {
        (self.world_min, self.world_max)
    }
    /// Maps a position given in mesh coordinates (as passed to `add_mesh`) to world space.
    pub fn mesh_to_world(&self, p: DVec3) -> DVec3 {
        self.to_world.transform_point3(p - self.mesh.centre)
    }
}

/// An immutable published state of a scene. Cheap to share (`Arc`); queries read it.
#[derive(Debug, Default)]
pub struct Snapshot {
    /// Indexed by object slot.
    pub(crate) objects: Vec<Option<ObjectInstance>>,
    pub(crate) tree: FrozenObjectTree,
    pub(crate) commit: u64,
    /// The scene this snapshot belongs to (never reused).
    pub(crate) scene_serial: u64,
}

impl Snapshot {
    /// Objects in the snapshot, in slot order.
    pub fn objects(&self) -> impl Iterator<Item = &ObjectInstance> {
        self.objects.iter().flatten()
    }

    /// The object with this id, if it is in the snapshot.
    pub fn object(&self, id: ObjectId) -> Option<&ObjectInstance> {
        let slot = (id.0 & 0xffff_ffff).checked_sub(1)? as usize;
        self.objects.get(slot)?.as_ref().filter(|o| o.id == id)
    }

    /// Identifies the scene this snapshot came from, unique for the life of the process.
    pub fn scene_serial(&self) -> u64 {
        self.scene_serial
    }

    /// How many commits produced this snapshot (0 for the initial empty one).
    pub fn commit_number(&self) -> u64 {
        self.commit
    }

    pub(crate) fn slot(&self, slot: u32) -> Option<&ObjectInstance> {
        self.objects.get(slot as usize)?.as_ref()
    }

    /// Live objects with their slots, in slot order.
    pub(crate) fn slots(&self) -> impl Iterator<Item = (u32, &ObjectInstance)> {
        self.objects
            .iter()
            .enumerate()
            .filter_map(|(slot, o)| o.as_ref().map(|o| (slot as u32, o)))
    }
}

/// A scene being edited. Single-threaded; see [`SharedScene`] for concurrent use.
#[derive(Debug)]
pub struct Scene {
    tag: u16,
    serial: u64,
    meshes: Slots<(MeshId, Arc<Mesh>)>,
    objects: Slots<ObjectRecord>,
    tree: ObjectTree,
    commits: u64,
    published: Arc<Snapshot>,
}

impl Default for Scene {
    fn default() -> Self {
        Self::new()
    }
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Self {
        let tag = (NEXT_SCENE_TAG.fetch_add(1, Ordering::Relaxed) & 0xfff) as u16;
        let serial = NEXT_SCENE_SERIAL.fetch_add(1, Ordering::Relaxed);
        Self {
            tag,
            serial,
            meshes: Slots::default(),
            objects: Slots::default(),
            tree: ObjectTree::default(),
            commits: 0,
            published: Arc::new(Snapshot {
                scene_serial: serial,
                ..Snapshot::default()
            }),
        }
    }

    /// Validates `desc`, builds the mesh's topology and trees, and adds it.
    ///
    /// # Errors
    /// See [`Mesh::new`]. On error the scene is unchanged.
    pub fn add_mesh(&mut self, desc: &MeshDesc<'_>) -> Result<MeshId> {
        let mesh = Mesh::new(desc)?;
        Ok(self.add_built_mesh(mesh))
    }

    /// Adds a mesh built with [`Mesh::new`] (which may run on another thread).
    pub fn add_built_mesh(&mut self, mesh: Arc<Mesh>) -> MeshId {
        let (slot, generation) = self.meshes.insert((MeshId(0), mesh));
        let id = MeshId(pack_id(self.tag, false, generation, slot));
        if let Some(entry) = self.meshes.entries[slot as usize].1.as_mut() {
            entry.0 = id;
        }
        id
    }

    /// Removes a mesh id. Objects already using the mesh keep their geometry; the id can no
    /// longer be used to add objects.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a stale, foreign or malformed id.
    pub fn remove_mesh(&mut self, id: MeshId) -> Result<()> {
        let slot = self.mesh_slot(id, "remove_mesh")?;
        self.meshes.remove(slot);
        Ok(())
    }

    /// The mesh behind an id.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a stale, foreign or malformed id.
    pub fn mesh(&self, id: MeshId) -> Result<&Arc<Mesh>> {
        let slot = self.mesh_slot(id, "mesh")?;
        Ok(&self.meshes.entries[slot as usize]
            .1
            .as_ref()
            .expect("slot checked")
            .1)
    }

    /// Adds an object instancing `mesh` with the given transform (mesh coordinates to world),
    /// visible to every cursor (mask `0xFFFF_FFFF`).
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a bad mesh id; [`ErrorKind::InvalidArgument`] for a
    /// non-finite or singular transform. On error the scene is unchanged.
    pub fn add_object(
        &mut self,
        mesh: MeshId,
        transform: DAffine3,
        user_data: u64,
    ) -> Result<ObjectId> {
        let mesh_slot = self.mesh_slot(mesh, "add_object")?;
        validate_transform(&transform, "add_object: transform")?;
        let mesh_arc = self.meshes.entries[mesh_slot as usize]
            .1
            .as_ref()
            .expect("slot checked")
            .1
            .clone();
        let record = ObjectRecord {
            id: ObjectId(0),
            mesh_id: mesh,
            mesh: mesh_arc,
            transform,
            mask: u32::MAX,
            user_data,
            revision: self.commits + 1,
            in_tree: false,
        };
        let (slot, generation) = self.objects.insert(record);
        let id = ObjectId(pack_id(self.tag, true, generation, slot));
        let record = self.objects.entries[slot as usize]
            .1
            .as_mut()
            .expect("just inserted");
        record.id = id;
        if let Some(aabb) = world_box(&record.mesh, &record.transform) {
            self.tree.insert(slot, outward_f32_box(aabb.0, aabb.1));
            record.in_tree = true;
        }
        Ok(id)
    }

    /// Moves an object. Only its box in the top-level tree changes; no mesh tree is rebuilt.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a bad id; [`ErrorKind::InvalidArgument`] for a
    /// non-finite or singular transform. On error the object keeps its transform.
    pub fn set_transform(&mut self, id: ObjectId, transform: DAffine3) -> Result<()> {
        let slot = self.object_slot(id, "set_transform")?;
        validate_transform(&transform, "set_transform: transform")?;
        let revision = self.commits + 1;
        let record = self.objects.entries[slot as usize]
            .1
            .as_mut()
            .expect("slot checked");
        record.transform = transform;
        record.revision = revision;
        if let Some(aabb) = world_box(&record.mesh, &transform) {
            self.tree.update(slot, outward_f32_box(aabb.0, aabb.1));
        }
        Ok(())
    }

    /// Sets the visibility/layer mask: a cursor sees the object when `mask & cursor_mask != 0`.
    /// Mask 0 hides it from every cursor.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a bad id.
    pub fn set_mask(&mut self, id: ObjectId, mask: u32) -> Result<()> {
        let slot = self.object_slot(id, "set_mask")?;
        let revision = self.commits + 1;
        let record = self.objects.entries[slot as usize]
            .1
            .as_mut()
            .expect("slot checked");
        record.mask = mask;
        record.revision = revision;
        Ok(())
    }

    /// Sets the user data reported with hits.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a bad id.
    pub fn set_user_data(&mut self, id: ObjectId, user_data: u64) -> Result<()> {
        let slot = self.object_slot(id, "set_user_data")?;
        let record = self.objects.entries[slot as usize]
            .1
            .as_mut()
            .expect("slot checked");
        record.user_data = user_data;
        Ok(())
    }

    /// Removes an object.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a bad id.
    pub fn remove_object(&mut self, id: ObjectId) -> Result<()> {
        let slot = self.object_slot(id, "remove_object")?;
        let record = self.objects.remove(slot).expect("slot checked");
        if record.in_tree {
            self.tree.remove(slot);
        }
        Ok(())
    }

    /// The transform of an object.
    ///
    /// # Errors
    /// [`ErrorKind::InvalidHandle`] for a bad id.
    pub fn transform(&self, id: ObjectId) -> Result<DAffine3> {
        let slot = self.object_slot(id, "transform")?;
        Ok(self.objects.entries[slot as usize]
            .1
            .as_ref()
            .expect("slot checked")
            .transform)
    }

    /// Number of live objects.
    pub fn object_count(&self) -> usize {
        self.objects
            .entries
            .iter()
            .filter(|e| e.1.is_some())
            .count()
    }

    /// Publishes the current state as a new snapshot and returns it.
    pub fn commit(&mut self) -> Arc<Snapshot> {
        self.commits += 1;
        let objects = self
            .objects
            .entries
            .iter()
            .map(|(_, record)| record.as_ref().map(instance_of))
            .collect();
        self.published = Arc::new(Snapshot {
            objects,
            tree: self.tree.freeze(),
            commit: self.commits,
            scene_serial: self.serial,
        });
        self.published.clone()
    }

    /// The last committed snapshot.
    pub fn snapshot(&self) -> Arc<Snapshot> {
        self.published.clone()
    }

    fn check_id(&self, raw: u64, object: bool, what: &str, function: &str) -> Result<u32> {
        let bad =
            |why: &str| Error::invalid_handle(format!("{function}: {what} id {raw:#x} {why}"));
        if raw == 0 {
            return Err(bad("is 0 (never valid)"));
        }
        if (raw >> 52) as u16 != self.tag {
            return Err(bad("belongs to another scene"));
        }
        if ((raw & KIND_OBJECT) != 0) != object {
            return Err(bad(if object {
                "is a mesh id, not an object id"
            } else {
                "is an object id, not a mesh id"
            }));
        }
        let slot = (raw & 0xffff_ffff).wrapping_sub(1) as u32; // slot bits 0 -> u32::MAX, never issued
        let generation = ((raw >> 32) & ((1 << GENERATION_BITS) - 1)) as u32;
        let entry = if object {
            self.objects
                .entries
                .get(slot as usize)
                .map(|e| (e.0, e.1.is_some()))
        } else {
            self.meshes
                .entries
                .get(slot as usize)
                .map(|e| (e.0, e.1.is_some()))
        };
        match entry {
            Some((g, true)) if g == generation => Ok(slot),
            Some(_) => Err(bad("is stale (removed)")),
            None => Err(bad("was never issued")),
        }
    }

    fn mesh_slot(&self, id: MeshId, function: &str) -> Result<u32> {
        self.check_id(id.0, false, "mesh", function)
    }

    fn object_slot(&self, id: ObjectId, function: &str) -> Result<u32> {
        self.check_id(id.0, true, "object", function)
    }
}

fn instance_of(record: &ObjectRecord) -> ObjectInstance {
    let to_world = record.transform * DAffine3::from_translation(record.mesh.centre);
    let from_world = to_world.inverse();
    let (world_min, world_max) = world_box(&record.mesh, &record.transform)
        .unwrap_or((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)));
    ObjectInstance {
        id: record.id,
        mesh_id: record.mesh_id,
        mesh: record.mesh.clone(),
        to_world,
        from_world,
        min_scale: min_singular_value(&to_world.matrix3) * (1.0 - 1e-9),
        mask: record.mask,
        user_data: record.user_data,
        revision: record.revision,
        world_min,
        world_max,
    }
}

/// World box of a mesh's bounds under `transform`, or `None` for an empty mesh.
fn world_box(mesh: &Mesh, transform: &DAffine3) -> Option<(DVec3, DVec3)> {
    if mesh.bounds.is_empty() {
        return None;
    }
    let to_world = *transform * DAffine3::from_translation(mesh.centre);
    let (lo, hi) = (mesh.bounds.min.as_dvec3(), mesh.bounds.max.as_dvec3());
    Some(box_to_world(&to_world, lo, hi))
}

/// A world box containing the box `[lo, hi]` of mesh storage coordinates under `to_world`.
pub(crate) fn box_to_world(to_world: &DAffine3, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
    let centre = to_world.transform_point3((lo + hi) * 0.5);
    let half = (hi - lo) * 0.5;
    let m = to_world.matrix3;
    let extent = m.x_axis.abs() * half.x + m.y_axis.abs() * half.y + m.z_axis.abs() * half.z;
    // Widen by a few ulps of the coordinates so rounding never puts geometry outside the box.
    let slack = (centre.abs() + extent) * 4.0 * f64::EPSILON;
    (centre - extent - slack, centre + extent + slack)
}

/// A scene shared between threads: edits and commits are serialized by a mutex; queries read
/// the last published snapshot and never wait for an edit in progress.
#[derive(Debug)]
pub struct SharedScene {
    editor: Mutex<Scene>,
    published: RwLock<Arc<Snapshot>>,
    /// Commit number of `published`, readable without the lock: lets a reader that already
    /// holds the current snapshot keep it without touching the lock or the reference count.
    published_commit: AtomicU64,
    scene_serial: u64,
}

impl Default for SharedScene {
    fn default() -> Self {
        Self::new()
    }
}

impl SharedScene {
    /// An empty shared scene.
    pub fn new() -> Self {
        let scene = Scene::new();
        let snapshot = scene.snapshot();
        Self {
            scene_serial: snapshot.scene_serial,
            published_commit: AtomicU64::new(snapshot.commit),
            editor: Mutex::new(scene),
            published: RwLock::new(snapshot),
        }
    }

    /// Runs `edit` with exclusive access to the editable scene.
    ///
    /// # Errors
    /// [`ErrorKind::Internal`] when an earlier edit panicked (the scene is then poisoned and
    /// refuses further edits), else whatever `edit` returns.
    pub fn edit<R>(&self, edit: impl FnOnce(&mut Scene) -> Result<R>) -> Result<R> {
        let mut scene = self.editor.lock().map_err(|_| {
            Error::new(
                ErrorKind::Internal,
                "scene: an earlier call panicked inside the library; the scene is poisoned",
            )
        })?;
        edit(&mut scene)
    }

    /// Commits the edits and publishes the new snapshot to readers.
    ///
    /// # Errors
    /// [`ErrorKind::Internal`] when the scene is poisoned.
    pub fn commit(&self) -> Result<Arc<Snapshot>> {
        let snapshot = self.edit(|scene| Ok(scene.commit()))?;
        let mut published = self
            .published
            .write()
            .map_err(|_| Error::new(ErrorKind::Internal, "scene: snapshot lock poisoned"))?;
        // Commits are serialized by the editor lock, but two commits may reach this point in
        // either order: keep the newer snapshot.
        if published.commit < snapshot.commit {
            *published = snapshot.clone();
            self.published_commit
                .store(snapshot.commit, Ordering::Release);
        }
        Ok(snapshot)
    }

    /// The last published snapshot through a reader's own cache: when `cached` already holds
    /// it (same scene, same commit), it is returned as is — one atomic load, no lock, no
    /// reference-count traffic, which matters for picks at kilohertz rates. Otherwise the
    /// published snapshot is fetched into `cached`.
    pub fn current_snapshot<'a>(&self, cached: &'a mut Option<Arc<Snapshot>>) -> &'a Arc<Snapshot> {
        let commit = self.published_commit.load(Ordering::Acquire);
        let fresh =
            matches!(cached, Some(s) if s.commit == commit && s.scene_serial == self.scene_serial);
        if !fresh {
            *cached = Some(self.snapshot());
        }
        cached.get_or_insert_with(|| self.snapshot())
    }

    /// The last published snapshot.
    pub fn snapshot(&self) -> Arc<Snapshot> {
        match self.published.read() {
            Ok(guard) => guard.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }
}
