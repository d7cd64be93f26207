//! The quadrotor's rigid-body equations of motion.
//!
//! World frame `z` up, body frame attached at the centre of mass with the thrust along body `z`:
//!
//! ```text
//! ẋ = v
//! m v̇ = f R e3 − m g e3
//! Ṙ = R Ω^
//! J Ω̇ = M − Ω × J Ω
//! ```
//!
//! `x` position (world), `v` velocity (world), `R` rotation body → world, `Ω` angular velocity
//! (body), `f` collective thrust, `M` body torque, `Ω^` the skew matrix of `Ω` ([`hat`]).
//! Lee, Leok and McClamroch write the same model with `z` down (`m v̇ = m g e3 − f R e3`).

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::params::VehicleParams;

/// The state of one quadrotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Position of the centre of mass in the world frame, metres.
    pub position_m: Vector3<f64>,
    /// Velocity in the world frame, m/s.
    pub velocity_m_s: Vector3<f64>,
    /// Attitude: the rotation from the body frame to the world frame.
    pub rotation: Rotation3<f64>,
    /// Angular velocity in the body frame, rad/s.
    pub angular_velocity_rad_s: Vector3<f64>,
}

impl State {
    /// At rest, level, at `position_m`.
    pub fn at_rest(position_m: Vector3<f64>) -> Self {
        Self {
            position_m,
            velocity_m_s: Vector3::zeros(),
            rotation: Rotation3::identity(),
            angular_velocity_rad_s: Vector3::zeros(),
        }
    }

    /// The angular momentum about the centre of mass in the world frame, `R J Ω`, kg·m²/s;
    /// conserved when no torque acts.
    pub fn angular_momentum_world(&self, params: &VehicleParams) -> Vector3<f64> {
        self.rotation * (params.inertia_kg_m2 * self.angular_velocity_rad_s)
    }

    /// The rotational kinetic energy `½ Ωᵀ J Ω`, joules.
    pub fn rotational_energy_j(&self, params: &VehicleParams) -> f64 {
        0.5 * self
            .angular_velocity_rad_s
            .dot(&(params.inertia_kg_m2 * self.angular_velocity_rad_s))
    }

    /// True if every component is finite.
    pub fn is_finite(&self) -> bool {
        self.position_m.iter().all(|c| c.is_finite())
            && self.velocity_m_s.iter().all(|c| c.is_finite())
            && self.rotation.matrix().iter().all(|c| c.is_finite())
            && self.angular_velocity_rad_s.iter().all(|c| c.is_finite())
    }
}

/// The actuator inputs: collective thrust and body torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// Collective thrust `f` along the body `z` axis, newtons.
    pub thrust_n: f64,
    /// Body torque `M`, N·m.
    pub torque_n_m: Vector3<f64>,
}

impl Input {
    /// No thrust, no torque.
    pub fn zero() -> Self {
        Self {
            thrust_n: 0.0,
            torque_n_m: Vector3::zeros(),
        }
    }

    /// The input clamped to the vehicle's thrust and torque limits.
    pub fn saturated(&self, params: &VehicleParams) -> Self {
        let thrust_n = self
            .thrust_n
            .clamp(params.min_thrust_n, params.max_thrust_n);
        let torque_n_m = match &params.max_torque_n_m {
            Some(limit) => self.torque_n_m.zip_map(limit, |m, l| m.clamp(-l, l)),
            None => self.torque_n_m,
        };
        Self {
            thrust_n,
            torque_n_m,
        }
    }
}

/// The time derivative of a [`State`], with `Ṙ` as a plain matrix (it is tangent to SO(3), not
/// a rotation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateRates {
    /// `ẋ = v`, m/s.
    pub velocity_m_s: Vector3<f64>,
    /// `v̇`, m/s².
    pub acceleration_m_s2: Vector3<f64>,
    /// `Ṙ = R Ω^`, 1/s.
    pub rotation_rate: Matrix3<f64>,
    /// `Ω̇`, rad/s².
    pub angular_acceleration_rad_s2: Vector3<f64>,
}

/// The equations of motion at `state` under `input` (taken as given: saturate it first with
/// [`Input::saturated`] if the limits should apply).
pub fn rates(params: &VehicleParams, state: &State, input: &Input) -> StateRates {
    rates_raw(
        params,
        state.rotation.matrix(),
        &state.velocity_m_s,
        &state.angular_velocity_rad_s,
        input,
        &inertia_inverse(params),
    )
}

/// `J⁻¹`; the identity for a (rejected) singular inertia, which [`VehicleParams::validate`]
/// rules out.
pub(crate) fn inertia_inverse(params: &VehicleParams) -> Matrix3<f64> {
    params
        .inertia_kg_m2
        .try_inverse()
        .unwrap_or_else(Matrix3::identity)
}

/// [`rates`] on an unnormalised rotation matrix (the intermediate stages of a Runge-Kutta step)
/// with `J⁻¹` precomputed.
pub(crate) fn rates_raw(
    params: &VehicleParams,
    rotation: &Matrix3<f64>,
    velocity_m_s: &Vector3<f64>,
    angular_velocity_rad_s: &Vector3<f64>,
    input: &Input,
    inertia_inv: &Matrix3<f64>,
) -> StateRates {
    let e3 = Vector3::z();
    let thrust_axis = rotation.column(2).into_owned();
    let acceleration_m_s2 =
        thrust_axis * (input.thrust_n / params.mass_kg) - e3 * params.gravity_m_s2;
    let w = angular_velocity_rad_s;
    let jw = params.inertia_kg_m2 * w;
    StateRates {
        velocity_m_s: *velocity_m_s,
        acceleration_m_s2,
        rotation_rate: rotation * hat(w),
        angular_acceleration_rad_s2: inertia_inv * (input.torque_n_m - w.cross(&jw)),
    }
}

/// The skew-symmetric matrix `a^` with `a^ b = a × b`.
pub fn hat(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The inverse of [`hat`] on the skew-symmetric part: `(A)^∨ = ½ (a32 − a23, a13 − a31,
/// a21 − a12)`, exact for a skew-symmetric `A`.
pub fn vee(a: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        a[(2, 1)] - a[(1, 2)],
        a[(0, 2)] - a[(2, 0)],
        a[(1, 0)] - a[(0, 1)],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hat_is_the_cross_product_and_vee_inverts_it() {
        let a = Vector3::new(0.3, -1.2, 2.0);
        let b = Vector3::new(-0.7, 0.4, 1.1);
        assert!((hat(&a) * b - a.cross(&b)).norm() < 1e-15);
        assert_eq!(vee(&hat(&a)), a);
    }

    #[test]
    fn hover_thrust_balances_gravity() {
        let p = VehicleParams::crazyflie();
        let s = State::at_rest(Vector3::new(1.0, 2.0, 3.0));
        let r = rates(
            &p,
            &s,
            &Input {
                thrust_n: p.weight_n(),
                torque_n_m: Vector3::zeros(),
            },
        );
        assert!(r.acceleration_m_s2.norm() < 1e-14);
        assert_eq!(r.angular_acceleration_rad_s2, Vector3::zeros());
    }

    #[test]
    fn free_fall_without_thrust() {
        let p = VehicleParams::crazyflie();
        let r = rates(&p, &State::at_rest(Vector3::zeros()), &Input::zero());
        assert_eq!(r.acceleration_m_s2, Vector3::new(0.0, 0.0, -9.81));
    }
}
