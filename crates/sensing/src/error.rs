//! Errors for invalid sensor states.

use thiserror::Error;

/// A sensor state outside the domain where the model is defined.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensingError {
    /// A state variable is NaN or infinite. Remedy: give finite numbers.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// The offending variable.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The altitude is not positive. Remedy: fly above the ground (`z > 0`).
    #[error("altitude must be positive, got {z_m} m")]
    NonPositiveAltitude {
        /// The altitude, metres.
        z_m: f64,
    },
    /// `|h| + δ ≥ 90°`: the field of view reaches the horizon and the footprint is unbounded.
    /// Remedy: reduce the tilt or the half field of view.
    #[error(
        "tilt {tilt_deg}° plus half field of view {half_fov_deg}° reaches the horizon (|h| + δ must be below 90°)"
    )]
    BeyondHorizon {
        /// Tilt, degrees.
        tilt_deg: f64,
        /// Half field of view, degrees.
        half_fov_deg: f64,
    },
    /// The half field of view is not in `(0°, 90°)`. Remedy: give an angle strictly between.
    #[error("half field of view must lie strictly between 0° and 90°, got {half_fov_deg}°")]
    HalfFovOutOfRange {
        /// Half field of view, degrees.
        half_fov_deg: f64,
    },
    /// A radius or uncertainty is negative. Remedy: give a non-negative length.
    #[error("{field} must be non-negative, got {value} m")]
    NegativeLength {
        /// The offending quantity.
        field: &'static str,
        /// Its value, metres.
        value: f64,
    },
    /// A state variable lies outside the camera's limits ([`crate::PtzLimits`]); the quality
    /// function is defined only within them. Remedy: bring the state inside the limits, or widen
    /// the limits.
    #[error("{field} = {value} {unit}: must lie in [{min}, {max}] {unit} ({limit})")]
    OutsideLimits {
        /// The offending variable (`"altitude"`, `"tilt"`, `"half field of view"`).
        field: &'static str,
        /// Its value, in `unit`.
        value: f64,
        /// The lowest allowed value, in `unit`.
        min: f64,
        /// The highest allowed value, in `unit`.
        max: f64,
        /// `"m"` or `"°"`.
        unit: &'static str,
        /// The limit it breaks, named as in a scenario file (`altitude_range`, `tilt_max_deg`,
        /// `half_fov_range_deg`).
        limit: &'static str,
    },
    /// A limit range is empty or inverted (`min ≥ max`). Remedy: give `min < max`.
    #[error("{field}: the lower limit {min} must be below the upper limit {max}")]
    EmptyRange {
        /// Which range.
        field: &'static str,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
}
