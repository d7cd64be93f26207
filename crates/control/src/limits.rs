//! Physical limits of one step and the scale-free form of the gains (docs/model.md, "Gains that
//! work at every scale" and "Physical limits of a step").
//!
//! **Limits.** A step of the stepper moves each agent by `dt · K ⊙ v`. [`MotionLimits`] caps that
//! displacement per step by what a vehicle can fly in `dt`: the horizontal displacement to
//! `v_h · dt` (its direction kept), the climb to `v_climb · dt`, the descent to `v_descent · dt`,
//! and the pan, tilt and half field of view changes to their rates times `dt`. The state limits of
//! the stepper (altitude, tilt, zoom ranges) apply after these. An unlimited component is
//! `f64::INFINITY` (the default).
//!
//! **Scale-free gains.** With `H = ∫ f φ`, scaling the scene by `L` (region, positions,
//! altitudes, uncertainties; `φ` by `L⁻²` if it is a probability density, unchanged if uniform)
//! scales `∂H/∂x` like `M / L` and `∂H/∂(angle)` like `M`, where `M = ∫_Ω φ`. The gains
//! [`region_gains`] makes of the relative gains `k`,
//!
//! - `K_xy = k_xy · D² / M`, `K_z = k_z · D² / M` (lengths),
//! - `K_θ = k_θ / M`, `K_h = k_h / M`, `K_δ = k_δ / M` (angles),
//!
//! with `D` the region's extent (the diagonal of its bounding box), make the motion scale with
//! `L`: positions move like `L`, angles like `1`, so a scene scaled by `L` follows the same
//! trajectory scaled, in the same number of steps.

use gvcover_geometry::Coord;

use crate::{ControlError, Gains};

/// Per-step caps on the motion, in SI units and radians per second (module docs).
///
/// ```
/// use gvcover_control::MotionLimits;
/// use gvcover_control::prelude::Coord;
/// let limits = MotionLimits { horizontal_speed_m_s: 2.0, climb_m_s: 1.0, descent_m_s: 0.5, ..MotionLimits::UNLIMITED };
/// assert!(limits.check().is_ok());
/// // 5 m asked in 0.5 s at most 2 m/s: 1 m, in the same direction.
/// let d = limits.horizontal(Coord { x: 3.0, y: 4.0 }, 0.5);
/// assert!((d.x - 0.6).abs() < 1e-15 && (d.y - 0.8).abs() < 1e-15);
/// assert_eq!(limits.vertical(5.0, 0.5), 0.5);
/// assert_eq!(limits.vertical(-5.0, 0.5), -0.25);
/// assert_eq!(limits.pan(3.0, 0.5), 3.0); // unlimited
/// // A zero (or NaN) limit is refused; "no limit" is infinity.
/// assert!(MotionLimits { climb_m_s: 0.0, ..limits }.check().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// The largest horizontal speed, m/s.
    pub horizontal_speed_m_s: f64,
    /// The largest climb rate, m/s (PTZ only).
    pub climb_m_s: f64,
    /// The largest descent rate, m/s (PTZ only).
    pub descent_m_s: f64,
    /// The largest pan rate, rad/s (PTZ only).
    pub pan_rate_rad_s: f64,
    /// The largest tilt rate, rad/s (PTZ only).
    pub tilt_rate_rad_s: f64,
    /// The largest rate of change of the half field of view, rad/s (PTZ only).
    pub zoom_rate_rad_s: f64,
}

impl Default for MotionLimits {
    /// No limit on anything.
    fn default() -> Self {
        Self::UNLIMITED
    }
}

impl MotionLimits {
    /// No limit on anything.
    pub const UNLIMITED: MotionLimits = MotionLimits {
        horizontal_speed_m_s: f64::INFINITY,
        climb_m_s: f64::INFINITY,
        descent_m_s: f64::INFINITY,
        pan_rate_rad_s: f64::INFINITY,
        tilt_rate_rad_s: f64::INFINITY,
        zoom_rate_rad_s: f64::INFINITY,
    };

    /// The limits with their names, in declaration order.
    pub fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("horizontal_speed", self.horizontal_speed_m_s),
            ("climb", self.climb_m_s),
            ("descent", self.descent_m_s),
            ("pan_rate", self.pan_rate_rad_s),
            ("tilt_rate", self.tilt_rate_rad_s),
            ("zoom_rate", self.zoom_rate_rad_s),
        ]
    }

    /// Errors unless every limit is positive (`f64::INFINITY` for none); NaN is refused.
    pub fn check(&self) -> Result<(), ControlError> {
        for (field, value) in self.named() {
            if !(value > 0.0) {
                return Err(ControlError::InvalidLimit { field, value });
            }
        }
        Ok(())
    }

    /// The horizontal displacement `d` capped to `horizontal_speed · dt`, its direction kept.
    pub fn horizontal(&self, d: Coord<f64>, dt_s: f64) -> Coord<f64> {
        let cap = self.horizontal_speed_m_s * dt_s;
        let n = d.x.hypot(d.y);
        if n > cap && n.is_finite() {
            let s = cap / n;
            Coord {
                x: d.x * s,
                y: d.y * s,
            }
        } else {
            d
        }
    }

    /// The altitude change `dz` limited to `[−descent · dt, climb · dt]`.
    pub fn vertical(&self, dz: f64, dt_s: f64) -> f64 {
        symmetric_cap(dz, self.descent_m_s * dt_s, self.climb_m_s * dt_s)
    }

    /// The pan change limited to `±pan_rate · dt`.
    pub fn pan(&self, d: f64, dt_s: f64) -> f64 {
        let c = self.pan_rate_rad_s * dt_s;
        symmetric_cap(d, c, c)
    }

    /// The tilt change limited to `±tilt_rate · dt`.
    pub fn tilt(&self, d: f64, dt_s: f64) -> f64 {
        let c = self.tilt_rate_rad_s * dt_s;
        symmetric_cap(d, c, c)
    }

    /// The half-field-of-view change limited to `±zoom_rate · dt`.
    pub fn zoom(&self, d: f64, dt_s: f64) -> f64 {
        let c = self.zoom_rate_rad_s * dt_s;
        symmetric_cap(d, c, c)
    }
}

/// `d` limited to `[−down, up]` (NaN stays NaN).
fn symmetric_cap(d: f64, down: f64, up: f64) -> f64 {
    if d > up {
        up
    } else if d < -down {
        -down
    } else {
        d
    }
}

/// The absolute gains for relative gains `relative` over a region of extent `extent_m` and
/// density mass `mass = ∫_Ω φ` (module docs): lengths times `D²/M`, angles times `1/M`.
///
/// Errors when the extent or the mass is not finite and positive.
///
/// ```
/// use gvcover_control::{Gains, region_gains};
/// let k = Gains { xy: 1.0, z: 1.0, pan: 1.0, tilt: 1.0, zoom: 1.0 };
/// let g = region_gains(k, 2.0, 4.0).unwrap();
/// assert_eq!((g.xy, g.z, g.pan), (1.0, 1.0, 0.25));
/// ```
pub fn region_gains(relative: Gains, extent_m: f64, mass: f64) -> Result<Gains, ControlError> {
    if !(extent_m > 0.0 && extent_m.is_finite() && mass > 0.0 && mass.is_finite()) {
        return Err(ControlError::InvalidScale { extent_m, mass });
    }
    let length = extent_m * extent_m / mass;
    let angle = 1.0 / mass;
    Ok(Gains {
        xy: relative.xy * length,
        z: relative.z * length,
        pan: relative.pan * angle,
        tilt: relative.tilt * angle,
        zoom: relative.zoom * angle,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horizontal_cap_keeps_direction() {
        let l = MotionLimits {
            horizontal_speed_m_s: 5.0,
            ..MotionLimits::UNLIMITED
        };
        let d = l.horizontal(Coord { x: 30.0, y: 40.0 }, 0.2);
        assert!((d.x - 0.6).abs() < 1e-15 && (d.y - 0.8).abs() < 1e-15);
        let small = l.horizontal(Coord { x: 0.3, y: 0.4 }, 0.2);
        assert_eq!(small, Coord { x: 0.3, y: 0.4 });
    }

    #[test]
    fn climb_and_descent_differ() {
        let l = MotionLimits {
            climb_m_s: 2.0,
            descent_m_s: 1.0,
            ..MotionLimits::UNLIMITED
        };
        assert_eq!(l.vertical(10.0, 0.5), 1.0);
        assert_eq!(l.vertical(-10.0, 0.5), -0.5);
        assert_eq!(l.vertical(0.1, 0.5), 0.1);
    }

    #[test]
    fn non_positive_limit_is_refused() {
        let l = MotionLimits {
            pan_rate_rad_s: 0.0,
            ..MotionLimits::UNLIMITED
        };
        assert!(matches!(
            l.check(),
            Err(ControlError::InvalidLimit {
                field: "pan_rate",
                ..
            })
        ));
        assert!(MotionLimits::UNLIMITED.check().is_ok());
    }
}
