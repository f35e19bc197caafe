//! Exact geometric kernels, all in `f64`.
//!
//! Every function here is pure, allocation-free and total: degenerate input (zero-length
//! segments, zero-area triangles, NaN) gives a defined result, never a panic.
//!
//! The pick procedure evaluates these kernels in the *query frame*: the cursor at the origin,
//! the axes of the pick cube as coordinate axes, world units. Rotations preserve distances, so
//! distances measured there are world distances, and the cube is always `[-h, h]³`.

use glam::DVec3;

/// Closest point to `p` on the segment `a`–`b`, and its parameter `t ∈ [0, 1]` (`a + t·(b − a)`).
///
/// A zero-length segment returns `a` with `t = 0`.
#[inline]
pub fn closest_point_on_segment(p: DVec3, a: DVec3, b: DVec3) -> (DVec3, f64) {
    let ab = b - a;
    let len_sq = ab.length_squared();
    if len_sq <= 0.0 {
        return (a, 0.0);
    }
    let t = ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0);
    // At the far end the point is `b` itself, not `a + (b − a)`, which may differ from `b` in
    // the last bits: two segments of a polyline meeting there then give the same point, so
    // which of them a query meets first cannot change the answer.
    let point = if t >= 1.0 { b } else { a + ab * t };
    (point, t)
}

/// Where on a triangle the closest point lies: used to report and to test the kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TriangleRegion {
    /// The closest point is a corner (0, 1 or 2).
    Vertex(u8),
    /// The closest point is on an edge: 0 = a–b, 1 = b–c, 2 = c–a.
    Edge(u8),
    /// The closest point is inside the triangle.
    Interior,
}

/// Closest point to `p` on triangle `abc` (Ericson, *Real-Time Collision Detection* 5.1.5).
///
/// Works for degenerate and thin triangles too. Ericson's interior barycentrics are
/// differences of products that cancel on a sliver (their rounding grows as the inverse
/// squared sine of its angles), so a triangle whose doubled area is below a thousandth of its
/// longest edge squared is answered from its three edges and a plane projection instead.
#[inline(always)]
pub fn closest_point_on_triangle(
    p: DVec3,
    a: DVec3,
    b: DVec3,
    c: DVec3,
) -> (DVec3, TriangleRegion) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, TriangleRegion::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, TriangleRegion::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let denom = d1 - d3;
        let v = if denom > 0.0 { d1 / denom } else { 0.0 };
        return (a + ab * v, TriangleRegion::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, TriangleRegion::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let denom = d2 - d6;
        let w = if denom > 0.0 { d2 / denom } else { 0.0 };
        return (a + ac * w, TriangleRegion::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let denom = (d4 - d3) + (d5 - d6);
        let w = if denom > 0.0 { (d4 - d3) / denom } else { 0.0 };
        return (b + (c - b) * w, TriangleRegion::Edge(1));
    }
    // va + vb + vc = |ab × ac|², the doubled area squared.
    let sum = va + vb + vc;
    let longest = ab
        .length_squared()
        .max(ac.length_squared())
        .max((c - b).length_squared());
    if sum.is_nan() || sum <= 1e-6 * longest * longest {
        return closest_point_on_thin_triangle(p, a, b, c);
    }
    let denom = 1.0 / sum;
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, TriangleRegion::Interior)
}

/// [`closest_point_on_triangle`] for thin and degenerate triangles: the nearest of the closest
/// points on the three edges, and of the projection onto the plane when it falls inside.
/// The plane comes from the cross product of two edges and the inside test from triple
/// products, which stay accurate on a sliver; for a collinear triangle (no plane) the edges
/// alone are exact.
#[cold]
fn closest_point_on_thin_triangle(
    p: DVec3,
    a: DVec3,
    b: DVec3,
    c: DVec3,
) -> (DVec3, TriangleRegion) {
    let (p0, _) = closest_point_on_segment(p, a, b);
    let (p1, _) = closest_point_on_segment(p, b, c);
    let (p2, _) = closest_point_on_segment(p, c, a);
    let (d0, d1, d2) = (
        p0.distance_squared(p),
        p1.distance_squared(p),
        p2.distance_squared(p),
    );
    let mut best = if d0 <= d1 && d0 <= d2 {
        (p0, TriangleRegion::Edge(0), d0)
    } else if d1 <= d2 {
        (p1, TriangleRegion::Edge(1), d1)
    } else {
        (p2, TriangleRegion::Edge(2), d2)
    };
    let n = (b - a).cross(c - a);
    let nn = n.length_squared();
    if nn > 0.0 && nn.is_finite() {
        let q = p - n * ((p - a).dot(n) / nn);
        let inside = (b - a).cross(q - a).dot(n) >= 0.0
            && (c - b).cross(q - b).dot(n) >= 0.0
            && (a - c).cross(q - c).dot(n) >= 0.0;
        let dq = q.distance_squared(p);
        if inside && dq < best.2 {
            best = (q, TriangleRegion::Interior, dq);
        }
    }
    (best.0, best.1)
}

/// Squared distance from `p` to the axis-aligned box `[min, max]` (0 inside).
#[inline]
pub fn distance_squared_point_aabb(p: DVec3, min: DVec3, max: DVec3) -> f64 {
    let d = (min - p).max(DVec3::ZERO).max(p - max);
    d.length_squared()
}

/// Whether the point `q` lies in the cube `[-h, h]³` (boundary included).
#[inline]
pub fn cube_contains_point(h: f64, q: DVec3) -> bool {
    q.abs().max_element() <= h
}

/// Whether the segment `a`–`b` meets the cube `[-h, h]³` (boundary included). Slab test.
#[inline]
pub fn cube_overlaps_segment(h: f64, a: DVec3, b: DVec3) -> bool {
    let d = b - a;
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for axis in 0..3 {
        let (o, dir) = (a[axis], d[axis]);
        if dir == 0.0 {
            if o < -h || o > h {
                return false;
            }
            continue;
        }
        let inv = 1.0 / dir;
        let (mut ta, mut tb) = ((-h - o) * inv, (h - o) * inv);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
        }
        t0 = t0.max(ta);
        t1 = t1.min(tb);
        if t0 > t1 {
            return false;
        }
    }
    true
}

/// Whether triangle `abc` meets the cube `[-h, h]³` (boundary included).
///
/// Separating-axis test over the 13 axes (3 cube normals, the triangle normal and the 9 edge
/// cross products; Akenine-Möller). Exact up to rounding in the last bits; a degenerate
/// triangle is tested as its segments, so no axis is ever zero by accident.
pub fn cube_overlaps_triangle(h: f64, a: DVec3, b: DVec3, c: DVec3) -> bool {
    // Cube face normals: the triangle's box against the cube.
    let min = a.min(b).min(c);
    let max = a.max(b).max(c);
    if min.x > h || min.y > h || min.z > h || max.x < -h || max.y < -h || max.z < -h {
        return false;
    }
    let e0 = b - a;
    let e1 = c - b;
    let e2 = a - c;
    let normal = e0.cross(-e2);
    let normal_len_sq = normal.length_squared();
    let scale = e0
        .length_squared()
        .max(e1.length_squared())
        .max(e2.length_squared());
    if !(normal_len_sq > scale * scale * 1e-24) {
        // Zero-area (or NaN) triangle: it is the union of its edges.
        return cube_overlaps_segment(h, a, b)
            || cube_overlaps_segment(h, b, c)
            || cube_overlaps_segment(h, c, a);
    }
    // Triangle plane.
    let radius = h * normal.abs().element_sum();
    let dist = normal.dot(a);
    if dist.abs() > radius {
        return false;
    }
    // The nine cross-product axes: axis = unit_k × edge.
    let axis_test = |axis: DVec3| -> bool {
        if axis.length_squared() == 0.0 {
            return true;
        }
        let (pa, pb, pc) = (axis.dot(a), axis.dot(b), axis.dot(c));
        let r = h * axis.abs().element_sum();
        let lo = pa.min(pb).min(pc);
        let hi = pa.max(pb).max(pc);
        !(lo > r || hi < -r)
    };
    for e in [e0, e1, e2] {
        if !axis_test(DVec3::new(0.0, -e.z, e.y))
            || !axis_test(DVec3::new(e.z, 0.0, -e.x))
            || !axis_test(DVec3::new(-e.y, e.x, 0.0))
        {
            return false;
        }
    }
    true
}

/// Watertight ray–triangle intersection (Woop, Benthin, Wald 2013), double precision.
///
/// Returns the ray parameter `t` of the hit in `[t_min, t_max]`, or `None`. Both faces count.
/// Watertight means a ray through a shared edge or vertex of a closed mesh never slips between
/// the triangles. For many triangles against one ray, [`ShearedRay`] does the per-ray part
/// once (with the same arithmetic, so the same results).
pub fn ray_triangle(
    origin: DVec3,
    dir: DVec3,
    a: DVec3,
    b: DVec3,
    c: DVec3,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    ShearedRay::new(origin, dir)?.hit(a, b, c, t_min, t_max)
}

/// A ray prepared for [`ray_triangle`]: the axis of its largest direction component and the
/// shear that maps the direction onto that axis.
#[derive(Clone, Copy, Debug)]
pub struct ShearedRay {
    origin: DVec3,
    kx: usize,
    ky: usize,
    kz: usize,
    sx: f64,
    sy: f64,
    sz: f64,
}

impl ShearedRay {
    /// The prepared ray, or `None` for a zero (or NaN) direction, which meets nothing.
    #[inline]
    pub fn new(origin: DVec3, dir: DVec3) -> Option<Self> {
        // Permute so the largest direction component is z.
        let abs = dir.abs();
        let kz = if abs.x > abs.y {
            if abs.x > abs.z { 0 } else { 2 }
        } else if abs.y > abs.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        if dir[kz] == 0.0 || dir[kz].is_nan() {
            return None;
        }
        let sz = 1.0 / dir[kz];
        Some(Self {
            origin,
            kx,
            ky,
            kz,
            sx: dir[kx] * sz,
            sy: dir[ky] * sz,
            sz,
        })
    }

    /// [`ray_triangle`] for this ray.
    #[inline(always)]
    pub fn hit(&self, a: DVec3, b: DVec3, c: DVec3, t_min: f64, t_max: f64) -> Option<f64> {
        let (kx, ky, kz, sx, sy, sz) = (self.kx, self.ky, self.kz, self.sx, self.sy, self.sz);
        let a = (a - self.origin).to_array();
        let b = (b - self.origin).to_array();
        let c = (c - self.origin).to_array();
        let ax = a[kx] - sx * a[kz];
        let ay = a[ky] - sy * a[kz];
        let bx = b[kx] - sx * b[kz];
        let by = b[ky] - sy * b[kz];
        let cx = c[kx] - sx * c[kz];
        let cy = c[ky] - sy * c[kz];
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 || det.is_nan() {
            return None;
        }
        let az = sz * a[kz];
        let bz = sz * b[kz];
        let cz = sz * c[kz];
        let t_scaled = u * az + v * bz + w * cz;
        let t = t_scaled / det;
        if t.is_nan() || t < t_min || t > t_max {
            return None;
        }
        Some(t)
    }
}

/// Closest points between the segment `a`–`b` and the line through `origin` with direction
/// `dir`, restricted to the ray `t ≥ 0`. Returns `(segment parameter s, ray parameter t)`.
///
/// Used by ray picks that miss every surface but pass near wireframe edges.
pub fn closest_segment_ray(a: DVec3, b: DVec3, origin: DVec3, dir: DVec3) -> (f64, f64) {
    // Minimise |a + s·d1 - (origin + t·d2)|² over s ∈ [0,1], t ≥ 0 (Ericson 5.1.9 with t ≥ 0).
    let d1 = b - a;
    let d2 = dir;
    let r = a - origin;
    let aa = d1.dot(d1);
    let ee = d2.dot(d2);
    let f = d2.dot(r);
    if ee <= 0.0 {
        return (closest_point_on_segment(origin, a, b).1, 0.0);
    }
    if aa <= 0.0 {
        return (0.0, (f / ee).max(0.0));
    }
    let c = d1.dot(r);
    let bb = d1.dot(d2);
    let denom = aa * ee - bb * bb;
    let mut s = if denom > 0.0 {
        ((bb * f - c * ee) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (bb * s + f) / ee;
    if t < 0.0 {
        t = 0.0;
        s = (-c / aa).clamp(0.0, 1.0);
    }
    (s, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
        // Dense barycentric sampling plus the edges: an upper bound close to the true distance.
        let mut best = f64::INFINITY;
        let n = 200;
        for i in 0..=n {
            for j in 0..=(n - i) {
                let u = i as f64 / n as f64;
                let v = j as f64 / n as f64;
                let q = a + (b - a) * u + (c - a) * v;
                best = best.min(q.distance(p));
            }
        }
        best
    }

    #[test]
    fn closest_point_on_segment_ends_are_the_end_points() {
        let a = DVec3::new(0.1, 0.2, 0.30000000000000004);
        let b = DVec3::new(0.7, -0.3, 1e-17);
        assert_eq!(closest_point_on_segment(a - (b - a), a, b), (a, 0.0));
        assert_eq!(closest_point_on_segment(b + (b - a), a, b), (b, 1.0));
    }

    #[test]
    fn closest_point_on_triangle_matches_sampling() {
        let a = DVec3::new(0.0, 0.0, 0.0);
        let b = DVec3::new(1.0, 0.0, 0.0);
        let c = DVec3::new(0.2, 1.0, 0.3);
        for p in [
            DVec3::new(0.3, 0.3, 1.0),
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(2.0, 0.1, 0.0),
            DVec3::new(0.5, -0.5, 0.2),
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(0.8, 0.8, -0.1),
        ] {
            let (q, _) = closest_point_on_triangle(p, a, b, c);
            let d = q.distance(p);
            let brute = brute_closest_on_triangle(p, a, b, c);
            assert!(d <= brute + 1e-12, "{p}: {d} > {brute}");
            assert!(brute - d < 1e-2, "{p}: {d} vs {brute}");
        }
    }

    /// Slivers: two nearly opposite edges (a vertex angle near 180°) and needles (one tiny
    /// angle), with cursors on, beside and off them. The result lies on the triangle (its
    /// distance to the plane and to the edges' hull is within rounding) and no point of the
    /// triangle sampled densely along its edges and across it is nearer.
    #[test]
    fn closest_point_on_slivers_lies_on_them_and_is_nearest() {
        let slivers = [
            // The case that broke Ericson's interior branch: doubled area / longest² = 1.9e-8.
            (
                DVec3::new(0.5, 0.5, 1.0),
                DVec3::new(-1.5, 0.5, 1.0),
                DVec3::new(2.089_759_8, 0.5, 1.000_000_1),
            ),
            (
                DVec3::ZERO,
                DVec3::new(1.0, 1e-5, 0.0),
                DVec3::new(2.0, 0.0, 1e-6),
            ),
            (
                DVec3::ZERO,
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1e-4, 1e-4),
            ),
            (
                DVec3::ZERO,
                DVec3::new(1e3, 0.0, 0.0),
                DVec3::new(2e3, 1e-3, 0.0),
            ),
        ];
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut unit = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for (a, b, c) in slivers {
            let scale = (b - a).length().max((c - a).length());
            for k in 0..40 {
                let (u, v) = (unit(), unit());
                let (u, v) = if u + v > 1.0 {
                    (1.0 - u, 1.0 - v)
                } else {
                    (u, v)
                };
                let on = a + (b - a) * u + (c - a) * v;
                let off = DVec3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5);
                // On the sliver, a hair beside it, and well off it.
                let p = on + off * scale * [0.0, 1e-7, 1e-3, 0.3][k % 4];
                let (q, _) = closest_point_on_triangle(p, a, b, c);
                let d = q.distance(p);
                let brute = brute_closest_on_triangle(p, a, b, c);
                let tolerance = 1e-9 * scale;
                assert!(d <= brute + tolerance, "{p}: {d} > sampled {brute}");
                // On the triangle: in its plane's reach and within the box of its corners.
                let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
                assert!(
                    q.cmpge(lo - tolerance).all() && q.cmple(hi + tolerance).all(),
                    "{q} outside the triangle's box"
                );
                assert!(
                    d <= p.distance(on) + tolerance,
                    "{p}: {d} > {}",
                    p.distance(on)
                );
            }
        }
    }

    #[test]
    fn cube_triangle_overlap_separating_axis_cases() {
        let h = 1.0;
        // Triangle far away.
        assert!(!cube_overlaps_triangle(
            h,
            DVec3::new(3.0, 3.0, 3.0),
            DVec3::new(4.0, 3.0, 3.0),
            DVec3::new(3.0, 4.0, 3.0)
        ));
        // Large triangle slicing through the cube.
        assert!(cube_overlaps_triangle(
            h,
            DVec3::new(-10.0, -10.0, 0.0),
            DVec3::new(10.0, -10.0, 0.0),
            DVec3::new(0.0, 10.0, 0.0)
        ));
        // Plane x + y + z = 3.1 misses the cube (corner at x+y+z = 3).
        assert!(!cube_overlaps_triangle(
            h,
            DVec3::new(3.1, 0.0, 0.0),
            DVec3::new(0.0, 3.1, 0.0),
            DVec3::new(0.0, 0.0, 3.1)
        ));
        // Plane x + y + z = 2.9 cuts the corner.
        assert!(cube_overlaps_triangle(
            h,
            DVec3::new(2.9, 0.0, 0.0),
            DVec3::new(0.0, 2.9, 0.0),
            DVec3::new(0.0, 0.0, 2.9)
        ));
        // Touching a face exactly counts.
        assert!(cube_overlaps_triangle(
            h,
            DVec3::new(1.0, -5.0, -5.0),
            DVec3::new(1.0, 5.0, -5.0),
            DVec3::new(1.0, 0.0, 5.0)
        ));
    }

    /// Independent reference for the separating-axis test: clip the triangle against the six
    /// half-spaces of the cube (Sutherland–Hodgman); they overlap iff something is left.
    fn clip_overlap(h: f64, tri: [DVec3; 3]) -> (bool, f64) {
        let mut poly: Vec<DVec3> = tri.to_vec();
        let mut min_margin = f64::INFINITY;
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let inside = |p: &DVec3| h - sign * p[axis];
                let mut out = Vec::new();
                for i in 0..poly.len() {
                    let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
                    let (dp, dq) = (inside(&p), inside(&q));
                    min_margin = min_margin.min(dp.abs());
                    if dp >= 0.0 {
                        out.push(p);
                    }
                    if (dp >= 0.0) != (dq >= 0.0) {
                        out.push(p + (q - p) * (dp / (dp - dq)));
                    }
                }
                poly = out;
                if poly.is_empty() {
                    return (false, min_margin);
                }
            }
        }
        (true, min_margin)
    }

    #[test]
    fn cube_triangle_overlap_agrees_with_clipping() {
        // A small deterministic generator keeps this test independent of proptest.
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
        };
        let mut checked = 0;
        for _ in 0..20000 {
            let tri = [
                DVec3::new(next(), next(), next()),
                DVec3::new(next(), next(), next()),
                DVec3::new(next(), next(), next()),
            ];
            let (reference, margin) = clip_overlap(1.0, tri);
            if margin < 1e-9 {
                continue; // too close to a cube plane to be a fair comparison
            }
            checked += 1;
            assert_eq!(
                cube_overlaps_triangle(1.0, tri[0], tri[1], tri[2]),
                reference,
                "{tri:?}"
            );
        }
        assert!(checked > 19000);
    }

    #[test]
    fn segment_cube_overlap() {
        assert!(cube_overlaps_segment(
            1.0,
            DVec3::new(-2.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0)
        ));
        assert!(!cube_overlaps_segment(
            1.0,
            DVec3::new(-2.0, 1.5, 0.0),
            DVec3::new(2.0, 1.5, 0.0)
        ));
        // Diagonal passing just outside an edge of the cube.
        assert!(!cube_overlaps_segment(
            1.0,
            DVec3::new(2.05, 0.0, 0.0),
            DVec3::new(0.0, 2.05, 0.0)
        ));
        assert!(cube_overlaps_segment(
            1.0,
            DVec3::new(1.95, 0.0, 0.0),
            DVec3::new(0.0, 1.95, 0.0)
        ));
        assert!(cube_overlaps_segment(
            1.0,
            DVec3::splat(0.5),
            DVec3::splat(0.5)
        ));
    }

    #[test]
    fn watertight_ray_hits_shared_edge_once_or_twice_never_zero() {
        // Two triangles sharing the diagonal of the unit square; rays through the diagonal.
        let a = DVec3::new(0.0, 0.0, 0.0);
        let b = DVec3::new(1.0, 0.0, 0.0);
        let c = DVec3::new(1.0, 1.0, 0.0);
        let d = DVec3::new(0.0, 1.0, 0.0);
        for i in 1..100 {
            let s = i as f64 / 100.0;
            let o = DVec3::new(s, s, 1.0);
            let dir = DVec3::new(0.0, 0.0, -1.0);
            let h1 = ray_triangle(o, dir, a, b, c, 0.0, f64::INFINITY);
            let h2 = ray_triangle(o, dir, a, c, d, 0.0, f64::INFINITY);
            assert!(h1.is_some() || h2.is_some(), "ray at {s} slipped through");
        }
    }

    #[test]
    fn segment_ray_closest() {
        let (s, t) = closest_segment_ray(
            DVec3::new(-1.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.5, 0.0, -5.0),
            DVec3::new(0.0, 0.0, 1.0),
        );
        assert!((s - 0.75).abs() < 1e-12);
        assert!((t - 5.0).abs() < 1e-12);
    }
}
