//! The stepper: limits, monotone halvings, frozen gains, determinism; laws by name.

use gvcover_control::{
    ControlError, Gains, HORIZON_MARGIN_RAD, PtzGradient, Stepper, StepperConfig, Swarm,
    Velocities, advance, law_by_name,
};
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::{DiskPartitionKind, PtzAgent};
use gvcover_sensing::DiskAgent;

use crate::common::{disk, gradient_ptz_stepper, paper_camera, paper_gains, square, table2};

fn ptz_stepper(agents: Vec<PtzAgent>, gains: Gains, monotone: bool) -> Stepper {
    gradient_ptz_stepper(square(6.0), Density::Uniform, agents, gains, monotone)
}

fn ptz_agents(s: &Stepper) -> Vec<PtzAgent> {
    match s.swarm() {
        Swarm::Ptz { agents, .. } => agents.clone(),
        Swarm::Disk { .. } => panic!("not a PTZ swarm"),
    }
}

fn bits(agents: &[PtzAgent]) -> Vec<[u64; 6]> {
    agents
        .iter()
        .map(|a| {
            let p = &a.pose;
            [p.q.x, p.q.y, p.z_m, p.pan_rad, p.tilt_rad, p.half_fov_rad].map(f64::to_bits)
        })
        .collect()
}

fn tilted_start() -> Vec<PtzAgent> {
    let mut a = table2();
    for (k, ag) in a.iter_mut().enumerate() {
        ag.pose.tilt_rad = (5.0 + 3.0 * k as f64).to_radians();
        ag.pose.pan_rad = (40.0 * k as f64).to_radians();
    }
    a
}

#[test]
fn limits_hold_after_a_step_with_huge_gains() {
    let gains = Gains {
        xy: 0.0,
        z: 1e4,
        pan: 0.0,
        tilt: 1e4,
        zoom: 1e4,
    };
    let mut s = ptz_stepper(tilted_start(), gains, false);
    let before = ptz_agents(&s);
    s.step().unwrap();
    let l = paper_camera().limits;
    let mut at_bound = 0;
    for (a, b) in ptz_agents(&s).iter().zip(&before) {
        let (p, rz) = (&a.pose, a.uncertainty.vertical_m);
        assert!(
            p.z_m >= l.z_min_m + rz && p.z_m <= l.z_max_m - rz,
            "z {}",
            p.z_m
        );
        assert!(p.tilt_rad.abs() <= l.tilt_max_rad, "tilt {}", p.tilt_rad);
        assert!(
            p.half_fov_rad >= l.half_fov_min_rad && p.half_fov_rad <= l.half_fov_max_rad,
            "fov {}",
            p.half_fov_rad
        );
        assert_eq!(
            (p.q, p.pan_rad),
            (b.pose.q, b.pose.pan_rad),
            "frozen by zero gains"
        );
        for (v, lo, hi) in [
            (p.z_m, l.z_min_m + rz, l.z_max_m - rz),
            (p.tilt_rad.abs(), 0.0, l.tilt_max_rad),
            (p.half_fov_rad, l.half_fov_min_rad, l.half_fov_max_rad),
        ] {
            if v == lo || v == hi {
                at_bound += 1;
            }
        }
    }
    // The gains are large enough that the limits, not the step, decide most components.
    assert!(at_bound >= 12, "only {at_bound} components at a limit");
}

#[test]
fn tilt_is_kept_below_the_horizon() {
    // A camera whose own limits would allow |h| + δ ≥ 90°.
    let mut camera = paper_camera();
    camera.limits.tilt_max_rad = 80f64.to_radians();
    camera.limits.half_fov_max_rad = 40f64.to_radians();
    let mut agent = table2()[0];
    agent.pose.half_fov_rad = 38f64.to_radians();
    agent.pose.tilt_rad = 45f64.to_radians();
    let swarm = Swarm::Ptz {
        camera,
        agents: vec![agent],
    };
    let up = PtzGradient {
        tilt: 1.0,
        zoom: 1.0,
        ..PtzGradient::default()
    };
    let gains = Gains {
        tilt: 1e3,
        zoom: 1e3,
        ..Gains::default()
    };
    let Swarm::Ptz { agents, .. } = advance(&swarm, &Velocities::Ptz(vec![up]), &gains, 0.2) else {
        panic!("kind changed");
    };
    let p = agents[0].pose;
    assert_eq!(p.half_fov_rad, 40f64.to_radians());
    assert!(
        (p.tilt_rad + p.half_fov_rad - (std::f64::consts::FRAC_PI_2 - HORIZON_MARGIN_RAD)).abs()
            < 1e-12
    );
    gvcover_sensing::check_pose(&p).unwrap();
}

#[test]
fn monotone_mode_halves_steps_where_h_falls() {
    // Agents 0 and 1 (0.1 m apart, tied) push each other apart; a huge gain throws agent 1
    // (at x = 0.5) out of the region, so H falls.
    let gains = Gains {
        xy: 100.0,
        ..Gains::default()
    };
    let mut plain = ptz_stepper(table2(), gains, false);
    let r = plain.step().unwrap();
    assert!(r.h_change < 0.0, "{r:?}");
    assert_eq!(r.halvings, 0);

    let mut mono = ptz_stepper(table2(), gains, true);
    let h0 = mono.evaluation().h;
    let r = mono.step().unwrap();
    assert!(r.halvings >= 1, "{r:?}");
    assert!(r.h_change >= 0.0 && r.h >= h0, "{r:?}");
    assert_eq!(r.h, mono.evaluation().h);
    assert_eq!(r.t_s, 0.2);
    // The accepted step is the full one halved `halvings` times.
    let g = match plain_gradient(&table2()) {
        Velocities::Ptz(g) => g,
        Velocities::Disk(_) => unreachable!(),
    };
    let scale = 0.2 / f64::from(1u32 << r.halvings);
    for (a, (b, gi)) in ptz_agents(&mono).iter().zip(table2().iter().zip(&g)) {
        let want = b.pose.q.x + scale * 100.0 * gi.x;
        assert!(
            (a.pose.q.x - want).abs() < 1e-12,
            "{} vs {want}",
            a.pose.q.x
        );
    }

    // With no halvings allowed the falling step is accepted.
    let mut capped = ptz_stepper(table2(), gains, true);
    let mut cfg = *capped.config();
    cfg.max_halvings = 0;
    capped = Stepper::new(
        capped.region().clone(),
        capped.density().clone(),
        capped.swarm().clone(),
        law_by_name("gradient").unwrap(),
        cfg,
        *capped.tolerance(),
    )
    .unwrap();
    let r = capped.step().unwrap();
    assert_eq!(r.halvings, 0);
    assert!(r.h_change < 0.0);
}

fn plain_gradient(agents: &[PtzAgent]) -> Velocities {
    ptz_stepper(agents.to_vec(), Gains::default(), false)
        .last_velocities()
        .clone()
}

#[test]
fn zero_gains_freeze_the_swarm() {
    let mut s = ptz_stepper(tilted_start(), Gains::default(), false);
    let before = bits(&ptz_agents(&s));
    let h = s.evaluation().h;
    for k in 1..=3 {
        let r = s.step().unwrap();
        assert_eq!(r.h_change, 0.0);
        assert_eq!(r.h, h);
        assert_eq!(r.t_s, 0.2 * f64::from(k));
    }
    assert_eq!(bits(&ptz_agents(&s)), before);
    assert_eq!(s.steps(), 3);
}

#[test]
fn runs_are_deterministic_bit_for_bit() {
    let run = || {
        let mut s = ptz_stepper(tilted_start(), paper_gains(), true);
        let reports: Vec<u64> = (0..3).map(|_| s.step().unwrap().h.to_bits()).collect();
        (bits(&ptz_agents(&s)), reports)
    };
    let (a, ra) = run();
    let (b, rb) = run();
    assert_eq!(a, b);
    assert_eq!(ra, rb);
    // And the run moved.
    assert_ne!(a, bits(&tilted_start()));
}

#[test]
fn the_gradient_law_raises_h_from_the_paper_start() {
    let mut s = ptz_stepper(table2(), paper_gains(), false);
    let h0 = s.evaluation().h;
    for _ in 0..5 {
        let r = s.step().unwrap();
        assert!(r.h_change > 0.0, "{r:?}");
    }
    assert!(s.evaluation().h > h0);
    assert!(matches!(s.last_velocities(), Velocities::Ptz(v) if v.len() == 6));
}

fn disk_stepper(agents: Vec<DiskAgent>, law: &str) -> Result<Stepper, ControlError> {
    let region = square(3.0);
    let tol = Tolerance::for_extent(region.extent());
    Stepper::new(
        region,
        Density::Uniform,
        Swarm::Disk {
            partition: DiskPartitionKind::Gv,
            agents,
        },
        law_by_name(law).unwrap(),
        StepperConfig {
            dt_s: 0.5,
            gains: Gains {
                xy: 1.0,
                ..Gains::default()
            },
            ..StepperConfig::default()
        },
        tol,
    )
}

#[test]
fn disk_laws_step_and_the_centroid_law_refuses_ptz() {
    let agents = vec![disk(0.5, 0.5, 0.5, 0.05), disk(0.9, 0.6, 0.4, 0.1)];
    for law in ["gradient", "centroid"] {
        let mut s = disk_stepper(agents.clone(), law).unwrap();
        assert_eq!(s.law().name(), law);
        let h0 = s.evaluation().h;
        let r = s.step().unwrap();
        assert!(r.h > h0, "{law}: {r:?}");
    }
    let e = Stepper::new(
        square(6.0),
        Density::Uniform,
        Swarm::Ptz {
            camera: paper_camera(),
            agents: table2(),
        },
        law_by_name("centroid").unwrap(),
        StepperConfig::default(),
        Tolerance::for_extent(1.0),
    )
    .unwrap_err();
    assert_eq!(
        e,
        ControlError::UnsupportedLaw {
            law: "centroid",
            sensor: "PTZ"
        }
    );
    assert!(law_by_name("voronoi").is_none());
}

#[test]
fn invalid_settings_are_errors() {
    let make = |config: StepperConfig| {
        Stepper::new(
            square(6.0),
            Density::Uniform,
            Swarm::Ptz {
                camera: paper_camera(),
                agents: table2(),
            },
            law_by_name("gradient").unwrap(),
            config,
            Tolerance::for_extent(1.0),
        )
        .unwrap_err()
    };
    assert_eq!(
        make(StepperConfig {
            dt_s: 0.0,
            ..StepperConfig::default()
        }),
        ControlError::InvalidStep { dt_s: 0.0 }
    );
    let e = make(StepperConfig {
        gains: Gains {
            z: f64::NAN,
            ..Gains::default()
        },
        ..StepperConfig::default()
    });
    assert!(
        matches!(e, ControlError::InvalidGain { field: "z", .. }),
        "{e}"
    );
}
