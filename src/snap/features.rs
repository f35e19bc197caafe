//! Per-mesh snap features, built once per mesh and cached in the snap context: the shape of
//! every edge (straight, circular arc or general polyline), edge and segment midpoints, planar
//! face centroids, and a tree over the point and circle features for region queries.

use std::time::Duration;

use glam::{DMat3, DVec3};
use obvhs::{BvhBuildParams, aabb::Aabb, bvh2::builder::build_bvh2};

use super::context::EdgeCircle;
use crate::bvh::{Tree, outward_f32_box};
use crate::geom;
use crate::mesh::Mesh;
use crate::query::NO_INDEX;

/// Largest angle one segment of a recognised arc may subtend: 8 segments per full circle are
/// the coarsest tessellation recognised.
pub(crate) const MAX_ARC_SEGMENT_DEGREES: f64 = 50.0;
/// Smallest total sweep of a recognised open arc.
pub(crate) const MIN_ARC_SWEEP_DEGREES: f64 = 10.0;

/// A circle or arc in mesh storage coordinates. The arc runs from `e0` by `sweep` radians
/// (positive, right-handed about `normal`); a full circle has `sweep = 2π`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CircleFit {
    pub centre: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    pub radius: f64,
    /// Unit direction from the centre to the arc's start.
    pub e0: DVec3,
    pub sweep: f64,
    pub closed: bool,
}

impl CircleFit {
    pub(crate) fn e1(&self) -> DVec3 {
        self.normal.cross(self.e0)
    }

    pub(crate) fn point_at(&self, angle: f64) -> DVec3 {
        self.centre + (self.e0 * angle.cos() + self.e1() * angle.sin()) * self.radius
    }

    /// Whether a storage-coordinate point's angle lies on the arc (with a small slack).
    pub(crate) fn covers(&self, p: DVec3) -> bool {
        if self.closed {
            return true;
        }
        let d = p - self.centre;
        let mut a = d.dot(self.e1()).atan2(d.dot(self.e0));
        if a < 0.0 {
            a += std::f64::consts::TAU;
        }
        let slack = 1e-9;
        a <= self.sweep + slack || a >= std::f64::consts::TAU - slack
    }
}

/// The shape of an edge polyline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum EdgeShape {
    /// All points on the segment from the first to the last point (storage coordinates).
    Straight { a: DVec3, b: DVec3 },
    /// A recognised (or given) circle or arc.
    Circle(CircleFit),
    /// Anything else.
    Other,
}

/// What a feature point or circle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FeatureKind {
    /// Midpoint of an open edge (arc midpoint for arcs, arc-length midpoint otherwise).
    EdgeMidpoint { edge: u32 },
    /// Midpoint of one segment of a general polyline with at least two segments.
    SegmentMidpoint { edge: u32, segment: u32 },
    /// Centroid of a planar face (`face_info` indexes [`MeshFeatures::faces`]).
    FaceCentroid { face_info: u32 },
    /// A circular edge: centre and angle points.
    Circle { edge: u32 },
}

/// One feature in leaf order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Feature {
    pub kind: FeatureKind,
    /// Storage coordinates: the point, or the circle's centre.
    pub point: DVec3,
    /// Edge features: polyline parameter of the point (`k + t`); otherwise -1.
    pub edge_parameter: f64,
}

/// A planar face's centroid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FaceInfo {
    pub face: u32,
    pub centroid: DVec3,
    /// Area-weighted normal (storage coordinates, by winding), unit length.
    pub normal: DVec3,
    /// Input triangle of the face nearest to the centroid, and that nearest point.
    pub triangle: u32,
    pub nearest: DVec3,
}

/// Snap features of one mesh.
#[derive(Debug, Default)]
pub(crate) struct MeshFeatures {
    pub edges: Vec<EdgeShape>,
    pub faces: Vec<FaceInfo>,
    /// Features in leaf order of `tree`.
    pub features: Vec<Feature>,
    pub tree: Tree,
    /// Every node's box contains its children's: a walk with a bound that grows with the box
    /// then reaches exactly the leaves whose own bound passes.
    pub nested: bool,
}

fn storage(mesh: &Mesh, i: u32) -> DVec3 {
    mesh.positions[i as usize].as_dvec3()
}

/// Closest point of a polyline (given by a point map) to `target`: `(parameter, point)`; the
/// lowest segment wins exact ties.
pub(crate) fn closest_on_polyline(
    points: &[u32],
    map: impl Fn(u32) -> DVec3,
    target: DVec3,
) -> (f64, DVec3) {
    let mut best = (f64::INFINITY, 0.0, map(points[0]));
    for (k, w) in points.windows(2).enumerate() {
        let (q, t) = geom::closest_point_on_segment(target, map(w[0]), map(w[1]));
        let d = q.distance_squared(target);
        if d < best.0 {
            best = (d, k as f64 + t, q);
        }
    }
    (best.1, best.2)
}

impl MeshFeatures {
    pub(crate) fn build(mesh: &Mesh, exact: &[EdgeCircle], fit_tolerance: f64) -> Self {
        let topology = &mesh.topology;
        let mut edges = Vec::with_capacity(topology.edge_count());
        let mut features: Vec<Feature> = Vec::new();
        for e in 0..topology.edge_count() {
            let pts = topology.edge(e);
            let given = exact.iter().find(|c| c.edge as usize == e);
            let shape = edge_shape(mesh, pts, given, fit_tolerance);
            let closed = pts.len() > 2
                && (pts[0] == pts[pts.len() - 1]
                    || storage(mesh, pts[0]) == storage(mesh, pts[pts.len() - 1]));
            let edge = e as u32;
            match shape {
                EdgeShape::Circle(c) => {
                    features.push(Feature {
                        kind: FeatureKind::Circle { edge },
                        point: c.centre,
                        edge_parameter: -1.0,
                    });
                    if !c.closed {
                        let m = c.point_at(c.sweep * 0.5);
                        let (param, _) = closest_on_polyline(pts, |i| storage(mesh, i), m);
                        features.push(Feature {
                            kind: FeatureKind::EdgeMidpoint { edge },
                            point: m,
                            edge_parameter: param,
                        });
                    }
                }
                _ => {
                    if !closed {
                        let (point, param) = arc_length_midpoint(mesh, pts);
                        features.push(Feature {
                            kind: FeatureKind::EdgeMidpoint { edge },
                            point,
                            edge_parameter: param,
                        });
                    }
                    if shape == EdgeShape::Other && pts.len() > 2 {
                        for (k, w) in pts.windows(2).enumerate() {
                            let (a, b) = (storage(mesh, w[0]), storage(mesh, w[1]));
                            if a == b {
                                continue;
                            }
                            features.push(Feature {
                                kind: FeatureKind::SegmentMidpoint {
                                    edge,
                                    segment: k as u32,
                                },
                                point: (a + b) * 0.5,
                                edge_parameter: k as f64 + 0.5,
                            });
                        }
                    }
                }
            }
            edges.push(shape);
        }
        let faces = face_centroids(mesh);
        for (i, f) in faces.iter().enumerate() {
            features.push(Feature {
                kind: FeatureKind::FaceCentroid {
                    face_info: i as u32,
                },
                point: f.centroid,
                edge_parameter: -1.0,
            });
        }
        let boxes: Vec<Aabb> = features
            .iter()
            .map(|f| {
                let (lo, hi) = match f.kind {
                    FeatureKind::Circle { edge } => match edges[edge as usize] {
                        EdgeShape::Circle(c) => circle_box(&c),
                        _ => (f.point, f.point),
                    },
                    _ => (f.point, f.point),
                };
                outward_f32_box(lo, hi)
            })
            .collect();
        let (tree, features) = if boxes.is_empty() {
            (Tree::default(), features)
        } else {
            let bvh = build_bvh2(
                &boxes,
                BvhBuildParams::fast_build(),
                &mut Duration::default(),
            );
            let ordered = bvh
                .primitive_indices
                .iter()
                .map(|&k| features[k as usize])
                .collect();
            (Tree { nodes: bvh.nodes }, ordered)
        };
        let nested = nested(&tree);
        MeshFeatures {
            edges,
            faces,
            features,
            tree,
            nested,
        }
    }
}

/// A box (storage coordinates) around a whole circle: the extent of a circle feature, which
/// holds its centre, its arc midpoint and its angle points.
fn circle_box(c: &CircleFit) -> (DVec3, DVec3) {
    let n = c.normal;
    let ext = DVec3::new(
        (1.0 - n.x * n.x).max(0.0).sqrt(),
        (1.0 - n.y * n.y).max(0.0).sqrt(),
        (1.0 - n.z * n.z).max(0.0).sqrt(),
    ) * c.radius
        * (1.0 + 1e-9);
    (c.centre - ext, c.centre + ext)
}

/// The box (storage coordinates) of the mesh's snap features when some reach outside the
/// mesh's own box, else `None`. Only circles can: the centre of an arc, the far side of a
/// circle given for an edge. Every other feature (midpoints of edges and segments, face
/// centroids) lies on or between the mesh's points. The edges' shapes are found as
/// [`MeshFeatures::build`] finds them, without building the rest.
pub(crate) fn circle_overhang(
    mesh: &Mesh,
    exact: &[EdgeCircle],
    fit_tolerance: f64,
) -> Option<(DVec3, DVec3)> {
    let topology = &mesh.topology;
    let mut union = Aabb::empty();
    for e in 0..topology.edge_count() {
        let given = exact.iter().find(|c| c.edge as usize == e);
        if let EdgeShape::Circle(c) = edge_shape(mesh, topology.edge(e), given, fit_tolerance) {
            let (lo, hi) = circle_box(&c);
            union = union.union(&outward_f32_box(lo, hi));
        }
    }
    if union.min.cmpgt(union.max).any() {
        return None;
    }
    let (lo, hi) = (union.min.as_dvec3(), union.max.as_dvec3());
    let (mesh_lo, mesh_hi) = (mesh.bounds.min.as_dvec3(), mesh.bounds.max.as_dvec3());
    let inside = !mesh.bounds.is_empty() && mesh_lo.cmple(lo).all() && hi.cmple(mesh_hi).all();
    (!inside).then_some((lo, hi))
}

/// Whether every inner node's box contains both children's boxes.
fn nested(tree: &Tree) -> bool {
    let nodes = &tree.nodes;
    nodes.iter().all(|n| {
        n.is_leaf()
            || [n.first_index, n.first_index + 1].into_iter().all(|c| {
                let child = &nodes[c as usize];
                n.aabb().min.cmple(child.aabb().min).all()
                    && child.aabb().max.cmple(n.aabb().max).all()
            })
    })
}

fn arc_length_midpoint(mesh: &Mesh, pts: &[u32]) -> (DVec3, f64) {
    let lengths: Vec<f64> = pts
        .windows(2)
        .map(|w| storage(mesh, w[0]).distance(storage(mesh, w[1])))
        .collect();
    let total: f64 = lengths.iter().sum();
    let half = total * 0.5;
    let mut acc = 0.0;
    for (k, &len) in lengths.iter().enumerate() {
        if acc + len >= half && len > 0.0 {
            let t = ((half - acc) / len).clamp(0.0, 1.0);
            let (a, b) = (storage(mesh, pts[k]), storage(mesh, pts[k + 1]));
            return (a + (b - a) * t, k as f64 + t);
        }
        acc += len;
    }
    (storage(mesh, pts[0]), 0.0)
}

/// Distinct consecutive points of a polyline, without the repeated closing point.
fn distinct_points(mesh: &Mesh, pts: &[u32]) -> (Vec<DVec3>, bool) {
    let mut v: Vec<DVec3> = Vec::with_capacity(pts.len());
    for &i in pts {
        let p = storage(mesh, i);
        if v.last() != Some(&p) {
            v.push(p);
        }
    }
    let closed = v.len() > 2 && v.first() == v.last();
    if closed {
        v.pop();
    }
    (v, closed)
}

fn edge_shape(
    mesh: &Mesh,
    pts: &[u32],
    given: Option<&EdgeCircle>,
    fit_tolerance: f64,
) -> EdgeShape {
    let (points, closed) = distinct_points(mesh, pts);
    if let Some(c) = given {
        let centre = c.centre - mesh.centre;
        let any_step = std::f64::consts::PI;
        if let Some(fit) = arc_span(
            &points,
            closed,
            centre,
            c.normal.normalize(),
            c.radius,
            any_step,
        ) {
            return EdgeShape::Circle(fit);
        }
    }
    if points.len() < 2 {
        return EdgeShape::Other;
    }
    let scale = points
        .iter()
        .fold(0.0f64, |m, p| m.max(p.abs().max_element()));
    let eps = 8.0 * f32::EPSILON as f64 * scale;
    if !closed {
        let (a, b) = (points[0], points[points.len() - 1]);
        let len = a.distance(b);
        if len > 0.0 {
            let d = (b - a) / len;
            let tol = 1e-6 * len + eps;
            let mut last_t = -tol;
            let straight = points.iter().all(|&p| {
                let t = (p - a).dot(d);
                let off = ((p - a) - d * t).length();
                let ok = off <= tol && t >= last_t - tol;
                last_t = t;
                ok
            });
            if straight {
                return EdgeShape::Straight { a, b };
            }
        }
    }
    match fit_circle(&points, closed, fit_tolerance, eps) {
        Some(fit) => EdgeShape::Circle(fit),
        None => EdgeShape::Other,
    }
}

/// Fits a circle to the points of a polyline: Newell plane, algebraic (Kåsa) fit in the
/// plane, then checks of the residuals, the turning direction and the segment angles.
fn fit_circle(points: &[DVec3], closed: bool, rel_tol: f64, eps: f64) -> Option<CircleFit> {
    let n = points.len();
    if n < 4 {
        return None;
    }
    let c0 = points.iter().copied().sum::<DVec3>() / n as f64;
    let mut normal = DVec3::ZERO;
    for i in 0..n {
        let (p, q) = (points[i] - c0, points[(i + 1) % n] - c0);
        normal += p.cross(q);
    }
    let normal = normal.try_normalize()?;
    let extent = points.iter().fold(0.0f64, |m, p| m.max((*p - c0).length()));
    if !(extent > 0.0) {
        return None;
    }
    let tangent = (points[0] - c0) - normal * (points[0] - c0).dot(normal);
    let e0 = tangent.try_normalize()?;
    let e1 = normal.cross(e0);
    // Planarity.
    let plane_tol = rel_tol * extent + eps;
    if points
        .iter()
        .any(|p| (*p - c0).dot(normal).abs() > plane_tol)
    {
        return None;
    }
    // Kåsa fit on coordinates scaled to about unit size.
    let (mut sxx, mut sxy, mut syy, mut sx, mut sy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut sxz, mut syz, mut sz) = (0.0, 0.0, 0.0);
    for p in points {
        let d = (*p - c0) / extent;
        let (x, y) = (d.dot(e0), d.dot(e1));
        let z = x * x + y * y;
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
        sx += x;
        sy += y;
        sxz += x * z;
        syz += y * z;
        sz += z;
    }
    let m = DMat3::from_cols(
        DVec3::new(sxx, sxy, sx),
        DVec3::new(sxy, syy, sy),
        DVec3::new(sx, sy, n as f64),
    );
    if !(m.determinant().abs() > 1e-12) {
        return None;
    }
    let sol = m.inverse() * -DVec3::new(sxz, syz, sz);
    let (cx, cy) = (-sol.x * 0.5, -sol.y * 0.5);
    let r2 = cx * cx + cy * cy - sol.z;
    if !(r2 > 0.0) {
        return None;
    }
    let radius = r2.sqrt() * extent;
    let centre = c0 + (e0 * cx + e1 * cy) * extent;
    if !(radius.is_finite() && radius < 1e3 * extent) {
        return None;
    }
    let tol = rel_tol * radius + eps;
    if points
        .iter()
        .any(|p| (p.distance(centre) - radius).abs() > tol)
    {
        return None;
    }
    arc_span(
        points,
        closed,
        centre,
        normal,
        radius,
        MAX_ARC_SEGMENT_DEGREES.to_radians(),
    )
}

/// The arc a polyline covers on a circle: consistent turning, small segment angles, and for
/// a closed polyline a full turn.
fn arc_span(
    points: &[DVec3],
    closed: bool,
    centre: DVec3,
    normal: DVec3,
    radius: f64,
    max_step: f64,
) -> Option<CircleFit> {
    let n = points.len();
    if n < 2 {
        return None;
    }
    let start = points[0] - centre;
    let e0 = (start - normal * start.dot(normal)).try_normalize()?;
    let e1 = normal.cross(e0);
    let angle = |p: DVec3| {
        let d = p - centre;
        d.dot(e1).atan2(d.dot(e0))
    };
    let steps = if closed { n } else { n - 1 };
    let mut sweep = 0.0;
    let mut sign = 0.0f64;
    for i in 0..steps {
        let (a, b) = (angle(points[i]), angle(points[(i + 1) % n]));
        let mut d = b - a;
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        } else if d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        if d.abs() < 1e-9 || d.abs() > max_step {
            return None;
        }
        if sign == 0.0 {
            sign = d.signum();
        } else if d.signum() != sign {
            return None;
        }
        sweep += d;
    }
    let total = sweep.abs();
    let tau = std::f64::consts::TAU;
    if closed {
        if (total - tau).abs() > 1e-6 {
            return None;
        }
    } else if total < MIN_ARC_SWEEP_DEGREES.to_radians() || total > tau - 1e-9 {
        return None;
    }
    let normal = normal * sign;
    Some(CircleFit {
        centre,
        normal,
        radius,
        e0,
        sweep: if closed { tau } else { total },
        closed,
    })
}

/// Centroids of planar faces: area-weighted, with the nearest triangle of the face.
fn face_centroids(mesh: &Mesh) -> Vec<FaceInfo> {
    let trees = &mesh.trees;
    let face_of = |s: u32| trees.face_elements[s as usize];
    let mut order: Vec<u32> = (0..trees.face_corners.len() as u32).collect();
    order.sort_unstable_by_key(|&s| (face_of(s), s));
    let mut out = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let face = face_of(order[i]);
        let mut j = i;
        while j < order.len() && face_of(order[j]) == face {
            j += 1;
        }
        let group = &order[i..j];
        i = j;
        let corners = |s: u32| {
            let c = trees.face_corners.get(s as usize);
            (
                storage(mesh, c[0]),
                storage(mesh, c[1]),
                storage(mesh, c[2]),
            )
        };
        let (mut area2, mut normal_sum, mut weighted) = (0.0, DVec3::ZERO, DVec3::ZERO);
        for &s in group {
            let (a, b, c) = corners(s);
            let cross = (b - a).cross(c - a);
            let w = cross.length();
            area2 += w;
            normal_sum += cross;
            weighted += (a + b + c) / 3.0 * w;
        }
        if !(area2 > 0.0) || normal_sum.length() < area2 * (1.0 - 1e-4) {
            continue; // empty or not planar
        }
        let centroid = weighted / area2;
        let normal = normal_sum.normalize();
        let mut diameter = 0.0f64;
        let mut scale = 0.0f64;
        for &s in group {
            let (a, b, c) = corners(s);
            for p in [a, b, c] {
                diameter = diameter.max(p.distance(centroid));
                scale = scale.max(p.abs().max_element());
            }
        }
        let plane_tol = 1e-5 * diameter + 8.0 * f32::EPSILON as f64 * scale;
        let planar = group.iter().all(|&s| {
            let (a, b, c) = corners(s);
            [a, b, c]
                .iter()
                .all(|p| (*p - centroid).dot(normal).abs() <= plane_tol)
        });
        if !planar {
            continue;
        }
        let mut best = (f64::INFINITY, NO_INDEX, centroid);
        for &s in group {
            let (a, b, c) = corners(s);
            let (q, _) = geom::closest_point_on_triangle(centroid, a, b, c);
            let d = q.distance_squared(centroid);
            let t = trees.face_triangles[s as usize];
            if d < best.0 || (d == best.0 && t < best.1) {
                best = (d, t, q);
            }
        }
        out.push(FaceInfo {
            face,
            centroid,
            normal,
            triangle: best.1,
            nearest: best.2,
        });
    }
    out
}
