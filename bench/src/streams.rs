//! Query streams (`perf_anchors.md` section 1), each fixed by a seed:
//!
//! * [`near_surface`]: a uniform random surface point plus `normal · U(−pd, pd)`; consecutive
//!   queries are far apart, so every query starts cache-cold;
//! * [`cursor_path`]: a continuous path that moves `0.25 · pd` per step along the surface and
//!   hovers within `±pd/2` of it (the realistic, cache-warm pick workload);
//! * [`surface_rays`]: rays from a fixed eye toward random surface points (mouse over the
//!   object), without a distance limit.

use std::f64::consts::TAU;

use glam::DVec3;
use pickcube::Ray;

use crate::rng::Rng;
use crate::torus::BumpyTorus;

/// The eye of the ray stream.
pub const EYE: DVec3 = DVec3::new(0.3, -3.2, 2.0);

/// Seeds of the streams; warm-up streams use different seeds than measured ones.
pub mod seeds {
    /// Near-surface points.
    pub const NEAR_SURFACE: u64 = 0x6e65_6172;
    /// Cursor path.
    pub const CURSOR_PATH: u64 = 0x7061_7468;
    /// Rays.
    pub const RAYS: u64 = 0x7261_7973;
    /// Added to a seed for the warm-up stream.
    pub const WARM_UP: u64 = 0x7761_726d_0000;
}

/// A stream of queries.
#[derive(Clone, Debug)]
pub enum Queries {
    /// Cursor positions (point picks).
    Points(Vec<DVec3>),
    /// Camera rays (ray picks).
    Rays(Vec<Ray>),
}

impl Queries {
    /// Number of queries.
    pub fn len(&self) -> usize {
        match self {
            Queries::Points(p) => p.len(),
            Queries::Rays(r) => r.len(),
        }
    }
}

/// `count` points `S(u, v) + n(u, v) · U(−pd, pd)` with `(u, v)` uniform by area.
pub fn near_surface(torus: &BumpyTorus, count: usize, pd: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            let (u, v) = torus.random_parameters(&mut rng);
            let (p, n) = torus.point_normal(u, v);
            p + n * rng.range(-pd, pd)
        })
        .collect()
}

/// `count` positions of a cursor that starts at a random surface point, walks `0.25 · pd` per
/// step along the surface with a slowly turning heading, and hovers at a height that wanders
/// within `±pd/2` along the normal.
pub fn cursor_path(torus: &BumpyTorus, count: usize, pd: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Rng::new(seed);
    let (mut u, mut v) = torus.random_parameters(&mut rng);
    let mut heading = rng.range(0.0, TAU);
    let mut height = 0.0f64;
    let step = 0.25 * pd;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let (p, s_u, s_v) = torus.frame(u, v);
        let n = s_u.cross(s_v).normalize();
        out.push(p + n * height);
        // Next position: a world-space step of length `step` in the tangent plane.
        heading += rng.range(-0.25, 0.25);
        let (a, b) = (heading.cos() / s_u.length(), heading.sin() / s_v.length());
        let scale = step / (s_u * a + s_v * b).length();
        u = (u + a * scale).rem_euclid(TAU);
        v = (v + b * scale).rem_euclid(TAU);
        height = (height + rng.range(-0.1, 0.1) * pd).clamp(-0.5 * pd, 0.5 * pd);
    }
    out
}

/// `count` rays from [`EYE`] toward uniform random surface points.
pub fn surface_rays(torus: &BumpyTorus, count: usize, seed: u64) -> Vec<Ray> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            let (u, v) = torus.random_parameters(&mut rng);
            Ray::new(EYE, torus.point(u, v) - EYE)
        })
        .collect()
}

/// A walk along the surface like [`cursor_path`], with a step of `step_fraction · pd` and a
/// hover height that wanders by up to `0.4 · step` per step within `±pd/2`; with
/// `teleport_every = Some(n)`, every `n`-th position (from the `n`-th on) jumps to a new
/// random surface point and the walk continues from there.
pub fn surface_walk(
    torus: &BumpyTorus,
    count: usize,
    pd: f64,
    step_fraction: f64,
    teleport_every: Option<usize>,
    seed: u64,
) -> Vec<DVec3> {
    let mut rng = Rng::new(seed);
    let (mut u, mut v) = torus.random_parameters(&mut rng);
    let mut heading = rng.range(0.0, TAU);
    let mut height = 0.0f64;
    let step = step_fraction * pd;
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        if teleport_every.is_some_and(|n| i > 0 && i.is_multiple_of(n)) {
            (u, v) = torus.random_parameters(&mut rng);
            heading = rng.range(0.0, TAU);
        }
        let (p, s_u, s_v) = torus.frame(u, v);
        let n = s_u.cross(s_v).normalize();
        out.push(p + n * height);
        heading += rng.range(-0.25, 0.25);
        let (a, b) = (heading.cos() / s_u.length(), heading.sin() / s_v.length());
        let scale = step / (s_u * a + s_v * b).length();
        u = (u + a * scale).rem_euclid(TAU);
        v = (v + b * scale).rem_euclid(TAU);
        height = (height + rng.range(-0.4, 0.4) * step).clamp(-0.5 * pd, 0.5 * pd);
    }
    out
}

/// `count` positions hovering in empty space: a slow random walk (`0.25 · pd` per step) in
/// the disc of radius 0.4 around the torus axis, `|z| ≤ 0.2`, i.e. inside the hole. The
/// nearest surface point is more than 0.1 away (the hole's radius is at least
/// `R − r − 0.06 = 0.54`), far beyond any pick distance used here.
pub fn hover_in_hole(count: usize, pd: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Rng::new(seed);
    let mut p = DVec3::new(
        rng.range(-0.2, 0.2),
        rng.range(-0.2, 0.2),
        rng.range(-0.1, 0.1),
    );
    let mut heading = rng.range(0.0, TAU);
    let mut climb = 0.0f64;
    let step = 0.25 * pd;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        out.push(p);
        heading += rng.range(-0.3, 0.3);
        climb = (climb + rng.range(-0.2, 0.2)).clamp(-0.5, 0.5);
        let d = DVec3::new(heading.cos(), heading.sin(), climb).normalize() * step;
        let mut next = p + d;
        if next.truncate().length() > 0.4 || next.z.abs() > 0.2 {
            // Turn back toward the middle.
            heading += std::f64::consts::PI;
            climb = -climb;
            next = p - d;
        }
        p = next;
    }
    out
}

/// Rays from [`EYE`] through each point (a mouse path over the object).
pub fn rays_through(points: &[DVec3]) -> Vec<Ray> {
    points.iter().map(|&p| Ray::new(EYE, p - EYE)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cursor_path_steps_and_hover() {
        let torus = BumpyTorus::BENCH;
        let pd = 0.02;
        let path = cursor_path(&torus, 2000, pd, 1);
        let steps: Vec<f64> = path.windows(2).map(|w| (w[1] - w[0]).length()).collect();
        // The surface point moves 0.25·pd per step. The hovering point moves more or less
        // where the wrinkles curve the normal (their radius of curvature is about pd/1.6, so
        // at a height of pd/2 a step is scaled by up to 1 ± 0.8), plus at most 0.1·pd of
        // height change.
        let mean = steps.iter().sum::<f64>() / steps.len() as f64;
        assert!((mean - 0.25 * pd).abs() < 0.03 * pd, "mean step {mean}");
        let lo = steps.iter().copied().fold(f64::MAX, f64::min);
        let hi = steps.iter().copied().fold(0.0, f64::max);
        assert!(
            lo > 0.02 * pd && hi < 0.7 * pd,
            "steps {lo} .. {hi}, mean {mean}"
        );
    }

    #[test]
    fn streams_are_deterministic() {
        let torus = BumpyTorus::BENCH;
        assert_eq!(
            near_surface(&torus, 50, 0.02, 3),
            near_surface(&torus, 50, 0.02, 3)
        );
        assert_eq!(surface_rays(&torus, 50, 3), surface_rays(&torus, 50, 3));
    }
}
