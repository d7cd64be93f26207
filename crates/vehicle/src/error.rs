//! Errors for invalid vehicle, controller, reference or tracker parameters.

use thiserror::Error;

/// A parameter outside the range where the model, the controller or the integrator is defined.
///
/// Every variant names the field; none is raised by a valid configuration while flying.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VehicleError {
    /// A value is NaN or infinite. Remedy: give finite numbers.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// The offending field.
        field: &'static str,
        /// Its value (the first non-finite entry for a vector or matrix).
        value: f64,
    },
    /// A quantity that must be strictly positive is not (mass, a gain, a time step, a cap).
    /// Remedy: give a value above zero.
    #[error("{field} must be positive, got {value}")]
    NonPositive {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A quantity that must be non-negative is negative (gravity, the minimum thrust).
    /// Remedy: give a value of zero or more.
    #[error("{field} must be non-negative, got {value}")]
    Negative {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The inertia matrix is not symmetric positive definite. Remedy: give a symmetric matrix
    /// with positive eigenvalues, in kg·m².
    #[error("inertia_kg_m2 must be symmetric positive definite: {reason}")]
    InertiaNotSpd {
        /// Asymmetric, or which leading minor is not positive.
        reason: &'static str,
    },
    /// The thrust range is empty or cannot hold the vehicle up (`max_thrust_n ≤ mass · g` or
    /// `min_thrust_n ≥ max_thrust_n`). Remedy: raise `max_thrust_n` or lower `min_thrust_n`.
    #[error("thrust range [{min_n}, {max_n}] N cannot hover a weight of {weight_n} N")]
    ThrustCannotHover {
        /// The minimum thrust, newtons.
        min_n: f64,
        /// The maximum thrust, newtons.
        max_n: f64,
        /// `mass · g`, newtons.
        weight_n: f64,
    },
    /// A flight duration is not a whole number of inner steps. Remedy: give a multiple of
    /// `inner_dt_s` (the coverage step `dt` usually is one).
    #[error("duration {duration_s} s is not a whole number of inner steps of {inner_dt_s} s")]
    NotWholeSteps {
        /// The requested duration, seconds.
        duration_s: f64,
        /// The inner step, seconds.
        inner_dt_s: f64,
    },
}

/// `Ok` if `value` is finite, else [`VehicleError::NonFinite`].
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, VehicleError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(VehicleError::NonFinite { field, value })
    }
}

/// `Ok` if `value` is finite and above zero.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, VehicleError> {
    finite(field, value)?;
    if !(value > 0.0) {
        return Err(VehicleError::NonPositive { field, value });
    }
    Ok(value)
}

/// `Ok` if `value` is finite and at least zero.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, VehicleError> {
    finite(field, value)?;
    if !(value >= 0.0) {
        return Err(VehicleError::Negative { field, value });
    }
    Ok(value)
}

/// `Ok` if every entry of `values` is finite.
pub(crate) fn all_finite<'a>(
    field: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), VehicleError> {
    for &value in values {
        finite(field, value)?;
    }
    Ok(())
}
