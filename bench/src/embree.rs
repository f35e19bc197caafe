//! Embree 3.13 through its C API: hand-written declarations of the few functions and structs
//! the anchors benchmark needs (`/usr/include/embree3/*.h`, Debian's 3.13.5 build with
//! `RTC_MAX_INSTANCE_LEVEL_COUNT == 1` and `RTC_MIN_WIDTH == 0`), and a safe wrapper.
//!
//! Pitfalls handled here (`perf_anchors.md` §2): `RTCPointQuery` is `x, y, z, time, radius`
//! in the header (the docs show `radius` before `time`); `RTCPointQuery`, its context, its
//! callback arguments, `RTCRay` and `RTCHit` are 16-byte aligned; the point-query callback is
//! called for every primitive of every visited leaf, so it computes the distance itself from
//! our own pointers to the geometry (no Embree calls inside it); the vertex buffer has 16
//! bytes of tail padding.

#![allow(unsafe_code)]

use std::ffi::{c_char, c_void};
use std::sync::atomic::{AtomicI64, Ordering};

use glam::{DAffine3, DVec3};

type RtcDevice = *mut c_void;
type RtcScene = *mut c_void;
type RtcGeometry = *mut c_void;

/// `RTC_INVALID_GEOMETRY_ID`.
pub const INVALID: u32 = u32::MAX;

const GEOMETRY_TYPE_TRIANGLE: u32 = 0;
const GEOMETRY_TYPE_INSTANCE: u32 = 121;
const BUFFER_TYPE_INDEX: u32 = 0;
const BUFFER_TYPE_VERTEX: u32 = 1;
const FORMAT_UINT3: u32 = 0x5003;
const FORMAT_FLOAT3: u32 = 0x9003;
const FORMAT_FLOAT3X4_COLUMN_MAJOR: u32 = 0x9234;
/// `RTCBuildQuality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum BuildQuality {
    /// `RTC_BUILD_QUALITY_LOW`.
    Low = 0,
    /// `RTC_BUILD_QUALITY_MEDIUM` (the default).
    Medium = 1,
}
const SCENE_FLAG_DYNAMIC: u32 = 1;

#[repr(C, align(16))]
struct RtcPointQuery {
    x: f32,
    y: f32,
    z: f32,
    time: f32,
    radius: f32,
}

#[repr(C, align(16))]
struct RtcPointQueryContext {
    world2inst: [[f32; 16]; 1],
    inst2world: [[f32; 16]; 1],
    inst_id: [u32; 1],
    inst_stack_size: u32,
}

#[repr(C, align(16))]
struct RtcPointQueryFunctionArguments {
    query: *mut RtcPointQuery,
    user_ptr: *mut c_void,
    prim_id: u32,
    geom_id: u32,
    context: *mut RtcPointQueryContext,
    similarity_scale: f32,
}

type RtcPointQueryFunction = unsafe extern "C" fn(*mut RtcPointQueryFunctionArguments) -> bool;
type RtcMemoryMonitorFunction = unsafe extern "C" fn(*mut c_void, isize, bool) -> bool;

#[repr(C)]
struct RtcIntersectContext {
    flags: u32,
    filter: *const c_void,
    inst_id: [u32; 1],
}

#[repr(C, align(16))]
struct RtcRay {
    org_x: f32,
    org_y: f32,
    org_z: f32,
    tnear: f32,
    dir_x: f32,
    dir_y: f32,
    dir_z: f32,
    time: f32,
    tfar: f32,
    mask: u32,
    id: u32,
    flags: u32,
}

#[repr(C, align(16))]
struct RtcHit {
    ng_x: f32,
    ng_y: f32,
    ng_z: f32,
    u: f32,
    v: f32,
    prim_id: u32,
    geom_id: u32,
    inst_id: [u32; 1],
}

#[repr(C)]
struct RtcRayHit {
    ray: RtcRay,
    hit: RtcHit,
}

const _: () = {
    assert!(std::mem::size_of::<RtcPointQuery>() == 32);
    assert!(std::mem::align_of::<RtcPointQuery>() == 16);
    assert!(std::mem::size_of::<RtcPointQueryContext>() == 144);
    assert!(std::mem::size_of::<RtcRay>() == 48);
    assert!(std::mem::size_of::<RtcHit>() == 32);
    assert!(std::mem::size_of::<RtcRayHit>() == 80);
    assert!(std::mem::align_of::<RtcRayHit>() == 16);
    assert!(std::mem::size_of::<RtcIntersectContext>() == 24);
};

unsafe extern "C" {
    fn rtcNewDevice(config: *const c_char) -> RtcDevice;
    fn rtcReleaseDevice(device: RtcDevice);
    fn rtcGetDeviceError(device: RtcDevice) -> u32;
    fn rtcSetDeviceMemoryMonitorFunction(
        device: RtcDevice,
        monitor: Option<RtcMemoryMonitorFunction>,
        user_ptr: *mut c_void,
    );
    fn rtcNewScene(device: RtcDevice) -> RtcScene;
    fn rtcReleaseScene(scene: RtcScene);
    fn rtcSetSceneBuildQuality(scene: RtcScene, quality: u32);
    fn rtcSetSceneFlags(scene: RtcScene, flags: u32);
    fn rtcCommitScene(scene: RtcScene);
    fn rtcAttachGeometry(scene: RtcScene, geometry: RtcGeometry) -> u32;
    fn rtcNewGeometry(device: RtcDevice, kind: u32) -> RtcGeometry;
    fn rtcReleaseGeometry(geometry: RtcGeometry);
    fn rtcCommitGeometry(geometry: RtcGeometry);
    fn rtcSetGeometryBuildQuality(geometry: RtcGeometry, quality: u32);
    fn rtcSetSharedGeometryBuffer(
        geometry: RtcGeometry,
        kind: u32,
        slot: u32,
        format: u32,
        ptr: *const c_void,
        byte_offset: usize,
        byte_stride: usize,
        item_count: usize,
    );
    fn rtcSetGeometryInstancedScene(geometry: RtcGeometry, scene: RtcScene);
    fn rtcSetGeometryTransform(geometry: RtcGeometry, time_step: u32, format: u32, xfm: *const f32);
    fn rtcPointQuery(
        scene: RtcScene,
        query: *mut RtcPointQuery,
        context: *mut RtcPointQueryContext,
        function: Option<RtcPointQueryFunction>,
        user_ptr: *mut c_void,
    ) -> bool;
    fn rtcIntersect1(scene: RtcScene, context: *mut RtcIntersectContext, rayhit: *mut RtcRayHit);
}

/// Counts the bytes Embree holds (its memory monitor callback).
unsafe extern "C" fn monitor(user: *mut c_void, bytes: isize, _post: bool) -> bool {
    // SAFETY: `user` is the `AtomicI64` of the device, which outlives it.
    let counter = unsafe { &*(user as *const AtomicI64) };
    counter.fetch_add(bytes as i64, Ordering::Relaxed);
    true
}

/// An Embree device with one thread and a memory counter.
pub struct Device {
    device: RtcDevice,
    bytes: Box<AtomicI64>,
}

impl Device {
    /// `rtcNewDevice("threads=1")`, or `None` when Embree refuses.
    pub fn new() -> Option<Self> {
        // SAFETY: a NUL-terminated configuration string.
        let device = unsafe { rtcNewDevice(c"threads=1".as_ptr()) };
        if device.is_null() {
            return None;
        }
        let bytes = Box::new(AtomicI64::new(0));
        // SAFETY: live device; the counter lives as long as the device (dropped after it).
        unsafe {
            rtcSetDeviceMemoryMonitorFunction(
                device,
                Some(monitor),
                &*bytes as *const AtomicI64 as *mut c_void,
            )
        };
        Some(Self { device, bytes })
    }

    /// Bytes Embree holds right now (memory monitor).
    pub fn bytes(&self) -> i64 {
        self.bytes.load(Ordering::Relaxed)
    }

    fn check(&self, what: &str) {
        // SAFETY: live device.
        let error = unsafe { rtcGetDeviceError(self.device) };
        assert_eq!(error, 0, "Embree error {error} after {what}");
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: live device, released once; scenes hold their own references.
        unsafe { rtcReleaseDevice(self.device) };
    }
}

/// One triangle mesh's data, owned here (Embree shares it: `rtcSetSharedGeometryBuffer`).
struct MeshData {
    /// xyz per vertex plus 4 floats of tail padding.
    positions: Vec<f32>,
    triangles: Vec<u32>,
}

/// A scene of one triangle mesh, built with the given quality.
pub struct EmbreeMesh {
    scene: RtcScene,
    data: Box<MeshData>,
    /// Embree's bytes for this scene (monitor delta over the build).
    pub bvh_bytes: i64,
}

/// Point-query state handed to the callback.
#[repr(C)]
struct Closest {
    positions: *const f32,
    triangles: *const u32,
    /// The query in f64 (Embree's own copy is f32).
    query: DVec3,
    /// Per instance: world-to-local transforms (empty for a one-level scene).
    from_world: *const DAffine3,
    best: f64,
    prim: u32,
    inst: u32,
    calls: u64,
}

/// The callback: exact closest point on the triangle, in f64 from the shared f32 vertices.
unsafe extern "C" fn closest_triangle(args: *mut RtcPointQueryFunctionArguments) -> bool {
    // SAFETY: Embree passes valid arguments; `user_ptr` is our `Closest`, alive during the
    // query; its pointers cover the mesh the primitive belongs to.
    unsafe {
        let args = &mut *args;
        let state = &mut *(args.user_ptr as *mut Closest);
        state.calls += 1;
        let context = &*args.context;
        let (p, inst) = if context.inst_stack_size > 0 {
            let inst = context.inst_id[0];
            (
                (*state.from_world.add(inst as usize)).transform_point3(state.query),
                inst,
            )
        } else {
            (state.query, INVALID)
        };
        let t = state.triangles.add(3 * args.prim_id as usize);
        let v = |i: u32| {
            let q = state.positions.add(3 * i as usize);
            DVec3::new(*q as f64, *q.add(1) as f64, *q.add(2) as f64)
        };
        let (a, b, c) = (v(*t), v(*t.add(1)), v(*t.add(2)));
        let (q, _) = pickcube::geom::closest_point_on_triangle(p, a, b, c);
        // Rigid instances only (similarity scale 1): local distances are world distances.
        let d = q.distance(p);
        let query = &mut *args.query;
        if d <= query.radius as f64 && d < state.best {
            state.best = d;
            state.prim = args.prim_id;
            state.inst = inst;
            // Slightly above d in f32, so rounding never culls the node holding the winner.
            query.radius = (d as f32) * (1.0 + 4.0 * f32::EPSILON) + f32::MIN_POSITIVE;
            return true;
        }
        false
    }
}

fn point_query(
    scene: RtcScene,
    p: DVec3,
    radius: f64,
    positions: *const f32,
    triangles: *const u32,
    from_world: *const DAffine3,
) -> (Option<(f64, u32, u32)>, u64) {
    let mut query = RtcPointQuery {
        x: p.x as f32,
        y: p.y as f32,
        z: p.z as f32,
        time: 0.0,
        radius: (radius as f32) * (1.0 + 4.0 * f32::EPSILON),
    };
    let mut context = RtcPointQueryContext {
        world2inst: [[0.0; 16]; 1],
        inst2world: [[0.0; 16]; 1],
        inst_id: [INVALID],
        inst_stack_size: 0,
    };
    let mut state = Closest {
        positions,
        triangles,
        query: p,
        from_world,
        best: f64::INFINITY,
        prim: INVALID,
        inst: INVALID,
        calls: 0,
    };
    // SAFETY: committed scene; aligned query and context; `state` outlives the call.
    unsafe {
        rtcPointQuery(
            scene,
            &mut query,
            &mut context,
            Some(closest_triangle),
            &mut state as *mut Closest as *mut c_void,
        )
    };
    let found = (state.prim != INVALID && state.best <= radius)
        .then_some((state.best, state.prim, state.inst));
    (found, state.calls)
}

fn new_triangle_geometry(device: &Device, data: &MeshData, quality: BuildQuality) -> RtcGeometry {
    let vertex_count = (data.positions.len() - 4) / 3;
    // SAFETY: live device; the shared buffers live in `data`, which outlives the geometry's
    // scene (both are owned by the same wrapper and the scene is released first).
    unsafe {
        let geometry = rtcNewGeometry(device.device, GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geometry, quality as u32);
        rtcSetSharedGeometryBuffer(
            geometry,
            BUFFER_TYPE_VERTEX,
            0,
            FORMAT_FLOAT3,
            data.positions.as_ptr().cast(),
            0,
            12,
            vertex_count,
        );
        rtcSetSharedGeometryBuffer(
            geometry,
            BUFFER_TYPE_INDEX,
            0,
            FORMAT_UINT3,
            data.triangles.as_ptr().cast(),
            0,
            12,
            data.triangles.len() / 3,
        );
        rtcCommitGeometry(geometry);
        geometry
    }
}

fn mesh_data(positions: &[f32], triangles: &[u32]) -> Box<MeshData> {
    let mut padded = Vec::with_capacity(positions.len() + 4);
    padded.extend_from_slice(positions);
    padded.extend_from_slice(&[0.0; 4]);
    Box::new(MeshData {
        positions: padded,
        triangles: triangles.to_vec(),
    })
}

impl EmbreeMesh {
    /// A one-geometry scene, built (`rtcCommitScene`) with `quality`.
    pub fn build(
        device: &Device,
        positions: &[f32],
        triangles: &[u32],
        quality: BuildQuality,
    ) -> Self {
        let data = mesh_data(positions, triangles);
        let before = device.bytes();
        // SAFETY: live device; the geometry is attached then released (the scene keeps it).
        let scene = unsafe {
            let scene = rtcNewScene(device.device);
            rtcSetSceneBuildQuality(scene, quality as u32);
            let geometry = new_triangle_geometry(device, &data, quality);
            rtcAttachGeometry(scene, geometry);
            rtcReleaseGeometry(geometry);
            rtcCommitScene(scene);
            scene
        };
        device.check("building a triangle scene");
        let bvh_bytes = device.bytes() - before;
        Self {
            scene,
            data,
            bvh_bytes,
        }
    }

    /// `rtcPointQuery` with the closest-triangle callback: the nearest triangle within
    /// `radius` as (distance, triangle), and the callback invocations.
    pub fn closest(&self, p: DVec3, radius: f64) -> (Option<(f64, u32)>, u64) {
        let (found, calls) = point_query(
            self.scene,
            p,
            radius,
            self.data.positions.as_ptr(),
            self.data.triangles.as_ptr(),
            std::ptr::null(),
        );
        (found.map(|(d, t, _)| (d, t)), calls)
    }

    /// `rtcIntersect1`: distance along the (normalised) ray to the first hit, and the
    /// triangle.
    pub fn ray(&self, origin: DVec3, direction: DVec3) -> Option<(f64, u32)> {
        let d = direction.normalize();
        let mut context = RtcIntersectContext {
            flags: 0,
            filter: std::ptr::null(),
            inst_id: [INVALID],
        };
        let mut rayhit = RtcRayHit {
            ray: RtcRay {
                org_x: origin.x as f32,
                org_y: origin.y as f32,
                org_z: origin.z as f32,
                tnear: 0.0,
                dir_x: d.x as f32,
                dir_y: d.y as f32,
                dir_z: d.z as f32,
                time: 0.0,
                tfar: f32::INFINITY,
                mask: u32::MAX,
                id: 0,
                flags: 0,
            },
            hit: RtcHit {
                ng_x: 0.0,
                ng_y: 0.0,
                ng_z: 0.0,
                u: 0.0,
                v: 0.0,
                prim_id: INVALID,
                geom_id: INVALID,
                inst_id: [INVALID],
            },
        };
        // SAFETY: committed scene; aligned, initialised context and ray/hit.
        unsafe { rtcIntersect1(self.scene, &mut context, &mut rayhit) };
        (rayhit.hit.geom_id != INVALID).then_some((rayhit.ray.tfar as f64, rayhit.hit.prim_id))
    }
}

impl Drop for EmbreeMesh {
    fn drop(&mut self) {
        // SAFETY: live scene, released once, before `data` is dropped.
        unsafe { rtcReleaseScene(self.scene) };
    }
}

/// Two levels: one mesh scene (BLAS) instanced `n` times in a dynamic top-level scene.
pub struct EmbreeInstances {
    top: RtcScene,
    blas: RtcScene,
    instances: Vec<RtcGeometry>,
    from_world: Vec<DAffine3>,
    data: Box<MeshData>,
    /// Embree's bytes for both levels (monitor delta over the build).
    pub bvh_bytes: i64,
}

fn column_major_3x4(t: &DAffine3) -> [f32; 12] {
    let m = t.matrix3;
    let c = t.translation;
    [
        m.x_axis.x as f32,
        m.x_axis.y as f32,
        m.x_axis.z as f32,
        m.y_axis.x as f32,
        m.y_axis.y as f32,
        m.y_axis.z as f32,
        m.z_axis.x as f32,
        m.z_axis.y as f32,
        m.z_axis.z as f32,
        c.x as f32,
        c.y as f32,
        c.z as f32,
    ]
}

impl EmbreeInstances {
    /// The BLAS (MEDIUM) and a top-level scene with `RTC_SCENE_FLAG_DYNAMIC`, LOW quality, one
    /// instance per transform.
    pub fn build(
        device: &Device,
        positions: &[f32],
        triangles: &[u32],
        transforms: &[DAffine3],
    ) -> Self {
        let data = mesh_data(positions, triangles);
        let before = device.bytes();
        // SAFETY: live device; geometries are attached, and the instances kept for updates
        // (released in Drop).
        let (top, blas, instances) = unsafe {
            let blas = rtcNewScene(device.device);
            rtcSetSceneBuildQuality(blas, BuildQuality::Medium as u32);
            let geometry = new_triangle_geometry(device, &data, BuildQuality::Medium);
            rtcAttachGeometry(blas, geometry);
            rtcReleaseGeometry(geometry);
            rtcCommitScene(blas);
            let top = rtcNewScene(device.device);
            rtcSetSceneFlags(top, SCENE_FLAG_DYNAMIC);
            rtcSetSceneBuildQuality(top, BuildQuality::Low as u32);
            let mut instances = Vec::with_capacity(transforms.len());
            for (i, t) in transforms.iter().enumerate() {
                let instance = rtcNewGeometry(device.device, GEOMETRY_TYPE_INSTANCE);
                rtcSetGeometryInstancedScene(instance, blas);
                let m = column_major_3x4(t);
                rtcSetGeometryTransform(instance, 0, FORMAT_FLOAT3X4_COLUMN_MAJOR, m.as_ptr());
                rtcCommitGeometry(instance);
                let id = rtcAttachGeometry(top, instance);
                assert_eq!(id as usize, i, "instance ids are attachment order");
                instances.push(instance);
            }
            rtcCommitScene(top);
            (top, blas, instances)
        };
        device.check("building an instanced scene");
        let bvh_bytes = device.bytes() - before;
        Self {
            top,
            blas,
            instances,
            from_world: transforms.iter().map(|t| t.inverse()).collect(),
            data,
            bvh_bytes,
        }
    }

    /// `rtcSetGeometryTransform` + `rtcCommitGeometry` of one instance (commit the scene
    /// afterwards).
    pub fn set_transform(&mut self, instance: usize, transform: &DAffine3) {
        let m = column_major_3x4(transform);
        // SAFETY: live instance geometry; the matrix is copied by Embree.
        unsafe {
            rtcSetGeometryTransform(
                self.instances[instance],
                0,
                FORMAT_FLOAT3X4_COLUMN_MAJOR,
                m.as_ptr(),
            );
            rtcCommitGeometry(self.instances[instance]);
        }
        self.from_world[instance] = transform.inverse();
    }

    /// `rtcCommitScene` of the top level.
    pub fn commit(&mut self) {
        // SAFETY: live scene.
        unsafe { rtcCommitScene(self.top) };
    }

    /// The nearest triangle within `radius`: (distance, instance, triangle), and callback
    /// invocations.
    pub fn closest(&self, p: DVec3, radius: f64) -> (Option<(f64, u32, u32)>, u64) {
        let (found, calls) = point_query(
            self.top,
            p,
            radius,
            self.data.positions.as_ptr(),
            self.data.triangles.as_ptr(),
            self.from_world.as_ptr(),
        );
        (found.map(|(d, t, i)| (d, i, t)), calls)
    }
}

impl Drop for EmbreeInstances {
    fn drop(&mut self) {
        // SAFETY: live handles, each released once; the BLAS after the top level that uses
        // it, both before `data` is dropped.
        unsafe {
            for &g in &self.instances {
                rtcReleaseGeometry(g);
            }
            rtcReleaseScene(self.top);
            rtcReleaseScene(self.blas);
        }
    }
}
