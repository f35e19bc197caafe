//! Candidate generation from gathered primitives: one set of rules for the accelerated path
//! and the brute-force oracle. Everything is computed in the query frame (world axes, the
//! cursor at the origin) and reported in world space.

use glam::{DAffine3, DVec2, DVec3};

use super::context::SnapContext;
use super::features::{CircleFit, EdgeShape, FeatureKind, closest_on_polyline};
use super::gather::{GSegment, GTriangle, Gathered};
use super::view::{View, closest_segment_line};
use super::{SnapCandidate, SnapDesc, SnapGuide, SnapIdentity, SnapMode, SnapRule};
use crate::geom;
use crate::query::{EntityKind, Hit, NO_INDEX};
use crate::scene::{ObjectId, ObjectInstance, Snapshot};

/// The angles of [`SnapMode::Angle`], in degrees (FreeCAD's list).
///
/// cbindgen:ignore
pub const SNAP_ANGLES_DEGREES: [u32; 16] = [
    0, 30, 45, 60, 90, 120, 135, 150, 180, 210, 225, 240, 270, 300, 315, 330,
];

/// Working plane in the query frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlaneFrame {
    pub origin: DVec3,
    pub u: DVec3,
    pub v: DVec3,
    pub n: DVec3,
    pub grid: DVec2,
}

/// A snap call's settings resolved to world units and the query frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Setup {
    pub desc: SnapDesc,
    pub position: DVec3,
    /// Snap tolerance.
    pub tolerance: f64,
    /// Tolerance plus the hysteresis margin: the radius for the previous winner.
    pub radius: f64,
    /// Largest gap between two edges that still counts as a 3D intersection.
    pub gap: f64,
    /// Radius within which primitives are gathered.
    pub gather_radius: f64,
    pub reference: Option<DVec3>,
    pub plane: Option<PlaneFrame>,
    pub need_region: bool,
    pub need_vertices: bool,
    pub need_segments: bool,
    pub need_faces: bool,
    pub need_features: bool,
    /// The camera view for apparent intersections in it.
    pub view: Option<View>,
}

impl Setup {
    pub(crate) fn new(desc: &SnapDesc, position: DVec3, tolerance: f64, margin: f64) -> Self {
        let m = desc.modes;
        let radius = tolerance + margin;
        let gap = tolerance * 1e-3;
        let has_ref = desc.reference.is_some();
        let need_segments = m.contains(SnapMode::NearEdge)
            || m.contains(SnapMode::Intersection)
            || m.contains(SnapMode::Extension)
            || m.contains(SnapMode::Parallel)
            || (has_ref && m.contains(SnapMode::Perpendicular));
        let need_faces = m.contains(SnapMode::NearFace)
            || m.contains(SnapMode::Intersection)
            || (has_ref && m.contains(SnapMode::Perpendicular));
        let need_features = m.contains(SnapMode::Midpoint)
            || m.contains(SnapMode::Center)
            || m.contains(SnapMode::Angle);
        let need_vertices = m.contains(SnapMode::Endpoint);
        let plane = desc.working_plane.map(|wp| {
            let (u, v, n) = wp.axes();
            PlaneFrame {
                origin: wp.origin - position,
                u,
                v,
                n,
                grid: wp.grid_spacing,
            }
        });
        let mut setup = Self {
            desc: *desc,
            position,
            tolerance,
            radius,
            gap,
            gather_radius: radius + gap,
            reference: desc.reference.map(|r| r - position),
            plane,
            need_region: need_segments || need_faces || need_features || need_vertices,
            need_vertices,
            need_segments,
            need_faces,
            need_features,
            view: None,
        };
        setup.view = View::new(&setup);
        setup
    }

    /// The working-plane normal when apparent intersections are wanted.
    pub(crate) fn line_normal(&self) -> Option<DVec3> {
        if self.desc.apparent_intersections && self.desc.modes.contains(SnapMode::Intersection) {
            self.plane.map(|p| p.n)
        } else {
            None
        }
    }
}

/// Collects eligible candidates.
struct Sink<'a> {
    setup: &'a Setup,
    last: Option<SnapIdentity>,
    out: &'a mut Vec<SnapCandidate>,
}

impl Sink<'_> {
    /// Cheap pre-check before hits are built.
    #[inline]
    fn in_range(&self, mode: SnapMode, q: DVec3) -> bool {
        self.setup.desc.modes.contains(mode) && q.length() <= self.setup.radius
    }

    fn offer(
        &mut self,
        mode: SnapMode,
        q: DVec3,
        hits: [Option<Hit>; 2],
        index: u32,
        guide: SnapGuide,
    ) {
        if !self.in_range(mode, q) {
            return;
        }
        let distance = q.length();
        let mut c = SnapCandidate {
            mode,
            point: self.setup.position + q,
            distance,
            hits,
            index,
            guide,
            winner: false,
            rule: SnapRule::OnlyCandidate,
            sticky: false,
        };
        c.sticky = self.last == Some(SnapIdentity::of(&c));
        if distance <= self.setup.tolerance || (c.sticky && distance <= self.setup.radius) {
            self.out.push(c);
        }
    }
}

fn base_hit(instance: &ObjectInstance, kind: EntityKind, element: u32, position: DVec3) -> Hit {
    Hit {
        kind,
        object: instance.id,
        user_data: instance.user_data,
        mesh: instance.mesh_id,
        element,
        triangle: NO_INDEX,
        point: position,
        normal: DVec3::ZERO,
        distance: 0.0,
        edge_parameter: -1.0,
    }
}

fn vertex_hit(instance: &ObjectInstance, position: DVec3, v: u32, q: DVec3) -> Hit {
    Hit {
        point: position + q,
        distance: q.length(),
        ..base_hit(instance, EntityKind::Vertex, v, position)
    }
}

fn edge_hit(instance: &ObjectInstance, position: DVec3, edge: u32, param: f64, q: DVec3) -> Hit {
    Hit {
        point: position + q,
        distance: q.length(),
        edge_parameter: param,
        ..base_hit(instance, EntityKind::Edge, edge, position)
    }
}

fn face_hit(
    instance: &ObjectInstance,
    position: DVec3,
    face: u32,
    triangle: u32,
    q: DVec3,
    normal: DVec3,
) -> Hit {
    Hit {
        point: position + q,
        distance: q.length(),
        triangle,
        normal,
        ..base_hit(instance, EntityKind::Face, face, position)
    }
}

/// Mesh storage coordinates to the query frame.
fn to_query(instance: &ObjectInstance, position: DVec3) -> DAffine3 {
    crate::query::ray_frame(instance, position)
}

fn world_normal(instance: &ObjectInstance, local: DVec3) -> DVec3 {
    (instance.from_world.matrix3.transpose() * local).normalize_or_zero()
}

/// The edge's point nearest to `target` (query frame): a hit.
fn nearest_edge_hit(instance: &ObjectInstance, position: DVec3, edge: u32, target: DVec3) -> Hit {
    let map = to_query(instance, position);
    let pts = instance.mesh.topology.edge(edge as usize);
    let (param, q) = closest_on_polyline(
        pts,
        |i| map.transform_point3(instance.mesh.positions[i as usize].as_dvec3()),
        target,
    );
    edge_hit(instance, position, edge, param, q)
}

/// Closest points of two segments: parameters `(s, t)` (Ericson 5.1.9); `None` when they are
/// parallel (no unique answer).
fn closest_segment_segment(a0: DVec3, a1: DVec3, b0: DVec3, b1: DVec3) -> Option<(f64, f64)> {
    let d1 = a1 - a0;
    let d2 = b1 - b0;
    let r = a0 - b0;
    let a = d1.dot(d1);
    let e = d2.dot(d2);
    if !(a > 0.0 && e > 0.0) {
        return None;
    }
    let f = d2.dot(r);
    let c = d1.dot(r);
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    if !(denom > 1e-12 * a * e) {
        return None;
    }
    let mut s = ((b * f - c * e) / denom).clamp(0.0, 1.0);
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    Some((s, t))
}

/// At most this many segments (and triangles) nearest to the cursor take part in the pairwise
/// intersection tests, so a dense region costs at most about 2000 pair tests.
///
/// cbindgen:ignore
pub const MAX_INTERSECTION_PRIMITIVES: usize = 64;

/// Buffers candidate generation reuses from one snap to the next.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    hover: Vec<(f64, ObjectId, u32)>,
    by_distance: Vec<(f64, GSegment)>,
    segments: Vec<GSegment>,
    apparent: Vec<GSegment>,
    triangles_by_distance: Vec<(f64, GTriangle)>,
    triangles: Vec<GTriangle>,
    edges: Vec<(ObjectId, u32)>,
}

/// The segments nearest to the cursor (all of them when there are few), in canonical order;
/// `by_distance` and `out` are buffers.
fn nearest_segments<'a>(
    all: &'a [GSegment],
    distance: impl Fn(&GSegment) -> f64,
    by_distance: &mut Vec<(f64, GSegment)>,
    out: &'a mut Vec<GSegment>,
) -> &'a [GSegment] {
    if all.len() <= MAX_INTERSECTION_PRIMITIVES {
        return all;
    }
    let v = by_distance;
    v.clear();
    v.extend(all.iter().map(|s| (distance(s), *s)));
    v.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then((a.1.obj, a.1.edge, a.1.segment).cmp(&(b.1.obj, b.1.edge, b.1.segment)))
    });
    v.truncate(MAX_INTERSECTION_PRIMITIVES);
    v.sort_by_key(|x| (x.1.obj, x.1.edge, x.1.segment));
    out.clear();
    out.extend(v.iter().map(|x| x.1));
    out
}

/// The triangles nearest to the cursor (all of them when there are few), in canonical order;
/// `by_distance` and `out` are buffers.
fn nearest_triangles<'a>(
    all: &'a [GTriangle],
    by_distance: &mut Vec<(f64, GTriangle)>,
    out: &'a mut Vec<GTriangle>,
) -> &'a [GTriangle] {
    if all.len() <= MAX_INTERSECTION_PRIMITIVES {
        return all;
    }
    let v = by_distance;
    v.clear();
    v.extend(all.iter().map(|t| (t.q.length(), *t)));
    v.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then((a.1.obj, a.1.triangle).cmp(&(b.1.obj, b.1.triangle)))
    });
    v.truncate(MAX_INTERSECTION_PRIMITIVES);
    v.sort_by_key(|x| (x.1.obj, x.1.triangle));
    out.clear();
    out.extend(v.iter().map(|x| x.1));
    out
}

/// Whether two segments are neighbours on the same polyline (they share an end point).
fn same_polyline_neighbours(x: &GSegment, y: &GSegment) -> bool {
    x.obj == y.obj
        && x.edge == y.edge
        && (x.ia == y.ia || x.ia == y.ib || x.ib == y.ia || x.ib == y.ib)
}

/// A circle in the query frame, when the object's transform keeps it a circle.
struct WorldCircle {
    centre: DVec3,
    normal: DVec3,
    radius: f64,
    d0: DVec3,
    d1: DVec3,
}

fn world_circle(map: &DAffine3, c: &CircleFit, setup: &Setup) -> Option<WorldCircle> {
    let e0 = map.matrix3 * (c.e0 * c.radius);
    let e1 = map.matrix3 * (c.e1() * c.radius);
    let (l0, l1) = (e0.length(), e1.length());
    if (l0 - l1).abs() > 1e-9 * l0 || e0.dot(e1).abs() > 1e-9 * l0 * l1 {
        return None; // an ellipse under this transform
    }
    let mut normal = e0.cross(e1).normalize();
    let (up, right, second) = match setup.plane {
        Some(p) => (p.n, p.u, p.v),
        None => (DVec3::Z, DVec3::X, DVec3::Y),
    };
    let side = [up, second, right]
        .into_iter()
        .map(|a| normal.dot(a))
        .find(|d| d.abs() > 1e-12)
        .unwrap_or(1.0);
    if side < 0.0 {
        normal = -normal;
    }
    let mut d0 = right - normal * right.dot(normal);
    if d0.length() < 1e-6 {
        d0 = second - normal * second.dot(normal);
    }
    let d0 = d0.normalize();
    Some(WorldCircle {
        centre: map.transform_point3(c.centre),
        normal,
        radius: 0.5 * (l0 + l1),
        d0,
        d1: normal.cross(d0),
    })
}

/// Generates every eligible candidate from the gathered primitives. `hovered` receives the
/// straight edges with a segment within the tolerance, nearest first.
pub(crate) fn generate(
    snapshot: &Snapshot,
    setup: &Setup,
    ctx: &mut SnapContext,
    g: &Gathered,
    out: &mut Vec<SnapCandidate>,
    hovered: &mut Vec<(ObjectId, u32)>,
) {
    let position = setup.position;
    let modes = setup.desc.modes;
    let mut scratch = std::mem::take(&mut ctx.scratch);
    let Scratch {
        hover,
        by_distance,
        segments: nearest_buffer,
        apparent,
        triangles_by_distance,
        triangles: triangles_buffer,
        edges,
    } = &mut scratch;
    let mut sink = Sink {
        setup,
        last: ctx.last_winner(),
        out,
    };
    let instance_of = |obj: u32| {
        snapshot
            .slot(g.objects[obj as usize].slot)
            .expect("gathered slots are live")
    };

    // Endpoints.
    for v in &g.vertices {
        if sink.in_range(SnapMode::Endpoint, v.q) {
            let inst = instance_of(v.obj);
            let hit = vertex_hit(inst, position, v.vertex, v.q);
            sink.offer(
                SnapMode::Endpoint,
                v.q,
                [Some(hit), None],
                NO_INDEX,
                SnapGuide::None,
            );
        }
    }

    // Segments: near edge and perpendicular (one per polyline), hovered straight edges.
    hover.clear();
    let mut i = 0;
    while i < g.segments.len() {
        let first = g.segments[i];
        let mut j = i;
        let mut near: Option<(f64, DVec3, f64)> = None;
        let mut perp: Option<(f64, DVec3, f64)> = None;
        while j < g.segments.len()
            && g.segments[j].obj == first.obj
            && g.segments[j].edge == first.edge
        {
            let s = g.segments[j];
            let (q, t) = (s.q, s.t);
            let d = q.length();
            if near.is_none_or(|n| d < n.0) {
                near = Some((d, q, s.segment as f64 + t));
            }
            if let Some(r) = setup.reference {
                let ab = s.b - s.a;
                let len2 = ab.length_squared();
                if len2 > 0.0 {
                    let t0 = (r - s.a).dot(ab) / len2;
                    if (0.0..=1.0).contains(&t0) {
                        let f = s.a + ab * t0;
                        let df = f.length();
                        if f.distance(r) > 1e-9 * setup.tolerance.max(f64::MIN_POSITIVE)
                            && perp.is_none_or(|p| df < p.0)
                        {
                            perp = Some((df, f, s.segment as f64 + t0));
                        }
                    }
                }
            }
            j += 1;
        }
        let inst = instance_of(first.obj);
        if let Some((d, q, param)) = near {
            if modes.contains(SnapMode::NearEdge) {
                let hit = edge_hit(inst, position, first.edge, param, q);
                sink.offer(
                    SnapMode::NearEdge,
                    q,
                    [Some(hit), None],
                    NO_INDEX,
                    SnapGuide::None,
                );
            }
            let shape = g.objects[first.obj as usize]
                .features
                .edges
                .get(first.edge as usize)
                .copied();
            let straight = matches!(shape, Some(EdgeShape::Straight { .. }));
            if d <= setup.tolerance && straight {
                hover.push((d, inst.id, first.edge));
            }
        }
        if let (Some((_, f, param)), Some(r)) = (perp, setup.reference) {
            if sink.in_range(SnapMode::Perpendicular, f) {
                let hit = edge_hit(inst, position, first.edge, param, f);
                let guide = SnapGuide::Line {
                    from: position + r,
                    to: position + f,
                };
                sink.offer(
                    SnapMode::Perpendicular,
                    f,
                    [Some(hit), None],
                    NO_INDEX,
                    guide,
                );
            }
        }
        i = j;
    }
    hover.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    hovered.clear();
    for (_, id, e) in hover.iter() {
        if !hovered.contains(&(*id, *e)) {
            hovered.push((*id, *e));
        }
    }

    // Intersections of two edges in 3D.
    if modes.contains(SnapMode::Intersection) {
        let segments = nearest_segments(&g.segments, |s| s.q.length(), by_distance, nearest_buffer);
        for (x_i, x) in segments.iter().enumerate() {
            for y in &segments[x_i + 1..] {
                if same_polyline_neighbours(x, y) {
                    continue;
                }
                let Some((s, t)) = closest_segment_segment(x.a, x.b, y.a, y.b) else {
                    continue;
                };
                let p = x.a + (x.b - x.a) * s;
                let q = y.a + (y.b - y.a) * t;
                if p.distance(q) > setup.gap {
                    continue;
                }
                let m = (p + q) * 0.5;
                if !sink.in_range(SnapMode::Intersection, m) {
                    continue;
                }
                let hx = edge_hit(
                    instance_of(x.obj),
                    position,
                    x.edge,
                    x.segment as f64 + s,
                    p,
                );
                let hy = edge_hit(
                    instance_of(y.obj),
                    position,
                    y.edge,
                    y.segment as f64 + t,
                    q,
                );
                sink.offer(
                    SnapMode::Intersection,
                    m,
                    [Some(hx), Some(hy)],
                    0,
                    SnapGuide::None,
                );
            }
        }
        // Apparent intersections in the working plane.
        if let (Some(plane), Some(_)) = (setup.plane, setup.line_normal()) {
            let flat = |p: DVec3| {
                let d = p - plane.origin;
                DVec2::new(d.dot(plane.u), d.dot(plane.v))
            };
            let ls = nearest_segments(
                &g.line_segments,
                |s| {
                    let f = |p: DVec3| p - plane.n * p.dot(plane.n);
                    geom::closest_point_on_segment(DVec3::ZERO, f(s.a), f(s.b))
                        .0
                        .length()
                },
                by_distance,
                apparent,
            );
            for (x_i, x) in ls.iter().enumerate() {
                for y in &ls[x_i + 1..] {
                    if same_polyline_neighbours(x, y) {
                        continue;
                    }
                    let (p0, p1, q0, q1) = (flat(x.a), flat(x.b), flat(y.a), flat(y.b));
                    let (d1, d2) = (p1 - p0, q1 - q0);
                    let denom = d1.perp_dot(d2);
                    if !(denom.abs() > 1e-12 * d1.length() * d2.length()) {
                        continue;
                    }
                    let w = q0 - p0;
                    let s = w.perp_dot(d2) / denom;
                    let t = w.perp_dot(d1) / denom;
                    if !((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t)) {
                        continue;
                    }
                    let pa = x.a + (x.b - x.a) * s;
                    let pb = y.a + (y.b - y.a) * t;
                    let uv = p0 + d1 * s;
                    let m = plane.origin + plane.u * uv.x + plane.v * uv.y;
                    let on_plane = |p: DVec3| (p - plane.origin).dot(plane.n).abs() <= setup.gap;
                    if pa.distance(pb) <= setup.gap && on_plane(pa) && on_plane(pb) {
                        continue; // a real intersection in the plane: reported as such
                    }
                    if !sink.in_range(SnapMode::Intersection, m) {
                        continue;
                    }
                    let hx = edge_hit(
                        instance_of(x.obj),
                        position,
                        x.edge,
                        x.segment as f64 + s,
                        pa,
                    );
                    let hy = edge_hit(
                        instance_of(y.obj),
                        position,
                        y.edge,
                        y.segment as f64 + t,
                        pb,
                    );
                    sink.offer(
                        SnapMode::Intersection,
                        m,
                        [Some(hx), Some(hy)],
                        1,
                        SnapGuide::None,
                    );
                }
            }
        }
        // Apparent intersections in the camera view: the screen projections cross within
        // the radius of the cursor's pixel; the point is on the edge nearer to the eye.
        if let Some(view) = &setup.view {
            let world = |p: DVec3| position + p;
            let vs = nearest_segments(
                &g.view_segments,
                |s| {
                    view.segment_distance(world(s.a), world(s.b))
                        .unwrap_or(f64::INFINITY)
                },
                by_distance,
                apparent,
            );
            for (x_i, x) in vs.iter().enumerate() {
                for y in &vs[x_i + 1..] {
                    if same_polyline_neighbours(x, y) {
                        continue;
                    }
                    let (Some((p0, p1)), Some((q0, q1))) = (
                        view.project_segment(world(x.a), world(x.b)),
                        view.project_segment(world(y.a), world(y.b)),
                    ) else {
                        continue;
                    };
                    let (d1, d2) = (p1 - p0, q1 - q0);
                    let denom = d1.perp_dot(d2);
                    if !(denom.abs() > 1e-12 * d1.length() * d2.length()) {
                        continue;
                    }
                    let w = q0 - p0;
                    let (s, t) = (w.perp_dot(d2) / denom, w.perp_dot(d1) / denom);
                    if !((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t)) {
                        continue;
                    }
                    let crossing = p0 + d1 * s;
                    if crossing.distance(view.cursor) > view.radius {
                        continue;
                    }
                    let Some((o, d)) = view.line_through(crossing) else {
                        continue;
                    };
                    let o = o - position;
                    let sx = closest_segment_line(x.a, x.b, o, d);
                    let sy = closest_segment_line(y.a, y.b, o, d);
                    let px = x.a + (x.b - x.a) * sx;
                    let py = y.a + (y.b - y.a) * sy;
                    if px.distance(py) <= setup.gap {
                        continue; // they meet in 3D: reported as such
                    }
                    let (near, far) = if (py - o).dot(d) < (px - o).dot(d) {
                        ((y, sy, py), (x, sx, px))
                    } else {
                        ((x, sx, px), (y, sy, py))
                    };
                    if !sink.in_range(SnapMode::Intersection, near.2) {
                        continue;
                    }
                    let hn = edge_hit(
                        instance_of(near.0.obj),
                        position,
                        near.0.edge,
                        near.0.segment as f64 + near.1,
                        near.2,
                    );
                    let hf = edge_hit(
                        instance_of(far.0.obj),
                        position,
                        far.0.edge,
                        far.0.segment as f64 + far.1,
                        far.2,
                    );
                    sink.offer(
                        SnapMode::Intersection,
                        near.2,
                        [Some(hn), Some(hf)],
                        3,
                        SnapGuide::None,
                    );
                }
            }
        }
        // An edge piercing a face of another object.
        let triangles = nearest_triangles(&g.triangles, triangles_by_distance, triangles_buffer);
        for s in segments {
            for tri in triangles {
                if s.obj == tri.obj {
                    continue;
                }
                let dir = s.b - s.a;
                let Some(t) = geom::ray_triangle(s.a, dir, tri.a, tri.b, tri.c, 0.0, 1.0) else {
                    continue;
                };
                let p = s.a + dir * t;
                if !sink.in_range(SnapMode::Intersection, p) {
                    continue;
                }
                let (ie, it) = (instance_of(s.obj), instance_of(tri.obj));
                let n = (tri.b - tri.a).cross(tri.c - tri.a).normalize_or_zero();
                let he = edge_hit(ie, position, s.edge, s.segment as f64 + t, p);
                let hf = face_hit(it, position, tri.face, tri.triangle, p, n);
                sink.offer(
                    SnapMode::Intersection,
                    p,
                    [Some(he), Some(hf)],
                    2,
                    SnapGuide::None,
                );
            }
        }
    }

    // Extension and parallel: straight edges hovered now or recently.
    if modes.contains(SnapMode::Extension) || modes.contains(SnapMode::Parallel) {
        edges.clear();
        edges.extend_from_slice(hovered);
        for e in ctx.hover_history() {
            if !edges.contains(&e) {
                edges.push(e);
            }
        }
        edges.sort_unstable();
        for &(id, edge) in edges.iter() {
            let Some(inst) = snapshot.object(id) else {
                continue;
            };
            if inst.mask & setup.desc.object_mask == 0
                || edge as usize >= inst.mesh.topology.edge_count()
            {
                continue;
            }
            let features = ctx.features(inst);
            let EdgeShape::Straight { a, b } = features.edges[edge as usize] else {
                continue;
            };
            let map = to_query(inst, position);
            let (a, b) = (map.transform_point3(a), map.transform_point3(b));
            let Some(d) = (b - a).try_normalize() else {
                continue;
            };
            let last_param = (inst.mesh.topology.edge(edge as usize).len() - 1) as f64;
            // Beyond the last point (index 1) and before the first (index 0).
            let tb = -b.dot(d);
            if tb > 0.0 {
                let p = b + d * tb;
                if sink.in_range(SnapMode::Extension, p) {
                    let hit = edge_hit(inst, position, edge, last_param, b);
                    let guide = SnapGuide::Line {
                        from: position + b,
                        to: position + p,
                    };
                    sink.offer(SnapMode::Extension, p, [Some(hit), None], 1, guide);
                }
            }
            let ta = a.dot(d);
            if ta > 0.0 {
                let p = a - d * ta;
                if sink.in_range(SnapMode::Extension, p) {
                    let hit = edge_hit(inst, position, edge, 0.0, a);
                    let guide = SnapGuide::Line {
                        from: position + a,
                        to: position + p,
                    };
                    sink.offer(SnapMode::Extension, p, [Some(hit), None], 0, guide);
                }
            }
            if let Some(r) = setup.reference {
                let p = r + d * (-r).dot(d);
                if sink.in_range(SnapMode::Parallel, p) {
                    let hit = nearest_edge_hit(inst, position, edge, p);
                    let guide = SnapGuide::Line {
                        from: position + r,
                        to: position + p,
                    };
                    sink.offer(SnapMode::Parallel, p, [Some(hit), None], NO_INDEX, guide);
                }
            }
        }
    }

    // Features: midpoints, centres, angle points.
    for f in &g.features {
        let gobj = &g.objects[f.obj as usize];
        let feature = gobj.features.features[f.feature as usize];
        let inst = instance_of(f.obj);
        let map = to_query(inst, position);
        match feature.kind {
            FeatureKind::EdgeMidpoint { edge } | FeatureKind::SegmentMidpoint { edge, .. } => {
                let q = map.transform_point3(feature.point);
                if sink.in_range(SnapMode::Midpoint, q) {
                    let index = match feature.kind {
                        FeatureKind::SegmentMidpoint { segment, .. } => segment,
                        _ => NO_INDEX,
                    };
                    let hit = edge_hit(inst, position, edge, feature.edge_parameter, q);
                    sink.offer(
                        SnapMode::Midpoint,
                        q,
                        [Some(hit), None],
                        index,
                        SnapGuide::None,
                    );
                }
            }
            FeatureKind::FaceCentroid { face_info } => {
                let info = gobj.features.faces[face_info as usize];
                let q = map.transform_point3(info.centroid);
                if sink.in_range(SnapMode::Center, q) {
                    let nq = map.transform_point3(info.nearest);
                    let n = world_normal(inst, info.normal);
                    let hit = face_hit(inst, position, info.face, info.triangle, nq, n);
                    sink.offer(
                        SnapMode::Center,
                        q,
                        [Some(hit), None],
                        NO_INDEX,
                        SnapGuide::None,
                    );
                }
            }
            FeatureKind::Circle { edge } => {
                let EdgeShape::Circle(c) = gobj.features.edges[edge as usize] else {
                    continue;
                };
                let wc = world_circle(&map, &c, setup);
                let guide = match &wc {
                    Some(w) => SnapGuide::Circle {
                        centre: position + w.centre,
                        normal: w.normal,
                        radius: w.radius,
                    },
                    None => SnapGuide::None,
                };
                let centre = map.transform_point3(c.centre);
                if sink.in_range(SnapMode::Center, centre) {
                    let hit = nearest_edge_hit(inst, position, edge, centre);
                    sink.offer(SnapMode::Center, centre, [Some(hit), None], NO_INDEX, guide);
                }
                let Some(w) = wc else { continue };
                if !modes.contains(SnapMode::Angle) {
                    continue;
                }
                for deg in SNAP_ANGLES_DEGREES {
                    let a = (deg as f64).to_radians();
                    let p = w.centre + (w.d0 * a.cos() + w.d1 * a.sin()) * w.radius;
                    if !sink.in_range(SnapMode::Angle, p) {
                        continue;
                    }
                    let local = inst.from_world.transform_point3(position + p);
                    if !c.covers(local) {
                        continue;
                    }
                    let hit = nearest_edge_hit(inst, position, edge, p);
                    sink.offer(SnapMode::Angle, p, [Some(hit), None], deg, guide);
                }
            }
        }
    }

    // Faces: near face and perpendicular foot (one per face).
    let mut i = 0;
    while i < g.triangles.len() {
        let first = g.triangles[i];
        let mut j = i;
        let mut near: Option<(f64, DVec3, u32, DVec3)> = None;
        let mut perp: Option<(f64, DVec3, u32, DVec3)> = None;
        while j < g.triangles.len()
            && g.triangles[j].obj == first.obj
            && g.triangles[j].face == first.face
        {
            let t = g.triangles[j];
            let n = (t.b - t.a).cross(t.c - t.a).normalize_or_zero();
            let q = t.q;
            let d = q.length();
            if near.is_none_or(|x| d < x.0) {
                near = Some((d, q, t.triangle, n));
            }
            if let Some(r) = setup.reference {
                let foot = r - n * (r - t.a).dot(n);
                let df = foot.length();
                // A foot out of range is never offered, and skipping it cannot make another
                // triangle's foot the nearest: only feet in range need the on-triangle test.
                if n != DVec3::ZERO && sink.in_range(SnapMode::Perpendicular, foot) {
                    let (on, _) = geom::closest_point_on_triangle(foot, t.a, t.b, t.c);
                    let size = (t.b - t.a).length() + (t.c - t.a).length();
                    if on.distance(foot) <= 1e-9 * size
                        && foot.distance(r) > 1e-9 * setup.tolerance.max(f64::MIN_POSITIVE)
                        && perp.is_none_or(|x| df < x.0)
                    {
                        perp = Some((df, foot, t.triangle, n));
                    }
                }
            }
            j += 1;
        }
        let inst = instance_of(first.obj);
        if let Some((_, q, tri, n)) = near {
            if sink.in_range(SnapMode::NearFace, q) {
                let hit = face_hit(inst, position, first.face, tri, q, n);
                sink.offer(
                    SnapMode::NearFace,
                    q,
                    [Some(hit), None],
                    NO_INDEX,
                    SnapGuide::None,
                );
            }
        }
        if let (Some((_, f, tri, n)), Some(r)) = (perp, setup.reference) {
            if sink.in_range(SnapMode::Perpendicular, f) {
                let hit = face_hit(inst, position, first.face, tri, f, n);
                let guide = SnapGuide::Line {
                    from: position + r,
                    to: position + f,
                };
                sink.offer(
                    SnapMode::Perpendicular,
                    f,
                    [Some(hit), None],
                    NO_INDEX,
                    guide,
                );
            }
        }
        i = j;
    }

    // Special points.
    for s in &g.special {
        let Some(inst) = snapshot.object(s.object) else {
            continue;
        };
        let hit = Hit {
            point: position + s.q,
            distance: s.q.length(),
            ..base_hit(inst, EntityKind::Vertex, NO_INDEX, position)
        };
        sink.offer(
            SnapMode::Special,
            s.q,
            [Some(hit), None],
            s.index,
            SnapGuide::None,
        );
    }

    // Grid.
    if let Some(p) = setup.plane {
        if modes.contains(SnapMode::Grid) && p.grid.x > 0.0 && p.grid.y > 0.0 {
            let rel = -p.origin;
            let (x, y) = (rel.dot(p.u) / p.grid.x, rel.dot(p.v) / p.grid.y);
            if x.abs() < 1e15 && y.abs() < 1e15 {
                let node = p.origin + p.u * (x.round() * p.grid.x) + p.v * (y.round() * p.grid.y);
                sink.offer(
                    SnapMode::Grid,
                    node,
                    [None, None],
                    NO_INDEX,
                    SnapGuide::None,
                );
            }
        }
    }

    // Ortho and polar constraint lines through the reference point.
    if let Some(r) = setup.reference {
        let (u, v, n) = match setup.plane {
            Some(p) => (p.u, p.v, p.n),
            None => (DVec3::X, DVec3::Y, DVec3::Z),
        };
        let line = |sink: &mut Sink<'_>, mode: SnapMode, d: DVec3, index: u32| {
            let p = r + d * (-r).dot(d);
            let guide = SnapGuide::Line {
                from: position + r,
                to: position + p,
            };
            sink.offer(mode, p, [None, None], index, guide);
        };
        if modes.contains(SnapMode::Ortho) {
            for (k, d) in [u, v, n].into_iter().enumerate() {
                line(&mut sink, SnapMode::Ortho, d, k as u32);
            }
        }
        if modes.contains(SnapMode::Polar) {
            let rel = -r;
            let (x, y) = (rel.dot(u), rel.dot(v));
            if x != 0.0 || y != 0.0 {
                let step = setup.desc.polar_step_degrees;
                let mut phi = y.atan2(x).to_degrees();
                if phi < 0.0 {
                    phi += 360.0;
                }
                let count = (360.0 / step).ceil() as u32;
                let k0 = (phi / step).floor() as u32;
                let mut best = (f64::INFINITY, 0u32);
                for k in [k0, k0 + 1, 0] {
                    let k = if k >= count { 0 } else { k };
                    let ang = k as f64 * step;
                    let mut diff = (phi - ang).abs();
                    diff = diff.min(360.0 - diff);
                    if diff < best.0 || (diff == best.0 && k < best.1) {
                        best = (diff, k);
                    }
                }
                let a = (best.1 as f64 * step).to_radians();
                line(
                    &mut sink,
                    SnapMode::Polar,
                    u * a.cos() + v * a.sin(),
                    best.1,
                );
            }
        }
    }
    ctx.scratch = scratch;
}

/// The polar line indices worth testing for an in-plane direction at `phi` degrees in
/// `[0, 360)`: the steps on either side of it and 0 (the wrap-around).
fn polar_neighbours(phi: f64, step: f64) -> [u32; 3] {
    let count = (360.0 / step).ceil() as u32;
    let k0 = (phi / step).floor() as u32;
    [k0, k0 + 1, 0].map(|k| if k >= count { 0 } else { k })
}

/// [`SnapDesc::constrain`]: the enabled ortho or polar line through the reference point
/// nearest to the winner's point, as `(mode, line index, projected point)`. Ties go to ortho,
/// then to the lower index.
pub(crate) fn constrain(desc: &SnapDesc, winner: &SnapCandidate) -> Option<(SnapMode, u32, DVec3)> {
    let r = desc.reference.filter(|_| desc.constrain)?;
    let (ortho, polar) = (
        desc.modes.contains(SnapMode::Ortho),
        desc.modes.contains(SnapMode::Polar),
    );
    if !(ortho || polar) || matches!(winner.mode, SnapMode::Ortho | SnapMode::Polar) {
        return None;
    }
    let rel = winner.point - r;
    if rel == DVec3::ZERO {
        return None;
    }
    let (u, v, n) = match desc.working_plane {
        Some(wp) => wp.axes(),
        None => (DVec3::X, DVec3::Y, DVec3::Z),
    };
    let mut best: Option<(f64, SnapMode, u32, DVec3)> = None;
    let mut consider = |mode: SnapMode, index: u32, d: DVec3| {
        let along = rel.dot(d);
        let off = (rel - d * along).length();
        if best.is_none_or(|b| off < b.0) {
            best = Some((off, mode, index, r + d * along));
        }
    };
    if ortho {
        for (k, d) in [u, v, n].into_iter().enumerate() {
            consider(SnapMode::Ortho, k as u32, d);
        }
    }
    if polar {
        let (x, y) = (rel.dot(u), rel.dot(v));
        if x != 0.0 || y != 0.0 {
            let step = desc.polar_step_degrees;
            let mut phi = y.atan2(x).to_degrees();
            if phi < 0.0 {
                phi += 360.0;
            }
            let opposite = if phi >= 180.0 {
                phi - 180.0
            } else {
                phi + 180.0
            };
            // The polar lines nearest to either direction of the winner; a line reached from
            // both sides (two indices, directions 180° apart) counts once, as its lower index.
            let mut ks: Vec<u32> = polar_neighbours(phi, step)
                .into_iter()
                .chain(polar_neighbours(opposite, step))
                .collect();
            ks.sort_unstable();
            ks.dedup();
            let mut lines: Vec<(u32, f64)> = Vec::with_capacity(ks.len());
            for k in ks {
                let a = (k as f64 * step) % 180.0;
                let same = |b: f64| (a - b).abs() <= 1e-9 || (a - b).abs() >= 180.0 - 1e-9;
                if !lines.iter().any(|&(_, b)| same(b)) {
                    lines.push((k, a));
                }
            }
            for (k, _) in lines {
                let a = (k as f64 * step).to_radians();
                consider(SnapMode::Polar, k, u * a.cos() + v * a.sin());
            }
        }
    }
    best.map(|(_, mode, index, point)| (mode, index, point))
}
