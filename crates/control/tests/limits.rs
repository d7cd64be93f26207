//! Motion limits of a step and the scale-free gains: a capped step never moves faster than the
//! limits (monotone mode included), and a scene scaled by 1e-2 and 1e2 with the same relative
//! gains follows the same trajectory scaled.

use gvcover_control::{
    Gains, MotionLimits, Stepper, StepperConfig, Swarm, law_by_name, region_gains,
};
use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::PtzAgent;
use gvcover_sensing::{PtzCamera, PtzLimits};

use crate::common::{c, paper_camera, table2};

fn tilted_table2() -> Vec<PtzAgent> {
    let mut a = table2();
    for (k, ag) in a.iter_mut().enumerate() {
        ag.pose.tilt_rad = (5.0 + 3.0 * k as f64).to_radians();
        ag.pose.pan_rad = (40.0 * k as f64).to_radians();
    }
    a
}

fn square(side: f64) -> Region {
    Region::new(
        vec![c(0.0, 0.0), c(side, 0.0), c(side, side), c(0.0, side)],
        vec![],
    )
    .unwrap()
}

fn agents(s: &Stepper) -> Vec<PtzAgent> {
    match s.swarm() {
        Swarm::Ptz { agents, .. } => agents.clone(),
        Swarm::Disk { .. } => panic!("not a PTZ swarm"),
    }
}

fn stepper(scale: f64, gains: Gains, monotone: bool, limits: MotionLimits) -> Stepper {
    let region = square(6.0 * scale);
    let tol = Tolerance::for_extent(region.extent());
    let base = paper_camera();
    let camera = PtzCamera {
        limits: PtzLimits {
            z_min_m: base.limits.z_min_m * scale,
            z_max_m: base.limits.z_max_m * scale,
            ..base.limits
        },
        ..base
    };
    let agents = tilted_table2()
        .into_iter()
        .map(|mut a| {
            a.pose.q = Coord {
                x: a.pose.q.x * scale,
                y: a.pose.q.y * scale,
            };
            a.pose.z_m *= scale;
            a.uncertainty.horizontal_m *= scale;
            a.uncertainty.vertical_m *= scale;
            a
        })
        .collect();
    let config = StepperConfig {
        dt_s: 0.2,
        gains,
        monotone,
        max_halvings: 10,
    };
    Stepper::new(
        region,
        Density::Uniform,
        Swarm::Ptz { camera, agents },
        law_by_name("gradient").unwrap(),
        config,
        tol,
    )
    .unwrap()
    .with_limits(limits)
    .unwrap()
}

fn big_gains() -> Gains {
    Gains {
        xy: 25.0,
        z: 25.0,
        pan: 50.0,
        tilt: 50.0,
        zoom: 50.0,
    }
}

fn tight() -> MotionLimits {
    MotionLimits {
        horizontal_speed_m_s: 0.1,
        climb_m_s: 0.05,
        descent_m_s: 0.02,
        pan_rate_rad_s: 5f64.to_radians(),
        tilt_rate_rad_s: 3f64.to_radians(),
        zoom_rate_rad_s: 1f64.to_radians(),
    }
}

fn check_limited(monotone: bool) {
    let l = tight();
    let dt = 0.2;
    let mut s = stepper(1.0, big_gains(), monotone, l);
    let slack = 1e-12;
    let mut moved = [false; 4];
    for _ in 0..15 {
        let before = agents(&s);
        s.step().unwrap();
        for (a, b) in before.iter().zip(agents(&s)) {
            let (p, q) = (&a.pose, &b.pose);
            let dh = (q.q.x - p.q.x).hypot(q.q.y - p.q.y);
            assert!(dh <= l.horizontal_speed_m_s * dt + slack, "horizontal {dh}");
            let dz = q.z_m - p.z_m;
            assert!(dz <= l.climb_m_s * dt + slack && -dz <= l.descent_m_s * dt + slack);
            assert!((q.pan_rad - p.pan_rad).abs() <= l.pan_rate_rad_s * dt + slack);
            assert!((q.tilt_rad - p.tilt_rad).abs() <= l.tilt_rate_rad_s * dt + slack);
            assert!((q.half_fov_rad - p.half_fov_rad).abs() <= l.zoom_rate_rad_s * dt + slack);
            // The caps are reached: the limits are what bounds these gains.
            moved[0] |= dh > 0.99 * l.horizontal_speed_m_s * dt;
            moved[1] |= (q.pan_rad - p.pan_rad).abs() > 0.99 * l.pan_rate_rad_s * dt;
            moved[2] |= (q.tilt_rad - p.tilt_rad).abs() > 0.99 * l.tilt_rate_rad_s * dt;
            moved[3] |= (q.half_fov_rad - p.half_fov_rad).abs() > 0.99 * l.zoom_rate_rad_s * dt;
        }
    }
    if !monotone {
        assert_eq!(moved, [true; 4], "some cap was never reached");
    }
}

#[test]
fn every_step_stays_within_the_motion_limits() {
    check_limited(false);
}

#[test]
fn monotone_mode_keeps_the_motion_limits_and_never_lowers_h() {
    check_limited(true);
    let mut s = stepper(1.0, big_gains(), true, tight());
    for _ in 0..15 {
        let r = s.step().unwrap();
        assert!(r.h_change >= 0.0 || r.halvings == 10, "{r:?}");
    }
}

#[test]
fn unlimited_limits_change_nothing() {
    let mut a = stepper(1.0, big_gains(), false, MotionLimits::UNLIMITED);
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    let mut b = Stepper::new(
        region,
        Density::Uniform,
        a.swarm().clone(),
        law_by_name("gradient").unwrap(),
        *a.config(),
        tol,
    )
    .unwrap();
    for _ in 0..5 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!(a.swarm(), b.swarm());
}

/// Relative gains that give the paper's Section 5.2 gains on its 6 m square (uniform density:
/// `M = 36`, `D² = 72`).
fn relative_paper_gains() -> Gains {
    Gains {
        xy: 0.25 * 36.0 / 72.0,
        z: 0.25 * 36.0 / 72.0,
        pan: 0.0005 * 36.0,
        tilt: 0.0005 * 36.0,
        zoom: 0.0005 * 36.0,
    }
}

fn absolute(scale: f64) -> Gains {
    let side = 6.0 * scale;
    let extent = side * 2f64.sqrt();
    region_gains(relative_paper_gains(), extent, side * side).unwrap()
}

#[test]
fn relative_gains_give_the_papers_gains_on_its_square() {
    let g = absolute(1.0);
    assert!((g.xy - 0.25).abs() < 1e-15 && (g.z - 0.25).abs() < 1e-15);
    assert!((g.pan - 0.0005).abs() < 1e-18 && (g.zoom - 0.0005).abs() < 1e-18);
}

#[test]
fn scaled_scene_follows_the_same_trajectory_scaled() {
    let steps = 40;
    let run = |scale: f64| {
        let mut s = stepper(scale, absolute(scale), false, MotionLimits::UNLIMITED);
        let mut path = Vec::new();
        for _ in 0..steps {
            s.step().unwrap();
            path.push(agents(&s));
        }
        path
    };
    let reference = run(1.0);
    // The reference moves: a test of "same trajectory" needs a trajectory.
    let first = &tilted_table2();
    let last = reference.last().unwrap();
    let travel: f64 = first
        .iter()
        .zip(last)
        .map(|(a, b)| (a.pose.q.x - b.pose.q.x).hypot(a.pose.q.y - b.pose.q.y))
        .sum();
    assert!(travel > 0.5, "the reference run barely moves: {travel} m");
    for scale in [1e-2, 1e2] {
        let scaled = run(scale);
        for (k, (r, s)) in reference.iter().zip(&scaled).enumerate() {
            for (a, b) in r.iter().zip(s) {
                let (p, q) = (&a.pose, &b.pose);
                let pos = (p.q.x - q.q.x / scale)
                    .abs()
                    .max((p.q.y - q.q.y / scale).abs())
                    .max((p.z_m - q.z_m / scale).abs());
                let ang = (p.pan_rad - q.pan_rad)
                    .abs()
                    .max((p.tilt_rad - q.tilt_rad).abs())
                    .max((p.half_fov_rad - q.half_fov_rad).abs());
                assert!(
                    pos < 1e-6 && ang < 1e-6,
                    "scale {scale}, step {k}: {pos} m, {ang} rad"
                );
            }
        }
    }
}
