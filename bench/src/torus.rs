//! The bumpy torus of DESIGN.md section 6 and `perf_anchors.md` section 1: R = 1, r = 0.4,
//! each point of the torus displaced along its normal by
//! `0.05·sin(7u)·sin(11v) + 0.01·sin(53u + 31v)`.
//!
//! The analytic surface gives the query generators exact points and normals; [`TorusMesh`]
//! is its triangulation on a regular `nu × nv` grid (`nu = 2·nv`, two triangles per quad,
//! shared vertices, closed, no poles), wound so that normals point outward.

use std::f64::consts::TAU;

use glam::DVec3;

use crate::rng::Rng;

/// The analytic bumpy torus.
#[derive(Clone, Copy, Debug)]
pub struct BumpyTorus {
    /// Major radius R.
    pub major: f64,
    /// Minor radius r.
    pub minor: f64,
}

impl BumpyTorus {
    /// The benchmark torus: R = 1, r = 0.4.
    pub const BENCH: Self = Self {
        major: 1.0,
        minor: 0.4,
    };

    /// Displacement along the normal and its partial derivatives `(d, d_u, d_v)`.
    fn displacement(u: f64, v: f64) -> (f64, f64, f64) {
        let w = 53.0 * u + 31.0 * v;
        let d = 0.05 * (7.0 * u).sin() * (11.0 * v).sin() + 0.01 * w.sin();
        let du = 0.35 * (7.0 * u).cos() * (11.0 * v).sin() + 0.53 * w.cos();
        let dv = 0.55 * (7.0 * u).sin() * (11.0 * v).cos() + 0.31 * w.cos();
        (d, du, dv)
    }

    /// Upper bound of `|S_u × S_v|` over the whole surface (triangle inequality on the
    /// terms of the partial derivatives), for rejection sampling.
    fn area_density_bound(&self) -> f64 {
        let (amp, amp_u, amp_v) = (0.06, 0.35 + 0.53, 0.55 + 0.31);
        let su = self.major + self.minor + amp + amp_u;
        let sv = self.minor + amp + amp_v;
        su * sv
    }

    /// Point, partial derivatives `S_u`, `S_v` of the displaced surface at `(u, v)`.
    pub fn frame(&self, u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
        let (su, cu) = u.sin_cos();
        let (sv, cv) = v.sin_cos();
        let ring = self.major + self.minor * cv;
        let base = DVec3::new(ring * cu, ring * su, self.minor * sv);
        let normal = DVec3::new(cv * cu, cv * su, sv);
        let base_u = DVec3::new(-ring * su, ring * cu, 0.0);
        let base_v = DVec3::new(
            -self.minor * sv * cu,
            -self.minor * sv * su,
            self.minor * cv,
        );
        let normal_u = DVec3::new(-cv * su, cv * cu, 0.0);
        let normal_v = DVec3::new(-sv * cu, -sv * su, cv);
        let (d, d_u, d_v) = Self::displacement(u, v);
        let point = base + normal * d;
        let s_u = base_u + normal * d_u + normal_u * d;
        let s_v = base_v + normal * d_v + normal_v * d;
        (point, s_u, s_v)
    }

    /// Surface point at `(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        self.frame(u, v).0
    }

    /// Point and outward unit normal at `(u, v)`.
    pub fn point_normal(&self, u: f64, v: f64) -> (DVec3, DVec3) {
        let (p, s_u, s_v) = self.frame(u, v);
        (p, s_u.cross(s_v).normalize())
    }

    /// Parameters of a point uniformly distributed by area on the displaced surface
    /// (rejection sampling against the exact area density).
    pub fn random_parameters(&self, rng: &mut Rng) -> (f64, f64) {
        let bound = self.area_density_bound();
        loop {
            let u = rng.range(0.0, TAU);
            let v = rng.range(0.0, TAU);
            let (_, s_u, s_v) = self.frame(u, v);
            if rng.unit() * bound <= s_u.cross(s_v).length() {
                return (u, v);
            }
        }
    }
}

/// A triangulated bumpy torus.
#[derive(Clone, Debug)]
pub struct TorusMesh {
    /// Grid cells around the major circle.
    pub nu: usize,
    /// Grid cells around the minor circle.
    pub nv: usize,
    /// Packed `f32` xyz, `nu·nv` positions.
    pub positions: Vec<f32>,
    /// Index triples, `2·nu·nv` triangles.
    pub triangles: Vec<u32>,
    /// Bounding box of the positions.
    pub bounds: (DVec3, DVec3),
}

impl TorusMesh {
    /// The grid with `nu = 2·nv` whose `2·nu·nv = 4·nv²` triangles are closest to `target`.
    pub fn with_triangles(torus: &BumpyTorus, target: usize) -> Self {
        let nv = ((target as f64 / 4.0).sqrt().round() as usize).max(3);
        Self::grid(torus, 2 * nv, nv)
    }

    /// The `nu × nv` grid triangulation.
    pub fn grid(torus: &BumpyTorus, nu: usize, nv: usize) -> Self {
        let mut positions = Vec::with_capacity(nu * nv * 3);
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for i in 0..nu {
            let u = TAU * i as f64 / nu as f64;
            for j in 0..nv {
                let v = TAU * j as f64 / nv as f64;
                let p = torus.point(u, v).as_vec3();
                positions.extend_from_slice(&[p.x, p.y, p.z]);
                lo = lo.min(p.as_dvec3());
                hi = hi.max(p.as_dvec3());
            }
        }
        let index = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
        let mut triangles = Vec::with_capacity(nu * nv * 6);
        for i in 0..nu {
            for j in 0..nv {
                let (a, b, c, d) = (
                    index(i, j),
                    index(i + 1, j),
                    index(i + 1, j + 1),
                    index(i, j + 1),
                );
                // (b - a) runs along u, (c - a) along u and v: outward like S_u × S_v.
                triangles.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
        Self {
            nu,
            nv,
            positions,
            triangles,
            bounds: (lo, hi),
        }
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len() / 3
    }

    /// Length of the bounding-box diagonal.
    pub fn diagonal(&self) -> f64 {
        (self.bounds.1 - self.bounds.0).length()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_sizes_and_closedness() {
        let mesh = TorusMesh::with_triangles(&BumpyTorus::BENCH, 10_000);
        assert_eq!((mesh.nu, mesh.nv), (100, 50));
        assert_eq!(mesh.triangle_count(), 10_000);
        assert_eq!(mesh.positions.len(), 3 * 5_000);
        // Closed: every undirected edge is used exactly twice, once in each direction.
        let mut directed = std::collections::HashSet::new();
        for t in mesh.triangles.chunks_exact(3) {
            for k in 0..3 {
                assert!(directed.insert((t[k], t[(k + 1) % 3])));
            }
        }
        for &(a, b) in &directed {
            assert!(directed.contains(&(b, a)));
        }
    }

    #[test]
    fn normals_point_outward_and_match_the_winding() {
        let torus = BumpyTorus::BENCH;
        let (p, n) = torus.point_normal(0.3, 0.2);
        let centre_of_tube = DVec3::new(0.3f64.cos(), 0.3f64.sin(), 0.0);
        assert!(n.dot(p - centre_of_tube) > 0.0);
        let mesh = TorusMesh::grid(&torus, 64, 32);
        let at = |k: u32| {
            let k = 3 * k as usize;
            DVec3::new(
                mesh.positions[k] as f64,
                mesh.positions[k + 1] as f64,
                mesh.positions[k + 2] as f64,
            )
        };
        let t = &mesh.triangles[0..3];
        let face_normal = (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0]));
        assert!(face_normal.dot(at(t[0])) > 0.0);
    }

    #[test]
    fn partial_derivatives_match_finite_differences() {
        let torus = BumpyTorus::BENCH;
        let (u, v, e) = (1.1, 2.3, 1e-6);
        let (_, s_u, s_v) = torus.frame(u, v);
        let fd_u = (torus.point(u + e, v) - torus.point(u - e, v)) / (2.0 * e);
        let fd_v = (torus.point(u, v + e) - torus.point(u, v - e)) / (2.0 * e);
        assert!((s_u - fd_u).length() < 1e-6);
        assert!((s_v - fd_v).length() < 1e-6);
    }
}
