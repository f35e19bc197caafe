//! Random scenes and comparison helpers shared by the integration tests.
#![allow(dead_code)]

use glam::{DAffine3, DQuat, DVec3};
use pickcube::{
    Closedness, EntityFilter, Hit, MeshDesc, MeshId, PickRequest, Polylines, Positions, Priority,
    RegionShape, Scene,
};

/// A small deterministic generator (xorshift64*), so failing seeds reproduce exactly.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub fn vec(&mut self, lo: f64, hi: f64) -> DVec3 {
        DVec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
    /// A coordinate on a coarse grid: creates exact ties, duplicates and degenerate triangles.
    pub fn grid(&mut self, cells: i32) -> f64 {
        (self.below(cells as usize * 2 + 1) as i32 - cells) as f64 * 0.5
    }
    pub fn quat(&mut self) -> DQuat {
        DQuat::from_xyzw(
            self.range(-1.0, 1.0),
            self.range(-1.0, 1.0),
            self.range(-1.0, 1.0),
            self.range(-1.0, 1.0),
        )
        .normalize()
    }
}

/// Owned mesh buffers, so descriptions can borrow them.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    pub positions: Vec<f32>,
    pub triangles: Vec<u32>,
    pub face_ids: Option<Vec<u32>>,
    pub edge_offsets: Option<Vec<u32>>,
    pub edge_indices: Vec<u32>,
    pub vertices: Option<Vec<u32>>,
    pub closed: Closedness,
}

impl MeshData {
    pub fn desc(&self) -> MeshDesc<'_> {
        let mut desc = MeshDesc::new(Positions::packed_f32(&self.positions), &self.triangles)
            .with_closed(self.closed);
        if let Some(f) = &self.face_ids {
            desc = desc.with_face_ids(f);
        }
        if let Some(o) = &self.edge_offsets {
            desc = desc.with_edges(Polylines {
                offsets: o,
                indices: &self.edge_indices,
            });
        }
        if let Some(v) = &self.vertices {
            desc = desc.with_vertices(v);
        }
        desc
    }

    fn push(&mut self, p: DVec3) -> u32 {
        self.positions.extend([p.x as f32, p.y as f32, p.z as f32]);
        (self.positions.len() / 3 - 1) as u32
    }
}

/// An axis-aligned box from `lo` to `hi`: 8 corners, 12 triangles, closed, outward winding.
pub fn box_mesh(lo: DVec3, hi: DVec3) -> MeshData {
    let mut m = MeshData::default();
    for i in 0..8 {
        let p = DVec3::new(
            if i & 1 != 0 { hi.x } else { lo.x },
            if i & 2 != 0 { hi.y } else { lo.y },
            if i & 4 != 0 { hi.z } else { lo.z },
        );
        m.push(p);
    }
    // Faces as quads (outward): -x, +x, -y, +y, -z, +z.
    let quads = [
        [0, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 2, 3, 1],
        [4, 5, 7, 6],
    ];
    for q in quads {
        m.triangles.extend([q[0], q[1], q[2], q[0], q[2], q[3]]);
    }
    m
}

/// A random triangle soup on a coarse grid: ties, duplicate vertices, slivers, degenerate
/// triangles, repeated indices.
pub fn soup_mesh(rng: &mut Rng) -> MeshData {
    let mut m = MeshData::default();
    let n = 3 + rng.below(12);
    for _ in 0..n {
        let p = DVec3::new(rng.grid(3), rng.grid(3), rng.grid(3));
        m.push(p);
    }
    // A duplicate position with another index.
    let dup = DVec3::new(
        m.positions[0] as f64,
        m.positions[1] as f64,
        m.positions[2] as f64,
    );
    m.push(dup);
    let count = (m.positions.len() / 3) as u32;
    let tris = 1 + rng.below(14);
    for _ in 0..tris {
        let a = rng.below(count as usize) as u32;
        let b = rng.below(count as usize) as u32;
        let c = if rng.chance(0.1) {
            a
        } else {
            rng.below(count as usize) as u32
        };
        m.triangles.extend([a, b, c]);
    }
    if rng.chance(0.3) {
        m.face_ids = Some((0..tris).map(|_| rng.below(3) as u32).collect());
    }
    m
}

/// A point cloud (no triangles, no edges): every point is a vertex.
pub fn points_mesh(rng: &mut Rng) -> MeshData {
    let mut m = MeshData::default();
    for _ in 0..(1 + rng.below(20)) {
        let p = if rng.chance(0.5) {
            DVec3::new(rng.grid(3), rng.grid(3), rng.grid(3))
        } else {
            rng.vec(-1.5, 1.5)
        };
        m.push(p);
    }
    m
}

/// Explicit polylines (a wireframe or sketch), some closed.
pub fn wire_mesh(rng: &mut Rng) -> MeshData {
    let mut m = MeshData::default();
    let mut offsets = vec![0u32];
    for _ in 0..(1 + rng.below(4)) {
        let len = 2 + rng.below(5);
        let first = m.push(rng.vec(-1.5, 1.5));
        m.edge_indices.push(first);
        for _ in 1..len {
            let i = m.push(rng.vec(-1.5, 1.5));
            m.edge_indices.push(i);
        }
        if rng.chance(0.3) {
            m.edge_indices.push(first);
        }
        offsets.push(m.edge_indices.len() as u32);
    }
    m.edge_offsets = Some(offsets);
    m
}

/// A wavy grid surface (open) with derived faces and feature edges.
pub fn grid_mesh(rng: &mut Rng) -> MeshData {
    let mut m = MeshData::default();
    let n = 2 + rng.below(5);
    let amp = if rng.chance(0.5) {
        0.0
    } else {
        rng.range(0.0, 0.8)
    };
    for j in 0..=n {
        for i in 0..=n {
            let x = i as f64 / n as f64 * 2.0 - 1.0;
            let y = j as f64 / n as f64 * 2.0 - 1.0;
            let z = if (i + j) % 3 == 0 { amp } else { 0.0 };
            m.push(DVec3::new(x, y, z));
        }
    }
    for j in 0..n as u32 {
        for i in 0..n as u32 {
            let a = j * (n as u32 + 1) + i;
            let b = a + 1;
            let c = a + n as u32 + 1;
            let d = c + 1;
            m.triangles.extend([a, b, d, a, d, c]);
        }
    }
    m
}

pub fn random_mesh(rng: &mut Rng) -> MeshData {
    match rng.below(6) {
        0 => soup_mesh(rng),
        1 => points_mesh(rng),
        2 => wire_mesh(rng),
        3 => grid_mesh(rng),
        4 => box_mesh(rng.vec(-1.5, -0.2), rng.vec(0.2, 1.5)),
        _ => {
            let mut m = box_mesh(DVec3::splat(-1.0), DVec3::splat(1.0));
            if rng.chance(0.5) {
                m.triangles.truncate(m.triangles.len() - 6); // open box
            }
            m
        }
    }
}

/// A random affine transform: rotation, non-uniform scale, sometimes mirrored, translation.
pub fn random_transform(rng: &mut Rng) -> DAffine3 {
    let mut scale = DVec3::new(
        rng.range(0.3, 2.5),
        rng.range(0.3, 2.5),
        rng.range(0.3, 2.5),
    );
    if rng.chance(0.3) {
        scale = DVec3::splat(rng.range(0.5, 2.0));
    }
    if rng.chance(0.25) {
        scale.x = -scale.x;
    }
    let rotation = if rng.chance(0.2) {
        DQuat::IDENTITY
    } else {
        rng.quat()
    };
    let shear = if rng.chance(0.2) {
        DAffine3::from_cols(
            DVec3::X,
            DVec3::new(rng.range(-0.5, 0.5), 1.0, 0.0),
            DVec3::Z,
            DVec3::ZERO,
        )
    } else {
        DAffine3::IDENTITY
    };
    DAffine3::from_scale_rotation_translation(scale, rotation, rng.vec(-2.0, 2.0)) * shear
}

pub struct RandomScene {
    pub scene: Scene,
    pub meshes: Vec<(MeshId, MeshData)>,
}

pub fn random_scene(rng: &mut Rng, offset: DVec3) -> RandomScene {
    let mut scene = Scene::new();
    let mut meshes = Vec::new();
    for _ in 0..(1 + rng.below(3)) {
        let data = random_mesh(rng);
        let id = scene
            .add_mesh(&data.desc())
            .expect("random meshes are valid");
        meshes.push((id, data));
    }
    for k in 0..(1 + rng.below(5)) {
        let mesh = meshes[rng.below(meshes.len())].0;
        let mut transform = random_transform(rng);
        transform.translation += offset;
        let object = scene
            .add_object(mesh, transform, k as u64 * 10 + 7)
            .expect("valid transform");
        if rng.chance(0.15) {
            scene.set_mask(object, 2).expect("live object");
        }
    }
    RandomScene { scene, meshes }
}

pub fn random_request(rng: &mut Rng) -> PickRequest {
    let mut filter = EntityFilter::NONE;
    for f in [
        EntityFilter::VERTEX,
        EntityFilter::EDGE,
        EntityFilter::FACE,
        EntityFilter::INTERIOR,
    ] {
        if rng.chance(0.75) {
            filter = filter | f;
        }
    }
    PickRequest {
        shape: if rng.chance(0.5) {
            RegionShape::Cube
        } else {
            RegionShape::Sphere
        },
        pick_distance: if rng.chance(0.1) {
            0.0
        } else {
            rng.range(0.02, 1.2)
        },
        orientation: if rng.chance(0.6) {
            DQuat::IDENTITY
        } else {
            rng.quat()
        },
        filter,
        priority: if rng.chance(0.5) {
            Priority::Topology
        } else {
            Priority::Nearest
        },
        object_mask: if rng.chance(0.2) { 1 } else { u32::MAX },
    }
}

/// Same entity, same ranking-relevant fields; distances and points within tolerance.
pub fn assert_same_hit(got: Option<&Hit>, want: Option<&Hit>, context: &str) {
    match (got, want) {
        (None, None) => {}
        (Some(g), Some(w)) => {
            assert_eq!(
                (g.kind, g.object, g.element, g.triangle, g.user_data, g.mesh),
                (w.kind, w.object, w.element, w.triangle, w.user_data, w.mesh),
                "{context}: different entity\n got  {g:?}\n want {w:?}"
            );
            let tol = 1e-5 * w.distance.abs().max(1e-3);
            assert!(
                (g.distance - w.distance).abs() <= tol,
                "{context}: distance {} vs {}",
                g.distance,
                w.distance
            );
            assert!(
                g.point.distance(w.point) <= 1e-5 * (1.0 + w.point.length()),
                "{context}: point {} vs {}",
                g.point,
                w.point
            );
            assert!(
                g.normal.distance(w.normal) <= 1e-6,
                "{context}: normal {} vs {}",
                g.normal,
                w.normal
            );
            assert!(
                (g.edge_parameter - w.edge_parameter).abs() <= 1e-6,
                "{context}: edge parameter {} vs {}",
                g.edge_parameter,
                w.edge_parameter
            );
        }
        _ => panic!("{context}: got {got:?}, want {want:?}"),
    }
}
