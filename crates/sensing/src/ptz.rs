//! The pan-tilt-zoom camera and its ground footprint (Eqs. 2-6, with the sign typos of Eqs. 4 and 6
//! corrected: see `docs/model.md`).

use gvcover_geometry::{Coord, Ellipse};

use crate::SensingError;

/// Which semi-axis perpendicular to the tilt plane the footprint uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FootprintModel {
    /// The paper's `b = z tanδ sqrt(1 + ((tan(h+δ) + tan(h−δ))/2)²)` (Eq. 4 corrected). The default,
    /// for reproducing the paper; it overestimates the exact value.
    #[default]
    Paper,
    /// The exact minor semi-axis of the cone section, `b = z sinδ / sqrt(cos(h+δ) cos(h−δ))`.
    Exact,
}

/// Limits on a PTZ agent's state (Eq. 7, Section 5.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtzLimits {
    /// Lowest altitude `z_min`, metres.
    pub z_min_m: f64,
    /// Highest altitude `z_max`, metres.
    pub z_max_m: f64,
    /// Largest tilt magnitude `h_max`, radians.
    pub tilt_max_rad: f64,
    /// Smallest half field of view `δ_min`, radians.
    pub half_fov_min_rad: f64,
    /// Largest half field of view `δ_max`, radians.
    pub half_fov_max_rad: f64,
}

/// The camera model shared by a swarm: limits and the two modelling choices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtzCamera {
    /// State limits; also the ranges of the quality function.
    pub limits: PtzLimits,
    /// Footprint semi-axis model.
    pub footprint: FootprintModel,
    /// How the footprint is eroded by the horizontal uncertainty.
    pub erosion: crate::ErosionMode,
}

/// One PTZ agent's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtzPose {
    /// Ground projection `q = (x, y)`, metres.
    pub q: Coord<f64>,
    /// Altitude `z`, metres.
    pub z_m: f64,
    /// Pan `θ`: the heading of the tilt direction from the x axis, radians.
    pub pan_rad: f64,
    /// Tilt `h` from nadir, radians (either sign).
    pub tilt_rad: f64,
    /// Half field of view `δ`, radians.
    pub half_fov_rad: f64,
}

/// The nominal footprint: the ellipse where the camera's view cone meets the ground.
///
/// Its first semi-axis `a = z/2 (tan(h+δ) − tan(h−δ))` lies along the pan direction
/// `w = (cos θ, sin θ)`, its centre is `q + w z/2 (tan(h+δ) + tan(h−δ))`, and its second semi-axis
/// is `b` of the chosen [`FootprintModel`].
///
/// ```
/// use gvcover_sensing::{footprint, FootprintModel, PtzPose};
/// use gvcover_geometry::Coord;
/// let pose = PtzPose { q: Coord { x: 0.0, y: 0.0 }, z_m: 1.0, pan_rad: 0.0, tilt_rad: 0.3, half_fov_rad: 0.3 };
/// let e = footprint(&pose, FootprintModel::Paper).unwrap();
/// assert!((e.a - 0.342068).abs() < 1e-6);
/// assert!((e.b - 0.326934).abs() < 1e-6);
/// ```
pub fn footprint(pose: &PtzPose, model: FootprintModel) -> Result<Ellipse, SensingError> {
    footprint_at(pose, pose.z_m, model)
}

/// The footprint of `pose` with its altitude replaced by `z_m` (the footprints over the vertical
/// uncertainty interval).
pub fn footprint_at(
    pose: &PtzPose,
    z_m: f64,
    model: FootprintModel,
) -> Result<Ellipse, SensingError> {
    check_pose(pose)?;
    if !z_m.is_finite() {
        return Err(SensingError::NonFinite {
            field: "altitude",
            value: z_m,
        });
    }
    if z_m <= 0.0 {
        return Err(SensingError::NonPositiveAltitude { z_m });
    }
    let (h, d) = (pose.tilt_rad, pose.half_fov_rad);
    let (tp, tm) = ((h + d).tan(), (h - d).tan());
    let a = 0.5 * z_m * (tp - tm);
    let b = match model {
        FootprintModel::Paper => z_m * d.tan() * (1.0 + (0.5 * (tp + tm)).powi(2)).sqrt(),
        FootprintModel::Exact => z_m * d.sin() / ((h + d).cos() * (h - d).cos()).sqrt(),
    };
    let offset = 0.5 * z_m * (tp + tm);
    let (s, c) = pose.pan_rad.sin_cos();
    let center = Coord {
        x: pose.q.x + offset * c,
        y: pose.q.y + offset * s,
    };
    Ok(Ellipse::new(center, a, b, pose.pan_rad))
}

/// Checks that the footprint of `pose` is defined: finite state, `0 < δ < 90°`, `|h| + δ < 90°`.
pub fn check_pose(pose: &PtzPose) -> Result<(), SensingError> {
    for (field, value) in [
        ("x", pose.q.x),
        ("y", pose.q.y),
        ("altitude", pose.z_m),
        ("pan", pose.pan_rad),
        ("tilt", pose.tilt_rad),
        ("half field of view", pose.half_fov_rad),
    ] {
        if !value.is_finite() {
            return Err(SensingError::NonFinite { field, value });
        }
    }
    if pose.z_m <= 0.0 {
        return Err(SensingError::NonPositiveAltitude { z_m: pose.z_m });
    }
    let d = pose.half_fov_rad;
    if !(d > 0.0 && d < std::f64::consts::FRAC_PI_2) {
        return Err(SensingError::HalfFovOutOfRange {
            half_fov_deg: d.to_degrees(),
        });
    }
    if pose.tilt_rad.abs() + d >= std::f64::consts::FRAC_PI_2 {
        return Err(SensingError::BeyondHorizon {
            tilt_deg: pose.tilt_rad.to_degrees(),
            half_fov_deg: d.to_degrees(),
        });
    }
    Ok(())
}
