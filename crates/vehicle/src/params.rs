//! The physical parameters of a quadrotor: mass, inertia, gravity and actuator limits.

use nalgebra::{Matrix3, Vector3};

use crate::error::{VehicleError, all_finite, non_negative, positive};

/// Relative asymmetry `|J − Jᵀ|_max / |J|_max` accepted in an inertia matrix (rounding in a
/// hand-typed matrix), above which it is rejected as not symmetric.
pub const INERTIA_SYMMETRY_TOLERANCE: f64 = 1e-9;

/// A quadrotor as a rigid body with a collective thrust along its body `z` axis and a body
/// torque.
///
/// Convention: the world frame is `x`, `y` horizontal and `z` **up**; the thrust pushes along
/// the body `z` axis `R e3`; gravity pulls along `−e3`.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParams {
    /// Mass `m`, kilograms.
    pub mass_kg: f64,
    /// Inertia `J` about the centre of mass in the body frame, kg·m²; symmetric positive
    /// definite.
    pub inertia_kg_m2: Matrix3<f64>,
    /// Gravitational acceleration `g`, m/s² (zero for a free rigid body).
    pub gravity_m_s2: f64,
    /// Smallest collective thrust the rotors give, newtons (they cannot pull).
    pub min_thrust_n: f64,
    /// Largest collective thrust, newtons; must exceed the weight `m g`.
    pub max_thrust_n: f64,
    /// Largest magnitude of each body torque component, N·m, or `None` for unlimited torque.
    pub max_torque_n_m: Option<Vector3<f64>>,
}

impl VehicleParams {
    /// The Crazyflie 2.0 nano-quadrotor.
    ///
    /// - mass 0.027 kg and inertia `diag(1.4e-5, 1.4e-5, 2.17e-5)` kg·m²: B. Landry, *Planning
    ///   and control for quadrotor flight through cluttered environments*, MSc thesis, MIT, 2015,
    ///   from the identification in J. Förster, *System identification of the Crazyflie 2.0
    ///   nano quadrocopter*, BSc thesis, ETH Zürich, 2015;
    /// - maximum thrust 0.57 N: four rotors of about 14.5 g-force each at full throttle
    ///   (Bitcraze's thrust measurements), about 2.1 times the weight; an approximate figure;
    /// - torque unlimited: the tracked references stay far below the rotors' differential
    ///   thrust, and a limit would need the arm length and the rotor mixing, which this rigid-body
    ///   model leaves out.
    ///
    /// ```
    /// let p = gvcover_vehicle::VehicleParams::crazyflie();
    /// assert!(p.max_thrust_n > 2.0 * p.mass_kg * p.gravity_m_s2);
    /// ```
    pub fn crazyflie() -> Self {
        Self {
            mass_kg: 0.027,
            inertia_kg_m2: Matrix3::from_diagonal(&Vector3::new(1.4e-5, 1.4e-5, 2.17e-5)),
            gravity_m_s2: 9.81,
            min_thrust_n: 0.0,
            max_thrust_n: 0.57,
            max_torque_n_m: None,
        }
    }

    /// The weight `m g`, newtons.
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2
    }

    /// Checks every field: finite, positive mass, symmetric positive definite inertia,
    /// non-negative gravity, a thrust range that can hover, positive torque limits.
    pub fn validate(&self) -> Result<(), VehicleError> {
        positive("mass_kg", self.mass_kg)?;
        all_finite("inertia_kg_m2", self.inertia_kg_m2.iter())?;
        check_spd(&self.inertia_kg_m2)?;
        non_negative("gravity_m_s2", self.gravity_m_s2)?;
        non_negative("min_thrust_n", self.min_thrust_n)?;
        positive("max_thrust_n", self.max_thrust_n)?;
        let weight_n = self.weight_n();
        let hovers = self.max_thrust_n > weight_n && self.min_thrust_n <= weight_n;
        if !hovers || !(self.min_thrust_n < self.max_thrust_n) {
            return Err(VehicleError::ThrustCannotHover {
                min_n: self.min_thrust_n,
                max_n: self.max_thrust_n,
                weight_n,
            });
        }
        if let Some(limit) = &self.max_torque_n_m {
            for &l in limit.iter() {
                positive("max_torque_n_m", l)?;
            }
        }
        Ok(())
    }
}

impl Default for VehicleParams {
    /// [`VehicleParams::crazyflie`].
    fn default() -> Self {
        Self::crazyflie()
    }
}

/// Symmetric (to [`INERTIA_SYMMETRY_TOLERANCE`]) with positive leading principal minors
/// (Sylvester's criterion).
fn check_spd(j: &Matrix3<f64>) -> Result<(), VehicleError> {
    let scale = j.amax();
    if !(scale > 0.0) {
        return Err(VehicleError::InertiaNotSpd {
            reason: "the matrix is zero",
        });
    }
    if (j - j.transpose()).amax() > INERTIA_SYMMETRY_TOLERANCE * scale {
        return Err(VehicleError::InertiaNotSpd {
            reason: "not symmetric",
        });
    }
    let m1 = j[(0, 0)];
    let m2 = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)];
    let m3 = j.determinant();
    if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
        return Err(VehicleError::InertiaNotSpd {
            reason: "a leading principal minor is not positive",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crazyflie_is_valid() {
        assert_eq!(VehicleParams::crazyflie().validate(), Ok(()));
    }

    #[test]
    fn indefinite_inertia_is_rejected() {
        let mut p = VehicleParams::crazyflie();
        p.inertia_kg_m2[(2, 2)] = -1e-5;
        assert!(matches!(
            p.validate(),
            Err(VehicleError::InertiaNotSpd { .. })
        ));
    }

    #[test]
    fn asymmetric_inertia_is_rejected() {
        let mut p = VehicleParams::crazyflie();
        p.inertia_kg_m2[(0, 1)] = 1e-6;
        assert_eq!(
            p.validate(),
            Err(VehicleError::InertiaNotSpd {
                reason: "not symmetric"
            })
        );
    }

    #[test]
    fn thrust_below_weight_is_rejected() {
        let mut p = VehicleParams::crazyflie();
        p.max_thrust_n = 0.2;
        assert!(matches!(
            p.validate(),
            Err(VehicleError::ThrustCannotHover { .. })
        ));
    }
}
