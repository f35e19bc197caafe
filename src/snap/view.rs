//! The camera view for apparent intersections: screen projection of boxes and segments, and
//! the view line through a pixel.
//!
//! Two edges whose screen projections cross within the tolerance of the cursor's pixel, but
//! that do not meet in 3D, give an apparent intersection (index 3) on the edge nearer to the
//! eye at the crossing.

use glam::{DAffine3, DMat4, DVec2, DVec3, DVec4};

use super::candidates::Setup;
use super::{SnapMode, ToleranceUnit};

/// The camera view around the cursor's pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct View {
    /// World to clip.
    m: DMat4,
    inverse: DMat4,
    /// Half the viewport: NDC to pixels.
    half: DVec2,
    /// The cursor's pixel (relative to the viewport centre).
    pub cursor: DVec2,
    /// Tolerance plus hysteresis margin, in pixels.
    pub radius: f64,
}

fn world_matrix(a: &DAffine3) -> DMat4 {
    DMat4::from(*a)
}

impl View {
    /// The view when camera apparent intersections are wanted and the cursor is in front of a
    /// valid camera.
    pub(crate) fn new(setup: &Setup) -> Option<Self> {
        let desc = &setup.desc;
        if !(desc.apparent_intersections && desc.modes.contains(SnapMode::Intersection)) {
            return None;
        }
        let camera = desc.camera?;
        camera.check().ok()?;
        let m = camera.view_projection;
        let inverse = m.inverse();
        let half = camera.viewport * 0.5;
        let clip = m * setup.position.extend(1.0);
        if !(clip.w > 0.0) {
            return None;
        }
        let radius = match desc.tolerance_unit {
            ToleranceUnit::Pixels => desc.tolerance * (1.0 + desc.hysteresis),
            ToleranceUnit::World => {
                let pixel = camera.world_size_with(&inverse, setup.position, 1.0).ok()?;
                if !(pixel > 0.0) {
                    return None;
                }
                setup.radius / pixel
            }
        };
        if !radius.is_finite() {
            return None;
        }
        Some(Self {
            m,
            inverse,
            half,
            cursor: (clip.truncate().truncate() / clip.w) * half,
            radius,
        })
    }

    fn reach(&self) -> f64 {
        self.radius * (1.0 + 1e-9) + f64::MIN_POSITIVE
    }

    /// The clip map of an object's storage coordinates.
    pub(crate) fn object_matrix(&self, to_world: &DAffine3) -> DMat4 {
        self.m * world_matrix(to_world)
    }

    /// Whether any point of the box (coordinates mapped by `mm` to clip space) can project
    /// within the radius of the cursor's pixel: the box's corners' screen rectangle, or any
    /// corner not in front of the camera.
    pub(crate) fn box_near(&self, mm: &DMat4, lo: DVec3, hi: DVec3) -> bool {
        let mut min = DVec2::INFINITY;
        let mut max = DVec2::NEG_INFINITY;
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let clip: DVec4 = *mm * c.extend(1.0);
            if !(clip.w > 0.0) {
                return true;
            }
            let p = clip.truncate().truncate() / clip.w * self.half;
            min = min.min(p);
            max = max.max(p);
        }
        let gap = (min - self.cursor).max(self.cursor - max).max(DVec2::ZERO);
        // A slack for the rounding of the projection.
        let slack = 1e-9 * (1.0 + min.abs().max_element().max(max.abs().max_element()));
        gap.length() <= self.reach() + slack
    }

    /// The world segment's part in front of the camera, projected to pixels.
    pub(crate) fn project_segment(&self, a: DVec3, b: DVec3) -> Option<(DVec2, DVec2)> {
        let (ca, cb) = (self.m * a.extend(1.0), self.m * b.extend(1.0));
        let eps = ca.w.abs().max(cb.w.abs()) * 1e-9;
        let (ca, cb) = match (ca.w > eps, cb.w > eps) {
            (true, true) => (ca, cb),
            (false, false) => return None,
            (true, false) => (ca, ca + (cb - ca) * ((ca.w - eps) / (ca.w - cb.w))),
            (false, true) => (cb + (ca - cb) * ((cb.w - eps) / (cb.w - ca.w)), cb),
        };
        let px = |c: DVec4| c.truncate().truncate() / c.w * self.half;
        Some((px(ca), px(cb)))
    }

    /// Pixel distance from the cursor to the projected segment (`None`: behind the camera).
    pub(crate) fn segment_distance(&self, a: DVec3, b: DVec3) -> Option<f64> {
        let (pa, pb) = self.project_segment(a, b)?;
        Some(distance_to_segment_2d(self.cursor, pa, pb))
    }

    /// Whether the world segment projects within the radius of the cursor's pixel.
    pub(crate) fn segment_near(&self, a: DVec3, b: DVec3) -> bool {
        self.segment_distance(a, b)
            .is_some_and(|d| d <= self.radius)
    }

    /// The view line through a pixel: a world point on it and its unit direction away from
    /// the eye (increasing normalised-device depth).
    pub(crate) fn line_through(&self, pixel: DVec2) -> Option<(DVec3, DVec3)> {
        let ndc = pixel / self.half;
        let unproject = |z: f64| {
            let w: DVec4 = self.inverse * DVec4::new(ndc.x, ndc.y, z, 1.0);
            w.truncate() / w.w
        };
        let (p0, p1) = (unproject(0.0), unproject(0.5));
        let dir = (p1 - p0).try_normalize()?;
        (p0.is_finite() && dir.is_finite()).then_some((p0, dir))
    }
}

fn distance_to_segment_2d(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).length()
}

/// Parameter of the point of segment `a`–`b` nearest to the line through `o` along unit `d`.
pub(crate) fn closest_segment_line(a: DVec3, b: DVec3, o: DVec3, d: DVec3) -> f64 {
    let flat = |v: DVec3| v - d * v.dot(d);
    let (fa, fe) = (flat(a - o), flat(b - a));
    let len2 = fe.length_squared();
    if len2 > 0.0 {
        (-fa.dot(fe) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}
