//! The geometric tracking controller on SE(3) of T. Lee, M. Leok and N. H. McClamroch,
//! "Geometric tracking control of a quadrotor UAV on SE(3)", 49th IEEE CDC, 2010.
//!
//! Written for this crate's `z`-up world frame (the paper's is `z` down, which flips the signs
//! of gravity and thrust but nothing else):
//!
//! ```text
//! e_x = x − x_d,  e_v = v − ẋ_d
//! F_d = −k_x e_x − k_v e_v + m g e3 + m ẍ_d           (desired thrust vector)
//! f   = F_d · R e3                                     (clamped to the thrust range)
//! b3d = F_d / |F_d|,  b2d = b3d × b1d / |b3d × b1d|,  R_d = [b2d × b3d, b2d, b3d]
//! e_R = ½ (R_dᵀ R − Rᵀ R_d)^∨,  e_Ω = Ω − Rᵀ R_d Ω_d
//! M   = −k_R e_R − k_Ω e_Ω + Ω × J Ω − J (Ω^ Rᵀ R_d Ω_d − Rᵀ R_d Ω̇_d)
//! ```
//!
//! with `b1d = (cos ψ_d, sin ψ_d, 0)` for a constant heading `ψ_d`.
//!
//! **Feed-forward `Ω_d`, `Ω̇_d`.** They are computed analytically, not by finite differences:
//! `R_d` is a function of `F_d`, so `Ṙ_d` and `R̈_d` follow from `Ḟ_d` and `F̈_d` by
//! differentiating the normalisations. `Ḟ_d = −k_x e_v − k_v ė_v + m x⃛_d` is exact, with the
//! vehicle's acceleration `v̇ = f R e3 / m − g e3` under the thrust being commanded. In
//! `F̈_d = −k_x ė_v − k_v ë_v + m x⁗_d` the term `k_v ë_v` needs the vehicle's jerk (the
//! derivative of the thrust), which is not in the state: it is left out. Then
//! `Ω_d = (R_dᵀ Ṙ_d)^∨` and `Ω̇_d = (R_dᵀ R̈_d − Ω_d^ Ω_d^)^∨`.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::dynamics::{Input, State, hat, vee};
use crate::error::{VehicleError, positive};
use crate::params::VehicleParams;
use crate::reference::ReferencePoint;

/// Below this fraction of the weight the desired thrust vector `F_d` has no usable direction
/// (a commanded free fall): the controller keeps the current thrust axis as `b3d`. Likewise a
/// `|b3d × b1d|` below it (the thrust axis along the heading) takes the current body `x` axis
/// as the heading.
pub const DEGENERATE_DIRECTION: f64 = 1e-6;

/// The four gains of the controller: `k_x`, `k_v`, `k_R`, `k_Ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingGains {
    /// Position gain `k_x`, N/m.
    pub position: f64,
    /// Velocity gain `k_v`, N·s/m.
    pub velocity: f64,
    /// Attitude gain `k_R`, N·m (per unit of `e_R`, which is `sin θ` for a tilt `θ`).
    pub attitude: f64,
    /// Angular-rate gain `k_Ω`, N·m·s/rad.
    pub angular_rate: f64,
}

/// Natural frequency of the position loop, rad/s (Lee et al.'s `k_x = 16 m`).
pub const POSITION_NATURAL_FREQUENCY_RAD_S: f64 = 4.0;
/// Damping ratio of the position loop (Lee et al.'s `k_v = 5.6 m`).
pub const POSITION_DAMPING: f64 = 0.7;
/// Natural frequency of the roll and pitch loops, rad/s: ten times the position loop, so the
/// attitude settles well inside one position time constant.
pub const ATTITUDE_NATURAL_FREQUENCY_RAD_S: f64 = 40.0;
/// Damping ratio of the roll and pitch loops.
pub const ATTITUDE_DAMPING: f64 = 0.9;

impl TrackingGains {
    /// Gains scaled to a vehicle: the linearised loops `m ë = −k_x e − k_v ė` and
    /// `J θ̈ = −k_R θ − k_Ω θ̇` get [`POSITION_NATURAL_FREQUENCY_RAD_S`] and
    /// [`POSITION_DAMPING`], [`ATTITUDE_NATURAL_FREQUENCY_RAD_S`] and [`ATTITUDE_DAMPING`],
    /// with `J` the larger of the roll and pitch moments (the yaw loop, with its larger moment,
    /// is slower and still well damped for a Crazyflie-like inertia).
    ///
    /// For Lee et al.'s mass of 4.34 kg this is their `k_x = 16 m`, `k_v = 5.6 m`.
    pub fn for_vehicle(params: &VehicleParams) -> Self {
        let m = params.mass_kg;
        let j = params.inertia_kg_m2[(0, 0)].max(params.inertia_kg_m2[(1, 1)]);
        let wx = POSITION_NATURAL_FREQUENCY_RAD_S;
        let wr = ATTITUDE_NATURAL_FREQUENCY_RAD_S;
        Self {
            position: m * wx * wx,
            velocity: 2.0 * POSITION_DAMPING * wx * m,
            attitude: j * wr * wr,
            angular_rate: 2.0 * ATTITUDE_DAMPING * wr * j,
        }
    }

    /// Checks that every gain is positive and finite.
    pub fn validate(&self) -> Result<(), VehicleError> {
        positive("gains.position", self.position)?;
        positive("gains.velocity", self.velocity)?;
        positive("gains.attitude", self.attitude)?;
        positive("gains.angular_rate", self.angular_rate)?;
        Ok(())
    }
}

impl Default for TrackingGains {
    /// [`TrackingGains::for_vehicle`] of the default vehicle (the Crazyflie 2.0).
    fn default() -> Self {
        Self::for_vehicle(&VehicleParams::default())
    }
}

/// What the controller computed at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// The input to apply, already clamped to the vehicle's limits.
    pub input: Input,
    /// `e_x = x − x_d`, metres.
    pub position_error_m: Vector3<f64>,
    /// `e_v = v − ẋ_d`, m/s.
    pub velocity_error_m_s: Vector3<f64>,
    /// `e_R`.
    pub attitude_error: Vector3<f64>,
    /// `e_Ω`, rad/s.
    pub angular_rate_error_rad_s: Vector3<f64>,
    /// The desired attitude `R_d`.
    pub desired_rotation: Rotation3<f64>,
    /// The desired angular velocity `Ω_d` (body frame of `R_d`), rad/s.
    pub desired_angular_velocity_rad_s: Vector3<f64>,
}

/// The geometric controller's input for `state` to follow `reference` with heading
/// `heading_rad` (held constant).
pub fn geometric_control(
    params: &VehicleParams,
    gains: &TrackingGains,
    state: &State,
    reference: &ReferencePoint,
    heading_rad: f64,
) -> ControlOutput {
    let m = params.mass_kg;
    let e3 = Vector3::z();
    let r = state.rotation.matrix();
    let w = state.angular_velocity_rad_s;

    let e_x = state.position_m - reference.position_m;
    let e_v = state.velocity_m_s - reference.velocity_m_s;
    let force = -gains.position * e_x - gains.velocity * e_v
        + e3 * (m * params.gravity_m_s2)
        + reference.acceleration_m_s2 * m;
    let b3 = r.column(2).into_owned();
    let thrust_n = force
        .dot(&b3)
        .clamp(params.min_thrust_n, params.max_thrust_n);
    let acceleration_m_s2 = b3 * (thrust_n / m) - e3 * params.gravity_m_s2;
    let de_v = acceleration_m_s2 - reference.acceleration_m_s2;
    let d_force = -gains.position * e_v - gains.velocity * de_v + reference.jerk_m_s3 * m;
    let dd_force = -gains.position * de_v + reference.snap_m_s4 * m;

    let scale = DEGENERATE_DIRECTION * m * params.gravity_m_s2.max(1.0);
    let (b3d, db3d, ddb3d) = if force.norm() > scale {
        unit_with_derivatives(&force, &d_force, &dd_force)
    } else {
        (b3, Vector3::zeros(), Vector3::zeros())
    };
    let b1_heading = Vector3::new(heading_rad.cos(), heading_rad.sin(), 0.0);
    let c = b3d.cross(&b1_heading);
    let (b2d, db2d, ddb2d) = if c.norm() > DEGENERATE_DIRECTION {
        unit_with_derivatives(&c, &db3d.cross(&b1_heading), &ddb3d.cross(&b1_heading))
    } else {
        let c = b3d.cross(&r.column(0).into_owned());
        if c.norm() > DEGENERATE_DIRECTION {
            (c.normalize(), Vector3::zeros(), Vector3::zeros())
        } else {
            (r.column(1).into_owned(), Vector3::zeros(), Vector3::zeros())
        }
    };
    let b1d = b2d.cross(&b3d);
    let db1d = db2d.cross(&b3d) + b2d.cross(&db3d);
    let ddb1d = ddb2d.cross(&b3d) + 2.0 * db2d.cross(&db3d) + b2d.cross(&ddb3d);
    let rd = Matrix3::from_columns(&[b1d, b2d, b3d]);
    let d_rd = Matrix3::from_columns(&[db1d, db2d, db3d]);
    let dd_rd = Matrix3::from_columns(&[ddb1d, ddb2d, ddb3d]);
    let rd_t = rd.transpose();
    let w_d = vee(&(rd_t * d_rd));
    let w_d_hat = hat(&w_d);
    let dw_d = vee(&(rd_t * dd_rd - w_d_hat * w_d_hat));

    let rt_rd = r.transpose() * rd;
    let e_r = 0.5 * vee(&(rd_t * r - rt_rd));
    let w_d_body = rt_rd * w_d;
    let e_w = w - w_d_body;
    let j = &params.inertia_kg_m2;
    let torque_n_m = -gains.attitude * e_r - gains.angular_rate * e_w + w.cross(&(j * w))
        - j * (hat(&w) * w_d_body - rt_rd * dw_d);

    ControlOutput {
        input: Input {
            thrust_n,
            torque_n_m,
        }
        .saturated(params),
        position_error_m: e_x,
        velocity_error_m_s: e_v,
        attitude_error: e_r,
        angular_rate_error_rad_s: e_w,
        desired_rotation: Rotation3::from_matrix_unchecked(rd),
        desired_angular_velocity_rad_s: w_d,
    }
}

/// `u / |u|` and its first two time derivatives from those of `u` (`u ≠ 0`).
pub(crate) fn unit_with_derivatives(
    u: &Vector3<f64>,
    du: &Vector3<f64>,
    ddu: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let norm = u.norm();
    let n = u / norm;
    let d_norm = n.dot(du);
    let dn = (du - n * d_norm) / norm;
    let dd_norm = dn.dot(du) + n.dot(ddu);
    let ddn = (ddu - 2.0 * dn * d_norm - n * dd_norm) / norm;
    (n, dn, ddn)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_derivatives_match_finite_differences() {
        let u = |t: f64| Vector3::new(1.0 + t * t, 2.0 * t - t * t * t, 3.0 + 0.5 * t);
        let du = |t: f64| Vector3::new(2.0 * t, 2.0 - 3.0 * t * t, 0.5);
        let ddu = |t: f64| Vector3::new(2.0, -6.0 * t, 0.0);
        let t = 0.7;
        let h = 1e-4;
        let (n, dn, ddn) = unit_with_derivatives(&u(t), &du(t), &ddu(t));
        let np = u(t + h).normalize();
        let nm = u(t - h).normalize();
        assert!((n - u(t).normalize()).norm() < 1e-15);
        assert!((dn - (np - nm) / (2.0 * h)).norm() < 1e-7);
        assert!((ddn - (np - 2.0 * n + nm) / (h * h)).norm() < 1e-5);
    }

    #[test]
    fn hover_gives_weight_and_no_torque() {
        let p = VehicleParams::crazyflie();
        let g = TrackingGains::default();
        let s = State::at_rest(Vector3::new(0.5, -1.0, 2.0));
        let out = geometric_control(&p, &g, &s, &ReferencePoint::at_rest(s.position_m), 0.0);
        assert_eq!(out.input.thrust_n, p.weight_n());
        assert_eq!(out.input.torque_n_m, Vector3::zeros());
    }

    #[test]
    fn gains_reduce_to_lee_et_al_for_their_mass() {
        let mut p = VehicleParams::crazyflie();
        p.mass_kg = 4.34;
        let g = TrackingGains::for_vehicle(&p);
        assert!((g.position - 16.0 * 4.34).abs() < 1e-12);
        assert!((g.velocity - 5.6 * 4.34).abs() < 1e-12);
    }

    #[test]
    fn tilted_error_torques_back_toward_level() {
        // Rolled by +0.1 rad about x at rest: the torque about x must be negative.
        let p = VehicleParams::crazyflie();
        let g = TrackingGains::default();
        let mut s = State::at_rest(Vector3::zeros());
        s.rotation = Rotation3::from_euler_angles(0.1, 0.0, 0.0);
        let out = geometric_control(&p, &g, &s, &ReferencePoint::at_rest(Vector3::zeros()), 0.0);
        assert!(out.input.torque_n_m.x < 0.0, "{:?}", out.input.torque_n_m);
    }
}
