//! The free rigid body: no thrust, no gravity, no torque.

use gvcover_vehicle::{Input, State, VehicleParams, rk4_step};
use nalgebra::{Matrix3, Vector3};

/// Relative drift of `R J Ω` and of the energy allowed over 10 s of 2 ms RK4 steps. The local
/// error of one step is `O((|Ω| dt)⁵) ≈ 1e-14` here (`|Ω| dt ≈ 0.006`, times the tumbling's
/// larger derivatives); 5000 steps measured `4e-12` for the momentum and `7e-13` for the
/// energy, and the tolerance leaves a factor of 25.
const CONSERVATION_TOLERANCE: f64 = 1e-10;

#[test]
fn free_rigid_body_conserves_angular_momentum_and_energy() {
    let mut p = VehicleParams::crazyflie();
    p.gravity_m_s2 = 0.0;
    // Three distinct principal moments, axes not aligned with the body frame.
    p.inertia_kg_m2 = Matrix3::new(1.0, 0.1, 0.0, 0.1, 2.0, 0.2, 0.0, 0.2, 3.0) * 1e-5;
    let mut s = State::at_rest(Vector3::zeros());
    // Close to the intermediate axis: the body tumbles (Dzhanibekov), a demanding case.
    s.angular_velocity_rad_s = Vector3::new(0.05, 3.0, 0.1);
    let h0 = s.angular_momentum_world(&p);
    let e0 = s.rotational_energy_j(&p);
    let mut worst_h: f64 = 0.0;
    let mut worst_e: f64 = 0.0;
    let mut worst_orth: f64 = 0.0;
    let mut min_wy = f64::INFINITY;
    for _ in 0..5000 {
        s = rk4_step(&p, &s, &Input::zero(), 0.002);
        worst_h = worst_h.max((s.angular_momentum_world(&p) - h0).norm() / h0.norm());
        worst_e = worst_e.max((s.rotational_energy_j(&p) - e0).abs() / e0);
        let r = s.rotation.matrix();
        worst_orth = worst_orth.max((r.transpose() * r - Matrix3::identity()).amax());
        min_wy = min_wy.min(s.angular_velocity_rad_s.y);
    }
    eprintln!(
        "momentum {worst_h:.2e}, energy {worst_e:.2e}, orthonormality {worst_orth:.2e}, min Ωy {min_wy}"
    );
    // The body really tumbled: Ω turned over, so the test is not of a steady spin.
    assert!(min_wy < -1.0, "no tumbling: min Ωy = {min_wy}");
    assert!(
        worst_h < CONSERVATION_TOLERANCE,
        "angular momentum drifted by {worst_h}"
    );
    assert!(
        worst_e < CONSERVATION_TOLERANCE,
        "energy drifted by {worst_e}"
    );
    assert!(worst_orth < 1e-14, "R not orthonormal: {worst_orth}");
    // Still at the origin at rest: no force acted.
    assert_eq!(s.position_m, Vector3::zeros());
}
