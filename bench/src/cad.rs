//! A CAD-like test model: an extruded plate with a grid of slots (stadium-shaped holes), its
//! caps triangulated cell by cell as a fan of quads from the slot outline to the cell outline.
//! That gives what CAD tessellations look like: a few large planar faces (the two caps, the
//! four outer walls) made of many long thin triangles, and the slot walls as narrow strips.

use std::collections::HashMap;
use std::f64::consts::PI;

use glam::{DVec2, DVec3};

/// The generated model.
#[derive(Clone, Debug)]
pub struct CadModel {
    /// Packed xyz.
    pub positions: Vec<f32>,
    /// Index triples.
    pub triangles: Vec<u32>,
}

/// Distance from `p` to the stadium core segment `[-a, a] × {0}`.
fn stadium_distance(p: DVec2, a: f64) -> f64 {
    DVec2::new((p.x.abs() - a).max(0.0), p.y).length()
}

/// Where the ray from the origin at angle `theta` leaves the stadium of half-length `a` and
/// radius `r` (bisection: the distance grows along the ray).
fn stadium_point(theta: f64, a: f64, r: f64) -> DVec2 {
    let d = DVec2::new(theta.cos(), theta.sin());
    let (mut lo, mut hi) = (0.0, a + r + 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if stadium_distance(d * mid, a) < r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    d * lo
}

/// Where the ray from the origin at angle `theta` leaves the rectangle `[-w, w] × [-h, h]`.
fn rectangle_point(theta: f64, w: f64, h: f64) -> DVec2 {
    let d = DVec2::new(theta.cos(), theta.sin());
    let tx = if d.x.abs() > 1e-300 {
        w / d.x.abs()
    } else {
        f64::INFINITY
    };
    let ty = if d.y.abs() > 1e-300 {
        h / d.y.abs()
    } else {
        f64::INFINITY
    };
    let p = d * tx.min(ty);
    // Snap to the boundary exactly, so neighbouring cells share positions.
    if tx <= ty {
        DVec2::new(w.copysign(d.x), p.y)
    } else {
        DVec2::new(p.x, h.copysign(d.y))
    }
}

struct Builder {
    positions: Vec<f32>,
    triangles: Vec<u32>,
    index: HashMap<[i64; 3], u32>,
}

impl Builder {
    fn vertex(&mut self, p: DVec3) -> u32 {
        let key = [
            (p.x * 1e7).round() as i64,
            (p.y * 1e7).round() as i64,
            (p.z * 1e7).round() as i64,
        ];
        let next = self.index.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.positions
                .extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32]);
            next
        })
    }

    fn quad(&mut self, a: DVec3, b: DVec3, c: DVec3, d: DVec3) {
        let (a, b, c, d) = (
            self.vertex(a),
            self.vertex(b),
            self.vertex(c),
            self.vertex(d),
        );
        self.triangles.extend_from_slice(&[a, b, c, a, c, d]);
    }
}

impl CadModel {
    /// A plate of `nx × ny` cells of 1.0 × 0.25 (thickness 0.05), each with a slot of
    /// half-length 0.35 and radius 0.06 sampled with `arc` segments per end.
    pub fn slotted_plate(nx: usize, ny: usize, arc: usize) -> Self {
        let (w, h, thickness) = (0.5, 0.125, 0.05);
        let (a, r) = (0.35, 0.06);
        // Angles: the slot's own outline samples (straight parts at their ends, arcs evenly),
        // plus the rectangle corners; symmetric in x and y.
        let mut angles: Vec<f64> = Vec::new();
        for k in 0..=arc {
            let phi = -PI / 2.0 + PI * k as f64 / arc as f64;
            let p = DVec2::new(a + r * phi.cos(), r * phi.sin());
            angles.push(p.y.atan2(p.x));
            angles.push((p.y).atan2(-p.x));
        }
        for (x, y) in [(w, h), (-w, h), (-w, -h), (w, -h)] {
            angles.push(f64::atan2(y, x));
        }
        for k in 0..8 {
            // A few extra directions along the long sides, for thinner triangles.
            let x = -0.3 + 0.6 * (k as f64 + 0.5) / 8.0;
            angles.push(f64::atan2(r, x));
            angles.push(f64::atan2(-r, x));
        }
        let mut angles: Vec<f64> = angles.into_iter().map(|t| t.rem_euclid(2.0 * PI)).collect();
        angles.sort_by(f64::total_cmp);
        angles.dedup_by(|x, y| (*x - *y).abs() < 1e-12);
        let inner: Vec<DVec2> = angles.iter().map(|&t| stadium_point(t, a, r)).collect();
        let outer: Vec<DVec2> = angles.iter().map(|&t| rectangle_point(t, w, h)).collect();
        let m = angles.len();
        let mut b = Builder {
            positions: Vec::new(),
            triangles: Vec::new(),
            index: HashMap::new(),
        };
        let at = |c: DVec2, p: DVec2, z: f64| DVec3::new(c.x + p.x, c.y + p.y, z);
        for i in 0..nx {
            for j in 0..ny {
                let c = DVec2::new(2.0 * w * i as f64, 2.0 * h * j as f64);
                for k in 0..m {
                    let l = (k + 1) % m;
                    // Top cap (z = t, facing +z) and bottom cap (z = 0, facing -z).
                    b.quad(
                        at(c, inner[k], thickness),
                        at(c, outer[k], thickness),
                        at(c, outer[l], thickness),
                        at(c, inner[l], thickness),
                    );
                    b.quad(
                        at(c, inner[l], 0.0),
                        at(c, outer[l], 0.0),
                        at(c, outer[k], 0.0),
                        at(c, inner[k], 0.0),
                    );
                    // Slot wall, facing into the slot.
                    b.quad(
                        at(c, inner[k], 0.0),
                        at(c, inner[k], thickness),
                        at(c, inner[l], thickness),
                        at(c, inner[l], 0.0),
                    );
                    // Outer walls where the cell outline is the plate's outline.
                    let (p, q) = (outer[k], outer[l]);
                    let on_edge = |e: &dyn Fn(DVec2) -> bool| e(p) && e(q);
                    let left = i == 0 && on_edge(&|v| v.x <= -w + 1e-12);
                    let right = i + 1 == nx && on_edge(&|v| v.x >= w - 1e-12);
                    let bottom = j == 0 && on_edge(&|v| v.y <= -h + 1e-12);
                    let top = j + 1 == ny && on_edge(&|v| v.y >= h - 1e-12);
                    if left || right || bottom || top {
                        b.quad(
                            at(c, p, 0.0),
                            at(c, q, 0.0),
                            at(c, q, thickness),
                            at(c, p, thickness),
                        );
                    }
                }
            }
        }
        Self {
            positions: b.positions,
            triangles: b.triangles,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plate_is_closed_and_welded() {
        let model = CadModel::slotted_plate(3, 2, 6);
        let mut directed = std::collections::HashSet::new();
        for t in model.triangles.chunks_exact(3) {
            assert!(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
            for k in 0..3 {
                assert!(
                    directed.insert((t[k], t[(k + 1) % 3])),
                    "edge used twice in one direction"
                );
            }
        }
        for &(a, b) in &directed {
            assert!(directed.contains(&(b, a)), "open edge {a}-{b}");
        }
    }
}
