//! Checks and measures of object transforms.

use glam::{DAffine3, DMat3};

use crate::error::{Error, Result};

/// Largest translation accepted, in world units.
///
/// cbindgen:ignore
pub const MAX_TRANSLATION: f64 = 1.0e15;

/// Rejects transforms that are not finite, too large, or singular (a determinant below 1e-12
/// of the product of the column lengths, i.e. columns within about 1e-12 rad of dependent).
///
/// Mirrors (negative determinant) and non-uniform scale are valid.
///
/// # Errors
/// [`crate::ErrorKind::InvalidArgument`] naming the offending element.
pub fn validate_transform(transform: &DAffine3, what: &str) -> Result<()> {
    let cols = transform.to_cols_array();
    for (i, v) in cols.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(format!(
                "{what}: element [column {}, row {}] = {v} is not finite",
                i / 3,
                i % 3
            )));
        }
    }
    let t = transform.translation;
    if t.abs().max_element() > MAX_TRANSLATION {
        return Err(Error::invalid(format!(
            "{what}: translation ({}, {}, {}) exceeds {MAX_TRANSLATION:e}",
            t.x, t.y, t.z
        )));
    }
    let m = transform.matrix3;
    let scale = m.x_axis.length() * m.y_axis.length() * m.z_axis.length();
    let det = m.determinant();
    if !(scale > 0.0) || !(det.abs() > 1e-12 * scale) {
        return Err(Error::invalid(format!(
            "{what}: the 3x3 part is singular (determinant {det:e}, column length product {scale:e})"
        )));
    }
    Ok(())
}

/// Smallest singular value of `m`: the least factor by which `m` can shrink a vector.
///
/// Computed from the eigenvalues of `mᵀm` (symmetric, positive semi-definite) with the
/// closed-form trigonometric method.
pub(crate) fn min_singular_value(m: &DMat3) -> f64 {
    let a = m.transpose() * *m;
    let (a00, a11, a22) = (a.x_axis.x, a.y_axis.y, a.z_axis.z);
    let (a01, a02, a12) = (a.y_axis.x, a.z_axis.x, a.z_axis.y);
    let p1 = a01 * a01 + a02 * a02 + a12 * a12;
    let trace = a00 + a11 + a22;
    let lambda_min = if p1 <= 1e-30 * trace * trace {
        a00.min(a11).min(a22)
    } else {
        let q = trace / 3.0;
        let p2 = (a00 - q).powi(2) + (a11 - q).powi(2) + (a22 - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = (a - DMat3::from_diagonal(glam::DVec3::splat(q))) * (1.0 / p);
        let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        // Eigenvalues: q + 2p·cos(phi + 2πk/3); the smallest is k = 1.
        q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos()
    };
    // Rounding can push a zero eigenvalue slightly below zero: clamp before the root.
    lambda_min.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec3};

    #[test]
    fn min_singular_value_of_scaled_rotations() {
        let r = DMat3::from_quat(DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 2.0));
        let m = r * DMat3::from_diagonal(DVec3::new(3.0, 0.25, 7.0));
        assert!((min_singular_value(&m) - 0.25).abs() < 1e-9);
        assert!((min_singular_value(&DMat3::IDENTITY) - 1.0).abs() < 1e-12);
        let mirror = DMat3::from_diagonal(DVec3::new(-2.0, 2.0, 2.0));
        assert!((min_singular_value(&mirror) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn min_singular_value_bounds_stretch_of_shears() {
        let m = DMat3::from_cols(
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(0.5, -1.0, 1.5),
        );
        let s = min_singular_value(&m);
        for i in 0..500 {
            let t = i as f64 * 0.37;
            let v = DVec3::new(t.sin(), (t * 1.3).cos(), (t * 0.7).sin()).normalize();
            assert!((m * v).length() >= s * (1.0 - 1e-9));
        }
    }

    #[test]
    fn singular_and_non_finite_transforms_are_rejected() {
        let flat = DAffine3::from_scale(DVec3::new(1.0, 1.0, 0.0));
        assert!(validate_transform(&flat, "t").is_err());
        let mut nan = DAffine3::IDENTITY;
        nan.translation.y = f64::NAN;
        let err = validate_transform(&nan, "t").unwrap_err();
        assert!(
            err.message().contains("column 3, row 1"),
            "{}",
            err.message()
        );
        assert!(validate_transform(&DAffine3::from_scale(DVec3::new(-1.0, 2.0, 0.5)), "t").is_ok());
    }
}
