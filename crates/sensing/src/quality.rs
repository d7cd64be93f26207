//! The coverage quality `f` (Eq. 25;
//! [`docs/model.md` §4](https://github.com/gvcover/gvcover/blob/main/docs/model.md#4-coverage-quality-eqs-25-26)).

use crate::SensingError;
use crate::guaranteed::Uncertainty;
use crate::ptz::{PtzLimits, PtzPose};

/// `p(x; lo, hi) = (((x − lo)/(hi − lo))² − 1)²` and its derivative in `x`.
fn p_and_dp(x: f64, lo: f64, hi: f64) -> (f64, f64) {
    let w = hi - lo;
    let u = (x - lo) / w;
    let v = u * u - 1.0;
    (v * v, 4.0 * v * u / w)
}

/// The quality `f = (p(z) + p(|h|) + p(δ))/3`, with the altitude taken at its worst case
/// `z + r^z`: `1` at the lower limits, `0` at the upper ones.
///
/// Defined only within the limits: a pose outside them ([`PtzLimits::check`]) or a negative or
/// non-finite uncertainty is an error, not an extrapolated quality.
///
/// ```
/// use gvcover_sensing::{quality, PtzLimits, PtzPose, Uncertainty};
/// use gvcover_geometry::Coord;
/// let limits = PtzLimits { z_min_m: 0.3, z_max_m: 2.3, tilt_max_rad: 0.5, half_fov_min_rad: 0.2, half_fov_max_rad: 0.6 };
/// let best = PtzPose { q: Coord { x: 0.0, y: 0.0 }, z_m: 0.3, pan_rad: 0.0, tilt_rad: 0.0, half_fov_rad: 0.2 };
/// assert!((quality(&limits, &best, &Uncertainty::default()).unwrap() - 1.0).abs() < 1e-12);
/// let too_high = PtzPose { z_m: 50.0, ..best };
/// assert!(quality(&limits, &too_high, &Uncertainty::default()).is_err());
/// ```
pub fn quality(
    limits: &PtzLimits,
    pose: &PtzPose,
    uncertainty: &Uncertainty,
) -> Result<f64, SensingError> {
    limits.check(pose)?;
    uncertainty.check()?;
    let (pz, _) = p_and_dp(
        pose.z_m + uncertainty.vertical_m,
        limits.z_min_m,
        limits.z_max_m,
    );
    let (ph, _) = p_and_dp(pose.tilt_rad.abs(), 0.0, limits.tilt_max_rad);
    let (pd, _) = p_and_dp(
        pose.half_fov_rad,
        limits.half_fov_min_rad,
        limits.half_fov_max_rad,
    );
    Ok((pz + ph + pd) / 3.0)
}

/// Partial derivatives of [`quality`] with respect to the state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QualityGradient {
    /// `∂f/∂z`, per metre.
    pub dz: f64,
    /// `∂f/∂h`, per radian (zero at `h = 0`, where `p(|h|)` is flat).
    pub dtilt: f64,
    /// `∂f/∂δ`, per radian.
    pub dfov: f64,
}

/// The gradient of [`quality`], with the same checks.
///
/// ```
/// use gvcover_sensing::{quality_gradient, PtzLimits, PtzPose, Uncertainty};
/// let pose = PtzPose::from_degrees([0.0, 0.0, 1.3], 0.0, 0.0, 25.0);
/// let g = quality_gradient(&PtzLimits::paper(), &pose, &Uncertainty::default()).unwrap();
/// assert!(g.dz < 0.0 && g.dfov < 0.0); // higher and wider is worse
/// assert_eq!(g.dtilt, 0.0); // p(|h|) is flat at h = 0
/// ```
pub fn quality_gradient(
    limits: &PtzLimits,
    pose: &PtzPose,
    uncertainty: &Uncertainty,
) -> Result<QualityGradient, SensingError> {
    limits.check(pose)?;
    uncertainty.check()?;
    let (_, dz) = p_and_dp(
        pose.z_m + uncertainty.vertical_m,
        limits.z_min_m,
        limits.z_max_m,
    );
    let (_, dh) = p_and_dp(pose.tilt_rad.abs(), 0.0, limits.tilt_max_rad);
    let (_, dd) = p_and_dp(
        pose.half_fov_rad,
        limits.half_fov_min_rad,
        limits.half_fov_max_rad,
    );
    Ok(QualityGradient {
        dz: dz / 3.0,
        dtilt: if pose.tilt_rad == 0.0 {
            0.0
        } else {
            dh * pose.tilt_rad.signum() / 3.0
        },
        dfov: dd / 3.0,
    })
}
