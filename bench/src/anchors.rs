//! `pickcube-bench anchors`: pickcube side by side with Embree 3.13, CGAL 5.5 `AABB_tree`,
//! parry3d `TriMesh`, the paper's naive `NearestPoint` and a per-triangle bounding-box scan,
//! in one process, on the same meshes and the same queries (issue 7).
//!
//! Every system answers the same question, *the nearest triangle within the pick distance*
//! (a ball of radius pd), or for rays *the first surface hit*. Before anything is timed, every
//! query's answer is compared with pickcube's (`query::pick`, FACE filter, sphere): both none,
//! or the distances of the two returned triangles, recomputed in f64 with the same kernel,
//! within 1e-5 relative (floor 1e-5·pd); rays: the hit distances within 1e-5 relative.
//! pickcube's own answers are checked against `pickcube::oracle` on a sample.

#![allow(unsafe_code)]

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use glam::{DAffine3, DQuat, DVec3};
use pickcube::query::{self, QueryScratch};
use pickcube::{
    Cursor, EntityFilter, MeshDesc, PickRequest, Positions, Ray, RegionShape, Scene, Snapshot,
    oracle,
};

use crate::cad::CadModel;
use crate::cli::Options;
use crate::machine::MachineFacts;
use crate::report::{Record, Value};
use crate::rng::Rng;
use crate::streams;
use crate::timing;
use crate::torus::{BumpyTorus, TorusMesh};

/// Pick distances of a full run, as fractions of the bounding-box diagonal.
const PD_FULL: [f64; 3] = [0.001, 0.005, 0.02];
/// The pick distance of quick runs, of the ray streams and of the plot.
const PD_MAIN: f64 = 0.005;
/// Relative distance tolerance of the agreement check.
const TOLERANCE: f64 = 1e-5;

// ------------------------------------------------------------------------------------------
// Workloads and query streams

/// A mesh to run on.
struct Workload {
    name: String,
    kind: WorkloadKind,
    positions: Vec<f32>,
    triangles: Vec<u32>,
    lo: DVec3,
    hi: DVec3,
}

enum WorkloadKind {
    Torus,
    Generic,
}

impl Workload {
    fn new(name: String, kind: WorkloadKind, positions: Vec<f32>, triangles: Vec<u32>) -> Self {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in positions.chunks_exact(3) {
            let p = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        Self {
            name,
            kind,
            positions,
            triangles,
            lo,
            hi,
        }
    }

    fn triangle_count(&self) -> usize {
        self.triangles.len() / 3
    }

    fn diagonal(&self) -> f64 {
        (self.hi - self.lo).length()
    }

    fn corners(&self, t: u32) -> [DVec3; 3] {
        let v = |i: u32| {
            let k = 3 * i as usize;
            DVec3::new(
                self.positions[k] as f64,
                self.positions[k + 1] as f64,
                self.positions[k + 2] as f64,
            )
        };
        let k = 3 * t as usize;
        [
            v(self.triangles[k]),
            v(self.triangles[k + 1]),
            v(self.triangles[k + 2]),
        ]
    }

    /// Exact f64 distance from `p` to triangle `t`.
    fn distance(&self, p: DVec3, t: u32) -> f64 {
        let [a, b, c] = self.corners(t);
        pickcube::geom::closest_point_on_triangle(p, a, b, c)
            .0
            .distance(p)
    }
}

/// A query.
#[derive(Clone, Copy, Debug)]
enum Q {
    /// A point pick by hand 0 or 1.
    Point(usize, DVec3),
    /// A ray (origin, direction).
    Ray(DVec3, DVec3),
}

struct Stream {
    name: &'static str,
    queries: Vec<Q>,
    hands: usize,
}

fn points(name: &'static str, v: Vec<DVec3>) -> Stream {
    Stream {
        name,
        queries: v.into_iter().map(|p| Q::Point(0, p)).collect(),
        hands: 1,
    }
}

fn two_hands(a: Vec<DVec3>, b: Vec<DVec3>, n: usize) -> Stream {
    Stream {
        name: "two_hands",
        queries: a
            .into_iter()
            .zip(b)
            .flat_map(|(l, r)| [Q::Point(0, l), Q::Point(1, r)])
            .take(n)
            .collect(),
        hands: 2,
    }
}

fn rays(name: &'static str, v: Vec<Ray>) -> Stream {
    Stream {
        name,
        queries: v
            .into_iter()
            .map(|r| Q::Ray(r.origin, r.direction))
            .collect(),
        hands: 1,
    }
}

const SEED: u64 = 0x616e_6368_0000;

/// Streams on the analytic torus (the generators of `scaling` and `cursor`).
fn torus_streams(n: usize, pd: f64, with_rays: bool) -> Vec<Stream> {
    let t = BumpyTorus::BENCH;
    let mut out = vec![
        points("near_surface", streams::near_surface(&t, n, pd, SEED + 1)),
        points(
            "cursor_path",
            streams::surface_walk(&t, n, pd, 0.25, None, SEED + 2),
        ),
        two_hands(
            streams::surface_walk(&t, n.div_ceil(2), pd, 1.0 / 3.0, None, SEED + 3),
            streams::surface_walk(&t, n.div_ceil(2), pd, 1.0 / 3.0, None, SEED + 4),
            n,
        ),
        points("hover", streams::hover_in_hole(n, pd, SEED + 5)),
    ];
    if with_rays {
        out.push(rays("random_rays", streams::surface_rays(&t, n, SEED + 6)));
        let path = streams::surface_walk(&t, n, pd, 0.25, None, SEED + 7);
        out.push(rays("coherent_rays", streams::rays_through(&path)));
    }
    out
}

/// Surface sampling and walks on any mesh, using a pickcube snapshot for projections.
struct MeshSampler<'a> {
    w: &'a Workload,
    snapshot: &'a Snapshot,
    cdf: Vec<f64>,
}

impl<'a> MeshSampler<'a> {
    fn new(w: &'a Workload, snapshot: &'a Snapshot) -> Self {
        let mut total = 0.0;
        let cdf = (0..w.triangle_count() as u32)
            .map(|t| {
                let [a, b, c] = w.corners(t);
                total += 0.5 * (b - a).cross(c - a).length();
                total
            })
            .collect();
        Self { w, snapshot, cdf }
    }

    fn surface_point(&self, rng: &mut Rng) -> (DVec3, DVec3) {
        let total = *self.cdf.last().expect("non-empty");
        let x = rng.unit() * total;
        let t = self.cdf.partition_point(|&c| c < x).min(self.cdf.len() - 1) as u32;
        let [a, b, c] = self.w.corners(t);
        let (mut u, mut v) = (rng.unit(), rng.unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let n = (b - a).cross(c - a).normalize_or_zero();
        (a + (b - a) * u + (c - a) * v, n)
    }

    /// Nearest surface point and normal within `reach` (pickcube, face filter).
    fn project(&self, p: DVec3, reach: f64, scratch: &mut QueryScratch) -> Option<(DVec3, DVec3)> {
        let request = face_request(reach);
        query::pick(self.snapshot, &request, p, scratch)
            .expect("valid")
            .map(|h| (h.point, h.normal))
    }

    fn near_surface(&self, n: usize, pd: f64, seed: u64) -> Vec<DVec3> {
        let mut rng = Rng::new(seed);
        (0..n)
            .map(|_| {
                let (p, normal) = self.surface_point(&mut rng);
                p + normal * rng.range(-pd, pd)
            })
            .collect()
    }

    fn walk(&self, n: usize, pd: f64, step_fraction: f64, seed: u64) -> Vec<DVec3> {
        let mut rng = Rng::new(seed);
        let mut scratch = QueryScratch::default();
        let step = step_fraction * pd;
        let (mut s, mut normal) = self.surface_point(&mut rng);
        let any = |n: DVec3| {
            let a = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
            n.cross(a).normalize()
        };
        let mut heading = any(normal);
        let mut height = 0.0f64;
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            out.push(s + normal * height);
            let turn = DQuat::from_axis_angle(normal, rng.range(-0.25, 0.25));
            heading = turn * heading;
            let next = s + heading * step;
            match self.project(next, 4.0 * step + pd, &mut scratch) {
                Some((q, m)) if m != DVec3::ZERO => {
                    let h = heading - m * m.dot(heading);
                    heading = if h.length() > 1e-9 {
                        h.normalize()
                    } else {
                        any(m)
                    };
                    s = q;
                    normal = m;
                }
                _ => {
                    // Lost the surface (an open boundary): start again elsewhere.
                    (s, normal) = self.surface_point(&mut rng);
                    heading = any(normal);
                }
            }
            height = (height + rng.range(-0.4, 0.4) * step).clamp(-0.5 * pd, 0.5 * pd);
        }
        out
    }

    /// A slow walk in the (slightly enlarged) box that never comes within 3·pd of the
    /// surface.
    fn hover(&self, n: usize, pd: f64, seed: u64) -> Vec<DVec3> {
        let mut rng = Rng::new(seed);
        let mut scratch = QueryScratch::default();
        let margin = (self.w.hi - self.w.lo) * 0.1;
        let (lo, hi) = (self.w.lo - margin, self.w.hi + margin);
        let clear = |p: DVec3, scratch: &mut QueryScratch| {
            p.cmpge(lo).all() && p.cmple(hi).all() && self.project(p, 3.0 * pd, scratch).is_none()
        };
        let random_in_box = |rng: &mut Rng| {
            DVec3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            )
        };
        let random_dir = |rng: &mut Rng| {
            DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            )
            .normalize_or(DVec3::X)
        };
        let mut p = loop {
            let p = random_in_box(&mut rng);
            if clear(p, &mut scratch) {
                break p;
            }
        };
        let mut d = random_dir(&mut rng);
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            out.push(p);
            for attempt in 0..32 {
                let next = p + d * 0.25 * pd;
                if clear(next, &mut scratch) {
                    p = next;
                    d = (d + random_dir(&mut rng) * 0.1).normalize();
                    break;
                }
                d = random_dir(&mut rng);
                if attempt == 31 {
                    // Boxed in: stay.
                }
            }
        }
        out
    }
}

fn generic_streams(sampler: &MeshSampler<'_>, n: usize, pd: f64, with_rays: bool) -> Vec<Stream> {
    let mut out = vec![
        points("near_surface", sampler.near_surface(n, pd, SEED + 11)),
        points("cursor_path", sampler.walk(n, pd, 0.25, SEED + 12)),
        two_hands(
            sampler.walk(n.div_ceil(2), pd, 1.0 / 3.0, SEED + 13),
            sampler.walk(n.div_ceil(2), pd, 1.0 / 3.0, SEED + 14),
            n,
        ),
        points("hover", sampler.hover(n, pd, SEED + 15)),
    ];
    if with_rays {
        let w = sampler.w;
        let centre = (w.lo + w.hi) * 0.5;
        let eye = centre + DVec3::new(0.3, -3.2, 2.0) * (w.diagonal() / 4.09);
        let mut rng = Rng::new(SEED + 16);
        let random: Vec<Ray> = (0..n)
            .map(|_| Ray::new(eye, sampler.surface_point(&mut rng).0 - eye))
            .collect();
        out.push(rays("random_rays", random));
        let path = sampler.walk(n, pd, 0.25, SEED + 17);
        out.push(rays(
            "coherent_rays",
            path.iter().map(|&p| Ray::new(eye, p - eye)).collect(),
        ));
    }
    out
}

// ------------------------------------------------------------------------------------------
// Systems

/// What a system returns: a distance and a triangle (`u32::MAX` when it does not say which).
type Answer = Option<(f64, u32)>;

fn face_request(pd: f64) -> PickRequest {
    PickRequest {
        shape: RegionShape::Sphere,
        pick_distance: pd,
        filter: EntityFilter::FACE,
        ..PickRequest::default()
    }
}

trait System {
    fn name(&self) -> &'static str;
    /// Build time of its structure (the first build), ms.
    fn build_ms(&self) -> f64;
    /// Median time of rebuilding it in the same process, ms, where measured.
    fn rebuild_ms(&self) -> Option<f64> {
        None
    }
    /// Bytes it holds per triangle.
    fn bytes_per_triangle(&self) -> f64;
    /// Whether it answers the same question (checked for agreement).
    fn comparable(&self) -> bool {
        true
    }
    fn rays(&self) -> bool {
        true
    }
    /// Runs only a prefix of each stream (linear-time scans).
    fn slow(&self) -> bool {
        false
    }
    /// Whether it runs this stream at all.
    fn runs(&self, _stream: &str) -> bool {
        true
    }
    /// Before a stream: pick distance and number of hands (fresh cursors).
    fn begin(&mut self, pd: f64, hands: usize);
    fn point(&mut self, hand: usize, p: DVec3) -> Answer;
    fn ray(&mut self, hand: usize, origin: DVec3, direction: DVec3) -> Answer;
}

struct PickcubeBuilt {
    snapshot: std::sync::Arc<Snapshot>,
    times: timing::BuildTimes,
    bytes_per_triangle: f64,
}

fn build_pickcube(w: &Workload) -> PickcubeBuilt {
    let desc = MeshDesc::new(Positions::packed_f32(&w.positions), &w.triangles);
    let ((scene, mesh, snapshot), times) = timing::timed_builds(timing::BUILDS, || {
        let mut scene = Scene::new();
        let mesh = scene.add_mesh(&desc).expect("valid mesh");
        scene
            .add_object(mesh, DAffine3::IDENTITY, 0)
            .expect("identity");
        let snapshot = scene.commit();
        (scene, mesh, snapshot)
    });
    let built = scene.mesh(mesh).expect("mesh");
    PickcubeBuilt {
        snapshot,
        times,
        bytes_per_triangle: built.memory_bytes() as f64 / built.triangle_count() as f64,
    }
}

/// `query::pick` / `query::pick_ray`, FACE filter, sphere: the reference.
struct PickcubeFresh<'a> {
    built: &'a PickcubeBuilt,
    request: PickRequest,
    scratch: QueryScratch,
}

impl System for PickcubeFresh<'_> {
    fn name(&self) -> &'static str {
        "pickcube"
    }
    fn build_ms(&self) -> f64 {
        self.built.times.first_ms
    }
    fn rebuild_ms(&self) -> Option<f64> {
        self.built.times.rebuild_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.built.bytes_per_triangle
    }
    fn begin(&mut self, pd: f64, _hands: usize) {
        self.request = face_request(pd);
    }
    fn point(&mut self, _hand: usize, p: DVec3) -> Answer {
        query::pick(&self.built.snapshot, &self.request, p, &mut self.scratch)
            .expect("valid")
            .map(|h| (h.distance, h.triangle))
    }
    fn ray(&mut self, _hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        let ray = Ray::new(origin, direction);
        query::pick_ray(&self.built.snapshot, &self.request, &ray, &mut self.scratch)
            .expect("valid")
            .map(|h| ((h.point - origin).length(), h.triangle))
    }
}

/// `query::raycast`: the first surface hit alone, the same question as Embree's
/// `rtcIntersect1` (ray streams only; `pickcube` adds the pick around the hit).
struct PickcubeRaycast<'a> {
    built: &'a PickcubeBuilt,
    scratch: QueryScratch,
}

impl System for PickcubeRaycast<'_> {
    fn name(&self) -> &'static str {
        "pickcube-raycast"
    }
    fn build_ms(&self) -> f64 {
        self.built.times.first_ms
    }
    fn rebuild_ms(&self) -> Option<f64> {
        self.built.times.rebuild_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.built.bytes_per_triangle
    }
    fn runs(&self, stream: &str) -> bool {
        stream.ends_with("rays")
    }
    fn begin(&mut self, _pd: f64, _hands: usize) {}
    fn point(&mut self, _hand: usize, _p: DVec3) -> Answer {
        unreachable!("pickcube-raycast runs ray streams only")
    }
    fn ray(&mut self, _hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        let ray = Ray::new(origin, direction);
        query::raycast(&self.built.snapshot, &ray, u32::MAX, &mut self.scratch)
            .expect("valid")
            .map(|h| (h.distance, h.triangle))
    }
}

/// `query::pick` with the default request (cube, ALL, TOPOLOGY): the library's real pick,
/// a different question (not checked here; `scaling` checks it against the oracle).
struct PickcubeTopology<'a> {
    built: &'a PickcubeBuilt,
    request: PickRequest,
    scratch: QueryScratch,
}

impl System for PickcubeTopology<'_> {
    fn name(&self) -> &'static str {
        "pickcube-topology"
    }
    fn build_ms(&self) -> f64 {
        self.built.times.first_ms
    }
    fn rebuild_ms(&self) -> Option<f64> {
        self.built.times.rebuild_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.built.bytes_per_triangle
    }
    fn comparable(&self) -> bool {
        false
    }
    fn begin(&mut self, pd: f64, _hands: usize) {
        self.request = PickRequest {
            pick_distance: pd,
            ..PickRequest::default()
        };
    }
    fn point(&mut self, _hand: usize, p: DVec3) -> Answer {
        query::pick(&self.built.snapshot, &self.request, p, &mut self.scratch)
            .expect("valid")
            .map(|h| (h.distance, h.triangle))
    }
    fn ray(&mut self, _hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        let ray = Ray::new(origin, direction);
        query::pick_ray(&self.built.snapshot, &self.request, &ray, &mut self.scratch)
            .expect("valid")
            .map(|h| ((h.point - origin).length(), h.triangle))
    }
}

/// `Cursor` (coherence cache on), FACE filter, sphere; one cursor per hand.
struct PickcubeCursor<'a> {
    built: &'a PickcubeBuilt,
    cursors: Vec<Cursor>,
}

impl System for PickcubeCursor<'_> {
    fn name(&self) -> &'static str {
        "pickcube-cursor"
    }
    fn build_ms(&self) -> f64 {
        self.built.times.first_ms
    }
    fn rebuild_ms(&self) -> Option<f64> {
        self.built.times.rebuild_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.built.bytes_per_triangle
    }
    fn begin(&mut self, pd: f64, hands: usize) {
        self.cursors = (0..hands)
            .map(|_| Cursor::new(face_request(pd)).expect("valid"))
            .collect();
    }
    fn point(&mut self, hand: usize, p: DVec3) -> Answer {
        self.cursors[hand]
            .pick(&self.built.snapshot, p)
            .expect("valid")
            .map(|h| (h.distance, h.triangle))
    }
    fn ray(&mut self, hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        let ray = Ray::new(origin, direction);
        self.cursors[hand]
            .pick_ray(&self.built.snapshot, &ray)
            .expect("valid")
            .map(|h| ((h.point - origin).length(), h.triangle))
    }
}

/// pickcube through its C ABI (`pickcube::ffi`): `pickcube_cursor_pick` with a cursor per
/// hand. The C ABI has no switch for the coherence cache, so `fresh` calls
/// `pickcube_cursor_reset` before every pick: each pick then starts with an empty cache (and
/// builds one), which is not the same as an uncached pick.
struct PickcubeFfi {
    scene: *mut pickcube::ffi::PickcubeScene,
    cursors: Vec<*mut pickcube::ffi::PickcubeCursor>,
    fresh: bool,
    times: timing::BuildTimes,
    bytes_per_triangle: f64,
}

impl PickcubeFfi {
    fn build(w: &Workload, fresh: bool, bytes_per_triangle: f64) -> Self {
        use pickcube::ffi::*;
        let (scene, times) = timing::timed_builds(timing::BUILDS, || {
            let mut scene = OwnedScene(std::ptr::null_mut());
            // SAFETY: valid out-pointers; the mesh arrays outlive the call (copied inside).
            unsafe {
                assert_eq!(pickcube_scene_create(&mut scene.0), PICKCUBE_OK);
                let mut desc = pickcube_mesh_desc_default();
                desc.positions_f32 = w.positions.as_ptr();
                desc.position_count = w.positions.len() / 3;
                desc.triangles = w.triangles.as_ptr();
                desc.triangle_index_count = w.triangles.len();
                let mut mesh = 0;
                assert_eq!(
                    pickcube_scene_add_mesh(scene.0, &desc, &mut mesh),
                    PICKCUBE_OK
                );
                let t = pickcube_transform_identity();
                let mut object = 0;
                assert_eq!(
                    pickcube_scene_add_object(scene.0, mesh, &t, 0, &mut object),
                    PICKCUBE_OK
                );
                assert_eq!(pickcube_scene_commit(scene.0), PICKCUBE_OK);
            }
            scene
        });
        Self {
            scene: std::mem::ManuallyDrop::new(scene).0,
            cursors: Vec::new(),
            fresh,
            times,
            bytes_per_triangle,
        }
    }

    fn release_cursors(&mut self) {
        for c in self.cursors.drain(..) {
            // SAFETY: a live cursor created by `begin`, released once.
            unsafe { pickcube::ffi::pickcube_cursor_release(c) };
        }
    }

    fn hit(hit: &pickcube::ffi::PickcubeHit) -> Option<&pickcube::ffi::PickcubeHit> {
        (hit.kind != pickcube::ffi::PICKCUBE_ENTITY_NONE).then_some(hit)
    }
}

/// A scene handle that releases itself: the builds timed before the one kept.
struct OwnedScene(*mut pickcube::ffi::PickcubeScene);

impl Drop for OwnedScene {
    fn drop(&mut self) {
        // SAFETY: a scene created by `pickcube_scene_create` (or null), released once.
        unsafe { pickcube::ffi::pickcube_scene_release(self.0) };
    }
}

impl Drop for PickcubeFfi {
    fn drop(&mut self) {
        self.release_cursors();
        // SAFETY: the live scene, released once.
        unsafe { pickcube::ffi::pickcube_scene_release(self.scene) };
    }
}

impl System for PickcubeFfi {
    fn name(&self) -> &'static str {
        if self.fresh {
            "pickcube-ffi-reset"
        } else {
            "pickcube-ffi-cursor"
        }
    }
    fn build_ms(&self) -> f64 {
        self.times.first_ms
    }
    fn rebuild_ms(&self) -> Option<f64> {
        self.times.rebuild_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.bytes_per_triangle
    }
    fn begin(&mut self, pd: f64, hands: usize) {
        use pickcube::ffi::*;
        self.release_cursors();
        for _ in 0..hands {
            let mut desc = pickcube_cursor_desc_default();
            desc.shape = PICKCUBE_SHAPE_SPHERE;
            desc.pick_distance = pd;
            desc.filter = PICKCUBE_FILTER_FACE;
            let mut cursor = std::ptr::null_mut();
            // SAFETY: a valid description and out-pointer.
            let status = unsafe { pickcube_cursor_create(&desc, &mut cursor) };
            assert_eq!(status, PICKCUBE_OK);
            self.cursors.push(cursor);
        }
    }
    fn point(&mut self, hand: usize, p: DVec3) -> Answer {
        use pickcube::ffi::*;
        let cursor = self.cursors[hand];
        let mut hit = PickcubeHit::default();
        // SAFETY: live cursor and scene; writable hit.
        unsafe {
            if self.fresh {
                pickcube_cursor_reset(cursor);
            }
            let position = PickcubeVec3d {
                x: p.x,
                y: p.y,
                z: p.z,
            };
            assert_eq!(
                pickcube_cursor_pick(cursor, self.scene, position, &mut hit),
                PICKCUBE_OK
            );
        }
        Self::hit(&hit).map(|h| (h.distance, h.triangle))
    }
    fn ray(&mut self, hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        use pickcube::ffi::*;
        let cursor = self.cursors[hand];
        let mut hit = PickcubeHit::default();
        let v = |v: DVec3| PickcubeVec3d {
            x: v.x,
            y: v.y,
            z: v.z,
        };
        let ray = PickcubeRay {
            origin: v(origin),
            direction: v(direction),
            max_distance: f64::INFINITY,
        };
        // SAFETY: live cursor and scene; readable ray; writable hit.
        unsafe {
            if self.fresh {
                pickcube_cursor_reset(cursor);
            }
            assert_eq!(
                pickcube_cursor_pick_ray(cursor, self.scene, &ray, &mut hit),
                PICKCUBE_OK
            );
        }
        Self::hit(&hit).map(|h| {
            let p = DVec3::new(h.point.x, h.point.y, h.point.z);
            ((p - origin).length(), h.triangle)
        })
    }
}

#[cfg(pickcube_embree)]
struct EmbreeSystem {
    mesh: crate::embree::EmbreeMesh,
    times: timing::BuildTimes,
    bytes_per_triangle: f64,
    pd: f64,
    calls: u64,
}

#[cfg(pickcube_embree)]
impl EmbreeSystem {
    fn build(device: &crate::embree::Device, w: &Workload) -> Self {
        let (mesh, times) = timing::timed_builds(timing::BUILDS, || {
            crate::embree::EmbreeMesh::build(
                device,
                &w.positions,
                &w.triangles,
                crate::embree::BuildQuality::Medium,
            )
        });
        // Embree's own bytes plus the shared vertex and index buffers it reads.
        let bytes = mesh.bvh_bytes as f64 + 4.0 * (w.positions.len() + w.triangles.len()) as f64;
        Self {
            mesh,
            times,
            bytes_per_triangle: bytes / w.triangle_count() as f64,
            pd: 0.0,
            calls: 0,
        }
    }
}

#[cfg(pickcube_embree)]
impl System for EmbreeSystem {
    fn name(&self) -> &'static str {
        "embree"
    }
    fn build_ms(&self) -> f64 {
        self.times.first_ms
    }
    fn rebuild_ms(&self) -> Option<f64> {
        self.times.rebuild_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.bytes_per_triangle
    }
    fn begin(&mut self, pd: f64, _hands: usize) {
        self.pd = pd;
        self.calls = 0;
    }
    fn point(&mut self, _hand: usize, p: DVec3) -> Answer {
        let (found, calls) = self.mesh.closest(p, self.pd);
        self.calls += calls;
        found
    }
    fn ray(&mut self, _hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        self.mesh.ray(origin, direction)
    }
}

/// Resident set size of this process, bytes.
fn rss_bytes() -> f64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<f64>().ok())
        .map_or(f64::NAN, |pages| pages * 4096.0)
}

#[cfg(pickcube_cgal)]
struct CgalSystem {
    tree: crate::cgal::Cgal,
    hint: bool,
    last: Vec<Option<u32>>,
    build_ms: f64,
    bytes_per_triangle: f64,
    pd: f64,
}

#[cfg(pickcube_cgal)]
impl CgalSystem {
    fn build(w: &Workload) -> Self {
        let before = rss_bytes();
        let (tree, build_ms) =
            timing::time_ms(|| crate::cgal::Cgal::build(&w.positions, &w.triangles));
        Self {
            tree,
            hint: false,
            last: Vec::new(),
            build_ms,
            bytes_per_triangle: (rss_bytes() - before) / w.triangle_count() as f64,
            pd: 0.0,
        }
    }
}

#[cfg(pickcube_cgal)]
impl System for CgalSystem {
    fn name(&self) -> &'static str {
        if self.hint { "cgal-hint" } else { "cgal" }
    }
    fn build_ms(&self) -> f64 {
        self.build_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.bytes_per_triangle
    }
    fn rays(&self) -> bool {
        !self.hint
    }
    fn runs(&self, stream: &str) -> bool {
        !self.hint || matches!(stream, "cursor_path" | "two_hands")
    }
    fn begin(&mut self, pd: f64, hands: usize) {
        self.pd = pd;
        self.last = vec![None; hands];
    }
    fn point(&mut self, hand: usize, p: DVec3) -> Answer {
        // CGAL has no distance limit: the unbounded nearest point, then the pick distance.
        let (d, t) = match (self.hint, self.last[hand]) {
            (true, Some(h)) => self.tree.closest_with_hint(p, h),
            _ => self.tree.closest(p),
        };
        self.last[hand] = Some(t);
        (d <= self.pd).then_some((d, t))
    }
    fn ray(&mut self, _hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        self.tree.ray(origin, direction)
    }
}

struct ParrySystem {
    mesh: parry3d::shape::TriMesh,
    build_ms: f64,
    bytes_per_triangle: f64,
    pd: f32,
}

impl ParrySystem {
    fn build(w: &Workload) -> Self {
        use parry3d::math::Vector;
        let before = rss_bytes();
        let (mesh, build_ms) = timing::time_ms(|| {
            let vertices: Vec<Vector> = w
                .positions
                .chunks_exact(3)
                .map(|p| Vector::new(p[0], p[1], p[2]))
                .collect();
            let indices: Vec<[u32; 3]> = w
                .triangles
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect();
            parry3d::shape::TriMesh::new(vertices, indices).expect("valid mesh")
        });
        Self {
            mesh,
            build_ms,
            bytes_per_triangle: (rss_bytes() - before) / w.triangle_count() as f64,
            pd: 0.0,
        }
    }
}

impl System for ParrySystem {
    fn name(&self) -> &'static str {
        "parry3d"
    }
    fn build_ms(&self) -> f64 {
        self.build_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.bytes_per_triangle
    }
    fn begin(&mut self, pd: f64, _hands: usize) {
        self.pd = pd as f32;
    }
    fn point(&mut self, _hand: usize, p: DVec3) -> Answer {
        use parry3d::math::Vector;
        use parry3d::query::PointQueryWithLocation;
        let q = Vector::new(p.x as f32, p.y as f32, p.z as f32);
        self.mesh
            .project_local_point_and_get_location_with_max_dist(q, false, self.pd)
            .map(|(proj, (t, _))| ((proj.point - q).length() as f64, t))
    }
    fn ray(&mut self, _hand: usize, origin: DVec3, direction: DVec3) -> Answer {
        use parry3d::math::Vector;
        use parry3d::query::{Ray as PRay, RayCast};
        let d = direction.normalize();
        let ray = PRay::new(
            Vector::new(origin.x as f32, origin.y as f32, origin.z as f32),
            Vector::new(d.x as f32, d.y as f32, d.z as f32),
        );
        self.mesh
            .cast_local_ray(&ray, f32::MAX, true)
            .map(|t| (t as f64, u32::MAX))
    }
}

/// The paper's `NearestPoint`: `pickcube::oracle::naive_nearest_point`, a scan of every
/// position (it answers "nearest position", not "nearest triangle").
struct Naive<'a> {
    built: &'a PickcubeBuilt,
    bytes_per_triangle: f64,
}

impl System for Naive<'_> {
    fn name(&self) -> &'static str {
        "naive"
    }
    fn build_ms(&self) -> f64 {
        0.0
    }
    fn bytes_per_triangle(&self) -> f64 {
        self.bytes_per_triangle
    }
    fn comparable(&self) -> bool {
        false
    }
    fn rays(&self) -> bool {
        false
    }
    fn slow(&self) -> bool {
        true
    }
    fn begin(&mut self, _pd: f64, _hands: usize) {}
    fn point(&mut self, _hand: usize, p: DVec3) -> Answer {
        oracle::naive_nearest_point(&self.built.snapshot, p, u32::MAX).map(|(_, i, d)| (d, i))
    }
    fn ray(&mut self, _hand: usize, _origin: DVec3, _direction: DVec3) -> Answer {
        None
    }
}

/// The multi-level bounding-box procedure without a tree: the mesh's box, then every
/// triangle's box, then the exact closest point on the triangles whose box is within pd.
struct Boxes<'a> {
    w: &'a Workload,
    boxes: Vec<[f32; 6]>,
    build_ms: f64,
    pd: f64,
}

impl<'a> Boxes<'a> {
    fn build(w: &'a Workload) -> Self {
        let (boxes, build_ms) = timing::time_ms(|| {
            w.triangles
                .chunks_exact(3)
                .map(|t| {
                    let v = |i: u32| {
                        let k = 3 * i as usize;
                        [w.positions[k], w.positions[k + 1], w.positions[k + 2]]
                    };
                    let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
                    let mut bx = [0.0f32; 6];
                    for k in 0..3 {
                        bx[k] = a[k].min(b[k]).min(c[k]);
                        bx[k + 3] = a[k].max(b[k]).max(c[k]);
                    }
                    bx
                })
                .collect()
        });
        Self {
            w,
            boxes,
            build_ms,
            pd: 0.0,
        }
    }
}

impl System for Boxes<'_> {
    fn name(&self) -> &'static str {
        "boxes"
    }
    fn build_ms(&self) -> f64 {
        self.build_ms
    }
    fn bytes_per_triangle(&self) -> f64 {
        24.0 + 12.0 + 12.0 * self.w.positions.len() as f64 / 3.0 / self.w.triangle_count() as f64
    }
    fn rays(&self) -> bool {
        false
    }
    fn slow(&self) -> bool {
        true
    }
    fn begin(&mut self, pd: f64, _hands: usize) {
        self.pd = pd;
    }
    fn point(&mut self, _hand: usize, p: DVec3) -> Answer {
        let pd = self.pd;
        let outside = |lo: DVec3, hi: DVec3| {
            pickcube::geom::distance_squared_point_aabb(p, lo, hi) > pd * pd * (1.0 + 1e-6)
        };
        if outside(self.w.lo, self.w.hi) {
            return None;
        }
        let q = p.as_vec3();
        let r2 = (pd * (1.0 + 1e-5)) as f32;
        let r2 = r2 * r2;
        let mut best: Answer = None;
        for (t, b) in self.boxes.iter().enumerate() {
            let dx = (b[0] - q.x).max(0.0).max(q.x - b[3]);
            let dy = (b[1] - q.y).max(0.0).max(q.y - b[4]);
            let dz = (b[2] - q.z).max(0.0).max(q.z - b[5]);
            if dx * dx + dy * dy + dz * dz > r2 {
                continue;
            }
            let d = self.w.distance(p, t as u32);
            if d <= pd && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, t as u32));
            }
        }
        best
    }
    fn ray(&mut self, _hand: usize, _origin: DVec3, _direction: DVec3) -> Answer {
        None
    }
}

// ------------------------------------------------------------------------------------------
// Running, checking and timing

struct Latency {
    mean_us: f64,
    p50_us: f64,
    p99_us: f64,
    p999_us: f64,
}

fn latency(total: Duration, each: &mut [Duration]) -> Latency {
    each.sort_unstable();
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    Latency {
        mean_us: us(total) / each.len().max(1) as f64,
        p50_us: us(timing::percentile(each, 0.5)),
        p99_us: us(timing::percentile(each, 0.99)),
        p999_us: us(timing::percentile(each, 0.999)),
    }
}

fn answer(system: &mut dyn System, q: &Q) -> Answer {
    match *q {
        Q::Point(hand, p) => system.point(hand, p),
        Q::Ray(o, d) => system.ray(0, o, d),
    }
}

/// Whether two answers agree (see the module docs).
fn agree(w: &Workload, q: &Q, ours: &Answer, theirs: &Answer, pd: f64) -> bool {
    match (q, ours, theirs) {
        (_, None, None) => true,
        (Q::Point(_, p), Some((_, a)), Some((_, b))) => {
            let (da, db) = (w.distance(*p, *a), w.distance(*p, *b));
            (da - db).abs() <= TOLERANCE * da.max(db).max(pd)
        }
        (Q::Ray(..), Some((a, _)), Some((b, _))) => (a - b).abs() <= TOLERANCE * a.max(*b),
        _ => false,
    }
}

struct Measured {
    latency: Latency,
    queries: usize,
    mismatches: Option<usize>,
    checked: usize,
    examples: Vec<String>,
}

fn measure(
    w: &Workload,
    system: &mut dyn System,
    stream: &Stream,
    pd: f64,
    reference: &[Answer],
    slow_cap: usize,
) -> Measured {
    let n = if system.slow() {
        stream.queries.len().min(slow_cap)
    } else {
        stream.queries.len()
    };
    let queries = &stream.queries[..n];
    // Check every query before timing.
    system.begin(pd, stream.hands);
    let mut mismatches = 0;
    let mut examples = Vec::new();
    for (i, q) in queries.iter().enumerate() {
        let a = answer(system, q);
        if system.comparable() && !agree(w, q, &reference[i], &a, pd) {
            mismatches += 1;
            if examples.len() < 2 {
                examples.push(format!(
                    "query {i} {q:?}: pickcube {:?} / {} {a:?}",
                    reference[i],
                    system.name()
                ));
            }
        }
    }
    // Time, with fresh state.
    system.begin(pd, stream.hands);
    let mut each = Vec::with_capacity(n);
    let batch = Instant::now();
    for q in queries {
        let start = Instant::now();
        black_box(answer(system, black_box(q)));
        each.push(start.elapsed());
    }
    let total = batch.elapsed();
    Measured {
        latency: latency(total, &mut each),
        queries: n,
        mismatches: system.comparable().then_some(mismatches),
        checked: if system.comparable() { n } else { 0 },
        examples,
    }
}

/// pickcube's own answers against the oracle on `count` evenly spread queries.
fn oracle_check(
    w: &Workload,
    built: &PickcubeBuilt,
    stream: &Stream,
    pd: f64,
    count: usize,
) -> (usize, usize) {
    let n = stream.queries.len();
    let count = count.min(n);
    let request = face_request(pd);
    let mut scratch = QueryScratch::default();
    let mut mismatches = 0;
    for k in 0..count {
        let q = &stream.queries[k * n / count];
        let (ours, theirs) = match *q {
            Q::Point(_, p) => (
                query::pick(&built.snapshot, &request, p, &mut scratch).expect("valid"),
                oracle::pick(&built.snapshot, &request, p).expect("valid"),
            ),
            Q::Ray(o, d) => {
                let r = Ray::new(o, d);
                (
                    query::pick_ray(&built.snapshot, &request, &r, &mut scratch).expect("valid"),
                    oracle::pick_ray(&built.snapshot, &request, &r).expect("valid"),
                )
            }
        };
        let map = |h: Option<pickcube::Hit>| match q {
            Q::Point(..) => h.map(|h| (h.distance, h.triangle)),
            Q::Ray(o, _) => h.map(|h| ((h.point - *o).length(), h.triangle)),
        };
        if !agree(w, q, &map(ours), &map(theirs), pd) {
            mismatches += 1;
        }
    }
    (mismatches, count)
}

struct Plan {
    quick: bool,
    queries: usize,
    slow_cap: usize,
    pds: Vec<f64>,
    sizes: Vec<usize>,
    cad: bool,
    dynamic: bool,
    meshes: Vec<PathBuf>,
    only: Option<Vec<String>>,
}

impl Plan {
    fn new(options: &Options) -> Self {
        let quick = options.quick;
        Self {
            quick,
            queries: options.queries.unwrap_or(if quick { 1_000 } else { 5_000 }),
            slow_cap: if quick { 100 } else { 300 },
            pds: if quick {
                vec![PD_MAIN]
            } else {
                PD_FULL.to_vec()
            },
            sizes: options.sizes.clone().unwrap_or(if quick {
                vec![10_000, 100_000, 1_000_000]
            } else {
                vec![10_000, 100_000, 1_000_000, 4_000_000]
            }),
            cad: true,
            dynamic: !quick,
            meshes: options.meshes.clone(),
            only: options.only.clone(),
        }
    }
}

/// Facts of the run shared by every record.
struct RunFacts {
    cpu: String,
    chase_ns: f64,
}

fn record(
    w: &Workload,
    stream: &str,
    system: &dyn System,
    pd: f64,
    m: &Measured,
    facts: &RunFacts,
) -> Record {
    Record {
        scenario: format!("{}/{stream}", w.name),
        system: system.name().into(),
        triangles: w.triangle_count(),
        pick_distance: pd,
        mean_us: m.latency.mean_us,
        p50_us: m.latency.p50_us,
        p99_us: m.latency.p99_us,
        build_ms: system.build_ms(),
        bytes_per_triangle: system.bytes_per_triangle(),
        mismatches: m.mismatches,
        checked: Some(m.checked),
        extra: vec![
            ("workload".into(), Value::Text(w.name.clone())),
            ("stream".into(), Value::Text(stream.into())),
            ("pd_fraction".into(), Value::Number(pd / w.diagonal())),
            ("p999_us".into(), Value::Number(m.latency.p999_us)),
            ("queries".into(), Value::Number(m.queries as f64)),
            (
                "rebuild_ms".into(),
                Value::Number(system.rebuild_ms().unwrap_or(f64::NAN)),
            ),
            ("cpu".into(), Value::Text(facts.cpu.clone())),
            (
                "pointer_chase_ns_64mib".into(),
                Value::Number(facts.chase_ns),
            ),
        ],
    }
}

fn run_workload(
    w: &Workload,
    plan: &Plan,
    facts: &RunFacts,
    records: &mut Vec<Record>,
    notes: &mut Vec<String>,
) {
    let started = Instant::now();
    println!(
        "{}: {} triangles, {} positions, diagonal {:.4}",
        w.name,
        w.triangle_count(),
        w.positions.len() / 3,
        w.diagonal()
    );
    let built = build_pickcube(w);
    // Before `systems`, so it is dropped after the scenes that use its memory counter.
    #[cfg(pickcube_embree)]
    let device = crate::embree::Device::new().expect("Embree device");
    let mut systems: Vec<Box<dyn System + '_>> = vec![
        Box::new(PickcubeFresh {
            built: &built,
            request: face_request(0.0),
            scratch: QueryScratch::default(),
        }),
        Box::new(PickcubeRaycast {
            built: &built,
            scratch: QueryScratch::default(),
        }),
        Box::new(PickcubeTopology {
            built: &built,
            request: PickRequest::default(),
            scratch: QueryScratch::default(),
        }),
        Box::new(PickcubeCursor {
            built: &built,
            cursors: Vec::new(),
        }),
        Box::new(PickcubeFfi::build(w, true, built.bytes_per_triangle)),
        Box::new(PickcubeFfi::build(w, false, built.bytes_per_triangle)),
    ];
    #[cfg(pickcube_embree)]
    systems.push(Box::new(EmbreeSystem::build(&device, w)));
    #[cfg(pickcube_cgal)]
    {
        systems.push(Box::new(CgalSystem::build(w)));
        let mut hinted = CgalSystem::build(w);
        hinted.hint = true;
        systems.push(Box::new(hinted));
    }
    systems.push(Box::new(ParrySystem::build(w)));
    let slow_ok = w.triangle_count() <= 1_500_000;
    if slow_ok {
        systems.push(Box::new(Naive {
            built: &built,
            bytes_per_triangle: w.positions.len() as f64 * 4.0 / w.triangle_count() as f64,
        }));
        systems.push(Box::new(Boxes::build(w)));
    }
    if let Some(only) = &plan.only {
        systems.retain(|s| s.name() == "pickcube" || only.iter().any(|o| o == s.name()));
    }
    for s in &systems {
        let rebuild = s
            .rebuild_ms()
            .map_or(String::new(), |ms| format!(" (rebuild {ms:.1} ms)"));
        println!(
            "    {:<20} build {:>9.1} ms{rebuild}, {:>6.1} bytes/triangle",
            s.name(),
            s.build_ms(),
            s.bytes_per_triangle()
        );
    }
    let sampler =
        matches!(w.kind, WorkloadKind::Generic).then(|| MeshSampler::new(w, &built.snapshot));
    let oracle_count = match w.triangle_count() {
        n if n <= 20_000 => 300,
        n if n <= 200_000 => 60,
        _ => 8,
    };
    let oracle_count = if plan.quick {
        oracle_count / 4
    } else {
        oracle_count
    };
    for &fraction in &plan.pds {
        let pd = fraction * w.diagonal();
        let with_rays = fraction == PD_MAIN;
        let streams = match &sampler {
            None => torus_streams(plan.queries, pd, with_rays),
            Some(s) => generic_streams(s, plan.queries, pd, with_rays),
        };
        for stream in &streams {
            let (oracle_mismatches, oracle_checked) =
                oracle_check(w, &built, stream, pd, oracle_count);
            // The reference answers: pickcube fresh, every query.
            systems[0].begin(pd, stream.hands);
            let reference: Vec<Answer> = stream
                .queries
                .iter()
                .map(|q| answer(systems[0].as_mut(), q))
                .collect();
            let is_ray = matches!(stream.queries.first(), Some(Q::Ray(..)));
            let mut line = format!(
                "    pd {:>4.1}% {:<14} oracle {oracle_mismatches}/{oracle_checked};",
                fraction * 100.0,
                stream.name
            );
            let mut fresh_mean = f64::NAN;
            for system in systems.iter_mut() {
                if (is_ray && !system.rays()) || !system.runs(stream.name) {
                    continue;
                }
                let m = measure(w, system.as_mut(), stream, pd, &reference, plan.slow_cap);
                for e in &m.examples {
                    notes.push(format!("{} pd {fraction}: {e}", w.name));
                }
                if system.name() == "pickcube" {
                    fresh_mean = m.latency.mean_us;
                }
                let mut r = record(w, stream.name, system.as_ref(), pd, &m, facts);
                if system.name() == "pickcube" {
                    r.mismatches = Some(oracle_mismatches);
                    r.checked = Some(oracle_checked);
                }
                r.extra.push((
                    "ratio_to_pickcube".into(),
                    Value::Number(m.latency.mean_us / fresh_mean),
                ));
                let _ = write!(
                    line,
                    " {} {:.2}{}",
                    system.name(),
                    m.latency.mean_us,
                    match m.mismatches {
                        Some(x) if x > 0 => format!(" ({x} MISMATCHES)"),
                        _ => String::new(),
                    }
                );
                records.push(r);
            }
            println!("{line}");
        }
    }
    println!("    ({:.1} s)", started.elapsed().as_secs_f64());
}

// ------------------------------------------------------------------------------------------
// Dynamic scene: 1,000 objects of 1k triangles, some moving every frame

fn run_dynamic(facts: &RunFacts, records: &mut Vec<Record>, frames: usize) {
    let torus = BumpyTorus::BENCH;
    let base = TorusMesh::with_triangles(&torus, 1_000);
    let scale = 0.3f32;
    let positions: Vec<f32> = base.positions.iter().map(|x| x * scale).collect();
    let triangles = base.triangles.clone();
    let object_diagonal = base.diagonal() * scale as f64;
    let pd = PD_MAIN * object_diagonal;
    let n_objects = 1_000usize;
    let mut rng = Rng::new(SEED + 100);
    let random_pose = |rng: &mut Rng, i: usize| {
        let cell = DVec3::new((i % 10) as f64, (i / 10 % 10) as f64, (i / 100) as f64) * 1.2;
        let axis = DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        )
        .normalize_or(DVec3::Z);
        DAffine3::from_rotation_translation(
            DQuat::from_axis_angle(axis, rng.range(0.0, std::f64::consts::TAU)),
            cell,
        )
    };
    let mut poses: Vec<DAffine3> = (0..n_objects).map(|i| random_pose(&mut rng, i)).collect();
    let triangles_total = n_objects * base.triangle_count();
    println!(
        "dynamic: {n_objects} objects x {} triangles (one shared mesh), pick distance {pd:.5} (0.5% of an object's diagonal)",
        base.triangle_count()
    );
    // pickcube
    let desc = MeshDesc::new(Positions::packed_f32(&positions), &triangles);
    let ((mut scene, ids), pick_build_ms) = timing::time_ms(|| {
        let mut scene = Scene::new();
        let mesh = scene.add_mesh(&desc).expect("mesh");
        let ids: Vec<_> = poses
            .iter()
            .map(|t| scene.add_object(mesh, *t, 0).expect("object"))
            .collect();
        scene.commit();
        (scene, ids)
    });
    let pick_bytes = scene
        .mesh(scene.snapshot().object(ids[0]).expect("live").mesh_id())
        .expect("mesh")
        .memory_bytes() as f64
        / triangles_total as f64;
    #[cfg(pickcube_embree)]
    let device = crate::embree::Device::new().expect("Embree device");
    #[cfg(pickcube_embree)]
    let (mut embree, embree_build_ms) = timing::time_ms(|| {
        crate::embree::EmbreeInstances::build(&device, &positions, &triangles, &poses)
    });
    let surface = MeshSamplerLocal::new(&positions, &triangles);
    for percent in [1usize, 10] {
        let moving = n_objects * percent / 100;
        // The frames: which objects move where, and the query.
        let mut frame_rng = Rng::new(SEED + 200 + percent as u64);
        let mut plan: Vec<(Vec<(usize, DAffine3)>, DVec3)> = Vec::with_capacity(frames);
        for _ in 0..frames {
            let mut moves = Vec::with_capacity(moving);
            for _ in 0..moving {
                let i = (frame_rng.next_u64() % n_objects as u64) as usize;
                let step = DAffine3::from_rotation_translation(
                    DQuat::from_axis_angle(DVec3::Z, frame_rng.range(-0.05, 0.05)),
                    DVec3::new(
                        frame_rng.range(-0.01, 0.01),
                        frame_rng.range(-0.01, 0.01),
                        frame_rng.range(-0.01, 0.01),
                    ),
                );
                poses[i] = step * poses[i];
                moves.push((i, poses[i]));
            }
            let target = (frame_rng.next_u64() % n_objects as u64) as usize;
            let (p, n) = surface.point(&mut frame_rng);
            let local = p + n * frame_rng.range(-pd, pd);
            plan.push((moves, poses[target].transform_point3(local)));
        }
        let request = face_request(pd);
        let mut scratch = QueryScratch::default();
        let mut answers_pick = Vec::with_capacity(frames);
        let mut each = Vec::with_capacity(frames);
        let batch = Instant::now();
        for (moves, p) in &plan {
            let start = Instant::now();
            for (i, t) in moves {
                scene.set_transform(ids[*i], *t).expect("valid transform");
            }
            let snapshot = scene.commit();
            let hit = query::pick(&snapshot, &request, *p, &mut scratch).expect("valid");
            each.push(start.elapsed());
            answers_pick.push(hit.map(|h| (h.distance, h.object)));
        }
        let pick_latency = latency(batch.elapsed(), &mut each);
        let stream = format!("frame_{percent}pct_moving");
        #[cfg(pickcube_embree)]
        let (embree_latency, mismatches) = {
            let mut each = Vec::with_capacity(frames);
            let mut answers = Vec::with_capacity(frames);
            let batch = Instant::now();
            for (moves, p) in &plan {
                let start = Instant::now();
                for (i, t) in moves {
                    embree.set_transform(*i, t);
                }
                embree.commit();
                let (found, _) = embree.closest(*p, pd);
                each.push(start.elapsed());
                answers.push(found);
            }
            let l = latency(batch.elapsed(), &mut each);
            // Agreement: the same nearest distance in every frame.
            let bad = answers_pick
                .iter()
                .zip(&answers)
                .filter(|(a, b)| !match (a, b) {
                    (None, None) => true,
                    (Some((da, _)), Some((db, _, _))) => {
                        (da - db).abs() <= TOLERANCE * da.max(*db).max(pd)
                    }
                    _ => false,
                })
                .count();
            (l, Some(bad))
        };
        let make =
            |system: &str, l: &Latency, build_ms: f64, bytes: f64, mismatches: Option<usize>| {
                Record {
                    scenario: format!("dynamic_1000x1k/{stream}"),
                    system: system.into(),
                    triangles: triangles_total,
                    pick_distance: pd,
                    mean_us: l.mean_us,
                    p50_us: l.p50_us,
                    p99_us: l.p99_us,
                    build_ms,
                    bytes_per_triangle: bytes,
                    mismatches,
                    checked: Some(frames),
                    extra: vec![
                        ("workload".into(), Value::Text("dynamic_1000x1k".into())),
                        ("stream".into(), Value::Text(stream.clone())),
                        ("pd_fraction".into(), Value::Number(PD_MAIN)),
                        ("p999_us".into(), Value::Number(l.p999_us)),
                        ("queries".into(), Value::Number(frames as f64)),
                        ("moving_per_frame".into(), Value::Number(moving as f64)),
                        ("cpu".into(), Value::Text(facts.cpu.clone())),
                        (
                            "pointer_chase_ns_64mib".into(),
                            Value::Number(facts.chase_ns),
                        ),
                    ],
                }
            };
        records.push(make(
            "pickcube",
            &pick_latency,
            pick_build_ms,
            pick_bytes,
            None,
        ));
        print!(
            "    {stream}: pickcube {:.1} µs/frame",
            pick_latency.mean_us
        );
        #[cfg(pickcube_embree)]
        {
            let bytes = (embree.bvh_bytes as f64
                + 4.0 * (positions.len() + triangles.len()) as f64)
                / triangles_total as f64;
            let mut r = make(
                "embree",
                &embree_latency,
                embree_build_ms,
                bytes,
                mismatches,
            );
            r.extra.push((
                "ratio_to_pickcube".into(),
                Value::Number(embree_latency.mean_us / pick_latency.mean_us),
            ));
            records.push(r);
            print!(
                ", embree {:.1} µs/frame, mismatches {}/{frames}",
                embree_latency.mean_us,
                mismatches.unwrap_or(0)
            );
        }
        println!();
    }
}

/// Area-weighted surface points of one mesh (the dynamic scene's base object).
struct MeshSamplerLocal {
    corners: Vec<[DVec3; 3]>,
    cdf: Vec<f64>,
}

impl MeshSamplerLocal {
    fn new(positions: &[f32], triangles: &[u32]) -> Self {
        let v = |i: u32| {
            let k = 3 * i as usize;
            DVec3::new(
                positions[k] as f64,
                positions[k + 1] as f64,
                positions[k + 2] as f64,
            )
        };
        let corners: Vec<[DVec3; 3]> = triangles
            .chunks_exact(3)
            .map(|t| [v(t[0]), v(t[1]), v(t[2])])
            .collect();
        let mut total = 0.0;
        let cdf = corners
            .iter()
            .map(|[a, b, c]| {
                total += 0.5 * (*b - *a).cross(*c - *a).length();
                total
            })
            .collect();
        Self { corners, cdf }
    }

    fn point(&self, rng: &mut Rng) -> (DVec3, DVec3) {
        let x = rng.unit() * self.cdf.last().copied().unwrap_or(0.0);
        let t = self.cdf.partition_point(|&c| c < x).min(self.cdf.len() - 1);
        let [a, b, c] = self.corners[t];
        let (mut u, mut v) = (rng.unit(), rng.unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        (
            a + (b - a) * u + (c - a) * v,
            (b - a).cross(c - a).normalize_or_zero(),
        )
    }
}

// ------------------------------------------------------------------------------------------
// Output: markdown table and SVG plot

fn extra_text(r: &Record, key: &str) -> String {
    r.extra
        .iter()
        .find_map(|(k, v)| match v {
            Value::Text(t) if k == key => Some(t.clone()),
            _ => None,
        })
        .unwrap_or_default()
}

fn extra_number(r: &Record, key: &str) -> f64 {
    r.extra
        .iter()
        .find_map(|(k, v)| match v {
            Value::Number(x) if k == key => Some(*x),
            _ => None,
        })
        .unwrap_or(f64::NAN)
}

const SYSTEM_ORDER: [&str; 11] = [
    "pickcube",
    "pickcube-cursor",
    "pickcube-ffi-reset",
    "pickcube-ffi-cursor",
    "pickcube-topology",
    "embree",
    "parry3d",
    "cgal",
    "cgal-hint",
    "boxes",
    "naive",
];

/// The markdown page.
pub fn markdown(records: &[Record], header: &str, command: &str, systems_note: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# pickcube against Embree, CGAL, parry3d and the naive method\n"
    );
    let _ = writeln!(
        out,
        "Written by `pickcube-bench anchors` (issue 7); do not edit by hand. Regenerate with\n\n\
         ```sh\n{command}\n```\n\nPlot: [`anchors.svg`](anchors.svg); records: \
         [`anchors.json`](anchors.json); method and standing against the targets: \
         [`PERFORMANCE.md`](PERFORMANCE.md).\n"
    );
    let _ = writeln!(out, "```\n{}```\n", header);
    let _ = writeln!(out, "{systems_note}\n");
    let _ = writeln!(
        out,
        "Every system answers *the nearest triangle within the pick distance pd* (a ball), or \
         for rays *the first surface hit*; `pickcube-topology` is the library's default pick \
         (cube, vertex > edge > face) and `naive` the paper's `NearestPoint` (nearest \
         position): both answer other questions and are not checked. Before timing, every \
         query's answer is compared with `pickcube` (distances of the returned triangles \
         recomputed in f64, within 1e-5 relative, floor 1e-5·pd; rays: hit distances within \
         1e-5 relative); `mismatches` counts the disagreements over `checked` queries. The \
         `pickcube` row's `mismatches` is its own check against `pickcube::oracle` on a \
         sample. `boxes` and `naive` run the first 300 queries of each stream (100 with \
         `--quick`), only up to 1M triangles. One thread; times per query in µs (mean = batch \
         wall time / queries; percentiles include ≈ 20 ns of clock overhead); `× pickcube` = \
         mean / pickcube's mean in the same run, same stream.\n"
    );
    // Summary: mean µs per system, rows = workload/stream/pd.
    let mut keys: Vec<(String, String, f64, usize)> = Vec::new();
    for r in records {
        let key = (
            extra_text(r, "workload"),
            extra_text(r, "stream"),
            extra_number(r, "pd_fraction"),
            r.triangles,
        );
        if !keys
            .iter()
            .any(|k| k.0 == key.0 && k.1 == key.1 && k.2 == key.2)
        {
            keys.push(key);
        }
    }
    let present: Vec<&str> = SYSTEM_ORDER
        .iter()
        .copied()
        .filter(|s| records.iter().any(|r| r.system == *s))
        .collect();
    let _ = writeln!(out, "## Mean µs per query (× pickcube)\n");
    let _ = write!(out, "| workload | triangles | stream | pd |");
    for s in &present {
        let _ = write!(out, " {s} |");
    }
    let _ = writeln!(out);
    let _ = write!(out, "|---|---:|---|---:|");
    for _ in &present {
        let _ = write!(out, "---:|");
    }
    let _ = writeln!(out);
    for (workload, stream, pd, triangles) in &keys {
        let _ = write!(
            out,
            "| {workload} | {triangles} | {stream} | {:.1}% |",
            pd * 100.0
        );
        for s in &present {
            let cell = records.iter().find(|r| {
                r.system == *s
                    && extra_text(r, "workload") == *workload
                    && extra_text(r, "stream") == *stream
                    && extra_number(r, "pd_fraction") == *pd
            });
            match cell {
                Some(r) => {
                    let ratio = extra_number(r, "ratio_to_pickcube");
                    let bad = match r.mismatches {
                        Some(m) if m > 0 && r.system != "pickcube" => format!(" ⚠{m}"),
                        _ => String::new(),
                    };
                    if ratio.is_finite() && r.system != "pickcube" {
                        let _ = write!(out, " {:.2} (×{ratio:.2}){bad} |", r.mean_us);
                    } else {
                        let _ = write!(out, " {:.2}{bad} |", r.mean_us);
                    }
                }
                None => {
                    let _ = write!(out, " – |");
                }
            }
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(
        out,
        "\n⚠n: n queries whose answer disagreed with pickcube's (see the full table).\n"
    );
    // Build and memory.
    let _ = writeln!(out, "## Build time and memory\n");
    let _ = writeln!(
        out,
        "| workload | triangles | system | build ms | rebuild ms | bytes/triangle |"
    );
    let _ = writeln!(out, "|---|---:|---|---:|---:|---:|");
    let mut seen: Vec<(String, String)> = Vec::new();
    for r in records {
        let key = (extra_text(r, "workload"), r.system.clone());
        if seen.contains(&key) || r.system == "pickcube-topology" {
            continue;
        }
        seen.push(key);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.1} | {} | {:.1} |",
            extra_text(r, "workload"),
            r.triangles,
            r.system,
            r.build_ms,
            match extra_number(r, "rebuild_ms") {
                ms if ms.is_finite() => format!("{ms:.1}"),
                _ => "–".into(),
            },
            r.bytes_per_triangle
        );
    }
    let _ = writeln!(
        out,
        "\nBuild ms: the first build in the process, what loading a model costs. Rebuild ms: \
         the median of {rebuilds} more builds of the same mesh, what an edit costs once the \
         allocator is warm: Embree keeps its memory pooled between scenes, pickcube's builds \
         get fresh pages from the system allocator each time. Measured for pickcube (its \
         Rust-API rows share one scene, each C-API row builds its own) and Embree; CGAL and \
         parry3d are built once (their bytes are measured over that build).\n\nBytes: pickcube = `Mesh::memory_bytes()` (its trees, topology and own copy of the \
         positions); Embree = its memory monitor's bytes for the scene plus the shared vertex \
         and index buffers it reads; CGAL and parry3d = growth of the process's resident set \
         over the build (includes their copies of the geometry); boxes = 24 B of box per \
         triangle plus positions and indices; naive = the positions it scans.\n",
        rebuilds = timing::BUILDS - 1
    );
    // Full table.
    let _ = writeln!(out, "## All measurements\n");
    let _ = writeln!(
        out,
        "| workload | stream | pd | system | queries | mean µs | p50 µs | p99 µs | p99.9 µs | × pickcube | mismatches |"
    );
    let _ = writeln!(out, "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|");
    for r in records {
        let mismatches = match (r.mismatches, r.checked) {
            (Some(m), Some(c)) => format!("{m}/{c}"),
            _ => "–".into(),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {:.1}% | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {} |",
            extra_text(r, "workload"),
            extra_text(r, "stream"),
            extra_number(r, "pd_fraction") * 100.0,
            r.system,
            extra_number(r, "queries"),
            r.mean_us,
            r.p50_us,
            r.p99_us,
            extra_number(r, "p999_us"),
            extra_number(r, "ratio_to_pickcube"),
            mismatches
        );
    }
    out
}

/// The log-log plot: mean query time against triangle count on the torus, one line per
/// system, one panel per stream (pd = 0.5 %).
pub fn svg(records: &[Record]) -> String {
    let panels = ["near_surface", "cursor_path", "random_rays"];
    let colours = [
        ("pickcube", "#d62728"),
        ("pickcube-cursor", "#ff9896"),
        ("pickcube-ffi-cursor", "#8c564b"),
        ("pickcube-topology", "#e377c2"),
        ("embree", "#1f77b4"),
        ("parry3d", "#2ca02c"),
        ("cgal", "#9467bd"),
        ("cgal-hint", "#c5b0d5"),
        ("boxes", "#7f7f7f"),
        ("naive", "#bcbd22"),
    ];
    let (pw, ph, ml, mt, mb) = (360.0, 300.0, 60.0, 40.0, 50.0);
    let width = ml + panels.len() as f64 * (pw + 30.0) + 150.0;
    let height = mt + ph + mb;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"11\">"
    );
    let _ = writeln!(out, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let torus: Vec<&Record> = records
        .iter()
        .filter(|r| extra_text(r, "workload").starts_with("torus_"))
        .filter(|r| (extra_number(r, "pd_fraction") - PD_MAIN).abs() < 1e-9)
        .collect();
    let (xmin, xmax) = (1e4f64.log10() - 0.2, 4e6f64.log10() + 0.2);
    let ys: Vec<f64> = torus
        .iter()
        .map(|r| r.mean_us)
        .filter(|y| *y > 0.0)
        .collect();
    let ymin = ys
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(1e-3)
        .log10()
        .floor();
    let ymax = ys
        .iter()
        .copied()
        .fold(0.0, f64::max)
        .max(1.0)
        .log10()
        .ceil();
    for (k, panel) in panels.iter().enumerate() {
        let x0 = ml + k as f64 * (pw + 30.0);
        let sx = |t: f64| x0 + (t.log10() - xmin) / (xmax - xmin) * pw;
        let sy = |y: f64| mt + ph - (y.log10() - ymin) / (ymax - ymin) * ph;
        let _ = writeln!(
            out,
            "<rect x=\"{x0:.1}\" y=\"{mt:.1}\" width=\"{pw:.1}\" height=\"{ph:.1}\" fill=\"none\" stroke=\"#444\"/>"
        );
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"13\">{panel} (pd 0.5%)</text>",
            x0 + pw / 2.0,
            mt - 12.0
        );
        for e in (ymin as i32)..=(ymax as i32) {
            let y = sy(10f64.powi(e));
            let _ = writeln!(
                out,
                "<line x1=\"{x0:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/>\
                 <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
                x0 + pw,
                x0 - 4.0,
                y + 4.0,
                10f64.powi(e)
            );
        }
        for (t, label) in [(1e4, "10k"), (1e5, "100k"), (1e6, "1M"), (4e6, "4M")] {
            let x = sx(t);
            let _ = writeln!(
                out,
                "<line x1=\"{x:.1}\" y1=\"{mt:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#eee\"/>\
                 <text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{label}</text>",
                mt + ph,
                mt + ph + 15.0
            );
        }
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">triangles (bumpy torus)</text>",
            x0 + pw / 2.0,
            mt + ph + 32.0
        );
        if k == 0 {
            let _ = writeln!(
                out,
                "<text transform=\"translate(16,{:.1}) rotate(-90)\" text-anchor=\"middle\">mean µs per query (log)</text>",
                mt + ph / 2.0
            );
        }
        for (system, colour) in colours {
            let mut pts: Vec<(f64, f64)> = torus
                .iter()
                .filter(|r| r.system == system && extra_text(r, "stream") == *panel)
                .map(|r| (r.triangles as f64, r.mean_us))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if pts.is_empty() {
                continue;
            }
            let path: Vec<String> = pts
                .iter()
                .map(|&(t, y)| format!("{:.1},{:.1}", sx(t), sy(y)))
                .collect();
            let _ = writeln!(
                out,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"/>",
                path.join(" ")
            );
            for &(t, y) in &pts {
                let _ = writeln!(
                    out,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{colour}\"><title>{system} {t}: {y:.3} µs</title></circle>",
                    sx(t),
                    sy(y)
                );
            }
        }
    }
    let lx = ml + panels.len() as f64 * (pw + 30.0);
    for (i, (system, colour)) in colours.iter().enumerate() {
        if !records.iter().any(|r| r.system == *system) {
            continue;
        }
        let y = mt + 10.0 + 18.0 * i as f64;
        let _ = writeln!(
            out,
            "<line x1=\"{lx:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{colour}\" stroke-width=\"3\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\">{system}</text>",
            lx + 20.0,
            lx + 26.0,
            y + 4.0
        );
    }
    let _ = writeln!(out, "</svg>");
    out
}

/// Runs the scenario; prints progress, returns the records (and writes anchors.md/.svg next
/// to the JSON file when `--json` is given).
pub fn run(options: &Options) -> Vec<Record> {
    let started = Instant::now();
    let plan = Plan::new(options);
    let chase_ns =
        crate::machine::pointer_chase_ns(64 << 20, if plan.quick { 1_000_000 } else { 4_000_000 });
    let facts = RunFacts {
        cpu: MachineFacts::collect().cpu_model,
        chase_ns,
    };
    let mut systems_note = String::from("Systems in this run: pickcube (Rust API and C ABI)");
    if cfg!(pickcube_embree) {
        systems_note.push_str(", Embree 3.13 (`rtcPointQuery` + closest-triangle callback, `rtcIntersect1`; MEDIUM, threads=1)");
    } else {
        systems_note.push_str("; Embree NOT BUILT (libembree-dev missing at build time)");
    }
    if cfg!(pickcube_cgal) {
        systems_note.push_str(", CGAL 5.5 `AABB_tree` (`closest_point_and_primitive`, with `accelerate_distance_queries`; `first_intersection` for rays)");
    } else {
        systems_note.push_str("; CGAL NOT BUILT (libcgal-dev missing at build time)");
    }
    systems_note.push_str(", parry3d 0.31 `TriMesh` (`project_local_point_and_get_location_with_max_dist`, `cast_local_ray`), naive, boxes.");
    println!("anchors: {systems_note}");
    println!(
        "pointer chase (random cyclic permutation over 64 MiB): {chase_ns:.1} ns per dependent load"
    );
    println!();
    let mut records = Vec::new();
    let mut notes = Vec::new();
    for &size in &plan.sizes {
        let mesh = TorusMesh::with_triangles(&BumpyTorus::BENCH, size);
        let w = Workload::new(
            format!("torus_{}", label(mesh.triangle_count())),
            WorkloadKind::Torus,
            mesh.positions,
            mesh.triangles,
        );
        run_workload(&w, &plan, &facts, &mut records, &mut notes);
    }
    if plan.cad {
        let model = CadModel::slotted_plate(20, 40, 12);
        let w = Workload::new(
            "cad_plate".into(),
            WorkloadKind::Generic,
            model.positions,
            model.triangles,
        );
        run_workload(&w, &plan, &facts, &mut records, &mut notes);
    }
    for path in &plan.meshes {
        match crate::meshio::load(path) {
            Ok(mesh) => {
                let name = path
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or("mesh")
                    .to_string();
                let w = Workload::new(
                    format!("mesh_{name}"),
                    WorkloadKind::Generic,
                    mesh.positions,
                    mesh.triangles,
                );
                run_workload(&w, &plan, &facts, &mut records, &mut notes);
            }
            Err(e) => eprintln!("anchors: skipping --mesh {}: {e}", path.display()),
        }
    }
    if plan.dynamic {
        run_dynamic(&facts, &mut records, 300);
    } else {
        println!("dynamic scene (1,000 objects): skipped under --quick");
    }
    if !notes.is_empty() {
        println!("\nfirst disagreements:");
        for n in notes.iter().take(30) {
            println!("  {n}");
        }
    }
    println!("\nanchors took {:.1} s\n", started.elapsed().as_secs_f64());
    if let Some(json) = &options.json {
        let dir = json.parent().map(Path::to_path_buf).unwrap_or_default();
        let facts_text = MachineFacts::collect().describe()
            + &format!(
                "pointer chase: {chase_ns:.1} ns per dependent load (random cyclic permutation over 64 MiB)\n"
            );
        let command = if plan.quick {
            format!(
                "cargo run --release -p pickcube-bench -- anchors --quick --json {}",
                json.display()
            )
        } else {
            format!(
                "cargo run --release -p pickcube-bench -- anchors --json {}",
                json.display()
            )
        };
        let md = markdown(&records, &facts_text, &command, &systems_note);
        for (name, text) in [("anchors.md", md), ("anchors.svg", svg(&records))] {
            let path = dir.join(name);
            match std::fs::write(&path, text) {
                Ok(()) => println!("wrote {}", path.display()),
                Err(e) => eprintln!("anchors: cannot write {}: {e}", path.display()),
            }
        }
    }
    records
}

fn label(n: usize) -> String {
    if n >= 1_000_000 {
        format!("{}M", (n as f64 / 1e6).round())
    } else {
        format!("{}k", (n as f64 / 1e3).round())
    }
}

/// The table printed at the end of the run: one line per record.
pub fn table(records: &[Record]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<34} {:>5} {:<20} {:>9} {:>9} {:>9} {:>9} {:>8} {:>10} {:>8} {:>11}",
        "workload/stream",
        "pd%",
        "system",
        "mean µs",
        "p50 µs",
        "p99 µs",
        "p99.9 µs",
        "×pickc",
        "build ms",
        "B/tri",
        "mismatches"
    );
    for r in records {
        let mismatches = match (r.mismatches, r.checked) {
            (Some(m), Some(c)) => format!("{m}/{c}"),
            _ => "-".into(),
        };
        let _ = writeln!(
            out,
            "{:<34} {:>5.1} {:<20} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>8.2} {:>10.1} {:>8.1} {:>11}",
            r.scenario,
            extra_number(r, "pd_fraction") * 100.0,
            r.system,
            r.mean_us,
            r.p50_us,
            r.p99_us,
            extra_number(r, "p999_us"),
            extra_number(r, "ratio_to_pickcube"),
            r.build_ms,
            r.bytes_per_triangle,
            mismatches
        );
    }
    out
}
