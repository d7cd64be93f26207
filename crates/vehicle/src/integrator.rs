//! The fixed-step classical Runge-Kutta (RK4) integrator of the full state.
//!
//! The input is held constant over the step (zero-order hold, as a digital controller applies
//! it). The rotation is integrated as a 3×3 matrix in `ℝ⁹` (`Ṙ = R Ω^`) and projected back onto
//! SO(3) after the step by the polar decomposition, computed by Newton-Schulz iterations
//! `R ← ½ R (3I − RᵀR)`: each squares the distance from orthonormality, so
//! [`POLAR_ITERATIONS`] of them take the `O(dt⁵)` drift of one step down to rounding.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::dynamics::{Input, State, StateRates, inertia_inverse, rates_raw};
use crate::params::VehicleParams;

/// Newton-Schulz iterations of the polar projection after each step.
pub const POLAR_ITERATIONS: usize = 2;

/// One RK4 step of `dt_s` seconds from `state` with `input` held constant.
///
/// `input` is applied as given; saturate it first ([`Input::saturated`]) for the actuator
/// limits. The returned rotation is orthonormal to rounding.
pub fn rk4_step(params: &VehicleParams, state: &State, input: &Input, dt_s: f64) -> State {
    let j_inv = inertia_inverse(params);
    let x0 = state.position_m;
    let v0 = state.velocity_m_s;
    let r0 = *state.rotation.matrix();
    let w0 = state.angular_velocity_rad_s;
    let f = |r: &Matrix3<f64>, v: &Vector3<f64>, w: &Vector3<f64>| -> StateRates {
        rates_raw(params, r, v, w, input, &j_inv)
    };

    let k1 = f(&r0, &v0, &w0);
    let h = 0.5 * dt_s;
    let k2 = f(
        &(r0 + k1.rotation_rate * h),
        &(v0 + k1.acceleration_m_s2 * h),
        &(w0 + k1.angular_acceleration_rad_s2 * h),
    );
    let k3 = f(
        &(r0 + k2.rotation_rate * h),
        &(v0 + k2.acceleration_m_s2 * h),
        &(w0 + k2.angular_acceleration_rad_s2 * h),
    );
    let k4 = f(
        &(r0 + k3.rotation_rate * dt_s),
        &(v0 + k3.acceleration_m_s2 * dt_s),
        &(w0 + k3.angular_acceleration_rad_s2 * dt_s),
    );

    let s = dt_s / 6.0;
    let position_m =
        x0 + (k1.velocity_m_s + 2.0 * (k2.velocity_m_s + k3.velocity_m_s) + k4.velocity_m_s) * s;
    let velocity_m_s = v0
        + (k1.acceleration_m_s2
            + 2.0 * (k2.acceleration_m_s2 + k3.acceleration_m_s2)
            + k4.acceleration_m_s2)
            * s;
    let rotation = r0
        + (k1.rotation_rate + 2.0 * (k2.rotation_rate + k3.rotation_rate) + k4.rotation_rate) * s;
    let angular_velocity_rad_s = w0
        + (k1.angular_acceleration_rad_s2
            + 2.0 * (k2.angular_acceleration_rad_s2 + k3.angular_acceleration_rad_s2)
            + k4.angular_acceleration_rad_s2)
            * s;
    State {
        position_m,
        velocity_m_s,
        rotation: project_to_so3(rotation),
        angular_velocity_rad_s,
    }
}

/// The orthonormal polar factor of a matrix near SO(3), by [`POLAR_ITERATIONS`] Newton-Schulz
/// iterations (quadratically convergent while `‖RᵀR − I‖ < 1`, which one RK4 step of a tracked
/// vehicle keeps near `1e-12`).
pub fn project_to_so3(mut r: Matrix3<f64>) -> Rotation3<f64> {
    let three = Matrix3::identity() * 3.0;
    for _ in 0..POLAR_ITERATIONS {
        r = 0.5 * r * (three - r.transpose() * r);
    }
    Rotation3::from_matrix_unchecked(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_restores_orthonormality() {
        let r = *Rotation3::from_euler_angles(0.3, -0.2, 1.0).matrix();
        let perturbed = r
            * (Matrix3::identity()
                + Matrix3::new(1e-6, 2e-6, 0.0, 0.0, -1e-6, 3e-6, 0.0, 0.0, 2e-6));
        let q = project_to_so3(perturbed);
        let defect = (q.matrix().transpose() * q.matrix() - Matrix3::identity()).amax();
        assert!(defect < 1e-15, "{defect}");
        assert!((q.matrix() - r).amax() < 1e-5);
    }

    #[test]
    fn constant_rate_spin_matches_the_exponential() {
        // No torque, isotropic inertia: Ω stays constant and R(t) = exp(t Ω^).
        let mut p = VehicleParams::crazyflie();
        p.gravity_m_s2 = 0.0;
        p.inertia_kg_m2 = Matrix3::identity() * 1e-5;
        let w = Vector3::new(0.5, -1.0, 2.0);
        let mut s = State::at_rest(Vector3::zeros());
        s.angular_velocity_rad_s = w;
        let dt = 0.002;
        for _ in 0..500 {
            s = rk4_step(&p, &s, &Input::zero(), dt);
        }
        let exact = Rotation3::new(w * 1.0);
        let err = (s.rotation.matrix() - exact.matrix()).amax();
        assert!(err < 1e-10, "{err}");
    }
}
