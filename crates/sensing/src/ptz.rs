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

impl PtzLimits {
    /// The limits of the paper's Section 5.2: `z ∈ [0.3, 2.3]` m, `|h| ≤ 30°`, `δ ∈ [15°, 35°]`.
    ///
    /// ```
    /// use gvcover_sensing::PtzLimits;
    /// let l = PtzLimits::paper();
    /// assert_eq!((l.z_min_m, l.z_max_m), (0.3, 2.3));
    /// assert_eq!(l.tilt_max_rad, 30f64.to_radians());
    /// assert_eq!(PtzLimits::default(), l);
    /// ```
    pub fn paper() -> Self {
        Self {
            z_min_m: 0.3,
            z_max_m: 2.3,
            tilt_max_rad: 30f64.to_radians(),
            half_fov_min_rad: 15f64.to_radians(),
            half_fov_max_rad: 35f64.to_radians(),
        }
    }

    /// Limits from an altitude range in metres and angles in degrees, as a scenario file gives
    /// them (`altitude_range`, `tilt_max_deg`, `half_fov_range_deg`).
    ///
    /// Errors unless `0 < z_min < z_max` (finite), `0 ≤ h_max < 90°` and
    /// `0° < δ_min < δ_max < 90°`.
    ///
    /// ```
    /// use gvcover_sensing::PtzLimits;
    /// let l = PtzLimits::from_degrees([0.3, 2.3], 30.0, [15.0, 35.0]).unwrap();
    /// assert_eq!(l, PtzLimits::paper());
    /// assert!(PtzLimits::from_degrees([2.3, 0.3], 30.0, [15.0, 35.0]).is_err());
    /// ```
    pub fn from_degrees(
        altitude_range_m: [f64; 2],
        tilt_max_deg: f64,
        half_fov_range_deg: [f64; 2],
    ) -> Result<Self, SensingError> {
        let [z_min, z_max] = altitude_range_m;
        let [d_min, d_max] = half_fov_range_deg;
        for (field, value) in [
            ("lowest altitude", z_min),
            ("highest altitude", z_max),
            ("largest tilt", tilt_max_deg),
            ("smallest half field of view", d_min),
            ("largest half field of view", d_max),
        ] {
            if !value.is_finite() {
                return Err(SensingError::NonFinite { field, value });
            }
        }
        if z_min <= 0.0 {
            return Err(SensingError::NonPositiveAltitude { z_m: z_min });
        }
        if z_min >= z_max {
            return Err(SensingError::EmptyRange {
                field: "altitude range",
                min: z_min,
                max: z_max,
            });
        }
        if !(0.0..90.0).contains(&tilt_max_deg) {
            return Err(SensingError::OutsideLimits {
                field: "largest tilt",
                value: tilt_max_deg,
                min: 0.0,
                max: 90.0,
                unit: "°",
                limit: "tilt_max_deg must be below 90",
            });
        }
        for d in [d_min, d_max] {
            if !(d > 0.0 && d < 90.0) {
                return Err(SensingError::HalfFovOutOfRange { half_fov_deg: d });
            }
        }
        if d_min >= d_max {
            return Err(SensingError::EmptyRange {
                field: "half field of view range",
                min: d_min,
                max: d_max,
            });
        }
        Ok(Self {
            z_min_m: z_min,
            z_max_m: z_max,
            tilt_max_rad: tilt_max_deg.to_radians(),
            half_fov_min_rad: d_min.to_radians(),
            half_fov_max_rad: d_max.to_radians(),
        })
    }

    /// Checks that `pose` is defined ([`check_pose`]) and within these limits, bounds included:
    /// `z ∈ [z_min, z_max]`, `|h| ≤ h_max`, `δ ∈ [δ_min, δ_max]`. The quality function, and so
    /// everything built on it, is defined only there.
    ///
    /// ```
    /// use gvcover_sensing::{PtzLimits, PtzPose, SensingError};
    /// let limits = PtzLimits::paper();
    /// assert!(limits.check(&PtzPose::from_degrees([1.0, 1.0, 2.3], 0.0, 30.0, 15.0)).is_ok());
    /// let high = PtzPose::from_degrees([1.0, 1.0, 50.0], 0.0, 0.0, 20.0);
    /// let err = limits.check(&high).unwrap_err();
    /// assert!(matches!(err, SensingError::OutsideLimits { field: "altitude", .. }));
    /// assert_eq!(err.to_string(), "altitude = 50 m: must lie in [0.3, 2.3] m (altitude_range)");
    /// ```
    pub fn check(&self, pose: &PtzPose) -> Result<(), SensingError> {
        check_pose(pose)?;
        let outside = |field, value: f64, min: f64, max: f64, unit, limit| {
            if (min..=max).contains(&value) {
                Ok(())
            } else {
                Err(SensingError::OutsideLimits {
                    field,
                    value,
                    min,
                    max,
                    unit,
                    limit,
                })
            }
        };
        outside(
            "altitude",
            pose.z_m,
            self.z_min_m,
            self.z_max_m,
            "m",
            "altitude_range",
        )?;
        if pose.tilt_rad.abs() > self.tilt_max_rad {
            let max = self.tilt_max_rad.to_degrees();
            return Err(SensingError::OutsideLimits {
                field: "tilt",
                value: pose.tilt_rad.to_degrees(),
                min: -max,
                max,
                unit: "°",
                limit: "tilt_max_deg",
            });
        }
        if !(self.half_fov_min_rad..=self.half_fov_max_rad).contains(&pose.half_fov_rad) {
            return outside(
                "half field of view",
                pose.half_fov_rad.to_degrees(),
                self.half_fov_min_rad.to_degrees(),
                self.half_fov_max_rad.to_degrees(),
                "°",
                "half_fov_range_deg",
            );
        }
        Ok(())
    }
}

impl Default for PtzLimits {
    /// [`PtzLimits::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

/// The camera model shared by a swarm: limits and the two modelling choices.
///
/// ```
/// use gvcover_sensing::{ErosionMode, FootprintModel, PtzCamera, PtzLimits};
/// let camera = PtzCamera::new(PtzLimits::paper()).with_erosion(ErosionMode::Exact);
/// assert_eq!(camera.footprint, FootprintModel::Paper);
/// assert_eq!(PtzCamera::default(), PtzCamera::new(PtzLimits::paper()));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PtzCamera {
    /// State limits; also the ranges of the quality function.
    pub limits: PtzLimits,
    /// Footprint semi-axis model.
    pub footprint: FootprintModel,
    /// How the footprint is eroded by the horizontal uncertainty.
    pub erosion: crate::ErosionMode,
}

impl PtzCamera {
    /// A camera with these limits and the paper's footprint and erosion models.
    pub fn new(limits: PtzLimits) -> Self {
        Self {
            limits,
            footprint: FootprintModel::default(),
            erosion: crate::ErosionMode::default(),
        }
    }

    /// The same camera with another footprint model.
    pub fn with_footprint(self, footprint: FootprintModel) -> Self {
        Self { footprint, ..self }
    }

    /// The same camera with another erosion mode.
    pub fn with_erosion(self, erosion: crate::ErosionMode) -> Self {
        Self { erosion, ..self }
    }
}

/// One PTZ agent's state.
///
/// ```
/// use gvcover_sensing::PtzPose;
/// let pose = PtzPose::from_degrees([0.6, 1.0, 0.5], 90.0, 10.0, 20.0);
/// assert_eq!(pose.q.x, 0.6);
/// assert_eq!(pose.half_fov_rad, 20f64.to_radians());
/// ```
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

impl PtzPose {
    /// A pose from `[x, y, z]` in metres and the pan, tilt and half field of view in degrees, as
    /// a scenario file gives them (`position`, `pan_deg`, `tilt_deg`, `half_fov_deg`). It is not
    /// checked: [`PtzLimits::check`] does that.
    pub fn from_degrees(
        position_m: [f64; 3],
        pan_deg: f64,
        tilt_deg: f64,
        half_fov_deg: f64,
    ) -> Self {
        Self {
            q: Coord {
                x: position_m[0],
                y: position_m[1],
            },
            z_m: position_m[2],
            pan_rad: pan_deg.to_radians(),
            tilt_rad: tilt_deg.to_radians(),
            half_fov_rad: half_fov_deg.to_radians(),
        }
    }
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
///
/// ```
/// use gvcover_sensing::{FootprintModel, PtzPose, footprint_at};
/// // Looking straight down with δ = 20°, the footprint is a disk of radius z tan 20°.
/// let pose = PtzPose::from_degrees([0.0, 0.0, 2.0], 0.0, 0.0, 20.0);
/// let low = footprint_at(&pose, 1.5, FootprintModel::Exact).unwrap();
/// assert!((low.a - 1.5 * 20f64.to_radians().tan()).abs() < 1e-15);
/// assert!((low.b - low.a).abs() < 1e-15);
/// assert!(footprint_at(&pose, 0.0, FootprintModel::Exact).is_err());
/// ```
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
/// (A camera's own range is [`PtzLimits::check`].)
///
/// ```
/// use gvcover_sensing::{PtzPose, check_pose};
/// assert!(check_pose(&PtzPose::from_degrees([0.0, 0.0, 2.0], 0.0, 50.0, 35.0)).is_ok());
/// // Tilted 60° with a 35° half field of view, the far edge looks above the horizon.
/// assert!(check_pose(&PtzPose::from_degrees([0.0, 0.0, 2.0], 0.0, 60.0, 35.0)).is_err());
/// ```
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
